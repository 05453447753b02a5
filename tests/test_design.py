"""The design step: the gains, scales and filters it derives, and the certificate it gives."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from afsmc import Design, InvalidParameterError, RobotModel, design, get_scenario
from afsmc.analysis.metrics import compute_metrics
from afsmc.design.bounds import sliding_error_bound, surface_to_error_gain, task_variation
from afsmc.design.certificate import certify
from afsmc.design.conditions import derived_conditions
from afsmc.design.estimation import ErrorPrediction
from afsmc.design.loop_stability import delay_margin, stability_limit
from afsmc.design.noise import observer_bandwidths, sensing_options
from afsmc.design.normalization import (
    OBSERVER_SEPARATION,
    coupling_factor,
    inverse_inertias,
    spectral_loop_gain,
    surface_limits,
)
from afsmc.design.scenario import Scenario
from afsmc.experiments.runner import build_controller, build_plant, run_scenario
from afsmc.model.digital_loop import OBSERVED_VELOCITY, DigitalLoop
from afsmc.model.fitted_motion import peak_torque
from afsmc.model.registry import load_robot
from afsmc.model.trajectories import sample
from afsmc.simulation.simulator import simulate

TRACKING = get_scenario("tracking").with_changes(duration=1.0)
ENCODER = 2.0 * math.pi / 2**16


def motion_configurations(plan: Design, count: int, seed: int = 3) -> list[np.ndarray]:
    """Seeded random configurations along the design's motion."""
    times = np.random.default_rng(seed).uniform(0.0, plan.scenario.duration, count)
    return list(sample(plan.trajectory, times)[0])


@pytest.mark.parametrize("name", ["planar_3dof", "panda"])
def test_the_loop_gain_stays_within_rho_at_random_configurations_of_the_motion(name: str) -> None:
    """At random configurations of the motion the radius of T K_d B⁻¹ diag(K_max/S) is at most ρ."""
    plan = design(load_robot(name), TRACKING)
    gain = np.maximum(plan.kf_high, plan.k_f)
    inverses = inverse_inertias(plan.robot, motion_configurations(plan, 60))
    radius = spectral_loop_gain(inverses, plan.gains.kd, gain, plan.surface_scale, plan.control_dt)
    assert 0.5 * plan.loop_gain_limit < radius <= plan.loop_gain_limit * (1 + 1e-9)


def test_the_diagonal_of_the_inverse_inertia_alone_would_exceed_the_stability_limit(arm: RobotModel) -> None:
    """Sizing S from diag(B⁻¹) alone puts the planar arm's loop gain at q = 0 past 2, the stability limit."""
    at_zero = inverse_inertias(arm, [np.zeros(3)])
    radius, mobility = coupling_factor(at_zero)
    assert radius > 2.0  # 2.36: the coupling more than doubles the loop gain of the worst joint alone
    diagonal_only = spectral_loop_gain(at_zero, 20.0, 7500.0, 20.0 * 7500.0 * 1e-4 * mobility, 1e-4)
    assert diagonal_only == pytest.approx(radius)


def test_the_paper_arm_keeps_the_papers_gains_and_other_arms_get_derived_ones(arm: RobotModel) -> None:
    """design="auto" keeps the paper's K_f, K_r and range on the planar arm and derives them elsewhere."""
    paper = design(arm, TRACKING)
    assert paper.mode == "paper"
    np.testing.assert_array_equal(paper.k_f, 5000.0)
    np.testing.assert_array_equal(paper.k_r, 15000.0)
    np.testing.assert_array_equal([paper.kf_low, paper.kf_high], [[4000.0] * 3, [7500.0] * 3])
    derived = design(load_robot("ur5"), TRACKING)
    assert derived.mode == "derived" and np.all(derived.kf_high < derived.effort)
    assert design(arm, TRACKING.with_changes(design="derived")).mode == "derived"


@pytest.mark.parametrize("name", ["ur5", "panda", "talos_arm"])
def test_a_derived_design_fits_the_motion_and_the_gains_in_the_effort_limits(name: str) -> None:
    """The fitted motion needs at most half of each effort limit, max |u_eq| + K_max equals it at most, and
    the certificate's sliding and torque-budget conditions hold over the uncertainty set."""
    robot = load_robot(name)
    plan = design(robot, TRACKING)
    times = np.linspace(0.0, TRACKING.duration, 301)
    torque = peak_torque(robot, plan.trajectory, times)
    assert np.all(torque <= 0.5 * robot.effort_limit * (1 + 1e-6))
    speed = np.abs(sample(plan.trajectory, times)[1]).max(axis=0)
    assert np.all(speed <= 0.5 * robot.velocity_limit * (1 + 1e-6))
    assert np.all(plan.motion_torque + np.maximum(plan.kf_high, plan.k_r) <= robot.effort_limit * (1 + 1e-9))
    certificate = certify(plan, only=True)
    failures = certificate.failures()
    assert not [line for line in failures if "sliding" in line or "torque budget" in line], failures
    assert all(j.sliding_margin >= 0.25 - 1e-9 for j in certificate.joints)


def test_the_surface_has_the_requested_bandwidth_with_a_double_root() -> None:
    """A derived surface is K_d = 1, K_p = 2λ, K_i = λ²: on s = 0 the error decays like (1 + λt)e^{−λt}."""
    plan = design(
        load_robot("ur5"), TRACKING.with_changes(targets=TRACKING.targets.__class__(bandwidth=12.0))
    )
    np.testing.assert_allclose(plan.gains.kd, 1.0)
    np.testing.assert_allclose(plan.gains.kp, 24.0)
    np.testing.assert_allclose(plan.gains.ki, 144.0)


def test_a_bandwidth_above_what_the_control_rate_allows_is_refused() -> None:
    """At 1 kHz the surface is at most a tenth of ρ/T = 900 rad/s: asking 2000 names the field and the cap."""
    scenario = TRACKING.with_changes(targets=TRACKING.targets.__class__(bandwidth=2000.0))
    with pytest.raises(InvalidParameterError, match=r"^bandwidth must be at most 90 rad/s .*; got 2000\.0$"):
        design(load_robot("ur5"), scenario, control_dt=1e-3)


def test_effort_limits_below_the_gravity_torque_at_the_start_are_refused(tmp_path: Path) -> None:
    """A joint whose effort limit cannot hold the arm at its start is named, with both torques."""
    urdf = RobotModel.planar_arm().urdf
    assert urdf is not None
    text = urdf.read_text()
    weak = tmp_path / "weak.urdf"
    weak.write_text(text.replace('effort="25000"', 'effort="100"', 1))
    robot = RobotModel.from_urdf(weak, gravity=(0.0, -9.81, 0.0))
    with pytest.raises(
        InvalidParameterError, match=r"^effort limit of joint joint1 must be at least the gravity"
    ):
        design(robot, TRACKING.with_changes(design="derived"))


def test_joints_without_an_effort_limit_get_a_warning_and_no_saturation() -> None:
    """The double pendulum states effort 0: the design warns, assumes one from the motion, never saturates."""
    plan = design(load_robot("double_pendulum"), TRACKING)
    assert not plan.torque_limits and not np.any(plan.effort_stated)
    assert any("no effort limit" in w for w in plan.warnings)
    assert np.all(np.isfinite(plan.effort)) and np.all(plan.effort > 0.0)


def test_a_saturating_plant_leaves_a_joint_without_an_effort_limit_unsaturated(tmp_path: Path) -> None:
    """The user arm with its elbow's effort="0": the plant saturates the two stated joints only, the
    run gives the elbow its torque and tracks (it was held at 0 N·m and lost tracking), and the
    exported C clips the elbow at HUGE_VAL (it clipped it to ±0)."""
    from afsmc.experiments.runner import prepare_run
    from afsmc.export import export_controller

    source = Path(__file__).with_name("data") / "user_arm.urdf"
    urdf = tmp_path / "no_elbow_limit.urdf"
    urdf.write_text(source.read_text().replace('effort="30"', 'effort="0"'))
    robot = load_robot(str(urdf))
    assert robot.effort_limit[2] == 0.0 and list(robot.saturation_limit) == [60.0, 80.0, math.inf]
    scenario = TRACKING.with_changes(torque_limits=True)
    plan = design(robot, scenario)
    result = run_scenario(scenario, "afsmc", robot)
    assert result.success, result.message
    assert np.max(np.abs(result.tau[:, 2])) > 0.1
    run = prepare_run(scenario, "afsmc", robot)
    exported = export_controller(run.controller, plan, run.digital_loop, np.asarray(run.q0), "afsmc")
    assert "static const double EFFORT[3] = {60.0, 80.0, HUGE_VAL};" in exported.files["afsmc_design.h"]


def test_the_supervisor_scale_is_the_error_bound_unless_the_paper_is_asked() -> None:
    """E is the layer's error estimate ‖g‖₁ S Δ̄/K_low and Ė = (K_p/K_d) E by default; "paper" gives ±0.01."""
    robot = load_robot("panda")
    plan = design(robot, TRACKING)
    surface = surface_to_error_gain(plan.gains.kp, plan.gains.ki, plan.gains.kd)
    bound = sliding_error_bound(surface, plan.surface_scale, plan.uncertainty.total, plan.kf_low)
    np.testing.assert_allclose(plan.error_scale, bound, rtol=1e-12)
    np.testing.assert_allclose(plan.error_rate_scale, bound * plan.gains.kp / plan.gains.kd, rtol=1e-12)
    paper = design(robot, TRACKING.with_changes(supervisor_scale="paper"))
    np.testing.assert_array_equal([paper.error_scale, paper.error_rate_scale], np.full((2, 7), 0.01))


def test_what_set_each_surface_scale_is_read_from_its_loop_bandwidth() -> None:
    """ω_j at ρ/T is the rate's S, at a filtered difference's 1/(4τ) below ρ/T the lag's, below both the
    noise's; a design on the ideal loop is the rate's on every joint."""
    difference = DigitalLoop(velocity="difference", velocity_filter_time=1e-3)
    limits = surface_limits(np.array([250.0, 100.0]), difference, 0.9, 1e-3)
    assert limits == ["lag", "noise"]
    assert surface_limits(np.array([900.0, 899.0]), DigitalLoop(), 0.9, 1e-3) == ["rate", "noise"]
    plan = design(RobotModel.planar_arm(), get_scenario("tracking"), 1e-3)
    limits = surface_limits(plan.loop_bandwidth, plan.loop, plan.loop_gain_limit, plan.control_dt)
    assert limits == ["rate"] * 3


def test_a_delay_lowers_the_loop_gain_by_the_monotone_rule(arm: RobotModel) -> None:
    """With d uncompensated samples ρ = (1 − δ) d^d/(d+1)^(d+1): 0.9, 0.225, 0.133 for d = 0, 1, 2."""
    for delay, rho in ((0, 0.9), (1, 0.225), (2, 0.9 * 4 / 27)):
        plan = design(arm, TRACKING, 1e-3, DigitalLoop(delay=delay))
        assert plan.loop_gain_limit == pytest.approx(rho)


def test_the_observer_predicts_the_delay_away(arm: RobotModel) -> None:
    """With the model observer a one-sample delay keeps ρ = 0.9; with a measured velocity it does not."""
    observed = design(arm, TRACKING, 1e-3, DigitalLoop(delay=1, velocity="observer"))
    measured = design(arm, TRACKING, 1e-3, DigitalLoop(delay=1))
    assert observed.compensated and observed.loop_gain_limit == pytest.approx(0.9)
    assert not measured.compensated and measured.loop_gain_limit == pytest.approx(0.225)


def test_the_delay_margin_is_the_last_delay_the_loop_stays_stable_with() -> None:
    """Stability needs ρ < 2 sin(π/(2(2d+1))): 2, 1, 0.618, 0.445; the margin counts the samples left."""
    np.testing.assert_allclose(
        [stability_limit(d) for d in range(4)], [2.0, 1.0, 0.618034, 0.445042], rtol=1e-6
    )
    assert delay_margin(0.9, 0) == 1 and delay_margin(0.5, 0) == 2 and delay_margin(1.5, 1) == -1


def test_a_delay_beyond_the_margin_is_reported_by_the_certificate(arm: RobotModel) -> None:
    """AFSMC (Table 2's supervisor) at a loop gain forced to 0.9 is unstable with two uncompensated
    samples of delay (its largest gain, on the set's lightest plant): the loop line says so and how to
    fix it; one sample is stable. (The frontier supervisor may reach K_high, loop gain 1: unstable with
    one sample already.)"""
    scenario = TRACKING.with_changes(loop_gain=0.9, supervisor="paper")
    certificate = certify(design(arm, scenario, 1e-3, DigitalLoop(delay=2)), only=True)
    assert not certificate.ok and certificate.delay_margin == -1
    assert any(
        line.startswith("loop unstable for afsmc") and "--velocity observer" in line
        for line in certificate.failures()
    )
    assert certify(design(arm, scenario, 1e-3, DigitalLoop(delay=1)), only=True).delay_margin >= 0


def test_sensor_noise_enlarges_s_and_the_design_predicts_the_noise_torque() -> None:
    """On a noisy 1 kHz loop (a 12-bit encoder) S grows where the noise needs it; the predicted noise
    torque is in budget. (With the 16-bit encoder the observer's noise needs at most 1.2 times S.)"""
    robot = load_robot("ur5")
    exact = design(robot, TRACKING, 1e-3)
    loop = DigitalLoop(noise_q=1e-5, quantization=2.0 * math.pi / 2**12, delay=1, velocity="observer")
    noisy = design(robot, TRACKING, 1e-3, loop)
    assert np.all(noisy.surface_scale >= exact.surface_scale * (1 - 1e-12))
    assert np.any(noisy.surface_scale > 1.5 * exact.surface_scale)
    assert np.all(noisy.noise_torque <= noisy.scenario.targets.noise_fraction * noisy.budget)
    assert noisy.loop.observer_bandwidth is not None


def test_the_measured_noise_torque_stays_within_the_predicted_bound(arm: RobotModel) -> None:
    """The reaching torque's noise (noisy minus exact run, one design) has an RMS within 2x the prediction.

    The prediction counts what each joint spends rejecting the others' noise torques; without
    that, joint 3 (its own noise small behind a slow observer) read 2.6x its own share.
    """
    from afsmc.experiments.runner import build_controller, build_plant
    from afsmc.simulation.simulator import simulate

    scenario = get_scenario("tracking").with_changes(duration=1.0, friction=None, disturbance=None)
    loop = DigitalLoop(noise_q=1e-5, quantization=ENCODER, velocity="observer", seed=4)
    plan = design(arm, scenario, 1e-3, loop)
    runs = [
        simulate(
            build_controller("fsmc", plan),
            build_plant(scenario, plan),
            plan.start,
            1.0,
            1e-4,
            1e-3,
            digital_loop=dl,
        )
        for dl in (None, plan.loop)
    ]
    late = runs[0].t >= 0.2
    noise = runs[1].u_r[late] - runs[0].u_r[late]
    rms = np.sqrt(np.mean(noise**2, axis=0))
    assert np.all(rms <= 2.0 * plan.noise_torque), (rms, plan.noise_torque)
    assert np.all(rms >= 0.1 * plan.noise_torque)  # the prediction is of the right size, not a loose bound


def _error_prediction(robot: RobotModel, plan: Design, scenario: Scenario = TRACKING) -> ErrorPrediction:
    """The design's IAE prediction for ``plan`` (derived mode, observer predicting one sample)."""
    conditions = derived_conditions(robot, scenario, 0.9 / plan.control_dt)
    return ErrorPrediction(robot, conditions, plan.k_f, plan.control_dt, scenario.duration, 1)


def test_each_joint_gets_the_observer_bandwidth_of_least_predicted_error() -> None:
    """Per joint, of the bandwidths from λ to 1/(2T), the one whose S and lag predict the least IAE."""
    robot = load_robot("ur5")
    plan = design(robot, TRACKING, 1e-3, OBSERVED_VELOCITY)
    chosen = np.asarray(plan.loop.observer_bandwidth)
    floor = OBSERVER_SEPARATION * float(np.max(plan.bandwidth))
    assert chosen.shape == (robot.nv,) and np.unique(chosen).size > 1  # one per joint, not one for all
    assert np.all(chosen >= floor * (1 - 1e-9))
    predict = _error_prediction(robot, plan)
    own = [sensing_options(replace(OBSERVED_VELOCITY, observer_bandwidth=float(w)), 1e-3)[0] for w in chosen]
    best = np.array([predict(option, plan.surface_scale)[j] for j, option in enumerate(own)])
    for bandwidth in observer_bandwidths(1e-3, floor):
        fixed = design(robot, TRACKING, 1e-3, replace(OBSERVED_VELOCITY, observer_bandwidth=bandwidth))
        other = predict(sensing_options(fixed.loop, 1e-3)[0], fixed.surface_scale)
        assert np.all(best <= other * (1 + 1e-9)), (bandwidth, best, other)


def test_the_predicted_error_of_the_observer_is_the_size_of_the_simulated_one() -> None:
    """Without noise the layer and the observer's lag are all the error: over the whole motion the
    prediction is 0.6-1.25x it.

    On the panda at this observer the lag takes 28 % off the layer's error on joint 2; with its
    sign reversed joints 2 and 4 would read 1.8x and 1.9x, and the layer alone 1.4x on joint 4.
    """
    robot, scenario = load_robot("panda"), get_scenario("tracking")
    loop = DigitalLoop(delay=1, velocity="observer", observer_bandwidth=62.5)
    plan = design(robot, scenario, 1e-3, loop)
    controller, plant = build_controller("fsmc", plan), build_plant(scenario, plan)
    result = simulate(controller, plant, plan.start, scenario.duration, 1e-4, 1e-3, digital_loop=loop)
    predicted = _error_prediction(robot, plan, scenario)(sensing_options(loop, 1e-3)[0], plan.surface_scale)
    ratio = predicted / compute_metrics(result).iae
    assert np.all((ratio >= 0.6) & (ratio <= 1.25)), ratio


def test_the_task_variation_is_the_exact_loops_chattering(arm: RobotModel) -> None:
    """The variation the noise allowance is a share of is the exact 1 kHz loop's, within 15 %."""
    plan = design(arm, TRACKING, 1e-3)
    exact = compute_metrics(run_scenario(TRACKING, "fsmc", arm, control_dt=1e-3)).chattering
    variation = task_variation(arm, plan.trajectory, plan.friction, plan.disturbance, TRACKING.duration)
    assert np.all(np.abs(variation / exact - 1.0) <= 0.15), variation / exact


def test_the_compiled_low_pass_gives_the_python_loops_bits() -> None:
    """The noise filters' first-order loop, compiled once numba is loaded, gives the Python loop's bits."""
    import numba  # noqa: F401  (low_pass compiles only once numba is loaded)

    from afsmc.design import noise

    signal = np.random.default_rng(5).normal(size=5000)
    a = 1e-3 / (7e-3 + 1e-3)
    assert np.array_equal(noise.low_pass(signal, 1e-3, 7e-3), noise._first_order_loop(signal, a))
    assert noise._compiled_first_order.cache_info().currsize == 1
