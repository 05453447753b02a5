"""Tests of afsmc.control.kernels: the compiled step gives the numpy controllers' bits, or says why not."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from afsmc import (
    AroundHome,
    CallableTrajectory,
    ComputedTorque,
    CosineTrajectory,
    FuzzySlidingModeControl,
    InvalidParameterError,
    QuinticTrajectory,
    RobotModel,
    TanhPickPlace,
    Tracking,
    design,
    get_scenario,
    load_robot,
)
from afsmc.control.kernels import ControlKernel, unsupported
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.design.sizing import Design
from afsmc.experiments.runner import CONTROLLER_BUILDERS, build_controller
from afsmc.model.fitted_motion import ScaledOffsets
from afsmc.model.trajectories import sample

ROBOTS = ("planar_3dof", "ur5", "panda")
#: Random states near the motion at which each kernel update is compared.
STATES = 400


@pytest.fixture(scope="module")
def plans() -> dict[tuple[str, str], Design]:
    """Each robot's design for each paper scenario at 10 kHz."""
    robots = {name: RobotModel.planar_arm() if name == "planar_3dof" else load_robot(name) for name in ROBOTS}
    return {
        (name, scenario): design(robot, get_scenario(scenario), 1e-4)
        for name, robot in robots.items()
        for scenario in ("tracking", "pick-place")
    }


@pytest.mark.parametrize("scenario", ["tracking", "pick-place"])
@pytest.mark.parametrize("robot", ROBOTS)
def test_the_kernel_gives_the_bits_of_each_controller_step(
    plans: dict[tuple[str, str], Design], robot: str, scenario: str
) -> None:
    """Each controller's kernel updates at STATES random states near the motion are Controller.step's bits."""
    plan = plans[robot, scenario]
    for name in CONTROLLER_BUILDERS:
        controller, kernel = build_controller(name, plan), ControlKernel([build_controller(name, plan)])
        controller.reset()
        rng = np.random.default_rng(7)
        for k in range(STATES):
            t = 3e-4 * k
            q_d, dq_d, _ = plan.trajectory(t)
            q, dq = q_d + rng.normal(0.0, 0.02, q_d.size), dq_d + rng.normal(0.0, 0.2, q_d.size)
            for expected, got in zip(controller.step(t, q, dq), kernel.step(t, q, dq), strict=True):
                np.testing.assert_array_equal(got, expected, err_msg=f"{name} at step {k}")


def test_runs_of_one_kernel_do_not_interact(plans: dict[tuple[str, str], Design]) -> None:
    """Two runs in one kernel, stepped at different states, match two one-run kernels."""
    plan = plans["planar_3dof", "tracking"]
    pair = ControlKernel([build_controller("afsmc", plan), build_controller("fsmc", plan)])
    alone = [ControlKernel([build_controller(name, plan)]) for name in ("afsmc", "fsmc")]
    u_eq = np.array([[1.0, 2.0, 3.0], [-4.0, 5.0, 0.5]])
    from afsmc.control.kernels import law

    for k in range(50):
        t = 1e-4 * k
        states = np.sin(np.arange(12.0) + k).reshape(2, 2, 3) * 0.1
        pair.signals[law.X_Q], pair.signals[law.X_DQ] = states[:, 0], states[:, 1]
        law.prepare(t, pair.joint, pair.run, pair.signals)
        law.react(t, pair.joint, pair.run, pair.cells, u_eq, pair.signals)
        for r, single in enumerate(alone):
            single.signals[law.X_Q, 0], single.signals[law.X_DQ, 0] = states[r]
            law.prepare(t, single.joint, single.run, single.signals)
            law.react(t, single.joint, single.run, single.cells, u_eq[r : r + 1], single.signals)
            np.testing.assert_array_equal(pair.signals[:, r], single.signals[:, 0])


def test_a_stopped_run_is_left_as_it_was(plans: dict[tuple[str, str], Design]) -> None:
    """After stop(r), updates change neither the run's state nor its signals, even with NaN inputs."""
    kernel = ControlKernel([build_controller("afsmc", plans["planar_3dof", "tracking"])])
    kernel.step(0.0, np.zeros(3), np.zeros(3))
    kernel.stop(0)
    joint, signals = kernel.joint.copy(), kernel.signals.copy()
    kernel.step(1e-4, np.full(3, np.nan), np.full(3, np.nan))
    np.testing.assert_array_equal(kernel.joint, joint)
    np.testing.assert_array_equal(kernel.signals[3:], signals[3:])


def _user_motion(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A user's motion: q_d = 0.3 sin(2t) (0.2, 1, -0.5), with its derivatives."""
    shape = np.array([0.2, 1.0, -0.5])
    return 0.3 * math.sin(2 * t) * shape, 0.6 * math.cos(2 * t) * shape, -1.2 * math.sin(2 * t) * shape


MOTIONS = {
    "cosine": CosineTrajectory(3, [0.3, -0.2, 1.0], 2.5, [0.1, 0.0, -0.4]),
    "pick-place": TanhPickPlace(3, [1.0, 0.5, -0.7], [0.2, 1.0, 0.0], 7.0, 0.4),
    "quintic": QuinticTrajectory([0.1, -0.3, 0.5], [0.9, 0.2, -0.4], duration=1.7, t0=0.6),
    "user": CallableTrajectory(_user_motion, 3),
}


@pytest.mark.parametrize("motion", list(MOTIONS))
def test_the_kernels_reference_is_the_trajectorys_own(arm: RobotModel, motion: str) -> None:
    """q_d and q̇_d sampled by the kernel over 3 s (the quintic's rests too) are the trajectory's bits."""
    controller = ComputedTorque(Tracking(arm, MOTIONS[motion], design(arm, get_scenario("tracking")).gains))
    q_d, dq_d = ControlKernel([controller]).reference(0, 1e-3, 3001)
    expected = sample(controller.trajectory, np.arange(3001) * 1e-3)
    np.testing.assert_array_equal(q_d, expected[0])
    np.testing.assert_array_equal(dq_d, expected[1])


@pytest.mark.parametrize("motion", ["quintic", "user"])
def test_a_quintic_or_user_motion_gives_the_bits_of_each_controller_step(
    arm: RobotModel, motion: str
) -> None:
    """On a quintic (around home, scaled) or a user's motion, each kernel update is Controller.step's bits."""
    plan = design(arm, get_scenario("tracking"))
    trajectory = MOTIONS[motion]
    if motion == "quintic":
        trajectory = AroundHome(arm, ScaledOffsets(trajectory, np.array([1.0, 0.5, 2.0])), arm.home + 0.1)
    moved = replace(plan, trajectory=trajectory)
    rng = np.random.default_rng(3)
    for name in CONTROLLER_BUILDERS:
        controller, kernel = build_controller(name, moved), ControlKernel([build_controller(name, moved)])
        controller.reset()
        for k in range(300):
            t = 1e-2 * k  # across the quintic's start (0.6 s) and end (2.3 s)
            q_d, dq_d, _ = trajectory(t)
            q, dq = q_d + rng.normal(0.0, 0.02, 3), dq_d + rng.normal(0.0, 0.2, 3)
            for expected, got in zip(controller.step(t, q, dq), kernel.step(t, q, dq), strict=True):
                np.testing.assert_array_equal(got, expected, err_msg=f"{name} at step {k}")


def test_what_has_no_kernel_says_why(arm: RobotModel) -> None:
    """A controller subclass or a general fuzzy engine has no kernel, and says why."""
    plan = design(arm, get_scenario("tracking"))

    class Tweaked(ComputedTorque):
        name = "tweaked"

    assert unsupported(build_controller("afsmc", plan)) is None
    assert "controller 'tweaked' (Tweaked), which has no kernel" in str(unsupported(Tweaked(plan.tracking())))
    mamdani = FuzzyReachingLaw(1.0, 1.0, 3, plan.reaching_law().system.to_mamdani())  # type: ignore[attr-defined]
    law_ = FuzzySlidingModeControl(plan.tracking(), mamdani, 100.0)
    assert "MamdaniSystem" in str(unsupported(law_))
    with pytest.raises(InvalidParameterError, match="MamdaniSystem"):
        ControlKernel([law_])
