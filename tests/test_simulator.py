"""Tests of afsmc.simulation: integration, sample-and-hold, failure policy, result files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from afsmc import (
    BoundaryLayerSlidingModeControl,
    ComputedTorque,
    CosineTrajectory,
    InvalidParameterError,
    PinocchioPlant,
    Plant,
    QuinticTrajectory,
    ResultFileError,
    RobotModel,
    SimulationDivergedError,
    SimulationResult,
    SlidingModeControl,
    SurfaceGains,
    Tracking,
    UnknownNameError,
    simulate,
)
from afsmc.simulation.result import ARRAYS

GAINS = SurfaceGains.create(300.0, 250.0, 20.0, 3)
TRAJ = CosineTrajectory(3)


def ideal_plant(robot: RobotModel) -> Plant:
    """The nominal model with friction and disturbance switched off."""
    return PinocchioPlant(robot, friction=None, disturbance=None)


def ctc_run(robot: RobotModel, dt: float = 1e-4, integrator: str = "euler", duration: float = 0.2):  # type: ignore[no-untyped-def]
    """Computed torque on the ideal plant, starting on the cosine trajectory."""
    q0, dq0, _ = TRAJ(0.0)
    return simulate(
        ComputedTorque(Tracking(robot, TRAJ, GAINS)), ideal_plant(robot), q0, duration, dt=dt, dq0=dq0,
        integrator=integrator,  # type: ignore[arg-type]
    )  # fmt: skip


def test_ctc_holds_a_setpoint_exactly(arm: RobotModel) -> None:
    """On a perfect model, computed torque holds a setpoint against gravity (error < 1e-9 for 0.2 s)."""
    q0 = np.array([0.4, -0.6, 0.9])
    hold = QuinticTrajectory(start=q0, goal=q0, duration=1.0)
    for integrator in ("euler", "rk4"):
        result = simulate(
            ComputedTorque(Tracking(arm, hold, GAINS)),
            ideal_plant(arm),
            q0,
            0.2,
            integrator=integrator,  # type: ignore[arg-type]
        )
        assert result.success
        assert np.max(np.abs(result.e)) < 1e-9
        np.testing.assert_allclose(result.tau[0], arm.gravity_torque(q0), atol=1e-9)


@pytest.mark.parametrize("integrator", ["euler", "rk4"])
def test_ctc_tracks_on_perfect_model(integrator: str, arm: RobotModel) -> None:
    """Computed torque on a perfect model, from the trajectory, stays within 2e-4 rad (0.2 s, dt 1e-4 s)."""
    result = ctc_run(arm, integrator=integrator)
    assert result.success
    assert np.max(np.abs(result.e)) < 2e-4


@pytest.mark.parametrize("integrator", ["euler", "rk4"])
def test_ctc_error_is_first_order_in_dt(integrator: str, arm: RobotModel) -> None:
    """Halving dt halves computed torque's tracking error (the zero-order hold makes it O(dt))."""
    coarse = np.max(np.abs(ctc_run(arm, dt=2e-4, integrator=integrator).e))
    fine = np.max(np.abs(ctc_run(arm, dt=1e-4, integrator=integrator).e))
    assert coarse / fine == pytest.approx(2.0, rel=0.05)


def test_euler_and_rk4_agree(arm: RobotModel) -> None:
    """Euler and RK4 runs of a smooth closed loop agree to 2e-4 rad, and closer as dt shrinks."""
    diffs = []
    for dt in (2e-4, 1e-4):
        euler, rk4 = ctc_run(arm, dt=dt, integrator="euler"), ctc_run(arm, dt=dt, integrator="rk4")
        diffs.append(np.max(np.abs(euler.q - rk4.q)))
    assert diffs[1] < 2e-4
    assert diffs[1] < 0.6 * diffs[0]


def test_result_shapes_and_metadata(arm: RobotModel) -> None:
    """A run of duration D with step dt has D/dt + 1 samples of every signal and records its settings."""
    result = ctc_run(arm, dt=1e-3, duration=0.05)
    assert result.t.shape == (51,)
    for name in ARRAYS[1:]:
        assert getattr(result, name).shape == (51, 3)
    np.testing.assert_allclose(result.t, np.arange(51) * 1e-3)
    np.testing.assert_allclose(result.e, result.q_d - result.q)
    assert result.info["controller"] == "ctc"
    assert result.info["dt"] == 1e-3 and result.info["integrator"] == "euler"


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"control_dt": 1.5e-4}, "control_dt"),
        ({"control_dt": 5e-5}, "control_dt"),
        ({"dt": 0.0}, "dt"),
        ({"dt": -1e-4}, "dt"),
        ({"duration": 0.0}, "duration"),
        ({"duration": -1.0}, "duration"),
        ({"q0": np.zeros(2)}, "q0"),
        ({"dq0": [0.0, np.nan, 0.0]}, "dq0"),
    ],
)
def test_bad_settings_raise(kwargs: dict, field: str, arm: RobotModel) -> None:  # type: ignore[type-arg]
    """Bad step sizes, duration or initial state raise InvalidParameterError naming the field."""
    args = {"q0": np.zeros(3), "duration": 0.01, "dt": 1e-4, **kwargs}
    with pytest.raises(InvalidParameterError, match=rf"^{field} must be") as info:
        simulate(ComputedTorque(Tracking(arm, TRAJ, GAINS)), ideal_plant(arm), **args)
    assert info.value.field == field


def test_unknown_integrator_raises(arm: RobotModel) -> None:
    """An unknown integrator name raises UnknownNameError listing the known ones."""
    with pytest.raises(UnknownNameError, match="unknown integrator 'leapfrog'; known: euler, rk4"):
        simulate(
            ComputedTorque(Tracking(arm, TRAJ, GAINS)),
            ideal_plant(arm),
            np.zeros(3),
            0.01,
            integrator="leapfrog",
        )  # type: ignore[arg-type]


def diverging(robot: RobotModel, on_divergence: str) -> SimulationResult:
    """A huge-gain SMC started off the trajectory, which throws the arm beyond the speed bound."""
    controller = SlidingModeControl(Tracking(robot, TRAJ, GAINS), k_r=1e9)
    return simulate(
        controller, ideal_plant(robot), np.array([0.5, -0.5, 0.5]), 0.05, dt=1e-4,
        on_divergence=on_divergence,  # type: ignore[arg-type]
    )  # fmt: skip


def test_divergence_returns_partial_result(arm: RobotModel) -> None:
    """With on_divergence="return", a diverging run returns status "diverged" and the samples so far."""
    result = diverging(arm, "return")
    assert result.status == "diverged" and not result.success
    assert "rad/s" in result.message
    assert 0 < result.t.size < 501
    assert np.all(np.isfinite(result.q))


def test_divergence_raises(arm: RobotModel) -> None:
    """With on_divergence="raise", a diverging run raises SimulationDivergedError with the time."""
    with pytest.raises(SimulationDivergedError, match="diverged at t = ") as info:
        diverging(arm, "raise")
    assert 0.0 < info.value.time <= 0.05


def test_absurd_initial_speed_diverges(arm: RobotModel) -> None:
    """An initial speed beyond max_speed is reported as divergence after the first step."""
    result = simulate(
        ComputedTorque(Tracking(arm, TRAJ, GAINS)), ideal_plant(arm), np.zeros(3), 0.01,
        dq0=[5e3, 0.0, 0.0], on_divergence="return",
    )  # fmt: skip
    assert result.status == "diverged"
    assert result.t.size == 1


def test_sample_and_hold(arm: RobotModel) -> None:
    """With control_dt = 10 dt the recorded torque, s and gain are constant over each block of 10 steps."""
    controller = BoundaryLayerSlidingModeControl(Tracking(arm, TRAJ, GAINS), k_r=100.0, boundary_layer=1.0)
    result = simulate(controller, PinocchioPlant(arm), TRAJ(0.0)[0], 0.02, dt=1e-4, control_dt=1e-3)
    assert result.t.size == 201
    blocks = result.tau[:200].reshape(20, 10, 3)
    np.testing.assert_array_equal(blocks, np.repeat(blocks[:, :1], 10, axis=1))
    np.testing.assert_array_equal(
        result.s[:200].reshape(20, 10, 3), np.repeat(result.s[:200:10, None], 10, axis=1)
    )
    assert np.all(np.any(np.diff(blocks[:, 0], axis=0) != 0.0, axis=1))
    assert result.info["control_dt"] == 1e-3


def test_save_load_round_trip(arm: RobotModel, tmp_path: Path) -> None:
    """A saved result loads back with identical arrays, metadata and status."""
    result = ctc_run(arm, dt=1e-3, duration=0.02)
    path = result.save(tmp_path / "run.npz")
    loaded = SimulationResult.load(path)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(loaded, name), getattr(result, name))
    assert loaded.info == result.info
    assert (loaded.status, loaded.message) == (result.status, result.message)


def test_save_returns_loadable_path_without_suffix(arm: RobotModel, tmp_path: Path) -> None:
    """save() given a path without .npz returns the path of the file it wrote, which load() reads."""
    result = ctc_run(arm, dt=1e-3, duration=0.01)
    path = result.save(tmp_path / "run")
    assert path.is_file()
    np.testing.assert_array_equal(SimulationResult.load(path).q, result.q)


def test_load_missing_file_raises(tmp_path: Path) -> None:
    """Loading a file that does not exist raises ResultFileError naming the path."""
    with pytest.raises(ResultFileError, match=r"nothing\.npz"):
        SimulationResult.load(tmp_path / "nothing.npz")


def test_load_text_file_raises(tmp_path: Path) -> None:
    """Loading a file that is not an .npz raises ResultFileError naming the path."""
    path = tmp_path / "notes.txt"
    path.write_text("not a result")
    with pytest.raises(ResultFileError, match=r"notes\.txt") as info:
        SimulationResult.load(path)
    assert info.value.path == str(path)


def test_load_foreign_npz_raises(tmp_path: Path) -> None:
    """Loading an .npz without the result's arrays raises ResultFileError listing what is missing."""
    path = tmp_path / "other.npz"
    np.savez(path, a=np.zeros(3))
    with pytest.raises(ResultFileError, match="missing arrays t, q, dq"):
        SimulationResult.load(path)


def test_load_npy_file_raises(tmp_path: Path) -> None:
    """Loading a plain .npy array file raises ResultFileError, not a numpy error."""
    path = tmp_path / "array.npy"
    np.save(path, np.zeros(3))
    with pytest.raises(ResultFileError, match=r"array\.npy"):
        SimulationResult.load(path)


def test_simulate_refuses_a_run_too_long_to_log() -> None:
    """A duration of more than MAX_STEPS physics steps is refused before any array is allocated."""
    import afsmc
    from afsmc.core.validation import MAX_STEPS

    plan = afsmc.design(afsmc.RobotModel.planar_arm(), afsmc.get_scenario("tracking"))
    controller, plant = afsmc.build_controller("fsmc", plan), afsmc.build_plant(plan.scenario, plan)
    with pytest.raises(afsmc.InvalidParameterError, match="duration"):
        afsmc.simulate(controller, plant, plan.start, duration=2 * MAX_STEPS * 1e-4, dt=1e-4)
