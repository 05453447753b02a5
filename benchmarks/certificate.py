"""The run's certificate beside the run: what `afsmc run` spends on certifying per simulated second.

Run with ``python benchmarks/certificate.py``; ``--quick`` is a smoke test.

For each robot, the certificate `afsmc run` computes (:func:`run_certificate`, AFSMC on the
tracking scenario, the robot's defaults) and the run itself (``run_scenario``, fast engine)
alternate in each round at a short and a long duration (4 s and 34 s, five rounds; CPU time of
this process), the certificate also at a longer one (64 s, as ``benchmarks/cli.py`` runs).
Printed: each one's marginal CPU per simulated second [ms/s], (long − short) / (34 − 4), the
certificate's to the longer one too, and the certificate's over the run's (median of the
per-round ratios): the share of the run's cost the certificate adds. Then a 2 s run's
certificate (at most ``LOOP_STEPS`` control periods: the sampled loop's model) over a 4 s run's,
and each certificate's bound.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from timing import QUICK, median_ratio, settings_from_command_line

import afsmc
from afsmc.experiments.run_certificate import run_certificate
from afsmc.model.registry import load_robot

ROBOTS = ("planar_3dof", "ur5")
#: The short, long and longer durations [s] (the run at the first two), the rounds, and the short
#: run certified on the loop's model.
DURATIONS, QUICK_DURATIONS, ROUNDS, LOOPED = (4.0, 34.0, 64.0), (0.5, 1.0, 1.5), 5, 2.0


def certificate_cpu(robot: str, duration: float) -> tuple[float, list[float]]:
    """CPU time [s] of the run's certificate at ``duration`` [s], and its bound [rad]."""
    model = load_robot(robot)
    scenario = afsmc.get_scenario("tracking").with_changes(duration=duration)
    start = time.process_time()
    checked = run_certificate(scenario, "afsmc", model, 1e-4, None)
    cpu = time.process_time() - start
    assert checked is not None
    return cpu, checked[0].bounds["afsmc"].total.tolist()


def run_cpu(robot: str, duration: float) -> float:
    """CPU time [s] of ``run_scenario`` at ``duration`` [s] (the fast engine)."""
    model = load_robot(robot)
    start = time.process_time()
    result = afsmc.run_scenario("tracking", "afsmc", model, duration=duration)
    cpu = time.process_time() - start
    if result.info["engine"] != "fast":
        raise RuntimeError(f"the run went on the {result.info['engine']} engine")
    return cpu


def main(argv: list[str] | None = None) -> None:
    """Measure both robots, print the table."""
    settings = settings_from_command_line(
        "The run's certificate beside the run (benchmarks/README.md).", "short runs, one round", argv
    )
    short, long, longer = QUICK_DURATIONS if settings is QUICK else DURATIONS
    rounds = 1 if settings is QUICK else ROUNDS
    print(
        f"\nAFSMC tracking, dt = 1e-4 s, marginal {short:g} s -> {long:g} s, median of {rounds} rounds (CPU)"
    )
    print(
        f"   {'robot':<12} {'run ms/s':>9} {'certificate ms/s':>17} {f'to {longer:g} s':>9} "
        f"{'cert / run':>11} {'2 s / 4 s cert':>15}"
    )
    for robot in ROBOTS:
        certificate_cpu(robot, short), run_cpu(robot, short)  # warm-up: imports, numba's cache
        cert: dict[float, list[float]] = {short: [], long: [], longer: []}
        run: dict[float, list[float]] = {short: [], long: []}
        for _ in range(rounds):
            for duration in (short, long):
                cert[duration].append(certificate_cpu(robot, duration)[0])
                run[duration].append(run_cpu(robot, duration))
            cert[longer].append(certificate_cpu(robot, longer)[0])
        marginal_cert = [(b - a) / (long - short) for a, b in zip(cert[short], cert[long], strict=True)]
        to_longer = [(b - a) / (longer - short) for a, b in zip(cert[short], cert[longer], strict=True)]
        marginal_run = [(b - a) / (long - short) for a, b in zip(run[short], run[long], strict=True)]
        looped = [
            certificate_cpu(robot, LOOPED)[0] / certificate_cpu(robot, DURATIONS[0])[0] for _ in range(rounds)
        ]
        print(
            f"   {robot:<12} {1e3 * statistics.median(marginal_run):>9.2f} "
            f"{1e3 * statistics.median(marginal_cert):>17.2f} {1e3 * statistics.median(to_longer):>9.2f} "
            f"{median_ratio(marginal_cert, marginal_run):>10.2f}x {statistics.median(looped):>14.2f}x"
        )
        for duration in (LOOPED, short, long, longer):
            bound = np.array(certificate_cpu(robot, duration)[1]) * 1e3
            print(f"      bound at {duration:g} s [mrad]: {np.round(bound, 4).tolist()}")


if __name__ == "__main__":
    main()
