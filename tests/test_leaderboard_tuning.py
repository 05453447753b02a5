"""Tests of the leaderboard's tuned track: the knobs, the objective, the studies and their resume."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afsmc import CONTROLLERS, RobotModel, design, get_scenario
from afsmc.design.equal_terms import equal_terms
from afsmc.experiments.leaderboard.contenders import KNOBS, SPACE, contender_gains
from afsmc.experiments.leaderboard.runs import BoardSetup, run_points
from afsmc.experiments.leaderboard.tuning import FAILED, Study, Tuner, trial_score, with_knobs

SETUP = BoardSetup({"base": "tracking", "duration": 0.2}, 2.5e-4, 1e-3, "euler", seed=1)


def test_every_controller_has_knobs_whose_ranges_hold_the_rule() -> None:
    """Each controller is tuned over its own knobs, and 1 (the rule itself) is inside every range."""
    assert set(KNOBS) == set(CONTROLLERS)
    assert all(set(k) <= set(SPACE) for k in KNOBS.values())
    assert all(low <= 1.0 <= high for low, high in SPACE.values())
    assert SPACE["gain"][1] == 1.0 and SPACE["loop"][1] == 1.0  # never beyond the budget or ρ


def test_knobs_move_the_gains_inside_the_rule() -> None:
    """No knobs is the rule; the surface knob scales the surface's poles; the gain knob a share of K̄."""
    plan = design(RobotModel.planar_arm(), get_scenario("tracking").with_changes(duration=0.5), 1e-3)
    rule, tuned = equal_terms(plan), contender_gains(plan, {"bandwidth": 2.0, "loop": 0.5, "gain": 0.5})
    np.testing.assert_array_equal(contender_gains(plan, {}).plan.k_r, rule.plan.k_r)
    np.testing.assert_allclose(tuned.plan.gains.kp, 2.0 * plan.gains.kp)
    np.testing.assert_allclose(tuned.plan.gains.ki, 4.0 * plan.gains.ki)
    assert tuned.plan.loop_gain_limit == pytest.approx(0.5 * plan.loop_gain_limit)
    np.testing.assert_allclose(tuned.plan.k_r, 0.5 * plan.kf_high)
    assert tuned.loop_gains()["smc-bl"] <= 0.5 * plan.loop_gain_limit * (1 + 1e-9)


def test_a_trial_that_leaves_the_budget_or_the_run_loses() -> None:
    """The objective is the run's inside the budget; a run over it, or not finished, scores above FAILED."""
    row = {"objective": 0.01, "status": "ok", "settled_ratio": 0.5, "over_budget": 0.0}
    assert trial_score(row) == 0.01  # the tolerance is the scores', not the tuner's
    assert trial_score({**row, "over_budget": 0.5}) >= FAILED
    assert trial_score({**row, "status": "diverged"}) >= FAILED
    assert trial_score({**row, "objective": math.inf}) >= FAILED


def test_a_resumed_study_asks_what_it_would_have_asked() -> None:
    """The first trial is the rule's; given the same recorded trials, two tuners ask the same next knobs."""
    study = Study("planar_3dof", "afsmc", 0)
    first = Tuner([study], 5, seed=3)
    spec = first.next_spec(study)
    assert spec is not None and dict(spec.knobs) == dict.fromkeys(KNOBS["afsmc"], 1.0)
    rows = []
    for _ in range(3):
        spec = first.next_spec(study)
        assert spec is not None
        rows.append(with_knobs(spec, run_points(SETUP, [spec])[0]))
        first.record(study, rows[-1])
    resumed = Tuner([study], 5, seed=3)
    for row in first.rows[study]:
        resumed.record(study, row)
    ahead, again = first.next_spec(study), resumed.next_spec(study)
    assert ahead is not None and again is not None and ahead.knobs == again.knobs
    top = min(first.rows[study], key=lambda r: r["score"])
    assert dict(first.best()["planar_3dof"]["afsmc"]) == {k: top[k] for k in KNOBS["afsmc"]}
