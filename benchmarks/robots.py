"""Benchmarks on other robots: the AFSMC update and the real-time factor, planar arm beside ur5 and panda.

Run with ``python benchmarks/robots.py``; ``--quick`` is a smoke test.

Everything is measured in this one process, as in ``benchmarks/run.py`` (whose helpers this
script reuses): per-call costs are timed in blocks of many calls with
:func:`time.perf_counter_ns`, all robots' workloads alternating block by block (their order
rotating each round, the garbage collector off); the reported cost is the median over the
rounds, and the ratio to RNEA is the median of the per-round ratios against the RNEA block of
the *same* robot. The real-time runs also alternate between robots, run by run.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from run import Block, ControllerBlock, Settings, benchmark_state, median_ratio, rnea_block, time_interleaved

import afsmc
from afsmc.model.registry import load_robot

SCENARIO = "tracking"
CONTROLLER = "afsmc"
DT = 1e-4  # physics and control step [s]
#: Robots compared, by registry name: the paper's arm, ur5 (6 DOF), panda (7 arm joints).
ROBOTS = ("planar_3dof", "ur5", "panda")

FULL = Settings(blocks=7, calls=20_000, runs=3)
QUICK = Settings(blocks=3, calls=2_000, runs=1)
#: Simulated time of the real-time runs [s]: the scenario's 4 s, or this with ``--quick``.
QUICK_DURATION = 0.5


@dataclass(frozen=True)
class UpdateCost:
    """Cost of one AFSMC update on one robot.

    Attributes:
        robot: Registry name.
        dof: Controlled degrees of freedom.
        rnea_us: Median time of one ``pinocchio.rnea`` call on the robot's model [µs].
        update_us: Median time of one ``controller.step`` [µs].
        ratio: Median over the rounds of (update block time / RNEA block time).
    """

    robot: str
    dof: int
    rnea_us: float
    update_us: float
    ratio: float


@dataclass(frozen=True)
class RobotRealTime:
    """Wall time of the AFSMC tracking scenario on one robot.

    Attributes:
        robot: Registry name.
        dof: Controlled degrees of freedom.
        simulated: Simulated time [s].
        wall: Median wall time over the runs [s], setup included.
    """

    robot: str
    dof: int
    simulated: float
    wall: float

    @property
    def factor(self) -> float:
        """Simulated time per wall-clock time."""
        return self.simulated / self.wall

    @property
    def step_us(self) -> float:
        """Wall time per physics step (one control update and one plant step) [µs]."""
        return 1e6 * self.wall / round(self.simulated / DT)


def label(robot: afsmc.RobotModel, name: str) -> str:
    """The robot's name, with the full model's DOF when some joints are locked."""
    if robot.reduction is None:
        return name
    return f"{name} ({robot.nv} of {robot.reduction[1].size})"


def measure_updates(robots: dict[str, afsmc.RobotModel], settings: Settings) -> list[UpdateCost]:
    """Per-call cost of RNEA and of the AFSMC update on each robot, all blocks interleaved."""
    scenario = afsmc.get_scenario(SCENARIO)
    workloads: dict[tuple[str, str], Block] = {}
    for name, robot in robots.items():
        trajectory = scenario.trajectory(robot)
        q, dq, ddq_d = benchmark_state(trajectory)
        controller = afsmc.build_controller(CONTROLLER, scenario, robot, DT, trajectory)
        workloads[name, "rnea"] = rnea_block(robot, q, dq, ddq_d)
        workloads[name, "update"] = ControllerBlock(controller, q, dq, DT)

    times = time_interleaved(workloads, settings.blocks, settings.calls)
    per_call = settings.calls * 1e3  # ns per block -> µs per call
    return [
        UpdateCost(
            name,
            robot.nv,
            statistics.median(times[name, "rnea"]) / per_call,
            statistics.median(times[name, "update"]) / per_call,
            median_ratio(times[name, "update"], times[name, "rnea"]),
        )
        for name, robot in robots.items()
    ]


def measure_real_time(robots: dict[str, afsmc.RobotModel], runs: int, duration: float) -> list[RobotRealTime]:
    """Median wall time of ``afsmc.run_scenario`` (tracking, AFSMC) per robot, robots alternating."""
    names = list(robots)
    walls: dict[str, list[float]] = {name: [] for name in names}
    for run_ in range(runs):
        shift = run_ % len(names)
        for name in names[shift:] + names[:shift]:
            start = time.perf_counter()
            result = afsmc.run_scenario(SCENARIO, CONTROLLER, robots[name], dt=DT, duration=duration)
            walls[name].append(time.perf_counter() - start)
            if result.status != "ok":
                raise RuntimeError(f"the benchmark run on {name} {result.status}: {result.message}")
    return [RobotRealTime(name, robots[name].nv, duration, statistics.median(walls[name])) for name in names]


def print_updates(costs: Sequence[UpdateCost], labels: dict[str, str], settings: Settings) -> None:
    """Table of update costs, one row per robot."""
    print(
        f"\n1. AFSMC update against rnea on the same robot (median of {settings.blocks} blocks of "
        f"{settings.calls} calls, interleaved)"
    )
    print(f"   {'robot':<18} {'DOF':>3} {'rnea µs':>8} {'AFSMC µs':>9} {'rnea calls':>11}")
    for cost in costs:
        print(
            f"   {labels[cost.robot]:<18} {cost.dof:>3} {cost.rnea_us:>8.2f} {cost.update_us:>9.2f} "
            f"{cost.ratio:>11.1f}"
        )


def print_real_time(factors: Sequence[RobotRealTime], labels: dict[str, str], runs: int) -> None:
    """Table of real-time factors, one row per robot."""
    simulated = factors[0].simulated
    print(
        f"\n2. Real-time factor ({SCENARIO}, {CONTROLLER.upper()}, {simulated:g} s simulated, "
        f"{1e-3 / DT:g} kHz physics and control; median of {runs} run{'s' * (runs > 1)}, setup included)"
    )
    print(f"   {'robot':<18} {'DOF':>3} {'wall s':>7} {'µs/step':>8} {'sim/wall':>9}")
    for rtf in factors:
        row = f"{labels[rtf.robot]:<18} {rtf.dof:>3} {rtf.wall:>7.2f} {rtf.step_us:>8.1f}"
        print(f"   {row} {rtf.factor:>8.1f}x")


def main(argv: Sequence[str] | None = None) -> None:
    """Parse the options, measure every robot and print the tables."""
    parser = argparse.ArgumentParser(
        description="AFSMC on the planar arm, ur5 and panda (benchmarks/README.md)."
    )
    parser.add_argument("--quick", action="store_true", help=f"few repetitions, {QUICK_DURATION:g} s runs")
    quick = parser.parse_args(argv).quick
    settings = QUICK if quick else FULL
    duration = QUICK_DURATION if quick else afsmc.get_scenario(SCENARIO).duration
    print(
        f"afsmc {afsmc.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()} on {platform.machine()}"
    )
    robots = {name: load_robot(name) for name in ROBOTS}
    labels = {name: label(robot, name) for name, robot in robots.items()}
    print_updates(measure_updates(robots, settings), labels, settings)
    print_real_time(measure_real_time(robots, settings.runs, duration), labels, settings.runs)


if __name__ == "__main__":
    main()
