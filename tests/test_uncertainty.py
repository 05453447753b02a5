"""Tests of afsmc.model.uncertainty: the paper's friction and torque disturbance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afsmc import Friction, InvalidParameterError, PaperDisturbance


def paper_disturbance(t: float) -> float:
    """τ_d(t) = 20 + 2 sin(20(t−1)) + 30 sin(10(t−0.5)) + 20 u(t−0.5) + 20 u(t−1), written out."""
    step = lambda x: 1.0 if x >= 0.0 else 0.0  # noqa: E731
    return (
        20
        + 2 * math.sin(20 * (t - 1))
        + 30 * math.sin(10 * (t - 0.5))
        + 20 * step(t - 0.5)
        + 20 * step(t - 1)
    )


def test_friction_values() -> None:
    """Friction is 5 q̇ + 5 sign(q̇) per joint with the paper's defaults."""
    dq = np.array([2.0, -0.5, 0.0])
    np.testing.assert_allclose(Friction().torque(dq), [15.0, -7.5, 0.0], rtol=1e-15)


def test_friction_opposes_motion() -> None:
    """The friction torque has the sign of q̇ (it is subtracted from τ), and is zero at rest."""
    dq = np.random.default_rng(2).uniform(-10.0, 10.0, 100)
    torque = Friction(viscous=1.5, coulomb=0.7).torque(dq)
    np.testing.assert_array_equal(np.sign(torque), np.sign(dq))
    assert np.all(np.abs(torque) >= 0.7)
    np.testing.assert_array_equal(Friction().torque(np.zeros(3)), np.zeros(3))


def test_friction_scale() -> None:
    """scale multiplies both terms; scale 0 switches friction off."""
    dq = np.array([1.0, -2.0, 3.0])
    np.testing.assert_allclose(Friction(scale=0.5).torque(dq), 0.5 * Friction().torque(dq), rtol=1e-15)
    np.testing.assert_array_equal(Friction(scale=0.0).torque(dq), np.zeros(3))


@pytest.mark.parametrize("t", [0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 3.9])
def test_disturbance_formula(t: float) -> None:
    """τ_d(t) equals the paper's formula at a few times, including the steps at 0.5 s and 1 s."""
    assert PaperDisturbance().value(t) == pytest.approx(paper_disturbance(t), rel=1e-14, abs=1e-13)


def test_disturbance_at_known_times() -> None:
    """τ_d(0.5) = 40 + 2 sin(−10) and τ_d(1) = 60 + 30 sin(5): both steps on at their instants."""
    d = PaperDisturbance()
    assert d.value(0.5) == pytest.approx(40.0 + 2.0 * math.sin(-10.0), rel=1e-14)
    assert d.value(1.0) == pytest.approx(60.0 + 30.0 * math.sin(5.0), rel=1e-14)


@pytest.mark.parametrize("t_step", [0.5, 1.0])
def test_disturbance_steps_by_20(t_step: float) -> None:
    """τ_d jumps by 20 N·m across each unit step."""
    d = PaperDisturbance()
    eps = 1e-9
    assert d.value(t_step) - d.value(t_step - eps) == pytest.approx(20.0, abs=1e-6)


def test_disturbance_scale() -> None:
    """scale multiplies the disturbance; scale 0 switches it off."""
    for t in (0.0, 0.7, 1.3):
        assert PaperDisturbance(scale=0.5).value(t) == pytest.approx(0.5 * paper_disturbance(t), rel=1e-14)
        assert PaperDisturbance(scale=0.0).value(t) == 0.0


def test_a_late_disturbance_is_the_same_signal_shifted() -> None:
    """delay d gives τ_d(t − d): its steps move to 0.5 + d and 1 + d, sample() agrees with value()."""
    late = PaperDisturbance(scale=2.0, delay=0.25)
    for t in (0.1, 0.6, 0.8, 1.3, 1.9):
        assert late.value(t) == 2.0 * PaperDisturbance().value(t - 0.25)
    assert late.value(0.75) - late.value(0.75 - 1e-9) == pytest.approx(2 * 20.0, abs=1e-5)
    np.testing.assert_array_equal(late.sample([0.1, 0.8], 2)[:, 0], [late.value(0.1), late.value(0.8)])
    assert "0.25 s late" in late.describe()


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: PaperDisturbance(delay=-0.1), "disturbance.delay"),
        (lambda: Friction(viscous=-1.0), "friction.viscous"),
        (lambda: Friction(coulomb=-0.1), "friction.coulomb"),
        (lambda: Friction(scale=-2.0), "friction.scale"),
        (lambda: Friction(viscous=math.nan), "friction.viscous"),
        (lambda: PaperDisturbance(scale=-1.0), "disturbance.scale"),
        (lambda: PaperDisturbance(scale=math.inf), "disturbance.scale"),
    ],
)
def test_bad_parameters_raise(build, field: str) -> None:  # type: ignore[no-untyped-def]
    """A negative or non-finite parameter raises InvalidParameterError naming the field."""
    refused = rf"^{field} must be a (finite )?non-negative number"  # finite: said of nan and inf
    with pytest.raises(InvalidParameterError, match=refused) as info:
        build()
    assert info.value.field == field
