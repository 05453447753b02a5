"""The exported C step against the Python update, per robot, and a loopback run of the fixed-rate loop.

Run with ``python benchmarks/export.py``; ``--quick`` is a smoke test (a 1 s loopback run).

1. On the planar arm, ur5 and panda, the AFSMC design at 1 kHz is exported (``afsmc.export``)
   and compiled with the flags of ``afsmc.codegen.build``; ``afsmc_step`` is timed in C (a
   loop of calls around ``clock_gettime``, called once per block through ctypes), beside
   ``pinocchio.rnea`` from Python on the same model, the fast engine's update
   (``ControlKernel.update``) and ``Controller.step``, all blocks interleaved (``timing.py``).
   Target of issue 27: on panda, the C step costs at most one ``pinocchio.rnea`` call.
2. The exported ur5 loop (``afsmc_loop``, built by its Makefile) runs 10 s at 1 kHz against
   ``afsmc serve-robot`` on loopback; the table is its deadline misses and the distribution of
   its wake-up latency, its wait for the robot, ``afsmc_step`` and the whole cycle, and the
   robot's tracking error against the certificate's bound. Targets: at most 0.1 % of the
   deadlines missed, the error within the bound.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import json
import re
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from timing import (
    QUICK,
    Block,
    benchmark_state,
    median_ratio,
    rnea_block,
    settings_from_command_line,
    time_interleaved,
    update_block,
)

import afsmc
from afsmc.cli import main as afsmc_main
from afsmc.codegen import load_library, shared_library
from afsmc.experiments.runner import build_controller
from afsmc.export import export_controller
from afsmc.model.registry import load_robot

ROBOTS = ("planar_3dof", "ur5", "panda")
CONTROLLER = "afsmc"
CONTROL_DT = 1e-3
#: A C loop of afsmc_step calls at a fixed state, the clock advancing; it returns the elapsed time [ns].
BENCH_C = """#define _POSIX_C_SOURCE 200809L
#include <time.h>

#include "afsmc.h"

static afsmc_state state;

long long bench_steps(long n, double t0, double dt, const double *q, const double *dq)
{
    struct timespec start, end;
    afsmc_output out;
    double t = t0;
    long k;
    if (t0 == 0.0) {
        afsmc_init(&state);
    }
    clock_gettime(CLOCK_MONOTONIC, &start);
    for (k = 0; k < n; ++k) {
        afsmc_step(&state, t, q, dq, &out);
        t += dt;
    }
    clock_gettime(CLOCK_MONOTONIC, &end);
    return (long long)(end.tv_sec - start.tv_sec) * 1000000000LL + (end.tv_nsec - start.tv_nsec);
}
"""


def c_block(robot: afsmc.RobotModel, folder: Path) -> Block:
    """``afsmc_step`` of the exported AFSMC of ``robot``, timed in C at the benchmark state."""
    plan = afsmc.design(robot, afsmc.get_scenario("tracking"), CONTROL_DT)
    exported = export_controller(build_controller(CONTROLLER, plan), plan, None, plan.start)
    files = {**exported.library_files(), "bench.c": BENCH_C}
    library = load_library(shared_library(f"bench_{robot.name}", files, folder))
    function = library.bench_steps
    doubles = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
    function.argtypes = [ctypes.c_long, ctypes.c_double, ctypes.c_double, doubles, doubles]
    function.restype = ctypes.c_longlong
    q, dq, _ = benchmark_state(plan.trajectory)
    clock = [0.0]

    def run(n: int) -> int:
        elapsed = int(function(n, clock[0], CONTROL_DT, q, dq))
        clock[0] += n * CONTROL_DT
        return elapsed

    return run


def measure_steps(folder: Path, blocks: int, calls: int) -> dict[tuple[str, str], list[int]]:
    """Block times [ns] of the C step, RNEA from Python, and both Python engines' update, per robot."""
    workloads: dict[tuple[str, str], Block] = {}
    for name in ROBOTS:
        robot = load_robot(name)
        plan = afsmc.design(robot, afsmc.get_scenario("tracking"), CONTROL_DT)
        q, dq, ddq_d = benchmark_state(plan.trajectory)
        workloads[name, "c"] = c_block(robot, folder)
        workloads[name, "rnea"] = rnea_block(robot, q, dq, ddq_d)
        for engine in ("fast", "reference"):
            workloads[name, engine] = update_block(
                build_controller(CONTROLLER, plan), q, dq, CONTROL_DT, engine
            )
    return time_interleaved(workloads, blocks, calls)


def loopback(folder: Path, duration: float) -> tuple[dict[str, object], str]:
    """The exported ur5 loop against serve-robot for ``duration`` [s]: its JSON report, the robot's line."""
    flags = ["--robot", "ur5", "--control-dt", str(CONTROL_DT)]
    out = folder / "ur5-loop"
    with contextlib.redirect_stdout(io.StringIO()):
        exported = afsmc_main(["export", *flags, "--out", str(out)])
    if exported != 0:
        raise RuntimeError("afsmc export failed")
    subprocess.run(["make", "-s", "-C", str(out)], check=True, capture_output=True)
    command = [str(Path(sys.executable).parent / "afsmc"), "serve-robot", *flags, "--port", "0"]
    server = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    try:
        assert server.stdout is not None
        banner = server.stdout.readline()
        port = re.search(r"udp 127\.0\.0\.1:(\d+)", banner)
        if port is None:
            raise RuntimeError(f"serve-robot did not start: {banner}")
        print(f"   {banner.strip()}")
        loop = subprocess.run(
            [str(out / "afsmc_loop"), "--port", port.group(1), "--duration", str(duration)],
            capture_output=True,
            text=True,
            check=True,
        )
        session = server.stdout.readline().strip()
        server.wait(timeout=30)
    finally:
        server.kill()
    report: dict[str, object] = json.loads(loop.stdout.splitlines()[-1])
    return report, session


def main(argv: Sequence[str] | None = None) -> None:
    """Measure, then print the two tables."""
    settings = settings_from_command_line(
        "The exported C step and the fixed-rate loop (benchmarks/README.md).",
        "few repetitions, a 1 s loop",
        argv,
    )
    with tempfile.TemporaryDirectory(prefix="afsmc-bench-export-") as work:
        folder = Path(work)
        times = measure_steps(folder, settings.blocks, settings.calls)
        print(
            f"\n1. AFSMC step at 1 kHz, per call [µs] (median of {settings.blocks} interleaved blocks of "
            f"{settings.calls} calls) and in pinocchio.rnea calls from Python on the same model"
        )
        head = f"{'C step':>8} {'rnea':>8} {'fast':>8} {'reference':>10} {'C/rnea':>7} {'fast/C':>7}"
        print(f"   {'robot':<12} {head}")
        per_call = settings.calls * 1e3
        for name in ROBOTS:
            us = {
                key: statistics.median(times[name, key]) / per_call
                for key in ("c", "rnea", "fast", "reference")
            }
            c_rnea = median_ratio(times[name, "c"], times[name, "rnea"])
            fast_c = median_ratio(times[name, "fast"], times[name, "c"])
            print(
                f"   {name:<12} {us['c']:>8.3f} {us['rnea']:>8.3f} {us['fast']:>8.2f} "
                f"{us['reference']:>10.2f} {c_rnea:>7.2f} {fast_c:>6.1f}x"
            )
        ratio = median_ratio(times["panda", "c"], times["panda", "rnea"])
        verdict = "met" if ratio <= 1 else "NOT met"
        print(f"   target (issue 27): panda's C step <= 1 pinocchio.rnea call: {ratio:.2f}, {verdict}")
        duration = 1.0 if settings is QUICK else 10.0
        print(f"\n2. The exported ur5 loop, {duration:g} s at 1 kHz against afsmc serve-robot on loopback")
        report, session = loopback(folder, duration)
    cycles, misses = int(str(report["cycles"])), int(str(report["misses"]))
    print(
        f"   {report['scheduler']}; {cycles} cycles, {misses} deadline misses "
        f"({100 * misses / cycles:.3f} %, target <= 0.1 %), {report['late_states']} late robot states"
    )
    print(f"   {'[µs]':<22} {'p50':>8} {'p99':>8} {'max':>8}")
    rows = {"wake_ns": "wake-up latency", "wait_ns": "wait for the state", "step_ns": "afsmc_step"}
    for key, label in {**rows, "cycle_ns": "cycle (wake to send)"}.items():
        row = report[key]
        assert isinstance(row, dict)
        print(f"   {label:<22} {row['p50'] / 1e3:>8.1f} {row['p99'] / 1e3:>8.1f} {row['max'] / 1e3:>8.1f}")
    print(f"   robot: {session}")


if __name__ == "__main__":
    main()
