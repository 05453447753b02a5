"""Tests of afsmc.control.controllers: the shared interface and each reaching law."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import (
    AdaptiveFuzzySlidingModeControl,
    BoundaryLayerSlidingModeControl,
    ComputedTorque,
    Controller,
    ControlOutput,
    CosineTrajectory,
    FuzzyReachingLaw,
    FuzzySlidingModeControl,
    GainSupervisor,
    InvalidParameterError,
    ObserverSlidingModeControl,
    RobotModel,
    SlidingModeControl,
    SuperTwistingControl,
    SurfaceGains,
    Tracking,
    equivalent_control,
)

GAINS = SurfaceGains.create(300.0, 250.0, 20.0, 3)
TRAJ = CosineTrajectory(3, amplitude=[1.0, 0.8, 0.6])
LAW = FuzzyReachingLaw(surface_scale=[5.0, 8.0, 10.0], rate_scale=[200.0, 300.0, 400.0], n=3)


def paper_supervisor(filter_time: float = 0.0) -> GainSupervisor:
    """The paper's supervisor: universes ±0.01 rad and rad/s, gains in [4000, 7500] N·m."""
    return GainSupervisor(0.01, 0.01, (4000.0, 7500.0), 3, filter_time)


def build(kind: str, robot: RobotModel, rate_filter_time: float = 2e-3, **kwargs) -> Controller:  # type: ignore[no-untyped-def]
    """One controller of each kind on the same surface and trajectory."""
    tracking = Tracking(robot, TRAJ, GAINS, rate_filter_time)
    if kind == "ctc":
        return ComputedTorque(tracking)
    if kind == "smc":
        return SlidingModeControl(tracking, **{"k_r": 15000.0, **kwargs})
    if kind == "smc-bl":
        return BoundaryLayerSlidingModeControl(tracking, **{"k_r": 15000.0, "boundary_layer": 0.5, **kwargs})
    if kind == "fsmc":
        return FuzzySlidingModeControl(tracking, LAW, **{"k_f": 5000.0, **kwargs})
    if kind == "smc-sta":
        return SuperTwistingControl(tracking, **{"root_gain": 200.0, "integral_gain": 5e4, **kwargs})
    if kind == "smc-dob":
        settings = {"k_r": 15000.0, "boundary_layer": 0.5, "coefficient": 1.0, "observer_bandwidth": 100.0}
        return ObserverSlidingModeControl(tracking, **{**settings, **kwargs})
    return AdaptiveFuzzySlidingModeControl(tracking, LAW, kwargs.get("supervisor", paper_supervisor()))


KINDS = ["ctc", "smc", "smc-bl", "fsmc", "afsmc", "smc-sta", "smc-dob"]


def random_states(count: int, seed: int = 21) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Seeded (t, q, q̇) near the trajectory, so every regime of the laws is visited."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(count):
        t = float(rng.uniform(0.0, 4.0))
        q_d, dq_d, _ = TRAJ(t)
        scale = rng.choice([1e-4, 1e-3, 1e-2, 1e-1])
        states.append((t, q_d + rng.normal(0.0, scale, 3), dq_d + rng.normal(0.0, 10 * scale, 3)))
    return states


def errors(t: float, q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q̈_d, e, ė) at a state."""
    q_d, dq_d, ddq_d = TRAJ(t)
    return ddq_d, q_d - q, dq_d - dq


def first_output(controller: Controller, t: float, q: np.ndarray, dq: np.ndarray) -> ControlOutput:
    """Output of the first step after a reset (no integral, zero rate estimate)."""
    controller.reset()
    return controller.step(t, q, dq)


@pytest.mark.parametrize("kind", KINDS)
def test_interface(kind: str, arm: RobotModel) -> None:
    """Every controller has reset() and step(t, q, q̇) -> ControlOutput(tau, s, gain, u_r) of length 3."""
    controller = build(kind, arm)
    assert isinstance(controller, Controller)
    controller.reset()
    out = controller.step(0.0, np.zeros(3), np.zeros(3))
    assert isinstance(out, ControlOutput)
    for field in ("tau", "s", "gain", "u_r"):
        value = getattr(out, field)
        assert value.shape == (3,)
        assert np.all(np.isfinite(value))


@pytest.mark.parametrize("kind", KINDS)
def test_first_surface_value(kind: str, arm: RobotModel) -> None:
    """Right after reset, s = K_p e + K_d ė (the integral is still empty)."""
    for t, q, dq in random_states(5):
        _, e, de = errors(t, q, dq)
        out = first_output(build(kind, arm), t, q, dq)
        np.testing.assert_allclose(out.s, GAINS.kp * e + GAINS.kd * de, rtol=1e-12, atol=1e-12)


def test_computed_torque_is_equivalent_control(arm: RobotModel) -> None:
    """ComputedTorque's torque equals equivalent_control and its gain is zero."""
    controller = build("ctc", arm)
    for t, q, dq in random_states(10):
        ddq_d, e, de = errors(t, q, dq)
        out = controller.step(t, q, dq)
        np.testing.assert_allclose(out.tau, equivalent_control(arm, GAINS, q, dq, ddq_d, e, de), atol=1e-9)
        np.testing.assert_array_equal(out.gain, np.zeros(3))


def test_smc_switching_term(arm: RobotModel) -> None:
    """SMC's torque minus u_eq is K_r sign(s), and its gain is K_r."""
    k_r = np.array([15000.0, 12000.0, 9000.0])
    controller = build("smc", arm, k_r=k_r)
    for t, q, dq in random_states(10):
        ddq_d, e, de = errors(t, q, dq)
        out = controller.step(t, q, dq)
        u_eq = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
        np.testing.assert_allclose(out.tau - u_eq, k_r * np.sign(out.s), atol=1e-8)
        np.testing.assert_array_equal(out.gain, k_r)


def test_smc_boundary_layer(arm: RobotModel) -> None:
    """With a boundary layer φ, SMC's torque minus u_eq is K_r clip(s/φ, −1, 1)."""
    phi = 0.5
    controller = build("smc-bl", arm, k_r=15000.0, boundary_layer=phi)
    saw_inside = saw_outside = False
    for t, q, dq in random_states(30):
        ddq_d, e, de = errors(t, q, dq)
        out = controller.step(t, q, dq)
        u_eq = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
        np.testing.assert_allclose(out.tau - u_eq, 15000.0 * np.clip(out.s / phi, -1.0, 1.0), atol=1e-8)
        np.testing.assert_allclose(out.u_r, out.tau - u_eq, atol=1e-8)
        saw_inside |= bool(np.any(np.abs(out.s) < phi))
        saw_outside |= bool(np.any(np.abs(out.s) > phi))
    assert saw_inside and saw_outside


def test_super_twisting_term(arm: RobotModel) -> None:
    """Super-twisting's torque minus u_eq is α|s|^½ sign(s) + v, v the sum of h β sign(s) since the reset."""
    alpha, beta = np.array([200.0, 150.0, 100.0]), np.array([5e4, 4e4, 3e4])
    controller = build("smc-sta", arm, root_gain=alpha, integral_gain=beta)
    v = np.zeros(3)
    for k, (_, q, dq) in enumerate(random_states(10)):
        t = 1e-3 * k
        q_d, dq_d, ddq_d = TRAJ(t)
        out = controller.step(t, q, dq)
        if k:
            v += 1e-3 * beta * np.sign(out.s)
        u_eq = equivalent_control(arm, GAINS, q, dq, ddq_d, q_d - q, dq_d - dq)
        np.testing.assert_allclose(
            out.tau - u_eq, alpha * np.sqrt(np.abs(out.s)) * np.sign(out.s) + v, atol=1e-7
        )
        np.testing.assert_allclose(out.gain, np.abs(v), atol=1e-9)


def test_observer_smc_starts_as_boundary_layer_smc(arm: RobotModel) -> None:
    """On its first step the observer's estimate is zero: the torque is boundary-layer SMC's."""
    for t, q, dq in random_states(10):
        out = first_output(build("smc-dob", arm), t, q, dq)
        np.testing.assert_allclose(out.tau, first_output(build("smc-bl", arm), t, q, dq).tau, atol=1e-9)


def test_fsmc_reaching_term(arm: RobotModel) -> None:
    """FSMC's torque minus u_eq is K_f FSMC(s/S, ṡ/Ṡ), with ṡ = 0 on the first step."""
    k_f = np.array([5000.0, 5500.0, 6000.0])
    controller = build("fsmc", arm, k_f=k_f)
    for t, q, dq in random_states(10):
        ddq_d, e, de = errors(t, q, dq)
        out = first_output(controller, t, q, dq)
        u_eq = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
        expected = k_f * LAW.system(out.s / LAW.surface_scale, np.zeros(3))
        np.testing.assert_allclose(out.tau - u_eq, expected, atol=1e-8)
        np.testing.assert_array_equal(out.gain, k_f)


def test_afsmc_gain_is_supervisor_output(arm: RobotModel) -> None:
    """Without a gain filter AFSMC's gain is the supervisor's output, and it takes values across its range."""
    supervisor = paper_supervisor()
    controller = build("afsmc", arm)
    gains = []
    for t, q, dq in random_states(30):
        _, e, de = errors(t, q, dq)
        out = controller.step(t, q, dq)
        np.testing.assert_allclose(out.gain, supervisor(t, e, de), rtol=1e-14)
        gains.append(out.gain)
    assert np.min(gains) < 4500.0 and np.max(gains) > 6500.0


def test_afsmc_torque_is_gain_times_fuzzy_law(arm: RobotModel) -> None:
    """AFSMC's torque minus u_eq is K_f(e, ė) · FSMC(s/S, ṡ/Ṡ)."""
    controller = build("afsmc", arm)
    for t, q, dq in random_states(10):
        ddq_d, e, de = errors(t, q, dq)
        out = first_output(controller, t, q, dq)
        u_eq = equivalent_control(arm, GAINS, q, dq, ddq_d, e, de)
        expected = paper_supervisor()(t, e, de) * LAW(out.s, np.zeros(3))
        np.testing.assert_allclose(out.tau - u_eq, expected, atol=1e-8)


def test_afsmc_equals_fsmc_at_the_same_gain(arm: RobotModel) -> None:
    """FSMC with K_f set to AFSMC's current gain gives AFSMC's torque."""
    afsmc = build("afsmc", arm)
    for t, q, dq in random_states(10):
        out = first_output(afsmc, t, q, dq)
        fsmc = build("fsmc", arm, k_f=out.gain)
        np.testing.assert_allclose(first_output(fsmc, t, q, dq).tau, out.tau, rtol=1e-13, atol=1e-9)


@pytest.mark.parametrize(
    ("kind", "field", "bad"),
    [
        ("smc", "k_r", [15000.0, 15000.0]),
        ("smc", "k_r", 0.0),
        ("smc", "k_r", [15000.0, -1.0, 15000.0]),
        ("fsmc", "k_f", [5000.0] * 4),
        ("fsmc", "k_f", -5000.0),
        ("smc-bl", "boundary_layer", 0.0),
        ("smc-sta", "integral_gain", -1.0),
        ("smc-dob", "observer_bandwidth", [1.0, 2.0]),
        ("ctc", "rate_filter_time", -1e-3),
    ],
)
def test_bad_gains_raise(kind: str, field: str, bad: object, arm: RobotModel) -> None:
    """A gain of the wrong length or not strictly positive raises InvalidParameterError naming the field."""
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be") as info:
        build(kind, arm, **{field: bad})
    assert info.value.field == field


def test_gains_sized_for_another_robot_raise(arm: RobotModel) -> None:
    """Surface gains for a different number of joints raise InvalidParameterError naming gains."""
    with pytest.raises(InvalidParameterError, match=r"^gains must be sized for 3 joints"):
        Tracking(arm, TRAJ, SurfaceGains.create(1.0, 1.0, 1.0, 2))


def test_reaching_law_bad_scale_raises() -> None:
    """A non-positive normalization scale raises InvalidParameterError naming it."""
    with pytest.raises(InvalidParameterError, match=r"^surface_scale must be"):
        FuzzyReachingLaw(surface_scale=0.0, rate_scale=1.0, n=3)
    with pytest.raises(InvalidParameterError, match=r"^rate_scale must be"):
        FuzzyReachingLaw(surface_scale=1.0, rate_scale=[1.0, 2.0], n=3)


@pytest.mark.parametrize("kind", KINDS)
def test_reset_repeats_run(kind: str, arm: RobotModel) -> None:
    """After reset, the same sequence of inputs gives the same outputs bit for bit."""
    controller = build(kind, arm)
    inputs = [(1e-3 * k, q, dq) for k, (_, q, dq) in enumerate(random_states(25, seed=99))]

    def run() -> list[ControlOutput]:
        controller.reset()
        return [ControlOutput(*(np.copy(x) for x in controller.step(t, q, dq))) for t, q, dq in inputs]

    first, second = run(), run()
    for a, b in zip(first, second, strict=True):
        for field in ("tau", "s", "gain", "u_r"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))


@pytest.mark.parametrize("kind", KINDS)
def test_outputs_do_not_alias_the_controller_state(kind: str, arm: RobotModel) -> None:
    """Arrays a step returns are the caller's: changing them, or stepping again, leaves them as they were."""
    controller = build(kind, arm)
    controller.reset()
    first = controller.step(0.0, np.zeros(3), np.zeros(3))
    kept = [np.copy(x) for x in first]
    for x in first:
        x += 1.0
    second = controller.step(1e-3, np.full(3, 0.01), np.zeros(3))
    third = controller.step(2e-3, np.full(3, 0.02), np.zeros(3))
    for a, b in zip(second, third, strict=True):
        assert not np.shares_memory(a, b)
    controller.reset()
    again = controller.step(0.0, np.zeros(3), np.zeros(3))
    for a, b in zip(again, kept, strict=True):
        np.testing.assert_array_equal(a, b)


def test_supervisor_gain_filter_is_first_order() -> None:
    """With a filter time τ the gain moves toward the supervisor's output by h/(τ + h) per call."""
    fast = paper_supervisor()
    slow = paper_supervisor(filter_time=0.01)
    e0, e1, zero = np.zeros(3), np.full(3, 0.01), np.zeros(3)
    start = slow(0.0, e0, zero)
    np.testing.assert_array_equal(start, fast(0.0, e0, zero))
    target = fast(1e-3, e1, zero)
    moved = slow(1e-3, e1, zero)
    np.testing.assert_allclose(moved, start + (1e-3 / 0.011) * (target - start), rtol=1e-12)
    slow.reset()
    np.testing.assert_array_equal(slow(1e-3, e1, zero), target)
