"""Tests of afsmc.analysis.metrics on hand-built results with known closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import InvalidParameterError, SimulationResult, compute_metrics
from afsmc.analysis.metrics import (
    high_frequency_fraction,
    iae,
    ise,
    itae,
    per_sample_sums,
    total_variation_rate,
)


def make_result(t: np.ndarray, e: np.ndarray, tau: np.ndarray | None = None) -> SimulationResult:
    """A result with the given time, error and torque; the other signals are zero."""
    n = e.shape[1]
    zeros = np.zeros((t.size, n))
    return SimulationResult(
        t=t, q=zeros, dq=zeros, q_d=e.copy(), dq_d=zeros, e=e, s=zeros,
        tau=zeros if tau is None else tau, gain=zeros, u_r=zeros if tau is None else tau,
    )  # fmt: skip


def test_constant_error_indices() -> None:
    """For e = c on [0, T]: IAE = |c| T, ITAE = |c| T²/2, ISE = c² T."""
    T, c = 2.0, np.array([0.5, -0.25, 3.0])
    t = np.linspace(0.0, T, 2001)
    result = make_result(t, np.tile(c, (t.size, 1)))
    np.testing.assert_allclose(iae(result), np.abs(c) * T, rtol=1e-12)
    np.testing.assert_allclose(itae(result), np.abs(c) * T**2 / 2, rtol=1e-12)
    np.testing.assert_allclose(ise(result), c**2 * T, rtol=1e-12)


def test_ramp_error_indices() -> None:
    """For e = ±t on [0, T]: IAE = T²/2, ITAE = T³/3, ISE = T³/3 (trapezoid error below 1e-6)."""
    T = 3.0
    t = np.linspace(0.0, T, 30001)
    result = make_result(t, np.stack([t, -t, 2 * t], axis=1))
    np.testing.assert_allclose(iae(result), np.array([1, 1, 2]) * T**2 / 2, rtol=1e-12)
    np.testing.assert_allclose(itae(result), np.array([1, 1, 2]) * T**3 / 3, rtol=1e-6)
    np.testing.assert_allclose(ise(result), np.array([1, 1, 4]) * T**3 / 3, rtol=1e-6)


def test_per_sample_sums_take_every_kth_sample() -> None:
    """With dt = 1e-4 and sample time 1e-3, the sums run over every 10th sample, with no dt."""
    rng = np.random.default_rng(9)
    t = np.arange(20001) * 1e-4
    e = rng.normal(size=(t.size, 3))
    result = make_result(t, e)
    iae_k, itae_k = per_sample_sums(result, sample_time=1e-3)
    np.testing.assert_allclose(iae_k, np.abs(e[::10]).sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(itae_k, (t[::10, None] * np.abs(e[::10])).sum(axis=0), rtol=1e-12)


def test_per_sample_sums_closed_form() -> None:
    """For e = t sampled every T on [0, N T]: Σ|e| = T N(N+1)/2 and Σ t|e| = T² N(N+1)(2N+1)/6."""
    dt, T, N = 1e-4, 1e-3, 2000
    t = np.arange(N * 10 + 1) * dt
    result = make_result(t, t[:, None])
    iae_k, itae_k = per_sample_sums(result, sample_time=T)
    assert iae_k[0] == pytest.approx(T * N * (N + 1) / 2, rel=1e-9)
    assert itae_k[0] == pytest.approx(T**2 * N * (N + 1) * (2 * N + 1) / 6, rel=1e-9)


def test_per_sample_sums_reject_bad_sample_time() -> None:
    """A non-positive sample time raises InvalidParameterError naming it."""
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(InvalidParameterError, match=r"^sample_time must be"):
        per_sample_sums(make_result(t, np.zeros((11, 3))), sample_time=0.0)


def test_chattering_of_square_wave() -> None:
    """A square-wave torque ±A with n flips over duration D has total variation rate n · 2A / D."""
    dt, D, half_period_steps = 1e-4, 1.0, 250
    t = np.arange(round(D / dt) + 1) * dt
    amplitude = np.array([10.0, 200.0, 3.0])
    phase = (np.arange(t.size) // half_period_steps) % 2
    tau = np.where(phase[:, None] == 0, 1.0, -1.0) * amplitude
    flips = int(np.count_nonzero(np.diff(phase)))
    assert flips == 40
    result = make_result(t, np.zeros((t.size, 3)), tau)
    np.testing.assert_allclose(total_variation_rate(result), flips * 2 * amplitude / D, rtol=1e-12)


def test_constant_torque_does_not_chatter() -> None:
    """A constant torque has zero total variation and zero high-frequency power."""
    t = np.arange(1001) * 1e-3
    result = make_result(t, np.zeros((t.size, 3)), np.full((t.size, 3), 42.0))
    np.testing.assert_array_equal(total_variation_rate(result), np.zeros(3))
    np.testing.assert_array_equal(high_frequency_fraction(result), np.zeros(3))


def test_high_frequency_fraction_of_sines() -> None:
    """A 500 Hz sine has almost all its power above 50 Hz, a 2 Hz sine almost none."""
    t = np.arange(10000) * 1e-4  # 1 s, whole periods of both sines
    fast = np.sin(2 * np.pi * 500.0 * t)
    slow = np.sin(2 * np.pi * 2.0 * t)
    tau = np.stack([fast, slow, 100.0 + 5.0 * slow], axis=1)
    fraction = high_frequency_fraction(make_result(t, np.zeros((t.size, 3)), tau), cutoff=50.0)
    assert fraction[0] > 0.99
    assert fraction[1] < 0.01
    assert fraction[2] < 0.01


def test_compute_metrics_bundles_the_indices() -> None:
    """compute_metrics bundles the module's indices, plus the max error and the RMS torque."""
    rng = np.random.default_rng(4)
    t = np.arange(5001) * 1e-4
    e, tau = rng.normal(size=(t.size, 3)), rng.normal(size=(t.size, 3))
    result = make_result(t, e, tau)
    metrics = compute_metrics(result)
    # one compiled pass sums in step order, the functions pairwise: equal to rounding
    np.testing.assert_allclose(metrics.iae, iae(result), rtol=1e-13)
    np.testing.assert_allclose(metrics.itae, itae(result), rtol=1e-13)
    np.testing.assert_allclose(metrics.ise, ise(result), rtol=1e-13)
    np.testing.assert_allclose(metrics.iae_paper, per_sample_sums(result)[0], rtol=1e-13)
    np.testing.assert_allclose(metrics.max_abs_error, np.abs(e).max(axis=0))
    np.testing.assert_allclose(metrics.rms_torque, np.sqrt(np.mean(tau**2, axis=0)))
    assert set(metrics.to_dict()) >= {"iae", "itae", "chattering", "high_frequency_fraction"}


def test_metrics_of_what_is_not_a_result_name_the_argument() -> None:
    """compute_metrics(plan), a mistake of order: one InvalidParameterError naming ``result`` and what
    it was given (an AttributeError on ``t`` before)."""
    from afsmc import RobotModel

    with pytest.raises(InvalidParameterError, match=r"result must be a SimulationResult .*'RobotModel'"):
        compute_metrics(RobotModel.planar_arm())  # type: ignore[arg-type]
