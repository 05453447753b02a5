"""Blocks that overlap across threads, as a run's beside its certificate's: a probe of the state between."""

from __future__ import annotations

import threading
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import TypeVar

T = TypeVar("T")


def probed_after_the_first_closed(
    block: Callable[[], AbstractContextManager[object]], probe: Callable[[], T]
) -> T:
    """``probe()`` in another thread whose ``block()`` is still open, after this thread's, which opened
    first, has closed."""
    opened, first_closed, probed = threading.Event(), threading.Event(), []

    def beside() -> None:
        with block():
            opened.set()
            first_closed.wait(10.0)
            probed.append(probe())

    with block():
        thread = threading.Thread(target=beside)
        thread.start()
        assert opened.wait(10.0)
    first_closed.set()
    thread.join(10.0)
    assert len(probed) == 1, "the other thread did not probe"
    return probed[0]
