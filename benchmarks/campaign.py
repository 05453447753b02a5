"""Campaign throughput on Dask: runs per second on 1 and 2 workers, and Dask's overhead per run.

The same runs (AFSMC on the tracking scenario with sampled payload, friction and initial
offsets; 0.5 s simulated at 10 kHz each) are timed three ways in one invocation:

1. a plain loop in this process (``afsmc.experiments.campaign.runs.run_batch``), no Dask;
2. a LocalCluster of 1 single-threaded worker process, through
   ``afsmc.experiments.campaign.execution.execute``;
3. a LocalCluster of 2 such workers.

Cluster start-up and the first import of afsmc on each worker are timed apart and
excluded from the throughput (they are paid once per campaign, not per run). Each timing
is the best of ``--repeat`` interleaved rounds. Targets: 2 workers >= 1.7x one worker; Dask overhead
< 10 % of a run. On a shared machine the ratios move with the load of other processes.

    python benchmarks/campaign.py            # 32 runs of 0.5 s, best of 3
    python benchmarks/campaign.py --quick    # smoke test of the script, not a measurement
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

from afsmc.experiments.campaign import parse_config
from afsmc.experiments.campaign.execution import execute, local_cluster
from afsmc.experiments.campaign.runs import RunSetup, RunSpec, load_robot, run_batch
from afsmc.experiments.campaign.sweep import plan_campaign


def _plan(runs: int, duration: float) -> tuple[RunSetup, list[RunSpec]]:
    config = parse_config(
        {
            "campaign": {"controllers": ["afsmc"], "samples": runs, "seed": 1},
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
    plan = plan_campaign(config)
    return plan.setup, plan.specs


def _warm(robot: str) -> int:
    """Import afsmc and load the robot on a worker (paid once per worker)."""
    load_robot(robot)
    return os.getpid()


def _loop(setup: RunSetup, specs: list[RunSpec]) -> float:
    start = time.perf_counter()
    rows = run_batch(setup, specs)
    elapsed = time.perf_counter() - start
    if not all(r["status"] == "ok" for r in rows):
        raise RuntimeError("benchmark runs must not fail")
    return elapsed


def _cluster(workers: int, robot: str) -> tuple[Any, Any, float]:
    """A LocalCluster as afsmc starts one, warmed up; and its start-up time [s]."""
    import distributed

    start = time.perf_counter()
    cluster = local_cluster(workers)
    client = distributed.Client(cluster, set_as_default=False)
    client.run(_warm, robot)
    return cluster, client, time.perf_counter() - start


def _dask(client: Any, setup: RunSetup, specs: list[RunSpec], batch: int | None) -> float:
    rows: list[dict[str, Any]] = []
    start = time.perf_counter()
    execute(client, setup, specs, rows.extend, size=batch)
    elapsed = time.perf_counter() - start
    if len(rows) != len(specs) or not all(r["status"] == "ok" for r in rows):
        raise RuntimeError("every benchmark run must come back ok")
    return elapsed


def main() -> None:
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=32, help="runs per timing (default 32)")
    parser.add_argument(
        "--duration", type=float, default=0.5, help="simulated time per run [s] (default 0.5)"
    )
    parser.add_argument(
        "--repeat", type=int, default=3, help="rounds per timing; the best counts (default 3)"
    )
    parser.add_argument("--batch", type=int, help="runs per Dask task (default: afsmc's choice)")
    parser.add_argument("--quick", action="store_true", help="8 runs of 0.1 s, 1 round: a smoke test")
    args = parser.parse_args()
    if args.quick:
        args.runs, args.duration, args.repeat = 8, 0.1, 1
    setup, specs = _plan(args.runs, args.duration)
    print(
        f"{args.runs} runs of AFSMC, {args.duration:g} s simulated each at dt = 1e-4 s; "
        f"cores: {os.cpu_count()}; best of {args.repeat} interleaved rounds; "
        f"load average before: {os.getloadavg()[0]:.2f}"
    )
    run_batch(setup, specs[:1])  # load the robot here too, as on a warm worker
    cluster1, client1, startup1 = _cluster(1, setup.robot)
    cluster2, client2, startup2 = _cluster(2, setup.robot)
    times: dict[str, list[float]] = {"loop": [], "one": [], "two": []}
    try:
        for _ in range(args.repeat):  # interleaved, so a burst of load hits all three alike
            times["loop"].append(_loop(setup, specs))
            times["one"].append(_dask(client1, setup, specs, args.batch))
            times["two"].append(_dask(client2, setup, specs, args.batch))
    finally:
        for client, cluster in ((client1, cluster1), (client2, cluster2)):
            client.close()
            cluster.close()
    loop, one, two = (min(times[k]) for k in ("loop", "one", "two"))
    one_d = {"time": one, "startup": startup1}
    two_d = {"time": two, "startup": startup2}
    n = args.runs
    rows = [
        ("plain loop, this process", loop, "-"),
        ("Dask, 1 worker", one, f"{one_d['startup']:.2f}"),
        ("Dask, 2 workers", two, f"{two_d['startup']:.2f}"),
    ]
    print(f"{'execution':<26} {'time [s]':>9} {'runs/s':>8} {'start-up [s]':>13}")
    for name, t, startup in rows:
        print(f"{name:<26} {t:>9.2f} {n / t:>8.2f} {startup:>13}")
    speedup = one / two
    overhead = (one - loop) / n
    print(f"speed-up 2 workers / 1 worker: {speedup:.2f}x (target >= 1.7x)")
    print(f"load average after: {os.getloadavg()[0]:.2f} (other processes compete for the same cores)")
    print(
        f"Dask overhead per run (1 worker vs plain loop): {1e3 * overhead:.1f} ms, "
        f"{100 * overhead / (loop / n):.1f} % of a run (target < 10 %)"
    )


if __name__ == "__main__":
    main()
