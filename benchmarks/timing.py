"""What the benchmarks share: interleaved blocks of calls, the workloads they time, marginal real time.

Per-call costs are timed in blocks of many calls with :func:`time.thread_time_ns` (the CPU
time of this thread: on a shared machine wall time counts other processes' turns), the
workloads alternating block by block (their order rotating each round, the garbage
collector off), so that they all see the same machine state; a cost is the median over
the rounds and a ratio the median of the per-round ratios. Real-time factors are
marginal: the CPU time of a long run minus that of a short one, over the simulated time
between them, so that setup (design, robot, numba's cache) does not count.
"""

from __future__ import annotations

import argparse
import gc
import os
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
from afsmc.control.kernels import ControlKernel, law
from afsmc.model.trajectories import Trajectory


@dataclass(frozen=True)
class Settings:
    """How much to measure: rounds of blocks, calls per block, real-time rounds and durations [s]."""

    blocks: int
    calls: int
    rounds: int
    short: float
    long: dict[str, float]


FULL = Settings(blocks=7, calls=20_000, rounds=3, short=0.5, long={"reference": 4.5, "fast": 20.5})
QUICK = Settings(blocks=3, calls=2_000, rounds=1, short=0.1, long={"reference": 0.3, "fast": 0.5})

Vector = NDArray[np.float64]
#: A workload: runs its operation ``n`` times and returns the elapsed time [ns].
Block = Callable[[int], int]
K = TypeVar("K", bound=Hashable)

#: Time on the desired trajectory where the benchmark state is taken [s].
STATE_TIME = 0.5
#: Tracking error of the benchmark state: position [rad] and velocity [rad/s].
STATE_ERROR = (2e-3, 1e-2)
#: The two engines of the simulator, the reference first.
ENGINES = ("reference", "fast")


def settings_from_command_line(
    description: str, quick_help: str, argv: Sequence[str] | None = None
) -> Settings:
    """Parse ``--quick`` (:data:`QUICK`, else :data:`FULL`) and print the line naming the environment."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true", help=quick_help)
    settings = QUICK if parser.parse_args(argv).quick else FULL
    print(
        f"afsmc {afsmc.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()} on {platform.machine()}; load average {os.getloadavg()[0]:.2f}"
    )
    return settings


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
    """Block times [ns] of each workload: a warm-up, then ``blocks`` rounds in rotating order."""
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


def median_ratio(times: Sequence[float], reference: Sequence[float]) -> float:
    """Median over the rounds of (time / reference time in the same round)."""
    return statistics.median(a / b for a, b in zip(times, reference, strict=True))


def benchmark_state(trajectory: Trajectory) -> tuple[Vector, Vector, Vector]:
    """A state near the desired motion: (q, q̇, q̈_d) at :data:`STATE_TIME` with a small error."""
    q_d, dq_d, ddq_d = trajectory(STATE_TIME)
    return q_d + STATE_ERROR[0], dq_d + STATE_ERROR[1], ddq_d


def rnea_block(robot: afsmc.RobotModel, q: Vector, v: Vector, a: Vector) -> Block:
    """Bare ``pinocchio.rnea`` calls on the robot's model and data."""
    rnea, model, data = pin.rnea, robot.model, robot.data

    def run(n: int) -> int:
        start = time.thread_time_ns()
        for _ in range(n):
            rnea(model, data, q, v, a)
        return time.thread_time_ns() - start

    return run


def update_block(controller: afsmc.Controller, q: Vector, dq: Vector, dt: float, engine: str) -> Block:
    """Control updates at a fixed state, the clock advancing by ``dt`` each call (across blocks too).

    ``"reference"`` calls ``controller.step``; ``"fast"`` the compiled update
    (:meth:`ControlKernel.update`: prepare, the RNEA, react), as the fast loop does.
    """
    clock = [0.0]
    kernel = ControlKernel([controller])
    kernel.signals[law.X_Q, 0], kernel.signals[law.X_DQ, 0] = q, dq

    def reference(n: int) -> int:
        step, t = controller.step, clock[0]
        start = time.thread_time_ns()
        for _ in range(n):
            step(t, q, dq)
            t += dt
        clock[0] = t
        return time.thread_time_ns() - start

    def fast(n: int) -> int:
        update, t = kernel.update, clock[0]
        start = time.thread_time_ns()
        for _ in range(n):
            update(t)
            t += dt
        clock[0] = t
        return time.thread_time_ns() - start

    return reference if engine == "reference" else fast


def plant_block(plant: afsmc.Plant, q0: Vector, dq0: Vector, tau: Vector, dt: float) -> Block:
    """Semi-implicit Euler steps of the plant under a held torque, as in the reference simulator."""
    accel = plant.acceleration

    def run(n: int) -> int:
        q, dq, t = q0, dq0, 0.0
        start = time.thread_time_ns()
        for _ in range(n):
            dq = dq + dt * accel(t, q, dq, tau)
            q = q + dt * dq
            t += dt
        return time.thread_time_ns() - start

    return run


#: A real-time workload: a run of the given duration [s], with the short and long durations to time.
RealTimeRun = tuple[Callable[[float], afsmc.SimulationResult], float, float]


def marginal_interleaved(runs: Mapping[K, RealTimeRun], rounds: int) -> dict[K, list[float]]:
    """CPU time per simulated second of each workload, per round [s/s].

    Each workload first runs its short duration once as a warm-up (numba's cache, the
    design's first calls). Then in each round every workload runs its short then its long
    duration, workloads in rotating order; the figure is (long CPU − short CPU) /
    (long − short). Every run must end ``ok``.
    """
    for run, short, _ in runs.values():
        run(short)  # warm-up
    keys = list(runs)
    costs: dict[K, list[float]] = {key: [] for key in keys}
    for round_ in range(rounds):
        shift = round_ % len(keys)
        for key in keys[shift:] + keys[:shift]:
            run, short, long = runs[key]
            spent = []
            for duration in (short, long):
                start = time.thread_time()
                result = run(duration)
                spent.append(time.thread_time() - start)
                if result.status != "ok":
                    raise RuntimeError(f"benchmark run {key} ended {result.status}: {result.message}")
            costs[key].append((spent[1] - spent[0]) / (long - short))
    return costs
