"""Unmodelled effects of the paper's plant (section VI): joint friction and the torque disturbance.

Both take one value per joint or one for all. A value left at ``None`` is the paper's (5 N·m
friction terms, a 92 N·m peak disturbance), unless a design sizes it from the robot's effort
limits (:func:`afsmc.design.sizing.design`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import non_negative_float, one_or_per_joint

#: The paper's viscous and Coulomb friction coefficients [N·m·s/rad, N·m].
PAPER_FRICTION = 5.0
#: Peak of the paper's disturbance: the sum of its amplitudes, 20 + 2 + 30 + 20 + 20 [N·m] (an upper
#: bound; the two sines never crest together, and the signal reaches 89.1 N·m).
PAPER_PEAK = 92.0

Amount = float | tuple[float, ...] | None


def _joints(*amounts: Amount) -> int | None:
    """The per-joint length of the amounts (they must agree), ``None`` if all are scalars."""
    sizes = {len(a) for a in amounts if isinstance(a, tuple)}
    if len(sizes) > 1:
        raise InvalidParameterError("friction", amounts, "per-joint values of one length")
    return sizes.pop() if sizes else None


@dataclass(frozen=True)
class Friction:
    """F_d q̇ + F_s sign(q̇) per joint (paper: f_d = 5 N·m·s/rad, f_s = 5 N·m on every joint).

    Attributes:
        viscous: Viscous coefficient f_d [N·m·s/rad], one or one per joint; ``None`` is the
            paper's (or the design's).
        coulomb: Coulomb (static) level f_s [N·m], one or one per joint; ``None`` likewise.
        scale: Factor on both terms; 0 switches friction off.
    """

    viscous: Amount = None
    coulomb: Amount = None
    scale: float = 1.0
    _terms: tuple[Vector, Vector] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("viscous", "coulomb"):
            object.__setattr__(
                self, name, one_or_per_joint(f"friction.{name}", getattr(self, name), minimum=0.0)
            )
        object.__setattr__(self, "scale", non_negative_float("friction.scale", self.scale))
        _joints(self.viscous, self.coulomb)
        viscous = PAPER_FRICTION if self.viscous is None else self.viscous
        coulomb = PAPER_FRICTION if self.coulomb is None else self.coulomb
        terms = (self.scale * np.asarray(viscous, dtype=float), self.scale * np.asarray(coulomb, dtype=float))
        object.__setattr__(self, "_terms", terms)

    @property
    def joints(self) -> int | None:
        """Number of per-joint values, ``None`` when one value is for every joint."""
        return _joints(self.viscous, self.coulomb)

    @property
    def coefficients(self) -> tuple[Vector, Vector]:
        """(f_d, f_s) with the scale applied, each one value or one per joint [N·m·s/rad, N·m]."""
        return self._terms

    def torque(self, dq: Vector) -> Vector:
        """Friction torque opposing the motion, to be subtracted from τ [N·m]."""
        viscous, coulomb = self._terms
        return viscous * dq + coulomb * np.sign(dq)

    def bound(self, speed: Vector) -> Vector:
        """Largest friction torque at joint speeds up to ``speed`` [N·m], per joint."""
        viscous, coulomb = self._terms
        return np.asarray(viscous * np.abs(speed) + coulomb, dtype=float)

    def describe(self) -> str:
        """One line for reports."""
        viscous, coulomb = self._terms
        if not (np.any(viscous) or np.any(coulomb)):
            return "no friction"
        return f"friction {_text(viscous)} q̇ + {_text(coulomb)} sign(q̇) N·m"


#: The paper's shape by parts: its constant [N·m], its sines (amplitude [N·m], frequency
#: [rad/s], time of zero phase [s]) and its steps (height [N·m], time [s]).
SHAPE_CONSTANT = 20.0
SHAPE_SINES = ((2.0, 20.0, 1.0), (30.0, 10.0, 0.5))
SHAPE_STEPS = ((20.0, 0.5), (20.0, 1.0))


def paper_disturbance_shape(t: float) -> float:
    """20 + 2 sin(20(t−1)) + 30 sin(10(t−0.5)) + 20 u(t−0.5) + 20 u(t−1) [N·m] (the parts above)."""
    steps = 0.0
    for height, time in SHAPE_STEPS:
        steps += height if t >= time else 0.0
    value = SHAPE_CONSTANT
    for amplitude, frequency, time in SHAPE_SINES:
        value += amplitude * math.sin(frequency * (t - time))
    return value + steps


def paper_disturbance_shapes(times: np.ndarray) -> np.ndarray:
    """:func:`paper_disturbance_shape` at every one of ``times`` [N·m], by the same operations in the
    same order (so to the same digits)."""
    steps = np.zeros_like(times)
    for height, time in SHAPE_STEPS:
        steps += np.where(times >= time, height, 0.0)
    value = np.full_like(times, SHAPE_CONSTANT)
    for amplitude, frequency, time in SHAPE_SINES:
        value += amplitude * np.sin(frequency * (times - time))
    return np.asarray(value + steps, dtype=float)


@dataclass(frozen=True)
class PaperDisturbance:
    """The paper's τ_d(t) on every joint, scaled so that its peak is ``peak`` [N·m].

    .. math:: \\tau_d(t) = \\frac{\\text{peak}}{92}\\,\\big(20 + 2\\sin 20(t-1) + 30\\sin 10(t-0.5)
              + 20\\,u(t-0.5) + 20\\,u(t-1)\\big)

    The disturbance enters eq. 1 on the left-hand side, so it opposes τ.

    Attributes:
        scale: Factor on the whole signal; 0 switches it off.
        peak: Peak of the signal per joint [N·m], one or one per joint; ``None`` is the
            paper's 92 N·m (or the design's).
        delay: The signal runs this much later, τ_d(t − delay) [s]: its steps and the phases
            of its sines move together.
    """

    scale: float = 1.0
    peak: Amount = None
    delay: float = 0.0
    _weight: float | Vector = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "scale", non_negative_float("disturbance.scale", self.scale))
        object.__setattr__(self, "delay", non_negative_float("disturbance.delay", self.delay))
        object.__setattr__(self, "peak", one_or_per_joint("disturbance.peak", self.peak, minimum=0.0))
        peak = PAPER_PEAK if self.peak is None else np.asarray(self.peak, dtype=float)
        weight = self.scale * peak / PAPER_PEAK
        object.__setattr__(self, "_weight", float(weight) if np.ndim(weight) == 0 else weight)

    @property
    def joints(self) -> int | None:
        """Number of per-joint values, ``None`` when one value is for every joint."""
        return _joints(self.peak)

    @property
    def weight(self) -> float | Vector:
        """The factor on the paper's signal: scale · peak / 92, one or one per joint [-]."""
        return self._weight

    def value(self, t: float) -> float | Vector:
        """τ_d(t) [N·m]: one value for all joints, or one per joint when ``peak`` is per joint."""
        return self._weight * paper_disturbance_shape(t - self.delay)

    def sample(self, times: ArrayLike, n: int) -> Vector:
        """What :meth:`value` gives at each time, on ``n`` joints: [time, joint], bit for bit [N·m]."""
        shape = paper_disturbance_shapes(np.asarray(times, dtype=float) - self.delay)
        return np.broadcast_to(shape[:, None] * self._weight, (shape.size, n))

    def bound(self) -> float | Vector:
        """Largest |τ_d| over time [N·m] (its peak times its scale)."""
        return self._weight * PAPER_PEAK

    def describe(self) -> str:
        """One line for reports."""
        peak = self.bound()
        if not np.any(peak):
            return "no disturbance"
        late = f", {self.delay:g} s late" if self.delay else ""
        return f"paper disturbance, peak {_text(peak)} N·m{late}"


def _text(value: float | Vector) -> str:
    """A number, or per-joint numbers in brackets, for one-line descriptions."""
    values = np.atleast_1d(np.asarray(value, dtype=float))
    if values.size == 1 or np.all(values == values[0]):
        return f"{values[0]:.3g}"
    return "[" + ", ".join(f"{v:.3g}" for v in values) + "]"
