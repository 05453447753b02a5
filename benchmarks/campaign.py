"""Campaign throughput: simulated seconds per core-second, unbatched reference beside lockstep batches.

The same campaign runs (AFSMC on the tracking scenario, sampled payload, friction and
initial offset, dt = 1e-4 s) are timed in one invocation, in rounds that interleave:

1. unbatched, reference engine: ``run_batch(..., engine="reference")``, today's path
   (the first ``--reference-runs`` runs only: it is the slow one);
2. unbatched, fast engine: ``run_batch(...)``, one run after the other;
3. lockstep: ``run_lockstep`` on tasks of ``--batch`` runs, as a campaign's Dask task does;
4. a campaign on LocalClusters of 1 and 2 single-threaded worker processes
   (``afsmc.experiments.campaign.execution.execute`` with the campaign's own task sizes,
   each task in lockstep), core-seconds = workers × wall time.

In-process paths count the CPU time of this thread (``time.thread_time``: the LocalClusters'
schedulers run in this process, in threads of their own). Every round draws new samples
(the campaign seed changes), so no path reuses another's designs. Each round checks that
the lockstep rows equal the reference rows (every metric, relative difference 0 expected,
1e-9 allowed). Cluster start-up and the first import on each worker are excluded. Each rate
is also given normalized to a machine where ``pinocchio.rnea`` on the planar arm takes
0.59 µs (issue 28's reference): rate × (that call's µs, timed in this run) / 0.59.

    python benchmarks/campaign.py            # 32 runs of 4 s, 3 rounds
    python benchmarks/campaign.py --duration 0.5 --runs 32
    python benchmarks/campaign.py --quick    # smoke test of the script, not a measurement
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import statistics
import time
from collections.abc import Callable
from typing import Any

from afsmc.experiments.campaign import parse_config
from afsmc.experiments.campaign.execution import batch_size, execute, local_cluster
from afsmc.experiments.campaign.lockstep import run_lockstep
from afsmc.experiments.campaign.runs import METRICS, RunSetup, RunSpec, run_batch
from afsmc.experiments.campaign.sweep import plan_campaign
from afsmc.model.registry import load_robot

#: Target of issue 13: simulated seconds per core-second of the lockstep path on the planar arm.
TARGET = 25.0
#: Issue 28's target (normalized to 0.59 µs per planar rnea), for once the dynamics are compiled.
COMPILED_TARGET = 100.0


def rnea_microseconds(calls: int = 20_000, blocks: int = 5) -> float:
    """µs of one ``pinocchio.rnea`` call on the planar arm, now (median of blocks of calls)."""
    import numpy as np
    import pinocchio as pin

    from afsmc import RobotModel

    arm = RobotModel.planar_arm()
    q, v = arm.home + 0.1, np.ones(arm.nv)
    times = []
    for _ in range(blocks):
        start = time.perf_counter_ns()
        for _ in range(calls):
            pin.rnea(arm.model, arm.data, q, v, v)
        times.append(time.perf_counter_ns() - start)
    return statistics.median(times) / calls / 1e3


def plan(runs: int, duration: float, seed: int) -> tuple[RunSetup, list[RunSpec]]:
    """A campaign of ``runs`` AFSMC runs of ``duration`` seconds on seeded samples."""
    config = parse_config(
        {
            "campaign": {"controllers": ["afsmc"], "samples": runs, "seed": seed},
            "scenario": {"base": "tracking", "duration": duration},
            "simulation": {"dt": 1e-4},
            "uncertain": {
                "payload": {"distribution": "uniform", "low": 0.0, "high": 2.0},
                "friction_viscous": {"distribution": "uniform", "low": 2.5, "high": 7.5},
                "q0_offset": {"distribution": "normal", "mean": 0.0, "std": 0.01},
            },
        },
        "benchmark",
    )
    campaign = plan_campaign(config)
    return campaign.setup, campaign.specs


def cpu_seconds(work: Callable[[], list[dict[str, Any]]]) -> tuple[float, list[dict[str, Any]]]:
    """CPU time of ``work()`` in this thread [s], and its rows (which must all be ``ok``)."""
    start = time.thread_time()
    rows = work()
    elapsed = time.thread_time() - start
    if any(row["status"] != "ok" for row in rows):
        raise RuntimeError("benchmark runs must end ok")
    return elapsed, rows


def largest_difference(rows: list[dict[str, Any]], reference: list[dict[str, Any]]) -> float:
    """Largest relative difference of any metric between two lists of rows of the same runs."""
    worst = 0.0
    for a, b in zip(rows, reference, strict=True):
        for name in (*METRICS, *(k for k in b if k.split("_")[-1].isdigit())):
            x, y = float(a[name]), float(b[name])
            if x != y:
                worst = max(worst, abs(x - y) / max(abs(y), 1e-300) if math.isfinite(y) else math.inf)
    return worst


def warm(robot: str) -> int:
    """Import afsmc, load the robot and numba's cache on a worker (paid once per worker)."""
    setup, specs = plan(1, 0.01, 0)
    load_robot(robot)
    run_lockstep(setup, specs)
    return os.getpid()


def main() -> None:
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=32, help="runs per round (default 32)")
    parser.add_argument("--duration", type=float, default=4.0, help="simulated time per run [s] (default 4)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds; medians count (default 3)")
    parser.add_argument("--batch", type=int, default=16, help="runs per lockstep task (default 16)")
    parser.add_argument(
        "--reference-runs", type=int, default=4, help="runs of the reference path (default 4)"
    )
    parser.add_argument("--quick", action="store_true", help="4 runs of 0.1 s, 1 round: a smoke test")
    args = parser.parse_args()
    if args.quick:
        args.runs, args.duration, args.rounds, args.reference_runs = 4, 0.1, 1, 2
    print(
        f"{args.runs} AFSMC runs of {args.duration:g} s at dt = 1e-4 s per round, {args.rounds} rounds, "
        f"lockstep tasks of {args.batch}; cores: {os.cpu_count()}; load average: {os.getloadavg()[0]:.2f}"
    )
    import distributed

    logging.getLogger("distributed").setLevel(logging.ERROR)
    warm("planar_3dof")
    clusters = {}
    for workers in (1, 2):
        cluster = local_cluster(workers)
        client = distributed.Client(cluster, set_as_default=False)
        client.run(warm, "planar_3dof")
        clusters[workers] = (cluster, client)
    core: dict[str, list[float]] = {}
    differences = []
    try:
        for round_ in range(args.rounds):
            setup, specs = plan(args.runs, args.duration, seed=100 + round_)
            few = specs[: args.reference_runs]
            tasks = [specs[i : i + args.batch] for i in range(0, len(specs), args.batch)]
            t, reference = cpu_seconds(lambda: run_batch(setup, few, engine="reference"))  # noqa: B023
            core.setdefault("unbatched, reference", []).append(t)
            t, _ = cpu_seconds(lambda: run_batch(setup, specs))  # noqa: B023
            core.setdefault("unbatched, fast", []).append(t)
            t, rows = cpu_seconds(lambda: [row for task in tasks for row in run_lockstep(setup, task)])  # noqa: B023
            core.setdefault("lockstep, this process", []).append(t)
            differences.append(largest_difference(rows[: len(few)], reference))
            for workers, (_, client) in clusters.items():
                dask_rows: list[dict[str, Any]] = []
                start = time.perf_counter()
                execute(client, setup, specs, dask_rows.extend)
                core.setdefault(f"Dask, {workers} worker{'s' * (workers > 1)}", []).append(
                    workers * (time.perf_counter() - start)
                )
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    total = args.runs * args.duration
    rates = {
        name: (args.reference_runs if "reference" in name else args.runs)
        * args.duration
        / statistics.median(t)
        for name, t in core.items()
    }
    reference_rate = rates["unbatched, reference"]
    rnea = rnea_microseconds()
    print(f"\n{'path':<26} {'sim s / core s':>15} {'vs reference':>13} {'@0.59 µs rnea':>14}")
    for name, rate in rates.items():
        print(f"{name:<26} {rate:>15.1f} {rate / reference_rate:>12.1f}x {rate * rnea / 0.59:>14.1f}")
    print(f"(pinocchio.rnea on the planar arm: {rnea:.2f} µs in this run)")
    print(
        f"({total:g} simulated seconds per round; reference on {args.reference_runs} of the runs; "
        f"Dask tasks of {batch_size(args.runs, 1)} runs on 1 worker, {batch_size(args.runs, 2)} on 2)"
    )
    print(f"largest relative difference of a metric, lockstep vs reference rows: {max(differences):.3g}")
    for name in ("lockstep, this process", "Dask, 1 worker"):
        rate = rates[name]
        verdict = "met" if rate >= TARGET else "NOT met"
        verdict = "a --quick smoke test, no verdict" if args.quick else verdict
        normalized = rate * rnea / 0.59
        later = "met" if normalized >= COMPILED_TARGET else "not yet"
        print(
            f"{name}: {rate:.1f} sim s per core s (target >= {TARGET:g}: {verdict}); {normalized:.1f} at "
            f"0.59 µs per rnea (compiled-dynamics target >= {COMPILED_TARGET:g}: {later})"
        )
    print(f"load average after: {os.getloadavg()[0]:.2f} (other processes compete for the same cores)")
    if max(differences) > 1e-9:
        raise SystemExit("the lockstep rows differ from the reference rows")


if __name__ == "__main__":
    main()
