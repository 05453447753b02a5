"""Tests of afsmc.control.sliding_surface: the PID surface, its integral state and its filtered rate."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import InvalidParameterError, PIDSlidingSurface, SurfaceGains

KP = np.array([300.0, 20.0, 7.0])
KI = np.array([250.0, 15.0, 3.0])
KD = np.array([20.0, 5.0, 2.0])


def make_surface(rate_filter_time: float = 2e-3) -> PIDSlidingSurface:
    """A surface with distinct gains on each joint."""
    return PIDSlidingSurface(SurfaceGains.create(KP, KI, KD, 3), rate_filter_time)


def test_first_update_has_no_integral() -> None:
    """The first update after construction gives s = K_p e + K_d ė and ṡ = 0."""
    surface = make_surface()
    e, de = np.array([0.1, -0.2, 0.3]), np.array([1.0, 2.0, -3.0])
    s, rate = surface.update(0.0, e, de)
    np.testing.assert_allclose(s, KP * e + KD * de, rtol=1e-15)
    np.testing.assert_array_equal(rate, np.zeros(3))
    np.testing.assert_array_equal(surface.integral, np.zeros(3))


def test_integral_accumulates_error_times_step() -> None:
    """The integral is Σ e_k (t_k − t_{k−1}) over the updates after the first, and enters s with K_i."""
    surface = make_surface()
    times = [0.0, 0.1, 0.3, 0.35, 0.6]
    errors = [
        np.array([1.0, 2.0, 3.0]),
        np.array([0.5, -1.0, 2.0]),
        np.array([-0.25, 0.0, 1.0]),
        np.array([2.0, 4.0, -8.0]),
        np.array([0.1, 0.2, 0.3]),
    ]
    de = np.array([0.01, -0.02, 0.03])
    # By hand: 0.1*e1 + 0.2*e2 + 0.05*e3 + 0.25*e4.
    expected = [
        np.zeros(3),
        np.array([0.05, -0.1, 0.2]),
        np.array([0.0, -0.1, 0.4]),
        np.array([0.1, 0.1, 0.0]),
        np.array([0.125, 0.15, 0.075]),
    ]
    for t, e, integral in zip(times, errors, expected, strict=True):
        s, _ = surface.update(t, e, de)
        np.testing.assert_allclose(surface.integral, integral, atol=1e-15)
        np.testing.assert_allclose(s, KP * e + KI * integral + KD * de, atol=1e-12)


def test_reset_clears_state() -> None:
    """After reset the surface is as new: zero integral and rate, and a first update without integral."""
    surface = make_surface()
    rng = np.random.default_rng(3)
    for k in range(20):
        surface.update(1e-3 * k, rng.normal(size=3), rng.normal(size=3))
    assert np.any(surface.integral != 0.0) and np.any(surface.rate != 0.0)
    surface.reset()
    np.testing.assert_array_equal(surface.integral, np.zeros(3))
    np.testing.assert_array_equal(surface.rate, np.zeros(3))
    e, de = np.array([0.3, 0.2, 0.1]), np.array([-1.0, 0.0, 1.0])
    s, rate = surface.update(5.0, e, de)
    np.testing.assert_allclose(s, KP * e + KD * de, rtol=1e-15)
    np.testing.assert_array_equal(rate, np.zeros(3))


def test_filtered_rate_converges_to_slope() -> None:
    """For s growing linearly in time (e = 0, ė = b t) the rate estimate tends to the slope K_d b."""
    surface = make_surface(rate_filter_time=2e-3)
    b = np.array([2.0, -1.0, 0.5])
    h = 1e-3
    for k in range(200):
        t = k * h
        _, rate = surface.update(t, np.zeros(3), b * t)
    np.testing.assert_allclose(rate, KD * b, rtol=1e-9)


def test_filtered_rate_is_first_order_lag() -> None:
    """Each update moves the rate toward the raw difference by h / (T_f + h), a first-order lag."""
    tf, h = 2e-3, 1e-3
    surface = make_surface(rate_filter_time=tf)
    b = np.array([1.0, 1.0, 1.0])
    surface.update(0.0, np.zeros(3), np.zeros(3))
    _, rate = surface.update(h, np.zeros(3), b * h)
    np.testing.assert_allclose(rate, (h / (tf + h)) * KD * b, rtol=1e-12)


def test_gains_broadcast_scalars() -> None:
    """Scalar gains are broadcast to every joint."""
    gains = SurfaceGains.create(300, 250, 20, 3)
    np.testing.assert_array_equal(gains.kp, [300.0] * 3)
    assert gains.n == 3


@pytest.mark.parametrize("field", ["kp", "ki", "kd"])
def test_bad_gains_raise(field: str) -> None:
    """A non-positive or wrongly sized gain raises InvalidParameterError naming it."""
    good = {"kp": 300.0, "ki": 250.0, "kd": 20.0}
    for bad in (0.0, -1.0, [1.0, 2.0], np.nan):
        with pytest.raises(InvalidParameterError, match=rf"^{field} must be") as info:
            SurfaceGains.create(**{**good, field: bad}, n=3)
        assert info.value.field == field


def test_bad_rate_filter_time_raises() -> None:
    """A non-positive rate filter time constant raises InvalidParameterError naming it."""
    with pytest.raises(InvalidParameterError, match=r"^rate_filter_time must be"):
        make_surface(rate_filter_time=0.0)
