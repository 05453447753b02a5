"""Tests of afsmc.experiments.frontier: the fixed-gain frontier's geometry, and the claims made against it."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.experiments.frontier import (
    SETTINGS,
    Frontier,
    dominated,
    frontier_edge,
    frontier_iae,
    margins,
    outside,
    run_frontier,
    verdict,
)

#: Fixed gains of the claim tests' sweeps (the report runs 8).
CLAIM_POINTS = 4


def power_law(gains: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """IAE = 2/K and chattering = 3 K^1.5, two columns: the shape of a fixed-gain sweep."""
    iae, chattering = 2.0 / gains, 3.0 * gains**1.5
    return np.stack([iae, 2 * iae], axis=1), np.stack([chattering, chattering], axis=1)


def test_the_frontier_keeps_only_the_points_no_other_beats() -> None:
    """A point with more chattering and more IAE than another is not on the frontier."""
    edge = frontier_edge(np.array([3.0, 1.0, 2.0, 4.0]), np.array([1.0, 3.0, 3.5, 0.5]))
    np.testing.assert_array_equal(edge[0], [1.0, 3.0, 4.0])
    np.testing.assert_array_equal(edge[1], [3.0, 1.0, 0.5])


def test_log_log_interpolation_is_exact_on_a_power_law_and_flat_beyond_it() -> None:
    """Between sweep points the frontier of IAE ∝ 1/K against chattering ∝ K^1.5 is exact; beyond, flat."""
    gains = np.linspace(1.0, 2.0, 4)
    iae, chattering = power_law(gains)
    k = 1.37
    assert frontier_iae(chattering[:, 0], iae[:, 0], 3.0 * k**1.5) == pytest.approx(2.0 / k, rel=1e-12)
    assert frontier_iae(chattering[:, 0], iae[:, 0], 0.1) == pytest.approx(2.0)
    assert frontier_iae(chattering[:, 0], iae[:, 0], 1e3) == pytest.approx(1.0)


def test_a_point_below_the_frontier_is_outside_and_one_on_it_is_not() -> None:
    """A fixed gain's own point has margin 0; 10 % less IAE at the same chattering is outside."""
    gains = np.linspace(1.0, 2.0, 4)
    iae, chattering = power_law(gains)
    on, below = iae[2], 0.9 * iae[2]
    np.testing.assert_allclose(margins(iae, chattering, on, chattering[2]), 0.0, atol=1e-12)
    np.testing.assert_array_equal(outside(iae, chattering, on, chattering[2]), [False, False])
    np.testing.assert_allclose(margins(iae, chattering, below, chattering[2]), -np.log(0.9), rtol=1e-12)
    np.testing.assert_array_equal(outside(iae, chattering, below, chattering[2]), [True, True])


def test_a_point_past_the_least_chattering_gain_must_beat_its_iae() -> None:
    """Chattering less than every fixed gain, a point is outside only if its IAE beats the calmest gain's."""
    iae, chattering = power_law(np.linspace(1.0, 2.0, 4))
    calm = chattering[0] / 2.0
    assert not np.any(dominated(iae, chattering, iae[0] * 1.1, calm))
    np.testing.assert_array_equal(outside(iae, chattering, iae[0] * 1.1, calm), [False, False])
    np.testing.assert_array_equal(outside(iae, chattering, iae[0] * 0.9, calm), [True, True])


@pytest.fixture(scope="module")
def claimed() -> dict[str, Frontier]:
    """The frontier of each setting where the docs claim the frontier supervisor is outside it."""
    return {
        s.label: run_frontier(s, points=CLAIM_POINTS, supervisors=("frontier",))
        for s in SETTINGS
        if s.label in ("pick-and-place", "pick-and-place with the grasp", "realistic loop, tracking")
    }


@pytest.mark.parametrize(
    "label", ["pick-and-place", "pick-and-place with the grasp", "realistic loop, tracking"]
)
def test_the_frontier_supervisor_lies_outside_the_fixed_gain_frontier(
    claimed: dict[str, Frontier], label: str
) -> None:
    """In the sums over joints the frontier supervisor is below the fixed gains' frontier, beaten by none."""
    v = verdict(claimed[label], "frontier")
    assert v.outside[-1], v.margin


def test_with_the_grasp_it_is_outside_on_every_joint_by_a_tenth(claimed: dict[str, Frontier]) -> None:
    """Carrying the payload, each joint's IAE is at least 10 % below the frontier's at its chattering."""
    v = verdict(claimed["pick-and-place with the grasp"], "frontier")
    assert np.all(v.outside) and np.all(np.exp(v.margin) > 1.1), v.margin


@pytest.mark.parametrize("label", ["pick-and-place", "pick-and-place with the grasp"])
def test_against_its_own_mean_gain_it_chatters_less(claimed: dict[str, Frontier], label: str) -> None:
    """FSMC held at the frontier supervisor's mean gain chatters more on every joint and has more Σ IAE."""
    point, at_mean = claimed[label].adaptive["frontier"]
    v = verdict(claimed[label], "frontier")
    assert np.all(v.chattering_ratio < 1.0) and point.iae.sum() < at_mean.iae.sum(), v


def test_in_tracking_with_the_exact_state_no_supervisor_beats_the_top_gain() -> None:
    """Tracking's chattering hardly depends on K: neither supervisor is outside, K_high has the least IAE."""
    frontier = run_frontier(SETTINGS[0], points=CLAIM_POINTS)
    assert not any(verdict(frontier, name).outside[-1] for name in frontier.adaptive)
    top = frontier.fixed[-1].iae.sum()
    assert all(point.iae.sum() > top for point, _ in frontier.adaptive.values())


def test_the_frontier_figure_is_readable(claimed: dict[str, Frontier]) -> None:
    """The figure has a few tick labels per axis, no text drawn over another, and one legend entry
    for the fixed gains and one per AFSMC and its mean gain."""
    from figure_checks import overlapping_texts, tick_labels

    from afsmc.analysis.plotting import pyplot
    from afsmc.experiments.frontier.report import plot_frontier

    frontier = claimed["pick-and-place"]
    fig = plot_frontier(frontier)
    for axes in fig.axes:
        assert 1 <= len(tick_labels(axes.yaxis)) <= 8
    assert overlapping_texts(fig) == []
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[0] == "FSMC, fixed K_f" and len(labels) == 1 + 2 * len(frontier.adaptive)
    pyplot().close(fig)
