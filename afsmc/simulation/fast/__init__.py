"""The fast simulation loop: compiled kernels between Pinocchio's calls, bit for bit the reference.

``simulate(..., engine="fast")`` (the default) runs here whatever :func:`unavailable` does
not refuse; :func:`simulate_lockstep` advances many runs together. Importing this package
imports numba (through :mod:`afsmc.control.kernels`); :func:`afsmc.simulate` imports it
only when the fast engine is asked for.

* :mod:`~afsmc.simulation.fast.step`: the numba functions of the plant, sensor and Euler.
* :mod:`~afsmc.simulation.fast.arrays`: their numbers for each run, noise drawn in advance.
* :mod:`~afsmc.simulation.fast.coverage`: what the fast loop covers.
* :mod:`~afsmc.simulation.fast.loop`: the loop, for one run or a lockstep batch.
* :mod:`~afsmc.simulation.fast.lockstep`: batches by nominal model, fallbacks, memory.
"""

from afsmc.simulation.fast.coverage import unavailable
from afsmc.simulation.fast.lockstep import LockstepRun, simulate_lockstep
from afsmc.simulation.fast.loop import simulate_fast

__all__ = ["LockstepRun", "simulate_fast", "simulate_lockstep", "unavailable"]
