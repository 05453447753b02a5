"""End-to-end properties of the paper's comparison on the bundled arm (full-length runs)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.design.paper import get_scenario
from afsmc.experiments.comparison import Comparison, compare


@pytest.fixture(scope="module")
def tracking() -> Comparison:
    return compare(get_scenario("tracking"))


@pytest.fixture(scope="module")
def pick_place() -> Comparison:
    return compare(get_scenario("pick-place"))


def test_tracking_orders_as_the_paper(tracking: Comparison) -> None:
    """On the 4 s tracking task IAE and ITAE order AFSMC < FSMC < SMC on every joint."""
    assert all(holds for _, _, holds in tracking.orderings())


@pytest.mark.parametrize("name", ["tracking", "pick_place"])
def test_fuzzy_laws_remove_chattering(name: str, request: pytest.FixtureRequest) -> None:
    """The chattering index of FSMC and AFSMC is at most 5 % of SMC's on every joint."""
    comparison: Comparison = request.getfixturevalue(name)
    ratios = comparison.chattering_ratios()
    assert max(ratios["fsmc"]) <= 0.05 and max(ratios["afsmc"]) <= 0.05


def test_all_runs_complete(tracking: Comparison, pick_place: Comparison) -> None:
    """Every controller finishes both scenarios without divergence, with bounded torque."""
    for comparison in (tracking, pick_place):
        for result in comparison.results.values():
            assert result.success
            assert np.all(np.isfinite(result.tau))


def test_supervisor_gain_stays_in_range(tracking: Comparison, pick_place: Comparison) -> None:
    """AFSMC's K_f stays within the supervisor's [4000, 7500] N·m over whole runs."""
    for comparison in (tracking, pick_place):
        gain = comparison.results["afsmc"].gain
        assert gain.min() >= 4000.0 - 1e-9 and gain.max() <= 7500.0 + 1e-9
