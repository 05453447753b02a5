"""Progress of the simulations of ``run``, ``compare`` and ``reproduce`` on stderr, like ``sweep``'s bar,
and of the long steps of ``design`` (:func:`stages`).

Each finished run of ``compare`` and ``reproduce`` is one line naming it (scenario, loop
variant, controller) with the count, the rate and the time left. While a simulation takes
longer than :data:`QUIET_START` seconds a heartbeat line repeats every :data:`HEARTBEAT`
seconds (redrawn in place on a terminal), so a long ``run`` is not silent. ``--quiet``
turns all of it off.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TextIO

from afsmc.simulation.result import SimulationResult

#: Seconds a simulation runs before the first heartbeat line [s].
QUIET_START = 2.0
#: Seconds between heartbeat lines [s].
HEARTBEAT = 10.0


class RunProgress:
    """Counts the runs of one command and shows them on ``stream`` (nothing when it is ``None``).

    Args:
        command: The subcommand, in front of each line.
        total: Runs the command will make; ``None`` when not known ahead (``reproduce``): the
            lines then count runs without a bar or an estimate of the time left.
        stream: Where to write; ``None`` for ``--quiet``.
        every_run: Write a line for each finished run (``compare``, ``reproduce``); otherwise
            only when a heartbeat was shown (a long ``run``).
        scenario: Put the result's scenario before the name of each finished run (the names
            of ``reproduce``'s runs already say which section, scenario and loop they are).
    """

    def __init__(
        self,
        command: str,
        total: int | None,
        stream: TextIO | None = sys.stderr,
        every_run: bool = True,
        scenario: bool = True,
    ) -> None:
        # here, not at the top: the campaign package would load the compiled engine at start-up
        from afsmc.experiments.campaign.progress import ProgressBar

        self.command = command
        self.total = total
        self.bar = ProgressBar(max(1, total or 1), label=command, stream=None)
        self.stream = stream
        self.every_run = every_run
        self.scenario = scenario
        self.beats = 0
        self._tty = bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())
        self._lock = threading.Lock()

    def _write(self, text: str, final: bool) -> None:
        if self.stream is None:
            return
        with self._lock:
            if self._tty:
                self.stream.write("\r\x1b[K" + text + ("\n" if final else ""))
            else:
                self.stream.write(text + "\n")
            self.stream.flush()

    def finished(self, name: str, result: SimulationResult) -> None:
        """Count one finished run and name it: ``<scenario>: <name> <status>``."""
        self.bar.update(1, 0 if result.success else 1)
        if self.every_run or self.beats:
            status = result.status if result.success else f"{result.status} ({result.message})"
            what = f"{result.info.get('scenario')}: {name}" if self.scenario else name
            self._write(f"{self.line()} | {what} {status}", final=True)

    def line(self) -> str:
        """The counts: sweep's bar when the total is known, else runs done and the time taken."""
        from afsmc.experiments.campaign.progress import format_duration

        if self.total is not None:
            return self.bar.line()
        bar = self.bar
        elapsed = format_duration(bar.elapsed())
        rate = f"{bar.rate():.2f} runs/s"
        return f"{self.command}: {bar.done} runs, {bar.failed} failed, {rate}, {elapsed} elapsed"

    @contextmanager
    def running(self, start: float = QUIET_START, every: float = HEARTBEAT) -> Iterator[None]:
        """While the body runs longer than ``start`` seconds, write the bar every ``every`` seconds."""

        def beat() -> None:
            self.beats += 1
            self._write(f"{self.line()} | simulating", final=False)

        with beating(beat, self.stream is not None, start, every):
            yield


@contextmanager
def beating(beat: Callable[[], None], on: bool, start: float, every: float) -> Iterator[None]:
    """Call ``beat`` after ``start`` seconds and then every ``every`` seconds while the body runs."""
    stop = threading.Event()

    def loop() -> None:
        wait = start
        while not stop.wait(wait):
            beat()
            wait = every

    thread = threading.Thread(target=loop, name="afsmc-progress", daemon=True)
    if on:
        thread.start()
    try:
        yield
    finally:
        stop.set()
        if thread.is_alive():
            thread.join()


@contextmanager
def stages(
    command: str, stream: TextIO | None, start: float = QUIET_START, every: float = HEARTBEAT
) -> Iterator[Callable[[str], None]]:
    """A long step without a count (``design``): while it runs longer than ``start`` seconds, one
    line every ``every`` seconds naming what it is doing and the time taken. Yields the function
    the step calls with each stage's name."""
    from afsmc.experiments.campaign.progress import format_duration

    began, doing = time.perf_counter(), ["starting"]

    def beat() -> None:
        if stream is not None:
            stream.write(f"{command}: {doing[0]}, {format_duration(time.perf_counter() - began)} elapsed\n")
            stream.flush()

    with beating(beat, stream is not None, start, every):
        yield lambda stage: doing.__setitem__(0, stage)
