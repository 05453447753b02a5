"""Fuzzification: crisp inputs to degrees of membership, with the out-of-universe policy.

Libraries disagree on inputs beyond the universe: MATLAB and scikit-fuzzy clamp them to
the nearest edge, simpful returns 0, others NaN. afsmc clamps by default
(``out_of_range="clamp"``) and can raise :class:`~afsmc.core.exceptions.InputRangeError`
instead (``"raise"``). NaN inputs give NaN outputs under ``"clamp"`` and raise under
``"raise"``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InputRangeError, InvalidParameterError
from afsmc.fuzzy.variable import Variable

OutOfRange = Literal["clamp", "raise"]
Uncovered = Literal["raise", "allow"]


class Fuzzifier:
    """The input side of a fuzzy system: its variables, checked once, and the range policy.

    Args:
        inputs: Input variables, in the order values are given.
        out_of_range: ``"clamp"`` (default) or ``"raise"``.
        uncovered: Inputs whose sets leave part of their universe uncovered: ``"raise"``
            (default) refuses them; ``"allow"`` accepts them, as MATLAB does (where no rule
            fires, a system's output is its default, with a warning). Inputs without sets
            are never refused: no rule can test them.

    Raises:
        InvalidParameterError: No inputs, repeated names, a bad policy, or (under
            ``"raise"``) an input whose sets leave a gap (field ``<name>.terms``).
    """

    def __init__(
        self, inputs: Sequence[Variable], out_of_range: OutOfRange = "clamp", uncovered: Uncovered = "raise"
    ) -> None:
        self.inputs = tuple(inputs)
        if not self.inputs:
            raise InvalidParameterError("inputs", (), "at least one input variable")
        for k, var in enumerate(self.inputs):
            if not isinstance(var, Variable):
                raise InvalidParameterError(f"inputs[{k}]", var, "a Variable")
        names = [v.name for v in self.inputs]
        if len(set(names)) != len(names):
            raise InvalidParameterError("inputs", names, "distinct names")
        if out_of_range not in ("clamp", "raise"):
            raise InvalidParameterError("out_of_range", out_of_range, "'clamp' or 'raise'")
        if uncovered not in ("raise", "allow"):
            raise InvalidParameterError("uncovered", uncovered, "'raise' or 'allow'")
        for var in self.inputs if uncovered == "raise" else ():
            gap = var.uncovered_point() if var.terms else None
            if gap is not None:
                raise InvalidParameterError(
                    f"{var.name}.terms",
                    var.terms,
                    f"sets covering the universe [{var.low:g}, {var.high:g}] (all are 0 at {gap:g})",
                )
        self.out_of_range: OutOfRange = out_of_range
        self.uncovered: Uncovered = uncovered
        self._bounds = tuple((v.name, v.low, v.high) for v in self.inputs)

    @property
    def names(self) -> tuple[str, ...]:
        """Input names."""
        return tuple(v.name for v in self.inputs)

    def points(self, x: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
        """Inputs as (points, inputs) after the range policy, and the batch shape.

        Args:
            x: Array whose last axis holds one value per input.

        Raises:
            InvalidParameterError: The last axis does not match the number of inputs.
            InputRangeError: A value lies outside its universe and the policy is "raise".
        """
        arr = np.asarray(x, dtype=float)
        n = len(self.inputs)
        if arr.ndim == 0 or arr.shape[-1] != n:
            names = ", ".join(self.names)
            raise InvalidParameterError("inputs", arr.shape, f"an array whose last axis has {n} ({names})")
        flat = arr.reshape(-1, n)
        lows = np.array([lo for _, lo, _ in self._bounds])
        highs = np.array([hi for _, _, hi in self._bounds])
        if self.out_of_range == "raise":
            inside = (flat >= lows) & (flat <= highs)
            if not inside.all():
                row, col = np.argwhere(~inside)[0]
                name, lo, hi = self._bounds[col]
                raise InputRangeError(name, float(flat[row, col]), lo, hi)
            return flat, arr.shape[:-1]
        return np.clip(flat, lows, highs), arr.shape[:-1]

    def memberships(self, flat: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """For each input, its terms' memberships, shape (points, terms)."""
        return [var.membership(flat[:, i]) for i, var in enumerate(self.inputs)]

    def point(self, values: Sequence[float]) -> list[float]:
        """One point's inputs after the range policy, in plain Python."""
        if len(values) != len(self._bounds):
            raise InvalidParameterError(
                "inputs", tuple(values), f"{len(self._bounds)} values ({', '.join(self.names)})"
            )
        out = []
        for value, (name, lo, hi) in zip(values, self._bounds, strict=True):
            v = float(value)
            if not lo <= v <= hi:
                if self.out_of_range == "raise":
                    raise InputRangeError(name, v, lo, hi)
                v = lo if v < lo else (hi if v > hi else v)
            out.append(v)
        return out

    def memberships_scalar(self, values: Sequence[float]) -> list[list[float]]:
        """Memberships of one point (already through :meth:`point`), in plain Python."""
        return [var.membership_scalar(v) for var, v in zip(self.inputs, values, strict=True)]
