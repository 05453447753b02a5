"""A leaderboard end to end: tune, list the runs, skip those recorded, run the rest on Dask, replay one.

:func:`plan_leaderboard` is the inspectable intermediate (the designed track's runs and the
tuner's studies, before anything executes); :func:`run_leaderboard` tunes (the tuned track's
knobs, :mod:`~afsmc.experiments.leaderboard.tuning`), then runs both tracks on Dask, writing
each row as it arrives through the campaigns' result store, so an interrupted leaderboard
resumes where it stopped; :func:`replay_run` simulates one recorded run again from the
results alone.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from afsmc.core.files import write_json, write_text
from afsmc.experiments.campaign.config import inputs_fingerprint
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import ResultTable, recorded_run
from afsmc.experiments.campaign.sweep import CampaignOutcome, discarded_on_failure, open_results, record_runs
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.contenders import build_contender
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS
from afsmc.experiments.leaderboard.runs import (
    COLUMNS,
    BoardSetup,
    Knobs,
    PointSpec,
    failed_point,
    nominal_design,
    run_gains,
    run_points,
    simulate_point,
)
from afsmc.experiments.leaderboard.summary import BoardSummary, summarize
from afsmc.experiments.leaderboard.tuning import TRIAL_COLUMNS, Study, Tuner, knob_table, tune_board
from afsmc.simulation.result import SimulationResult

#: The results and the trials inside a leaderboard's folder.
RESULTS, TRIALS = "results.parquet", "tuning.parquet"
#: Tuned knobs: robot → controller → knobs.
TunedKnobs = dict[str, dict[str, Knobs]]


@dataclass(frozen=True)
class BoardPlan:
    """What a leaderboard will run, before anything executes.

    Attributes:
        config: The leaderboard.
        setup: What the runs share (sent to the workers).
        designed: The designed track's runs, in run order.
        studies: The tuner's studies (none without trials).
    """

    config: LeaderboardConfig
    setup: BoardSetup
    designed: list[PointSpec]
    studies: list[Study]

    def specs(self, tuned: TunedKnobs) -> list[PointSpec]:
        """Every run: the designed track's, then the tuned track's at the tuned knobs."""
        if not self.studies:
            return list(self.designed)
        offset = len(self.designed)
        return self.designed + [
            PointSpec(
                offset + s.run, "tuned", s.robot, s.perturbation, s.point, s.seed, s.value, s.controller,
                tuned[s.robot][s.controller],
            )
            for s in self.designed
        ]  # fmt: skip


def plan_leaderboard(config: LeaderboardConfig) -> BoardPlan:
    """List the runs; designs each robot and builds each controller of the rule once to validate them.

    Raises:
        AfsmcError: A robot does not load, or a design or a controller cannot be built.
    """
    sim = config.simulation
    setup = BoardSetup(config.scenario_table, sim.dt, sim.control_dt or sim.dt, sim.integrator, config.seed)
    specs: list[PointSpec] = []
    for robot in config.robots:
        nominal_design(setup, robot)
        for name in config.controllers:
            build_contender(name, run_gains(setup, robot, ()))
        for perturbation in config.perturbations:
            values = PERTURBATIONS[perturbation].values(config.points, *config.ranges[perturbation])
            for point, value in enumerate(values):
                for seed in range(config.seeds):
                    for c in config.controllers:
                        specs.append(
                            PointSpec(
                                len(specs), "designed", robot, perturbation, point, seed, float(value), c
                            )
                        )
    studies = [
        Study(robot, c, k)
        for k, (robot, c) in enumerate((r, c) for r in config.robots for c in config.controllers)
    ]
    return BoardPlan(config, setup, specs, studies if config.trials else [])


def _meta(config: LeaderboardConfig, kind: str, inputs: dict[str, Any], columns: Any) -> dict[str, Any]:
    from afsmc import __version__

    return {
        "name": config.name,
        "kind": kind,
        "fingerprint": inputs_fingerprint(inputs),
        "source": config.source,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "afsmc": __version__,
        "inputs": inputs,
        "columns": [list(c) for c in columns],
    }


def board_meta(plan: BoardPlan, tuned: TunedKnobs) -> dict[str, Any]:
    """The metadata stored beside the rows: enough to check a resume and to replay any run."""
    inputs = {**plan.config.result_inputs(), "tuned": knob_table(tuned)}
    meta = _meta(plan.config, "leaderboard", inputs, COLUMNS)
    return {**meta, "setup": asdict(plan.setup), "runs": len(plan.specs(tuned))}


@dataclass(frozen=True)
class BoardOutcome(CampaignOutcome):
    """What :func:`run_leaderboard` did: a campaign's outcome (its runs counting the trials), and

    Attributes:
        trials: Every recorded trial of the tuner (empty without a tuned track).
        tuned: The tuned knobs.
    """

    trials: ResultTable
    tuned: TunedKnobs


def run_leaderboard(
    config: LeaderboardConfig,
    *,
    resume: bool = False,
    execution: ExecutionSettings | None = None,
    progress: TextIO | None = sys.stderr,
) -> BoardOutcome:
    """Tune, then run both tracks of a leaderboard on Dask (a LocalCluster unless ``execution`` names
    a scheduler).

    Args:
        config: The leaderboard; its rows go to ``<folder>/results.parquet``, its trials to
            ``<folder>/tuning.parquet``.
        resume: Continue existing results: run only what is missing.
        execution: The cluster; ``None`` takes the config's.
        progress: Stream for the progress bars; ``None`` for none.

    Raises:
        ResultStoreError: The results exist without ``resume``, or belong to another leaderboard.
        SchedulerUnavailableError: The scheduler did not answer in time.
        CampaignError: The cluster failed; the rows stored so far are kept.
    """
    start = time.perf_counter()
    plan = plan_leaderboard(config)
    cluster = execution or config.execution
    folder = Path(config.folder)
    tuned: TunedKnobs = {}
    trials, tried = ResultTable({name: _empty(kind) for name, kind in TRIAL_COLUMNS}), 0
    if plan.studies:
        meta = _meta(config, "leaderboard-tuning", config.tuning_inputs(), TRIAL_COLUMNS)
        store = open_results(folder / TRIALS, meta, resume)
        tuner = Tuner(plan.studies, config.trials, config.seed)
        with discarded_on_failure(store):
            tried = tune_board(tuner, store, plan.setup, cluster, progress)
        tuned, trials = tuner.best(), store.read().sorted()
    specs = plan.specs(tuned)
    results = open_results(folder / RESULTS, board_meta(plan, tuned), resume)
    with discarded_on_failure(results):
        ran = record_runs(
            results,
            plan.setup,
            specs,
            cluster,
            label="leaderboard",
            progress=progress,
            task=run_points,
            failed_row=failed_point,
            failure="did not end ok",  # by its status (a point lost is a result, not a failure); the
            # board scores each run by its own tolerance, tighter than the status's
        )
    table = results.read().sorted()
    done = ran + tried
    total = len(specs) + len(plan.studies) * config.trials
    return BoardOutcome(
        folder / RESULTS, table, done, total - done, time.perf_counter() - start, trials, tuned
    )


def _empty(kind: str) -> np.ndarray:
    return np.array([], dtype={"int": np.int64, "float": np.float64}.get(kind, object))


def replay_run(folder: str | Path, run: int) -> tuple[SimulationResult, PointSpec]:
    """Simulate again the run ``run`` of a leaderboard's results (its setup and knobs come from them).

    Raises:
        ResultStoreError: The folder holds no leaderboard results.
        InvalidParameterError: No such run is recorded.
    """
    meta, row = recorded_run(Path(folder) / RESULTS, "leaderboard", run)
    robot, controller, track = str(row["robot"]), str(row["controller"]), str(row["track"])
    tuned = meta["inputs"].get("tuned", {})
    knobs = tuple(tuned[robot][controller].items()) if track == "tuned" else ()
    spec = PointSpec(
        run, track, robot, str(row["perturbation"]), int(row["point"]), int(row["seed"]),
        float(row["value"]), controller, knobs,
    )  # fmt: skip
    return simulate_point(BoardSetup(**meta["setup"]), spec), spec


def write_board(
    outcome: BoardOutcome,
    config: LeaderboardConfig,
    shown: str,
    plots: bool = True,
    *,
    summary: BoardSummary | None = None,
) -> list[Path]:
    """Write ``leaderboard.md``, ``scores.json`` and (with ``plots``) the figures into the config's folder.

    Args:
        outcome: The results.
        config: The leaderboard.
        shown: The folder as the replay commands of the page name it.
        plots: Draw the figures (needs matplotlib).
        summary: The results' scores, when the caller has them already; ``None`` scores them.
    """
    from afsmc.experiments.leaderboard.report import format_report

    summary = summary or summarize(outcome, config)
    folder = Path(config.folder)
    paths = [
        write_text(folder / "leaderboard.md", format_report(summary, config, shown) + "\n"),
        write_json(folder / "scores.json", summary.to_json()),
    ]
    if plots:
        from afsmc.experiments.leaderboard.plots import save_plots

        paths += save_plots(outcome.table, summary, config, folder)
    return paths
