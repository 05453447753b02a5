"""Subcommand ``validate-plant``: the MuJoCo plant against the Pinocchio plant, for any robot."""

from __future__ import annotations

import argparse

from afsmc.cli.option_table import flag_names, typed_flag
from afsmc.cli.robot_options import add_robot_arguments, robot_from_arguments
from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.paper import SCENARIOS
from afsmc.experiments.runner import CONTROLLERS

#: Acceptance thresholds: relative difference of B(q) and the bias forces [-], RMS Δq [rad].
DYNAMICS_TOLERANCE = 1e-8
TRAJECTORY_TOLERANCE = 1e-3
#: The closed loop's controller and scenario unless given.
DEFAULT_CONTROLLER, DEFAULT_SCENARIO = "afsmc", "tracking"


def _cmd_validate_plant(args: argparse.Namespace) -> int:
    from afsmc.experiments.plant_agreement import (
        check_agreement_inputs,
        compare_dynamics,
        compare_free_motion,
        compare_trajectories,
        format_validation,
    )

    closed_loop = {"--controller": args.controller, "--scenario": args.scenario, "--duration": args.duration}
    if args.skip_closed_loop:
        for option, value in {**closed_loop, "--native": args.native or None}.items():
            if value is not None:
                raise InvalidParameterError(
                    option, value, "left out with --skip-closed-loop (no closed loop runs)"
                )
    scenario, controller = args.scenario or DEFAULT_SCENARIO, args.controller or DEFAULT_CONTROLLER
    with flag_names(typed_flag(args)):  # --states, --dt; the scenario's duration unless --duration
        check_agreement_inputs(args.states, args.seed, args.dt, args.duration, scenario)
    robot = robot_from_arguments(args)
    dynamics = compare_dynamics(robot, states=args.states, seed=args.seed)
    runs = [compare_free_motion(robot, dt=args.dt, seed=args.seed)]
    if not args.skip_closed_loop:
        for integrator in ("euler", "native") if args.native else ("euler",):
            runs.append(
                compare_trajectories(
                    robot,
                    controller,
                    scenario,
                    dt=args.dt,
                    duration=args.duration,
                    integrator=integrator,
                )
            )
    print(format_validation(robot, dynamics, runs))
    # the plants agree when their runs do, however the closed loop ended (the same on both)
    agree = max(dynamics.mass_matrix, dynamics.bias) < DYNAMICS_TOLERANCE and all(
        r.rms < TRAJECTORY_TOLERANCE and r.status[0] == r.status[1] for r in runs
    )
    verdict = "agree" if agree else "DISAGREE"
    print(
        f"plants {verdict} (thresholds: relative difference < {DYNAMICS_TOLERANCE:g}, "
        f"RMS Δq < {TRAJECTORY_TOLERANCE:g} rad)"
    )
    return 0 if agree else 1


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``validate-plant`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "validate-plant", help="compare the MuJoCo plant with the Pinocchio plant (needs mujoco)"
    )
    add_robot_arguments(p)
    p.add_argument("--states", type=int, default=20, help="random states for B(q) and the bias (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random states (default 0)")
    p.add_argument(
        "--controller", choices=list(CONTROLLERS), help=f"the closed loop's (default {DEFAULT_CONTROLLER})"
    )
    p.add_argument(
        "--scenario", choices=list(SCENARIOS), help=f"the closed loop's (default {DEFAULT_SCENARIO})"
    )
    p.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's)")
    p.add_argument(
        "--dt", type=float, default=1e-4, help="physics step and control period [s] (default 1e-4)"
    )
    p.add_argument("--native", action="store_true", help="also run MuJoCo's own mj_step")
    p.add_argument("--skip-closed-loop", action="store_true", help="dynamics and free motion only")
    p.set_defaults(handler=_cmd_validate_plant)
