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
        rnea_function, aba_function: The C functions (ctypes, four ``double *`` arguments,
            five when the inertias are given); ``ctypes.cast(f, ctypes.c_void_p).value`` is
            the address a compiled caller needs.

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
            function.argtypes = [_DOUBLES] * (5 if generated.parameters else 4)
            function.restype = None

    def _call(
        self, function: Any, q: ArrayLike, v: ArrayLike, x: ArrayLike, parameters: ArrayLike | None
    ) -> Vector:
        g = self.generated
        given = () if not g.parameters else (parameters,)
        if bool(g.parameters) != (parameters is not None):
            wanted = f"{g.parameters} inertial parameters" if g.parameters else "None (inertias folded in)"
            raise InvalidParameterError("parameters", parameters, wanted)
        arrays = [np.ascontiguousarray(a, dtype=float) for a in (*given, q, v, x)]
        sizes = (*((g.parameters,) if given else ()), g.nq, g.nv, g.nv)
        names = (*(("parameters",) if given else ()), "q", "v", "a or tau")
        for field, array, size in zip(names, arrays, sizes, strict=True):
            if array.shape != (size,):
                raise InvalidParameterError(field, array.shape, f"a vector of {size} numbers")
        out = np.empty(g.nv)
        function(*(a.ctypes.data_as(_DOUBLES) for a in (*arrays, out)))
        return out

    def rnea(self, q: ArrayLike, v: ArrayLike, a: ArrayLike, parameters: ArrayLike | None = None) -> Vector:
        """τ = B(q) a + C(q, v) v + g(q) [N·m] (a new array); ``parameters``: the inertias, when given."""
        return self._call(self.rnea_function, q, v, a, parameters)

    def aba(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, parameters: ArrayLike | None = None) -> Vector:
        """q̈ = B(q)⁻¹ (τ − C(q, v) v − g(q)) [rad/s²] (a new array); ``parameters`` as for :meth:`rnea`."""
        return self._call(self.aba_function, q, v, tau, parameters)


def compiled_dynamics(
    robot: RobotModel, folder: Path | None = None, *, inertias_given: bool = False
) -> CompiledDynamics:
    """The robot's generated RNEA and ABA, compiled (once: later calls load the cached library).

    ``inertias_given``: see :func:`~afsmc.codegen.source.generate`.
    """
    return CompiledDynamics(generate(robot, inertias_given=inertias_given), folder)
