"""What a worker does for the falsifier: one trial, from plain data to one row.

Like a campaign's runs (:mod:`afsmc.experiments.campaign.runs`), everything sent to a worker
is plain data, a run never raises, and the design is made once per worker: every trial runs
the nominal design's controller; only the plant, the disturbance, the sensor and the
actuators change. A row holds the trial, the run's status, the largest |e_j| after the
settling time and its ratio to the certificate's bound.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from afsmc.design.sizing import Design, design
from afsmc.experiments.campaign.loop_table import loop_from_table
from afsmc.experiments.campaign.runs import base_scenario, cached_robot
from afsmc.experiments.runner import build_controller, build_plant
from afsmc.model.actuators import Actuators
from afsmc.model.digital_loop import DigitalLoop
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import simulate
from afsmc.verification.trials import TRIAL_COLUMNS, Trial


@dataclass(frozen=True)
class FalsifySetup:
    """What every trial of a search shares.

    Attributes:
        scenario_table: The ``[scenario]`` table (with its ``uncertainty``), as data.
        robot: Robot name or URDF path.
        joints: Joints to control; ``None`` for the robot's default.
        dt: Physics step [s].
        control_dt: Control period [s].
        integrator: ``"euler"`` or ``"rk4"``.
        loop: The ``[loop]`` table; empty for the ideal loop.
        controller: The controller searched.
        bound: The certificate's bound per joint [rad].
        settle_time: Time after which the bound holds [s].
        seed: Seed of the search.
    """

    scenario_table: dict[str, Any]
    robot: str
    joints: tuple[str, ...] | None
    dt: float
    control_dt: float
    integrator: str
    loop: dict[str, Any]
    controller: str
    bound: tuple[float, ...]
    settle_time: float
    seed: int = 0


def columns(joints: int) -> list[tuple[str, str]]:
    """(name, type) of every column of a row."""
    cols = [*TRIAL_COLUMNS, ("status", "str"), ("message", "str"), ("t_end", "float"), ("wall_time", "float")]
    cols += [(f"error_{j + 1}", "float") for j in range(joints)]
    cols += [(f"ratio_{j + 1}", "float") for j in range(joints)]
    return [*cols, ("worst_ratio", "float")]


_local = threading.local()


def nominal_design(setup: FalsifySetup) -> Design:
    """The design every trial runs, made once per worker thread."""
    cache: dict[str, Design] = _local.__dict__.setdefault("designs", {})
    key = json.dumps(
        [setup.scenario_table, setup.robot, setup.joints, setup.control_dt, setup.loop],
        sort_keys=True,
        default=str,
    )
    if key not in cache:
        robot = cached_robot(setup.robot, setup.joints)
        cache[key] = design(robot, base_scenario(setup.scenario_table), setup.control_dt, _loop(setup))
    return cache[key]


def _loop(setup: FalsifySetup) -> DigitalLoop | None:
    return loop_from_table(setup.loop, "falsify")


def trial_loop(plan: Design, trial: Trial) -> DigitalLoop | None:
    """The design's loop with the trial's noise, seed and delay; ``None`` for the ideal loop."""
    stated = plan.uncertainty_set
    loop = replace(
        plan.loop,
        noise_q=trial.noise_share * stated.noise_q,
        noise_dq=trial.noise_share * stated.noise_dq if plan.loop.velocity == "measured" else 0.0,
        quantization=stated.quantization,
        delay=trial.delay,
        seed=trial.noise_seed,
    )
    return None if loop.is_ideal else loop


def simulate_trial(setup: FalsifySetup, trial: Trial) -> SimulationResult:
    """Simulate one trial (a diverging run ends with ``status="diverged"``, it does not raise)."""
    plan = nominal_design(setup)
    case = trial.plant
    scenario = plan.scenario.with_changes(mismatch=case.mismatch, actuators=Actuators(lag=trial.actuator_lag))
    friction = replace(plan.stated_friction, scale=case.friction_scale)
    disturbance = replace(
        plan.stated_disturbance, scale=case.disturbance_scale, delay=trial.disturbance_shift
    )
    plant = build_plant(scenario, replace(plan, friction=friction, disturbance=disturbance))
    return simulate(
        build_controller(setup.controller, plan),
        plant,
        plan.start,
        scenario.duration,
        dt=setup.dt,
        control_dt=setup.control_dt,
        integrator=setup.integrator,  # type: ignore[arg-type]
        on_divergence="return",
        digital_loop=trial_loop(plan, trial),
        info={"scenario": scenario.name, "falsify_run": trial.run, "trial": trial.values()},
    )


def late_error(result: SimulationResult, settle_time: float, joints: int) -> np.ndarray:
    """max |e_j| after the settling time; inf where the run diverged or stopped before it."""
    if result.status == "diverged" or result.t[-1] < settle_time:
        return np.full(joints, np.inf)
    return np.asarray(np.max(np.abs(result.e[result.t >= settle_time]), axis=0), dtype=float)


def run_trial(setup: FalsifySetup, trial: Trial) -> dict[str, Any]:
    """Simulate one trial and return its row; a failure is a row with status ``"error"``."""
    start = time.perf_counter()
    joints = len(setup.bound)
    try:
        result = simulate_trial(setup, trial)
    except Exception as exc:  # a row must come back whatever happened
        return failed_trial(setup, trial, f"{type(exc).__name__}: {exc}")
    error = late_error(result, setup.settle_time, joints)
    ratio = error / np.asarray(setup.bound)
    row = trial.values() | {"status": result.status, "message": result.message, "t_end": float(result.t[-1])}
    row |= {f"error_{j + 1}": float(error[j]) for j in range(joints)}
    row |= {f"ratio_{j + 1}": float(ratio[j]) for j in range(joints)}
    return row | {"worst_ratio": float(np.max(ratio)), "wall_time": time.perf_counter() - start}


def failed_trial(setup: FalsifySetup, trial: Any, message: str) -> dict[str, Any]:
    """The row of a trial that could not be simulated."""
    joints = len(setup.bound)
    row = trial.values() | {"status": "error", "message": message, "t_end": float("nan")}
    row |= {f"{kind}_{j + 1}": float("nan") for kind in ("error", "ratio") for j in range(joints)}
    return row | {"worst_ratio": float("nan"), "wall_time": float("nan")}


def run_trials(setup: FalsifySetup, trials: Sequence[Trial]) -> list[dict[str, Any]]:
    """Rows of several trials, in order: the body of one Dask task."""
    return [run_trial(setup, t) for t in trials]
