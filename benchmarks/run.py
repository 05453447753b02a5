"""Benchmarks of afsmc on the planar arm: control update cost in RNEA calls, and real-time factor.

Run with ``python benchmarks/run.py`` (or ``make bench``); ``--quick`` is a smoke test.

Every figure is measured in this one process, the reference (numpy) path beside the fast
(compiled) one, with the helpers of ``benchmarks/timing.py``: interleaved blocks of calls,
medians over rounds, ratios as medians of per-round ratios. The real-time factor is
marginal: the wall time of the tracking scenario run for ``long`` minus that for
``short`` simulated seconds, engines alternating (setup, design and numba's cache load are
left out). The machine's other load moves the absolute figures; the ratios move less.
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
    plant_block,
    rnea_block,
    settings_from_command_line,
    time_interleaved,
    update_block,
)

import afsmc
from afsmc.experiments.runner import build_controller

SCENARIO = "tracking"
DT = 1e-4
CONTROLLERS = ("afsmc", "fsmc", "smc", "smc-bl", "smc-sta", "smc-dob", "ctc")
#: Control periods of the real-time runs [s]: every physics step (the target), then 1 kHz.
CONTROL_PERIODS = (DT, 1e-3)
#: Targets of issue 13: AFSMC update in RNEA calls (stretch), planar real-time factor (stretch).
UPDATE_TARGET, UPDATE_STRETCH, RTF_TARGET, RTF_STRETCH = 10.0, 4.0, 15.0, 50.0


def measure_calls(settings: Settings) -> dict[str, float]:
    """µs per call and RNEA calls per call of each workload (keys ``"<label>"`` and ``"<label> /rnea"``)."""
    robot = afsmc.RobotModel.planar_arm()
    plan = afsmc.design(robot, afsmc.get_scenario(SCENARIO), DT)
    q, dq, ddq_d = benchmark_state(plan.trajectory)
    workloads: dict[str, Block] = {"pinocchio.rnea": rnea_block(robot, q, dq, ddq_d)}
    for name in CONTROLLERS:
        for engine in ENGINES:
            workloads[f"{name} {engine}"] = update_block(build_controller(name, plan), q, dq, DT, engine)
    tau = robot.inverse_dynamics(q, dq, ddq_d)
    workloads["plant step reference"] = plant_block(afsmc.build_plant(plan.scenario, plan), q, dq, tau, DT)
    times = time_interleaved(workloads, settings.blocks, settings.calls)
    costs = {label: statistics.median(t) / settings.calls / 1e3 for label, t in times.items()}
    costs.update({f"{label} /rnea": median_ratio(t, times["pinocchio.rnea"]) for label, t in times.items()})
    return costs


def measure_real_time(settings: Settings) -> dict[tuple[float, str], list[float]]:
    """Marginal wall seconds per simulated second of AFSMC tracking, per (control period, engine)."""
    robot = afsmc.RobotModel.planar_arm()
    runs = {
        (control_dt, engine): (
            lambda d, c=control_dt, e=engine: afsmc.run_scenario(
                SCENARIO, "afsmc", robot, dt=DT, control_dt=c, duration=d, engine=e
            ),
            settings.short,
            settings.long[engine],
        )
        for control_dt in CONTROL_PERIODS
        for engine in ENGINES
    }
    return marginal_interleaved(runs, settings.rounds)


def print_calls(costs: dict[str, float], settings: Settings) -> None:
    """Table of update costs, reference beside fast."""
    print(
        f"\n1. Cost per control update, 3-DOF planar arm (median of {settings.blocks} interleaved blocks "
        f"of {settings.calls} calls); pinocchio.rnea = {costs['pinocchio.rnea']:.2f} µs"
    )
    print(
        f"   {'controller':<10} {'ref µs':>8} {'ref rnea':>9} {'fast µs':>8} {'fast rnea':>10} "
        f"{'speed-up':>9}"
    )
    for name in CONTROLLERS:
        ref, fast = costs[f"{name} reference"], costs[f"{name} fast"]
        ratios = costs[f"{name} reference /rnea"], costs[f"{name} fast /rnea"]
        row = f"{ref:>8.2f} {ratios[0]:>9.1f} {fast:>8.2f} {ratios[1]:>10.1f}"
        print(f"   {name:<10} {row} {ref / fast:>8.1f}x")
    step = costs["plant step reference"]
    print(
        f"   plant step (reference ABA + Euler): {step:.2f} µs "
        f"= {costs['plant step reference /rnea']:.1f} rnea"
    )


def print_real_time(walls: dict[tuple[float, str], list[float]], settings: Settings) -> dict[float, float]:
    """Table of real-time factors; returns the fast engine's factor per control period."""
    print(
        f"\n2. Real-time factor ({SCENARIO}, AFSMC, {1e-3 / DT:g} kHz physics; marginal cost of "
        f"{settings.long['reference'] - settings.short:g} s (reference) and "
        f"{settings.long['fast'] - settings.short:g} s (fast) simulated; median of {settings.rounds} rounds)"
    )
    print(f"   {'control':<8} {'reference':>10} {'fast':>8} {'speed-up':>9}")
    fast = {}
    for control_dt in CONTROL_PERIODS:
        ref_cost, fast_cost = (statistics.median(walls[control_dt, e]) for e in ENGINES)
        fast[control_dt] = 1.0 / fast_cost
        speedup = median_ratio(walls[control_dt, "reference"], walls[control_dt, "fast"])
        rate = f"{1e-3 / control_dt:g} kHz"
        print(f"   {rate:<8} {1.0 / ref_cost:>9.1f}x {1.0 / fast_cost:>7.1f}x {speedup:>8.1f}x")
    return fast


def print_summary(costs: dict[str, float], factors: dict[float, float]) -> None:
    """The headline figures against issue 13's targets."""
    ratio, rtf = costs["afsmc fast /rnea"], factors[DT]
    rows = [
        (
            "AFSMC update, fast",
            f"{ratio:.1f} rnea",
            f"<= {UPDATE_TARGET:g} ({UPDATE_STRETCH:g})",
            ratio,
            True,
        ),
        ("RTF planar, 10 kHz", f"{rtf:.1f}x", f">= {RTF_TARGET:g} ({RTF_STRETCH:g})", rtf, False),
    ]
    print("\nSummary (target, stretch in brackets)")
    for name, value, goal, x, below in rows:
        target, stretch = (UPDATE_TARGET, UPDATE_STRETCH) if below else (RTF_TARGET, RTF_STRETCH)
        met = (x <= target) if below else (x >= target)
        reached = (x <= stretch) if below else (x >= stretch)
        status = ("met" if met else "NOT met") + (", stretch met" if reached else "")
        print(f"   {name:<20} {value:>10} {goal:>14}  {status}")


def main(argv: Sequence[str] | None = None) -> None:
    """Parse the options, measure everything and print the tables."""
    settings = settings_from_command_line(
        "Benchmarks of afsmc (see benchmarks/README.md).", "few repetitions and short runs (smoke test)", argv
    )
    costs = measure_calls(settings)
    print_calls(costs, settings)
    factors = print_real_time(measure_real_time(settings), settings)
    print_summary(costs, factors)


if __name__ == "__main__":
    main()
