"""A call that must return: a server that should refuse to start would otherwise wait forever."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def returned_within(seconds: float, call: Callable[[], T]) -> T:
    """``call()``'s result, run in a daemon thread; a failure when it has not returned within ``seconds``."""
    results: list[T] = []
    thread = threading.Thread(target=lambda: results.append(call()), daemon=True)
    thread.start()
    thread.join(seconds)
    assert results, f"the call did not return within {seconds:g} s (a server waiting for its clients?)"
    return results[0]
