"""A run's arrays on small pages: numpy's huge-page request off inside, restored after, a choice kept."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from overlapping import probed_after_the_first_closed

from afsmc import run_scenario
from afsmc.cli import main
from afsmc.core import memory
from afsmc.core.memory import NUMPY_SWITCH, small_pages

#: Simulated seconds after which a planar_3dof signal at dt = 1e-4 s fills one array of over 4 MiB,
#: the size from which numpy asks for huge pages.
LONG_ENOUGH = 20.0


SWITCH = memory._set_huge_pages
pytestmark = pytest.mark.skipif(SWITCH is None, reason="this numpy has no switch of its huge-page request")


def huge_pages_asked() -> bool:
    """numpy's setting: does it ask for huge pages for its large arrays?"""
    assert SWITCH is not None
    before = SWITCH(True)
    SWITCH(before)
    return before


@pytest.fixture
def numpy_asks() -> object:
    """numpy's request on, as numpy sets it by default, and no user's choice in the environment."""
    assert SWITCH is not None
    before = SWITCH(True)
    with pytest.MonkeyPatch.context() as patch:
        patch.delenv(NUMPY_SWITCH, raising=False)
        yield
    SWITCH(before)


def mapping_flags(array: np.ndarray) -> list[str]:
    """The kernel's flags (``VmFlags`` of /proc/self/smaps) of the mapping that holds ``array``'s data."""
    address = array.__array_interface__["data"][0]
    inside = False
    for line in Path("/proc/self/smaps").read_text().splitlines():
        head = line.split()[0]
        if "-" in head and not head.endswith(":"):
            low, high = (int(x, 16) for x in head.split("-"))
            inside = low <= address < high
        elif inside and head == "VmFlags:":
            return line.split()[1:]
    raise LookupError(f"no mapping holds address {address:#x}")


def test_the_request_is_off_inside_and_as_it_was_after(numpy_asks: object) -> None:
    """Inside the block numpy asks for no huge pages; after it, its setting is the one before, on or off."""
    with small_pages():
        assert not huge_pages_asked()
    assert huge_pages_asked()
    assert SWITCH is not None
    SWITCH(False)
    with small_pages():
        assert not huge_pages_asked()
    assert not huge_pages_asked()


def test_blocks_that_overlap_across_threads_restore_it_when_the_last_closes(numpy_asks: object) -> None:
    """A run beside its certificate: the block the first opened closes while the other's is still
    open, and the request stays off until that one closes too."""
    assert not probed_after_the_first_closed(small_pages, huge_pages_asked)
    assert huge_pages_asked()


def test_a_user_who_chose_keeps_numpys_setting(numpy_asks: object, monkeypatch: pytest.MonkeyPatch) -> None:
    """With NUMPY_MADVISE_HUGEPAGE set, the block changes nothing."""
    monkeypatch.setenv(NUMPY_SWITCH, "1")
    with small_pages():
        assert huge_pages_asked()


def test_a_runs_log_lies_on_small_pages(numpy_asks: object, monkeypatch: pytest.MonkeyPatch) -> None:
    """The run's signals lie in a mapping the kernel was not asked to back with huge pages (no
    ``hg`` flag), where the same run with the user's choice of numpy's request gets the flag."""
    monkeypatch.setenv(NUMPY_SWITCH, "1")
    asked = run_scenario("tracking", "afsmc", duration=LONG_ENOUGH)
    if "hg" not in mapping_flags(asked.tau):
        pytest.skip("this kernel marks no mapping for huge pages (no transparent huge pages)")
    monkeypatch.delenv(NUMPY_SWITCH)
    result = run_scenario("tracking", "afsmc", duration=LONG_ENOUGH)
    assert result.tau.nbytes > 4 * 2**20
    assert "hg" not in mapping_flags(result.tau)
    assert np.array_equal(result.tau, asked.tau)
    assert huge_pages_asked()


def test_a_command_restores_numpys_setting_after_a_users_mistake(numpy_asks: object) -> None:
    """``main`` leaves numpy's setting as it found it, also when the command refuses its input."""
    assert main(["run", "--duration", "-1"]) == 2
    assert huge_pages_asked()
