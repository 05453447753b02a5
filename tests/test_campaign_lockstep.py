"""Tests of afsmc.experiments.campaign.lockstep: a task's runs together give the rows of the runs alone."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from afsmc.experiments.campaign import parse_config
from afsmc.experiments.campaign.lockstep import run_lockstep
from afsmc.experiments.campaign.runs import RunSpec, run_batch
from afsmc.experiments.campaign.sweep import CampaignPlan, plan_campaign
from afsmc.experiments.campaign.tuning import evaluate
from afsmc.experiments.runner import CONTROLLERS


def _plan(samples: int, dt: float = 1e-4, **uncertain: Any) -> CampaignPlan:
    """Every controller on the tracking scenario for 0.2 s, on sampled plants and boards."""
    tables = uncertain or {
        "payload": {"distribution": "uniform", "low": 0.0, "high": 2.0},
        "friction_viscous": {"distribution": "uniform", "low": 2.0, "high": 8.0},
        "q0_offset": {"distribution": "normal", "mean": 0.0, "std": 0.01},
        "noise_q": {"distribution": "uniform", "low": 0.0, "high": 1e-4},
    }
    config = {
        "campaign": {"controllers": list(CONTROLLERS), "samples": samples, "seed": 5},
        "scenario": {"base": "tracking", "duration": 0.2},
        "simulation": {"dt": dt},
        "uncertain": tables,
    }
    return plan_campaign(parse_config(config, "test.toml"))


def assert_same_rows(got: list[dict[str, Any]], expected: list[dict[str, Any]]) -> None:
    """Equal rows, every column but the wall time (NaN equal to NaN)."""
    assert [row.keys() for row in got] == [row.keys() for row in expected]
    for a, b in zip(got, expected, strict=True):
        for name, value in b.items():
            if name == "wall_time":
                continue
            same = value == a[name] or (
                isinstance(value, float) and math.isnan(value) and math.isnan(a[name])
            )
            assert same, f"{name} of run {b['run']}: {a[name]!r} != {value!r}"


def test_rows_in_lockstep_are_the_reference_rows() -> None:
    """Every controller on four sampled plants (payload, friction, start, sensor noise): rows in lockstep
    equal those of the numpy reference run by run."""
    plan = _plan(4)
    rows = run_lockstep(plan.setup, plan.specs)
    assert {row["status"] for row in rows} >= {"ok"}
    assert_same_rows(rows, run_batch(plan.setup, plan.specs, engine="reference"))


def test_diverged_and_failed_runs_keep_their_rows() -> None:
    """In one task, runs that diverge stop with their 'diverged' rows, a run that cannot be built is an
    'error' row, and the others still reach the end with the reference rows."""
    plan = _plan(6, 5e-4, mass_scale={"distribution": "uniform", "low": 0.01, "high": 0.3})
    specs = [*plan.specs, RunSpec(len(plan.specs), 0, "pid", plan.specs[0].values)]
    rows = run_lockstep(plan.setup, specs)
    statuses = [row["status"] for row in rows]
    assert "diverged" in statuses and "ok" in statuses and statuses[-1] == "error"
    assert "unknown controller 'pid'" in rows[-1]["message"]
    ended = np.array([row["t_end"] for row in rows[:-1]])
    diverged = np.array(statuses[:-1]) == "diverged"
    assert np.all(ended[diverged] < 0.2) and np.all(ended[~diverged] == 0.2)
    assert_same_rows(rows, run_batch(plan.setup, specs, engine="reference"))


def test_a_tuning_trial_is_the_worst_of_its_samples() -> None:
    """A trial evaluated in lockstep has the objective, status and sample of the worst reference row."""
    plan = _plan(3)
    samples = [spec.values for spec in plan.specs if spec.controller == "afsmc"]
    trial = evaluate(plan.setup, "afsmc", samples, 1e-4)
    specs = [RunSpec(i, i, "afsmc", values) for i, values in enumerate(samples)]
    rows = run_batch(plan.setup, specs, engine="reference")
    objectives = [row["iae"] + 1e-4 * row["chattering"] for row in rows]
    assert trial["status"] == "ok" and trial["sample"] == int(np.argmax(objectives))
    assert trial["objective"] == max(objectives)
