"""`afsmc sweep`, `afsmc tune`, and `afsmc run --from-sweep/--preset`, end to end on a LocalCluster."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from afsmc.cli import build_parser, main
from afsmc.cli.run_options import request_from_arguments
from afsmc.experiments.campaign import open_store, read_preset

CONFIG = """
[campaign]
controllers = ["smc", "afsmc"]
samples = 4
seed = 5

[scenario]
base = "tracking"
duration = 0.15

[simulation]
dt = 5e-4

[uncertain.payload]
distribution = "uniform"
low = 0.0
high = 2.0

[uncertain.q0_offset]
distribution = "normal"
mean = 0.0
std = 0.01

[tuning]
controller = "afsmc"
trials = 4
parallel = 2
worst_case_samples = 2

[tuning.space.kp]
low = 150.0
high = 600.0
log = true

[tuning.space.kf_max]
low = 5000.0
high = 9000.0
"""


@pytest.fixture
def config(tmp_path: Path) -> Path:
    """A small campaign file."""
    path = tmp_path / "camp.toml"
    path.write_text(CONFIG)
    return path


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_sweep_prints_the_summary_and_a_row_replays_exactly(
    scheduler: str, config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`sweep` prints the table, worst runs and plot; `run --from-sweep` reproduces a row's metrics."""
    out = tmp_path / "res.parquet"
    argv = ["sweep", str(config), "--scheduler", scheduler, "--out", str(out), "--quiet"]
    assert main([*argv, "--json", str(tmp_path / "s.json")]) == 0
    text = capsys.readouterr().out
    assert "AFSMC" in text and "IAE [rad·s]" in text and "p95" in text
    assert f"afsmc run --from-sweep {out} --row" in text
    assert (tmp_path / "res_summary.png").is_file()
    assert json.loads((tmp_path / "s.json").read_text())["smc"]["runs"] == 4

    row = open_store(out).read().row_of_run(5)
    assert row is not None and row["controller"] == "afsmc"
    assert main(["run", "--from-sweep", str(out), "--row", "5", "--out", str(tmp_path / "replay")]) == 0
    replay = json.loads((tmp_path / "replay" / "planar_3dof_camp-run5_afsmc.json").read_text())
    assert replay["iae"] == [row["iae_1"], row["iae_2"], row["iae_3"]]


def test_sweep_resume_after_completion_runs_nothing(
    scheduler: str, config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A second `sweep --resume` of a finished campaign runs no run and prints the same table."""
    argv = ["sweep", str(config), "--scheduler", scheduler, "--out", str(tmp_path / "r.csv"), "--quiet"]
    assert main([*argv, "--no-plot"]) == 0
    first = capsys.readouterr().out
    assert main([*argv, "--no-plot", "--resume"]) == 0
    second = capsys.readouterr().out
    assert "(0 run now, 8 already there)" in second
    assert first.splitlines()[1:] == second.splitlines()[1:]


def test_sweep_plot_draws_the_figure_the_file_turns_off(
    scheduler: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With ``plot = false`` a sweep draws no figure, unless ``--plot FILE`` asks for one."""
    config = tmp_path / "camp.toml"
    config.write_text(CONFIG.replace("samples = 4", "samples = 2") + "\n[output]\nplot = false\n")
    argv = ["sweep", str(config), "--scheduler", scheduler, "--out", str(tmp_path / "r.csv"), "--quiet"]
    assert main(argv) == 0
    assert not (tmp_path / "r_summary.png").exists()
    figure = tmp_path / "asked.png"
    assert main([*argv, "--resume", "--plot", str(figure)]) == 0
    assert f"wrote {figure}" in capsys.readouterr().out and figure.stat().st_size > 1000
    assert main([*argv, "--resume", "--plot", str(figure), "--no-plot"]) == 2
    assert "--plot" in _one_line_error(capsys)


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--samples", "0"], "--samples must be a positive whole number; got 0"),
        (["--scheduler", "tcp://127.0.0.1:9", "--timeout", "1"], "did not answer within 1 s"),
        (["--workers", "0"], "--workers must be a positive whole number"),
        (["--timeout", "0"], "--timeout must be a positive number"),
    ],
)
def test_sweep_bad_input_is_one_line_and_exit_2(
    config: Path, tmp_path: Path, extra: list[str], words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A user's mistake in `sweep` prints one line saying what is wrong and exits with 2."""
    assert main(["sweep", str(config), "--out", str(tmp_path / "x.parquet"), "--quiet", *extra]) == 2
    assert words in _one_line_error(capsys)


def test_unknown_config_key_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An unknown key in the file is named, with the allowed keys, on one line."""
    path = tmp_path / "c.toml"
    path.write_text(CONFIG.replace("seed = 5", "seeed = 5"))
    assert main(["sweep", str(path)]) == 2
    line = _one_line_error(capsys)
    assert "unknown key 'seeed' in [campaign]; allowed: controllers, name, samples, seed" in line


@pytest.mark.parametrize(
    "argv, words",
    [
        (["run", "--row", "3"], "--from-sweep"),
        (["run", "--from-sweep", "nowhere.parquet"], "--row"),
        (["run", "--from-sweep", "nowhere.parquet", "--row", "1"], "nowhere.parquet: no such file"),
        (["run", "--preset", "missing.toml"], "--preset must be an existing preset file"),
    ],
)
def test_run_replay_options_fail_in_one_line(
    argv: list[str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Inconsistent or missing --from-sweep, --row and --preset are one-line errors with exit 2."""
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    assert words in _one_line_error(capsys)


def test_tune_writes_a_preset_that_run_accepts(
    scheduler: str, config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`tune` writes a preset with the best fields; `run --preset` runs it."""
    preset = tmp_path / "best.toml"
    assert main(["tune", str(config), "--scheduler", scheduler, "--out", str(preset), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "best objective" in text and f"afsmc run --preset {preset}" in text
    loaded = read_preset(preset)
    assert loaded.controller == "afsmc" and loaded.info["trials"] == 4
    assert 150.0 <= float(loaded.scenario.kp) <= 600.0 and 5000.0 <= loaded.scenario.kf_range[1] <= 9000.0
    trials = (tmp_path / "best.trials.csv").read_text().splitlines()
    assert len(trials) == 5 and trials[1].startswith("0,complete")  # the config's own fields first
    request = request_from_arguments(build_parser().parse_args(["run", "--preset", str(preset)]))
    assert request.scenario.kp == loaded.scenario.kp and request.controller == loaded.controller
    out = tmp_path / "run"
    assert main(["run", "--preset", str(preset), "--duration", "0.05", "--out", str(out)]) == 0
    assert (out / "planar_3dof_best_afsmc.json").is_file()


def test_tune_says_when_the_configs_own_fields_are_not_tried(
    scheduler: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A search space that leaves out the config's own K_p: the line says they were not tried
    (it printed 'the config's own fields: nan')."""
    config = tmp_path / "c.toml"
    config.write_text(CONFIG.replace("low = 150.0\nhigh = 600.0", "low = 500.0\nhigh = 900.0"))
    argv = ["tune", str(config), "--scheduler", scheduler, "--trials", "1", "--out", str(tmp_path / "p.toml")]
    assert main([*argv, "--quiet"]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert line.endswith("(the config's own fields lie outside the search space: not tried)"), line
    assert "nan" not in line


def test_tuning_with_one_trial_at_a_time_is_reproducible(
    scheduler: str, config: Path, tmp_path: Path
) -> None:
    """With parallel = 1, the same seed proposes the same trials and finds the same best fields."""
    from dataclasses import replace

    from afsmc.experiments.campaign import load_config, tune

    loaded = load_config(config)
    assert loaded.tuning is not None
    serial = loaded.with_changes(tuning=replace(loaded.tuning, parallel=1, trials=3))
    a = tune(serial, preset=tmp_path / "a.toml", scheduler=scheduler, progress=None)
    b = tune(serial, preset=tmp_path / "b.toml", scheduler=scheduler, progress=None)
    assert a.best_params == b.best_params and a.best_objective == b.best_objective
    assert [t["objective"] for t in a.trials] == [t["objective"] for t in b.trials]


def test_ctrl_c_stops_a_sweep_in_one_line_with_its_workers(tmp_path: Path) -> None:
    """A Ctrl-C (SIGINT to the terminal's process group) mid-sweep: exit 130, the resume hint and
    no worker's traceback (each worker printed one), and no worker process left behind."""
    import os
    import signal
    import subprocess
    import sys
    import time

    config = tmp_path / "c.toml"
    config.write_text(CONFIG.replace("samples = 4", "samples = 2000"))
    command = [str(Path(sys.executable).parent / "afsmc"), "sweep", str(config), "--out", "r.parquet"]
    proc = subprocess.Popen(  # SIGINT at its default: an xdist worker ignores it, which a child inherits
        [*command, "--workers", "1"],
        cwd=tmp_path,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.stderr is not None
    started = time.monotonic()
    for line in proc.stderr:  # the progress bar's first rows: the workers run
        if ("/4000 runs" in line and not line.startswith("sweep [-")) or time.monotonic() - started > 60:
            break
    os.killpg(proc.pid, signal.SIGINT)
    err = proc.stderr.read()
    assert proc.wait(timeout=60) == 130, err
    assert "Traceback" not in err and "continue with --resume" in err, err
    time.sleep(1.0)
    group = subprocess.run(["pgrep", "-a", "-g", str(proc.pid)], capture_output=True, text=True).stdout
    left = [line for line in group.splitlines() if "<defunct>" not in line]  # ended, not yet reaped
    assert left == [], left


#: A campaign file of one run, with lines to add to its [scenario] and [simulation] and after them.
SMALL = (
    '[campaign]\ncontrollers = ["afsmc"]\nsamples = 1\n\n[scenario]\nduration = 0.05\n{scenario}\n'
    "[simulation]\ndt = 1e-3\n{simulation}\n{rest}"
)


@pytest.mark.parametrize(
    ("parts", "words"),
    [
        ({"rest": "[uncertainty]\npayload = [2, 1]\n"}, "c.toml: uncertainty.payload: must be [low, high]"),
        ({"scenario": "kp = [1, 2]"}, "c.toml: scenario.kp: must be a scalar or 3 values (one per joint)"),
        (
            {"simulation": 'joints = ["nope"]'},
            "c.toml: simulation.joints: unknown joint 'nope'; known: joint1",
        ),
    ],
)
def test_a_campaign_files_value_refused_with_the_robot_names_file_and_key(
    parts: dict[str, str], words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A value checked once the robot is loaded (a gain per joint, a joint name) or a top-level
    [uncertainty] table is named by the file and its key as written ('kp must be ...' named
    neither; the [uncertainty] table was 'scenario.uncertainty')."""
    config = tmp_path / "c.toml"
    config.write_text(SMALL.format(**{"scenario": "", "simulation": "", "rest": "", **parts}))
    assert main(["sweep", str(config), "--out", str(tmp_path / "r.parquet"), "--workers", "1"]) == 2
    assert words in _one_line_error(capsys)
    assert not (tmp_path / "r.parquet").exists()
