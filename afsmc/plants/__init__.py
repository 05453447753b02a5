"""Plant backends: the same plant of eq. 1 simulated by Pinocchio (ABA) or by MuJoCo.

:class:`afsmc.plant.Plant` is the Pinocchio backend; :class:`MujocoPlant` compiles the
same URDF with MuJoCo (an optional dependency, imported when a MuJoCo plant is built).
:func:`make_plant` picks one by name; the controller code does not change.
"""

from __future__ import annotations

from typing import Any

from afsmc.exceptions import UnknownNameError
from afsmc.plant import PLANT_BACKENDS, Plant
from afsmc.plants.mujoco_plant import MujocoPlant
from afsmc.robot import RobotModel

__all__ = ["PLANT_BACKENDS", "MujocoPlant", "Plant", "make_plant"]


#: The plant class of each physics engine.
BACKEND_CLASSES: dict[str, type[Plant]] = {"pinocchio": Plant, "mujoco": MujocoPlant}


def make_plant(backend: str, robot: RobotModel, *args: Any, **kwargs: Any) -> Plant:
    """The plant on the named physics engine (``"pinocchio"`` or ``"mujoco"``).

    The other arguments are those of :class:`~afsmc.plant.Plant` (friction, disturbance,
    mismatch, torque_limits, model).

    Raises:
        UnknownNameError: An unknown backend (the known ones are listed).
        ImportError: ``"mujoco"`` without mujoco installed (with the install hint).
    """
    if backend not in BACKEND_CLASSES:
        raise UnknownNameError("plant", backend, PLANT_BACKENDS)
    return BACKEND_CLASSES[backend](robot, *args, **kwargs)
