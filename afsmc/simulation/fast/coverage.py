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
    and actuators) of revolute and prismatic joints, integrated by semi-implicit Euler or
    rk4, through any digital loop (measured velocity, filtered difference or observer).
    """
    reasons = [
        unsupported(controller),
        None if type(plant) is PinocchioPlant else f"the {plant.backend} plant ({type(plant).__name__})",
        None if settings.integrator in ("euler", "rk4") else f"the {settings.integrator} integrator",
        None if plant.robot.nq == plant.robot.nv else "continuous joints (nq > nv)",
        _parts(plant),
    ]
    return next((reason for reason in reasons if reason is not None), None)


def observer_delay(settings: LoopSettings) -> int:
    """Samples the run's observer predicts ahead (its loop's delay); 0 without an observer.

    The controller of such a run takes its reference ``min(sample, delay)`` periods after
    each sample; runs advance in lockstep only with runs of the same.
    """
    loop = settings.sensed
    return loop.delay if loop is not None and loop.velocity == "observer" else 0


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
