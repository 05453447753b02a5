"""The MuJoCo plant: the same URDF as Pinocchio's plant, cross-validated term by term and in closed loop."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from afsmc import (
    InvalidParameterError,
    ModelLoadError,
    ModelMismatch,
    PinocchioPlant,
    RobotModel,
    UnknownNameError,
)
from afsmc.cli import main
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.runner import build_controller
from afsmc.model.registry import load_robot
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.simulation.plants import MujocoPlant, plant_class
from afsmc.simulation.simulator import simulate

needs_mujoco = pytest.mark.skipif(
    importlib.util.find_spec("mujoco") is None,
    reason="mujoco is not installed (pip install 'afsmc[mujoco]'); CI installs it",
)

ROBOTS = ("planar_3dof", "ur5")
#: How closely the plants agree (docs/simulation.md quotes them): B(q) and the bias forces, the
#: closed-loop trajectories [rad], and free motion [rad].
TERMS_AGREEMENT, TRAJECTORY_AGREEMENT, FREE_MOTION_AGREEMENT = 1e-14, 1e-15, 1e-12


def _plant(robot: RobotModel, **kwargs: object) -> MujocoPlant:
    return MujocoPlant(robot, **kwargs)  # type: ignore[arg-type]


@needs_mujoco
@pytest.mark.parametrize("name", ROBOTS)
def test_mass_matrix_and_bias_forces_agree(name: str) -> None:
    """At seeded random states MuJoCo's B(q) and C(q,q̇)q̇ + g(q) equal Pinocchio's within 1e-14, the
    agreement docs/simulation.md quotes (validate-plant's own threshold is 1e-8)."""
    from afsmc.experiments.plant_agreement import compare_dynamics

    agreement = compare_dynamics(load_robot(name), states=20, seed=1)
    assert agreement.mass_matrix < TERMS_AGREEMENT
    assert agreement.bias < TERMS_AGREEMENT


@needs_mujoco
@pytest.mark.parametrize("name", ROBOTS)
def test_tracking_trajectories_agree_at_the_same_step(name: str) -> None:
    """AFSMC on the tracking scenario without friction or disturbance moves both plants alike: every
    joint within 1e-15 rad at every step, as docs/simulation.md says (validate-plant's RMS bound is 1e-3)."""
    from afsmc.experiments.plant_agreement import compare_trajectories

    agreement = compare_trajectories(load_robot(name), "afsmc", "tracking", dt=1e-4)
    assert agreement.status == ("ok", "ok")
    assert agreement.duration == pytest.approx(get_scenario("tracking").duration)
    assert agreement.max < TRAJECTORY_AGREEMENT


@needs_mujoco
def test_free_motion_agrees_without_a_controller() -> None:
    """With τ = 0 from a random state nothing corrects a model error, and the plants still agree: within
    1e-12 rad over the default 1 s on the planar arm and ur5, as docs/simulation.md says."""
    from afsmc.experiments.plant_agreement import compare_free_motion

    for name in ROBOTS:
        assert compare_free_motion(load_robot(name)).max < FREE_MOTION_AGREEMENT, name


@needs_mujoco
def test_friction_and_disturbance_enter_as_generalized_forces(arm: RobotModel) -> None:
    """With friction and disturbance on, MuJoCo's q̈ equals the Pinocchio plant's at random states."""
    friction, disturbance = Friction(), PaperDisturbance()
    mujoco_plant = _plant(arm, friction=friction, disturbance=disturbance)
    pinocchio_plant = PinocchioPlant(arm, friction=friction, disturbance=disturbance)
    rng = np.random.default_rng(2)
    for t in (0.1, 0.7, 1.3):
        q, dq, tau = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-500, 500, 3)
        expected = pinocchio_plant.acceleration(t, q, dq, tau)
        np.testing.assert_allclose(mujoco_plant.acceleration(t, q, dq, tau), expected, rtol=1e-8, atol=1e-10)


@needs_mujoco
def test_mismatch_is_applied_to_the_mujoco_bodies(arm: RobotModel) -> None:
    """A mass scale and a payload change MuJoCo's B(q) exactly as RobotModel.perturbed changes Pinocchio's."""
    mismatch = ModelMismatch(mass_scale=1.3, payload=2.0)
    plant = _plant(arm, mismatch=mismatch)
    q = np.array([0.3, -0.8, 1.1])
    np.testing.assert_allclose(plant.mass_matrix(q), arm.perturbed(mismatch).mass_matrix(q), rtol=1e-10)


@needs_mujoco
def test_locked_joints_of_a_reduced_robot_are_removed() -> None:
    """The Panda arm with its fingers locked has the same B(q) and bias in MuJoCo as in Pinocchio."""
    from afsmc.experiments.plant_agreement import compare_dynamics

    robot = load_robot("panda")
    assert robot.reduction is not None
    agreement = compare_dynamics(robot, states=5, seed=3)
    assert max(agreement.mass_matrix, agreement.bias) < 1e-8


@needs_mujoco
def test_native_step_is_semi_implicit_euler(arm: RobotModel) -> None:
    """MuJoCo's own mj_step follows afsmc's semi-implicit Euler step of the Pinocchio plant."""
    scenario = get_scenario("tracking")
    controller = build_controller("afsmc", design(arm, scenario))
    q0 = scenario.trajectory(arm)(0.0)[0]
    mj = simulate(controller, _plant(arm), q0, 0.2, integrator="native")
    pin_ = simulate(controller, PinocchioPlant(arm), q0, 0.2, integrator="euler")
    assert mj.info["plant_backend"] == "mujoco"
    assert np.max(np.abs(mj.q - pin_.q)) < 1e-9


def test_native_integrator_needs_a_plant_with_an_engine(arm: RobotModel) -> None:
    """integrator="native" on the Pinocchio plant names the field and the value."""
    controller = build_controller("ctc", design(arm, get_scenario("tracking")))
    with pytest.raises(InvalidParameterError, match="integrator must be 'euler' or 'rk4' for the pinocchio"):
        simulate(controller, PinocchioPlant(arm), np.zeros(3), 0.01, integrator="native")


def test_unknown_backend_lists_the_known_ones(arm: RobotModel) -> None:
    """An unknown plant backend is refused with the known names."""
    with pytest.raises(UnknownNameError, match="unknown plant 'bullet'; known: pinocchio, mujoco"):
        plant_class("bullet")


@needs_mujoco
def test_a_model_without_urdf_is_refused(arm: RobotModel) -> None:
    """MuJoCo compiles URDF files, so an in-memory model is refused with the field named."""
    with pytest.raises(InvalidParameterError, match="robot must be a robot loaded from a URDF file"):
        _plant(arm.perturbed(ModelMismatch(payload=1.0)))


@needs_mujoco
def test_uncompilable_urdf_carries_mujocos_message(tmp_path: Path) -> None:
    """A URDF MuJoCo rejects fails with MuJoCo's own message (from_urdf refuses it first, naming the link)."""
    text = (Path(__file__).parents[1] / "urdf" / "planar_3dof.urdf").read_text()
    bad = tmp_path / "bad.urdf"
    bad.write_text(text.replace('iyy="1.7167" iyz="0" izz="1.7167"', 'iyy="0.1" iyz="0" izz="5.0"'))
    with pytest.raises(ModelLoadError, match="link 'link1': inertia violates the triangle inequality"):
        RobotModel.from_urdf(bad)
    robot = RobotModel(pin.buildModelFromUrdf(str(bad)), str(bad), urdf=bad)  # past afsmc's own checks
    with pytest.raises(
        ModelLoadError, match=r"MuJoCo cannot compile it: Error: inertia must satisfy A \+ B >= C"
    ):
        _plant(robot)


def test_missing_mujoco_gives_the_install_hint() -> None:
    """Without mujoco importable, building a MuJoCo plant raises ImportError with the pip command."""
    code = (
        "import sys; sys.modules['mujoco'] = None\n"
        "from afsmc import RobotModel\n"
        "from afsmc.simulation.plants import plant_class\n"
        "try:\n"
        "    plant_class('mujoco')(RobotModel.planar_arm())\n"
        "except ImportError as exc:\n"
        "    print(exc)\n"
        "from afsmc.cli import main\n"
        "print('exit', main(['validate-plant', '--skip-closed-loop']))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "pip install 'afsmc[mujoco]'" in done.stdout
    assert "exit 2" in done.stdout
    assert "afsmc: error: the MuJoCo plant needs mujoco: pip install" in done.stderr


@needs_mujoco
def test_plants_that_agree_agree_however_the_closed_loop_ends(capsys: pytest.CaptureFixture[str]) -> None:
    """pick-and-place cut to 0.2 s loses tracking on both plants (its error is checked after half
    the run): the plants still agree, exit 0 (it said DISAGREE with an RMS Δq of 1e-16 rad)."""
    assert main(["validate-plant", "--states", "2", "--duration", "0.2", "--scenario", "pick-place"]) == 0
    out = capsys.readouterr().out
    assert "(status lost tracking/lost tracking)" in out and "plants agree" in out


@needs_mujoco
def test_validate_plant_prints_the_comparison(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc validate-plant` prints both relative differences and its verdict, exit code 0."""
    assert main(["validate-plant", "--states", "5", "--duration", "0.2"]) == 0
    out = capsys.readouterr().out
    assert "mass matrix B(q)" in out
    assert "RMS Δq" in out
    assert "plants agree" in out


@needs_mujoco
def test_run_on_the_mujoco_plant_records_the_backend(tmp_path: Path) -> None:
    """`afsmc run --plant mujoco` simulates on MuJoCo and says so in the JSON it writes."""
    code = main(["run", "--plant", "mujoco", "--duration", "0.05", "--out", str(tmp_path)])
    assert code == 0
    info = json.loads((tmp_path / "planar_3dof_tracking_afsmc.json").read_text())
    assert info["plant_backend"] == "mujoco"
    assert info["plant"].startswith("MuJoCo ")


@needs_mujoco
def test_continuous_joints_are_mapped_from_cos_sin_to_angles() -> None:
    """With continuous joints ((cos, sin) in q) both plants give the same q̈; mj_step keeps unit pairs."""
    robot = load_robot("double_pendulum_continuous")
    angles = np.array([0.4, -1.2])
    q = np.array([np.cos(angles[0]), np.sin(angles[0]), np.cos(angles[1]), np.sin(angles[1])])
    dq, tau = np.array([0.3, -0.5]), np.array([1.0, -2.0])
    expected = PinocchioPlant(robot).acceleration(0.2, q, dq, tau)
    np.testing.assert_allclose(_plant(robot).acceleration(0.2, q, dq, tau), expected, rtol=1e-10)
    q_next, _ = _plant(robot).native_step(0.2, q, dq, tau, 1e-3)
    np.testing.assert_allclose(np.hypot(q_next[0::2], q_next[1::2]), 1.0)
