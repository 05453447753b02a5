"""What run, compare and reproduce write and print: honest files, honoured options, progress lines."""

from __future__ import annotations

import io
import json
import os
import re
import stat
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from test_result import synthetic

from afsmc import SimulationResult
from afsmc.cli import main
from afsmc.cli.progress import RunProgress
from afsmc.core.exceptions import AfsmcError, InvalidParameterError
from afsmc.core.files import replaced_together
from afsmc.experiments.reproduction import planned_work, result_work, write_report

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
    data = _strict_json(tmp_path / "planar_3dof_tracking_smc.json")
    assert data["status"] == "diverged" and "rad/s" in data["message"]
    assert None in data["iae"] or None in data["rms_torque"]
    assert (tmp_path / "planar_3dof_tracking_smc.png").stat().st_size > 0


def test_preset_flags_and_payload_are_honoured(tmp_path: Path) -> None:
    """With --preset, --payload changes the simulated plant and --kp changes the run (explicit flags win)."""
    preset = tmp_path / "p.toml"
    preset.write_text('[preset]\ncontroller = "smc"\n\n[scenario]\nbase = "tracking"\nduration = 0.05\n')
    assert main(["run", "--preset", str(preset), "--out", str(tmp_path / "a"), "--quiet"]) == 0
    flags = ["--payload", "50", "--kp", "500"]
    assert main(["run", "--preset", str(preset), *flags, "--out", str(tmp_path / "b"), "--quiet"]) == 0
    plain, changed = (_strict_json(tmp_path / d / "planar_3dof_p_smc.json") for d in ("a", "b"))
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


def test_a_figure_that_fails_beside_the_files_leaves_the_earlier_result_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The .npz and .json are written in a thread beside the figure: when the figure fails at once,
    the command waits for them before it gives up, so the earlier result stays byte for byte and no
    temporary is left behind."""
    from afsmc.analysis import plotting

    out = tmp_path / "out"
    assert main(["run", *SHORT, "--out", str(out), "--quiet"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def fail(*args: object, **kwargs: object) -> None:
        raise AfsmcError("the figure refused")

    def slow_save(result: SimulationResult, path: Path) -> Path:
        time.sleep(0.5)  # the figure fails first
        return save(result, path)

    save = SimulationResult.save
    monkeypatch.setattr(plotting, "plot_overview", fail)
    monkeypatch.setattr(SimulationResult, "save", slow_save)
    capsys.readouterr()
    assert main(["run", *SHORT, "--kp", "500", "--out", str(out), "--quiet"]) == 2
    assert not [t for t in threading.enumerate() if t.name.startswith("afsmc-files")]
    assert capsys.readouterr().err.splitlines()[-1] == "afsmc: error: the figure refused"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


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
    assert sorted(p.suffix for p in files) == [".json", ".npz", ".png", ".urdf"]
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o644 for p in files)


def test_compare_prints_one_progress_line_per_run_unless_quiet(capsys: pytest.CaptureFixture[str]) -> None:
    """compare names each finished run on stderr with the count, like sweep's bar; --quiet prints none
    (the certificate's warnings aside). Heartbeats ("compare: certifying the design, …", "… |
    simulating") may come between them when the machine is slow."""
    assert main(["compare", *SHORT]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("afsmc: warning:")]
    assert all(line.startswith("compare") for line in lines)
    runs = [line for line in lines if " | tracking: " in line]
    assert [line.split(" | ")[1] for line in runs] == [f"tracking: {c} ok" for c in ("smc", "fsmc", "afsmc")]
    assert runs[-1].startswith("compare [") and "3/3 runs" in runs[-1]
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
    """Each progress name says which scenario and section finished, once, as many as planned; report.md
    has no nan or inf and opens with the summary of the paper's claims; the figures it counts are the
    ones on disk and in the report."""
    names: list[str] = []
    works: list[float] = []
    failed: list[str] = []

    def progress(name: str, result: SimulationResult) -> None:
        names.append(name)
        works.append(result_work(result))
        if not result.success and not result.info.get("expected_loss"):
            failed.append(name)

    with replaced_together():  # as the CLI runs it: the files land when the command succeeds
        report = write_report(tmp_path, duration_scale=0.01, progress=progress, realistic_loops=False)
    assert report.figures == len(list(tmp_path.glob("*.png"))) == report.path.read_text().count("\n![") > 10
    assert len(names) == len(set(names)) and "tracking: smc" in names and "pick-place: smc" in names
    # the progress's plan is the runs, one by one, with the work of each (the ETA's weights)
    assert works == pytest.approx(planned_work(realistic_loops=False, duration_scale=0.01), rel=1e-9)
    assert any(name.startswith("frontier: pick-and-place with the grasp: FSMC K_f = ") for name in names)
    text = report.path.read_text().lower()
    assert len(report.summary) == 2 and "afsmc < fsmc < smc holds for" in report.summary[0].lower()
    assert text.index("## summary") < text.index("## tracking")
    # the summary counts the runs as the command's last line does, and names any that failed
    counts = re.search(
        r"- (\d+) runs: (\d+) ok, (\d+) lost tracking as expected \(comparison runs\), (\d+) failed", text
    )
    assert counts is not None, text[:800]
    runs, ok, expected, lost = map(int, counts.groups())
    assert (runs, lost) == (len(names), len(failed)) and ok + expected + lost == runs
    assert all(name.lower() in text.split("## tracking")[0] for name in failed)
    assert " nan" not in text and " inf" not in text and "nan %" not in text


def test_reproduce_refuses_a_dt_that_its_1_khz_section_cannot_use(tmp_path: Path) -> None:
    """A --dt that does not divide the realistic loops' 1 ms period is refused before any run or file."""
    with pytest.raises(InvalidParameterError, match="dt must be a divisor of the realistic loops"):
        write_report(tmp_path / "r", dt=3e-4)
    assert list(tmp_path.iterdir()) == []


def test_runs_of_two_robots_keep_both_results_and_a_rerun_says_it_replaces(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The default stem is <robot>_<scenario>_<controller>: ur5 then planar_3dof both stay; the same
    robot, scenario and controller again replaces its files with a notice on stderr."""
    for robot in ("ur5", "planar_3dof", "ur5"):
        assert main(["run", "--robot", robot, *SHORT, "--out", str(tmp_path), "--quiet"]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        f"{r}_tracking_afsmc.{k}" for r in ("planar_3dof", "ur5") for k in ("json", "npz", "png")
    ]
    err = capsys.readouterr().err
    assert err.count("afsmc: replacing") == 1 and "ur5_tracking_afsmc.npz, .json, .png" in err


def test_names_of_choices_are_case_insensitive(tmp_path: Path) -> None:
    """--controller AFSMC, --scenario TRACKING and the digital loop's --velocity OBSERVER (an option
    of a group, which was refused) are accepted, as --robot UR5 is."""
    argv = ["run", "--controller", "AFSMC", "--scenario", "TRACKING", "--velocity", "OBSERVER"]
    argv += ["--control-dt", "1e-3", *SHORT, "--out", str(tmp_path), "--quiet", "--no-plot"]
    assert main(argv) == 0
    record = json.loads((tmp_path / "planar_3dof_tracking_afsmc.json").read_text())
    assert record["digital_loop"].startswith("q̇ by model observer")


def test_run_prints_its_engine_and_the_command_time(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """The summary names the engine (and once why it fell back) and the wall time of the command."""
    assert main(["run", *SHORT, "--plant", "mujoco", "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    notes = [line for line in out.splitlines() if "reference engine" in line]
    assert len(notes) == 1
    assert "on the reference engine (the fast engine does not cover the mujoco plant" in out
    simulated = float(out.split(" simulated in ")[1].split(" s")[0])
    command = float(out.split("the command took ")[1].split(" s")[0])
    assert command >= simulated  # imports, design and the figure are counted


def test_a_watched_run_says_where_it_is_and_on_which_engine() -> None:
    """The heartbeat of a single run gives the simulated time out of its length, the rate and the engine."""
    from afsmc.design.paper import get_scenario
    from afsmc.experiments.runner import run_scenario
    from afsmc.simulation.watch import RunWatch

    watch = RunWatch()
    stream = io.StringIO()
    progress = RunProgress("run", 1, stream, every_run=False, watch=watch)
    assert progress.line().startswith("run: designing the run")
    result = run_scenario(
        get_scenario("tracking").with_changes(duration=0.1), "smc", engine="reference", watch=watch
    )
    assert (watch.engine, watch.fallback, watch.duration) == ("reference", None, pytest.approx(0.1))
    assert watch.time == pytest.approx(result.t[-1]) and watch.rate() > 0
    line = progress.line()
    assert line.startswith("run: 0.1 of 0.1 s simulated (100 %)") and line.endswith("reference engine")
    run_scenario(get_scenario("tracking").with_changes(duration=0.1), "smc", watch=watch)
    assert watch.engine == "fast"


def test_expected_losses_are_counted_apart_from_failures() -> None:
    """A run whose info says it may lose is 'lost tracking (as expected: why)', not a failure."""
    stream = io.StringIO()
    progress = RunProgress("reproduce", 2, stream, scenario=False)
    lost = synthetic()
    lost.status, lost.message = "lost tracking", "|e| of joint 3 reached 1 rad"
    lost.info["expected_loss"] = "a relay needs a faster loop than 1 kHz"
    progress.finished("planar, exact state: smc", lost)
    progress.finished("planar, exact state: fsmc", synthetic())
    first, second = stream.getvalue().splitlines()
    assert first.endswith("smc lost tracking (as expected: a relay needs a faster loop than 1 kHz)")
    assert "0 failed, 1 lost as expected" in second and "2/2 runs" in second


def test_compare_out_writes_the_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """compare --out DIR writes the six figures of a comparison, named by robot and scenario."""
    assert main(["compare", *SHORT, "--out", str(tmp_path), "--quiet"]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert len(names) == 6 and all(
        n.startswith("planar_3dof_tracking_") and n.endswith(".png") for n in names
    )
    assert "wrote 6 figures" in capsys.readouterr().out


def test_a_run_preparing_its_engine_says_so_and_the_rate_leaves_it_out() -> None:
    """Before its first step a watched run names its preparation; the time it took is counted in
    ``prepared``, and the rate is that of the steps after it."""
    from afsmc.simulation.fast.loop import PREPARING
    from afsmc.simulation.watch import RunWatch

    watch = RunWatch()
    progress = RunProgress("run", 1, io.StringIO(), every_run=False, watch=watch)
    watch.start(2.0, "fast", None)
    began = time.perf_counter()
    watch.preparing(PREPARING)
    time.sleep(0.2)
    assert progress.line().startswith(f"run: {PREPARING}, ")
    watch.reached(0.5)
    assert watch.stage == "" and watch.prepared >= 0.2
    assert watch.started >= began + watch.prepared  # the rate's clock starts after the preparation
    assert progress.line().startswith("run: 0.5 of 2 s simulated (25 %)")
