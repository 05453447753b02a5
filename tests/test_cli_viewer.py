"""The command line's viewer: ``afsmc animate`` and ``afsmc run --meshcat``."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from afsmc.cli import main

#: meshcat's server module imports a deprecated pyzmq name when the viewer is imported.
pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")

RUN = ["run", "--duration", "0.2", "--dt", "1e-3"]


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    """``run`` draws its overview with pyplot; leave no figure open for later tests."""
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run")
    assert main([*RUN, "--out", str(out)]) == 0
    return out / "planar_3dof_tracking_afsmc.npz"


def test_animate_writes_a_self_contained_html_file(
    saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``animate RESULT --html FILE`` writes one page with the viewer inlined and exits 0."""
    page = tmp_path / "run.html"
    assert main(["animate", str(saved), "--html", str(page), "--speed", "0.5"]) == 0
    assert f"wrote {page}" in capsys.readouterr().out
    assert "MeshCat.Viewer" in page.read_text() and not re.search(r"<script[^>]*\ssrc=", page.read_text())


def test_animate_on_another_robot_of_the_same_size_warns_in_one_line(
    saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A result shown on a robot other than its own (here its URDF under another name) says so on
    one line; on its own robot, by name or as a copy of its file elsewhere, it does not."""
    from afsmc.model.robot import bundled_urdf

    other = tmp_path / "other_arm.urdf"
    other.write_text(bundled_urdf().read_text())
    page = tmp_path / "run.html"
    assert main(["animate", str(saved), "--robot", str(other), "--html", str(page)]) == 0
    warned = capsys.readouterr().err.strip().splitlines()
    assert warned == ["afsmc: warning: the result is a run of planar_3dof, shown on other_arm"]
    copy = tmp_path / "elsewhere" / "planar_3dof.urdf"  # the same file in another place: no warning
    copy.parent.mkdir()
    copy.write_text(bundled_urdf().read_text())
    for robot in ("planar_3dof", str(copy)):
        assert main(["animate", str(saved), "--robot", robot, "--html", str(page)]) == 0
        assert capsys.readouterr().err == ""


def test_animate_live_prints_a_loopback_url(saved: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``animate RESULT`` without --html plays in a server on 127.0.0.1 whose URL it prints."""
    assert main(["animate", str(saved), "--hold", "0"]) == 0
    assert re.search(r"^meshcat: http://127\.0\.0\.1:\d+/static/$", capsys.readouterr().out, re.MULTILINE)


@pytest.mark.parametrize("content", [b"not a result", b""])
def test_animate_on_a_file_that_is_not_a_result_is_one_line_and_exit_2(
    content: bytes, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A file that is not a saved result gives one error line naming it, and exit code 2."""
    bogus = tmp_path / "bogus.npz"
    bogus.write_bytes(content)
    assert main(["animate", str(bogus)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bogus.npz" in err and "not an afsmc result" in err


def test_run_with_meshcat_plays_and_still_saves(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``run --meshcat`` prints the viewer's loopback URL, plays the run and writes its files."""
    assert main([*RUN, "--meshcat", "--speed", "2", "--out", str(tmp_path)]) == 0
    assert re.search(r"^meshcat: http://127\.0\.0\.1:\d+/static/$", capsys.readouterr().out, re.MULTILINE)
    assert (tmp_path / "planar_3dof_tracking_afsmc.npz").is_file()


def test_run_with_meshcat_on_a_busy_port_warns_in_one_line_and_completes(
    busy_port: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """When the server cannot start (port in use), the run completes and saves, with one warning line."""
    assert main([*RUN, "--meshcat", f"tcp://127.0.0.1:{busy_port}", "--out", str(tmp_path)]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "meshcat" in line.lower()]
    assert len(warnings) == 1 and warnings[0].startswith("afsmc: warning:")
    assert (tmp_path / "planar_3dof_tracking_afsmc.npz").is_file()


def test_run_with_meshcat_missing_warns_in_one_line_and_completes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without the meshcat package, ``run --meshcat`` warns once with the install hint and saves."""
    monkeypatch.setitem(sys.modules, "meshcat", None)
    assert main([*RUN, "--meshcat", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    viewer = [line for line in err.splitlines() if "Meshcat" in line]
    assert len(viewer) == 1 and viewer[0].startswith("afsmc: warning:") and "pip install meshcat" in err
    assert (tmp_path / "planar_3dof_tracking_afsmc.npz").is_file()


def exit_code(argv: list[str]) -> int | str | None:
    """``main(argv)``'s exit code, also when argparse exits with SystemExit."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def _set(name: str, row: int, value: float) -> Callable[[dict[str, np.ndarray]], None]:
    def change(arrays: dict[str, np.ndarray]) -> None:
        arrays[name][row] = value

    return change


def _drop_rows(arrays: dict[str, np.ndarray]) -> None:
    arrays["q"] = arrays["q"][:150]


#: Bad inputs to ``animate``: how the saved result is spoiled (or None), extra arguments, and the
#: field and value the one error line must name.
BAD_ANIMATE = {
    "q is NaN": (_set("q", 4, np.nan), [], "q", "nan"),
    "q_d is infinite": (_set("q_d", 9, np.inf), [], "q_d", "inf"),
    "t is NaN": (_set("t", 2, np.nan), [], "t", "nan"),
    "t goes back": (_set("t", 5, -1.0), [], "t", "-1.0"),
    "q is shorter than t": (_drop_rows, [], "q has shape (150, 3)", "(201,)"),
    "speed 1e-300": (None, ["--speed", "1e-300"], "speed", "1e-300"),
    "speed 1e-7 (15 M frames)": (None, ["--speed", "1e-7"], "speed", "1e-07"),
    "speed 0": (None, ["--speed", "0"], "--speed", "'0'"),
    "speed -1": (None, ["--speed", "-1"], "--speed", "'-1'"),
    "speed nan": (None, ["--speed", "nan"], "--speed", "'nan'"),
    "speed inf": (None, ["--speed", "inf"], "--speed", "'inf'"),
    "speed not a number": (None, ["--speed", "fast"], "--speed", "'fast'"),
    "hold -5": (None, ["--hold", "-5"], "--hold", "'-5'"),
    "hold nan": (None, ["--hold", "nan"], "--hold", "'nan'"),
    "hold 1e308": (None, ["--hold", "1e308"], "--hold", "'1e308'"),
    "q columns of another robot": (None, ["--robot", "ur5"], "q has 3 columns", "6"),
}


@pytest.mark.parametrize("case", list(BAD_ANIMATE), ids=list(BAD_ANIMATE))
def test_animate_refuses_bad_input_in_one_line_and_writes_nothing(
    case: str, saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A bad result or option: exit 2, one stderr line naming field and value, files left as they were."""
    spoil, extra, field, value = BAD_ANIMATE[case]
    result = saved
    if spoil is not None:
        with np.load(saved) as npz:
            arrays = {name: np.array(npz[name]) for name in npz.files}
        spoil(arrays)
        result = tmp_path / "spoiled.npz"
        np.savez(result, **arrays)
    page = tmp_path / "run.html"
    page.write_text("an earlier page")
    before = sorted(tmp_path.iterdir())
    assert exit_code(["animate", str(result), "--html", str(page), *extra]) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and "Traceback" not in captured.err and captured.out == ""
    assert field in lines[0] and value in lines[0], lines[0]
    assert sorted(tmp_path.iterdir()) == before and page.read_text() == "an earlier page"
