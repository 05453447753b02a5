"""Plant backends: the same plant of eq. 1 simulated by Pinocchio (ABA) or by MuJoCo.

:class:`Plant` is the engine-independent part; :class:`PinocchioPlant` and
:class:`MujocoPlant` (an optional dependency, imported when a MuJoCo plant is built) are
the engines. :func:`make_plant` picks one by name; the controller code does not change.
"""

from __future__ import annotations

from afsmc.core.exceptions import UnknownNameError
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.simulation.plants.mujoco_plant import MujocoPlant
from afsmc.simulation.plants.pinocchio_plant import PinocchioPlant
from afsmc.simulation.plants.plant import Plant

__all__ = ["BACKEND_CLASSES", "PLANT_BACKENDS", "MujocoPlant", "PinocchioPlant", "Plant", "make_plant"]

#: The plant class of each physics engine.
BACKEND_CLASSES: dict[str, type[Plant]] = {"pinocchio": PinocchioPlant, "mujoco": MujocoPlant}
#: Physics engines a plant can be simulated with.
PLANT_BACKENDS = tuple(BACKEND_CLASSES)


def make_plant(
    backend: str,
    robot: RobotModel,
    *,
    friction: Friction | None = Friction(),
    disturbance: PaperDisturbance | None = PaperDisturbance(),
    mismatch: ModelMismatch = ModelMismatch(),
    torque_limits: bool = False,
    model: RobotModel | None = None,
) -> Plant:
    """The plant on the named physics engine (``"pinocchio"`` or ``"mujoco"``).

    The keyword arguments are those of :class:`~afsmc.simulation.plants.plant.Plant`.

    Raises:
        UnknownNameError: An unknown backend (the known ones are listed).
        MissingDependencyError: ``"mujoco"`` without mujoco installed (with the install hint).
    """
    if backend not in BACKEND_CLASSES:
        raise UnknownNameError("plant", backend, PLANT_BACKENDS)
    return BACKEND_CLASSES[backend](
        robot,
        friction=friction,
        disturbance=disturbance,
        mismatch=mismatch,
        torque_limits=torque_limits,
        model=model,
    )
