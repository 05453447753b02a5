"""Benchmarks of afsmc: controller update cost against Pinocchio's RNEA, and real-time factor.

Run with ``python benchmarks/run.py`` (or ``make bench``); ``--quick`` is a smoke test.

Every figure is measured in this one process. Per-call costs are timed in blocks of many
calls with :func:`time.perf_counter_ns`, the workloads alternating block by block (their
order rotating each round) so that they see the same machine state; the reported cost is
the median over the rounds, and each ratio to RNEA is the median of the per-round ratios.
"""

from __future__ import annotations

import argparse
import gc
import platform
import statistics
import time
from collections.abc import Callable, Hashable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

import afsmc
from afsmc.model.trajectories import Trajectory

Vector = NDArray[np.float64]
#: A workload: runs its operation ``n`` times and returns the elapsed time [ns].
Block = Callable[[int], int]
K = TypeVar("K", bound=Hashable)

SCENARIO = "tracking"
DT = 1e-4
#: Time on the desired trajectory where the benchmark state is taken [s].
STATE_TIME = 0.5
#: Tracking error of the benchmark state: position [rad] and velocity [rad/s].
STATE_ERROR = (2e-3, 1e-2)
RATIO_TARGET = 10.0
RTF_TARGET = 10.0
CONTROLLERS = ("afsmc", "fsmc", "smc", "ctc")
#: Control periods of the real-time runs [s]: every physics step (the target), then 1 kHz.
CONTROL_PERIODS = (DT, 1e-3)


@dataclass(frozen=True)
class Settings:
    """How much to measure.

    Attributes:
        blocks: Rounds of the per-call benchmark (each workload runs one block per round).
        calls: Calls per block.
        runs: Runs of each real-time-factor measurement.
    """

    blocks: int
    calls: int
    runs: int


FULL = Settings(blocks=7, calls=20_000, runs=3)
QUICK = Settings(blocks=3, calls=2_000, runs=1)


@dataclass(frozen=True)
class CallCost:
    """Per-call cost of one workload.

    Attributes:
        label: What was called.
        us: Median time per call over the blocks [µs].
        ratio: Median over the rounds of (this block's time / the RNEA block's time).
    """

    label: str
    us: float
    ratio: float


@dataclass(frozen=True)
class RealTimeFactor:
    """Wall time of the AFSMC tracking scenario.

    Attributes:
        control_dt: Control period [s] (the physics step is always :data:`DT`).
        simulated: Simulated time [s].
        wall: Median wall time over the runs [s].
    """

    control_dt: float
    simulated: float
    wall: float

    @property
    def factor(self) -> float:
        """Simulated time per wall-clock time."""
        return self.simulated / self.wall

    @property
    def control_rate(self) -> str:
        """The control rate, e.g. ``"10 kHz"``."""
        return f"{1e-3 / self.control_dt:g} kHz"


@contextmanager
def gc_paused() -> Iterator[None]:
    """Disable the garbage collector for the duration (as :mod:`timeit` does)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def time_interleaved(workloads: Mapping[K, Block], blocks: int, calls: int) -> dict[K, list[int]]:
    """Block times [ns] of each workload: a warm-up, then ``blocks`` rounds in rotating order.

    Every round runs one block of ``calls`` calls of each workload, so all of them see the
    same machine state; the garbage collector is paused throughout.
    """
    keys = list(workloads)
    times: dict[K, list[int]] = {key: [] for key in keys}
    with gc_paused():
        for block in workloads.values():
            block(max(calls // 10, 1))  # warm-up
        for round_ in range(blocks):
            shift = round_ % len(keys)
            for key in keys[shift:] + keys[:shift]:
                times[key].append(workloads[key](calls))
    return times


def median_ratio(times: Sequence[int], reference: Sequence[int]) -> float:
    """Median over the rounds of (block time / reference block time in the same round)."""
    return statistics.median(a / b for a, b in zip(times, reference, strict=True))


def rnea_block(robot: afsmc.RobotModel, q: Vector, v: Vector, a: Vector) -> Block:
    """Bare ``pinocchio.rnea`` calls on the robot's model and data."""
    rnea, model, data = pin.rnea, robot.model, robot.data

    def run(n: int) -> int:
        start = time.perf_counter_ns()
        for _ in range(n):
            rnea(model, data, q, v, a)
        return time.perf_counter_ns() - start

    return run


class ControllerBlock:
    """``controller.step`` at a fixed state, its clock advancing by ``dt`` on each call.

    The clock carries over from one block to the next, so the surface keeps integrating.
    """

    def __init__(self, controller: afsmc.Controller, q: Vector, dq: Vector, dt: float) -> None:
        self.controller = controller
        self.q = q
        self.dq = dq
        self.dt = dt
        self.t = 0.0

    def __call__(self, n: int) -> int:
        """Run ``n`` control updates; return the elapsed time [ns]."""
        step, q, dq, dt, t = self.controller.step, self.q, self.dq, self.dt, self.t
        start = time.perf_counter_ns()
        for _ in range(n):
            step(t, q, dq)
            t += dt
        elapsed = time.perf_counter_ns() - start
        self.t = t
        return elapsed


def plant_block(plant: afsmc.Plant, q0: Vector, dq0: Vector, tau: Vector, dt: float) -> Block:
    """Semi-implicit Euler steps of the plant under a held torque, as in the simulator.

    Each block starts again from (q0, q̇0), so the motion stays that of a short run.
    """
    accel = plant.acceleration

    def run(n: int) -> int:
        q, dq, t = q0, dq0, 0.0
        start = time.perf_counter_ns()
        for _ in range(n):
            dq = dq + dt * accel(t, q, dq, tau)
            q = q + dt * dq
            t += dt
        return time.perf_counter_ns() - start

    return run


def benchmark_state(trajectory: Trajectory) -> tuple[Vector, Vector, Vector]:
    """A state near the desired motion: (q, q̇, q̈_d) at :data:`STATE_TIME` with a small error."""
    q_d, dq_d, ddq_d = trajectory(STATE_TIME)
    return q_d + STATE_ERROR[0], dq_d + STATE_ERROR[1], ddq_d


def measure_calls(settings: Settings) -> list[CallCost]:
    """Per-call cost of RNEA, of each controller's update and of a plant step, interleaved."""
    robot = afsmc.RobotModel.planar_arm()
    scenario = afsmc.get_scenario(SCENARIO)
    trajectory = scenario.trajectory(robot)
    q, dq, ddq_d = benchmark_state(trajectory)
    workloads: dict[str, Block] = {"pinocchio.rnea": rnea_block(robot, q, dq, ddq_d)}
    for name in CONTROLLERS:
        controller = afsmc.build_controller(name, scenario, robot, DT, trajectory)
        workloads[f"{name.upper()} update"] = ControllerBlock(controller, q, dq, DT)
    tau = robot.inverse_dynamics(q, dq, ddq_d)
    workloads["plant step"] = plant_block(afsmc.build_plant(scenario, robot), q, dq, tau, DT)

    times = time_interleaved(workloads, settings.blocks, settings.calls)
    reference = times["pinocchio.rnea"]
    return [
        CallCost(label, statistics.median(elapsed) / settings.calls / 1e3, median_ratio(elapsed, reference))
        for label, elapsed in times.items()
    ]


def measure_real_time(runs: int, control_dt: float) -> RealTimeFactor:
    """Median wall time of ``afsmc.run_scenario`` (tracking, AFSMC) over ``runs`` runs."""
    walls = []
    for _ in range(runs):
        start = time.perf_counter()
        result = afsmc.run_scenario(SCENARIO, "afsmc", dt=DT, control_dt=control_dt)
        walls.append(time.perf_counter() - start)
        if result.status != "ok":
            raise RuntimeError(f"the benchmark run {result.status}: {result.message}")
    return RealTimeFactor(control_dt, afsmc.get_scenario(SCENARIO).duration, statistics.median(walls))


def print_calls(costs: Sequence[CallCost], settings: Settings) -> None:
    """Table of per-call costs, and the AFSMC ratio line."""
    print(
        f"\n1. Cost per call (3-DOF planar arm; median of {settings.blocks} blocks of "
        f"{settings.calls} calls, interleaved)"
    )
    print(f"   {'call':<16} {'µs/call':>9} {'rnea calls':>11}")
    for cost in costs:
        print(f"   {cost.label:<16} {cost.us:>9.2f} {cost.ratio:>11.1f}")
    afsmc_cost = next(c for c in costs if c.label == "AFSMC update")
    print(f"   AFSMC update = {afsmc_cost.ratio:.1f} rnea calls (target <= {RATIO_TARGET:g})")


def print_real_time(factors: Sequence[RealTimeFactor], runs: int) -> None:
    """Table of real-time factors."""
    print(f"\n2. Real-time factor ({SCENARIO}, AFSMC; median of {runs} run{'s' * (runs > 1)})")
    print(f"   {'control':<8} {'physics':<8} {'simulated s':>11} {'wall s':>7} {'sim/wall':>9}")
    physics = f"{1e-3 / DT:g} kHz"
    for rtf in factors:
        print(
            f"   {rtf.control_rate:<8} {physics:<8} {rtf.simulated:>11g} {rtf.wall:>7.2f} {rtf.factor:>8.1f}x"
        )


def print_summary(costs: Sequence[CallCost], factors: Sequence[RealTimeFactor]) -> None:
    """The headline figures, against their targets where they have one."""
    by_label = {cost.label: cost for cost in costs}
    rnea, update = by_label["pinocchio.rnea"], by_label["AFSMC update"]
    rows: list[tuple[str, str, str, bool | None]] = [
        ("rnea call", f"{rnea.us:.2f} µs", "", None),
        ("AFSMC update", f"{update.us:.2f} µs", "", None),
        ("AFSMC update / rnea", f"{update.ratio:.1f}", f"<= {RATIO_TARGET:g}", update.ratio <= RATIO_TARGET),
    ]
    for rtf in factors:
        target = rtf.control_dt == DT
        rows.append(
            (
                f"RTF, {rtf.control_rate} control",
                f"{rtf.factor:.1f}x",
                f">= {RTF_TARGET:g}x" if target else "",
                rtf.factor >= RTF_TARGET if target else None,
            )
        )
    print("\nSummary")
    print(f"   {'figure':<22} {'value':>10} {'target':>8}  status")
    for name, value, goal, met in rows:
        status = "" if met is None else ("met" if met else "NOT met")
        print(f"   {name:<22} {value:>10} {goal:>8}  {status}".rstrip())


def main(argv: Sequence[str] | None = None) -> None:
    """Parse the options, measure everything and print the tables."""
    parser = argparse.ArgumentParser(description="Benchmarks of afsmc (see benchmarks/README.md).")
    parser.add_argument("--quick", action="store_true", help="few repetitions and one run (smoke test)")
    settings = QUICK if parser.parse_args(argv).quick else FULL
    print(
        f"afsmc {afsmc.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()} on {platform.machine()}"
    )
    costs = measure_calls(settings)
    print_calls(costs, settings)
    factors = [measure_real_time(settings.runs, control_dt) for control_dt in CONTROL_PERIODS]
    print_real_time(factors, settings.runs)
    print_summary(costs, factors)


if __name__ == "__main__":
    main()
