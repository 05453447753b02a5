"""The robot options of every subcommand that loads one: ``--robot``, ``--joints``, ``--package-dir``,
``--balance-inertia``; what loading found (tool extensions ignored, meshes missing, joints locked)
is printed as warning lines on standard error."""

from __future__ import annotations

import argparse
import sys

from afsmc.cli.option_table import flag, flag_names
from afsmc.model.registry import BUNDLED, load_robot
from afsmc.model.robot import RobotModel


def add_robot_arguments(p: argparse.ArgumentParser, default: str | None = "planar_3dof") -> None:
    """Add the options; with ``default=None`` the robot is optional (e.g. taken from a result)."""
    where = "default: the one recorded in the result" if default is None else f"default {default}"
    p.add_argument("--robot", default=default, help=f"robot name (see `afsmc robots`) or URDF file ({where})")
    add_loading_arguments(p)


def add_loading_arguments(p: argparse.ArgumentParser) -> None:
    """Add how the robot is loaded: ``--joints``, ``--package-dir`` and ``--balance-inertia``."""
    p.add_argument(
        "--joints",
        help="comma-separated joints to control; the others are locked at home "
        "(default: the registry's, or for a file every joint but a gripper's)",
    )
    p.add_argument(
        "--package-dir",
        dest="package_dirs",
        action="append",
        default=[],
        metavar="DIR",
        help="folder searched for meshes, package:// or relative (repeatable; searched before the defaults)",
    )
    p.add_argument(
        "--balance-inertia",
        action="store_true",
        help="repair inertias that violate the triangle inequality (moments set to their mean, as "
        "MuJoCo's balanceinertia) instead of refusing the URDF",
    )


def robot_from_arguments(args: argparse.Namespace, visuals: bool = False) -> RobotModel:
    """The robot the options name (the bundled arm when ``args.robot`` is ``None``), its warnings printed."""
    joints = None if args.joints is None else [j.strip() for j in args.joints.split(",")]
    spec = BUNDLED if args.robot is None else args.robot  # an empty --robot '' is refused, not defaulted
    with flag_names(lambda field: flag(field) if field in ("joints", "package_dirs") else None):
        robot = load_robot(
            spec,
            joints=joints,
            package_dirs=args.package_dirs,
            visuals=visuals,
            balance_inertia=args.balance_inertia,
        )
    print_warnings(robot)
    return robot


def print_warnings(robot: RobotModel) -> None:
    """What loading ``robot`` found and worked around, one ``afsmc: warning:`` line each."""
    for warning in robot.warnings:
        print(f"afsmc: warning: {warning}", file=sys.stderr)
