"""Plant backends: the same plant of eq. 1 simulated by Pinocchio (ABA) or by MuJoCo.

:class:`Plant` is the engine-independent part; :class:`PinocchioPlant` and
:class:`MujocoPlant` (an optional dependency, imported when a MuJoCo plant is built) are
the engines. :func:`plant_class` picks one by name; the controller code does not change.
"""

from __future__ import annotations

from afsmc.core.exceptions import UnknownNameError
from afsmc.simulation.plants.mujoco_plant import MujocoPlant
from afsmc.simulation.plants.pinocchio_plant import PinocchioPlant
from afsmc.simulation.plants.plant import Plant

__all__ = ["BACKEND_CLASSES", "PLANT_BACKENDS", "MujocoPlant", "PinocchioPlant", "Plant", "plant_class"]

#: The plant class of each physics engine.
BACKEND_CLASSES: dict[str, type[Plant]] = {"pinocchio": PinocchioPlant, "mujoco": MujocoPlant}
#: Physics engines a plant can be simulated with.
PLANT_BACKENDS = tuple(BACKEND_CLASSES)


def plant_class(backend: str) -> type[Plant]:
    """The plant class of the named physics engine (``"pinocchio"`` or ``"mujoco"``).

    Raises:
        UnknownNameError: An unknown backend (the known ones are listed).
    """
    if backend not in BACKEND_CLASSES:
        raise UnknownNameError("plant", backend, PLANT_BACKENDS)
    return BACKEND_CLASSES[backend]
