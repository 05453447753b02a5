"""What a resumable command (``sweep``, ``falsify``, ``leaderboard``) says about its stored results.

With ``--resume`` and nothing stored yet it says that it starts anew (a typo in ``--out`` would
otherwise start a long search from zero without a word), and on a Ctrl-C it says where the
results so far are and how to continue them, before the interrupt ends the command.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def resumable(results: Path, resume: bool, shown: str | Path | None = None) -> Iterator[None]:
    """The block that fills the store at ``results`` (named ``shown``, default ``results``)."""
    shown = results if shown is None else shown
    if resume and not results.exists():
        print(f"afsmc: note: --resume: nothing stored at {shown} yet; starting anew", file=sys.stderr)
    try:
        yield
    except KeyboardInterrupt:
        print(f"afsmc: results so far are in {shown}; continue with --resume", file=sys.stderr)
        raise
