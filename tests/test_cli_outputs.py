"""What run, compare and reproduce write and print: honest files, honoured options, progress lines."""

from __future__ import annotations

import io
import json
import os
import stat
import time
from pathlib import Path

import numpy as np
import pytest
from test_result import synthetic

from afsmc import SimulationResult
from afsmc.cli import main
from afsmc.cli.progress import RunProgress
from afsmc.core.exceptions import AfsmcError, InvalidParameterError
from afsmc.experiments.reproduction import write_report

SHORT = ["--duration", "0.05"]


def _strict_json(path: Path) -> dict:  # type: ignore[type-arg]
    def refuse(constant: str) -> None:
        raise ValueError(f"{constant} in {path}")

    data = json.loads(path.read_text(), parse_constant=refuse)
    assert isinstance(data, dict)
    return data


def test_a_diverged_run_exits_1_with_null_metrics_and_a_figure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A run that blows up (values up to 1e308 and inf) writes strict JSON with null metrics, and a figure."""
    from afsmc.experiments.run_request import RunRequest

    def blow_up(self: RunRequest, *args: object, **kwargs: object) -> SimulationResult:
        result = synthetic()
        result.e[-10:], result.tau[-10:], result.q[-1] = 1e308, np.inf, np.nan
        result.status, result.message = "diverged", "joint speed norm beyond 1000 rad/s"
        result.info.update(scenario="tracking", controller="smc")
        return result

    monkeypatch.setattr(RunRequest, "run", blow_up)
    assert main(["run", "--controller", "smc", *SHORT, "--out", str(tmp_path), "--quiet"]) == 1
    data = _strict_json(tmp_path / "tracking_smc.json")
    assert data["status"] == "diverged" and "rad/s" in data["message"]
    assert None in data["iae"] or None in data["rms_torque"]
    assert (tmp_path / "tracking_smc.png").stat().st_size > 0


def test_preset_flags_and_payload_are_honoured(tmp_path: Path) -> None:
    """With --preset, --payload changes the simulated plant and --kp changes the run (explicit flags win)."""
    preset = tmp_path / "p.toml"
    preset.write_text('[preset]\ncontroller = "smc"\n\n[scenario]\nbase = "tracking"\nduration = 0.05\n')
    assert main(["run", "--preset", str(preset), "--out", str(tmp_path / "a"), "--quiet"]) == 0
    flags = ["--payload", "50", "--kp", "500"]
    assert main(["run", "--preset", str(preset), *flags, "--out", str(tmp_path / "b"), "--quiet"]) == 0
    plain, changed = (_strict_json(tmp_path / d / "p_smc.json") for d in ("a", "b"))
    assert "payload 50 kg" in changed["plant"] and "payload" not in plain["plant"].replace("payload 0", "")
    assert changed["iae"] != plain["iae"]
    assert (tmp_path / "b" / "plant.urdf").is_file()


def test_a_run_that_fails_after_starting_leaves_no_empty_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """When the simulation fails, the output folders the command created are removed again."""
    from afsmc.experiments.run_request import RunRequest

    def fail(self: RunRequest, *args: object, **kwargs: object) -> None:
        raise AfsmcError("the plant refused")

    monkeypatch.setattr(RunRequest, "run", fail)
    assert main(["run", *SHORT, "--out", str(tmp_path / "new" / "out")]) == 2
    assert capsys.readouterr().err.splitlines() == ["afsmc: error: the plant refused"]
    assert list(tmp_path.iterdir()) == []


def test_compare_json_creates_its_folder_and_writes_nothing_without_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`compare --json ur5/cmp.json` creates ur5/ (with plant.urdf); without --json no file is written."""
    monkeypatch.chdir(tmp_path)
    assert main(["compare", "--payload", "1", *SHORT, "--quiet"]) == 0
    assert list(tmp_path.iterdir()) == []
    assert main(["compare", "--payload", "1", *SHORT, "--json", "arm/cmp.json", "--quiet"]) == 0
    assert sorted(p.name for p in (tmp_path / "arm").iterdir()) == ["cmp.json", "plant.urdf"]
    data = _strict_json(tmp_path / "arm" / "cmp.json")
    assert {c["status"] for c in data["controllers"].values()} == {"ok"}


def test_written_files_honour_the_umask(tmp_path: Path) -> None:
    """The .npz, .json, .png and plant.urdf of a run are 0666 minus the umask."""
    old = os.umask(0o022)
    try:
        assert main(["run", "--payload", "1", *SHORT, "--out", str(tmp_path), "--quiet"]) == 0
    finally:
        os.umask(old)
    files = sorted(tmp_path.iterdir())
    assert [p.suffix for p in files] == [".urdf", ".json", ".npz", ".png"]
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o644 for p in files)


def test_compare_prints_one_progress_line_per_run_unless_quiet(capsys: pytest.CaptureFixture[str]) -> None:
    """compare names each finished run on stderr with the count, like sweep's bar; --quiet prints none
    (the certificate's warnings aside)."""
    assert main(["compare", *SHORT]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("afsmc: warning:")]
    assert [line.split(" | ")[1] for line in lines] == [f"tracking: {c} ok" for c in ("smc", "fsmc", "afsmc")]
    assert lines[-1].startswith("compare [") and "3/3 runs" in lines[-1]
    assert main(["compare", *SHORT, "--quiet"]) == 0
    assert all(line.startswith("afsmc: warning:") for line in capsys.readouterr().err.splitlines())


def test_a_long_run_shows_a_heartbeat_and_its_end() -> None:
    """While a run outlasts the start delay the bar repeats, and the run then ends with a line."""
    stream = io.StringIO()
    progress = RunProgress("run", 1, stream, every_run=False)
    with progress.running(start=0.01, every=0.01):
        time.sleep(0.1)
    progress.finished("afsmc", synthetic())
    lines = stream.getvalue().splitlines()
    assert len(lines) >= 3 and all(line.startswith("run [") for line in lines)
    assert lines[-1].endswith("| None: afsmc ok") and "1/1 runs" in lines[-1]


def test_reproduce_names_the_section_of_each_run_and_writes_no_nan(tmp_path: Path) -> None:
    """Each progress name says which scenario and section finished, once; report.md has no nan or inf."""
    names: list[str] = []
    path = write_report(
        tmp_path, duration_scale=0.01, progress=lambda name, _: names.append(name), realistic_loops=False
    )
    assert len(names) == len(set(names)) and "tracking: smc" in names and "pick-place: smc" in names
    assert any(name.startswith("tracking ablation: ") for name in names)
    text = path.read_text().lower()
    assert " nan" not in text and " inf" not in text and "nan %" not in text


def test_reproduce_refuses_a_dt_that_its_1_khz_section_cannot_use(tmp_path: Path) -> None:
    """A --dt that does not divide the realistic loops' 1 ms period is refused before any run or file."""
    with pytest.raises(InvalidParameterError, match="dt must be a divisor of the realistic loops"):
        write_report(tmp_path / "r", dt=3e-4)
    assert list(tmp_path.iterdir()) == []
