"""Benchmark of afsmc's fuzzy engine beside scikit-fuzzy, on the paper's two systems, in one process.

Run with ``python benchmarks/fuzzy.py`` (about a minute; ``--quick`` is a smoke test).

For each workload the same system (same sets, same 49 rules) is evaluated by afsmc and by
scikit-fuzzy's ``ControlSystemSimulation`` (cache off, fresh inputs every call, universes of
:data:`SAMPLES` points). scikit-fuzzy always aggregates and takes a centroid; afsmc's rows
say which of its paths ran: the compiled center-average grid (the controllers' hot path),
or the general Mamdani engine with the exact centroid. Per-call times are medians over
rounds of blocks; workloads alternate round by round so that they see the same machine.
"""

from __future__ import annotations

import argparse
import gc
import platform
import statistics
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import skfuzzy
from numpy.typing import NDArray
from skfuzzy import control as ctrl

import afsmc
from afsmc.fuzzy import FuzzySystem, MamdaniSystem, reaching_law, supervisor

#: Samples of scikit-fuzzy's universes (a multiple of 6 intervals: the sets' vertices are samples).
SAMPLES = 201
BATCH = 10_000
TARGETS = {"center-average": 5000.0, "exact centroid": 500.0}
SEED = 0

Points = NDArray[np.float64]


@dataclass(frozen=True)
class Settings:
    """How much to measure: rounds, afsmc calls per block, scikit-fuzzy calls per block, batch size."""

    rounds: int
    ours: int
    theirs: int
    batch: int


FULL = Settings(rounds=5, ours=2000, theirs=10, batch=BATCH)
QUICK = Settings(rounds=2, ours=200, theirs=2, batch=500)


@dataclass(frozen=True)
class Row:
    """One comparison: afsmc's and scikit-fuzzy's time per call [s]."""

    label: str
    kind: str
    ours: float
    theirs: float

    @property
    def ratio(self) -> float:
        """How many times faster afsmc is."""
        return self.theirs / self.ours


def skfuzzy_simulation(system: MamdaniSystem) -> tuple[ctrl.ControlSystemSimulation, tuple[str, ...], str]:
    """scikit-fuzzy's simulation of the same rule base (triangles sampled on SAMPLES points)."""
    variables = {}
    for var in (*system.inputs, *system.outputs):
        universe = np.linspace(var.low, var.high, SAMPLES)
        cls = ctrl.Consequent if var in system.outputs else ctrl.Antecedent
        fuzzy_var = cls(universe, var.name)
        for term, mf in var:
            fuzzy_var[term] = skfuzzy.trapmf(universe, list(mf.trapezoid()))  # type: ignore[arg-type]
        variables[var.name] = fuzzy_var
    rules = []
    for rule in system.rules:
        (x, tx), (y, ty) = rule.antecedent
        ((z, tz),) = rule.consequent
        rules.append(ctrl.Rule(variables[x][tx] & variables[y][ty], variables[z][tz]))
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)
    return sim, tuple(v.name for v in system.inputs), system.outputs[0].name


def per_call(run: Callable[[int], None], calls: int) -> float:
    """Time of one call [s] over a block of ``calls`` calls, garbage collector off."""
    gc.disable()
    try:
        start = time.perf_counter_ns()
        run(calls)
        return (time.perf_counter_ns() - start) / calls / 1e9
    finally:
        gc.enable()


def scalar_workloads(
    grid: FuzzySystem, points: Points
) -> dict[str, tuple[Callable[[int], None], Callable[[int], None], str]]:
    """The per-point workloads of one system: (afsmc block, scikit-fuzzy block, kind)."""
    exact = grid.to_mamdani("centroid")
    sim, (x_name, y_name), out = skfuzzy_simulation(exact)
    pairs = points.tolist()
    n = len(pairs)

    def theirs(calls: int) -> None:
        for k in range(calls):
            x, y = pairs[k % n]
            sim.input[x_name] = x
            sim.input[y_name] = y
            sim.compute()
            sim.output[out]

    def grid_path(calls: int) -> None:
        f = grid.evaluate_scalar
        for k in range(calls):
            f(*pairs[k % n])

    def exact_path(calls: int) -> None:
        f = exact.evaluate_scalar
        for k in range(calls):
            f(*pairs[k % n])

    general = grid.to_mamdani()

    def general_path(calls: int) -> None:
        f = general.evaluate_scalar
        for k in range(calls):
            f(*pairs[k % n])

    return {
        f"{grid.name}, 1 point, center-average (compiled grid)": (grid_path, theirs, "center-average"),
        f"{grid.name}, 1 point, center-average (general engine)": (general_path, theirs, ""),
        f"{grid.name}, 1 point, exact centroid": (exact_path, theirs, "exact centroid"),
    }


def measure_scalar(settings: Settings) -> list[Row]:
    """Per-point costs of both systems, afsmc and scikit-fuzzy alternating."""
    rng = np.random.default_rng(SEED)
    workloads = {}
    for grid, r in ((reaching_law(), 1.0), (supervisor(), 0.01)):
        workloads.update(scalar_workloads(grid, rng.uniform(-r, r, (997, 2))))
    ours: dict[str, list[float]] = {label: [] for label in workloads}
    theirs: dict[str, list[float]] = {label: [] for label in workloads}
    for mine, other, _ in workloads.values():  # warm-up
        mine(10)
        other(1)
    sk_time: dict[str, float] = {}
    for _ in range(settings.rounds):
        for label, (mine, other, _) in workloads.items():
            ours[label].append(per_call(mine, settings.ours))
            system = label.split(",")[0]
            if system not in sk_time:
                sk_time[system] = per_call(other, settings.theirs)
            theirs[label].append(sk_time[system])
        sk_time.clear()
    return [
        Row(label, kind, statistics.median(ours[label]), statistics.median(theirs[label]))
        for label, (_, _, kind) in workloads.items()
    ]


def batch_rows(grid: FuzzySystem, points: Points, rounds: int) -> list[Row]:
    """One system on a batch: afsmc's vectorized center-average and exact centroid, scikit-fuzzy's arrays."""
    exact = grid.to_mamdani("centroid")
    sim, (x_name, y_name), out = skfuzzy_simulation(exact)
    sim = ctrl.ControlSystemSimulation(sim.ctrl)  # array inputs
    x, y = points[:, 0].copy(), points[:, 1].copy()

    def grid_batch(_: int) -> None:
        grid.evaluate(x, y)

    def exact_batch(_: int) -> None:
        exact.evaluate(points)

    def sk_batch(_: int) -> None:
        sim.input[x_name] = x
        sim.input[y_name] = y
        sim.compute()
        sim.output[out]

    grid_batch(1), exact_batch(1)  # warm-up
    mine = statistics.median(per_call(grid_batch, 1) for _ in range(rounds))
    centroid = statistics.median(per_call(exact_batch, 1) for _ in range(rounds))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        other = per_call(sk_batch, 1)
    label = f"{grid.name}, {len(points)} points"
    return [
        Row(f"{label}, center-average (vectorized)", "", mine, other),
        Row(f"{label}, exact centroid (vectorized)", "", centroid, other),
    ]


def measure_batch(settings: Settings) -> list[Row]:
    """A vectorized batch of points for both systems."""
    rng = np.random.default_rng(SEED)
    rows = []
    for grid, r in ((reaching_law(), 1.0), (supervisor(), 0.01)):
        rows += batch_rows(grid, rng.uniform(-r, r, (settings.batch, 2)), settings.rounds)
    return rows


def _time(seconds: float) -> str:
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds * 1e9:.3g} ns"


def print_rows(rows: Sequence[Row]) -> None:
    """The comparison table, with the targets where there are some."""
    print(f"   {'workload':<58} {'afsmc':>9} {'scikit-fuzzy':>13} {'ratio':>9}  target")
    for row in rows:
        target = TARGETS.get(row.kind)
        goal = "" if target is None else f">= {target:g}x {'met' if row.ratio >= target else 'NOT met'}"
        times = f"{_time(row.ours):>9} {_time(row.theirs):>13} {row.ratio:>8.0f}x"
        print(f"   {row.label:<58} {times}  {goal}".rstrip())


def main(argv: Sequence[str] | None = None) -> None:
    """Parse the options, measure and print."""
    parser = argparse.ArgumentParser(description="afsmc's fuzzy engine beside scikit-fuzzy.")
    parser.add_argument("--quick", action="store_true", help="few repetitions and a small batch (smoke test)")
    settings = QUICK if parser.parse_args(argv).quick else FULL
    print(
        f"afsmc {afsmc.__version__}, scikit-fuzzy {skfuzzy.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()} on {platform.machine()}"
    )
    print(
        f"scikit-fuzzy: ControlSystemSimulation (cache off), universes of {SAMPLES} samples, centroid; "
        f"medians of {settings.rounds} rounds"
    )
    print(
        "\n1. One point (afsmc: blocks of", settings.ours, "calls; scikit-fuzzy:", settings.theirs, "calls)"
    )
    print_rows(measure_scalar(settings))
    print(f"\n2. A batch of {settings.batch} points (scikit-fuzzy: one array-valued simulation)")
    print_rows(measure_batch(settings))


if __name__ == "__main__":
    main()
