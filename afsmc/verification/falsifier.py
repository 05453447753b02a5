"""The falsifier end to end: search the uncertainty set for a run that breaks the certificate's bound.

:func:`plan_search` lists the corners, the bound's own worst cases by its layer model and random
points (the inspectable intermediate);
:func:`falsify` runs them on Dask, then lets Optuna's TPE propose the rest of the budget in
batches, one study per joint maximizing its ratio |e_j| / bound_j after the settling time, the
joints in turn. Rows are
stored as they arrive through the campaigns' result store, so an interrupted search resumes
where it stopped (the optimizer is told every recorded trial again); :func:`replay` simulates
one recorded run again from the results alone.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from afsmc.core.dependencies import optional_import
from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.error_bounds import ErrorBound
from afsmc.design.worst_cases import model_worst_cases
from afsmc.experiments.campaign.config import inputs_fingerprint
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.execution import dask_client, execute
from afsmc.experiments.campaign.progress import ProgressBar
from afsmc.experiments.campaign.result_store import ResultStore, ResultTable
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import open_store, recorded_run
from afsmc.experiments.campaign.sweep import discarded_on_failure, open_results
from afsmc.model.uncertainty_set import StatedSet
from afsmc.simulation.result import SimulationResult
from afsmc.verification.runs import (
    FalsifySetup,
    columns,
    failed_trial,
    nominal_design,
    run_trials,
    simulate_trial,
)
from afsmc.verification.trials import (
    CONTINUOUS,
    Trial,
    corner_trials,
    model_trials,
    plan_budget,
    random_trials,
    ranges,
    trial,
)

#: The results inside a search's folder.
RESULTS = "results.parquet"
#: The layer model's worst cases run per joint (at shifts apart: :mod:`afsmc.design.worst_cases`).
MODEL_CASES = 3
#: Objective given to the optimizer for a run that did not finish [-].
DIVERGED_RATIO = 1e6


@dataclass(frozen=True)
class SearchPlan:
    """A search before it runs.

    Attributes:
        setup: What the trials share (sent to the workers).
        stated: The uncertainty set searched.
        trials: The corners and random points, in run order.
        searched: Runs the optimizer proposes after them.
        joints: Joint names.
        started: The budget the trials were split from: the search's first, which a larger
            budget extends with optimizer proposals.
    """

    setup: FalsifySetup
    stated: StatedSet
    trials: list[Trial]
    searched: int
    joints: tuple[str, ...]
    started: int

    @property
    def runs(self) -> int:
        """The whole budget."""
        return len(self.trials) + self.searched


def plan_search(
    setup: FalsifySetup, runs: int, bound: ErrorBound | None = None, started: int | None = None
) -> SearchPlan:
    """Split a budget of ``runs`` into corners, the layer model's worst cases of ``bound`` (the
    certificate's bound of the controller searched; :data:`MODEL_CASES` per joint, none without
    it), random points and optimizer proposals.

    A search started with a budget of ``started`` runs (:func:`started_budget`) keeps that
    budget's split, and the runs beyond it are optimizer proposals: told every run before them,
    they extend the search where it left off.

    Raises:
        InvalidParameterError: ``runs`` is below ``started``.
    """
    started = runs if started is None else started
    if runs < started:
        raise InvalidParameterError("runs", runs, f"at least {started}, the budget it was started with")
    plan = nominal_design(setup)
    stated = plan.uncertainty_set
    cases = [] if bound is None else model_worst_cases(plan, setup.controller, bound, MODEL_CASES)
    corners, model, random, searched = plan_budget(stated, started, len(cases))
    trials = corner_trials(stated, setup.seed, corners)
    trials += model_trials(stated, setup.seed, len(trials), cases[:model])
    trials += random_trials(stated, setup.seed, len(trials), random)
    extra = runs - started
    return SearchPlan(setup, stated, trials, searched + extra, tuple(plan.robot.joint_names), started)


def started_budget(folder: str | Path, runs: int) -> int | None:
    """The budget the search stored in ``folder`` was started with, ``None`` when none is stored,
    once a budget of ``runs`` is checked against the stored one (it may extend it, not cut it).

    Raises:
        ResultStoreError: The folder's results are unreadable or not a search's.
        InvalidParameterError: ``runs`` is below the stored search's budget.
    """
    store = open_store(Path(folder) / RESULTS)
    if not store.exists():
        return None
    meta = store.read_meta()
    if meta.get("kind") != "falsify":
        raise ResultStoreError(str(store.path), "holds no falsify results")
    held = int(meta["runs"])
    if runs < held:
        raise InvalidParameterError("runs", runs, f"at least {held}, the budget of the search in {folder}")
    return int(meta.get("started_with", held))  # a search stored before it could be extended


def search_meta(plan: SearchPlan) -> dict[str, Any]:
    """What is stored beside the rows: enough to check a resume and to replay any run."""
    from afsmc import __version__

    inputs = {"setup": asdict(plan.setup), "runs": plan.started}  # the same runs however far extended
    return {
        "kind": "falsify",
        "fingerprint": inputs_fingerprint(inputs),
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "afsmc": __version__,
        "setup": asdict(plan.setup),
        "runs": plan.runs,
        "started_with": plan.started,
        "joints": list(plan.joints),
        "uncertainty": plan.stated.record(),
        "columns": [list(c) for c in columns(len(plan.joints))],
    }


@dataclass(frozen=True)
class SearchOutcome:
    """What :func:`falsify` did.

    Attributes:
        path: The results.
        table: Every recorded row, in run order.
        ran: Runs executed in this call.
        elapsed: Wall time of the call [s].
    """

    path: Path
    table: ResultTable
    ran: int
    elapsed: float


def falsify(
    plan: SearchPlan,
    folder: str | Path,
    *,
    resume: bool = False,
    execution: ExecutionSettings = ExecutionSettings(),
    progress: TextIO | None = sys.stderr,
) -> SearchOutcome:
    """Run a search on Dask (a LocalCluster unless ``execution`` names a scheduler).

    A ``plan`` of a larger budget than the stored search's, with its ``started``, extends it.

    Raises:
        ResultStoreError: The results exist without ``resume``, or belong to another search.
        InvalidParameterError: The plan's budget is below the stored search's.
        SchedulerUnavailableError: The scheduler did not answer in time.
        CampaignError: The cluster failed; the rows stored so far are kept.
    """
    start = time.perf_counter()
    path = Path(folder) / RESULTS
    store = open_results(path, search_meta(plan), resume)
    started_budget(folder, plan.runs)  # a stored search is extended, never cut
    if store.read_meta()["runs"] != plan.runs:
        store.amend_meta({"runs": plan.runs, "started_with": plan.started})
    recorded = store.read()
    done = {int(r) for r in recorded["run"]}
    bar = ProgressBar(plan.runs, len(done), _broken(recorded), label="falsify", stream=progress)
    ran = 0

    def record(rows: list[dict[str, Any]]) -> None:
        nonlocal ran
        fresh = [row for row in rows if row["run"] not in done]
        if fresh:
            store.append(fresh)
            done.update(row["run"] for row in fresh)
            ran += len(fresh)
        bar.update(len(fresh), sum(_breaks(row) for row in fresh))

    todo = [t for t in plan.trials if t.run not in done]
    if todo or len(done) < plan.runs:
        bar.start()
        try:
            with (
                discarded_on_failure(store),
                dask_client(execution.scheduler, execution.workers, execution.timeout) as client,
            ):
                run = _runner(client, plan.setup, record, execution.batch_size)
                if todo:
                    run(todo)
                _search(plan, store, done, run, max(1, _worker_count(client)))
        finally:
            bar.close()
    if len(done) >= plan.runs:
        store.finish()
    return SearchOutcome(path, store.read().sorted(), ran, time.perf_counter() - start)


def _worker_count(client: Any) -> int:
    from afsmc.experiments.campaign.execution import worker_count

    return worker_count(client)


def _runner(
    client: Any, setup: FalsifySetup, record: Callable[[list[dict[str, Any]]], None], batch: int | None
) -> Callable[[list[Trial]], list[dict[str, Any]]]:
    """Run trials on the cluster, each row recorded as it arrives; the rows are returned too."""

    def run(trials: list[Trial]) -> list[dict[str, Any]]:
        arrived: list[dict[str, Any]] = []

        def keep(rows: list[dict[str, Any]]) -> None:
            record(rows)
            arrived.extend(rows)

        execute(client, setup, trials, keep, size=batch or 1, task=run_trials, failed_row=failed_trial)
        return arrived

    return run


def _search(
    plan: SearchPlan,
    store: ResultStore,
    done: set[int],
    run: Callable[[list[Trial]], list[dict[str, Any]]],
    width: int,
) -> None:
    """The optimizer's part of the budget, in batches of ``width``: one TPE study per joint.

    Study j maximizes |e_j|/bound_j, and the runs take the joints in turn, so every joint's own
    worst case is searched for, not only that of the joint whose ratio leads (a joint whose
    worst lies elsewhere in the set would otherwise get only the corners and random points).
    Every study is told every recorded run, its own and the others', in run order (TPE weighs
    its older trials less, so the order the cluster returned them in would move the proposals).
    The store is read once, for the runs of an earlier call; each batch's rows come from ``run``
    (reading every part of the store after each batch of a few runs grew as the square of the
    runs: most of a 600-run search's time).
    """
    optuna = optional_import("optuna", "the falsifier's search", "'afsmc[campaign]'")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    box = {k: v for k, v in ranges(plan.stated).items() if v[1] > v[0]}
    distributions = {k: optuna.distributions.FloatDistribution(*v) for k, v in box.items()}
    low_delay, high_delay = plan.stated.delay
    if high_delay > low_delay:
        distributions["delay"] = optuna.distributions.IntDistribution(low_delay, high_delay)
    studies = [_study(optuna, plan.setup.seed, joint) for joint in range(len(plan.joints))]

    def tell(row: dict[str, Any], skip: int | None = None) -> None:
        """Add a recorded run to every study but ``skip`` (the one that asked for it)."""
        params = {k: float(row[k]) if k != "delay" else int(row[k]) for k in distributions}
        for joint, study in enumerate(studies):
            value = _objective(row, joint)
            if joint != skip and value is not None:
                study.add_trial(
                    optuna.trial.create_trial(params=params, distributions=distributions, value=value)
                )

    for row in store.read().sorted().rows():  # in run order, not as they arrived: the same search
        tell(row)
    rng = np.random.default_rng([plan.setup.seed, 2])
    fixed = {k: v[0] for k, v in ranges(plan.stated).items() if k not in box}
    first = len(plan.trials)
    pending = [r for r in range(first, first + plan.searched) if r not in done]
    while pending:
        batch, pending = pending[:width], pending[width:]
        joints = [(r - first) % len(studies) for r in batch]
        asked = [studies[j].ask(distributions) for j in joints]
        trials = []
        for r, ask in zip(batch, asked, strict=True):
            values = {k: ask.params.get(k, fixed.get(k, 0.0)) for k in CONTINUOUS}
            trials.append(
                trial(r, "search", values, int(rng.integers(2**31)), int(ask.params.get("delay", low_delay)))
            )
        wanted = set(batch)
        recorded = {int(row["run"]): row for row in run(trials) if int(row["run"]) in wanted}
        for r, joint, ask in zip(batch, joints, asked, strict=True):
            row = recorded.get(r, {})
            value = _objective(row, joint)
            if value is None:
                studies[joint].tell(ask, state=optuna.trial.TrialState.FAIL)
                continue
            studies[joint].tell(ask, value)
            tell(row, skip=joint)


def _study(optuna: Any, seed: int, joint: int) -> Any:
    """Joint ``joint``'s study: TPE from the first trial (the corners and random points are told to it)."""
    sampler = optuna.samplers.TPESampler(seed=seed + joint, n_startup_trials=0, multivariate=True)
    return optuna.create_study(direction="maximize", sampler=sampler)


def _objective(row: dict[str, Any], joint: int) -> float | None:
    """The ratio |e_j|/bound_j of joint ``joint`` in a recorded row; ``None`` for a run that errored."""
    if not row or row.get("status") == "error":
        return None
    value = float(row[f"ratio_{joint + 1}"])
    return DIVERGED_RATIO if not math.isfinite(value) else value


def _breaks(row: dict[str, Any]) -> bool:
    """True when a row breaks the bound (or could not be run)."""
    value = row.get("worst_ratio")
    return row.get("status") == "error" or not (value is not None and float(value) <= 1.0)


def _broken(table: ResultTable) -> int:
    return sum(_breaks(row) for row in table.rows())


def replay(folder: str | Path, run: int) -> tuple[SimulationResult, Trial, FalsifySetup]:
    """Simulate again the run ``run`` of a search's results (its setup comes from them).

    Raises:
        ResultStoreError: The folder holds no falsifier results.
        InvalidParameterError: No such run is recorded.
    """
    meta, row = recorded_run(Path(folder) / RESULTS, "falsify", run)
    raw = dict(meta["setup"])
    raw["joints"] = None if raw["joints"] is None else tuple(raw["joints"])
    raw["bound"] = tuple(raw["bound"])
    setup = FalsifySetup(**raw)
    names = [f for f in Trial.__dataclass_fields__]
    kinds = {"run": int, "noise_seed": int, "delay": int, "phase": str}
    chosen = Trial(**{k: kinds.get(k, float)(row[k]) for k in names})
    return simulate_trial(setup, chosen), chosen, setup
