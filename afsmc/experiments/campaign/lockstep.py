"""A campaign task in lockstep: its runs designed one by one, then simulated together.

The runs of a task share the campaign's robot, so their controllers share a nominal model
and advance together on the fast loop (:func:`afsmc.simulation.fast.simulate_lockstep`):
one batched RNEA for all controllers, one ABA per plant (each sample's plant differs).
Samples that differ only in what the design does not read share their design
(:func:`~afsmc.experiments.campaign.runs.cached_design`). Each row is the one
:func:`~afsmc.experiments.campaign.runs.run_one` gives, but for its wall time, which is the
task's shared equally among its runs. A run that cannot be built
is an ``"error"`` row; a run that diverges stops alone with its ``"diverged"`` row.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from afsmc.experiments.campaign.runs import (
    RunSetup,
    RunSpec,
    build_run,
    cached_design,
    error_row,
    result_row,
    run_one,
)
from afsmc.experiments.runner import PreparedRun, prepare_run
from afsmc.simulation.fast import LockstepRun, simulate_lockstep
from afsmc.simulation.result import SimulationResult


def run_lockstep(setup: RunSetup, specs: Sequence[RunSpec]) -> list[dict[str, Any]]:
    """Rows of the runs, in order, those of equal length and period simulated together: one Dask task."""
    start = time.perf_counter()
    rows: dict[int, dict[str, Any]] = {}
    groups: dict[tuple[float, float], list[tuple[int, PreparedRun]]] = {}
    for i, spec in enumerate(specs):
        try:
            scenario, robot, options = build_run(setup, spec)
            options.pop("integrator")
            run = prepare_run(scenario, spec.controller, robot, **options, designer=cached_design)
        except Exception as exc:  # a row must come back whatever happened
            rows[i] = error_row(setup, spec, f"{type(exc).__name__}: {exc}")
        else:
            groups.setdefault((run.duration, run.control_dt), []).append((i, run))
    for (duration, control_dt), members in groups.items():
        runs = [(i, LockstepRun(r.controller, r.plant, r.q0, r.digital_loop, r.info)) for i, r in members]
        loop = (duration, setup.dt, control_dt, setup.integrator)
        rows.update(
            in_lockstep(
                runs, loop, lambda i, result: result_row(specs[i], result), lambda i: run_one(setup, specs[i])
            )
        )
    return shared_wall_time(rows, start)


Row = dict[str, Any]


def in_lockstep(
    members: Sequence[tuple[int, LockstepRun]],
    loop: tuple[float, float, float, str],
    row_of: Callable[[int, SimulationResult], Row],
    alone: Callable[[int], Row],
) -> dict[int, Row]:
    """The rows of runs simulated together (index → row); if the batch fails, each run alone,
    which turns its own failure into its row.

    Args:
        members: (index, run) of each run.
        loop: Duration [s], physics step [s], control period [s] and integrator they share.
        row_of: The row of a run's result.
        alone: The row of a run simulated on its own.
    """
    duration, dt, control_dt, integrator = loop
    try:
        results = simulate_lockstep([run for _, run in members], duration, dt, control_dt, integrator)  # type: ignore[arg-type]
        return {i: row_of(i, result) for (i, _), result in zip(members, results, strict=True)}
    except Exception:  # then each run alone
        return {i: alone(i) for i, _ in members}


def shared_wall_time(rows: dict[int, Row], start: float) -> list[Row]:
    """The rows in index order, each with the task's wall time since ``start`` shared equally."""
    share = (time.perf_counter() - start) / max(1, len(rows))
    for row in rows.values():
        row["wall_time"] = share
    return [rows[i] for i in range(len(rows))]
