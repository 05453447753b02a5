"""`afsmc leaderboard` end to end on a LocalCluster: results, page, figures, resume, replay, bad input."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import open_store
from afsmc.experiments.campaign.sweep import open_results
from afsmc.experiments.leaderboard import load_config, plan_leaderboard, run_leaderboard
from afsmc.experiments.leaderboard.board import RESULTS, TRIALS, board_meta

CONFIG = """
[leaderboard]
name = "tiny"
controllers = ["smc-bl", "smc-sta"]
robots = ["planar_3dof"]
perturbations = ["disturbance_scale", "noise"]
points = 2
seeds = 1
trials = 2
seed = 2

[scenario]
duration = 0.15

[simulation]
dt = 2e-4
control_dt = 1e-3
"""


@pytest.fixture
def config(tmp_path: Path) -> Path:
    """A leaderboard of 2 × 8 short runs (both tracks) after 4 trials."""
    path = tmp_path / "tiny.toml"
    path.write_text(CONFIG)
    return path


def _rows(folder: Path) -> dict[int, dict[str, object]]:
    table = open_store(folder / RESULTS).read()
    return {int(r["run"]): {k: v for k, v in r.items() if k != "wall_time"} for r in table.rows()}


def test_leaderboard_end_to_end(
    config: Path, tmp_path: Path, scheduler: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """It writes the results, the trials, the page, the scores and two figures; a rerun needs --resume;
    a run of each track replays."""
    out = tmp_path / "board"
    args = ["leaderboard", str(config), "--out", str(out), "--scheduler", scheduler, "--quiet"]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "tiny: 16 runs in " in printed and "--replay" in printed
    assert " and 4 tuning trials (20 of them now, 0 already there, " in printed  # not "20 run now"
    page = (out / "leaderboard.md").read_text()
    assert "| SMC-STA |" in page and "planar_3dof_scores.png" in page
    for section in (
        "## Gains",
        "## At the nominal point",
        "### Tuned track",
        "## Tolerance sweep",
        "## Tuning",
    ):
        assert section in page
    assert len(open_store(out / "tuning.parquet").read()) == 4
    for name in ("planar_3dof_scores.png", "planar_3dof_errors.png"):
        assert (out / name).stat().st_size > 1000
    scores = json.loads((out / "scores.json").read_text())
    assert len(scores["cells"]) == 8 and scores["tolerance"] == 0.1
    assert {s["track"] for s in scores["standings"]} == {"designed", "tuned"}

    assert main(args) == 2
    assert "already exists; pass --resume" in capsys.readouterr().err
    assert main([*args, "--resume", "--no-plot"]) == 0
    assert "and 4 tuning trials (0 of them now, 20 already there" in capsys.readouterr().out

    for run in (5, 13):  # one of each track
        code = main(["leaderboard", "--out", str(out), "--replay", str(run)])
        assert code in (0, 1)
        replayed = capsys.readouterr().out
        assert replayed.startswith(f"run {run}: ")
        (npz,) = (out / "replay").glob(f"run{run}_*.npz")
        assert npz.with_suffix(".json").is_file() and npz.with_suffix(".png").is_file()
        row = _rows(out)[run]
        metrics = json.loads(npz.with_suffix(".json").read_text())
        assert np.sum(metrics["iae"]) == pytest.approx(row["iae"], rel=1e-12)  # the same run, again
    assert main(["leaderboard", "--out", str(out), "--replay", "7", "--no-plot"]) in (0, 1)
    assert capsys.readouterr().out.rstrip().endswith(".npz, .json")  # --no-plot holds on a replay too
    assert list((out / "replay").glob("run7_*.npz")) and not list((out / "replay").glob("run7_*.png"))
    assert main(["leaderboard", "--out", str(out), "--replay", "99"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--replay must be a run recorded in" in err[0] and "99" in err[0]


def test_replay_in_a_folder_without_results_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--replay with an --out that holds no leaderboard (or is missing) names the folder, not a campaign."""
    assert main(["leaderboard", "--replay", "5", "--out", str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--out must be a folder holding a leaderboard's results.parquet" in err and "nowhere" in err
    assert not (tmp_path / "nowhere").exists()


def test_resume_runs_only_what_is_missing(config: Path, tmp_path: Path, scheduler: str) -> None:
    """A results folder with some rows is completed, and the rows equal those of an uninterrupted run."""
    cluster = ExecutionSettings(scheduler=scheduler)
    whole = replace(load_config(config), folder=str(tmp_path / "whole"))
    first = run_leaderboard(whole, execution=cluster, progress=None)
    part = replace(whole, folder=str(tmp_path / "part"))
    trials = open_store(tmp_path / "whole" / TRIALS)
    kept = open_results(Path(part.folder) / TRIALS, trials.read_meta(), resume=False)
    kept.append(
        [r for r in first.trials.rows() if r["trial"] == 0]
    )  # the tuner stopped after its first trials
    store = open_results(
        Path(part.folder) / RESULTS, board_meta(plan_leaderboard(part), first.tuned), resume=False
    )
    store.append([r for r in first.table.rows() if r["run"] < 3])
    outcome = run_leaderboard(part, resume=True, execution=cluster, progress=None)
    assert (outcome.ran, outcome.skipped) == (2 + 13, 2 + 3)
    assert outcome.tuned == first.tuned
    assert _rows(tmp_path / "part") == _rows(tmp_path / "whole")


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        (["--workers", "0"], "--workers"),
        (["--batch-size", "-2"], "--batch-size"),
        (["--timeout", "0"], "--timeout"),
        (["--replay", "-1"], "--replay"),
        (["--replay", "x"], "--replay"),
        (["--out", ""], "--out"),
    ],
)
def test_bad_flags_are_one_line(
    extra: list[str], field: str, config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A bad flag is one line on stderr naming it and its value, exit code 2, nothing run."""
    try:
        code = main(["leaderboard", str(config), *extra])
    except SystemExit as exc:  # argparse's own refusals (a value that is not a number)
        code = int(str(exc.code))
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0] and extra[1] in err[0]


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("[leaderboard]\npoints = 'many'\n", "leaderboard.points"),
        ("[ranges.noise]\nlow = -1.0\n", "ranges.noise.low"),
        ("[execution]\nworkers = 0\n", "execution.workers"),
        ("[output]\nfolder = 3\n", "output.folder"),
        ("[leaderboard\n", "not valid TOML"),
    ],
)
def test_bad_config_file_is_one_line(
    text: str, field: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A bad config file is one line naming the field and the value, exit code 2."""
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["leaderboard", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]
