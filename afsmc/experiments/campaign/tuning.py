"""Gain tuning with Optuna, trials evaluated on the same Dask cluster as campaigns.

The objective of a trial is

.. math:: J = \\max_{m} \\Big( \\sum_j \\mathrm{IAE}_j + w \\sum_j \\mathrm{chattering}_j \\Big)

over the campaign's first M Monte Carlo samples (``worst_case_samples``), or over the base
scenario alone when M = 0. A trial whose run diverges scores :data:`PENALTY`. The first
trial is the config's own fields (when they lie in the search space), so the best preset
is never worse than the starting point on this objective.
"""

from __future__ import annotations

import csv
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, TextIO

from afsmc.core.dependencies import optional_import
from afsmc.core.files import atomic_file, check_output_path
from afsmc.design.sizing import design
from afsmc.experiments.campaign.config import CampaignConfig
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.execution import dask_client, distributed_module, worker_count
from afsmc.experiments.campaign.lockstep import run_lockstep
from afsmc.experiments.campaign.loop_table import loop_from_table
from afsmc.experiments.campaign.preset_files import check_replaceable, write_preset
from afsmc.experiments.campaign.progress import ProgressBar
from afsmc.experiments.campaign.runs import RunSetup, RunSpec, cached_robot
from afsmc.experiments.campaign.sweep import plan_campaign
from afsmc.experiments.campaign.tuning_space import SearchRange, TuningSettings, default_space, design_values

#: Objective of a trial whose run diverged or failed.
PENALTY = 1e12


def tuned_table(
    base: Mapping[str, Any], params: Mapping[str, float], values: Mapping[str, float]
) -> dict[str, Any]:
    """The scenario table with a trial's fields (``kf_min``/``kf_max`` set the ends of ``kf_range``).

    ``values`` are the design's, for the end of ``kf_range`` a trial does not set.
    """
    table = dict(base)
    table.update({k: float(v) for k, v in params.items() if k not in ("kf_min", "kf_max")})
    if "kf_min" in params or "kf_max" in params:
        low = float(params.get("kf_min", values["kf_min"]))
        table["kf_range"] = [low, float(params.get("kf_max", values["kf_max"]))]
    return table


def evaluate(
    setup: RunSetup, controller: str, samples: Sequence[tuple[tuple[str, float], ...]], weight: float
) -> dict[str, Any]:
    """The objective of one trial (runs on a worker): the worst sample's ΣIAE + w·Σchattering.

    The samples run in lockstep; a trial with a failed sample gets :data:`PENALTY` and the
    first failed sample's row, as when the samples ran one by one and stopped there.
    """
    worst: dict[str, Any] = {"objective": -1.0, "status": "ok", "iae": 0.0, "chattering": 0.0, "sample": -1}
    rows = run_lockstep(setup, [RunSpec(i, i, controller, values) for i, values in enumerate(samples)])
    for i, row in enumerate(rows):
        if row["status"] != "ok":
            return {
                "objective": PENALTY,
                "status": row["status"],
                "iae": row["iae"],
                "chattering": row["chattering"],
                "sample": i,
                "message": row["message"],
            }
        objective = row["iae"] + weight * row["chattering"]
        if objective > worst["objective"]:
            worst = {
                "objective": objective,
                "status": "ok",
                "iae": row["iae"],
                "chattering": row["chattering"],
                "sample": i,
            }
    return worst


@dataclass(frozen=True)
class TuningOutcome:
    """What :func:`tune` found.

    Attributes:
        best_params: Tuned field → value of the best trial.
        best_objective: Its objective.
        baseline_objective: Objective of the config's own fields (NaN when not tried).
        preset: The preset file written.
        trials_file: CSV with every trial.
        trials: One dict per trial: number, state, objective, status and fields.
    """

    best_params: dict[str, float]
    best_objective: float
    baseline_objective: float
    preset: Path
    trials_file: Path
    trials: list[dict[str, Any]]


def _optuna() -> Any:
    optuna = optional_import("optuna", "afsmc tune", "'afsmc[campaign]'")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _baseline(values: Mapping[str, float], space: Mapping[str, SearchRange]) -> dict[str, float] | None:
    """The design's own fields as the first trial, when they lie in the search space."""
    current = {name: values[name] for name in space}
    inside = all(space[k].low <= v <= space[k].high for k, v in current.items())
    return current if inside else None


def tune(
    config: CampaignConfig,
    *,
    trials: int | None = None,
    preset: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    timeout: float | None = None,
    progress: TextIO | None = sys.stderr,
) -> TuningOutcome:
    """Search the config's ``[tuning]`` space with Optuna's TPE sampler on Dask; write the best preset.

    With ``parallel = 1`` the search is reproducible for a given seed; with several trials
    in flight, the order in which results come back shapes the search.

    Raises:
        ConfigError: The config has no ``[tuning]`` table.
        SchedulerUnavailableError: The scheduler did not answer in time.
    """
    if config.tuning is None:
        raise ConfigError(config.source, "tuning", "is required by afsmc tune (add a [tuning] table)")
    settings: TuningSettings = config.tuning
    if trials is not None:
        settings = replace(settings, trials=trials)
    if settings.worst_case_samples > config.samples:
        raise ConfigError(
            config.source,
            "tuning.worst_case_samples",
            f"must be at most campaign.samples = {config.samples}; got {settings.worst_case_samples}",
        )
    field = "preset" if preset is not None else "tuning.preset"
    written = check_output_path(preset or settings.preset, field)  # before any trial runs
    preset_path = check_replaceable(written, field)
    check_output_path(preset_path.with_suffix(".trials.csv"), field)
    optuna = _optuna()
    plan = plan_campaign(replace(config, controllers=(settings.controller,)))
    sim = config.simulation
    values = design_values(
        design(
            cached_robot(sim.robot, sim.joints),
            config.scenario,
            sim.control_dt or sim.dt,
            loop_from_table(sim.loop, config.source),
        )
    )
    space = settings.space or default_space(values, settings.controller)
    samples = [plan.specs[i].values for i in range(settings.worst_case_samples)] or [()]
    distributions = {
        k: optuna.distributions.FloatDistribution(r.low, r.high, log=r.log) for k, r in space.items()
    }
    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(seed=settings.seed))
    baseline = _baseline(values, space)
    if baseline is not None:
        study.enqueue_trial(baseline)
    records: list[dict[str, Any]] = []
    bar = ProgressBar(settings.trials, label="tune", unit="trials", stream=progress)
    cluster = config.execution.overridden(scheduler, workers, timeout=timeout)
    bar.start()
    with dask_client(cluster.scheduler, cluster.workers, cluster.timeout) as client:
        distributed = distributed_module()
        parallel = settings.parallel or worker_count(client)
        completed = distributed.as_completed(loop=client.loop)
        running: dict[Any, Any] = {}
        asked = 0

        def ask() -> None:
            nonlocal asked
            while asked < settings.trials:
                asked += 1
                trial = study.ask(distributions)
                table = tuned_table(config.scenario_table, trial.params, values)
                kf_range = table.get("kf_range")
                if kf_range is not None and kf_range[0] >= kf_range[1]:
                    study.tell(trial, state=optuna.trial.TrialState.PRUNED)
                    status = "kf_min >= kf_max"
                    records.append(
                        {"number": trial.number, "state": "pruned", "status": status, **trial.params}
                    )
                    bar.update(1, 0)
                    continue
                setup = replace(plan.setup, scenario_table=table)
                future = client.submit(
                    evaluate, setup, settings.controller, samples, settings.chattering_weight, pure=False
                )
                running[future] = trial
                completed.add(future)
                return

        for _ in range(parallel):
            ask()
        for future in completed:
            trial = running.pop(future)
            result = future.result()
            future.release()
            study.tell(trial, result["objective"])
            records.append({"number": trial.number, "state": "complete", **result, **trial.params})
            bar.update(1, int(result["status"] != "ok"))
            ask()
    bar.close()
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not complete:
        raise ConfigError(
            config.source, "tuning.space", "no trial could be evaluated (every kf_min >= kf_max)"
        )
    best = study.best_trial
    table = tuned_table(config.scenario_table, best.params, values)
    note = f"objective = sum IAE + {settings.chattering_weight:g} * sum chattering"
    note += (
        f", worst of {settings.worst_case_samples} samples"
        if settings.worst_case_samples
        else ", base scenario"
    )
    preset_path = write_preset(
        preset_path,
        table,
        settings.controller,
        {
            "objective": float(best.value),
            "trials": len(study.trials),
            "seed": settings.seed,
            "config": config.source,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "note": note,
        },
        sim.loop,
    )
    trials_file = _write_trials(preset_path.with_suffix(".trials.csv"), records)
    baseline_value = (
        study.trials[0].value if baseline is not None and study.trials[0].value is not None else float("nan")
    )
    return TuningOutcome(
        {k: float(v) for k, v in best.params.items()},
        float(best.value),
        float(baseline_value),
        preset_path,
        trials_file,
        sorted(records, key=lambda r: int(r["number"])),
    )


def _write_trials(path: Path, records: list[dict[str, Any]]) -> Path:
    names: list[str] = []
    for record in records:
        names += [k for k in record if k not in names]
    with atomic_file(path) as f:
        writer = csv.DictWriter(f, fieldnames=names, lineterminator="\n")
        writer.writeheader()
        for record in sorted(records, key=lambda r: int(r["number"])):
            writer.writerow(record)
    return path
