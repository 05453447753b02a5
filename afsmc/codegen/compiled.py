"""A model's generated dynamics, compiled at first use and called from Python through ctypes."""

from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afsmc.codegen.build import load_library, shared_library
from afsmc.codegen.source import GeneratedDynamics, generate
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel

_DOUBLES = ctypes.POINTER(ctypes.c_double)


class CompiledDynamics:
    """``<name>_rnea`` and ``<name>_aba`` of one model, compiled and loaded.

    Args:
        generated: The generated C (:func:`~afsmc.codegen.source.generate`).
        folder: The cache folder; ``None``: :func:`~afsmc.codegen.build.cache_folder`.

    Attributes:
        path: The shared library.
        rnea_function, aba_function: The C functions (ctypes, four ``double *`` arguments);
            ``ctypes.cast(f, ctypes.c_void_p).value`` is the address a compiled caller needs.

    Raises:
        CompilerError: No compiler, or it refused the code.
    """

    def __init__(self, generated: GeneratedDynamics, folder: Path | None = None) -> None:
        self.generated = generated
        self.path = shared_library(f"{generated.name}_dynamics", generated.files, folder)
        library = load_library(self.path)
        self.rnea_function = getattr(library, f"{generated.name}_rnea")
        self.aba_function = getattr(library, f"{generated.name}_aba")
        for function in (self.rnea_function, self.aba_function):
            function.argtypes = [_DOUBLES] * 4
            function.restype = None

    def _call(self, function: Any, q: ArrayLike, v: ArrayLike, x: ArrayLike) -> Vector:
        arrays = [np.ascontiguousarray(a, dtype=float) for a in (q, v, x)]
        sizes = (self.generated.nq, self.generated.nv, self.generated.nv)
        for field, array, size in zip(("q", "v", "a or tau"), arrays, sizes, strict=True):
            if array.shape != (size,):
                raise InvalidParameterError(field, array.shape, f"a vector of {size} numbers")
        out = np.empty(self.generated.nv)
        function(*(a.ctypes.data_as(_DOUBLES) for a in (*arrays, out)))
        return out

    def rnea(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> Vector:
        """τ = B(q) a + C(q, v) v + g(q) [N·m] (a new array)."""
        return self._call(self.rnea_function, q, v, a)

    def aba(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> Vector:
        """q̈ = B(q)⁻¹ (τ − C(q, v) v − g(q)) [rad/s²] (a new array)."""
        return self._call(self.aba_function, q, v, tau)


def compiled_dynamics(robot: RobotModel, folder: Path | None = None) -> CompiledDynamics:
    """The robot's generated RNEA and ABA, compiled (once: later calls load the cached library)."""
    return CompiledDynamics(generate(robot), folder)
