"""Which runs the fast loop covers: anything else runs on the reference engine, with the reason."""

from __future__ import annotations

from afsmc.control.controllers.controller import Controller
from afsmc.control.kernels import unsupported
from afsmc.model.actuators import Actuators
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.simulation.loop_settings import LoopSettings
from afsmc.simulation.plants.pinocchio_plant import PinocchioPlant
from afsmc.simulation.plants.plant import Plant


def unavailable(controller: Controller, plant: Plant, settings: LoopSettings) -> str | None:
    """Why the fast loop cannot run this run (``None`` when it can), in a phrase for ``info``.

    It runs a controller that has a kernel (:func:`afsmc.control.kernels.unsupported`) on a
    :class:`PinocchioPlant` (exactly that class, with the library's friction, disturbance
    and actuators) of revolute and prismatic joints, integrated by semi-implicit Euler,
    through an ideal loop or one whose velocity is measured or a filtered difference.
    """
    reasons = [
        unsupported(controller),
        None if type(plant) is PinocchioPlant else f"the {plant.backend} plant ({type(plant).__name__})",
        None if settings.integrator == "euler" else f"the {settings.integrator} integrator",
        None if plant.robot.nq == plant.robot.nv else "continuous joints (nq > nv)",
        _parts(plant),
    ]
    loop = settings.sensed
    if loop is not None and loop.velocity == "observer":
        reasons.append("a velocity observer in the digital loop")
    return next((reason for reason in reasons if reason is not None), None)


def _parts(plant: Plant) -> str | None:
    """Why the plant's friction, disturbance or actuators are not the library's own, if they are not."""
    for name, part, kind in (
        ("friction", plant.friction, Friction),
        ("disturbance", plant.disturbance, PaperDisturbance),
        ("actuators", plant.actuators, Actuators),
    ):
        if part is not None and type(part) is not kind:
            return f"a {name} of class {type(part).__name__}"
    return None
