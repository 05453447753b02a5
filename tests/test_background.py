"""Work in a thread beside the caller's: its result or its error, the caller's context, never in the way."""

from __future__ import annotations

import threading
from contextvars import ContextVar

import pytest

from afsmc.core.background import in_thread

WHO: ContextVar[str] = ContextVar("who", default="nobody")


def test_the_work_runs_beside_the_caller_in_its_context_and_gives_its_result() -> None:
    """The work goes on while the caller does (it waits for an event the caller sets after the call),
    sees the caller's context variables, and runs in a daemon thread named after it."""
    WHO.set("the caller")
    started = threading.Event()

    def work() -> tuple[bool, str, str, bool]:
        thread = threading.current_thread()
        return started.wait(10.0), WHO.get(), thread.name, thread.daemon

    future = in_thread(work, "probe")
    started.set()
    assert future.result(timeout=10.0) == (True, "the caller", "afsmc-probe", True)


def test_the_works_error_is_raised_by_its_result() -> None:
    """An error of the work is the caller's, raised from result() as it was raised."""

    def refuse() -> None:
        raise ValueError("the work refused")

    with pytest.raises(ValueError, match="the work refused"):
        in_thread(refuse, "probe").result(timeout=10.0)
