"""Compile generated C into a shared library once, in a cache folder, and load it with ctypes.

An object file is named by a hash of the compiler, the flags and the texts of its source
and of the headers it includes, a library by the hash of its objects, so that the first
use compiles and later ones (in this process or another) load the file already there; a
change to any source compiles again what it touches. The compiler is ``$CC`` or ``cc``; the cache
folder is ``$AFSMC_CACHE_DIR``, else ``$XDG_CACHE_HOME/afsmc``, else ``~/.cache/afsmc``. The
code is compiled with :data:`FLAGS` (every warning an error) and linked against libm only.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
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
_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)
#: The name of a C++ compiler driver (g++, clang++, c++, x86_64-linux-gnu-g++-12, g++-mp-13,
#: x86_64-w64-mingw32-g++-posix, cxx, Intel's icpx, Cray's and Sun's CC), which refuses ``-std=c99``
#: and the C the generator writes.
_CPP_DRIVER = re.compile(r"(\+\+|^cxx|^icpx|^CC)(-[\w.]+)*$")


def find_compiler() -> str:
    """The C compiler's path: ``$CC`` or ``cc`` on the PATH.

    Raises:
        CompilerError: None is found (the message says how to provide one).
    """
    name = os.environ.get("CC") or "cc"
    path = shutil.which(name)
    if path is None:
        raise CompilerError(
            [], f"no C compiler: {name!r} is not on the PATH (install gcc or clang, or set CC)"
        )
    if _CPP_DRIVER.search(Path(name).name):
        raise CompilerError(
            [],
            f"CC={name!r} is a C++ compiler; the generated code is C99: set CC to a C compiler (gcc, clang)",
        )
    return path


def cache_folder() -> Path:
    """Where compiled libraries are kept (see the module docstring)."""
    if os.environ.get("AFSMC_CACHE_DIR"):
        return Path(os.environ["AFSMC_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "afsmc"


def _digest(*parts: str) -> str:
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode())
        digest.update(b"\0")
    return digest.hexdigest()[:16]


def _included(text: str, headers: Mapping[str, str], found: set[str] | None = None) -> set[str]:
    """The local headers (``#include "..."``) a file includes, and those they include."""
    found = set() if found is None else found
    for name in _INCLUDE.findall(text):
        if name in headers and name not in found:
            found.add(name)
            _included(headers[name], headers, found)
    return found


def _run(command: list[str], work: str) -> None:
    try:
        done = subprocess.run(command, cwd=work, capture_output=True, text=True, check=False)
    except OSError as exc:
        raise CompilerError(command, str(exc)) from exc
    if done.returncode != 0:
        raise CompilerError(
            command, done.stderr or done.stdout or f"it printed nothing; exit status {done.returncode}"
        )


def _object(compiler: str, source: str, files: Mapping[str, str], folder: Path) -> Path:
    """``source`` compiled to position-independent code, once per text of it and of its headers."""
    headers = {n: t for n, t in files.items() if n.endswith(".h")}
    needed = sorted(_included(files[source], headers))
    key = _digest(compiler, *FLAGS, source, files[source], *(f"{n}\0{headers[n]}" for n in needed))
    target = folder / "objects" / f"{Path(source).stem}-{key}.o"
    if target.is_file():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".build-") as work:
        for name in [source, *needed]:
            (Path(work) / name).write_text(files[name], encoding="utf-8")
        output = Path(work) / target.name
        _run([compiler, *FLAGS, "-fPIC", "-c", "-o", str(output), source], work)
        os.replace(output, target)
    return target


def shared_library(name: str, files: Mapping[str, str], folder: Path | None = None) -> Path:
    """The shared library built from ``files`` (file name -> text; the ``.c`` ones are compiled).

    Each source is compiled on its own (once per text of it and of the headers it
    includes, so a file shared by several libraries is compiled once), then they are linked.

    Args:
        name: Stem of the library's file name.
        files: Sources and headers.
        folder: The cache folder; ``None``: :func:`cache_folder`.

    Raises:
        CompilerError: No compiler, or it failed (its output is in the message), or the cache
            folder cannot be written (the message names it and ``AFSMC_CACHE_DIR``).
    """
    compiler = find_compiler()
    folder = cache_folder() if folder is None else folder
    try:
        objects = [
            _object(compiler, source, files, folder) for source in sorted(files) if source.endswith(".c")
        ]
        target = folder / f"lib{name}-{_digest(compiler, *(o.name for o in objects))}{_SUFFIX}"
        if target.is_file():
            return target
        with tempfile.TemporaryDirectory(dir=folder, prefix=f".{name}-") as work:
            output = Path(work) / target.name
            _run([compiler, "-shared", "-o", str(output), *(str(o) for o in objects), "-lm"], work)
            os.replace(output, target)
    except OSError as exc:
        reason = f"the cache folder {folder} cannot be written ({exc.strerror or exc}); set AFSMC_CACHE_DIR"
        raise CompilerError([], reason) from exc
    return target


def load_library(path: Path) -> ctypes.CDLL:
    """The shared library at ``path``, loaded (once per process: the loader keeps it)."""
    return ctypes.CDLL(str(path))
