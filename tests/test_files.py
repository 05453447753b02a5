"""The one output writer (afsmc.core.files): atomic replacement, folders, permissions, strict JSON."""

from __future__ import annotations

import json
import math
import os
import stat
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import (
    atomic_file,
    check_output_path,
    json_text,
    output_folder,
    write_figure,
    write_json,
    write_text,
)

SEEDS = range(12)


class SimulatedCrashError(Exception):
    """Raised inside a write to stand for a crash, a full disk or Ctrl-C."""


def _random_bytes(rng: np.random.Generator) -> bytes:
    return rng.integers(0, 256, size=int(rng.integers(0, 5000)), dtype=np.uint8).tobytes()


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


@pytest.fixture
def umask() -> Iterator[int]:
    """A umask of 027 for the test, restored afterwards."""
    old = os.umask(0o027)
    yield 0o027
    os.umask(old)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("error", [SimulatedCrashError, KeyboardInterrupt])
def test_an_interrupted_write_leaves_the_old_file_intact(seed: int, error: type, tmp_path: Path) -> None:
    """Whatever was written before the interruption, the old content stays and no temporary file is left."""
    rng = np.random.default_rng(seed)
    path = tmp_path / "result.bin"
    old = _random_bytes(rng)
    path.write_bytes(old)
    with pytest.raises(error), atomic_file(path, binary=True) as f:
        f.write(_random_bytes(rng))
        raise error()
    assert path.read_bytes() == old
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize("seed", SEEDS)
def test_a_completed_write_replaces_the_file_whole(seed: int, tmp_path: Path) -> None:
    """A write that completes leaves exactly the new content and nothing beside it."""
    rng = np.random.default_rng(seed)
    path = tmp_path / "result.bin"
    path.write_bytes(_random_bytes(rng))
    new = _random_bytes(rng)
    with atomic_file(path, binary=True) as f:
        f.write(new)
    assert path.read_bytes() == new
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.bin"]


def test_an_interrupted_write_removes_the_folders_it_created(tmp_path: Path) -> None:
    """Folders made for a file whose write failed are removed again; folders that existed stay."""
    with pytest.raises(SimulatedCrashError), atomic_file(tmp_path / "a" / "b" / "c.txt") as f:
        f.write("partial")
        raise SimulatedCrashError()
    assert list(tmp_path.iterdir()) == []


def test_a_folder_is_never_replaced(tmp_path: Path) -> None:
    """Writing to a path that is a folder is refused, naming it, and the folder keeps its files."""
    (tmp_path / "out.json").mkdir()
    (tmp_path / "out.json" / "keep").write_text("x")
    with pytest.raises(InvalidParameterError, match=r"not an existing folder; got '.*out.json'"):
        write_json(tmp_path / "out.json", {"a": 1})
    assert (tmp_path / "out.json" / "keep").read_text() == "x"


@pytest.mark.parametrize(
    ("path", "message"),
    [("", "output must be a file name \\(not empty\\); got ''"), ("afile/x.json", "afile is a file")],
)
def test_check_output_path_refuses_without_creating(
    path: str, message: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """An empty path, or one under a file, is refused before anything is created."""
    monkeypatch.chdir(tmp_path)
    Path("afile").write_text("x")
    with pytest.raises(InvalidParameterError, match=message):
        check_output_path(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_output_folder_is_removed_after_a_failure_only_when_empty(tmp_path: Path) -> None:
    """A command's output folder vanishes if it fails before writing, and stays once it holds a file."""
    with pytest.raises(SimulatedCrashError), output_folder(tmp_path / "new" / "out"):
        raise SimulatedCrashError()
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(SimulatedCrashError), output_folder(tmp_path / "kept") as folder:
        write_text(folder / "a.txt", "done")
        raise SimulatedCrashError()
    assert (tmp_path / "kept" / "a.txt").read_text() == "done"


def test_files_get_the_permissions_of_the_umask(umask: int, tmp_path: Path) -> None:
    """Written files are 0666 minus the umask (not the 0600 of a temporary file)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure()
    paths = [
        write_text(tmp_path / "a.txt", "x"),
        write_json(tmp_path / "a.json", {}),
        write_figure(tmp_path / "a.png", fig),
    ]
    plt.close(fig)
    for path in paths:
        assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask, path
    assert (tmp_path / "a.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _strict(text: str) -> object:
    def refuse(constant: str) -> None:
        raise ValueError(f"{constant} in JSON")

    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, np.float64("nan"), np.array([1.0, np.inf])])
def test_json_never_holds_nan_or_infinity(value: object, tmp_path: Path) -> None:
    """Non-finite numbers, plain or numpy, nested or not, are written as null: the file is strict JSON."""
    path = write_json(tmp_path / "m.json", {"iae": value, "nested": [{"x": value}], "ok": 1.5})
    data = _strict(path.read_text())
    assert isinstance(data, dict) and data["ok"] == 1.5
    assert "NaN" not in path.read_text() and "Infinity" not in path.read_text()
    assert _strict(json_text(value)) in (None, [1.0, None])
