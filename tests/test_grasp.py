"""Tests of afsmc.model.grasp and the plant that picks: a payload carried from pick to place only."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc import InvalidParameterError, PinocchioPlant, RobotModel, get_scenario, run_scenario
from afsmc.experiments.runner import prepare_run
from afsmc.model.grasp import Grasp, arm_mass
from afsmc.model.registry import load_robot
from afsmc.simulation.fast import LockstepRun, simulate_lockstep
from afsmc.simulation.simulator import simulate

#: A grasp early enough for short runs [s].
EARLY = Grasp(pick=0.05, place=0.15)


def test_the_payload_is_carried_from_pick_to_place_only(arm: RobotModel) -> None:
    """The plant's model is the carrying one at pick and just before place, its own before and after."""
    plant = PinocchioPlant(arm, grasp=EARLY)
    assert [plant.model_at(t) is plant.carrying for t in (0.0, 0.0499, 0.05, 0.1499, 0.15, 1.0)] == [
        False,
        False,
        True,
        True,
        False,
        False,
    ]


def test_the_cube_adds_its_weight_at_the_tool(arm: RobotModel) -> None:
    """Carrying adds J_tool^T m g to the gravity torque, m the share of the arm's mass (45 kg)."""
    plant = PinocchioPlant(arm, grasp=Grasp(share=0.2))
    assert plant.carrying is not None
    q = np.array([0.3, -0.4, 0.9])
    mass = 0.2 * 45.0
    tool = arm.frame_id("tool")
    jacobian = pin.computeFrameJacobian(arm.model, arm.data, q, tool, pin.LOCAL_WORLD_ALIGNED)[:3]
    expected = jacobian.T @ (-mass * arm.gravity)
    added = plant.carrying.gravity_torque(q) - arm.gravity_torque(q)
    np.testing.assert_allclose(added, expected, rtol=1e-12, atol=1e-9)
    assert arm_mass(arm) == 45.0


def test_the_cube_adds_its_own_rotational_inertia(arm: RobotModel) -> None:
    """A 9 kg cube of 1000 kg/m³ adds m a²/6 to every entry of B (all axes along z) beyond its point mass."""
    grasp = Grasp(mass=9.0)
    carrying = PinocchioPlant(arm, grasp=grasp).carrying
    point = PinocchioPlant(arm, grasp=Grasp(mass=9.0, density=9e9)).carrying  # an edge of 1 mm
    assert carrying is not None and point is not None
    q = np.zeros(3)
    edge = (9.0 / 1000.0) ** (1.0 / 3.0)
    difference = carrying.mass_matrix(q) - point.mass_matrix(q)
    np.testing.assert_allclose(difference, np.full((3, 3), 9.0 * (edge**2 - 1e-6) / 6.0), rtol=1e-9)


def test_a_run_with_a_grasp_is_the_run_without_it_until_the_pick() -> None:
    """Up to the pick sample the states are bit for bit those of a run without a grasp, then they differ."""
    scenario = get_scenario("pick-place-grasp").with_changes(duration=0.2)
    carried = run_scenario(scenario.with_changes(grasp=EARLY), "afsmc")
    free = run_scenario(scenario.with_changes(grasp=None), "afsmc")
    pick = int(np.searchsorted(carried.t, EARLY.pick))
    np.testing.assert_array_equal(carried.q[: pick + 1], free.q[: pick + 1])
    assert not np.array_equal(carried.q[pick + 2], free.q[pick + 2])
    record = carried.info["grasp"]
    assert (record["mass"], record["pick"], record["place"], record["frame"]) == (6.75, 0.05, 0.15, "tool")


def test_both_engines_give_the_same_bits_with_a_grasp(arm: RobotModel) -> None:
    """The fast loop, alone and in lockstep, gives the reference engine's bits through pick and place."""
    scenario = get_scenario("pick-place-grasp").with_changes(duration=0.2, grasp=EARLY)
    runs = [prepare_run(scenario, name, arm) for name in ("fsmc", "afsmc")]
    batch = simulate_lockstep([LockstepRun(r.controller, r.plant, r.q0) for r in runs], 0.2)
    for run, together in zip(runs, batch, strict=True):
        reference = simulate(run.controller, run.plant, run.q0, 0.2, engine="reference")
        alone = simulate(run.controller, run.plant, run.q0, 0.2)
        assert alone.info["engine"] == together.info["engine"] == "fast"
        for name in ("q", "dq", "tau", "u_r", "gain"):
            np.testing.assert_array_equal(getattr(alone, name), getattr(reference, name))
            np.testing.assert_array_equal(getattr(together, name), getattr(reference, name))


def test_rk4_stages_take_the_model_of_their_own_time_on_both_engines(arm: RobotModel) -> None:
    """With rk4 the fast loop's four stages switch model where the reference's stage times do."""
    grasp = Grasp(pick=0.05 + 0.5e-4, place=0.15)  # between a step and its next: only stages see it
    scenario = get_scenario("pick-place-grasp").with_changes(duration=0.2, grasp=grasp)
    run = prepare_run(scenario, "afsmc", arm)
    reference = simulate(run.controller, run.plant, run.q0, 0.2, integrator="rk4", engine="reference")
    fast = simulate(run.controller, run.plant, run.q0, 0.2, integrator="rk4")
    assert fast.info["engine"] == "fast"
    for name in ("q", "dq", "tau"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(reference, name))


@pytest.mark.parametrize("robot", ["planar_3dof", "ur5", "panda"])
def test_the_grasp_scenario_runs_within_each_robots_limits(robot: str) -> None:
    """pick-place-grasp tracks (status ok: under 10 % saturation, within the joint limits) on each robot."""
    model = RobotModel.planar_arm() if robot == "planar_3dof" else load_robot(robot)
    result = run_scenario("pick-place-grasp", "afsmc", model)
    assert result.status == "ok", result.message
    assert max(result.info["saturation_share"]) < 0.01
    assert 0.1 * arm_mass(model) < result.info["grasp"]["mass"] < 0.2 * arm_mass(model)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"place": 3.0}, r"grasp\.place must be a time after pick = 3 s; got 3\.0"),
        ({"share": -0.1}, r"grasp\.share must be a non-negative number; got -0\.1"),
        ({"density": 0.0}, r"grasp\.density must be a positive number; got 0\.0"),
    ],
)
def test_a_bad_grasp_is_refused_naming_the_field(changes: dict[str, float], message: str) -> None:
    """Place before pick, a negative share or a zero density is refused with the field named."""
    with pytest.raises(InvalidParameterError, match=message):
        Grasp(**changes)


def test_the_mujoco_plant_refuses_a_grasp(arm: RobotModel) -> None:
    """Only the Pinocchio plant picks payloads up: MuJoCo's says so before loading anything."""
    from afsmc.simulation.plants import MujocoPlant

    with pytest.raises(InvalidParameterError, match="no grasp on the mujoco plant"):
        MujocoPlant(arm, grasp=Grasp())


def test_a_scenario_table_sets_or_removes_the_grasp() -> None:
    """``grasp = {...}`` gives a pick-and-place a grasp; ``grasp = false`` takes the grasp scenario's away."""
    from afsmc.experiments.campaign.scenario_table import scenario_from_table

    picked = scenario_from_table({"base": "pick-place", "grasp": {"share": 0.1, "place": 8.0}})
    assert picked.grasp == Grasp(share=0.1, place=8.0)
    assert scenario_from_table({"base": "pick-place-grasp", "grasp": False}).grasp is None


def test_the_grasp_option_changes_the_share_or_removes_it() -> None:
    """``--grasp 0.3`` sets the share (keeping the scenario's times), ``--grasp 0`` removes the grasp."""
    from afsmc.cli import build_parser
    from afsmc.cli.run_options import scenario_from_arguments

    parser = build_parser()
    heavier = scenario_from_arguments(
        parser.parse_args(["run", "--scenario", "pick-place-grasp", "--grasp", "0.3"])
    )
    assert heavier.grasp == Grasp(share=0.3)
    none = scenario_from_arguments(
        parser.parse_args(["run", "--scenario", "pick-place-grasp", "--grasp", "0"])
    )
    assert none.grasp is None


def test_a_leaderboard_point_on_the_grasp_scenario_carries_the_cube() -> None:
    """With ``base = "pick-place-grasp"`` a leaderboard point picks the cube up, its perturbation aside."""
    from afsmc.experiments.leaderboard.runs import BoardSetup, PointSpec, simulate_point

    table = {"base": "pick-place-grasp", "duration": 0.3, "grasp": {"pick": 0.1, "place": 0.2}}
    setup = BoardSetup(table, 1e-4, 1e-3, "euler", seed=3)
    result = simulate_point(setup, PointSpec(0, "designed", "planar_3dof", "mass_scale", 0, 0, 1.2, "afsmc"))
    assert result.status == "ok" and result.info["grasp"]["pick"] == 0.1
    assert "grasp of a 6.75 kg cube" in result.info["plant"] and "mass x1.2" in result.info["plant"]
