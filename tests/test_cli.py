"""The command line: outputs of run and compare, and one-line errors with exit code 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from afsmc.cli import main


@pytest.mark.parametrize(
    "argv, field",
    [
        (["run", "--robot", "missing.urdf"], "missing.urdf"),
        (["run", "--scenario", "bogus"], "bogus"),
        (["run", "--controller", "pid"], "pid"),
        (["run", "--dt", "-1"], "dt"),
        (["run", "--dt", "1e-4", "--control-dt", "1.5e-4"], "--control-dt"),
        (["run", "--duration", "0"], "duration"),
        (["compare", "--scenario", "nope"], "nope"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    argv: list[str], field: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A user's mistake prints one line naming the offending value and exits with 2."""
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert field in err[0]


def test_unparsable_urdf_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A URDF that is not XML is reported in one line, without a traceback."""
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot")
    assert main(["run", "--robot", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.urdf" in err[0]


@pytest.mark.parametrize(
    ("argv", "said"),
    [
        (
            ["run", "--noise-q", "1e-5", "--out", "{out}"],
            "--noise-q must be left out on double_pendulum_continuous: ",
        ),
        (
            ["design", "--delay", "--json", "{out}/d.json"],
            "--delay must be left out on double_pendulum_continuous: ",
        ),
    ],
)
def test_a_digital_loop_on_continuous_joints_names_the_option_typed(
    argv: list[str], said: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The sensor reads joint angles: a loop option on a robot with continuous joints is refused
    naming that option (it named the library's digital_loop and printed its repr), before any run."""
    out = tmp_path / "out"
    typed = [a.replace("{out}", str(out)) for a in argv]
    assert main([*typed, "--robot", "double_pendulum_continuous"]) == 2
    last = capsys.readouterr().err.splitlines()[-1]
    assert last.startswith(f"afsmc: error: {said}") and "DigitalLoop(" not in last
    assert not out.exists()


def test_run_writes_result_metrics_and_plot(tmp_path: Path) -> None:
    """`afsmc run` writes the .npz result, the .json metrics and the .png figure."""
    code = main(
        ["run", "--scenario", "tracking", "--controller", "fsmc", "--duration", "0.2", "--out", str(tmp_path)]
    )
    assert code == 0
    stem = tmp_path / "planar_3dof_tracking_fsmc"
    assert stem.with_suffix(".npz").is_file() and stem.with_suffix(".png").is_file()
    metrics = json.loads(stem.with_suffix(".json").read_text())
    assert len(metrics["iae"]) == 3 and metrics["status"] == "ok"


def test_compare_json_has_the_documented_shape(tmp_path: Path) -> None:
    """`compare --json` holds each index as one value per joint for each controller."""
    out = tmp_path / "cmp.json"
    assert main(["compare", "--scenario", "tracking", "--duration", "0.2", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["scenario"] == "tracking" and data["dt"] == 1e-4 and data["duration"] == 0.2
    assert set(data["controllers"]) == {"smc", "fsmc", "afsmc"}
    for entry in data["controllers"].values():
        for key in ("iae", "itae", "iae_paper", "itae_paper", "max_abs_error", "rms_torque", "chattering"):
            assert len(entry[key]) == 3
        assert entry["engine"] == "fast" and "engine_fallback" not in entry


def test_compare_json_says_which_engine_ran_and_why(tmp_path: Path) -> None:
    """On the MuJoCo plant every controller ran on the reference engine, and its entry says why, as
    `run`'s JSON does (compare's had neither key)."""
    out = tmp_path / "cmp.json"
    argv = ["compare", "--plant", "mujoco", "--duration", "0.1", "--json", str(out)]
    assert main(argv) == 0
    for entry in json.loads(out.read_text())["controllers"].values():
        assert entry["engine"] == "reference" and "mujoco" in entry["engine_fallback"]
