"""Fuzzy operators: AND, OR, implication and aggregation, with MATLAB's method names."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import InvalidParameterError

AndMethod = Literal["min", "prod"]
OrMethod = Literal["max", "probor"]
ImplicationMethod = Literal["min", "prod"]
AggregationMethod = Literal["max", "sum", "probor"]

_CHOICES = {
    "and_method": ("min", "prod"),
    "or_method": ("max", "probor"),
    "implication": ("min", "prod"),
    "aggregation": ("max", "sum", "probor"),
}


@dataclass(frozen=True)
class Operators:
    """How a rule base combines degrees of membership.

    Attributes:
        and_method: AND of a rule's conditions: ``"min"`` or the product ``"prod"``.
        or_method: OR of a rule's conditions: ``"max"`` or the probabilistic sum
            ``"probor"`` (``a + b - a b``).
        implication: How a rule's strength shapes its output set (Mamdani only):
            ``"min"`` clips it, ``"prod"`` scales it.
        aggregation: How the rules' output sets are combined (Mamdani only): ``"max"``,
            ``"sum"`` (MATLAB's sum, not clipped at 1) or ``"probor"`` (``a + b - a b``).
    """

    and_method: AndMethod = "min"
    or_method: OrMethod = "max"
    implication: ImplicationMethod = "min"
    aggregation: AggregationMethod = "max"

    def __post_init__(self) -> None:
        for field_name, choices in _CHOICES.items():
            value = getattr(self, field_name)
            if value not in choices:
                raise InvalidParameterError(field_name, value, " or ".join(repr(c) for c in choices))


def conjunction(values: NDArray[np.float64], method: AndMethod, axis: int = -1) -> NDArray[np.float64]:
    """AND along ``axis``; the neutral element is 1."""
    return np.min(values, axis=axis) if method == "min" else np.prod(values, axis=axis)


def disjunction(values: NDArray[np.float64], method: OrMethod, axis: int = -1) -> NDArray[np.float64]:
    """OR along ``axis``; the neutral element is 0."""
    if method == "max":
        return np.max(values, axis=axis)
    return 1.0 - np.prod(1.0 - values, axis=axis)


def conjunction_scalar(values: list[float], method: AndMethod) -> float:
    """AND of a list of floats, in plain Python."""
    if method == "min":
        return min(values)
    out = 1.0
    for v in values:
        out *= v
    return out


def disjunction_scalar(values: list[float], method: OrMethod) -> float:
    """OR of a list of floats, in plain Python."""
    if method == "max":
        return max(values)
    out = 0.0
    for v in values:
        out = out + v - out * v
    return out
