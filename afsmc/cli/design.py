"""Subcommand ``design``: the gains, scales and filters of a robot, and the certificate they rest on."""

from __future__ import annotations

import argparse
import sys

from afsmc.cli.option_table import check_scenario, field_namer, flag_names, typed_flag
from afsmc.cli.plant_options import add_loop_options, check_loop_robot, digital_loop
from afsmc.cli.progress import stages
from afsmc.cli.robot_options import robot_from_arguments
from afsmc.cli.run_options import (
    DESIGNED_DURATION,
    add_scenario_options,
    add_timing_options,
    scenario_from_arguments,
)


def _cmd_design(args: argparse.Namespace) -> int:
    from afsmc.core.files import check_output_path, write_json
    from afsmc.core.validation import positive_float, step_count, steps_per_period
    from afsmc.design.certificate import certify
    from afsmc.design.sizing import design
    from afsmc.design.targets import tolerance as tolerance_within
    from afsmc.experiments.runner import CONTROLLERS

    json_path = None if args.json is None else check_output_path(args.json, "--json")
    scenario = scenario_from_arguments(args)
    dt = positive_float("--dt", 1e-4 if args.dt is None else args.dt)
    control_dt = dt if args.control_dt is None else positive_float("--control-dt", args.control_dt)
    tolerance = None if args.tolerance is None else tolerance_within("--tolerance", args.tolerance)
    with flag_names(typed_flag(args)):  # its runs: --duration, not duration
        step_count(scenario.duration, steps_per_period(control_dt, dt) * dt, name="control_dt")
    loop = digital_loop(args)
    with stages("design", None if args.quiet else sys.stderr) as stage:  # many joints take a while
        stage("loading the robot")
        robot = robot_from_arguments(args)
        check_scenario(scenario, CONTROLLERS, robot, field_namer(args, None))  # it designs every one
        check_loop_robot(args, loop, robot)
        with flag_names(typed_flag(args)):  # --kp 1,2 on three joints, before the design
            scenario.check_joints(robot.nv)
        plan = design(robot, scenario, control_dt, loop, progress=stage)
        stage("the certificate and the error bounds")
        certificate = certify(plan, args.controller, tolerance)
    if json_path is not None:
        write_json(json_path, certificate.to_json())
    print(certificate.format())
    if json_path is not None:
        print(f"wrote {json_path}")
    return 0 if certificate.ok else 1


def add_certificate_options(p: argparse.ArgumentParser) -> None:
    """``--controller`` (whose verdict ``ok`` is) and ``--tolerance``."""
    from afsmc.design.certificate import CERTIFIED
    from afsmc.design.error_bounds import BOUNDED

    p.add_argument(
        "--controller",
        choices=list(BOUNDED),
        default=CERTIFIED,
        help=f"the controller the verdict is for (default {CERTIFIED}; each of these gets its bound; "
        "smc-dob, which has none, is not one of them)",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        help="tracking the verdict promises [rad] (default: targets.tolerance, 0.01)",
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``design`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "design",
        help="derive every gain from the robot and certify it over the uncertainty set "
        "(exit 1 unless it will track within the tolerance)",
    )
    add_scenario_options(p, DESIGNED_DURATION)
    add_timing_options(p)
    add_loop_options(p)
    add_certificate_options(p)
    p.add_argument("--json", help="write the certificate as JSON here")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(handler=_cmd_design)
