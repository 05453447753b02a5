"""A progress bar on stderr: runs done, failures, rate and the time left.

On a terminal the bar redraws in place; elsewhere (CI logs, files) it prints a line at
every tenth of the work or every 30 s, whichever comes first.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


def format_duration(seconds: float) -> str:
    """``42s``, ``3m07s`` or ``2h05m``."""
    if seconds != seconds or seconds == float("inf"):
        return "?"
    s = round(seconds)
    if s < 60:
        return f"{s}s"
    if s < 3600:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s // 3600}h{(s % 3600) // 60:02d}m"


class ProgressBar:
    """Counts finished runs and shows them.

    Args:
        total: Runs in the whole campaign.
        done: Runs already recorded before this session (a resumed campaign).
        failed: Of those, runs that did not finish ``ok``.
        label: Word in front of the bar.
        unit: What is counted (``runs``, ``trials``).
        stream: Where to draw; ``None`` draws nothing.
        width: Characters of the bar itself.
        failure: What the count of runs not ``ok`` is called (``failed``; a leaderboard's runs
            that lose tracking are results: ``did not track``).
        work: The whole work of the runs, when they differ in cost (``reproduce``: its runs'
            steps): the time left is then the work left at the rate of the work done, each
            :meth:`update` giving its runs' work; ``None``: every run counts the same.
    """

    def __init__(
        self,
        total: int,
        done: int = 0,
        failed: int = 0,
        label: str = "sweep",
        unit: str = "runs",
        stream: TextIO | None = sys.stderr,
        width: int = 28,
        failure: str = "failed",
        work: float | None = None,
    ) -> None:
        self.total = total
        self.work, self.work_done = work, 0.0
        self.done = done
        self.failed = failed
        self.failure = failure
        #: Runs that lost as the command expected (``reproduce``'s comparison runs), not failures.
        self.expected = 0
        self.label = label
        self.unit = unit
        self.stream = stream
        self.width = width
        self._start_done = done
        self._start = time.perf_counter()
        self._tty = bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())
        self._last_draw = 0.0
        self._last_logged = -1

    def rate(self) -> float:
        """Units per second in this session."""
        elapsed = time.perf_counter() - self._start
        return (self.done - self._start_done) / elapsed if elapsed > 0 else 0.0

    def eta(self) -> float:
        """Estimated seconds left (inf before the first run of this session)."""
        if self.work is not None:
            rate = self.work_done / self.elapsed()
            return max(0.0, self.work - self.work_done) / rate if rate > 0 else float("inf")
        rate = self.rate()
        return max(0, self.total - self.done) / rate if rate > 0 else float("inf")

    def line(self) -> str:
        """The text of the bar."""
        fraction = min(1.0, self.done / self.total) if self.total else 1.0
        filled = round(self.width * fraction)
        bar = "#" * filled + "-" * (self.width - filled)
        left = "done" if self.done >= self.total else f"{format_duration(self.eta())} left"
        elapsed = format_duration(self.elapsed())
        expected = f", {self.expected} lost as expected" if self.expected else ""
        return (
            f"{self.label} [{bar}] {self.done}/{self.total} {self.unit}, {self.failed} {self.failure}"
            f"{expected}, {self.rate():.2f} {self.unit}/s, {elapsed} elapsed, {left}"
        )

    def elapsed(self) -> float:
        """Seconds since the bar was made [s]."""
        return time.perf_counter() - self._start

    def update(self, runs: int, failed: int, expected: int = 0, work: float = 0.0) -> None:
        """Count ``runs`` more finished runs: ``failed`` did not end ``ok``, ``expected`` lost as
        expected; ``work``: theirs, when the bar counts work."""
        self.done += runs
        self.work_done += work
        self.failed += failed
        self.expected += expected
        self._draw()

    def _draw(self, force: bool = False) -> None:
        if self.stream is None:
            return
        now = time.perf_counter()
        if self._tty:
            if force or now - self._last_draw >= 0.1 or self.done >= self.total:
                self.stream.write("\r" + self.line())
                self.stream.flush()
                self._last_draw = now
            return
        tenth = int(10 * self.done / self.total) if self.total else 10
        if force or tenth > self._last_logged or now - self._last_draw >= 30.0:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self._last_logged = tenth
            self._last_draw = now

    def start(self) -> None:
        """Show the bar before the first run finishes."""
        self._draw(force=True)

    def close(self) -> None:
        """Finish the line on a terminal."""
        if self.stream is not None and self._tty:
            self.stream.write("\r" + self.line() + "\n")
            self.stream.flush()
