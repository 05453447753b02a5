"""The tuned track: every controller tuned on the nominal point with the same Optuna budget.

One study per robot and controller searches the controller's knobs
(:func:`~afsmc.experiments.leaderboard.contenders.knobs_of`, log scale over
:data:`~afsmc.experiments.leaderboard.contenders.SPACE`, so inside the board's torque budget
and loop-gain limit) with Optuna's TPE sampler, the same number of trials each, the first
being the rule's own gains. A trial is one run at the nominal point (seed 0); its objective is
the run's (:data:`~afsmc.experiments.leaderboard.protocol.CHATTERING_WEIGHT`), plus
:data:`FAILED` when the run does not reach its end inside the torque budget, so that such a
trial always beats one that does not.

Trials run on the board's cluster, each study one trial at a time with its sampler seeded by
the board's seed, the study and the trial's number: the search does not depend on the order in
which the studies' results come back, and a resumed tuning asks what it would have asked.
Each trial is a row of ``tuning.parquet`` (its knobs in columns), appended as it arrives.
"""

from __future__ import annotations

import math
import sys
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from afsmc.core.dependencies import optional_import
from afsmc.experiments.campaign.errors import CampaignError
from afsmc.experiments.campaign.execution import dask_client, distributed_module, worker_count
from afsmc.experiments.campaign.progress import ProgressBar
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.experiments.campaign.storage import ResultStore
from afsmc.experiments.leaderboard.contenders import SPACE, knobs_of
from afsmc.experiments.leaderboard.protocol import NOMINAL
from afsmc.experiments.leaderboard.runs import COLUMNS, BoardSetup, Knobs, PointSpec, failed_point, run_points
from afsmc.experiments.leaderboard.scores import passes

#: Added to the objective of a trial whose run does not pass (a passing run's is far below 1).
FAILED = 1.0
#: Columns of a trial's row: a run's, its study's trial number, its score and every knob.
TRIAL_COLUMNS: tuple[tuple[str, str], ...] = (
    *COLUMNS,
    ("trial", "int"),
    ("score", "float"),
    *((name, "float") for name in SPACE),
)


@dataclass(frozen=True)
class Study:
    """One controller on one robot: what is tuned and where its trials go.

    Attributes:
        robot, controller: Whose.
        index: Its place among the board's studies (trial k's run is index × trials + k).
    """

    robot: str
    controller: str
    index: int


def trial_score(row: Mapping[str, Any]) -> float:
    """The objective of a trial's row: its run's, plus :data:`FAILED` unless the run reached its
    end inside the torque budget (the tolerance is the scores', so it is not asked here)."""
    objective = float(row["objective"])
    if not math.isfinite(objective):
        return 2.0 * FAILED
    ok = bool(passes(row["status"], 0.0, row["over_budget"], tolerance=1.0))
    return objective if ok else FAILED + min(objective, FAILED)


def _optuna() -> Any:
    optuna = optional_import("optuna", "the leaderboard's tuned track", "'afsmc[campaign]'")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


class Tuner:
    """The board's studies, their recorded trials, and the next trial of each.

    Args:
        studies: The studies.
        trials: Trials per study.
        seed: The board's seed.
    """

    def __init__(self, studies: list[Study], trials: int, seed: int) -> None:
        optuna = self.optuna = _optuna()
        self.studies, self.trials, self.seed = studies, trials, seed
        self.optuna_studies = {s: optuna.create_study(direction="minimize") for s in studies}
        self.rows: dict[Study, list[dict[str, Any]]] = {s: [] for s in studies}
        self.asked: dict[Study, Any] = {}

    def distributions(self, study: Study) -> dict[str, Any]:
        """The knobs of a study's controller, each log-uniform over its range."""
        dist = self.optuna.distributions.FloatDistribution
        return {k: dist(*SPACE[k], log=True) for k in knobs_of(study.controller)}

    def record(self, study: Study, row: dict[str, Any]) -> dict[str, Any]:
        """Give a study its next finished trial; returns the row with its trial number and score."""
        score = trial_score(row)
        asked = self.asked.pop(study, None)
        if asked is not None:
            self.optuna_studies[study].tell(asked, score)
        else:  # the rule's own trial, or one recorded before a resume
            params = {k: float(row[k]) for k in knobs_of(study.controller)}
            done = self.optuna.trial.create_trial(
                params=params, distributions=self.distributions(study), value=score
            )
            self.optuna_studies[study].add_trial(done)
        kept = {**row, "trial": len(self.rows[study]), "score": score}
        self.rows[study].append(kept)
        return kept

    def next_spec(self, study: Study) -> PointSpec | None:
        """The study's next trial as a run, or ``None`` when it has all its trials."""
        number = len(self.rows[study])
        if number >= self.trials:
            return None
        if number == 0:
            knobs = dict.fromkeys(knobs_of(study.controller), 1.0)  # the rule's own gains first
        else:
            optuna_study = self.optuna_studies[study]
            name = zlib.crc32(f"{study.robot}/{study.controller}".encode())
            seed = int(np.random.SeedSequence([self.seed, name, number]).generate_state(1)[0])
            optuna_study.sampler = self.optuna.samplers.TPESampler(seed=seed)
            asked = self.asked[study] = optuna_study.ask(self.distributions(study))
            knobs = asked.params
        return trial_spec(study, number, self.trials, knobs)

    def best(self) -> dict[str, dict[str, Knobs]]:
        """Robot → controller → the knobs of its best trial (the first of the lowest objective)."""
        found: dict[str, dict[str, Knobs]] = {}
        for study, rows in self.rows.items():
            top = min(rows, key=lambda r: (r["score"], r["trial"]))
            found.setdefault(study.robot, {})[study.controller] = tuple(
                (k, float(top[k])) for k in knobs_of(study.controller)
            )
        return found


def trial_spec(study: Study, number: int, trials: int, knobs: Mapping[str, float]) -> PointSpec:
    """The run of trial ``number`` of a study: its controller at the nominal point with those knobs."""
    ordered = tuple((k, float(knobs[k])) for k in knobs_of(study.controller))
    run = study.index * trials + number
    return PointSpec(run, "trial", study.robot, NOMINAL, 0, 0, 0.0, study.controller, ordered)


def with_knobs(spec: PointSpec, row: dict[str, Any]) -> dict[str, Any]:
    """A trial's run row with its knobs in columns (NaN for those its controller has not)."""
    knobs = dict(spec.knobs)
    return {**row, **{k: knobs.get(k, float("nan")) for k in SPACE}}


def tune_board(
    tuner: Tuner,
    store: ResultStore,
    setup: BoardSetup,
    execution: ExecutionSettings,
    progress: TextIO | None = sys.stderr,
) -> int:
    """Run every study's missing trials on Dask, appending each row as it arrives.

    The store's recorded trials are given back to their studies first (a resume).

    Returns:
        The number of trials run.
    """
    by_key = {(s.robot, s.controller): s for s in tuner.studies}
    recorded = sorted(store.read().rows(), key=lambda r: int(r["run"]))
    for row in recorded:
        tuner.record(by_key[(str(row["robot"]), str(row["controller"]))], row)
    total = len(tuner.studies) * tuner.trials
    todo = total - len(recorded)
    bar = ProgressBar(
        total, len(recorded), label="tune", unit="trials", stream=progress, failure="out of budget"
    )
    if todo <= 0:
        return 0
    bar.start()
    try:
        with dask_client(execution.scheduler, execution.workers, execution.timeout) as client:
            distributed = distributed_module()
            completed = distributed.as_completed(loop=client.loop)
            running: dict[Any, tuple[Study, PointSpec]] = {}
            idle = [s for s in tuner.studies if len(tuner.rows[s]) < tuner.trials]
            limit = 2 * worker_count(client)

            def submit() -> None:
                while idle and len(running) < limit:
                    study = idle.pop(0)
                    spec = tuner.next_spec(study)
                    if spec is not None:
                        future = client.submit(run_points, setup, [spec], pure=False)
                        running[future] = (study, spec)
                        completed.add(future)

            submit()
            for future in completed:
                study, spec = running.pop(future)
                try:
                    result = future.result()[0]
                except distributed.KilledWorker as exc:
                    result = failed_point(setup, spec, f"worker died each time it ran this trial ({exc})")
                except Exception as exc:
                    raise CampaignError(
                        f"a trial failed on the cluster: {type(exc).__name__}: {exc} "
                        "(is the same afsmc installed on every worker?)"
                    ) from exc
                row = tuner.record(study, with_knobs(spec, result))
                future.release()
                store.append([row])
                bar.update(1, int(row["score"] >= FAILED))
                if len(tuner.rows[study]) < tuner.trials:
                    idle.append(study)
                submit()
    finally:
        bar.close()
    if all(len(rows) == tuner.trials for rows in tuner.rows.values()):
        store.finish()
    return todo


def knob_table(best: dict[str, dict[str, Knobs]]) -> dict[str, dict[str, dict[str, float]]]:
    """The tuned knobs as plain data (for the results' metadata and the page)."""
    return {robot: {c: dict(k) for c, k in per.items()} for robot, per in best.items()}


def tuning_path(folder: str | Path) -> Path:
    """Where a leaderboard keeps its trials."""
    return Path(folder) / "tuning.parquet"
