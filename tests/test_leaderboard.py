"""Tests of the leaderboard's protocol, config, scores and runs (the CLI is in test_leaderboard_cli.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from afsmc import CONTROLLERS, design, get_scenario, load_robot
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.leaderboard import PERTURBATIONS, parse_config, score_cells, standings
from afsmc.experiments.leaderboard.protocol import arm_mass, nominal_conditions
from afsmc.experiments.leaderboard.runs import BoardSetup, PointSpec, run_point

#: A short nominal run on the planar arm.
SETUP = BoardSetup({"base": "tracking", "duration": 0.2}, 1e-4, 1e-3, "euler", seed=3)


def test_default_config_is_every_controller_on_three_robots() -> None:
    """The defaults: the seven controllers, planar arm, ur5, panda, ten perturbations, five points."""
    config = parse_config({})
    assert config.controllers == CONTROLLERS and len(CONTROLLERS) >= 7
    assert config.robots == ("planar_3dof", "ur5", "panda")
    assert config.perturbations == tuple(PERTURBATIONS) and len(PERTURBATIONS) >= 8
    assert config.points == 5 and config.tolerance == 0.1
    quick = config.quickened()
    assert quick.points == 2 and quick.scenario_table["duration"] == 0.6
    assert quick.fingerprint() != config.fingerprint()
    assert replace(config, tolerance=0.2).fingerprint() == config.fingerprint()  # scores only


def test_example_file_spells_out_the_defaults() -> None:
    """examples/leaderboard.toml runs the same runs as no file at all."""
    from pathlib import Path

    from afsmc.experiments.leaderboard import load_config

    example = Path(__file__).resolve().parent.parent / "examples" / "leaderboard.toml"
    assert load_config(example).fingerprint() == load_config(None).fingerprint()


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"leaderboard": {"robot": ["ur5"]}}, "unknown key 'robot' in [leaderboard]"),
        (
            {"leaderboard": {"controllers": ["afsmc", "pid"]}},
            "leaderboard.controllers: unknown controller 'pid'",
        ),
        ({"leaderboard": {"perturbations": []}}, "leaderboard.perturbations: must be a non-empty list"),
        ({"leaderboard": {"points": 0}}, "leaderboard.points: must be"),
        ({"leaderboard": {"tolerance": -1.0}}, "leaderboard.tolerance: must be"),
        ({"ranges": {"mass_scale": {"low": 0.0}}}, "ranges.mass_scale.low: must be a number > 0"),
        ({"ranges": {"delay": {"high": 1.5}}}, "ranges.delay.high: must be a whole number >= 0"),
        ({"ranges": {"payload": {"low": 0.3, "high": 0.2}}}, "ranges.payload.high: must be greater than low"),
        ({"ranges": {"payload": {"low": "none"}}}, "ranges.payload.low: must be a number; got 'none'"),
        ({"ranges": {"lag": {}}}, "unknown key 'lag' in [ranges]"),
        ({"simulation": {"control_dt": 1.5e-4}}, "simulation.control_dt"),
        ({"scenario": {"duration": -1.0}}, "scenario.duration: must be"),
        ({"leaderboard": {"robots": ["arms/none.urdf"]}}, "leaderboard.robots: no such URDF file"),
    ],
)
def test_bad_config_names_the_field(data: dict[str, object], message: str) -> None:
    """Each bad key or value is a ConfigError naming it."""
    with pytest.raises(ConfigError) as info:
        parse_config(data)
    assert message in str(info.value)


def test_each_perturbation_changes_only_its_own_condition() -> None:
    """Each perturbation changes one field of the conditions, the one it is about, by its value."""
    plan = design(load_robot("ur5"), get_scenario("tracking").with_changes(duration=1.0), 1e-3)
    base = nominal_conditions(plan)
    changed = {
        "mass_scale": (1.5, "mismatch"),
        "payload": (0.5, "mismatch"),
        "friction_scale": (2.0, "friction"),
        "disturbance_scale": (2.0, "disturbance"),
        "noise": (1e-4, "loop"),
        "noise_filtered": (1e-4, "loop"),
        "torque_noise": (0.01, "actuators"),
        "actuator_lag": (0.005, "actuators"),
        "delay": (2.0, "loop"),
        "control_period": (3.0, "control_dt"),
    }
    assert set(changed) == set(PERTURBATIONS)
    for name, (value, field) in changed.items():
        after = PERTURBATIONS[name].apply(base, value, plan, 7)
        differs = [f for f in vars(base) if getattr(after, f) != getattr(base, f)]
        assert differs == [field], name
    assert PERTURBATIONS["payload"].apply(base, 0.5, plan, 0).mismatch.payload == pytest.approx(
        0.5 * arm_mass(plan)
    )
    assert PERTURBATIONS["control_period"].apply(base, 3.0, plan, 0).control_dt == pytest.approx(3e-3)
    np.testing.assert_array_equal(PERTURBATIONS["delay"].values(5), [0.0, 1.0, 2.0, 3.0])


@pytest.mark.parametrize("perturbation", ["noise", "torque_noise"])
def test_scores_are_reproducible_with_the_same_seed(perturbation: str) -> None:
    """The same seed gives the same row to the last bit; another seed gives other noise."""
    value = PERTURBATIONS[perturbation].high
    spec = PointSpec(0, "planar_3dof", perturbation, 1, value, "afsmc")
    first, second = run_point(SETUP, spec), run_point(SETUP, spec)
    other = run_point(replace(SETUP, seed=4), spec)
    assert first["status"] == "ok"
    for key in ("settled_error", "iae", "chattering", "energy", "reaching_time", "status"):
        assert first[key] == second[key] or (np.isnan(first[key]) and np.isnan(second[key]))
    assert other["chattering"] != first["chattering"]


def test_every_controller_keeps_the_nominal_design() -> None:
    """At a point, each controller's run differs from the nominal one only by the perturbation."""
    nominal = run_point(SETUP, PointSpec(0, "planar_3dof", "mass_scale", 0, 1.0, "smc-sta"))
    heavier = run_point(SETUP, PointSpec(1, "planar_3dof", "mass_scale", 1, 1.5, "smc-sta"))
    same = run_point(SETUP, PointSpec(2, "planar_3dof", "friction_scale", 0, 1.0, "smc-sta"))
    assert nominal["iae"] == same["iae"] and heavier["iae"] != nominal["iae"]


def _table(rows: list[dict[str, object]]) -> ResultTable:
    keys = rows[0].keys()
    return ResultTable(
        {
            k: np.array(
                [r[k] for r in rows],
                dtype=object if k in {"status", "robot", "perturbation", "controller"} else float,
            )
            for k in keys
        }
    )


def test_score_is_the_share_that_passes() -> None:
    """A run passes when ok with its settled error within the tolerance; the cell's means are over those."""
    rows = []
    for i, (controller, status, error) in enumerate(
        [("a", "ok", 0.01), ("a", "ok", 0.2), ("a", "diverged", np.nan), ("b", "ok", 0.05), ("b", "ok", 0.09)]
    ):
        rows.append(
            {"run": i, "robot": "r", "perturbation": "p", "controller": controller, "status": status}
            | {
                "settled_error": error,
                "iae": float(i + 1),
                "chattering": 1.0,
                "energy": 1.0,
                "reaching_time": 0.1,
            }
        )
    cells = score_cells(_table(rows), 0.1, ("r",), ("p",), ("a", "b"))
    a, b = cells
    assert (a.passed, a.points, b.passed, b.points) == (1, 3, 2, 2)
    assert a.means["iae"] == 1.0 and b.means["iae"] == 4.5
    assert a.worst_run == 2  # the diverged run
    places = {s.controller: s.rank for s in standings(cells)}
    assert places == {"b": 1, "a": 2}
