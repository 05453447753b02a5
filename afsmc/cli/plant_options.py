"""The options of ``run`` and ``compare`` that choose the plant engine and the digital loop."""

from __future__ import annotations

import argparse
from dataclasses import asdict, fields
from typing import Any

from afsmc.cli.option_table import NEEDS, check_needs, flag
from afsmc.core.exceptions import InvalidParameterError
from afsmc.model.digital_loop import VELOCITY_SOURCES, DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants import PLANT_BACKENDS

#: Digital-loop options, named like the fields of :class:`~afsmc.model.digital_loop.DigitalLoop`.
LOOP_OPTIONS = tuple(f.name for f in fields(DigitalLoop))
#: The settings of one velocity source (see :data:`afsmc.cli.option_table.NEEDS`).
SOURCE_SETTINGS = tuple(k for k in LOOP_OPTIONS if k in NEEDS and NEEDS[k].options == ("velocity",))


def add_plant_options(p: argparse.ArgumentParser) -> None:
    """Add ``--plant`` and the digital-loop options (all off by default: the ideal loop)."""
    p.add_argument(
        "--plant", choices=list(PLANT_BACKENDS), help="physics engine of the plant (default pinocchio)"
    )
    add_loop_options(p)


def add_loop_options(
    p: argparse.ArgumentParser, title: str = "digital loop (default: ideal; see docs/simulation.md)"
) -> None:
    """The digital-loop options (all off by default: the ideal loop)."""
    loop = p.add_argument_group(title)
    loop.add_argument("--noise-q", type=float, help="σ of the position noise [rad] (default 0)")
    loop.add_argument("--noise-dq", type=float, help="σ of the velocity noise [rad/s] (default 0)")
    loop.add_argument("--quantization", type=float, help="encoder step [rad] (default 0)")
    loop.add_argument(
        "--delay",
        type=int,
        nargs="?",
        const=1,
        metavar="N",
        help="computation delay of N control periods (--delay alone: 1; default 0)",
    )
    loop.add_argument(
        "--velocity",
        choices=list(VELOCITY_SOURCES),
        help="q̇ read (with --noise-dq), by a filtered difference of q, or by a model observer "
        "that also predicts the delay away (default measured)",
    )
    loop.add_argument(
        "--velocity-filter-time", type=float, help="low-pass of the difference [s] (default: designed)"
    )
    loop.add_argument(
        "--observer-bandwidth", type=float, help="bandwidth of the observer [rad/s] (default: designed)"
    )
    loop.add_argument("--seed", type=int, help="seed of the measurement noise (default 0)")


def digital_loop(args: argparse.Namespace, base: DigitalLoop | None = None) -> DigitalLoop | None:
    """The digital loop the options describe, over ``base`` (a preset's); ``None`` for the ideal loop.

    Raises:
        InvalidParameterError: A negative noise level, quantization step or filter time, or
            an option that needs another one (:data:`afsmc.cli.option_table.NEEDS`).
    """
    given: dict[str, Any] = {k: getattr(args, k) for k in LOOP_OPTIONS if getattr(args, k, None) is not None}
    merged = {} if base is None else asdict(base)
    if "velocity" in given:  # another velocity source: the preset's settings of its own do not apply
        merged = {k: v for k, v in merged.items() if k not in SOURCE_SETTINGS}
    merged.update(given)
    check_needs(getattr(args, "command", ""), given, {"velocity": "measured", **merged})
    loop = DigitalLoop(**merged)
    return None if loop.is_ideal else loop


def check_loop_robot(args: argparse.Namespace, loop: DigitalLoop | None, robot: RobotModel) -> None:
    """Refuse a digital loop on a robot with continuous joints, naming the first loop option typed
    (the sensor reads joint angles; such a joint's q is a (cos θ, sin θ) pair).

    Raises:
        InvalidParameterError: The loop is not ideal and the robot's nq differs from its nv.
    """
    if loop is None or robot.nq == robot.nv:
        return
    typed = [k for k in LOOP_OPTIONS if getattr(args, k, None) is not None]
    field, value = (flag(typed[0]), getattr(args, typed[0])) if typed else ("the preset's [loop]", loop)
    raise InvalidParameterError(
        field,
        value,
        f"left out on {robot.name}: the digital loop reads joint angles, and its continuous joints have "
        "(cos θ, sin θ) pairs as their q (an ideal loop runs)",
    )
