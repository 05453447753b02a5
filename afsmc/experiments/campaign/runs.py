"""What a worker does: one campaign run, from plain data to one row of results.

Everything sent to a worker is plain data (a :class:`RunSetup` per campaign, a
:class:`RunSpec` per run), so a task pickles small and any machine with afsmc installed
can run it. A run never raises: a failure becomes a row with ``status = "error"``.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from afsmc.analysis import sums
from afsmc.analysis.metrics import signal_totals, variation_time
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design
from afsmc.experiments.campaign.loop_table import loop_from_table
from afsmc.experiments.campaign.parameters import RunInputs, apply_sample
from afsmc.experiments.campaign.scenario_table import scenario_from_table
from afsmc.experiments.runner import checked_design, run_scenario
from afsmc.model.actuators import Actuators
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import Engine

#: Per-run indices; each is also stored per joint (``iae_1``, ...) except where noted.
METRICS = {
    "iae": "Σ over joints of ∫|e| dt [rad·s]",
    "itae": "Σ over joints of ∫t|e| dt [rad·s²]",
    "ise": "Σ over joints of ∫e² dt [rad²·s]",
    "chattering": "Σ over joints of Σ|Δτ| / duration [N·m/s]",
    "max_abs_error": "max over joints and time of |e| [rad]",
}
PER_JOINT = ("iae", "itae", "chattering")


@dataclass(frozen=True)
class RunSetup:
    """What every run of a campaign shares.

    Attributes:
        scenario_table: The ``[scenario]`` table of the config.
        robot: Robot name (see ``afsmc robots``) or URDF path.
        robot_joints: Joints to control (the others locked at home); ``None`` for the preset's.
        dt: Physics step [s].
        control_dt: Control period [s], ``None`` for every step.
        integrator: ``"euler"`` or ``"rk4"``.
        joints: Degrees of freedom of the robot.
        parameters: Names of the sample columns, in order.
        seed: Campaign seed (seeds the measurement noise of each sample).
        loop: The ``[loop]`` table (the controller board); ``None`` for the ideal loop.
    """

    scenario_table: dict[str, Any]
    robot: str
    robot_joints: tuple[str, ...] | None
    dt: float
    control_dt: float | None
    integrator: str
    joints: int
    parameters: tuple[str, ...]
    seed: int = 0
    loop: dict[str, Any] | None = None


@dataclass(frozen=True)
class RunSpec:
    """One run: a sample of the uncertain parameters and a controller.

    Attributes:
        run: Run index, ``sample * len(controllers) + controller index``.
        sample: Sample index in [0, N).
        controller: Controller name.
        values: (column, value) of the sample's parameters.
    """

    run: int
    sample: int
    controller: str
    values: tuple[tuple[str, float], ...]


def columns(setup: RunSetup) -> list[tuple[str, str]]:
    """(name, type) of every column of a row; types are ``"int"``, ``"float"`` or ``"str"``."""
    cols = [("run", "int"), ("sample", "int"), ("controller", "str"), ("status", "str"), ("message", "str")]
    cols += [("t_end", "float"), ("wall_time", "float")]
    cols += [(name, "float") for name in setup.parameters]
    cols += [(name, "float") for name in metric_columns(setup.joints)]
    return cols


def metric_columns(joints: int) -> list[str]:
    """Names of the metric columns: the totals, then each per-joint index."""
    return [*METRICS, *(f"{m}_{j + 1}" for m in PER_JOINT for j in range(joints))]


_local = threading.local()
#: Designs each worker thread remembers (:func:`cached_design`).
DESIGNS_KEPT = 64
_scenarios: dict[str, Scenario] = {}


def cached_robot(spec: str, joints: tuple[str, ...] | None = None) -> RobotModel:
    """The robot of a campaign, loaded once per worker thread (Pinocchio data is not shared)."""
    cache: dict[tuple[str, tuple[str, ...] | None], RobotModel] = _local.__dict__.setdefault("robots", {})
    key = (spec, joints)
    if key not in cache:
        cache[key] = load_robot(spec, joints=None if joints is None else list(joints))
    return cache[key]


def cached_design(
    robot: RobotModel, scenario: Scenario, control_dt: float, loop: DigitalLoop | None
) -> Design:
    """The checked design of a run (:func:`~afsmc.experiments.runner.checked_design`), kept per thread.

    The design reads neither the plant's mismatch and actuators nor the seed of the loop's
    noise, so samples that differ only in those share one design, given back with their
    own scenario and loop.
    """
    cache: dict[tuple[Any, ...], Design] = _local.__dict__.setdefault("designs", {})
    shared = replace(scenario, mismatch=ModelMismatch(), actuators=Actuators())
    key = (id(robot), shared, control_dt, None if loop is None else replace(loop, seed=0))
    if key not in cache:
        if len(cache) >= DESIGNS_KEPT:
            cache.clear()
        cache[key] = checked_design(robot, shared, control_dt, loop)
    plan = cache[key]
    return replace(
        plan, scenario=scenario, loop=plan.loop if loop is None else replace(plan.loop, seed=loop.seed)
    )


def noise_seed(seed: int, sample: int) -> int:
    """Seed of a sample's measurement noise: the same for every controller on that sample."""
    return int(np.random.SeedSequence([seed, sample]).generate_state(1)[0])


def base_scenario(table: dict[str, Any]) -> Scenario:
    """The scenario of a table, built once per worker (scenarios are immutable)."""
    key = json.dumps(table, sort_keys=True, default=str)
    if key not in _scenarios:
        _scenarios[key] = scenario_from_table(table)
    return _scenarios[key]


def build_run(setup: RunSetup, spec: RunSpec) -> tuple[Scenario, RobotModel, dict[str, Any]]:
    """The scenario, robot and :func:`~afsmc.run_scenario` options of one run."""
    robot = cached_robot(setup.robot, setup.robot_joints)
    inputs = apply_sample(base_scenario(setup.scenario_table), dict(spec.values), robot.nv)
    scenario = inputs.scenario
    options: dict[str, Any] = {"dt": setup.dt, "control_dt": setup.control_dt, "integrator": setup.integrator}
    if any(inputs.q0_offset):
        options["q0_offset"] = np.array(inputs.q0_offset)
    loop = campaign_loop(setup, inputs)
    if loop is not None:
        options["digital_loop"] = replace(loop, seed=noise_seed(setup.seed, spec.sample))
    return scenario, robot, options


def campaign_loop(setup: RunSetup, inputs: RunInputs) -> DigitalLoop | None:
    """The ``[loop]`` table's digital loop with the sample's noise levels; ``None`` when ideal."""
    loop = loop_from_table(setup.loop or {}, "campaign") or DigitalLoop()
    sampled = {k: v for k in ("noise_q", "noise_dq") if (v := getattr(inputs, k)) is not None}
    loop = replace(loop, **sampled)
    return None if loop.is_ideal else loop


def run_one(setup: RunSetup, spec: RunSpec, engine: Engine = "fast") -> dict[str, Any]:
    """Simulate one run and return its row; failures are rows with status ``"error"``.

    ``engine`` is the simulator's (:func:`afsmc.simulate`): both give the same row.
    """
    start = time.perf_counter()
    try:
        scenario, robot, options = build_run(setup, spec)
        result = run_scenario(
            scenario, spec.controller, robot, on_divergence="return", engine=engine, **options
        )
        row = result_row(spec, result)
    except Exception as exc:  # a row must come back whatever happened
        row = error_row(setup, spec, f"{type(exc).__name__}: {exc}")
    row["wall_time"] = time.perf_counter() - start
    return row


def result_row(spec: RunSpec, result: SimulationResult) -> dict[str, Any]:
    """The row of a simulated run (its wall time left out): status, end time and metrics.

    The metrics are those of :func:`~afsmc.analysis.metrics.compute_metrics`, from the same
    compiled pass; the indices the row does not keep (the spectra) are not computed.
    """
    row: dict[str, Any] = {"run": spec.run, "sample": spec.sample, "controller": spec.controller}
    row.update(dict(spec.values))
    row.update(status=result.status, message=result.message, t_end=float(result.t[-1]))
    totals = signal_totals(result)
    indices = {
        "iae": totals[sums.IAE],
        "itae": totals[sums.ITAE],
        "ise": totals[sums.ISE],
        "chattering": totals[sums.VARIATION] / variation_time(result),
    }
    for name, per_joint in indices.items():
        row[name] = float(np.sum(per_joint))
        if name in PER_JOINT:
            row.update({f"{name}_{j + 1}": float(x) for j, x in enumerate(per_joint)})
    row["max_abs_error"] = float(np.max(totals[sums.MAX_ERROR]))
    return row


def error_row(setup: RunSetup, spec: RunSpec, message: str) -> dict[str, Any]:
    """The row of a run that could not be simulated (its worker died, say)."""
    row: dict[str, Any] = {"run": spec.run, "sample": spec.sample, "controller": spec.controller}
    row.update(dict(spec.values))
    row.update(status="error", message=message, t_end=float("nan"), wall_time=float("nan"))
    row.update(dict.fromkeys(metric_columns(setup.joints), float("nan")))
    return row


def run_batch(setup: RunSetup, specs: Sequence[RunSpec], engine: Engine = "fast") -> list[dict[str, Any]]:
    """Rows of several runs simulated one after the other, in order (the unbatched path).

    Campaigns run their tasks in lockstep instead
    (:func:`~afsmc.experiments.campaign.lockstep.run_lockstep`), with the same rows.
    """
    return [run_one(setup, spec, engine) for spec in specs]
