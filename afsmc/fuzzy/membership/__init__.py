"""Membership functions with MATLAB's names and parameter order: MATLAB's whole type-1 vocabulary.

* Piecewise linear (:mod:`~afsmc.fuzzy.membership.piecewise`): ``trimf``, ``trapmf``,
  ``linzmf``, ``linsmf``. Each reports itself as a trapezoid ``(a, b, c, d)``, which lets
  Mamdani outputs made of them be defuzzified exactly.
* Smooth (:mod:`~afsmc.fuzzy.membership.curves`): ``gaussmf``, ``gauss2mf``, ``gbellmf``,
  ``sigmf``, ``dsigmf``, ``psigmf``, ``smf``, ``zmf``, ``pimf``.

Every function is a frozen value, checked when it is built, evaluated either on arrays
(``mf(x)``) or on one float in plain Python (``mf.scalar(x)``, the hot path).
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.fuzzy.membership.base import MembershipFunction, trapezoid_scalar, trapezoid_values
from afsmc.fuzzy.membership.curves import (
    DifferenceSigmoid,
    Gaussian,
    Gaussian2,
    GeneralizedBell,
    PiCurve,
    ProductSigmoid,
    SCurve,
    Sigmoid,
    ZCurve,
)
from afsmc.fuzzy.membership.piecewise import LinearS, LinearZ, Trapezoidal, Triangular

#: Membership function classes by MATLAB type name.
MEMBERSHIP_TYPES: dict[str, type[MembershipFunction]] = {
    cls.matlab_name: cls
    for cls in (
        Triangular,
        Trapezoidal,
        Gaussian,
        GeneralizedBell,
        Sigmoid,
        Gaussian2,
        DifferenceSigmoid,
        ProductSigmoid,
        SCurve,
        ZCurve,
        PiCurve,
        LinearZ,
        LinearS,
    )
}


def membership_type(kind: str) -> type[MembershipFunction]:
    """The class of a MATLAB type name.

    Raises:
        UnknownNameError: ``kind`` is not one of :data:`MEMBERSHIP_TYPES`.
    """
    try:
        return MEMBERSHIP_TYPES[kind]
    except KeyError:
        raise UnknownNameError("membership function type", kind, tuple(MEMBERSHIP_TYPES)) from None


def parameter_count(kind: str) -> int:
    """How many parameters a MATLAB type takes (``trimf``: 3)."""
    return len(fields(membership_type(kind)))  # type: ignore[arg-type]


def membership_function(kind: str, params: ArrayLike) -> MembershipFunction:
    """Build a membership function from its MATLAB type name and parameter vector.

    Raises:
        UnknownNameError: ``kind`` is not one of :data:`MEMBERSHIP_TYPES`.
        InvalidParameterError: Wrong number of parameters, or parameters out of order.
    """
    cls = membership_type(kind)
    values = tuple(float(p) for p in np.atleast_1d(np.asarray(params, dtype=float)))
    count = parameter_count(kind)
    if len(values) != count:
        raise InvalidParameterError(kind, values, f"{count} parameters")
    return cls(*values)


__all__ = [
    "MEMBERSHIP_TYPES",
    "DifferenceSigmoid",
    "Gaussian",
    "Gaussian2",
    "GeneralizedBell",
    "LinearS",
    "LinearZ",
    "MembershipFunction",
    "PiCurve",
    "ProductSigmoid",
    "SCurve",
    "Sigmoid",
    "Trapezoidal",
    "Triangular",
    "ZCurve",
    "membership_function",
    "membership_type",
    "parameter_count",
    "trapezoid_scalar",
    "trapezoid_values",
]
