"""A Monte Carlo campaign end to end: plan the runs, skip those recorded, run the rest, store rows.

:func:`plan_campaign` is the inspectable intermediate (the samples and every run, before
anything executes); :func:`run_campaign` executes a plan on Dask and writes each row as
it arrives.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, TextIO

from afsmc.design.sizing import design
from afsmc.experiments.campaign.config import CampaignConfig
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.execution import FailedRow, Task, dask_client, execute
from afsmc.experiments.campaign.lockstep import run_lockstep
from afsmc.experiments.campaign.parameters import PARAMETERS, apply_sample
from afsmc.experiments.campaign.progress import ProgressBar
from afsmc.experiments.campaign.runs import (
    RunSetup,
    RunSpec,
    base_scenario,
    cached_robot,
    campaign_loop,
    columns,
    error_row,
)
from afsmc.experiments.campaign.sampling import SampleTable, draw_samples
from afsmc.experiments.campaign.scenario_table import FIELDS
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import ResultStore, ResultTable, open_store
from afsmc.experiments.campaign.toml_files import reading
from afsmc.experiments.runner import build_controller, build_plant


@dataclass(frozen=True)
class CampaignPlan:
    """Every run of a campaign, before any executes.

    Attributes:
        config: The campaign.
        setup: What the runs share (sent to the workers).
        samples: The N samples of the uncertain parameters.
        specs: One run per (sample, controller), in run order.
    """

    config: CampaignConfig
    setup: RunSetup
    samples: SampleTable
    specs: list[RunSpec]

    @property
    def runs(self) -> int:
        """Number of runs: N samples times the controllers."""
        return len(self.specs)


def plan_campaign(config: CampaignConfig) -> CampaignPlan:
    """Draw the samples and list the runs; builds each controller and plant once to validate them.

    Raises:
        AfsmcError: The robot does not load, or a controller or plant cannot be built.
    """
    with reading(config.source, "", _CHECKED_WITH_ROBOT):
        robot = cached_robot(config.simulation.robot, config.simulation.joints)
    joints = robot.nv
    widths = {name: joints if PARAMETERS[name].per_joint else 1 for name in config.uncertain}
    samples = draw_samples(config.uncertain, widths, config.samples, config.seed)
    sim = config.simulation
    setup = RunSetup(
        config.scenario_table,
        sim.robot,
        sim.joints,
        sim.dt,
        sim.control_dt,
        sim.integrator,
        joints,
        tuple(samples.columns),
        config.seed,
        sim.loop or None,
    )
    inputs = apply_sample(base_scenario(config.scenario_table), samples.row(0), joints)
    with reading(config.source, "", _CHECKED_WITH_ROBOT):  # a gain per joint is checked against it here
        plan = design(robot, inputs.scenario, sim.control_dt or sim.dt, campaign_loop(setup, inputs))
    build_plant(inputs.scenario, plan)
    for name in config.controllers:
        build_controller(name, plan)
    count = len(config.controllers)
    rows = [tuple(samples.row(i).items()) for i in range(config.samples)]  # once per sample
    specs = [
        RunSpec(i * count + c, i, name, values)
        for i, values in enumerate(rows)
        for c, name in enumerate(config.controllers)
    ]
    return CampaignPlan(config, setup, samples, specs)


#: The keys of a campaign file that a value refused once the robot is loaded is named by: a
#: scenario field (a gain per joint) and a joint name.
_CHECKED_WITH_ROBOT = {**{field: f"scenario.{field}" for field in FIELDS}, "joint": "simulation.joints"}


def campaign_meta(plan: CampaignPlan) -> dict[str, Any]:
    """The metadata stored beside the rows: enough to check a resume and to replay any run."""
    from afsmc import __version__

    config = plan.config
    return {
        "name": config.name,
        "fingerprint": config.fingerprint(),
        "source": config.source,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "afsmc": __version__,
        "controllers": list(config.controllers),
        "samples": config.samples,
        "inputs": config.result_inputs(),
        "setup": asdict(plan.setup),
        "columns": [list(c) for c in columns(plan.setup)],
    }


def open_results(path: str | Path, meta: dict[str, Any], resume: bool) -> ResultStore:
    """A store for the results ``meta`` describes: new, or (with ``resume``) the same results' one.

    ``meta`` is written beside the rows and must hold ``fingerprint`` (equal fingerprints mean
    the same runs) and ``columns``.

    Raises:
        ResultStoreError: The path exists without ``resume``, or holds other results.
    """
    store = open_store(path)
    if not store.exists():
        store.create(meta)
        return store
    if not resume:
        raise ResultStoreError(
            str(path), "already exists; pass --resume to continue it or choose another output"
        )
    earlier = store.read_meta()
    recorded, expected = earlier.get("fingerprint"), meta["fingerprint"]
    if recorded != expected:
        raise ResultStoreError(
            str(path),
            f"holds another campaign (fingerprint {recorded}, this config gives {expected}): "
            f"{_changed(earlier, meta)}; choose another output or start it as before",
        )
    return store


#: The metadata entries that say what the runs are (a campaign's and a leaderboard's ``inputs``,
#: a search's ``setup`` and the budget it was started with).
_RUN_INPUTS = ("inputs", "setup", "started_with")


def _changed(earlier: dict[str, Any], now: dict[str, Any]) -> str:
    """What differs first between the runs' inputs of two metadata, as ``x.y was A, now B``."""
    as_stored = json.loads(json.dumps({k: now[k] for k in _RUN_INPUTS if k in now}, default=str))
    found = _difference({k: earlier.get(k) for k in as_stored}, as_stored, "")
    if found is None:
        return "the config changed since it was started"
    where, before, after = found
    return f"{where} was {before!r} when it was started, now {after!r}"


def _difference(before: Any, after: Any, where: str) -> tuple[str, Any, Any] | None:
    """The first path (``a.b``) at which two JSON values differ, with the values there."""
    if isinstance(before, dict) and isinstance(after, dict):
        for key in sorted(set(before) | set(after)):
            found = _difference(before.get(key), after.get(key), f"{where}.{key}" if where else key)
            if found is not None:
                return found
        return None
    return None if before == after else (where, before, after)


@contextmanager
def discarded_on_failure(*stores: ResultStore) -> Iterator[None]:
    """The body writes into ``stores``; if it fails, those it started and left without a row are
    removed (:meth:`~afsmc.experiments.campaign.result_store.ResultStore.discard_if_empty`)."""
    try:
        yield
    except BaseException:
        for store in stores:
            store.discard_if_empty()
        raise


def prepare_store(plan: CampaignPlan, path: str | Path, resume: bool) -> ResultStore:
    """A store for the plan: new, or (with ``resume``) the same campaign's existing one.

    Raises:
        ResultStoreError: The path exists without ``resume``, or holds another campaign.
    """
    return open_results(path, campaign_meta(plan), resume)


def record_runs(
    store: ResultStore,
    setup: Any,
    specs: Sequence[Any],
    execution: ExecutionSettings,
    *,
    label: str = "sweep",
    progress: TextIO | None = sys.stderr,
    task: Task = run_lockstep,
    failed_row: FailedRow = error_row,
    on_rows: Callable[[list[dict[str, Any]]], None] | None = None,
    failure: str = "failed",
) -> int:
    """Run on Dask the specs whose ``run`` the store does not hold yet, appending each row as it arrives.

    Args:
        store: Where the rows go (it may hold some already: a resume).
        setup: What the runs share, sent to the workers with each task.
        specs: Every run, each with a ``run`` index.
        execution: The cluster: scheduler (``None`` starts a LocalCluster), workers, runs
            per task, timeout.
        label: Word in front of the progress bar.
        progress: Stream for the progress bar; ``None`` for none.
        task: The body of a task (see :func:`~afsmc.experiments.campaign.execution.execute`).
        failed_row: The row of a spec whose worker died.
        on_rows: Called with each batch of new rows after it is stored.
        failure: What the progress bar calls the runs that did not end ``ok``.

    Returns:
        The number of runs executed.
    """
    recorded = store.read()
    done = {int(r) for r in recorded["run"]}
    todo = [spec for spec in specs if spec.run not in done]
    failed = int((recorded["status"] != "ok").sum())
    bar = ProgressBar(len(specs), len(done), failed, label=label, stream=progress, failure=failure)

    def record(rows: list[dict[str, Any]]) -> None:
        fresh = [row for row in rows if row["run"] not in done]  # each run exactly once
        if fresh:
            store.append(fresh)
            done.update(row["run"] for row in fresh)
        bar.update(len(fresh), sum(row["status"] != "ok" for row in fresh))
        if on_rows is not None:
            on_rows(fresh)

    if todo:
        bar.start()
        try:
            with dask_client(execution.scheduler, execution.workers, execution.timeout) as client:
                execute(
                    client, setup, todo, record, size=execution.batch_size, task=task, failed_row=failed_row
                )
        finally:
            bar.close()
    if len(done) == len(specs):
        store.finish()
    return len(todo)


@dataclass(frozen=True)
class CampaignOutcome:
    """What :func:`run_campaign` did.

    Attributes:
        path: The results file or folder.
        table: Every recorded row, in run order.
        ran: Runs executed in this call.
        skipped: Runs already recorded before it (resume).
        elapsed: Wall time of the call [s].
    """

    path: Path
    table: ResultTable
    ran: int
    skipped: int
    elapsed: float


def run_campaign(
    config: CampaignConfig,
    *,
    output: str | Path | None = None,
    resume: bool = False,
    scheduler: str | None = None,
    workers: int | None = None,
    batch: int | None = None,
    timeout: float | None = None,
    progress: TextIO | None = sys.stderr,
    on_rows: Callable[[list[dict[str, Any]]], None] | None = None,
) -> CampaignOutcome:
    """Run a campaign on Dask, writing each row as it arrives.

    Arguments left ``None`` take the config's ``[execution]`` and ``[output]`` values.

    Args:
        config: The campaign.
        output: Results path (``.csv`` for CSV, else a Parquet folder).
        resume: Continue an existing results path: run only what is missing.
        scheduler: Dask scheduler address; ``None`` starts a LocalCluster.
        workers: LocalCluster worker processes.
        batch: Runs per Dask task.
        timeout: Seconds to wait for the scheduler [s].
        progress: Stream for the progress bar; ``None`` for none.
        on_rows: Called with each batch of new rows after it is stored.

    Raises:
        ResultStoreError: See :func:`prepare_store`.
        SchedulerUnavailableError: The scheduler did not answer in time.
        CampaignError: The cluster failed; the rows stored so far are kept.
    """
    start = time.perf_counter()
    plan = plan_campaign(config)
    path = Path(output or config.output_path)
    store = prepare_store(plan, path, resume)
    cluster = config.execution.overridden(scheduler, workers, batch, timeout)
    with discarded_on_failure(store):
        ran = record_runs(store, plan.setup, plan.specs, cluster, progress=progress, on_rows=on_rows)
    table = store.read().sorted()
    return CampaignOutcome(path, table, ran, plan.runs - ran, time.perf_counter() - start)
