"""Work begun in a thread beside the caller's, for work that holds no GIL for most of its time
(numpy's FFTs, zlib, the disk, the fast engine's compiled loop): on two cores or more it costs
the caller no wall time."""

from __future__ import annotations

import contextvars
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")


def in_thread(work: Callable[[], T], name: str) -> Future[T]:
    """``work()`` begun in a thread of its own (named ``afsmc-<name>``), awaited by the future's
    ``result()``, which raises its error if it raised one. It runs in a copy of the caller's
    context, so the files it writes inside a :func:`~afsmc.core.files.replaced_together` block
    wait with the block's."""
    pool = ThreadPoolExecutor(1, thread_name_prefix=f"afsmc-{name}")
    try:
        return pool.submit(contextvars.copy_context().run, work)
    finally:
        pool.shutdown(wait=False)
