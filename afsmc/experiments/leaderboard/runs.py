"""What a worker does for the leaderboard: one point of the protocol, from plain data to one row.

Like a campaign's runs (:mod:`afsmc.experiments.campaign.runs`), everything sent to a worker
is plain data, a run never raises, and the robot and the nominal design of each robot are
built once per worker. The controller is the nominal design's; the point changes only the
plant and the loop (:mod:`afsmc.experiments.leaderboard.protocol`).
"""

from __future__ import annotations

import json
import threading
import time
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from afsmc.analysis.metrics import energy, iae, total_variation_rate
from afsmc.analysis.reaching import reaching_time, settled_error
from afsmc.design.sizing import Design, design
from afsmc.experiments.campaign.runs import base_scenario, cached_robot
from afsmc.experiments.leaderboard.protocol import (
    PERTURBATIONS,
    SETTLE_FRACTION,
    nominal_conditions,
    start_offset,
)
from afsmc.experiments.runner import build_controller, build_plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import simulate

#: Per-run indices (totals over the joints), stored beside the run's identity and status.
METRICS = {
    "max_error": "largest |e| over joints and time [rad]",
    "settled_error": "largest |e| over the second half of the run [rad]",
    "iae": "Σ over joints of ∫|e| dt [rad·s]",
    "chattering": "Σ over joints of Σ|Δu_r| / duration, u_r alone [N·m/s]",
    "energy": "Σ over joints of ∫τ² dt [N²·m²·s]",
    "reaching_time": "time after which |s| stays within the design's layer Φ [s] (NaN: never)",
}
#: Every column of a row: (name, type).
COLUMNS: tuple[tuple[str, str], ...] = (
    *(("run", "int"), ("robot", "str"), ("perturbation", "str"), ("point", "int")),
    *(("value", "float"), ("controller", "str"), ("status", "str"), ("message", "str")),
    *(("t_end", "float"), ("wall_time", "float")),
    *((name, "float") for name in METRICS),
)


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
    """One run: a controller on a robot at one point of one perturbation's range.

    Attributes:
        run: Run index.
        robot: Robot name or URDF path.
        perturbation: Key of :data:`~afsmc.experiments.leaderboard.protocol.PERTURBATIONS`.
        point: Index of the point in the range.
        value: The perturbation's value there.
        controller: Controller name.
    """

    run: int
    robot: str
    perturbation: str
    point: int
    value: float
    controller: str


_local = threading.local()


def nominal_design(setup: BoardSetup, robot: str) -> Design:
    """The design of a robot on the nominal scenario, period and ideal loop, once per worker thread."""
    cache: dict[tuple[str, str], Design] = _local.__dict__.setdefault("designs", {})
    key = (robot, json.dumps(setup.scenario_table, sort_keys=True, default=str) + repr(setup.control_dt))
    if key not in cache:
        cache[key] = design(cached_robot(robot), base_scenario(setup.scenario_table), setup.control_dt)
    return cache[key]


def point_seed(seed: int, spec: PointSpec) -> int:
    """Seed of a point's noise: the same for every controller at that point."""
    names = [zlib.crc32(spec.robot.encode()), zlib.crc32(spec.perturbation.encode())]
    return int(np.random.SeedSequence([seed, *names, spec.point]).generate_state(1)[0])


def simulate_point(setup: BoardSetup, spec: PointSpec) -> tuple[SimulationResult, Design]:
    """Simulate one run (never raises for a diverging run: it ends with ``status="diverged"``)."""
    plan = nominal_design(setup, spec.robot)
    c = PERTURBATIONS[spec.perturbation].apply(
        nominal_conditions(plan), spec.value, plan, point_seed(setup.seed, spec)
    )
    scenario = plan.scenario.with_changes(mismatch=c.mismatch, actuators=c.actuators)
    plant = build_plant(scenario, replace(plan, friction=c.friction, disturbance=c.disturbance))
    robot = plan.robot
    result = simulate(
        build_controller(spec.controller, plan),
        plant,
        robot.integrate(plan.start, -start_offset(plan)),
        scenario.duration,
        dt=setup.dt,
        control_dt=max(1, round(c.control_dt / setup.dt)) * setup.dt,
        integrator=setup.integrator,  # type: ignore[arg-type]
        on_divergence="return",
        digital_loop=c.loop,
        info={"scenario": scenario.name, "perturbation": spec.perturbation, "value": spec.value},
    )
    return result, plan


def run_point(setup: BoardSetup, spec: PointSpec) -> dict[str, Any]:
    """Simulate one run and return its row; failures are rows with status ``"error"``.

    The indices are those of :func:`~afsmc.analysis.metrics.compute_metrics`, by its own
    functions; the ones the row does not keep (the spectra) are not computed.
    """
    start = time.perf_counter()
    try:
        result, plan = simulate_point(setup, spec)
        per_joint = {
            "iae": iae(result),
            "chattering": total_variation_rate(result, "u_r"),
            "energy": energy(result),
        }
    except Exception as exc:  # a row must come back whatever happened
        return failed_point(setup, spec, f"{type(exc).__name__}: {exc}")
    row = _identity(spec)
    row.update(status=result.status, message=result.message, t_end=float(result.t[-1]))
    row.update(
        max_error=float(np.max(np.abs(result.e))),
        settled_error=settled_error(result, SETTLE_FRACTION),
        iae=float(np.sum(per_joint["iae"])),
        chattering=float(np.sum(per_joint["chattering"])),
        energy=float(np.sum(per_joint["energy"])),
        reaching_time=reaching_time(result, plan.boundary_layer),
        wall_time=time.perf_counter() - start,
    )
    return row


def _identity(spec: PointSpec) -> dict[str, Any]:
    return {
        "run": spec.run,
        "robot": spec.robot,
        "perturbation": spec.perturbation,
        "point": spec.point,
        "value": spec.value,
        "controller": spec.controller,
    }


def failed_point(setup: BoardSetup, spec: PointSpec, message: str) -> dict[str, Any]:
    """The row of a run that could not be simulated."""
    row = _identity(spec)
    row.update(status="error", message=message, t_end=float("nan"), wall_time=float("nan"))
    row.update(dict.fromkeys(METRICS, float("nan")))
    return row


def run_points(setup: BoardSetup, specs: Sequence[PointSpec]) -> list[dict[str, Any]]:
    """Rows of several runs, in order: the body of one Dask task."""
    return [run_point(setup, spec) for spec in specs]
