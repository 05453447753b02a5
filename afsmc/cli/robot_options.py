"""The ``--robot``, ``--joints`` and ``--package-dir`` options of every subcommand that loads a robot."""

from __future__ import annotations

import argparse

from afsmc.model.registry import BUNDLED, load_robot
from afsmc.model.robot import RobotModel


def add_robot_arguments(p: argparse.ArgumentParser, default: str | None = "planar_3dof") -> None:
    """Add the options; with ``default=None`` the robot is optional (e.g. taken from a result)."""
    where = "default: the one recorded in the result" if default is None else f"default {default}"
    p.add_argument("--robot", default=default, help=f"robot name (see `afsmc robots`) or URDF file ({where})")
    p.add_argument("--joints", help="comma-separated joints to control; the others are locked at home")
    p.add_argument(
        "--package-dir",
        dest="package_dirs",
        action="append",
        default=[],
        metavar="DIR",
        help="folder searched for package:// meshes (repeatable; searched before the defaults)",
    )


def robot_from_arguments(args: argparse.Namespace, visuals: bool = False) -> RobotModel:
    """The robot the options name (the bundled arm when ``args.robot`` is ``None``)."""
    joints = None if args.joints is None else [j.strip() for j in args.joints.split(",")]
    spec = BUNDLED if args.robot is None else args.robot  # an empty --robot '' is refused, not defaulted
    return load_robot(spec, joints=joints, package_dirs=args.package_dirs, visuals=visuals)
