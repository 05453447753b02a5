"""The one place where values from users are checked: run once at construction, never per step.

Every check raises :class:`~afsmc.core.exceptions.InvalidParameterError` naming the field
and the value, so that a file reader (TOML, .fis) or the command line can turn it into its
own message in one place.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import fields, replace
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.core.types import Vector

#: Largest number of time steps one run may take (26 GB of signals for 7 joints, every step logged).
MAX_STEPS = 50_000_000
#: Largest number of runs one campaign or leaderboard may plan (each is a row held in memory).
MAX_RUNS = 1_000_000
#: Largest seed of a campaign or a tuning (Optuna's sampler takes 32 bits).
MAX_SEED = 2**32 - 1
#: Largest gain, scale, torque or time a user may give: far beyond any physical one, and small
#: enough that the products the design squares (gain times noise times 1/T) stay finite.
MAX_MAGNITUDE = 1e100
#: How far from a whole number of steps a control period may be, relative to their number.
MULTIPLE_TOLERANCE = 1e-9

Changed = TypeVar("Changed")


def replaced(instance: Changed, what: str, changes: dict[str, Any]) -> Changed:
    """``dataclasses.replace(instance, **changes)``, validated again by the dataclass; a name that is
    none of its fields is an :class:`UnknownNameError` of ``what`` (not a TypeError)."""
    known = [f.name for f in fields(instance)]  # type: ignore[arg-type]
    unknown = sorted(set(changes) - set(known))
    if unknown:
        raise UnknownNameError(what, unknown[0], known)
    return replace(instance, **changes)  # type: ignore[type-var]


def number(
    field: str,
    value: Any,
    *,
    positive: bool = False,
    minimum: float | None = None,
    maximum: float | None = None,
) -> float:
    """``value`` as a finite float (booleans and strings refused), optionally bounded.

    Args:
        field: Name of the parameter, for the message.
        value: The value given.
        positive: Require ``value > 0``.
        minimum: Require ``value >= minimum``.
        maximum: Require ``value <= maximum``.
    """
    bounds = ["> 0"] if positive else [f">= {minimum:g}"] if minimum is not None else []
    bounds += [f"<= {maximum:g}"] if maximum is not None else []
    expected = {"> 0": "a positive number", ">= 0": "a non-negative number", "": "a finite number"}.get(
        " and ".join(bounds), "a number " + " and ".join(bounds)
    )
    if isinstance(value, bool | str | bytes) or not isinstance(value, int | float | np.integer | np.floating):
        raise InvalidParameterError(field, value, expected)
    x = float(value)
    if not math.isfinite(x):  # inf is positive: the message says what it is not
        finite = expected if "finite" in expected else expected.replace("a ", "a finite ", 1)
        raise InvalidParameterError(field, value, finite)
    if (
        (positive and x <= 0.0)
        or (minimum is not None and x < minimum)
        or (maximum is not None and x > maximum)
    ):
        raise InvalidParameterError(field, value, expected)
    return x


def positive_float(field: str, value: Any) -> float:
    """``value`` as a float, raising unless it is finite and > 0."""
    return number(field, value, positive=True)


def non_negative_float(field: str, value: Any) -> float:
    """``value`` as a float, raising unless it is finite and >= 0."""
    return number(field, value, minimum=0.0)


def one_or_per_joint(
    field: str, value: Any, *, minimum: float | None = None
) -> float | tuple[float, ...] | None:
    """``None``, a number, or a non-empty sequence of them (one per joint, returned as a tuple).

    Each number must be finite and > 0, or >= ``minimum`` when it is given, and at most
    :data:`MAX_MAGNITUDE`.
    """
    if value is None:
        return None
    many = isinstance(value, list | tuple | np.ndarray)
    values = tuple(value) if many else (value,)
    if not values:
        kind = "a positive number" if minimum is None else f"a number of at least {minimum:g}"
        raise InvalidParameterError(field, value, f"{kind} or one per joint")
    checked = tuple(
        bounded(field, number(field, v, positive=minimum is None, minimum=minimum), value) for v in values
    )
    return checked if many else checked[0]


def bounded(field: str, x: float, given: Any = None) -> float:
    """``x`` if its magnitude is at most :data:`MAX_MAGNITUDE` (``given``: the value to name)."""
    if abs(x) > MAX_MAGNITUDE:
        raise InvalidParameterError(
            field,
            x if given is None else given,
            f"at most {MAX_MAGNITUDE:g} in magnitude (no physical value is)",
        )
    return x


def integer(field: str, value: Any, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as an int (a whole number, not a boolean), optionally bounded."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InvalidParameterError(field, value, "a whole number")
    if minimum is not None and value < minimum:
        expected = {0: "a non-negative integer", 1: "a positive whole number"}.get(minimum)
        raise InvalidParameterError(field, value, expected or f"a whole number >= {minimum}")
    if maximum is not None and value > maximum:
        raise InvalidParameterError(field, value, f"a whole number <= {maximum}")
    return int(value)


def flag(field: str, value: Any) -> bool:
    """``value`` if it is a boolean."""
    if not isinstance(value, bool | np.bool_):
        raise InvalidParameterError(field, value, "true or false")
    return bool(value)


def instance(field: str, value: Any, kind: type, *, optional: bool = False, hint: str = "") -> Any:
    """``value`` if it is a ``kind`` (or, when ``optional``, ``None``); ``hint`` follows the type's
    name in the message (how to make one)."""
    if not (isinstance(value, kind) or (optional and value is None)):
        raise InvalidParameterError(
            field, value, f"a {kind.__name__}{hint}" + (" or None" if optional else "")
        )
    return value


def choice(field: str, value: Any, known: Sequence[str]) -> str:
    """``value`` if it is one of ``known``."""
    if not isinstance(value, str) or value not in known:
        raise UnknownNameError(field, str(value), tuple(known))
    return value


def per_joint(field: str, value: ArrayLike, n: int, *, positive: bool = True) -> Vector:
    """Return ``value`` as a float vector of length ``n`` (a scalar is broadcast).

    Raises:
        InvalidParameterError: Wrong length, non-finite entries, or (when ``positive``)
            entries that are not strictly positive.
    """
    count("n", n)  # the joint count: numpy would say "negative dimensions" or return nothing
    try:
        given = np.asarray(value)
        # true/false would be 1/0, a complex number its real part, text the number it spells
        numeric = given.dtype.kind not in "bcUSV" and not (
            given.dtype.kind == "O" and any(isinstance(x, bool) for x in given.flat)
        )
        arr = given.astype(float) if numeric else None
    except (TypeError, ValueError):
        arr = None
    if arr is None:
        raise InvalidParameterError(field, value, f"a number or {n} numbers (one per joint)")
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise InvalidParameterError(field, value, f"a scalar or {n} values (one per joint)")
    if not np.all(np.isfinite(arr)):
        raise InvalidParameterError(field, value, "finite")
    if positive and not np.all(arr > 0.0):
        raise InvalidParameterError(field, value, "strictly positive")
    return arr


def count(field: str, value: Any) -> int:
    """A size (joints, terms, samples): a whole number >= 1."""
    return integer(field, value, minimum=1)


def steps_per_period(period: float, dt: float) -> int:
    """Number of physics steps in a control period, which must be a whole multiple of ``dt``."""
    ratio = period / dt
    if not math.isfinite(ratio) or ratio > MAX_STEPS:
        raise InvalidParameterError(
            "control_dt", period, f"a whole multiple of dt = {dt:g} s, at most {MAX_STEPS:.3g} of them"
        )
    k = round(ratio)
    if k < 1 or abs(ratio - k) > MULTIPLE_TOLERANCE * max(1.0, ratio):
        raise InvalidParameterError("control_dt", period, f"a whole multiple of dt = {dt:g} s")
    return k


def step_count(duration: float, dt: float, *, minimum: int = 10, name: str = "dt") -> int:
    """Number of steps of ``dt`` in ``duration``, between ``minimum`` and :data:`MAX_STEPS`.

    Args:
        duration: The run's length [s].
        dt: The step [s], called ``name`` in the messages (``control_dt`` for control periods).
        minimum: Fewest steps a run may have.

    Raises:
        InvalidParameterError: The run would be degenerate (too few steps to measure
            anything) or too long to log in memory; the message gives the numbers.
    """
    duration, dt = positive_float("duration", duration), positive_float(name, dt)
    ratio = duration / dt
    if not math.isfinite(ratio) or ratio > MAX_STEPS + 0.5:
        raise InvalidParameterError(
            "duration",
            duration,
            f"at most {MAX_STEPS:.3g} steps of {name} = {dt:g} s, that is {MAX_STEPS * dt:.3g} s "
            f"({duration:g} s makes {ratio:.3g} steps)",
        )
    steps = round(ratio)
    if steps < minimum:
        raise InvalidParameterError(
            "duration",
            duration,
            f"at least {minimum} steps of {name} = {dt:g} s, that is {minimum * dt:.3g} s "
            f"({duration:g} s makes {steps} step{'' if steps == 1 else 's'})",
        )
    return steps


def text(field: str, value: Any) -> str:
    """``value`` if it is a non-empty string (a name or a path)."""
    if not isinstance(value, str) or not value.strip():
        raise InvalidParameterError(field, value, "a non-empty name")
    return value


def number_range(
    field: str, value: Any, *, minimum: float | None = None, maximum: float | None = None
) -> tuple[float, float]:
    """``value`` as ``(low, high)`` with low <= high, each finite and within the bounds."""
    if isinstance(value, str | bytes) or not isinstance(value, list | tuple | np.ndarray) or len(value) != 2:
        raise InvalidParameterError(field, value, "[low, high]")
    low, high = (number(field, v, minimum=minimum, maximum=maximum) for v in value)
    if high < low:
        raise InvalidParameterError(field, value, "[low, high] with low <= high")
    return low, high
