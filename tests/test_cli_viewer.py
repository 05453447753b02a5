"""The command line's viewer: ``afsmc animate`` and ``afsmc run --meshcat``."""

from __future__ import annotations

import re
import socket
import sys
from collections.abc import Iterator
from pathlib import Path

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


@pytest.fixture
def busy_port() -> Iterator[int]:
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen()
    yield int(sock.getsockname()[1])
    sock.close()


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run")
    assert main([*RUN, "--out", str(out)]) == 0
    return out / "tracking_afsmc.npz"


def test_animate_writes_a_self_contained_html_file(
    saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``animate RESULT --html FILE`` writes one page with the viewer inlined and exits 0."""
    page = tmp_path / "run.html"
    assert main(["animate", str(saved), "--html", str(page), "--speed", "0.5"]) == 0
    assert f"wrote {page}" in capsys.readouterr().out
    assert "MeshCat.Viewer" in page.read_text() and not re.search(r"<script[^>]*\ssrc=", page.read_text())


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


def test_animate_refuses_a_non_positive_speed(saved: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``--speed 0`` is one error line and exit 2, before any server starts."""
    assert main(["animate", str(saved), "--speed", "0", "--html", "x.html"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_run_with_meshcat_plays_and_still_saves(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``run --meshcat`` prints the viewer's loopback URL, plays the run and writes its files."""
    assert main([*RUN, "--meshcat", "--speed", "2", "--out", str(tmp_path)]) == 0
    assert re.search(r"^meshcat: http://127\.0\.0\.1:\d+/static/$", capsys.readouterr().out, re.MULTILINE)
    assert (tmp_path / "tracking_afsmc.npz").is_file()


def test_run_with_meshcat_on_a_busy_port_warns_in_one_line_and_completes(
    busy_port: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """When the server cannot start (port in use), the run completes and saves, with one warning line."""
    assert main([*RUN, "--meshcat", f"tcp://127.0.0.1:{busy_port}", "--out", str(tmp_path)]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if "meshcat" in line.lower()]
    assert len(warnings) == 1 and warnings[0].startswith("afsmc: warning:")
    assert (tmp_path / "tracking_afsmc.npz").is_file()


def test_run_with_meshcat_missing_warns_in_one_line_and_completes(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Without the meshcat package, ``run --meshcat`` warns once with the install hint and saves."""
    monkeypatch.setitem(sys.modules, "meshcat", None)
    assert main([*RUN, "--meshcat", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert err.count("afsmc: warning:") == 1 and "pip install meshcat" in err
    assert (tmp_path / "tracking_afsmc.npz").is_file()
