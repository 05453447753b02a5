"""Tests of the leaderboard's protocol, config, scores and runs (the CLI is in test_leaderboard_cli.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from afsmc import CONTROLLERS, design, get_scenario, load_robot
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.leaderboard import PERTURBATIONS, parse_config, rankings, score_cells
from afsmc.experiments.leaderboard.protocol import (
    NOMINAL,
    SATURATION_SHARE,
    draw,
    nominal_conditions,
    robot_mass,
)
from afsmc.experiments.leaderboard.runs import BoardSetup, PointSpec, run_point, run_points
from afsmc.experiments.leaderboard.scores import Axes

#: A short nominal run on the planar arm.
#: The physics step the board's settled errors are compared with [s], and how closely they agree.
FINE_STEP, STEP_AGREEMENT = 1e-4, 0.02
SETUP = BoardSetup({"base": "tracking", "duration": 0.2}, 2.5e-4, 1e-3, "euler", seed=3)


def test_default_config_is_every_controller_on_three_robots() -> None:
    """The defaults: the seven controllers, planar arm, ur5, panda, ten perturbations, five points."""
    config = parse_config({})
    assert config.controllers == CONTROLLERS and len(CONTROLLERS) >= 7
    assert config.robots == ("planar_3dof", "ur5", "panda")
    assert config.perturbations == tuple(PERTURBATIONS) and len(PERTURBATIONS) >= 8
    assert (config.points, config.seeds, config.trials, config.tolerance) == (5, 3, 60, 0.1)
    assert config.tracks == ("designed", "tuned")
    quick = config.quickened()
    assert (quick.points, quick.seeds, quick.trials, quick.scenario_table["duration"]) == (2, 2, 6, 0.6)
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
        ({"leaderboard": {"seeds": 0}}, "leaderboard.seeds: must be"),
        ({"leaderboard": {"trials": -1}}, "leaderboard.trials: must be"),
        ({"leaderboard": {"tolerance": -1.0}}, "leaderboard.tolerance: must be"),
        ({"ranges": {"mass_scale": {"low": 0.0}}}, "ranges.mass_scale.low: must be a number > 0"),
        ({"ranges": {"delay": {"high": 1.5}}}, "ranges.delay.high: must be a whole number >= 0"),
        ({"ranges": {"payload": {"low": 0.3, "high": 0.2}}}, "ranges.payload.high: must be greater than low"),
        ({"ranges": {"payload": {"low": "none"}}}, "ranges.payload.low: must be a number; got 'none'"),
        ({"ranges": {"lag": {}}}, "unknown key 'lag' in [ranges]"),
        (
            {"leaderboard": {"perturbations": ["payload"]}, "ranges": {"delay": {"high": 2}}},
            "ranges.delay: is the range of a perturbation the board does not apply",
        ),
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
        0.5 * robot_mass(plan.robot)
    )
    assert PERTURBATIONS["control_period"].apply(base, 3.0, plan, 0).control_dt == pytest.approx(3e-3)
    np.testing.assert_array_equal(PERTURBATIONS["delay"].values(5), [0.0, 1.0, 2.0, 3.0])


def _spec(run: int, perturbation: str, point: int, value: float, controller: str, seed: int = 0) -> PointSpec:
    return PointSpec(run, "designed", "planar_3dof", perturbation, point, seed, value, controller)


@pytest.mark.parametrize("perturbation", ["noise", "torque_noise"])
def test_scores_are_reproducible_with_the_same_seed(perturbation: str) -> None:
    """The same seed gives the same row to the last bit; another seed gives other noise."""
    spec = _spec(0, perturbation, 1, PERTURBATIONS[perturbation].high, "afsmc")
    first, second = run_point(SETUP, spec), run_point(SETUP, spec)
    other = run_point(replace(SETUP, seed=4), spec)
    assert first["status"] == "ok"
    for key in ("settled_error", "iae", "chattering", "energy", "reaching_time", "status"):
        assert first[key] == second[key] or (np.isnan(first[key]) and np.isnan(second[key]))
    assert other["chattering"] != first["chattering"]


def test_a_seed_draws_the_disturbance_late_and_the_start_sides() -> None:
    """Seed 0 is the protocol's run; another seed runs the disturbance late and starts some joints ahead."""
    first = draw(11, 0, 2.0, 3)
    assert first.lateness == 0.0 and np.all(first.sides == -1.0)
    later = [draw(s, 1, 2.0, 3) for s in range(20)]
    assert all(0.0 < d.lateness < 0.5 for d in later)
    assert any(np.any(d.sides > 0) for d in later) and len({d.lateness for d in later}) == 20
    nominal, seeded = (run_point(SETUP, _spec(0, NOMINAL, 0, 0.0, "fsmc", seed)) for seed in (0, 1))
    assert nominal["iae"] != seeded["iae"]


def test_every_controller_keeps_the_nominal_design() -> None:
    """At a point, each controller's run differs from the nominal one only by the perturbation."""
    nominal = run_point(SETUP, _spec(0, "mass_scale", 0, 1.0, "smc-sta"))
    heavier = run_point(SETUP, _spec(1, "mass_scale", 1, 1.5, "smc-sta"))
    same = run_point(SETUP, _spec(2, "friction_scale", 0, 1.0, "smc-sta"))
    alone = run_point(SETUP, _spec(3, NOMINAL, 0, 0.0, "smc-sta"))
    assert nominal["iae"] == same["iae"] == alone["iae"] and heavier["iae"] != nominal["iae"]


def test_a_lockstep_task_gives_the_rows_of_single_runs() -> None:
    """run_points (lockstep, several periods and controllers) gives each run's row, but its wall time."""
    specs = [
        _spec(0, "control_period", 1, 2.0, "ctc"),
        _spec(1, "noise", 1, 1e-3, "afsmc", seed=1),
        _spec(2, "noise", 1, 1e-3, "smc-dob", seed=1),
        _spec(3, "payload", 1, 0.5, "smc"),
    ]
    for spec, row in zip(specs, run_points(SETUP, specs), strict=True):
        alone = run_point(SETUP, spec)
        assert row.keys() == alone.keys()
        for key in row.keys() - {"wall_time"}:
            assert row[key] == alone[key] or (row[key] != row[key] and alone[key] != alone[key]), key


def _table(rows: list[dict[str, object]]) -> ResultTable:
    keys = rows[0].keys()
    text = {"status", "robot", "perturbation", "controller", "track"}
    return ResultTable(
        {k: np.array([r[k] for r in rows], dtype=object if k in text else float) for k in keys}
    )


def _row(
    run: int, controller: str, status: str, ratio: float, over: float = 0.0, **where: object
) -> dict[str, object]:
    return {
        "run": run, "track": "designed", "robot": "r", "perturbation": "p", "point": run, "seed": 0,
        "controller": controller, "status": status, "settled_ratio": ratio, "over_budget": over,
        "iae": float(run + 1), "chattering": 1.0, "torque_variation": 1.0, "energy": 1.0,
        "reaching_time": 0.1,
    } | where  # fmt: skip


def test_score_is_the_share_that_passes() -> None:
    """A run passes when it finished within the tolerance and the budget; the cell's means are over those."""
    rows = [
        _row(0, "a", "ok", 0.01),
        _row(1, "a", "ok", 0.2),
        _row(2, "a", "diverged", np.nan),
        _row(3, "b", "ok", 0.05),
        _row(4, "b", "saturated", 0.09, over=0.5 * SATURATION_SHARE),
        _row(5, "b", "ok", 0.09, over=2 * SATURATION_SHARE),
    ]
    a, b = score_cells(_table(rows), 0.1, Axes(("r",), ("p",), ("a", "b"), ("designed",)))
    assert (a.passed, a.points, b.passed, b.points) == (1, 3, 2, 3)
    assert a.means["iae"] == 1.0 and b.means["iae"] == 4.5
    assert a.worst_run == 2  # the diverged run
    loose = score_cells(_table(rows), 0.1, Axes(("r",), ("p",), ("a", "b"), ("designed",)), factor=2.0)
    assert (loose[0].passed, loose[1].passed) == (2, 3)


def _grid_rows(passes: dict[str, list[bool]]) -> list[dict[str, object]]:
    rows = []
    for controller, outcomes in passes.items():
        for k, ok in enumerate(outcomes):
            rows.append(_row(len(rows), controller, "ok", 0.01 if ok else 1.0, point=k // 3, seed=k % 3))
    return rows


def test_ranks_rest_on_the_bootstrap() -> None:
    """Clearly different scores rank apart; one run of difference is a tie; the interval holds the score."""
    table = _table(_grid_rows({"a": [True] * 30, "b": [True] * 29 + [False], "c": [True, False] * 15}))
    (r,) = rankings(table, 0.1, Axes(("r",), ("p",), ("a", "b", "c"), ("designed",)), resamples=500)
    assert r.score.tolist() == pytest.approx([1.0, 29 / 30, 0.5])
    assert (r.place("a"), r.place("b"), r.rank("c")) == ("1=", "1=", 3)
    assert r.ahead("a", "c") and not r.ahead("a", "b")
    low, high = r.interval("c")
    assert 0.0 < low < 0.5 < high < 1.0
    again = rankings(table, 0.1, Axes(("r",), ("p",), ("a", "b", "c"), ("designed",)), resamples=500)[0]
    np.testing.assert_array_equal(again.samples, r.samples)


def test_at_the_nominal_point_every_controller_but_the_relay_tracks() -> None:
    """On each board robot the rule's controllers, CTC included, pass at the nominal point; the relay
    does not: at 1 kHz its band is wider than the tolerance on the planar arm, and with the whole budget
    it sits at the torque ceiling on ur5 and panda (docs/leaderboard.md)."""
    from afsmc.experiments.leaderboard.config import CONTROL_DT, DT, ROBOTS, SCENARIO
    from afsmc.experiments.leaderboard.protocol import TOLERANCE
    from afsmc.experiments.leaderboard.scores import passes

    setup = BoardSetup(dict(SCENARIO), DT, CONTROL_DT, "euler", seed=0)
    specs = [
        PointSpec(k, "designed", robot, NOMINAL, 0, 0, 0.0, c)
        for k, (robot, c) in enumerate((r, c) for r in ROBOTS for c in CONTROLLERS)
    ]
    for spec, row in zip(specs, run_points(setup, specs), strict=True):
        ok = bool(passes(row["status"], row["settled_ratio"], row["over_budget"], TOLERANCE))
        assert ok == (spec.controller != "smc"), (spec.robot, spec.controller, row)
        if spec.controller == "smc":
            assert (
                row["settled_ratio"] > TOLERANCE if spec.robot == "planar_3dof" else row["over_budget"] > 0.5
            )


def test_the_boards_physics_step_gives_the_settled_errors_of_a_tenth_of_a_millisecond() -> None:
    """At the nominal point the smooth laws' settled errors with 0.25 ms physics steps are those of
    0.1 ms steps within 2 %."""
    from afsmc.experiments.leaderboard.config import CONTROL_DT, DT, SCENARIO

    smooth = ("ctc", "smc-bl", "fsmc", "afsmc", "smc-dob")
    specs = [
        PointSpec(k, "designed", robot, NOMINAL, 0, 0, 0.0, c)
        for k, (robot, c) in enumerate((r, c) for r in ("planar_3dof", "ur5") for c in smooth)
    ]
    board, fine = (
        run_points(BoardSetup(dict(SCENARIO), dt, CONTROL_DT, "euler"), specs) for dt in (DT, FINE_STEP)
    )
    assert DT == 2.5e-4
    for a, b in zip(board, fine, strict=True):
        assert a["settled_error"] == pytest.approx(b["settled_error"], rel=STEP_AGREEMENT), (
            a["robot"],
            a["controller"],
        )
