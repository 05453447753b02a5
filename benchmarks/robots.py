"""Benchmarks on other robots: the AFSMC update and the real-time factor, planar arm beside ur5 and panda.

Run with ``python benchmarks/robots.py``; ``--quick`` is a smoke test.

Everything is measured in this one process, the reference path beside the fast one, with
the helpers of ``benchmarks/timing.py``: all robots' and both engines' update blocks
interleaved (ratios against the RNEA block of the *same* robot, medians of per-round
ratios), and marginal real-time factors of ``run_scenario("tracking", "afsmc", robot)``
at 10 kHz control and physics, robots and engines alternating. Each factor is also given
normalized to a machine where ``pinocchio.rnea`` on the planar arm takes 0.59 µs (issue
28's reference; machines here differ by 3x): RTF × (that call's µs in this run) / 0.59.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence

from timing import (
    ENGINES,
    Block,
    Settings,
    benchmark_state,
    marginal_interleaved,
    median_ratio,
    rnea_block,
    settings_from_command_line,
    time_interleaved,
    update_block,
)

import afsmc
from afsmc.experiments.runner import build_controller
from afsmc.model.registry import load_robot

SCENARIO = "tracking"
CONTROLLER = "afsmc"
DT = 1e-4  # physics and control step [s]
#: Robots compared, by registry name: the paper's arm, ur5 (6 DOF), panda (7 arm joints).
ROBOTS = ("planar_3dof", "ur5", "panda")
#: Real-time targets of issue 13 (fast engine, 10 kHz control), met by the Pinocchio-called loop.
RTF_TARGETS = {"planar_3dof": 15.0, "ur5": 8.0, "panda": 8.0}
#: Issue 28's targets, normalized to 0.59 µs per planar rnea, for once the dynamics are compiled.
COMPILED_TARGETS = {"planar_3dof": 60.0, "ur5": 30.0, "panda": 30.0}
#: The planar arm's rnea time the normalized figures refer to [µs].
REFERENCE_RNEA = 0.59


def label(robot: afsmc.RobotModel, name: str) -> str:
    """The robot's name, with the full model's DOF when some joints are locked."""
    if robot.reduction is None:
        return name
    return f"{name} ({robot.nv} of {robot.reduction[1].size})"


def measure_updates(
    robots: dict[str, afsmc.RobotModel], settings: Settings
) -> dict[tuple[str, str], list[int]]:
    """Block times [ns] of RNEA and of both engines' AFSMC update on each robot, all interleaved."""
    workloads: dict[tuple[str, str], Block] = {}
    for name, robot in robots.items():
        plan = afsmc.design(robot, afsmc.get_scenario(SCENARIO), DT)
        q, dq, ddq_d = benchmark_state(plan.trajectory)
        workloads[name, "rnea"] = rnea_block(robot, q, dq, ddq_d)
        for engine in ENGINES:
            workloads[name, engine] = update_block(build_controller(CONTROLLER, plan), q, dq, DT, engine)
    return time_interleaved(workloads, settings.blocks, settings.calls)


def measure_real_time(
    robots: dict[str, afsmc.RobotModel], settings: Settings
) -> dict[tuple[str, str], list[float]]:
    """Marginal wall seconds per simulated second, per (robot, engine)."""
    runs = {
        (name, engine): (
            lambda d, r=robot, e=engine: afsmc.run_scenario(
                SCENARIO, CONTROLLER, r, dt=DT, duration=d, engine=e
            ),
            settings.short,
            settings.long[engine],
        )
        for name, robot in robots.items()
        for engine in ENGINES
    }
    return marginal_interleaved(runs, settings.rounds)


def main(argv: Sequence[str] | None = None) -> None:
    """Parse the options, measure every robot and print the tables."""
    settings = settings_from_command_line(
        "AFSMC on the planar arm, ur5 and panda (benchmarks/README.md).",
        "few repetitions, short runs (smoke test)",
        argv,
    )
    robots = {name: load_robot(name) for name in ROBOTS}
    names = {name: label(robot, name) for name, robot in robots.items()}
    times = measure_updates(robots, settings)
    print(
        f"\n1. AFSMC update in RNEA calls of the same robot (median of {settings.blocks} interleaved "
        f"blocks of {settings.calls} calls)"
    )
    print(
        f"   {'robot':<18} {'DOF':>3} {'rnea µs':>8} {'ref µs':>7} {'ref rnea':>9} "
        f"{'fast µs':>8} {'fast rnea':>10}"
    )
    per_call = settings.calls * 1e3
    rnea = statistics.median(times["planar_3dof", "rnea"]) / per_call
    for name, robot in robots.items():
        us = {key: statistics.median(times[name, key]) / per_call for key in ("rnea", *ENGINES)}
        ratios = {e: median_ratio(times[name, e], times[name, "rnea"]) for e in ENGINES}
        print(
            f"   {names[name]:<18} {robot.nv:>3} {us['rnea']:>8.2f} {us['reference']:>7.2f} "
            f"{ratios['reference']:>9.1f} {us['fast']:>8.2f} {ratios['fast']:>10.1f}"
        )
    walls = measure_real_time(robots, settings)
    print(
        f"\n2. Real-time factor ({SCENARIO}, AFSMC, 10 kHz control and physics; marginal cost of "
        f"{settings.long['reference'] - settings.short:g} s (reference) and "
        f"{settings.long['fast'] - settings.short:g} s (fast) simulated; median of {settings.rounds} rounds)"
    )
    print(
        f"   {'robot':<18} {'reference':>10} {'fast':>8} {'speed-up':>9} {'target':>8}      "
        f"{'fast@0.59':>10} {'compiled target':>16}"
    )
    for name in robots:
        ref, fast = (1.0 / statistics.median(walls[name, e]) for e in ENGINES)
        speedup = median_ratio(walls[name, "reference"], walls[name, "fast"])
        met = "met" if fast >= RTF_TARGETS[name] else "NOT met"
        normalized = fast * rnea / REFERENCE_RNEA
        later = "met" if normalized >= COMPILED_TARGETS[name] else "not yet"
        print(
            f"   {names[name]:<18} {ref:>9.1f}x {fast:>7.1f}x {speedup:>8.1f}x "
            f"{'>= ' + format(RTF_TARGETS[name], 'g'):>8}  {met:<7} {normalized:>6.1f}x "
            f"{'>= ' + format(COMPILED_TARGETS[name], 'g'):>9}  {later}"
        )
    print(
        f"   (fast@0.59: the fast RTF x {rnea:.2f} / {REFERENCE_RNEA} µs, this run's planar rnea; "
        "the compiled targets are issue 28's, for the generated dynamics)"
    )


if __name__ == "__main__":
    main()
