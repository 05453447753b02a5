"""The one output writer (afsmc.core.files): atomic replacement, folders, permissions, strict JSON."""

from __future__ import annotations

import json
import math
import os
import shlex
import stat
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.core.exceptions import InvalidParameterError, OutputFileError
from afsmc.core.files import (
    atomic_file,
    check_output_path,
    json_text,
    output_folder,
    replaced_together,
    write_figure,
    write_json,
    write_text,
    written_path,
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
    [
        ("", "output must be a file name \\(not empty\\); got ''"),
        ("afile/x.json", "output must be a path under folders \\(afile is a file\\); got 'afile/x.json'"),
    ],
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


def test_files_replaced_together_wait_for_the_end_of_the_block(tmp_path: Path) -> None:
    """In replaced_together no earlier file changes before the block ends; then all have their new content."""
    old = {name: f"old {name}" for name in ("a.npz", "b.json")}
    for name, text in old.items():
        (tmp_path / name).write_text(text)
    with replaced_together():
        write_text(tmp_path / "a.npz", "new a.npz")
        write_text(tmp_path / "b.json", "new b.json")
        write_text(tmp_path / "c.png", "new c.png")
        assert {p.name: p.read_text() for p in tmp_path.iterdir() if not p.name.startswith(".")} == old
        assert written_path(tmp_path / "a.npz").read_text() == "new a.npz"
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == {
        name: f"new {name}" for name in ("a.npz", "b.json", "c.png")
    }


@pytest.mark.parametrize("error", [SimulatedCrashError, KeyboardInterrupt])
def test_a_set_that_fails_halfway_leaves_every_earlier_file(error: type, tmp_path: Path) -> None:
    """A failure after some files of a set are complete replaces none of them and leaves no temporary."""
    (tmp_path / "a.npz").write_bytes(b"earlier a")
    (tmp_path / "b.json").write_bytes(b"earlier b")
    with pytest.raises(error), replaced_together():
        write_text(tmp_path / "a.npz", "new a")
        with atomic_file(tmp_path / "b.json") as f:
            f.write("half of b")
            raise error()
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == {
        "a.npz": b"earlier a",
        "b.json": b"earlier b",
    }


def test_a_file_that_cannot_be_created_is_named_not_its_temporary(tmp_path: Path) -> None:
    """A write into a folder that takes no files (/proc) names the file asked for, never a temporary."""
    with pytest.raises(OutputFileError, match=r"^cannot write /proc/x\.json: ") as caught:
        write_json("/proc/x.json", {})
    assert ".tmp" not in str(caught.value)
    with pytest.raises(InvalidParameterError, match=r"a path afsmc can write .*; got '/proc/x\.json'"):
        check_output_path("/proc/x.json", "--json")


FULL_DISK_SCRIPT = """
import hashlib, json, resource, signal, sys
from pathlib import Path
from afsmc.cli import main
folder, limit = Path(sys.argv[1]), int(sys.argv[2])
out = folder / "out"
first = main(["run", "--duration", "0.05", "--quiet", "--out", str(out)])
before = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(out.iterdir())}
if limit:  # no tmpfs: a file size limit instead (a write beyond it fails with EFBIG)
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
second = main(["run", "--duration", "0.3", "--quiet", "--out", str(out)])
after = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(out.iterdir())}
print(json.dumps({"codes": [first, second], "before": before, "after": after}))
"""


def _run_sizes(folder: Path) -> dict[str, int]:
    """The sizes of the two results of FULL_DISK_SCRIPT, written on an ordinary disk [bytes]."""
    sizes = {}
    for stem, duration in (("first", "0.05"), ("second", "0.3")):
        assert main(["run", "--duration", duration, "--quiet", "--out", str(folder / stem)]) == 0
        sizes.update({f"{stem} {p.suffix[1:]}": p.stat().st_size for p in (folder / stem).iterdir()})
    return sizes


#: Exit code of the shell when the tmpfs cannot be mounted.
NO_NAMESPACE = 97


def _pages(size: int) -> int:
    return -(-size // 4096)


def _on_a_small_disk(folder: Path, pages: int) -> tuple[dict[str, object], str]:
    """FULL_DISK_SCRIPT on a tmpfs of ``pages`` pages mounted at ``folder`` (in a user and mount
    namespace); where namespaces are not allowed, under RLIMIT_FSIZE of that size instead."""
    python = shlex.quote(sys.executable)
    mount = f"mount -t tmpfs -o size={4 * pages}k tmpfs {shlex.quote(str(folder))}"
    namespace = ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c"]
    done = subprocess.run(
        [*namespace, f"{mount} || exit {NO_NAMESPACE}; exec {python} - {shlex.quote(str(folder))} 0"],
        input=FULL_DISK_SCRIPT,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode == NO_NAMESPACE or done.stderr.startswith("unshare:"):  # not allowed here
        done = subprocess.run(
            [sys.executable, "-", str(folder), str(4096 * pages)],
            input=FULL_DISK_SCRIPT,
            capture_output=True,
            text=True,
            check=False,
        )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1]), done.stderr


def test_a_full_disk_during_run_leaves_the_earlier_result_byte_identical(tmp_path: Path) -> None:
    """`afsmc run --out DIR` over an earlier result on a disk that fills up before its figure is
    written: exit 2, one error line naming the file, and the earlier .npz, .json, .png byte for byte."""
    sizes = _run_sizes(tmp_path / "sizes")
    # Room for the earlier result, the new .npz and .json and part of the new figure: files
    # replaced one by one, the new .npz and .json would land and the figure fail beside the
    # old one (the old .npz and .json freed are less than the new figure).
    earlier = {k: _pages(v) for k, v in sizes.items() if k.startswith("first")}
    new = {k.split()[1]: _pages(v) for k, v in sizes.items() if k.startswith("second")}
    room = new["png"] - earlier["first npz"] - earlier["first json"]
    assert room > 2, sizes  # the sizes leave a window where one-by-one replacement fails halfway
    pages = sum(earlier.values()) + new["npz"] + new["json"] + room // 2
    disk = tmp_path / "disk"
    disk.mkdir()
    outcome, err = _on_a_small_disk(disk, pages)
    errors = [line for line in err.strip().splitlines() if line.startswith("afsmc: error")]
    assert outcome["codes"] == [0, 2], err
    assert outcome["after"] == outcome["before"], err
    assert len(errors) == 1 and errors[0].startswith("afsmc: error: cannot write "), err
    assert "/out/planar_3dof_tracking_afsmc." in errors[0] and ".tmp" not in errors[0], err
