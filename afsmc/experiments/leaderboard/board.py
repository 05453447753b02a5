"""A leaderboard end to end: list the runs, skip those recorded, run the rest on Dask, replay one.

:func:`plan_leaderboard` is the inspectable intermediate (every run, before anything
executes); :func:`run_leaderboard` runs it on Dask, writing each row as it arrives through
the campaigns' result store, so an interrupted leaderboard resumes where it stopped;
:func:`replay_run` simulates one recorded run again from the results alone.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, TextIO

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import write_json, write_text
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import ResultTable, open_store
from afsmc.experiments.campaign.sweep import CampaignOutcome, open_results, record_runs
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS
from afsmc.experiments.leaderboard.report import format_report
from afsmc.experiments.leaderboard.runs import (
    COLUMNS,
    BoardSetup,
    PointSpec,
    failed_point,
    nominal_design,
    run_points,
    simulate_point,
)
from afsmc.experiments.leaderboard.scores import CellScore, score_cells, scores_json
from afsmc.experiments.runner import build_controller
from afsmc.simulation.result import SimulationResult

#: The results inside a leaderboard's folder.
RESULTS = "results.parquet"


@dataclass(frozen=True)
class BoardPlan:
    """Every run of a leaderboard, before any executes.

    Attributes:
        config: The leaderboard.
        setup: What the runs share (sent to the workers).
        specs: One run per (robot, perturbation, point, controller), in run order.
    """

    config: LeaderboardConfig
    setup: BoardSetup
    specs: list[PointSpec]


def plan_leaderboard(config: LeaderboardConfig) -> BoardPlan:
    """List the runs; loads each robot and builds each controller of its design once to validate them.

    Raises:
        AfsmcError: A robot does not load, or a design or a controller cannot be built.
    """
    sim = config.simulation
    setup = BoardSetup(config.scenario_table, sim.dt, sim.control_dt or sim.dt, sim.integrator, config.seed)
    specs: list[PointSpec] = []
    for robot in config.robots:
        plan = nominal_design(setup, robot)
        for name in config.controllers:
            build_controller(name, plan)
        for perturbation in config.perturbations:
            values = PERTURBATIONS[perturbation].values(config.points, *config.ranges[perturbation])
            for point, value in enumerate(values):
                for controller in config.controllers:
                    specs.append(PointSpec(len(specs), robot, perturbation, point, float(value), controller))
    return BoardPlan(config, setup, specs)


def board_meta(plan: BoardPlan) -> dict[str, Any]:
    """The metadata stored beside the rows: enough to check a resume and to replay any run."""
    from afsmc import __version__

    config = plan.config
    return {
        "name": config.name,
        "kind": "leaderboard",
        "fingerprint": config.fingerprint(),
        "source": config.source,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "afsmc": __version__,
        "inputs": config.result_inputs(),
        "setup": asdict(plan.setup),
        "runs": len(plan.specs),
        "columns": [list(c) for c in COLUMNS],
    }


def run_leaderboard(
    config: LeaderboardConfig,
    *,
    resume: bool = False,
    execution: ExecutionSettings | None = None,
    progress: TextIO | None = sys.stderr,
) -> CampaignOutcome:
    """Run a leaderboard on Dask (a LocalCluster unless the execution names a scheduler).

    Args:
        config: The leaderboard; its results go to ``<folder>/results.parquet``.
        resume: Continue existing results: run only what is missing.
        execution: The cluster; ``None`` takes the config's.
        progress: Stream for the progress bar; ``None`` for none.

    Raises:
        ResultStoreError: The results exist without ``resume``, or belong to another leaderboard.
        SchedulerUnavailableError: The scheduler did not answer in time.
        CampaignError: The cluster failed; the rows stored so far are kept.
    """
    start = time.perf_counter()
    plan = plan_leaderboard(config)
    path = Path(config.folder) / RESULTS
    store = open_results(path, board_meta(plan), resume)
    ran = record_runs(
        store,
        plan.setup,
        plan.specs,
        execution or config.execution,
        label="leaderboard",
        progress=progress,
        task=run_points,
        failed_row=failed_point,
        failure="did not track",  # a point lost is a result of the protocol, not a failure
    )
    table = store.read().sorted()
    return CampaignOutcome(path, table, ran, len(plan.specs) - ran, time.perf_counter() - start)


def replay_run(folder: str | Path, run: int) -> tuple[SimulationResult, PointSpec]:
    """Simulate again the run ``run`` of a leaderboard's results (its setup comes from them).

    Raises:
        ResultStoreError: The folder holds no leaderboard results.
        InvalidParameterError: No such run is recorded.
    """
    store = open_store(Path(folder) / RESULTS)
    meta = store.read_meta()
    if meta.get("kind") != "leaderboard":
        raise ResultStoreError(str(store.path), "holds no leaderboard results")
    row = store.read().row_of_run(run)
    if row is None:
        raise InvalidParameterError(
            "--replay", run, f"a run recorded in {store.path} (0 to {meta['runs'] - 1})"
        )
    setup = BoardSetup(**meta["setup"])
    spec = PointSpec(
        run,
        str(row["robot"]),
        str(row["perturbation"]),
        int(row["point"]),
        float(row["value"]),
        str(row["controller"]),
    )
    result, _ = simulate_point(setup, spec)
    return result, spec


def write_board(
    table: ResultTable,
    config: LeaderboardConfig,
    shown: str,
    plots: bool = True,
    *,
    cells: list[CellScore] | None = None,
) -> list[Path]:
    """Write ``leaderboard.md``, ``scores.json`` and (with ``plots``) the figures into the config's folder.

    Args:
        table: The results.
        config: The leaderboard.
        shown: The folder as the replay commands of the page name it.
        plots: Draw the figures (needs matplotlib).
        cells: The table's scores, when the caller has them already; ``None`` scores the table.
    """
    if cells is None:
        cells = score_cells(table, config.tolerance, config.robots, config.perturbations, config.controllers)
    folder = Path(config.folder)
    paths = [
        write_text(folder / "leaderboard.md", format_report(cells, config, shown) + "\n"),
        write_json(folder / "scores.json", scores_json(cells, config.tolerance)),
    ]
    if plots:
        from afsmc.experiments.leaderboard.plots import save_plots

        paths += save_plots(table, cells, config, folder)
    return paths
