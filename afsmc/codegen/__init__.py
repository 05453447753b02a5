"""C code of a robot's rigid-body dynamics, generated for one model, and compiled at first use.

:func:`generate` turns a Pinocchio model (revolute, continuous and prismatic joints, about any
axis; fixed joints are already folded into their parents by Pinocchio) into C99 that needs
libm only: the recursive Newton-Euler algorithm and the articulated-body algorithm, unrolled
for that model with its constant joint placements and inertias folded in
(:mod:`~afsmc.codegen.algorithms`). :class:`CompiledDynamics` compiles it into a shared
library in a cache folder the first time (:mod:`~afsmc.codegen.build`: ``$CC`` or ``cc``,
``-std=c99 -Wall -Wextra -Werror -O2``; :class:`~afsmc.core.exceptions.CompilerError` when
there is no compiler) and calls it through ctypes.

The C API (``<name>_dynamics.h``; ``<name>`` is the robot's name made a C identifier)::

    #define <NAME>_NQ  nq      /* size of q (2 per continuous joint: cos, sin) */
    #define <NAME>_NV  nv      /* size of v, a, tau and ddq                     */
    /* tau = B(q) a + C(q, v) v + g(q)            [N m]      (Pinocchio's rnea) */
    void <name>_rnea(const double *q, const double *v, const double *a, double *tau);
    /* ddq = B(q)^-1 (tau - C(q, v) v - g(q))   [rad/s^2]  (Pinocchio's aba)  */
    void <name>_aba(const double *q, const double *v, const double *tau, double *ddq);

Plain functions of double arrays (no structs, no state, no allocation; reentrant): a
compiled caller (numba, C) takes their addresses from :attr:`CompiledDynamics.rnea_function`
and :attr:`CompiledDynamics.aba_function` (``ctypes.cast(f, ctypes.c_void_p).value``). The
results agree with Pinocchio's ``rnea`` and ``aba`` on the same model to rounding
(``tests/test_codegen.py``): a joint's armature is included as Pinocchio includes it.
"""

from afsmc.codegen.build import FLAGS, cache_folder, find_compiler, load_library, shared_library
from afsmc.codegen.compiled import CompiledDynamics, compiled_dynamics
from afsmc.codegen.source import GeneratedDynamics, c_name, generate

__all__ = [
    "FLAGS",
    "CompiledDynamics",
    "GeneratedDynamics",
    "c_name",
    "cache_folder",
    "compiled_dynamics",
    "find_compiler",
    "generate",
    "load_library",
    "shared_library",
]
