"""Cost of one plant step: the Pinocchio plant beside the MuJoCo plant, in one process.

Run with ``python benchmarks/plants.py`` (needs mujoco); ``--quick`` is a smoke test.

For each robot, three workloads advance the plant by one physics step under a held
torque, with the paper's friction and disturbance on:

- ``pinocchio``: ``Plant.acceleration`` (ABA) and afsmc's semi-implicit Euler step;
- ``mujoco``: ``MujocoPlant.acceleration`` (``mj_forward``) and the same Euler step;
- ``mujoco native``: ``MujocoPlant.native_step`` (one ``mj_step``).

Blocks of calls are timed with :func:`time.thread_time_ns` (CPU time, as every block of
``timing.py``: on a shared machine wall time counts other processes' turns), the workloads alternating
block by block (order rotated each round, GC off); figures are medians over the rounds,
and the ratio is the median of the per-round ratios to the Pinocchio block.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Sequence

import numpy as np
from timing import Block, median_ratio, plant_block, time_interleaved

import afsmc
from afsmc.model.registry import load_robot
from afsmc.simulation.plants import MujocoPlant

DT = 1e-4
ROBOTS = ("planar_3dof", "ur5", "panda")


def native_block(plant: MujocoPlant, q0: np.ndarray, tau: np.ndarray) -> Block:
    """``mj_step`` calls through :meth:`MujocoPlant.native_step`."""
    step = plant.native_step

    def run(n: int) -> int:
        q, dq, t = q0, np.zeros_like(q0), 0.0
        start = time.thread_time_ns()
        for _ in range(n):
            q, dq = step(t, q, dq, tau, DT)
            t += DT
        return time.thread_time_ns() - start

    return run


def measure(name: str, blocks: int, calls: int) -> dict[str, tuple[float, float]]:
    """µs per step and ratio to the Pinocchio step, per workload, for one robot."""
    robot = load_robot(name)
    q0 = robot.home.copy()
    tau = robot.gravity_torque(q0)  # hold the arm roughly in place
    workloads: dict[str, Block] = {
        "pinocchio": plant_block(afsmc.PinocchioPlant(robot), q0, np.zeros(robot.nv), tau, DT),
        "mujoco": plant_block(MujocoPlant(robot), q0, np.zeros(robot.nv), tau, DT),
        "mujoco native": native_block(MujocoPlant(robot), q0, tau),
    }
    times = time_interleaved(workloads, blocks, calls)
    reference = times["pinocchio"]
    return {
        label: (statistics.median(elapsed) / calls / 1e3, median_ratio(elapsed, reference))
        for label, elapsed in times.items()
    }


def main(argv: Sequence[str] | None = None) -> None:
    """Measure every robot and print one table."""
    parser = argparse.ArgumentParser(description="Plant step cost: Pinocchio vs MuJoCo.")
    parser.add_argument("--quick", action="store_true", help="few repetitions (smoke test)")
    quick = parser.parse_args(argv).quick
    blocks, calls = (3, 500) if quick else (7, 5000)
    import mujoco

    print(
        f"afsmc {afsmc.__version__}, mujoco {mujoco.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()} on {platform.machine()}"
    )
    print(f"Plant step at dt = {DT:g} s, friction and disturbance on (median of {blocks} blocks of {calls})")
    print(f"   {'robot':<12} {'plant':<14} {'µs/step':>8} {'x pinocchio':>12}")
    for name in ROBOTS:
        for label, (us, ratio) in measure(name, blocks, calls).items():
            print(f"   {name:<12} {label:<14} {us:>8.2f} {ratio:>12.2f}")


if __name__ == "__main__":
    main()
