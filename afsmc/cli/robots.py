"""Subcommands ``robots`` and ``matrix``: robots loadable by name, and how each controller does on them."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from afsmc.cli.option_table import flag, given_options
from afsmc.core.exceptions import AfsmcError, InvalidParameterError
from afsmc.model.registry import describe_robot, robot_names
from afsmc.model.robot import RobotModel


def _cmd_robots(args: argparse.Namespace) -> int:
    if args.robot is not None:
        return _joints_of(args)
    given = given_options(args)  # an empty --joints '' too
    for dest in ("joints", "package_dirs", "balance_inertia"):
        if dest in given:
            raise InvalidParameterError(
                flag(dest), given[dest], "given with a robot (the list loads each as it is)"
            )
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


def _joints_of(args: argparse.Namespace) -> int:
    """One robot's controlled joints in the order of every per-joint array (a run's JSON, the
    exported C API), with their limits, loaded as ``--joints``, ``--package-dir`` and
    ``--balance-inertia`` say; what loading locked is on the warning lines."""
    from afsmc.cli.robot_options import robot_from_arguments

    robot = robot_from_arguments(args)
    low, high = robot.position_limits
    velocity, effort = robot.velocity_limit, robot.effort_limit
    print(f"{robot.name}: {robot.nv} controlled joints, end effector {robot.end_effector or '-'}")
    print(f"{'joint':28s} {'unit':>4s} {'lower':>10s} {'upper':>10s} {'velocity':>12s} {'effort':>10s}")
    for name, joint, unit in zip(robot.joint_names, robot.model.joints[1:], robot.joint_units, strict=True):
        i, v = joint.idx_q, joint.idx_v
        ranged = joint.nq == 1 and np.isfinite(low[i]) and np.isfinite(high[i]) and low[i] < high[i]
        lower, upper = (_limit(x[i]) if ranged else "-" for x in (low, high))
        rate, torque = _limit(velocity[v], f"{unit}/s"), _limit(effort[v], "N" if unit == "m" else "N·m")
        print(f"{name:28s} {unit:>4s} {lower:>10s} {upper:>10s} {rate:>12s} {torque:>10s}")
    return 0


def _limit(value: float, unit: str = "") -> str:
    """A limit as the table gives it, with its unit: ``-`` where the URDF sets none (not finite, or 0)."""
    if not (np.isfinite(value) and value != 0.0):
        return "-"
    return f"{value:.4g} {unit}".rstrip()


def _names(field: str, text: str | None, known: tuple[str, ...] | list[str]) -> list[str] | None:
    """A comma-separated list of names, each one of ``known``, none twice."""
    from afsmc.core.validation import choice

    if text is None:
        return None
    return _once(field, [choice(field, name.strip().lower(), known) for name in text.split(",")])


def _once(field: str, names: list[str]) -> list[str]:
    """``names``, refused when one comes twice (its runs and rows would be repeated)."""
    from afsmc.core.exceptions import InvalidParameterError

    if len(set(names)) != len(names):
        raise InvalidParameterError(field, ",".join(names), "a list without repeats")
    return names


def _robot_spec(text: str) -> str:
    """A registry name as the registry spells it (``UR3`` is ``ur3``), or a URDF file as given."""
    return text if text.lower().endswith(".urdf") or "/" in text else describe_robot(text).name


@contextmanager
def _option(flag: str) -> Iterator[None]:
    """Name a check's field by the option it came from (``duration`` is ``--duration``)."""
    from afsmc.core.exceptions import InvalidParameterError

    try:
        yield
    except InvalidParameterError as exc:
        raise InvalidParameterError(flag, exc.value, exc.expected) from None


def _cmd_matrix(args: argparse.Namespace) -> int:
    import sys

    from afsmc.core.exceptions import InvalidParameterError
    from afsmc.core.files import check_output_path, write_text
    from afsmc.core.validation import step_count
    from afsmc.experiments import robot_matrix
    from afsmc.experiments.runner import CONTROLLERS
    from afsmc.model.registry import load_robot

    controllers = _names("--controllers", args.controllers, CONTROLLERS) or robot_matrix.CONTROLLERS
    with _option("--duration"):
        step_count(args.duration, robot_matrix.DT)  # as run: at least 10 steps, at most MAX_STEPS
    if not args.duration > robot_matrix.SETTLE:
        raise InvalidParameterError(
            "--duration",
            args.duration,
            f"more than {robot_matrix.SETTLE:g} s (the error is measured after it)",
        )
    markdown = None if args.markdown is None else check_output_path(args.markdown, "--markdown")
    robots = robot_names()
    if args.robots is not None:  # names or URDF files, each loaded now: a bad one is refused before any run
        names = [n.strip() for n in args.robots.split(",")]
        if not all(names):  # "planar_3dof," or ",,": an empty entry, not a robot named ''
            raise InvalidParameterError("--robots", args.robots, "robot names or URDF files, comma-separated")
        robots = _once("--robots", [_robot_spec(n) for n in names])
        for robot in robots:
            load_robot(robot)
    duration = float(args.duration)

    from afsmc.cli.uncertainty_options import uncertainty_from_options
    from afsmc.model.uncertainty_set import UncertaintySet

    uncertainty = uncertainty_from_options(args.uncertainty, UncertaintySet())

    def progress(row: robot_matrix.MatrixRow) -> None:
        if not args.quiet:
            print(f"  {row.robot}: {row.controller} {row.status}", file=sys.stderr, flush=True)
        if row.failure:
            print(
                f"afsmc: warning: {row.robot}: certificate of {row.controller} fails: {row.failure}",
                file=sys.stderr,
            )

    rows = robot_matrix.robot_matrix(robots, controllers, duration, progress, uncertainty)
    table = robot_matrix.matrix_text(rows)
    print(table)
    if markdown is not None:
        write_text(markdown, table + "\n")
        print(f"wrote {markdown}")
    return 0 if all(r.tracks for r in rows if r.controller == "afsmc") else 1


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``robots`` and ``matrix`` to the ``afsmc`` parser."""
    robots = sub.add_parser(
        "robots", help="list the robots that --robot accepts by name, or one robot's joints and limits"
    )
    robots.add_argument(
        "robot", nargs="?", help="a name or URDF file: its controlled joints, in the order of every array"
    )
    from afsmc.cli.robot_options import add_loading_arguments

    add_loading_arguments(robots)
    robots.set_defaults(handler=_cmd_robots)
    matrix = sub.add_parser(
        "matrix", help="run each controller on every robot with the defaults; exit 1 if AFSMC fails one"
    )
    matrix.add_argument(
        "--robots", help="comma-separated robot names or URDF files (default: all of `afsmc robots`)"
    )
    matrix.add_argument(
        "--controllers",
        help="comma-separated controllers, any of afsmc's (default ctc,smc,fsmc,afsmc; one without a "
        "certificate, smc-dob, gets no bound)",
    )
    matrix.add_argument(
        "--duration",
        type=float,
        default=1.5,
        help="simulated time of each run [s], over 0.5 (default 1.5)",
    )
    matrix.add_argument("--markdown", metavar="FILE", help="also write the table and its findings here")
    from afsmc.cli.uncertainty_options import add_uncertainty_option

    add_uncertainty_option(matrix)
    matrix.add_argument("--quiet", action="store_true", help="no progress lines")
    matrix.set_defaults(handler=_cmd_matrix)
