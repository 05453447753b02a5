"""Subcommand ``robots``: the robots afsmc can load by name, with their degrees of freedom."""

from __future__ import annotations

import argparse

from afsmc.core.exceptions import AfsmcError
from afsmc.model.registry import describe_robot, robot_names
from afsmc.model.robot import RobotModel


def _cmd_robots(args: argparse.Namespace) -> int:
    print(f"{'name':28s} {'DOF':>4s} {'controlled':>10s}  end effector")
    for name in robot_names():
        try:
            desc = describe_robot(name)
            dof = RobotModel.from_urdf(desc.urdf).nv
        except AfsmcError as exc:
            print(f"{name:28s} unavailable: {exc}")
            continue
        controlled = len(desc.defaults.joints) if desc.defaults.joints else dof
        print(f"{name:28s} {dof:>4d} {controlled:>10d}  {desc.defaults.end_effector or '-'}")
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``robots`` to the ``afsmc`` parser."""
    robots = sub.add_parser("robots", help="list the robots that --robot accepts by name")
    robots.set_defaults(handler=_cmd_robots)
