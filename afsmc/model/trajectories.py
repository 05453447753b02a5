"""Desired joint trajectories: each returns (q_d, q̇_d, q̈_d) with analytic derivatives."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NoReturn, Protocol

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import count, number, per_joint, positive_float

Reference = tuple[Vector, Vector, Vector]


class Trajectory(Protocol):
    """Anything that maps a time [s] to desired position, velocity and acceleration."""

    def __call__(self, t: float) -> Reference: ...


class CosineTrajectory:
    """q_d = offset + amplitude · cos(ω t) per joint: the paper's tracking task (ω = π rad/s).

    Args:
        n: Number of joints.
        amplitude: Amplitude [rad], scalar or per joint.
        omega: Angular frequency ω [rad/s].
        offset: Centre of the motion [rad], scalar or per joint.
    """

    def __init__(
        self, n: int, amplitude: ArrayLike = 1.0, omega: float = math.pi, offset: ArrayLike = 0.0
    ) -> None:
        self.amplitude = per_joint("amplitude", amplitude, n, positive=False)
        self.offset = per_joint("offset", offset, n, positive=False)
        self.omega = positive_float("omega", omega)

    def __call__(self, t: float) -> Reference:
        w = self.omega
        c = math.cos(w * t)
        a = self.amplitude
        return self.offset + a * c, a * (-w * math.sin(w * t)), a * (-w * w * c)

    def sample(self, times: Vector) -> Reference:
        """What ``__call__`` gives at each time, arrays [time, joint], bit for bit."""
        w = self.omega
        phases = (w * times).tolist()  # w t as __call__ rounds it; math's cos and sin as it takes them
        c = np.fromiter(map(math.cos, phases), float, len(phases))
        rate = -w * np.fromiter(map(math.sin, phases), float, len(phases))
        return _outer(self.offset, self.amplitude, c, rate, -w * w * c)


class TanhPickPlace:
    """q_d = offset + amplitude · tanh(k cos(ω t)): the paper's pick-and-place task.

    The paper's q_d = 2 + (-1 + tanh(10 cos(0.25 t))) is offset 1, amplitude 1, k = 10,
    ω = 0.25 rad/s: dwell near 2 rad, a fast move to about 0 rad around t = 2π, dwell, return.

    Args:
        n: Number of joints.
        amplitude: Amplitude [rad], scalar or per joint.
        offset: Centre of the motion [rad], scalar or per joint.
        sharpness: k, how abrupt the move is [-].
        omega: Angular frequency ω [rad/s].
    """

    def __init__(
        self,
        n: int,
        amplitude: ArrayLike = 1.0,
        offset: ArrayLike = 1.0,
        sharpness: float = 10.0,
        omega: float = 0.25,
    ) -> None:
        self.amplitude = per_joint("amplitude", amplitude, n, positive=False)
        self.offset = per_joint("offset", offset, n, positive=False)
        self.sharpness = positive_float("sharpness", sharpness)
        self.omega = positive_float("omega", omega)

    def __call__(self, t: float) -> Reference:
        th, rate, acceleration = _tanh_cosine(self.sharpness, self.omega, t)
        a = self.amplitude
        return self.offset + a * th, a * rate, a * acceleration

    def sample(self, times: Vector) -> Reference:
        """What ``__call__`` gives at each time, arrays [time, joint], bit for bit."""
        th, rate, acceleration = np.array(
            [_tanh_cosine(self.sharpness, self.omega, t) for t in times.tolist()]
        ).T
        return _outer(self.offset, self.amplitude, th, rate, acceleration)


def _tanh_cosine(k: float, w: float, t: float) -> tuple[float, float, float]:
    """tanh(k cos(ω t)) and its first two time derivatives."""
    c, s = math.cos(w * t), math.sin(w * t)
    th = math.tanh(k * c)
    sech2 = 1.0 - th * th
    x_dot = -k * w * s  # d/dt of k cos(w t)
    x_ddot = -k * w * w * c
    return th, sech2 * x_dot, sech2 * x_ddot - 2.0 * th * sech2 * x_dot * x_dot


class QuinticTrajectory:
    """Rest-to-rest quintic from ``start`` to ``goal`` over ``duration``, then holds the goal.

    Args:
        start: Initial configuration [rad].
        goal: Final configuration [rad].
        duration: Time of the move [s].
        t0: Start time of the move [s]; before it the start is held.
    """

    def __init__(self, start: ArrayLike, goal: ArrayLike, duration: float, t0: float = 0.0) -> None:
        n = np.asarray(start).size
        self.start = per_joint("start", start, n, positive=False)
        self.goal = per_joint("goal", goal, n, positive=False)
        self.duration = positive_float("duration", duration)
        self.t0 = number("t0", t0)

    def __call__(self, t: float) -> Reference:
        T = self.duration
        r = min(max((t - self.t0) / T, 0.0), 1.0)
        p = r**3 * (10.0 - 15.0 * r + 6.0 * r * r)
        dp = 30.0 * r * r * (1.0 - r) ** 2 / T
        ddp = 60.0 * r * (1.0 - r) * (1.0 - 2.0 * r) / (T * T)
        delta = self.goal - self.start
        return self.start + delta * p, delta * dp, delta * ddp


class CallableTrajectory:
    """Wrap a user function ``t -> (q_d, q̇_d, q̈_d)``, whose every answer is checked: three arrays
    of ``n`` finite values (a wrong one is named with its time, not met later as a broadcast error
    or a run that diverges). The check costs a few µs a call, beside the function's own."""

    def __init__(self, function: Callable[[float], tuple[ArrayLike, ArrayLike, ArrayLike]], n: int) -> None:
        if not callable(function):
            raise InvalidParameterError("function", function, "a function t -> (q_d, dq_d, ddq_d)")
        self.n = count("n", n)
        self.function = function
        self._shape = (self.n,)
        self(0.0)

    def __call__(self, t: float) -> Reference:
        out = _triple(self.function(t))
        try:
            q, dq, ddq = (np.asarray(v, dtype=float) for v in out)
        except (TypeError, ValueError):
            self._refuse(out, t)
        shape = self._shape
        # a sum is finite when its terms are (or overflows: values beyond 1e300 are refused too)
        if (
            q.shape != shape
            or dq.shape != shape
            or ddq.shape != shape
            or not math.isfinite(q.sum() + dq.sum() + ddq.sum())
        ):
            self._refuse(out, t)
        return q, dq, ddq

    def _refuse(self, out: tuple[ArrayLike, ArrayLike, ArrayLike], t: float) -> NoReturn:
        """Raise for the first of ``out`` that is not ``n`` finite values."""
        for name, value in zip(("q_d", "dq_d", "ddq_d"), out, strict=True):
            try:
                array = np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                array = np.full(0, np.nan)  # not numbers
            if array.shape != self._shape or not np.all(np.isfinite(array)):
                raise InvalidParameterError(
                    f"trajectory {name}", value, f"{self.n} finite values at t = {t:g} s"
                )
        raise InvalidParameterError("trajectory", out, f"values whose sum is finite at t = {t:g} s")  # 1e308s


def _triple(out: object) -> tuple[ArrayLike, ArrayLike, ArrayLike]:
    """A trajectory's answer, refused unless it is the triple (q_d, q̇_d, q̈_d)."""
    if not (isinstance(out, tuple) and len(out) == 3):
        raise InvalidParameterError("trajectory", out, "a function returning (q_d, dq_d, ddq_d)")
    return out


def check_trajectory(trajectory: object, nq: int, nv: int, robot: str) -> None:
    """Raise unless ``trajectory`` is a function of t whose (q_d, q̇_d, q̈_d) at t = 0 have ``nq``,
    ``nv`` and ``nv`` values (those of the robot named ``robot``).

    Raises:
        InvalidParameterError: Naming the first that is not (``trajectory q_d``, ...) and its shape.
    """
    if not callable(trajectory):
        raise InvalidParameterError("trajectory", trajectory, "a function t -> (q_d, dq_d, ddq_d)")
    start = _triple(trajectory(0.0))
    for name, value, size in zip(("q_d", "dq_d", "ddq_d"), start, (nq, nv, nv), strict=True):
        if np.shape(value) != (size,):
            raise InvalidParameterError(
                f"trajectory {name}", np.shape(value), f"of shape ({size},) on {robot}"
            )


def _outer(offset: Vector, amplitude: Vector, m: Vector, dm: Vector, ddm: Vector) -> Reference:
    """offset + amplitude · m(t), amplitude · ṁ(t), amplitude · m̈(t) at every time, [time, joint]."""
    return offset + amplitude * m[:, None], amplitude * dm[:, None], amplitude * ddm[:, None]


def sample(trajectory: Trajectory, times: ArrayLike) -> Reference:
    """Evaluate a trajectory at many times; arrays indexed [time, joint].

    A trajectory with a ``sample(times)`` method of its own (the analytic ones here and
    :class:`~afsmc.model.fitted_motion.AroundHome`) gives the same numbers, bit for bit,
    without a Python call per time.
    """
    times = np.asarray(times, dtype=float)
    own = getattr(trajectory, "sample", None)
    if own is not None and times.ndim == 1 and times.size:
        return own(times)  # type: ignore[no-any-return]
    rows = [trajectory(float(t)) for t in times]
    return tuple(np.array([row[k] for row in rows]) for k in range(3))  # type: ignore[return-value]
