"""The one output writer: every file afsmc writes goes through :func:`atomic_file`.

A file is written to a temporary name in its target folder and renamed into place once
complete, so an interrupted or failed write leaves the old file (or none) and never half a
file. A directory is never replaced. Folders created for a file that then failed are
removed again. Files get the permissions of a plain ``open()`` (0666 minus the umask),
not the 0600 of a temporary file. JSON is written without NaN or Infinity: non-finite
numbers become ``null``.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

import numpy as np

from afsmc.core.exceptions import InvalidParameterError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_path(path: str | Path, field: str = "output") -> Path:
    """``path`` as a file that may be (re)written: not empty, not a directory, no file in its way.

    Nothing is created, so a command can check all its outputs before writing any.

    Raises:
        InvalidParameterError: The path is empty, names an existing directory, or one of
            its parent folders is a file.
    """
    if str(path).strip() == "":
        raise InvalidParameterError(field, str(path), "a file name (not empty)")
    path = Path(path)
    if path.is_dir():
        raise InvalidParameterError(field, str(path), "a file name, not an existing folder")
    check_folder(path.parent, field)
    return path


def check_folder(folder: str | Path, field: str = "output") -> Path:
    """``folder`` as a folder that exists or can be created (no file in its way), without creating it.

    Raises:
        InvalidParameterError: The name is empty, or it or one of its parents is a file.
    """
    if str(folder).strip() == "":
        raise InvalidParameterError(field, str(folder), "a folder name (not empty)")
    folder = Path(folder)
    for p in [folder, *folder.parents]:
        if p.exists() and not p.is_dir():
            raise InvalidParameterError(field, str(folder), f"a folder ({p} is a file)")
    return folder


def make_folder(folder: str | Path, field: str = "output") -> list[Path]:
    """Create ``folder`` and its missing parents; return the folders created (outermost first).

    Raises:
        InvalidParameterError: The name is empty, or a file is in the way.
    """
    folder = check_folder(folder, field)
    missing = [p for p in [folder, *folder.parents] if not p.exists()][::-1]
    folder.mkdir(parents=True, exist_ok=True)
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


@contextmanager
def atomic_file(path: str | Path, *, binary: bool = False) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on success it replaces ``path``, on error it is gone.

    Raises:
        InvalidParameterError: ``path`` is empty or an existing directory.
        OSError: The folder cannot be created or written.
    """
    path = check_output_path(path)
    created = make_folder(path.parent)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with open(fd, "wb") if binary else open(fd, "w", encoding="utf-8") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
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
