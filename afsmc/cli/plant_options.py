"""The options of ``run`` and ``compare`` that choose the plant engine and the digital loop."""

from __future__ import annotations

import argparse

from afsmc.simulation.digital_loop import DigitalLoop
from afsmc.simulation.plants import PLANT_BACKENDS


def add_plant_options(p: argparse.ArgumentParser) -> None:
    """Add ``--plant`` and the digital-loop options (all off by default: the ideal loop)."""
    p.add_argument(
        "--plant", choices=list(PLANT_BACKENDS), default="pinocchio", help="physics engine of the plant"
    )
    loop = p.add_argument_group("digital loop (default: ideal; see docs/simulation.md)")
    loop.add_argument("--noise-q", type=float, default=0.0, help="σ of the position noise [rad]")
    loop.add_argument("--noise-dq", type=float, default=0.0, help="σ of the velocity noise [rad/s]")
    loop.add_argument("--quantization", type=float, default=0.0, help="encoder step [rad]")
    loop.add_argument("--delay", action="store_true", help="one-sample computation delay")
    loop.add_argument(
        "--estimate-velocity", action="store_true", help="q̇ by a filtered difference of measured q"
    )
    loop.add_argument(
        "--velocity-filter-time", type=float, default=1e-3, help="low-pass of that difference [s]"
    )
    loop.add_argument("--seed", type=int, default=0, help="seed of the measurement noise")


def digital_loop(args: argparse.Namespace) -> DigitalLoop | None:
    """The digital loop the options describe; ``None`` for the ideal loop.

    Raises:
        InvalidParameterError: A negative noise level, quantization step or filter time.
    """
    loop = DigitalLoop(
        noise_q=args.noise_q,
        noise_dq=args.noise_dq,
        quantization=args.quantization,
        delay=args.delay,
        estimate_velocity=args.estimate_velocity,
        velocity_filter_time=args.velocity_filter_time,
        seed=args.seed,
    )
    return None if loop.is_ideal else loop
