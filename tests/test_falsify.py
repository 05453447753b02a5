"""The falsifier: a small search of the set finds no run past the bound; a plant past the set's edge is."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.design.certificate import certify
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.result_store import ResultStore
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.sweep import open_results
from afsmc.verification.falsifier import _search, falsify, plan_search, replay, search_meta
from afsmc.verification.report import broken_runs, findings
from afsmc.verification.runs import FalsifySetup, failed_trial, late_error, nominal_design, simulate_trial
from afsmc.verification.trials import Trial

USER_ARM = str(Path(__file__).parent / "data" / "user_arm.urdf")
#: A set with 4 corners (payload and disturbance), so a budget of 8 reaches the optimizer.
SMALL_SET = {"mass_scale": [1.0, 1.0], "friction_scale": [1.0, 1.0]}
ONE_WORKER = ExecutionSettings(workers=1, batch_size=2)


def _setup(
    robot: str,
    duration: float,
    uncertainty: dict[str, object],
    controller: str = "afsmc",
    supervisor: str = "frontier",
) -> FalsifySetup:
    """The setup of a search with the certificate's bound of ``controller``."""
    table = {"base": "tracking", "duration": duration, "uncertainty": uncertainty, "supervisor": supervisor}
    draft = FalsifySetup(table, robot, None, 1e-4, 1e-4, "euler", {}, controller, (), 0.0)
    bound = certify(nominal_design(draft), controller, only=True).bounds[controller]
    assert bound.bounded, bound.reason
    return FalsifySetup(
        table, robot, None, 1e-4, 1e-4, "euler", {}, controller, tuple(bound.total), bound.settle_time
    )


@pytest.mark.parametrize("robot", ["planar_3dof", "ur5", USER_ARM])
def test_no_plant_inside_the_set_breaks_the_bound(robot: str, tmp_path: Path) -> None:
    """Corners, random points and the optimizer's proposals of the set all stay within AFSMC's bound."""
    setup = _setup(robot, 0.6, SMALL_SET)
    plan = plan_search(setup, 8)
    outcome = falsify(plan, tmp_path, execution=ONE_WORKER, progress=None)
    table = outcome.table
    assert len(table) == 8 and set(table["phase"]) == {"corner", "random", "search"}
    assert broken_runs(table) == [], table["worst_ratio"]
    worst = findings(table, plan.joints, setup.bound)
    assert all(0.0 < f.worst <= f.bound for f in worst)


def test_a_plant_past_the_edge_of_the_set_breaks_the_bound() -> None:
    """ur5 certified for a payload up to 2 % of its mass (no disturbance): a plant at that payload stays
    within the bound, one carrying twice it does not. The bound speaks for the set, not beyond it.
    (Table 2's supervisor, whose gain the bound ties to the error; the frontier supervisor's bound takes
    its gain at any chattering, a margin twice the payload does not use up.)"""
    uncertainty = {**SMALL_SET, "payload_share": [0.0, 0.02], "disturbance_scale": [0.0, 0.0]}
    setup = _setup("ur5", 0.6, uncertainty, supervisor="paper")
    edge = nominal_design(setup).uncertainty_set.payload[1]

    def ratio(payload: float) -> float:
        trial = Trial(0, "edge", 1.0, 1.0, payload, 1.0, 0.0, 0.0, 1.0, 0, 0, 0.0)
        error = late_error(simulate_trial(setup, trial), setup.settle_time, len(setup.bound))
        return float(np.max(error / np.asarray(setup.bound)))

    assert ratio(edge) <= 1.0 < ratio(2.0 * edge)


def test_a_search_resumes_and_replays(tmp_path: Path) -> None:
    """A finished search resumed runs nothing more, started again without --resume is refused, and a
    replayed run gives the error its row recorded."""
    setup = _setup("planar_3dof", 0.4, SMALL_SET)
    plan = plan_search(setup, 5)
    first = falsify(plan, tmp_path, execution=ONE_WORKER, progress=None)
    again = falsify(plan, tmp_path, resume=True, execution=ONE_WORKER, progress=None)
    assert first.ran == 5 and again.ran == 0 and len(again.table) == 5
    with pytest.raises(ResultStoreError, match="--resume"):
        falsify(plan, tmp_path, execution=ONE_WORKER, progress=None)
    result, trial, replayed = replay(tmp_path, 3)
    error = late_error(result, replayed.settle_time, len(replayed.bound))
    row = again.table.row_of_run(3)
    assert row is not None and trial.run == 3
    np.testing.assert_allclose(error, [row[f"error_{j + 1}"] for j in range(3)], rtol=1e-12)


def test_a_finished_search_extends_to_a_larger_budget(tmp_path: Path) -> None:
    """Resumed with 7 runs, a search of 5 keeps its 5 rows and its first budget's split, and adds 2
    optimizer proposals; a budget below the stored one is refused naming it, before any run."""
    from afsmc.core.exceptions import InvalidParameterError
    from afsmc.verification.falsifier import started_budget

    setup = _setup("planar_3dof", 0.4, SMALL_SET)
    first = falsify(plan_search(setup, 5), tmp_path, execution=ONE_WORKER, progress=None)
    assert started_budget(tmp_path, 7) == 5
    longer = plan_search(setup, 7, started=5)
    assert [t.run for t in longer.trials] == [t.run for t in plan_search(setup, 5).trials]
    assert len(longer.trials) < len(plan_search(setup, 7).trials)  # a new 7 spends more on random points
    extended = falsify(longer, tmp_path, resume=True, execution=ONE_WORKER, progress=None)
    assert extended.ran == 2 and len(extended.table) == 7
    assert list(extended.table["phase"][5:]) == ["search", "search"]
    for run in range(5):
        assert extended.table.row_of_run(run) == first.table.row_of_run(run)
    with pytest.raises(InvalidParameterError, match="at least 7, the budget of the search"):
        started_budget(tmp_path, 6)
    again = falsify(
        plan_search(setup, 7, started=started_budget(tmp_path, 7)),
        tmp_path,
        resume=True,
        execution=ONE_WORKER,
        progress=None,
    )
    assert again.ran == 0 and len(again.table) == 7


def test_the_command_prints_the_worst_run_per_joint_and_a_replay_command(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`afsmc falsify` prints one row per joint with bound, worst and ratio, exits 0 when nothing broke,
    and its replay command simulates the run again."""
    out = tmp_path / "search"
    argv = ["falsify", "--duration", "0.4", "--runs", "3", "--workers", "1", "--out", str(out), "--quiet"]
    argv += [f"--uncertainty={k}={v[0]},{v[1]}" for k, v in SMALL_SET.items()]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "bound/worst" in text and "no run of 3 broke a bound" in text
    assert all(f"joint{j}" in text for j in (1, 2, 3))
    assert main(["falsify", "--out", str(out), "--replay", "0"]) == 0
    assert (out / "replay" / "run0_afsmc.npz").exists() and (out / "falsify.json").exists()
    capsys.readouterr()
    assert main([*argv[:4], "2", *argv[5:], "--resume"]) == 2  # --runs 2 below the 3 stored
    assert capsys.readouterr().err.startswith(
        "afsmc: error: --runs must be at least 3, the budget of the search"
    )


def test_resume_with_nothing_stored_says_it_starts_anew(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--resume` at a folder that holds no search (a typo in --out) says so, then runs the search."""
    out = tmp_path / "typo"
    argv = ["falsify", "--duration", "0.4", "--runs", "2", "--workers", "1", "--out", str(out), "--quiet"]
    argv += [f"--uncertainty={k}={v[0]},{v[1]}" for k, v in SMALL_SET.items()]
    assert main([*argv, "--resume"]) == 0
    assert f"afsmc: note: --resume: nothing stored at {out} yet; starting anew" in capsys.readouterr().err


def test_the_command_reads_every_scenario_option() -> None:
    """The scenario the workers build from `afsmc falsify`'s table is the one `afsmc design` builds from
    the same options, each given (`--supervisor paper` was once dropped silently, and `--kf-range`
    when it came)."""
    from afsmc.cli import build_parser
    from afsmc.cli.falsify import scenario_table
    from afsmc.cli.run_options import scenario_from_arguments
    from afsmc.experiments.campaign.scenario_table import scenario_from_table

    options = ["--scenario", "pick-place", "--duration", "3", "--design", "derived", "--bandwidth", "15"]
    options += ["--supervisor", "paper", "--supervisor-scale", "paper", "--kf-range", "6500,7500"]
    options += ["--kp", "300", "--ki", "200,250,300", "--kd", "20", "--k-r", "900", "--k-f", "800"]
    options += ["--uncertainty", "payload_share=0,0.2", "--uncertainty", "mass_scale=0.8,1.2"]
    falsify, design = (build_parser().parse_args([command, *options]) for command in ("falsify", "design"))
    assert scenario_from_table(scenario_table(falsify), "the options") == scenario_from_arguments(design)


def test_the_search_looks_for_every_joints_own_worst_case(tmp_path: Path) -> None:
    """Joint 1's ratio leads everywhere, joint 2's peaks at another disturbance shift: the search
    still finds a larger ratio of joint 2 than the corners and random points did (a study of the
    leading ratio alone would spend every proposal near joint 1's peak)."""
    setup = _setup("planar_3dof", 0.6, SMALL_SET)
    plan = plan_search(setup, 40)
    low, high = plan.stated.disturbance_shift
    peaks, width = (low + 0.8 * (high - low), low + 0.2 * (high - low)), 0.05 * (high - low)
    store = open_results(tmp_path / "results.parquet", search_meta(plan), resume=False)

    def run(trials: list[Trial]) -> list[dict[str, Any]]:
        rows = []
        for t in trials:
            bumps = [math.exp(-(((t.disturbance_shift - peak) / width) ** 2)) for peak in peaks]
            ratios = [0.5 + 0.4 * bumps[0], 0.3 * bumps[1], 0.1]
            row = failed_trial(setup, t, "") | {"status": "ok", "worst_ratio": max(ratios)}
            rows.append(row | {f"ratio_{j + 1}": r for j, r in enumerate(ratios)})
        store.append(rows)
        return rows

    run(plan.trials)
    _search(plan, store, {t.run for t in plan.trials}, run, width=2)
    rows = list(store.read().rows())
    searched = [r["ratio_2"] for r in rows if r["phase"] == "search"]
    before = [r["ratio_2"] for r in rows if r["phase"] != "search"]
    assert len(searched) == plan.searched and max(searched) > max(before) + 0.05, (max(searched), max(before))


def test_the_search_proposes_the_same_whatever_order_its_first_rows_arrived_in(tmp_path: Path) -> None:
    """The corners and random points stored in run order or in reverse (as a cluster may return
    them) lead the optimizer to the same proposals: it is told them in run order."""
    setup = _setup("planar_3dof", 0.6, SMALL_SET)
    plan = plan_search(setup, 24)

    def rows_of(trials: list[Trial]) -> list[dict[str, Any]]:
        rows = []
        for t in trials:
            ratios = [0.5 + 0.4 * math.sin(7.0 * t.disturbance_shift + t.payload), 0.3, 0.1 * t.mass_scale]
            row = failed_trial(setup, t, "") | {"status": "ok", "worst_ratio": max(ratios)}
            rows.append(row | {f"ratio_{j + 1}": r for j, r in enumerate(ratios)})
        return rows

    proposals = []
    for name, first in (("in order", plan.trials), ("reversed", plan.trials[::-1])):
        store = open_results(tmp_path / name / "results.parquet", search_meta(plan), resume=False)
        for row in rows_of(first):
            store.append([row])  # one part per row, as they arrive

        def run(trials: list[Trial], store: ResultStore = store) -> list[dict[str, Any]]:
            rows = rows_of(trials)
            store.append(rows)
            return rows

        _search(plan, store, {t.run for t in plan.trials}, run, width=2)
        searched = [r for r in store.read().sorted().rows() if r["phase"] == "search"]
        proposals.append([(r["payload"], r["disturbance_shift"], r["mass_scale"]) for r in searched])
    assert len(proposals[0]) == plan.searched and proposals[0] == proposals[1]


def test_the_corners_shifts_fall_one_in_each_stratum_of_the_range() -> None:
    """n corners get n disturbance shifts, one in each n-th of the set's range."""
    setup = _setup("planar_3dof", 0.6, {"friction_scale": [1.0, 1.0]})
    plan = plan_search(setup, 8)
    corners = [t for t in plan.trials if t.phase == "corner"]
    low, high = plan.stated.disturbance_shift
    strata = sorted(int((t.disturbance_shift - low) / (high - low) * len(corners)) for t in corners)
    assert len(corners) == 8 and strata == list(range(8))
