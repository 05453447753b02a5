"""The digital control loop: noise, encoder quantization, delay and velocity estimation."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from afsmc import InvalidParameterError, PinocchioPlant, RobotModel
from afsmc.analysis.metrics import compute_metrics
from afsmc.cli import main
from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments import realistic
from afsmc.experiments.runner import build_controller, run_scenario
from afsmc.model.digital_loop import ESTIMATED_VELOCITY, OBSERVED_VELOCITY, TYPICAL, DigitalLoop
from afsmc.model.observer import error_dynamics
from afsmc.model.registry import load_robot
from afsmc.simulation.sensor import Sensor
from afsmc.simulation.simulator import simulate


@pytest.mark.parametrize("field", ["noise_q", "noise_dq", "quantization", "velocity_filter_time"])
def test_negative_levels_are_refused_with_the_field_named(field: str) -> None:
    """A negative noise level, quantization step or filter time raises naming the field and value."""
    with pytest.raises(InvalidParameterError, match=f"^{field} must be a non-negative number; got -0.1$"):
        DigitalLoop(**{field: -0.1})  # type: ignore[arg-type]


def test_velocity_noise_without_a_velocity_reading_is_refused() -> None:
    """noise_dq with an estimated velocity is refused, since there is no velocity reading to corrupt."""
    with pytest.raises(InvalidParameterError, match="noise_dq must be 0 when the velocity is estimated"):
        DigitalLoop(noise_dq=1e-3, velocity="difference")


def test_a_negative_seed_is_refused() -> None:
    """The noise seed must be a non-negative integer."""
    with pytest.raises(InvalidParameterError, match="seed must be a non-negative integer; got -1"):
        DigitalLoop(seed=-1)


def test_the_default_loop_is_ideal_and_changes_nothing(arm: RobotModel) -> None:
    """simulate with DigitalLoop() gives exactly the run of the ideal path."""
    assert DigitalLoop().is_ideal
    a = run_scenario("tracking", "afsmc", arm, duration=0.05)
    b = run_scenario("tracking", "afsmc", arm, duration=0.05, digital_loop=DigitalLoop())
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.tau, b.tau)


def test_quantized_positions_are_multiples_of_the_step() -> None:
    """With an encoder step and no noise, every measured position is a whole number of steps."""
    step = 2.0 * math.pi / 2**12
    sensor = Sensor(DigitalLoop(quantization=step), RobotModel.planar_arm(), 1e-3)
    q = np.array([0.1234567, -1.0, 2.5])
    sensor.reset(q, np.zeros(3))
    q_m, _ = sensor.measure(q, np.zeros(3))
    np.testing.assert_allclose(q_m / step, np.round(q_m / step), atol=1e-9)
    assert np.max(np.abs(q_m - q)) <= step / 2


def test_noise_is_seeded_and_has_the_requested_spread() -> None:
    """The same seed repeats the noise; its standard deviation is the requested one within 3 %."""
    loop = DigitalLoop(noise_q=1e-3, noise_dq=2e-2, seed=7)
    robot = load_robot("double_pendulum")
    first, second = Sensor(loop, robot, 1e-3), Sensor(loop, robot, 1e-3)
    q, dq = np.zeros(2), np.zeros(2)
    first.reset(q, dq)
    second.reset(q, dq)
    samples = np.array([np.concatenate(first.measure(q, dq)) for _ in range(5000)])
    again = np.array([np.concatenate(second.measure(q, dq)) for _ in range(5000)])
    np.testing.assert_array_equal(samples, again)
    np.testing.assert_allclose(samples.std(axis=0), [1e-3, 1e-3, 2e-2, 2e-2], rtol=0.03)


def test_the_delay_applies_each_command_one_sample_late() -> None:
    """With a one-sample delay the torque applied at sample k is the one computed at k-1."""
    sensor = Sensor(DigitalLoop(delay=True), RobotModel.planar_arm(), 1e-3)
    sensor.reset(np.zeros(3), np.zeros(3))
    commands = [np.full(3, float(k)) for k in range(4)]
    applied = [float(sensor.output(c)[0]) for c in commands]
    assert applied == [0.0, 0.0, 1.0, 2.0]


def test_a_delay_of_three_samples_applies_each_command_three_samples_late() -> None:
    """With d = 3 the command of sample k lands at k + 3; before that the first one is held."""
    sensor = Sensor(DigitalLoop(delay=3), RobotModel.planar_arm(), 1e-3)
    sensor.reset(np.zeros(3), np.zeros(3))
    applied = [float(sensor.output(np.full(3, float(k)))[0]) for k in range(7)]
    assert applied == [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0]


def test_the_observer_hands_over_the_state_at_the_time_the_torque_lands() -> None:
    """With the observer and d samples of delay the state handed over is d periods ahead (its lead)."""
    arm = RobotModel.planar_arm()
    sensor = Sensor(DigitalLoop(delay=2, velocity="observer"), arm, 1e-3)
    sensor.reset(np.zeros(3), np.zeros(3))
    leads = []
    for _ in range(4):
        sensor.measure(np.zeros(3), np.zeros(3))
        leads.append(sensor.lead)
        sensor.output(np.zeros(3))
    assert leads == pytest.approx([0.0, 1e-3, 2e-3, 2e-3])
    measured = Sensor(DigitalLoop(delay=2), arm, 1e-3)
    measured.reset(np.zeros(3), np.zeros(3))
    measured.measure(np.zeros(3), np.zeros(3))
    measured.output(np.zeros(3))
    measured.measure(np.zeros(3), np.zeros(3))
    assert measured.lead == 0.0  # nothing predicted: the state is the sample's


@pytest.mark.parametrize("bandwidth", [50.0, 200.0])
def test_the_observer_gain_places_four_error_poles_at_the_bandwidth(bandwidth: float) -> None:
    """F − L H F has the characteristic polynomial (z − e^{−ωT})⁴."""
    poles = np.full(4, math.exp(-bandwidth * 1e-3))
    np.testing.assert_allclose(np.poly(error_dynamics(1e-3, bandwidth)), np.poly(poles), atol=1e-12)


def test_the_observer_follows_a_ramp_of_the_unmodelled_acceleration(arm: RobotModel) -> None:
    """d growing at 1 rad/s³ (the arm held against gravity): the velocity estimate's error after
    0.5 s stays below 1e-6 rad/s, where an observer of a constant d lags it by 7e-5 rad/s."""
    sensor = Sensor(DigitalLoop(velocity="observer", observer_bandwidth=200.0), arm, 1e-3)
    q, v, t, step = np.zeros(3), np.zeros(3), 0.0, 1e-5
    rate = np.array([1.0, -0.5, 0.0])
    sensor.reset(q, v)
    errors = []
    for _ in range(1000):
        errors.append(sensor.measure(q, v)[1] - v)
        hold = sensor.output(arm.inverse_dynamics(q, np.zeros(3), np.zeros(3)))
        for _ in range(100):
            a = arm.forward_dynamics(q, v, hold) + rate * t
            q, v, t = q + step * v + 0.5 * step * step * a, v + step * a, t + step
    assert np.max(np.abs(errors[500:])) < 1e-6


def test_a_noise_free_observer_with_delay_tracks_at_least_like_the_exact_state(arm: RobotModel) -> None:
    """The delay predicted away and the reference taken at the same time: IAE at most 1.15x exact.

    Paired with the reference at the sample instead, the arm trailed the motion by the delay
    (3.8x the exact loop's IAE on joint 1). Below 1x (joint 1: 0.38x) the observer's lag on the
    unmodelled acceleration offsets the sliding layer's error (docs/decisions.md).
    """
    scenario = get_scenario("tracking").with_changes(duration=1.0)
    exact = run_scenario(scenario, "fsmc", arm, control_dt=1e-3)
    observed = run_scenario(
        scenario, "fsmc", arm, control_dt=1e-3, digital_loop=DigitalLoop(delay=1, velocity="observer")
    )
    ratio = compute_metrics(observed).iae / compute_metrics(exact).iae
    assert observed.status == "ok" and np.all(ratio <= 1.15), ratio


def test_the_velocity_estimate_follows_a_ramp() -> None:
    """The filtered difference of quantized positions of q = v·t converges to v."""
    period, v = 1e-3, 0.8
    loop = DigitalLoop(quantization=1e-5, velocity="difference", velocity_filter_time=1e-3)
    sensor = Sensor(loop, RobotModel.planar_arm(), period)
    sensor.reset(np.zeros(3), np.zeros(3))
    for k in range(1, 200):
        _, dq_m = sensor.measure(np.full(3, v * k * period), np.zeros(3))
    assert abs(float(dq_m[0]) - v) < 0.02


def test_the_first_command_is_held_two_periods_under_delay(arm: RobotModel) -> None:
    """In a delayed 1 kHz loop the first torque is applied for the first two control periods."""
    result = run_scenario(
        "tracking", "afsmc", arm, duration=0.01, control_dt=1e-3, digital_loop=DigitalLoop(delay=True)
    )
    hold = 10  # physics steps per control period
    np.testing.assert_array_equal(result.tau[0], result.tau[2 * hold - 1])
    assert result.info["digital_loop"] == "one-sample delay, seed 0"


def test_a_robot_with_continuous_joints_is_refused() -> None:
    """Noise and quantization act on joint angles, so a (cos, sin) configuration is refused."""
    robot = load_robot("double_pendulum_continuous")
    assert robot.nq != robot.nv
    controller = build_controller("ctc", design(robot, get_scenario("tracking")))
    with pytest.raises(InvalidParameterError, match=r"^digital_loop must be used on a robot whose q"):
        simulate(controller, PinocchioPlant(robot), robot.home, 0.01, digital_loop=TYPICAL)


def test_the_typical_loop_degrades_tracking_but_stays_within_its_certified_bound(arm: RobotModel) -> None:
    """At 1 kHz with noise, encoder and delay AFSMC tracks worse than ideal, but within its design's bound."""
    scenario = get_scenario("tracking").with_changes(duration=0.3)
    ideal = run_scenario(scenario, "afsmc", arm, control_dt=1e-3)
    digital = run_scenario(scenario, "afsmc", arm, control_dt=1e-3, digital_loop=TYPICAL)
    assert digital.status == "ok"
    assert np.abs(digital.e).max() > np.abs(ideal.e).max()
    bound = [j.error_bound for j in certify(design(arm, scenario, 1e-3, TYPICAL)).joints]
    assert np.all(np.abs(digital.e).max(axis=0) <= bound)


def test_the_observer_tracks_better_than_a_delayed_measured_velocity(arm: RobotModel) -> None:
    """With the same encoder and delay, the delay-predicting observer halves AFSMC's worst error at least."""
    scenario = get_scenario("tracking").with_changes(duration=0.5)
    measured = run_scenario(scenario, "afsmc", arm, control_dt=1e-3, digital_loop=TYPICAL)
    observed = run_scenario(scenario, "afsmc", arm, control_dt=1e-3, digital_loop=OBSERVED_VELOCITY)
    assert observed.status == "ok" and measured.status == "ok"
    late = measured.t >= 0.1
    assert np.abs(observed.e[late]).max() < 0.5 * np.abs(measured.e[late]).max()


def test_cli_refuses_a_negative_quantization(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """`afsmc run --quantization -1` exits with 2 and names the field."""
    assert main(["run", "--quantization", "-1", "--duration", "0.01", "--out", str(tmp_path)]) == 2
    assert "quantization must be a non-negative number; got -1.0" in capsys.readouterr().err


def test_the_report_section_has_a_row_per_controller_and_loop(arm: RobotModel) -> None:
    """The realistic section lists every controller on each loop, with ratios to the exact state."""
    scenario = get_scenario("tracking").with_changes(duration=0.05)
    comparison = realistic.compare_loops("planar_3dof, tracking", scenario, arm)
    table = [
        line
        for line in "\n".join(realistic.section([comparison], 1e-4)).splitlines()
        if line.startswith("| ")
    ]
    assert len(table) == 1 + len(realistic.CONTROLLERS) * len(realistic.LOOPS)  # header, then one row each
    assert any(line.startswith("| AFSMC | q̇ by observer, delay predicted | ok |") for line in table)
    assert ESTIMATED_VELOCITY.estimate_velocity and TYPICAL.delay == 1


def test_a_setting_per_joint_is_kept_joint_by_joint_by_the_design() -> None:
    """An observer bandwidth (or filter time) given per joint is each joint's own in the design's
    loop, in that order; a tuple of the wrong length is refused naming the field."""
    import afsmc

    arm = afsmc.RobotModel.planar_arm()
    scenario = afsmc.get_scenario("tracking")
    given = (400.0, 150.0, 250.0)
    loop = afsmc.DigitalLoop(noise_q=1e-5, delay=1, velocity="observer", observer_bandwidth=given)
    assert afsmc.design(arm, scenario, 1e-3, loop).loop.observer_bandwidth == given
    times = (4e-3, 0.0, 1e-3)
    loop = afsmc.DigitalLoop(noise_q=1e-5, velocity="difference", velocity_filter_time=times)
    assert afsmc.design(arm, scenario, 1e-3, loop).loop.velocity_filter_time == times
    with pytest.raises(afsmc.InvalidParameterError, match="observer_bandwidth"):
        afsmc.design(
            arm, scenario, 1e-3, afsmc.DigitalLoop(velocity="observer", observer_bandwidth=(1.0, 2.0))
        )


@pytest.mark.parametrize("loop", [TYPICAL, ESTIMATED_VELOCITY, OBSERVED_VELOCITY, DigitalLoop(seed=3)])
def test_a_loops_table_gives_the_loop_back(loop: DigitalLoop) -> None:
    """A loop's ``[loop]`` table holds only what differs from the ideal loop, and gives the loop back."""
    table = loop.table()
    assert DigitalLoop(**table) == loop  # type: ignore[arg-type]
    assert all(value != getattr(DigitalLoop(), key) for key, value in table.items())
