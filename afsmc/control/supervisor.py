"""The supervisory fuzzy system of section V: it sets the reaching gain K_f of each joint online."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import non_negative_float, per_joint, positive_float
from afsmc.fuzzy import TwoInputSystem, supervisor


class GainSupervisor:
    """K_f,j = K_low,j + (K_high,j − K_low,j) · SUP(e_j / E_j, y_j), low-pass filtered.

    The second input ``y`` is the error rate ė_j / Ė_j (the paper's Table 2: large errors
    raise the gain, large error rates lower it), or, with ``chattering_scale``, the reaching
    torque's chattering c_j / C_j: c is the low-passed rate of change |Δu_r| / h of the
    reaching torque this supervisor's gains produced (:meth:`observe`). The fuzzy system
    works on normalized inputs in [-1, 1]² and gives a normalized gain in [0, 1], so each
    joint has its own input scales and its own gain range. The gain then passes a
    first-order low-pass of time constant ``filter_time``, so that the supervisor cannot
    close a fast loop through its inputs (ė responds within one sample to the torque it sets).

    Args:
        error_scale: E, the error mapped to the edge of the e universe [rad], one or per joint.
        error_rate_scale: Ė, likewise for ė [rad/s].
        gain_range: (K_low, K_high) [N·m], each one or one per joint.
        n: Number of joints.
        filter_time: Time constant of the gain's low-pass [s]; 0 switches it off.
        system: Normalized fuzzy system, inputs on [-1, 1]², output on [0, 1]; defaults to
            the paper's Table 2.
        chattering_scale: C, the chattering mapped to the edge of the second universe
            [N·m/s], one or per joint; ``None``: the second input is ė.
        chattering_filter_time: Time constant of the chattering's low-pass [s] (> 0).
    """

    def __init__(
        self,
        error_scale: ArrayLike,
        error_rate_scale: ArrayLike,
        gain_range: tuple[ArrayLike, ArrayLike],
        n: int,
        filter_time: float = 0.0,
        system: TwoInputSystem | None = None,
        chattering_scale: ArrayLike | None = None,
        chattering_filter_time: float = 1e-2,
    ) -> None:
        self.error_scale = per_joint("error_scale", error_scale, n)
        self.error_rate_scale = per_joint("error_rate_scale", error_rate_scale, n)
        if isinstance(gain_range, str | bytes) or not hasattr(gain_range, "__len__") or len(gain_range) != 2:
            raise InvalidParameterError("gain_range", gain_range, "(low, high)")
        low = per_joint("gain_range low", gain_range[0], n, positive=False)
        high = per_joint("gain_range high", gain_range[1], n)
        if np.any(low < 0.0) or np.any(high <= low):
            raise InvalidParameterError("gain_range", gain_range, "(low, high) with 0 <= low < high")
        self.gain_low, self.gain_high = low, high
        self.filter_time = non_negative_float("filter_time", filter_time)
        self.system = system if system is not None else supervisor(1.0, 0.0, 1.0)
        self.chattering_scale = (
            None if chattering_scale is None else per_joint("chattering_scale", chattering_scale, n)
        )
        self.chattering_filter_time = positive_float("chattering_filter_time", chattering_filter_time)
        self._inv_e = 1.0 / self.error_scale
        self._inv_de = 1.0 / self.error_rate_scale
        self._inv_c = None if self.chattering_scale is None else 1.0 / self.chattering_scale
        self._span = high - low
        self._gain: Vector | None = None
        self._last_t = 0.0
        self._step = 0.0
        self._chattering = np.zeros(n)
        self._last_u: Vector | None = None

    @property
    def gain_range(self) -> tuple[Vector, Vector]:
        """Smallest and largest gain the supervisor can output, per joint [N·m]."""
        return self.gain_low.copy(), self.gain_high.copy()

    @property
    def chattering(self) -> Vector:
        """c, the low-passed rate of change of the reaching torque so far, per joint [N·m/s]."""
        return self._chattering.copy()

    def reset(self) -> None:
        """Forget the filtered gain and the chattering (the next call starts from the supervisor's output)."""
        self._gain = None
        self._chattering = np.zeros_like(self._chattering)
        self._last_u = None

    def __call__(self, t: float, e: Vector, de: Vector) -> Vector:
        """Gain K_f for each joint at time ``t`` [N·m]; inputs beyond the universe are clamped."""
        second = de * self._inv_de if self._inv_c is None else self._chattering * self._inv_c
        target = self.gain_low + self._span * self.system.evaluate_each(e * self._inv_e, second)
        h = t - self._last_t
        if self._gain is None or self.filter_time == 0.0:
            self._gain = target
        else:
            self._gain = self._gain + (h / (self.filter_time + h)) * (target - self._gain)
        self._step = h if self._last_u is not None else 0.0
        self._last_t = t
        return self._gain.copy()

    def observe(self, u_r: Vector) -> None:
        """Take the reaching torque the last gain produced [N·m] into the chattering c, if it is an input."""
        if self._inv_c is None:
            return
        h = self._step
        if self._last_u is not None and h > 0.0:
            rate = np.abs(u_r - self._last_u) / h
            self._chattering = self._chattering + (h / (self.chattering_filter_time + h)) * (
                rate - self._chattering
            )
        self._last_u = u_r.copy()
