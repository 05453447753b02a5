"""The metrics of a run beside its simulation: ``compute_metrics`` against the per-index numpy functions.

Run with ``python benchmarks/metrics.py``; ``--quick`` is a smoke test.

AFSMC tracking (dt = 1e-4 s) on the planar arm and ur5, at the physics rate's control
(``control_dt`` = dt, the default) and at a 1 kHz loop (τ held ten steps), 4 s and 34 s. Each
result's indices are computed two ways, alternating, five rounds: ``compute_metrics`` (one
compiled pass for the sums, the spectra of τ and u_r in one call) and the reference, each index
by its own numpy function of ``afsmc.analysis.metrics`` (``iae``, ``itae``, ``ise``,
``energy``, ``per_sample_sums``, ``total_variation_rate``, ``high_frequency_fraction`` of τ and
of u_r, numpy's max and mean). Printed: the marginal CPU cost per simulated second of each,
the simulation's own (``run_scenario``), and the metrics' share of it. Times are this
process's CPU time.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np
from timing import QUICK, settings_from_command_line

import afsmc
from afsmc.analysis import metrics
from afsmc.model.registry import load_robot
from afsmc.simulation.result import SimulationResult

ROBOTS = ("planar_3dof", "ur5")
#: Control periods [s]: every physics step (None) and a 1 kHz loop.
CONTROL = (None, 1e-3)
DURATIONS, QUICK_DURATIONS, ROUNDS = (4.0, 34.0), (0.5, 2.0), 5


def reference(result: SimulationResult) -> list[np.ndarray]:
    """Every index of :class:`~afsmc.analysis.metrics.Metrics` by its own numpy function."""
    return [
        metrics.iae(result),
        metrics.itae(result),
        *metrics.per_sample_sums(result),
        metrics.ise(result),
        np.abs(result.e).max(axis=0),
        np.sqrt(np.mean(result.tau**2, axis=0)),
        metrics.total_variation_rate(result),
        metrics.high_frequency_fraction(result),
        metrics.total_variation_rate(result, "u_r"),
        metrics.high_frequency_fraction(result, signal="u_r"),
        metrics.energy(result),
    ]


def costs_per_second(
    model: afsmc.RobotModel, control: float | None, durations: tuple[float, float], rounds: int
) -> dict[str, float]:
    """Median marginal CPU cost [ms per simulated second] of the run and of each way to its metrics."""
    clock = time.process_time
    for way in WAYS.values():  # warm-up: numba's cache, the design's first calls
        way(afsmc.run_scenario("tracking", "afsmc", model, duration=durations[0], control_dt=control))
    seconds: dict[tuple[str, float], list[float]] = {}
    for _ in range(rounds):
        for duration in durations:
            start = clock()
            result = afsmc.run_scenario("tracking", "afsmc", model, duration=duration, control_dt=control)
            seconds.setdefault(("run", duration), []).append(clock() - start)
            for name, way in WAYS.items():
                start = clock()
                way(result)
                seconds.setdefault((name, duration), []).append(clock() - start)
    short, long = durations
    return {
        name: statistics.median(
            (b - a) / (long - short) * 1e3
            for a, b in zip(seconds[name, short], seconds[name, long], strict=True)
        )
        for name in ("run", *WAYS)
    }


#: The two ways to a result's metrics.
WAYS: dict[str, Callable[[SimulationResult], object]] = {
    "numpy": reference,
    "metrics": metrics.compute_metrics,
}


def main(argv: list[str] | None = None) -> None:
    """Time both ways on every robot and control period, print the per-second costs."""
    settings = settings_from_command_line("compute_metrics beside the numpy functions.", "short runs", argv)
    durations = QUICK_DURATIONS if settings is QUICK else DURATIONS
    rounds = 1 if settings is QUICK else ROUNDS
    print(
        f"\nAFSMC tracking, dt = 1e-4 s, {durations[0]:g} s and {durations[1]:g} s, median of {rounds} "
        "rounds; CPU ms per simulated second"
    )
    print(
        f"   {'robot':<12} {'control':<8} {'run':>6} {'numpy':>6} {'metrics':>8} "
        f"{'metrics/run':>12} {'numpy/metrics':>14}"
    )
    for robot in ROBOTS:
        model = load_robot(robot)
        for control in CONTROL:
            cost = costs_per_second(model, control, durations, rounds)
            label = "dt" if control is None else f"{control * 1e3:g} ms"
            print(
                f"   {robot:<12} {label:<8} {cost['run']:>6.2f} {cost['numpy']:>6.2f} "
                f"{cost['metrics']:>8.2f} {cost['metrics'] / cost['run']:>12.2f} "
                f"{cost['numpy'] / cost['metrics']:>14.2f}"
            )


if __name__ == "__main__":
    main()
