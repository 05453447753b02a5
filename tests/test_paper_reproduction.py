"""End-to-end properties of the paper's comparison on the bundled arm, with Table 2 (full-length runs)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.design.paper import get_scenario
from afsmc.experiments.comparison import Comparison, compare


@pytest.fixture(scope="module")
def tracking() -> Comparison:
    return compare(get_scenario("tracking").with_changes(supervisor="paper"))


@pytest.fixture(scope="module")
def pick_place() -> Comparison:
    return compare(get_scenario("pick-place").with_changes(supervisor="paper"))


def test_tracking_orders_as_the_paper(tracking: Comparison) -> None:
    """On the 4 s tracking task IAE and ITAE order AFSMC < FSMC < SMC on every joint."""
    assert all(holds for _, _, holds in tracking.orderings())


def test_pick_place_orders_as_the_paper_but_for_joint_1_iae(pick_place: Comparison) -> None:
    """On pick-and-place every ordering holds except IAE of joint 1, where SMC's relay beats FSMC."""
    pattern = {(index, j): holds for index, j, holds in pick_place.orderings()}
    assert pattern == {(index, j): (index, j) != ("iae", 0) for index in ("iae", "itae") for j in range(3)}
    iae = {name: m.iae for name, m in pick_place.metrics.items()}
    assert iae["afsmc"][0] < iae["fsmc"][0] and iae["smc"][0] < iae["fsmc"][0]


@pytest.mark.parametrize("name", ["tracking", "pick_place"])
def test_fuzzy_laws_remove_chattering(name: str, request: pytest.FixtureRequest) -> None:
    """The chattering index of FSMC and AFSMC is at most 5 % of SMC's on every joint."""
    comparison: Comparison = request.getfixturevalue(name)
    ratios = comparison.chattering_ratios()
    assert max(ratios["fsmc"]) <= 0.05 and max(ratios["afsmc"]) <= 0.05


@pytest.mark.parametrize("name", ["tracking", "pick_place"])
def test_adaptation_adds_no_chattering(name: str, request: pytest.FixtureRequest) -> None:
    """AFSMC's chattering index is at most twice FSMC's on every joint (the gain filter breaks the ė loop)."""
    comparison: Comparison = request.getfixturevalue(name)
    ratio = comparison.metrics["afsmc"].chattering / comparison.metrics["fsmc"].chattering
    assert np.all(ratio <= 2.0), ratio


def test_all_runs_complete(tracking: Comparison, pick_place: Comparison) -> None:
    """Every controller finishes both scenarios with status ok and finite torque."""
    for comparison in (tracking, pick_place):
        for result in comparison.results.values():
            assert result.status == "ok", result.message
            assert np.all(np.isfinite(result.tau))
