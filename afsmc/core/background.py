"""Work begun in a thread beside the caller's, for work that holds no GIL for most of its time
(numpy's FFTs, zlib, the disk, the fast engine's compiled loop): on two cores or more it costs
the caller no wall time."""

from __future__ import annotations

import contextvars
import threading
from collections.abc import Callable
from concurrent.futures import Future
from typing import TypeVar

T = TypeVar("T")


def in_thread(work: Callable[[], T], name: str) -> Future[T]:
    """``work()`` begun in a thread of its own (named ``afsmc-<name>``), awaited by the future's
    ``result()``, which raises its error if it raised one.

    It runs in a copy of the caller's context, so the files it writes inside a
    :func:`~afsmc.core.files.replaced_together` block wait with the block's. The thread is a
    daemon: a command stopped by Ctrl-C exits at once rather than wait for work whose result
    nobody will read (a first run's compilation of the certificate's model takes seconds).
    """
    future: Future[T] = Future()
    context = contextvars.copy_context()

    def run() -> None:
        if future.set_running_or_notify_cancel():
            try:
                future.set_result(context.run(work))
            except BaseException as error:  # the caller's to raise, from result()
                future.set_exception(error)

    threading.Thread(target=run, name=f"afsmc-{name}", daemon=True).start()
    return future
