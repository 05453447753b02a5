"""Plant backends: the same plant of eq. 1 simulated by Pinocchio (ABA) or by MuJoCo.

:class:`afsmc.plant.Plant` is the Pinocchio backend; :class:`MujocoPlant` compiles the
same URDF with MuJoCo (an optional dependency, imported when a MuJoCo plant is built).
:func:`make_plant` picks one by name; the controller code does not change.
"""

from __future__ import annotations

from afsmc.exceptions import UnknownNameError
from afsmc.plant import PLANT_BACKENDS, Plant
from afsmc.plants.mujoco_plant import MujocoPlant
from afsmc.robot import ModelMismatch, RobotModel
from afsmc.uncertainty import Friction, PaperDisturbance

__all__ = ["PLANT_BACKENDS", "MujocoPlant", "Plant", "make_plant"]


def make_plant(
    backend: str,
    robot: RobotModel,
    friction: Friction | None = Friction(),
    disturbance: PaperDisturbance | None = PaperDisturbance(),
    mismatch: ModelMismatch = ModelMismatch(),
    torque_limits: bool = False,
    model: RobotModel | None = None,
) -> Plant:
    """The plant on the named physics engine (``"pinocchio"`` or ``"mujoco"``).

    Raises:
        UnknownNameError: An unknown backend (the known ones are listed).
        ImportError: ``"mujoco"`` without mujoco installed (with the install hint).
    """
    if backend == "pinocchio":
        return Plant(robot, friction, disturbance, mismatch, torque_limits, model)
    if backend == "mujoco":
        return MujocoPlant(robot, friction, disturbance, mismatch, torque_limits, model)
    raise UnknownNameError("plant", backend, PLANT_BACKENDS)
