"""The one output writer: every file afsmc writes goes through :func:`atomic_file`.

A file is written to a temporary name in its target folder and renamed into place once
complete, so an interrupted or failed write leaves the old file (or none) and never half a
file. The files of one result are replaced whole: inside :func:`replaced_together`, each
waits in its temporary until all are complete, and only then do they replace the earlier
set, so a full disk halfway through leaves every earlier file as it was. A write that fails
names the file it was writing (:class:`~afsmc.core.exceptions.OutputFileError`), never the
temporary. A directory is never replaced. Folders created for a file that then failed are
removed again. Files get the permissions of a plain ``open()`` (0666 minus the umask), not
the 0600 of a temporary file. JSON is written without NaN or Infinity: non-finite numbers
become ``null``.
"""

from __future__ import annotations

import json
import math
import os
import secrets
import tempfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import IO, Any

import numpy as np

from afsmc.core.exceptions import InvalidParameterError, OutputFileError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_path(path: str | Path, field: str = "output") -> Path:
    """``path`` as a file that may be (re)written: not empty, not a directory, no file in its way,
    and in a folder where a file can be created.

    Nothing is left behind (the folder is probed with a temporary file, removed at once), so
    a command can check all its outputs before writing or running anything.

    Raises:
        InvalidParameterError: The path is empty, names an existing directory, one of its
            parent folders is a file, or no file can be created there (the reason is given).
    """
    path = _file_path(path, field)
    _probe(path.parent, field, str(path))
    return path


def check_not_input(path: Path, field: str, inputs: Iterable[str | Path]) -> Path:
    """``path``, refused when it is one of the command's input files: writing it would lose the input.

    Raises:
        InvalidParameterError: ``path`` is the same file as one of ``inputs``.
    """
    for given in inputs:
        if path.exists() and Path(given).exists() and path.samefile(given):
            raise InvalidParameterError(field, str(path), f"another file than the command's input {given}")
    return path


def check_folder(folder: str | Path, field: str = "output") -> Path:
    """``folder`` as a folder that exists or can be created (no file in its way), where files can be
    written, without creating it (it is probed like :func:`check_output_path`).

    Raises:
        InvalidParameterError: The name is empty, it or one of its parents is a file, or
            nothing can be created there (the reason is given).
    """
    folder = _folder_path(folder, field)
    _probe(folder, field, str(folder))
    return folder


def _file_path(path: str | Path, field: str) -> Path:
    """``path`` where a file can be written: not empty, not a folder, under folders only. The message
    names the path in the way (a folder where a command's file goes, or a file above it)."""
    if str(path).strip() == "":
        raise InvalidParameterError(field, str(path), "a file name (not empty)")
    path = Path(path)
    if path.is_dir():
        raise InvalidParameterError(
            field, str(path), "a path a file can be written at, not an existing folder"
        )
    blocking = _blocking_file(path.parent)
    if blocking is not None:
        raise InvalidParameterError(field, str(path), f"a path under folders ({blocking} is a file)")
    return path


def _folder_path(folder: str | Path, field: str) -> Path:
    if str(folder).strip() == "":
        raise InvalidParameterError(field, str(folder), "a folder name (not empty)")
    folder = Path(folder)
    blocking = _blocking_file(folder)
    if blocking is not None:
        raise InvalidParameterError(field, str(folder), f"a folder ({blocking} is a file)")
    return folder


def _blocking_file(folder: Path) -> Path | None:
    """The first of ``folder`` and its parents that exists and is not a folder (``None``: none is)."""
    return next((p for p in [folder, *folder.parents] if p.exists() and not p.is_dir()), None)


def _probe(folder: Path, field: str, shown: str) -> None:
    """Create and remove a file in ``folder`` (or a folder in its nearest existing parent)."""
    existing = next(p for p in [folder, *folder.parents, Path(".")] if p.exists())
    try:
        if existing == folder:
            fd, name = tempfile.mkstemp(dir=folder, prefix=".afsmc-probe.", suffix=".tmp")
            os.close(fd)
            os.unlink(name)
        else:
            os.rmdir(tempfile.mkdtemp(dir=existing, prefix=".afsmc-probe."))
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        expected = f"a path afsmc can write ({reason} in {existing})"
        raise InvalidParameterError(field, shown, expected) from None


def make_folder(folder: str | Path, field: str = "output") -> list[Path]:
    """Create ``folder`` and its missing parents; return the folders created (outermost first).

    Raises:
        InvalidParameterError: The name is empty, or a file is in the way.
        OutputFileError: The folder cannot be created.
    """
    folder = _folder_path(folder, field)
    missing = [p for p in [folder, *folder.parents] if not p.exists()][::-1]
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        remove_empty(missing)
        raise OutputFileError(str(folder), exc.strerror or str(exc)) from exc
    return missing


@contextmanager
def output_folder(folder: str | Path, field: str = "output") -> Iterator[Path]:
    """Create ``folder`` for a command's outputs; if the body fails, remove what it created if still empty."""
    created = make_folder(folder, field)
    try:
        yield Path(folder)
    except BaseException:
        remove_empty(created)
        raise


def remove_empty(folders: list[Path]) -> None:
    """Remove the folders of :func:`make_folder`'s list that are still empty (innermost first)."""
    for folder in reversed(folders):
        try:
            folder.rmdir()
        except OSError:
            return


class _Waiting:
    """The files of a :func:`replaced_together` block: each target and the temporary that will replace it."""

    def __init__(self) -> None:
        self.files: dict[Path, Path] = {}
        self.created: list[list[Path]] = []

    def add(self, target: Path, temporary: Path, created: list[Path]) -> None:
        superseded = self.files.pop(target, None)  # the same file written twice: the last one counts
        if superseded is not None:
            superseded.unlink(missing_ok=True)
        self.files[target] = temporary
        self.created.append(created)

    def discard(self) -> None:
        for temporary in self.files.values():
            temporary.unlink(missing_ok=True)
        for created in reversed(self.created):
            remove_empty(created)

    def commit(self) -> None:
        """Move every temporary into place; if one cannot be, put the earlier files back."""
        replaced: list[tuple[Path, Path | None]] = []
        try:
            for target, temporary in self.files.items():
                backup = _keep_earlier(target)
                try:
                    os.replace(temporary, target)
                except OSError as exc:
                    if backup is not None:
                        os.replace(backup, target)
                    raise OutputFileError(str(target), exc.strerror or str(exc)) from exc
                replaced.append((target, backup))
        except BaseException:
            for target, backup in reversed(replaced):
                if backup is None:
                    target.unlink(missing_ok=True)
                else:
                    os.replace(backup, target)
            self.discard()
            raise
        for _, backup in replaced:
            if backup is not None:
                backup.unlink(missing_ok=True)
        for folder in {target.parent for target in self.files}:
            _sync(folder)


def _keep_earlier(target: Path) -> Path | None:
    """A second name for the file at ``target`` (a hard link, else the file renamed); None without one."""
    if not target.exists():
        return None
    backup = target.with_name(f".{target.name}.{secrets.token_hex(4)}.old")
    try:
        os.link(target, backup)
    except OSError:  # no hard links on this filesystem: rename it (restored if the set fails)
        os.replace(target, backup)
    return backup


def _sync(folder: Path) -> None:
    """Flush a folder's entries (the renames) to disk, where the system allows it."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


_WAITING: ContextVar[_Waiting | None] = ContextVar("afsmc_files_waiting", default=None)


@contextmanager
def replaced_together() -> Iterator[None]:
    """Every file written in the block replaces its earlier version together with the others.

    Each file (through :func:`atomic_file`, so every writer of this module and
    :meth:`~afsmc.simulation.result.SimulationResult.save`) waits in a temporary beside its
    target until the block ends; then all are moved into place, the earlier files removed
    only after the last one is. If the block fails (a full disk, Ctrl-C), every temporary
    is removed and every earlier file stays byte for byte. A block inside another joins it.

    Raises:
        OutputFileError: A file could not be moved into place (the earlier ones are restored).
    """
    if _WAITING.get() is not None:
        yield
        return
    waiting = _Waiting()
    token = _WAITING.set(waiting)
    try:
        yield
    except BaseException:
        waiting.discard()
        raise
    finally:
        _WAITING.reset(token)
    waiting.commit()


def written_path(path: str | Path) -> Path:
    """Where the file just written to ``path`` can be read back: its temporary while it waits in a
    :func:`replaced_together` block (in the same folder), else ``path`` itself."""
    waiting = _WAITING.get()
    return Path(path) if waiting is None else waiting.files.get(Path(path), Path(path))


@contextmanager
def atomic_file(path: str | Path, *, binary: bool = False) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on success it replaces ``path``, on error it is gone.

    Inside :func:`replaced_together` the replacement waits for the end of that block.

    Raises:
        InvalidParameterError: ``path`` is empty or an existing directory.
        OutputFileError: The folder or the file cannot be created or written (a full disk,
            no permission); the message names ``path``.
    """
    path = _file_path(path, "output")
    created = make_folder(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        remove_empty(created)
        raise OutputFileError(str(path), exc.strerror or str(exc)) from exc
    waiting = _WAITING.get()
    try:
        try:
            with open(fd, "wb") if binary else open(fd, "w", encoding="utf-8") as f:
                yield f
                f.flush()
                os.fsync(f.fileno())
            os.chmod(tmp, 0o666 & ~_umask())
        except OSError as exc:  # the write itself failed: name the file, not the temporary
            raise OutputFileError(str(path), exc.strerror or str(exc)) from exc
        if waiting is not None:
            waiting.add(path, Path(tmp), created)
            return
        try:
            os.replace(tmp, path)
        except OSError as exc:
            raise OutputFileError(str(path), exc.strerror or str(exc)) from exc
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        remove_empty(created)
        raise


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; return the path."""
    with atomic_file(path) as f:
        f.write(text)
    return Path(path)


def write_figure(path: str | Path, figure: Any, dpi: float = 110, *, close: bool = False) -> Path:
    """Save a matplotlib figure atomically, in the format of the path's suffix (PNG without one).

    ``close`` closes the figure afterwards, written or not (pyplot keeps every open figure).
    """
    path = Path(path)
    try:
        with atomic_file(path, binary=True) as f:
            figure.savefig(f, format=path.suffix[1:].lower() or "png", dpi=dpi)
    finally:
        if close:
            import matplotlib.pyplot as plt

            plt.close(figure)
    return path


def finite_json(value: Any) -> Any:
    """``value`` with numpy types made plain and every non-finite float replaced by ``None``."""
    if isinstance(value, dict):
        return {str(k): finite_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return finite_json(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def json_text(value: Any) -> str:
    """Indented JSON of ``value`` with no NaN or Infinity (see :func:`finite_json`)."""
    return json.dumps(finite_json(value), indent=2, allow_nan=False, ensure_ascii=False)


def write_json(path: str | Path, value: Any) -> Path:
    """Write ``value`` as JSON (see :func:`json_text`) atomically; return the path."""
    return write_text(path, json_text(value) + "\n")
