"""The cycle collector kept to new objects within a block: old cycles wait for its end, new ones do not."""

from __future__ import annotations

import gc
import weakref
from pathlib import Path

from overlapping import probed_after_the_first_closed

from afsmc.cli import main
from afsmc.core.memory import collecting_new_only


class Node:
    """An object that can be part of a cycle and be watched through a weak reference."""

    other: Node | None = None


def cycle() -> weakref.ref[Node]:
    """A cycle of two nodes that nothing else refers to: only the collector frees it."""
    a, b = Node(), Node()
    a.other, b.other = b, a
    return weakref.ref(a)


def test_an_older_cycle_waits_for_the_block_and_a_new_one_does_not() -> None:
    """Inside the block a full collection frees a cycle made inside it but not one made before;
    after the block, the older one is freed and nothing is left frozen."""
    assert gc.get_freeze_count() == 0
    older = cycle()
    with collecting_new_only():
        newer = cycle()
        gc.collect()
        assert newer() is None
        assert older() is not None
    gc.collect()
    assert older() is None
    assert gc.get_freeze_count() == 0


def test_blocks_that_overlap_across_threads_keep_the_old_objects_until_the_last_closes() -> None:
    """The figure's block inside the command's, or another thread's: the first to close leaves the
    older objects frozen while another is open; the last one to close unfreezes them."""
    older = cycle()

    def alive() -> bool:
        gc.collect()
        return older() is not None

    assert probed_after_the_first_closed(collecting_new_only, alive)
    gc.collect()
    assert older() is None


def test_a_command_leaves_nothing_frozen(tmp_path: Path) -> None:
    """``main`` unfreezes what it froze, after a run that drew its figure and after a user's mistake."""
    assert main(["run", "--duration", "0.1", "--out", str(tmp_path), "--quiet"]) == 0
    assert gc.get_freeze_count() == 0
    assert main(["run", "--duration", "-1"]) == 2
    assert gc.get_freeze_count() == 0


def test_a_process_that_froze_its_objects_keeps_them_frozen() -> None:
    """A host that froze its heap (before forking workers) finds it frozen after a block: the block
    does not unfreeze what it did not freeze (it thawed the host's whole heap)."""
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with collecting_new_only():
            pass
        assert gc.get_freeze_count() >= frozen > 0
    finally:
        gc.unfreeze()
