"""Compile generated C into a shared library once, in a cache folder, and load it with ctypes.

A library is named by a hash of the compiler, the flags and every file's text, so that the
first use compiles and later ones (in this process or another) load the file already
there; a change to any source compiles again. The compiler is ``$CC`` or ``cc``; the cache
folder is ``$AFSMC_CACHE_DIR``, else ``$XDG_CACHE_HOME/afsmc``, else ``~/.cache/afsmc``. The
code is compiled with :data:`FLAGS` (every warning an error) and linked against libm only.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

from afsmc.core.exceptions import CompilerError

#: The flags every generated file compiles with (the issue's contract: warning-free under -Werror).
FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-O2")
_SUFFIX = ".dylib" if sys.platform == "darwin" else ".so"


def find_compiler() -> str:
    """The C compiler's path: ``$CC`` or ``cc`` on the PATH.

    Raises:
        CompilerError: None is found (the message says how to provide one).
    """
    name = os.environ.get("CC") or "cc"
    path = shutil.which(name)
    if path is None:
        raise CompilerError([], f"{name!r} is not on the PATH (install gcc or clang, or set CC)")
    return path


def cache_folder() -> Path:
    """Where compiled libraries are kept (see the module docstring)."""
    if os.environ.get("AFSMC_CACHE_DIR"):
        return Path(os.environ["AFSMC_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "afsmc"


def compile_command(compiler: str, sources: list[str], output: str, extra: tuple[str, ...] = ()) -> list[str]:
    """The command that builds ``output``, a shared library, from ``sources``."""
    return [compiler, *FLAGS, *extra, "-fPIC", "-shared", "-o", output, *sources, "-lm"]


def shared_library(name: str, files: Mapping[str, str], folder: Path | None = None) -> Path:
    """The shared library built from ``files`` (file name -> text; the ``.c`` ones are compiled).

    Args:
        name: Stem of the library's file name.
        files: Sources and headers, compiled together in one folder.
        folder: The cache folder; ``None``: :func:`cache_folder`.

    Raises:
        CompilerError: No compiler, or it failed (its output is in the message).
    """
    compiler = find_compiler()
    digest = hashlib.sha256("\0".join([compiler, *FLAGS]).encode())
    for file_name in sorted(files):
        digest.update(f"\0{file_name}\0{files[file_name]}".encode())
    folder = cache_folder() if folder is None else folder
    target = folder / f"lib{name}-{digest.hexdigest()[:16]}{_SUFFIX}"
    if target.is_file():
        return target
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder, prefix=f".{name}-") as work:
        for file_name, text in files.items():
            (Path(work) / file_name).write_text(text, encoding="utf-8")
        sources = sorted(f for f in files if f.endswith(".c"))
        output = Path(work) / target.name
        command = compile_command(compiler, sources, str(output))
        try:
            done = subprocess.run(command, cwd=work, capture_output=True, text=True, check=False)
        except OSError as exc:
            raise CompilerError(command, str(exc)) from exc
        if done.returncode != 0:
            raise CompilerError(command, done.stderr or done.stdout)
        os.replace(output, target)
    return target


def load_library(path: Path) -> ctypes.CDLL:
    """The shared library at ``path``, loaded (once per process: the loader keeps it)."""
    return ctypes.CDLL(str(path))
