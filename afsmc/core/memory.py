"""A run's large arrays: whether they fit in memory (:func:`check_run_fits`), on the kernel's small
pages, and the cycle collector kept to new objects.

numpy asks the kernel for transparent huge pages (``madvise(MADV_HUGEPAGE)``) for every array
of 4 MiB or more. Where the kernel grants them, the first touch of each 2 MiB page zeroes it
whole, and on the 2-core VMs this project is measured on that cost far more than 512 touches of
4 KiB pages: a 124 s planar_3dof run's log (320 MB) took 0.5-0.8 s of system time in a new
process with huge pages, 0.1-0.2 s without (docs/performance.md). A run writes its log once, in
order, so the pages' fewer TLB misses do not pay that back. A lockstep batch writes across its
runs' logs at every step, and there they do: it keeps numpy's huge pages.

:func:`small_pages` turns numpy's request off while it is open, and leaves it alone when the user
set ``NUMPY_MADVISE_HUGEPAGE``, numpy's own switch. numpy's setting is the process's: arrays that
other threads make meanwhile get small pages too (it changes no number, only where they lie).
"""

from __future__ import annotations

import gc
import os
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from numpy._core import multiarray

from afsmc.core.exceptions import InvalidParameterError

#: Doubles a run holds per joint and physics step at its peak: the log's eight signals, the error
#: and the result's derived arrays. `afsmc run` grew by 11-15 per joint-step on planar_3dof and
#: ur5 (maximum resident set of 64 s against 16 s runs, --log-rate full the most), rounded up [-].
PEAK_DOUBLES = 16

#: The environment variable with which numpy's user chooses huge pages or not (numpy's own).
NUMPY_SWITCH = "NUMPY_MADVISE_HUGEPAGE"

#: numpy's switch of the huge-page request, which returns the setting it replaces: private (numpy
#: ≥ 1.20), so a numpy without it leaves the blocks below without effect rather than afsmc unusable.
_set_huge_pages: Callable[[bool], bool] | None = getattr(multiarray, "_set_madvise_hugepage", None)
_lock = threading.Lock()
_inside = 0  # blocks open, in every thread
_before = True  # numpy's setting when the first of them opened


@contextmanager
def small_pages() -> Iterator[None]:
    """Within the block, numpy asks no huge pages for the arrays it makes; numpy's setting is
    restored when the last block open in any thread closes (blocks nest, and overlap across
    threads: a run beside its certificate). Nothing changes when ``NUMPY_MADVISE_HUGEPAGE`` is set,
    or on a numpy without the switch.
    """
    global _inside, _before
    switch = _set_huge_pages
    if switch is None or NUMPY_SWITCH in os.environ:
        yield
        return
    with _lock:
        if _inside == 0:
            _before = switch(False)
        _inside += 1
    try:
        yield
    finally:
        with _lock:
            _inside -= 1
            if _inside == 0:
                switch(_before)


_freezing = threading.Lock()
_frozen = 0  # blocks of collecting_new_only open, in every thread
_thaw = True  # whether the last block to close unfreezes (not when the process had frozen objects)


@contextmanager
def collecting_new_only() -> Iterator[None]:
    """Within the block, Python's cycle collector leaves alone every object made before it (and
    before any block open within it): they are frozen (``gc.freeze``) until the last block closes,
    which unfreezes them, unless the process had frozen objects of its own when the first opened
    (a host's ``gc.freeze`` before a fork): those, and the block's, then stay frozen.

    The collector scans every tracked object each time those that reached its oldest generation
    since its last full pass are a quarter of the ones there. A command starts with about 45 000
    (afsmc, Pinocchio, numpy); numba's and matplotlib's imports within it and a figure of 30 axes
    make several times as many, so that a default 12 s ur5 ``afsmc run`` spent 0.32-0.37 s in full
    passes, and its overview took 0.99 s to draw against 0.65 s with the objects before it frozen
    (docs/performance.md). Objects made inside the block are collected as usual; a cycle of older
    ones waits for its end.
    """
    global _frozen, _thaw
    with _freezing:
        if _frozen == 0:
            _thaw = gc.get_freeze_count() == 0
        gc.freeze()
        _frozen += 1
    try:
        yield
    finally:
        with _freezing:
            _frozen -= 1
            if _frozen == 0 and _thaw:
                gc.unfreeze()


def available_memory() -> int | None:
    """Bytes the system can give a new allocation without swapping (Linux's ``MemAvailable``);
    ``None`` where it does not say."""
    try:
        with open("/proc/meminfo", encoding="ascii") as info:
            for line in info:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def check_run_fits(duration: float, steps: int, joints: int) -> None:
    """Refuse a run whose signals cannot fit in memory: :data:`PEAK_DOUBLES` per joint and step
    against what the system has available now, so that it fails at once rather than when the
    kernel stops it, minutes into the run.

    Raises:
        InvalidParameterError: On ``duration``, with the sizes.
    """
    need = (steps + 1) * joints * PEAK_DOUBLES * 8
    available = available_memory()
    if available is not None and need > available:
        raise InvalidParameterError(
            "duration",
            duration,
            f"a run whose signals fit in memory: {steps + 1:.3g} samples of {joints} joints take about "
            f"{need / 1e9:.3g} GB and {available / 1e9:.3g} GB is available (a shorter run, or a larger dt)",
        )
