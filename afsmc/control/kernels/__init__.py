"""Compiled (numba) control steps: the controllers' per-step work in one kernel per stage.

The numpy controllers of :mod:`afsmc.control.controllers` stay the reference; a kernel
repeats their arithmetic operation for operation, so its outputs are the same bits
(``tests/test_control_kernels.py``). Numba is imported with this package: the rest of
afsmc never imports it unless a fast path is used.

* :mod:`~afsmc.control.kernels.law`: the numba functions and the field layout.
* :mod:`~afsmc.control.kernels.pack`: which controllers have a kernel (:func:`unsupported`),
  and their numbers.
* :mod:`~afsmc.control.kernels.control_kernel`: :class:`ControlKernel`, the arrays of a
  batch of runs and one update.
"""

from afsmc.control.kernels.control_kernel import ControlKernel
from afsmc.control.kernels.pack import KINDS, unsupported

__all__ = ["KINDS", "ControlKernel", "unsupported"]
