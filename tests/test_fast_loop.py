"""Tests of afsmc.simulation.fast: the fast engine gives the reference results, or says why it did not run.

The kernels are checked bit for bit, so these runs call Pinocchio's dynamics as the reference
engine does; the loop on the generated C dynamics is checked in ``tests/test_native_loop.py``.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from numba_blocked import BLOCK_NUMBA

from afsmc import (
    ComputedTorque,
    DigitalLoop,
    ModelMismatch,
    PinocchioPlant,
    RobotModel,
    SimulationDivergedError,
    SimulationResult,
    SlidingModeControl,
    UnknownNameError,
    build_plant,
    compute_metrics,
    design,
    get_scenario,
    load_robot,
    simulate,
)
from afsmc.control.kernels import law
from afsmc.design.sizing import Design
from afsmc.experiments.runner import CONTROLLER_BUILDERS, build_controller
from afsmc.model.actuators import Actuators
from afsmc.model.digital_loop import OBSERVED_VELOCITY
from afsmc.simulation.fast import LockstepRun, simulate_lockstep, step
from afsmc.simulation.result import ARRAYS

ROBOTS = ("planar_3dof", "ur5", "panda")
DURATION = 0.3  # [s]
#: The sampled loops' control period [s].
CONTROL_DT = 1e-3
#: The realistic loop: a noisy 16-bit encoder, a one-sample delay and the velocity observer.
REALISTIC = replace(OBSERVED_VELOCITY, seed=2)
#: The longer delay [samples], of the realistic board and of rk4's observer.
LATE = 2


@pytest.fixture(autouse=True)
def pinocchio_dynamics(monkeypatch: pytest.MonkeyPatch) -> None:
    """The fast loop calls Pinocchio's RNEA and ABA (those of the reference engine)."""
    monkeypatch.setenv("AFSMC_DYNAMICS", "pinocchio")


def assert_same(fast: SimulationResult, reference: SimulationResult) -> None:
    """Every array, the status and the metrics of the two results are equal (bit for bit)."""
    assert (fast.info["engine"], reference.info["engine"]) == ("fast", "reference")
    assert (fast.status, fast.message) == (reference.status, reference.message)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(fast, name), getattr(reference, name), err_msg=name)
    for name, value in compute_metrics(fast).to_dict().items():
        np.testing.assert_array_equal(value, getattr(compute_metrics(reference), name), err_msg=name)


def both(plan: Design, controller: str, **options: object) -> tuple[SimulationResult, SimulationResult]:
    """The same run of a design on each engine (controller and plant built afresh for each)."""
    fast, reference = (
        simulate(
            build_controller(controller, plan), build_plant(plan.scenario, plan), plan.start, DURATION,
            engine=engine, **options,  # type: ignore[arg-type]
        )
        for engine in ("fast", "reference")
    )  # fmt: skip
    return fast, reference


@pytest.fixture(scope="module")
def robots() -> dict[str, RobotModel]:
    """The planar arm, ur5 and panda."""
    return {name: RobotModel.planar_arm() if name == "planar_3dof" else load_robot(name) for name in ROBOTS}


@pytest.mark.parametrize("scenario", ["tracking", "pick-place"])
@pytest.mark.parametrize("robot", ROBOTS)
def test_every_controller_gives_the_reference_results(
    robots: dict[str, RobotModel], robot: str, scenario: str
) -> None:
    """Each controller's fast run equals the reference run: trajectories, torques and metrics, bit for bit."""
    plan = design(robots[robot], get_scenario(scenario).with_changes(duration=DURATION))
    for controller in CONTROLLER_BUILDERS:
        assert_same(*both(plan, controller))


def test_a_realistic_board_and_actuators_give_the_reference_results(robots: dict[str, RobotModel]) -> None:
    """Noise, encoder steps, a 2-sample delay, a filtered-difference velocity, 1 kHz control, lagging noisy
    saturated actuators: the fast run equals the reference run."""
    loop = DigitalLoop(
        noise_q=1e-5, quantization=2 * math.pi / 2**16, delay=LATE, velocity="difference", seed=3
    )
    actuators = Actuators(lag=2e-3, noise=(0.5, 1.0, 0.2, 0.1, 0.1, 0.1), seed=4)
    scenario = get_scenario("tracking").with_changes(
        duration=DURATION, actuators=actuators, torque_limits=True
    )
    plan = design(robots["ur5"], scenario, CONTROL_DT, loop)
    for controller in ("smc", "afsmc"):
        assert_same(*both(plan, controller, control_dt=CONTROL_DT, digital_loop=plan.loop))
    measured = DigitalLoop(noise_q=1e-5, noise_dq=1e-3, delay=1, seed=5)
    plan = design(
        robots["planar_3dof"], get_scenario("pick-place").with_changes(duration=DURATION), 1e-4, measured
    )
    assert_same(*both(plan, "fsmc", digital_loop=plan.loop))


def test_a_late_disturbance_gives_the_reference_results(robots: dict[str, RobotModel]) -> None:
    """A disturbance delayed by 0.13 s (its steps inside the run): the fast run equals the reference run."""
    from dataclasses import replace

    from afsmc.model.uncertainty import PaperDisturbance

    plan = design(robots["ur5"], get_scenario("tracking").with_changes(duration=DURATION), CONTROL_DT)
    late = replace(
        plan,
        disturbance=PaperDisturbance(peak=plan.disturbance.peak if plan.disturbance else None, delay=0.13),
    )
    fast, reference = both(late, "afsmc", control_dt=CONTROL_DT)
    assert_same(fast, reference)
    on_time, _ = both(plan, "afsmc", control_dt=CONTROL_DT)
    assert not np.array_equal(fast.q, on_time.q)


def test_divergence_is_found_at_the_same_step(robots: dict[str, RobotModel]) -> None:
    """A run thrown beyond the speed bound stops at the reference's step, or raises at its time."""
    arm = robots["planar_3dof"]
    plan = design(arm, get_scenario("tracking"))
    controller = SlidingModeControl(plan.tracking(), k_r=1e9)
    runs = [
        simulate(
            controller, PinocchioPlant(arm), plan.start + 0.5, 0.05, on_divergence="return", engine=engine
        )  # type: ignore[arg-type]
        for engine in ("fast", "reference")
    ]
    assert runs[0].status == "diverged" and runs[0].t.size < 501
    assert_same(*runs)
    times = []
    for engine in ("fast", "reference"):
        with pytest.raises(SimulationDivergedError) as info:
            simulate(controller, PinocchioPlant(arm), plan.start + 0.5, 0.05, engine=engine)  # type: ignore[arg-type]
        times.append(info.value.time)
    assert times[0] == times[1]


def test_the_realistic_loop_stays_on_the_fast_engine(robots: dict[str, RobotModel]) -> None:
    """1 kHz control, a noisy 16-bit encoder, a one-sample delay and the velocity observer: every
    controller's fast run equals the reference run, on the planar arm and ur5."""
    for robot in ("planar_3dof", "ur5"):
        plan = design(
            robots[robot], get_scenario("tracking").with_changes(duration=DURATION), CONTROL_DT, REALISTIC
        )
        for controller in CONTROLLER_BUILDERS:
            fast, reference = both(plan, controller, control_dt=CONTROL_DT, digital_loop=plan.loop)
            assert "engine_fallback" not in fast.info
            assert_same(fast, reference)


def test_rk4_gives_the_reference_results(robots: dict[str, RobotModel]) -> None:
    """RK4 with an observer two samples late and lagging noisy saturated actuators, and RK4 on the ideal
    loop: the fast runs equal the reference runs."""
    actuators = Actuators(lag=2e-3, noise=0.5, seed=4)
    scenario = get_scenario("pick-place").with_changes(
        duration=DURATION, actuators=actuators, torque_limits=True
    )
    loop = DigitalLoop(noise_q=1e-5, delay=LATE, velocity="observer", seed=6)
    plan = design(robots["panda"], scenario, CONTROL_DT, loop)
    assert_same(*both(plan, "afsmc", control_dt=CONTROL_DT, digital_loop=plan.loop, integrator="rk4"))
    plan = design(robots["planar_3dof"], get_scenario("tracking").with_changes(duration=DURATION))
    for controller in ("smc", "ctc"):
        assert_same(*both(plan, controller, integrator="rk4"))


def _user_motion(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A user's motion on three joints: 0.2 sin(3t) (1, -1, 0.5), with its derivatives."""
    shape = np.array([1.0, -1.0, 0.5])
    return 0.2 * math.sin(3 * t) * shape, 0.6 * math.cos(3 * t) * shape, -1.8 * math.sin(3 * t) * shape


@pytest.mark.parametrize("motion", ["quintic", "user"])
def test_a_quintic_or_user_motion_gives_the_reference_results(arm: RobotModel, motion: str) -> None:
    """A quintic (started at 0.05 s, over 0.15 s) or a user's function: fast runs equal the reference runs."""
    from afsmc import CallableTrajectory, QuinticTrajectory

    trajectory = (
        QuinticTrajectory(np.zeros(3), np.full(3, 0.2), 0.15, t0=0.05)
        if motion == "quintic"
        else CallableTrajectory(_user_motion, 3)
    )
    plan = replace(design(arm, get_scenario("tracking").with_changes(duration=0.2)), trajectory=trajectory)
    loop = DigitalLoop(noise_q=1e-5, delay=1, velocity="observer")
    for controller in ("afsmc", "smc-dob"):
        for options in ({}, {"control_dt": CONTROL_DT, "digital_loop": loop}):
            runs = [
                simulate(
                    build_controller(controller, plan), build_plant(plan.scenario, plan), np.zeros(3), 0.2,
                    engine=engine, **options,  # type: ignore[arg-type]
                )
                for engine in ("fast", "reference")
            ]  # fmt: skip
            assert_same(*runs)


def test_what_the_fast_loop_does_not_cover_runs_on_the_reference_and_says_why(arm: RobotModel) -> None:
    """A subclassed controller, a subclassed plant and an unknown engine: each handled and named."""
    plan = design(arm, get_scenario("tracking").with_changes(duration=0.01))

    class Tweaked(ComputedTorque):
        name = "tweaked"

    class Custom(PinocchioPlant):
        pass

    cases = {
        "controller 'tweaked' (Tweaked), which has no kernel": (
            Tweaked(plan.tracking()),
            build_plant(plan.scenario, plan),
        ),
        "the pinocchio plant (Custom)": (build_controller("afsmc", plan), Custom(arm)),
    }
    for reason, (controller, plant) in cases.items():
        result = simulate(controller, plant, plan.start, 0.01)
        assert (result.info["engine"], result.info["engine_fallback"]) == ("reference", reason)
    reference = simulate(build_controller("afsmc", plan), build_plant(plan.scenario, plan), plan.start, 0.01,
                         engine="reference")  # fmt: skip
    assert "engine_fallback" not in reference.info
    with pytest.raises(UnknownNameError, match="unknown engine 'turbo'; known: fast, reference"):
        simulate(
            build_controller("afsmc", plan),
            build_plant(plan.scenario, plan),
            plan.start,
            0.01,
            engine="turbo",
        )  # type: ignore[arg-type]


def test_continuous_joints_run_on_the_reference() -> None:
    """A robot with continuous joints (nq > nv) falls back to the reference engine, which says so."""
    robot = load_robot("double_pendulum_continuous")
    plan = design(
        robot, get_scenario("tracking").with_changes(duration=0.01, friction=None, disturbance=None)
    )
    result = simulate(
        build_controller("ctc", plan), build_plant(plan.scenario, plan), plan.trajectory(0.0)[0], 0.01
    )
    assert result.info["engine"] == "reference"
    assert "continuous joints" in result.info["engine_fallback"]


def test_a_lockstep_batch_gives_each_runs_own_result(robots: dict[str, RobotModel]) -> None:
    """Runs of every controller on plants of different payloads and masses, one of them diverging,
    advanced together: each result equals its own reference run; the diverged one stops alone."""
    arm = robots["planar_3dof"]
    scenario = get_scenario("tracking").with_changes(duration=DURATION)
    runs, references = [], []
    for i, name in enumerate([*CONTROLLER_BUILDERS, "smc"]):
        mismatch = ModelMismatch(mass_scale=1.0 + 0.1 * i, payload=0.5 * i)
        plan = design(arm, scenario.with_changes(mismatch=mismatch))
        diverging = i == len(CONTROLLER_BUILDERS)
        controller = SlidingModeControl(plan.tracking(), 1e9) if diverging else build_controller(name, plan)
        q0 = plan.start + (0.5 if diverging else 0.0)

        def plant() -> PinocchioPlant:
            return PinocchioPlant(arm, mismatch=mismatch) if diverging else build_plant(plan.scenario, plan)  # noqa: B023

        runs.append(LockstepRun(controller, plant(), q0, info={"run": i}))
        reference = simulate(controller, plant(), q0, DURATION, on_divergence="return", info={"run": i},
                             engine="reference")  # fmt: skip
        references.append(reference)
    results = simulate_lockstep(runs, DURATION)
    assert [r.status for r in results][-2:] == ["ok", "diverged"]
    for result, reference in zip(results, references, strict=True):
        assert result.info["lockstep"] == len(runs) and result.info["run"] == reference.info["run"]
        assert_same(result, reference)


def test_observers_of_different_delays_advance_in_separate_batches(robots: dict[str, RobotModel]) -> None:
    """Runs with observers one and two samples late and runs with a measured velocity, in one call:
    each result equals its own reference run, in batches of the same lead."""
    arm, duration = robots["planar_3dof"], 0.1
    scenario = get_scenario("tracking").with_changes(duration=duration)
    late = [(1, "observer"), (2, "observer"), (1, "measured"), (1, "observer"), (0, "observer")]
    runs, references = [], []
    for seed, (delay, velocity) in enumerate(late):
        plan = design(
            arm, scenario, CONTROL_DT, DigitalLoop(noise_q=1e-5, delay=delay, velocity=velocity, seed=seed)
        )
        controller, plant = build_controller("afsmc", plan), build_plant(plan.scenario, plan)
        runs.append(LockstepRun(controller, plant, plan.start, plan.loop))
        options = {"control_dt": CONTROL_DT, "digital_loop": plan.loop, "on_divergence": "return"}
        references.append(
            simulate(build_controller("afsmc", plan), build_plant(plan.scenario, plan), plan.start, duration,
                     engine="reference", **options)  # type: ignore[arg-type]
        )  # fmt: skip
    results = simulate_lockstep(runs, duration, control_dt=CONTROL_DT)
    assert [r.info.get("lockstep", 1) for r in results] == [2, 1, 2, 2, 2]
    for result, reference in zip(results, references, strict=True):
        assert_same(result, reference)


def test_the_loop_reads_the_control_kernels_signals_where_they_are() -> None:
    """The signal rows the plant kernels use are the control kernel's."""
    positions = (
        step.SIGNAL_Q,
        step.SIGNAL_DQ,
        step.SIGNAL_COMMAND,
        step.SIGNAL_S,
        step.SIGNAL_GAIN,
        step.SIGNAL_UR,
    )
    assert positions == tuple(law.SIGNALS.index(name) for name in ("q", "dq", "command", "s", "gain", "u_r"))
    assert positions == (law.X_Q, law.X_DQ, law.X_COMMAND, law.X_S, law.X_GAIN, law.X_UR)


NUMBA_BLOCKED = (
    BLOCK_NUMBA
    + """
import afsmc

result = afsmc.run_scenario("tracking", "afsmc", duration=0.02)
print(result.info["engine"], result.info["engine_fallback"], sep="|")
"""
)


def test_without_numba_the_run_falls_back_to_the_reference_and_says_why() -> None:
    """A broken install without numba still simulates, on the reference engine, naming the cause."""
    done = subprocess.run([sys.executable, "-c", NUMBA_BLOCKED], capture_output=True, text=True, check=True)
    engine, reason = done.stdout.strip().split("|")
    assert engine == "reference"
    assert reason.startswith("the compiled kernels cannot be imported") and "numba blocked" in reason
