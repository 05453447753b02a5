"""End-to-end properties of the paper's comparison and its ablation on the bundled arm (full-length runs)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.design.paper import get_scenario
from afsmc.experiments.ablation import Ablation, run_ablation
from afsmc.experiments.comparison import Comparison, compare
from afsmc.model.robot import RobotModel


@pytest.fixture(scope="module")
def tracking() -> Comparison:
    return compare(get_scenario("tracking"))


@pytest.fixture(scope="module")
def pick_place() -> Comparison:
    return compare(get_scenario("pick-place"))


@pytest.fixture(scope="module")
def ablations() -> dict[str, Ablation]:
    robot = RobotModel.planar_arm()
    return {name: run_ablation(get_scenario(name), robot) for name in ("tracking", "pick-place")}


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


def test_the_largest_gain_chatters_at_most_twice_the_papers(ablations: dict[str, Ablation]) -> None:
    """In tracking, FSMC at K_f = 7500 chatters at most twice FSMC at the paper's 5000 on every joint."""
    rows = ablations["tracking"]
    top, paper = rows.row("FSMC K_f = K_high").metrics, rows.row("FSMC K_f = design K_f").metrics
    np.testing.assert_array_equal(rows.row("FSMC K_f = K_high").mean_gain, 7500.0)
    assert np.all(top.chattering <= 2.0 * paper.chattering)


def test_afsmc_beats_fsmc_at_the_middle_of_its_range_in_tracking(ablations: dict[str, Ablation]) -> None:
    """With derived supervisor scales AFSMC's IAE and ITAE are below FSMC's at K_f = 5750 on every joint."""
    rows = ablations["tracking"]
    afsmc, mid = rows.row("AFSMC, derived scales").metrics, rows.row("FSMC K_f = mid").metrics
    assert np.all(afsmc.iae < mid.iae) and np.all(afsmc.itae < mid.itae)


@pytest.mark.parametrize("name", ["tracking", "pick-place"])
def test_the_strongest_fixed_gain_beats_afsmc(name: str, ablations: dict[str, Ablation]) -> None:
    """FSMC at the top of the range has a lower total IAE than AFSMC, whose gain is its higher mean gain."""
    rows = ablations[name]
    afsmc = rows.row("AFSMC, derived scales")
    assert np.sum(rows.row("FSMC K_f = K_high").metrics.iae) < np.sum(afsmc.metrics.iae)
    assert np.all(afsmc.mean_gain > rows.row("FSMC K_f = mid").mean_gain)
