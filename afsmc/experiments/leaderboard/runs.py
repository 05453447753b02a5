"""What a worker does for the leaderboard: points of the protocol, from plain data to rows.

Like a campaign's runs (:mod:`afsmc.experiments.campaign.runs`), everything sent to a worker
is plain data, a run never raises, and the robot, its nominal design and each controller's
gains are built once per worker. A task's runs on one robot at one control period advance in
lockstep (:func:`afsmc.simulation.fast.simulate_lockstep`), each to the bits it would give
alone. The controller keeps its nominal design; the point changes only the plant and the loop
(:mod:`afsmc.experiments.leaderboard.protocol`).
"""

from __future__ import annotations

import json
import math
import threading
import time
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from afsmc.analysis.metrics import energy, iae, total_variation_rate
from afsmc.analysis.reaching import reaching_time
from afsmc.design.equal_terms import ComparedGains
from afsmc.design.sizing import Design, design
from afsmc.experiments.campaign.lockstep import in_lockstep, shared_wall_time
from afsmc.experiments.campaign.runs import base_scenario, cached_robot
from afsmc.experiments.leaderboard.contenders import build_contender, contender_gains
from afsmc.experiments.leaderboard.protocol import (
    CHATTERING_WEIGHT,
    NOMINAL,
    PERTURBATIONS,
    SETTLE_FRACTION,
    Conditions,
    draw,
    nominal_conditions,
    start_offset,
)
from afsmc.experiments.runner import build_plant
from afsmc.simulation.fast import LockstepRun
from afsmc.simulation.outcome import settle_window
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import simulate

#: Per-run indices (totals or worst cases over the joints), stored beside the run's identity.
METRICS = {
    "max_error": "largest |e| over joints and time [rad]",
    "settled_error": "largest |e| over the second half of the run [rad]",
    "settled_ratio": "largest over the joints of that |e| over the joint's amplitude [-]",
    "over_budget": "share of the time some |τ_j| is at or above max |u_eq,j| + K̄_j [-]",
    "iae": "Σ over joints of ∫|e| dt [rad·s]",
    "chattering": "Σ over joints of Σ|Δu_r| / duration, u_r alone [N·m/s]",
    "torque_variation": "Σ over joints of Σ|Δτ| / duration, the whole torque [N·m/s]",
    "energy": "Σ over joints of ∫τ² dt [N²·m²·s]",
    "reaching_time": "time after which |s| stays within the design's layer Φ [s] (NaN: never)",
    "objective": "the tuned track's objective (protocol.CHATTERING_WEIGHT) [-]",
}
#: Every column of a row: (name, type).
COLUMNS: tuple[tuple[str, str], ...] = (
    *(("run", "int"), ("track", "str"), ("robot", "str"), ("perturbation", "str"), ("point", "int")),
    *(("seed", "int"), ("value", "float"), ("controller", "str"), ("status", "str"), ("message", "str")),
    *(("t_end", "float"), ("wall_time", "float")),
    *((name, "float") for name in METRICS),
)
#: Knobs of a run: (name, multiple) pairs; none is the board's rule.
Knobs = tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class BoardSetup:
    """What every run of a leaderboard shares.

    Attributes:
        scenario_table: The nominal ``[scenario]`` table.
        dt: Physics step [s].
        control_dt: The nominal control period, the one the design is made for [s].
        integrator: ``"euler"`` or ``"rk4"``.
        seed: Seed of the noise of each point.
    """

    scenario_table: dict[str, Any]
    dt: float
    control_dt: float
    integrator: str
    seed: int = 0


@dataclass(frozen=True)
class PointSpec:
    """One run: a controller on a robot at one point of one perturbation's range, with one seed.

    Attributes:
        run: Run index.
        track: ``"designed"``, ``"tuned"`` or ``"trial"`` (a tuner's).
        robot: Robot name or URDF path.
        perturbation: Key of :data:`~afsmc.experiments.leaderboard.protocol.PERTURBATIONS`, or
            :data:`~afsmc.experiments.leaderboard.protocol.NOMINAL`.
        point: Index of the point in the range.
        seed: Index of the seed at the point (0: the protocol's own run).
        value: The perturbation's value there.
        controller: Controller name.
        knobs: The controller's knobs (:mod:`~afsmc.experiments.leaderboard.contenders`);
            empty: the board's rule.
    """

    run: int
    track: str
    robot: str
    perturbation: str
    point: int
    seed: int
    value: float
    controller: str
    knobs: Knobs = ()


_local = threading.local()
#: Gains a worker thread keeps (a tuner asks for new ones at every trial).
GAINS_KEPT = 64


def nominal_design(setup: BoardSetup, robot: str) -> Design:
    """The design of a robot on the nominal scenario, period and ideal loop, once per worker thread."""
    cache: dict[tuple[str, str], Design] = _local.__dict__.setdefault("designs", {})
    key = (robot, json.dumps(setup.scenario_table, sort_keys=True, default=str) + repr(setup.control_dt))
    if key not in cache:
        cache[key] = design(cached_robot(robot), base_scenario(setup.scenario_table), setup.control_dt)
    return cache[key]


def run_gains(setup: BoardSetup, robot: str, knobs: Knobs) -> ComparedGains:
    """The gains of a run's controllers: the rule's, or at its knobs; once per worker thread."""
    cache: dict[tuple[str, str, Knobs], ComparedGains] = _local.__dict__.setdefault("gains", {})
    key = (
        robot,
        json.dumps(setup.scenario_table, sort_keys=True, default=str) + repr(setup.control_dt),
        knobs,
    )
    if key not in cache:
        if len(cache) >= GAINS_KEPT:
            cache.clear()
        cache[key] = contender_gains(nominal_design(setup, robot), dict(knobs))
    return cache[key]


def point_seed(seed: int, spec: PointSpec) -> int:
    """Seed of a point's noise: the same for every controller and track at that point and seed."""
    names = [zlib.crc32(spec.robot.encode()), zlib.crc32(spec.perturbation.encode())]
    return int(np.random.SeedSequence([seed, *names, spec.point, spec.seed]).generate_state(1)[0])


def _conditions(setup: BoardSetup, spec: PointSpec, plan: Design) -> tuple[Conditions, np.ndarray]:
    """The point's conditions with its seed's draw, and the run's initial configuration."""
    base = nominal_conditions(plan)
    luck = draw(point_seed(setup.seed, spec), spec.seed, plan.scenario.duration, plan.robot.nv)
    c = (
        base
        if spec.perturbation == NOMINAL
        else PERTURBATIONS[spec.perturbation].apply(base, spec.value, plan, luck.seed)
    )
    if c.disturbance is not None and luck.lateness:
        c = replace(c, disturbance=replace(c.disturbance, delay=luck.lateness))
    return c, plan.robot.integrate(plan.start, luck.sides * start_offset(plan))


def prepare_point(setup: BoardSetup, spec: PointSpec) -> tuple[LockstepRun, float]:
    """The run of a spec, ready to simulate, and its control period [s] (whole physics steps)."""
    plan = nominal_design(setup, spec.robot)
    gains = run_gains(setup, spec.robot, spec.knobs)
    c, q0 = _conditions(setup, spec, plan)
    scenario = plan.scenario.with_changes(mismatch=c.mismatch, actuators=c.actuators)
    plant = build_plant(scenario, replace(plan, friction=c.friction, disturbance=c.disturbance))
    info = {"scenario": scenario.name, "perturbation": spec.perturbation, "value": spec.value}
    controller = build_contender(spec.controller, gains)
    period = max(1, round(c.control_dt / setup.dt)) * setup.dt
    return LockstepRun(
        controller, plant, q0, c.loop, {**info, "track": spec.track, "seed": spec.seed}
    ), period


def simulate_point(setup: BoardSetup, spec: PointSpec) -> SimulationResult:
    """Simulate one run alone (never raises for a diverging run: it ends with ``status="diverged"``)."""
    run, period = prepare_point(setup, spec)
    return simulate(
        run.controller,
        run.plant,
        run.q0,
        nominal_design(setup, spec.robot).scenario.duration,
        dt=setup.dt,
        control_dt=period,
        integrator=setup.integrator,  # type: ignore[arg-type]
        on_divergence="return",
        digital_loop=run.digital_loop,
        info=run.info,
    )


def amplitudes(result: SimulationResult) -> np.ndarray:
    """Half the range each joint's q_d moves over the run, at least a tenth of the largest [rad]."""
    half = 0.5 * np.ptp(result.q_d, axis=0)
    return np.asarray(np.maximum(half, 0.1 * np.max(half)), dtype=float)


def point_row(
    setup: BoardSetup, spec: PointSpec, result: SimulationResult, wall_time: float
) -> dict[str, Any]:
    """The row of a simulated run: its identity, status and indices (:data:`METRICS`)."""
    nominal = nominal_design(setup, spec.robot)
    rule = run_gains(setup, spec.robot, ())
    amplitude = amplitudes(result)
    late = settle_window(result.t, SETTLE_FRACTION)
    settled = np.max(np.abs(result.e[late]), axis=0)
    ceiling = nominal.motion_torque + rule.budget
    over = np.any(np.abs(result.tau) >= ceiling * (1.0 - 1e-9), axis=1)
    per_joint = {"iae": iae(result), "tau": total_variation_rate(result, "tau")}
    duration = max(float(result.t[-1]), 1e-12)
    tracked = float(np.mean(per_joint["iae"] / (amplitude * duration)))
    switched = float(np.mean(per_joint["tau"] * nominal.control_dt / (2.0 * rule.budget)))
    row = _identity(spec)
    row.update(status=result.status, message=result.message, t_end=float(result.t[-1]), wall_time=wall_time)
    row.update(
        max_error=float(np.max(np.abs(result.e))),
        settled_error=float(np.max(settled)),
        settled_ratio=float(np.max(settled / amplitude)),
        over_budget=float(np.mean(over)),
        iae=float(np.sum(per_joint["iae"])),
        chattering=float(np.sum(total_variation_rate(result, "u_r"))),
        torque_variation=float(np.sum(per_joint["tau"])),
        energy=float(np.sum(energy(result))),
        reaching_time=reaching_time(result, rule.plan.boundary_layer),
        objective=tracked + CHATTERING_WEIGHT * switched if math.isfinite(tracked + switched) else math.inf,
    )
    return row


def _identity(spec: PointSpec) -> dict[str, Any]:
    return {
        "run": spec.run,
        "track": spec.track,
        "robot": spec.robot,
        "perturbation": spec.perturbation,
        "point": spec.point,
        "seed": spec.seed,
        "value": spec.value,
        "controller": spec.controller,
    }


def failed_point(setup: BoardSetup, spec: PointSpec, message: str) -> dict[str, Any]:
    """The row of a run that could not be simulated."""
    row = _identity(spec)
    row.update(status="error", message=message, t_end=float("nan"), wall_time=float("nan"))
    row.update(dict.fromkeys(METRICS, float("nan")))
    return row


def run_point(setup: BoardSetup, spec: PointSpec) -> dict[str, Any]:
    """Simulate one run alone and return its row; failures are rows with status ``"error"``."""
    start = time.perf_counter()
    try:
        return point_row(setup, spec, simulate_point(setup, spec), time.perf_counter() - start)
    except Exception as exc:  # a row must come back whatever happened
        return failed_point(setup, spec, f"{type(exc).__name__}: {exc}")


def run_points(setup: BoardSetup, specs: Sequence[PointSpec]) -> list[dict[str, Any]]:
    """Rows of several runs, in order, those on one robot and period in lockstep: one Dask task.

    A run that cannot be built is an ``"error"`` row; a batch that fails runs again one run at a
    time, so that each failure is its own run's row. Each row's wall time is the task's shared
    equally among its runs.
    """
    start = time.perf_counter()
    rows: dict[int, dict[str, Any]] = {}
    groups: dict[tuple[str, float], list[tuple[int, LockstepRun]]] = {}
    for i, spec in enumerate(specs):
        try:
            run, period = prepare_point(setup, spec)
        except Exception as exc:  # a row must come back whatever happened
            rows[i] = failed_point(setup, spec, f"{type(exc).__name__}: {exc}")
        else:
            groups.setdefault((spec.robot, period), []).append((i, run))
    for (robot, period), members in groups.items():
        loop = (nominal_design(setup, robot).scenario.duration, setup.dt, period, setup.integrator)
        rows.update(
            in_lockstep(
                members,
                loop,
                lambda i, r: point_row(setup, specs[i], r, 0.0),
                lambda i: run_point(setup, specs[i]),
            )
        )
    return shared_wall_time(rows, start)
