"""Subcommand ``design``: the gains, scales and filters of a robot, and the certificate they rest on."""

from __future__ import annotations

import argparse
from pathlib import Path

from afsmc.cli.plant_options import add_loop_options, digital_loop
from afsmc.cli.robot_options import robot_from_arguments
from afsmc.cli.run_options import add_scenario_options, add_timing_options, scenario_from_arguments


def _cmd_design(args: argparse.Namespace) -> int:
    from afsmc.core.files import write_json
    from afsmc.design.certificate import certify
    from afsmc.design.sizing import design

    robot = robot_from_arguments(args)
    scenario = scenario_from_arguments(args)
    control_dt = args.control_dt or args.dt or 1e-4
    certificate = certify(design(robot, scenario, control_dt, digital_loop(args)))
    if args.json:
        write_json(Path(args.json), certificate.to_json())
    print(certificate.format())
    if args.json:
        print(f"wrote {args.json}")
    return 0 if certificate.ok else 1


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``design`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "design",
        help="derive every gain from the robot and print the certificate (exit 1 if a condition fails)",
    )
    add_scenario_options(p)
    add_timing_options(p)
    add_loop_options(p)
    p.add_argument("--json", help="write the certificate as JSON here")
    p.set_defaults(handler=_cmd_design)
