"""The options that describe a run (``run``, ``compare``), merged into one request by one rule.

Every option defaults to ``None`` ("not given"), so that a flag the user typed can be told
from a default. The rule:

- plain flags change the named paper scenario (``--scenario``, default ``tracking``);
- with ``--preset FILE`` the preset's scenario is the base and every flag given on the
  command line wins over the preset's value (``--scenario`` is refused: the preset names
  its own base);
- with ``--from-sweep FILE --row N`` the row is replayed exactly: a flag that would change
  what is simulated is refused, naming the flag.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import Any

from afsmc.cli.option_table import check_needs, check_scenario, field_namer, flag, flag_names, typed_flag
from afsmc.cli.plant_options import LOOP_OPTIONS, add_plant_options, check_loop_robot, digital_loop
from afsmc.cli.robot_options import add_robot_arguments, robot_from_arguments
from afsmc.cli.uncertainty_options import add_uncertainty_option, uncertainty_entries
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import number
from afsmc.design.paper import SCENARIOS, get_scenario
from afsmc.design.scenario import DESIGN_MODES, GAIN_FIELDS, SUPERVISOR_SCALES, SUPERVISORS, Scenario
from afsmc.experiments.run_request import RunRequest
from afsmc.experiments.runner import COMPARED, CONTROLLERS
from afsmc.model.grasp import Grasp
from afsmc.model.mismatch import ModelMismatch

#: Options that change the scenario, by their argparse destination.
SCENARIO_OPTIONS: tuple[str, ...] = (
    *("scenario", "duration", "design", "bandwidth", "supervisor_scale", "supervisor"),
    *("payload", "payload_frame", "mass_scale", "grasp", "torque_limits", "uncertainty"),
    *GAIN_FIELDS,
    "kf_range",
)
#: Options a replayed sweep row fixes (a row is replayed exactly).
REPLAYED_OPTIONS: tuple[str, ...] = (
    *SCENARIO_OPTIONS,
    *("controller", "robot", "joints", "dt", "control_dt", "integrator", "plant", "preset"),
    *LOOP_OPTIONS,
)


#: ``--duration``'s help: what is simulated for that long, or (no run that long) what the design is for.
SIMULATED_DURATION = "simulated time [s] (default: the scenario's)"
DESIGNED_DURATION = "length of the run the design is for [s] (default: the scenario's)"


def add_scenario_options(p: argparse.ArgumentParser, duration_help: str = SIMULATED_DURATION) -> None:
    """``--scenario``, the robot, the duration, the design choices and any fixed gains."""
    p.add_argument("--scenario", choices=list(SCENARIOS), help="paper scenario (default tracking)")
    add_robot_arguments(p)
    p.set_defaults(robot=None)  # "not given": the bundled arm, or what a replayed row names
    p.add_argument("--duration", type=float, help=duration_help)
    p.add_argument(
        "--design",
        choices=list(DESIGN_MODES),
        help="gains from the paper or derived from the robot (default auto: the paper's on the paper's arm)",
    )
    p.add_argument("--bandwidth", type=float, help="surface bandwidth λ to design for [rad/s] (default 20)")
    p.add_argument(
        "--supervisor-scale",
        choices=list(SUPERVISOR_SCALES),
        help="supervisor input scales: from the error bound, or the paper's ±0.01 (default derived)",
    )
    p.add_argument(
        "--supervisor",
        choices=list(SUPERVISORS),
        help="AFSMC's supervisor: the gain from e and the reaching torque's chattering, or the paper's "
        "Table 2 from e and ė (default frontier)",
    )
    for name in GAIN_FIELDS:
        what = f"{name}: a number or one per joint (a,b,...)"
        p.add_argument(flag(name), dest=name, help=f"{what} (default: the design's)")
    p.add_argument(
        "--kf-range",
        metavar="LOW,HIGH",
        help="AFSMC's supervisor output range [N·m], for every joint (default: the design's)",
    )
    add_uncertainty_option(p)


def add_timing_options(p: argparse.ArgumentParser) -> None:
    """``--dt`` and ``--control-dt``."""
    p.add_argument("--dt", type=float, help="physics step [s] (default 1e-4)")
    p.add_argument("--control-dt", type=float, help="control period [s] (default: dt)")


def add_run_options(p: argparse.ArgumentParser, *, replay: bool, designs: bool = False) -> None:
    """Add the scenario, robot, plant, timing and loop options (and ``--preset``/``--from-sweep``);
    ``designs``: the command designs for the run's length rather than simulating it."""
    add_scenario_options(p, DESIGNED_DURATION if designs else SIMULATED_DURATION)
    p.add_argument("--payload", type=float, help="plant payload at the end effector [kg] (default 0)")
    p.add_argument("--payload-frame", help="link carrying the payload (default: the end effector)")
    p.add_argument("--mass-scale", type=float, help="plant link masses x this factor (default 1)")
    p.add_argument(
        "--grasp",
        type=float,
        metavar="SHARE",
        help="the plant picks up a payload of SHARE x the arm's mass at 3 s and puts it down at 9 s "
        "(default: the scenario's, 0.15 for pick-place-grasp; 0: none)",
    )
    p.add_argument(
        "--torque-limits",
        action=argparse.BooleanOptionalAction,
        help="saturate torques at the URDF's effort limits (default: where the URDF gives them)",
    )
    add_timing_options(p)
    add_plant_options(p)
    if replay:
        p.add_argument("--from-sweep", metavar="FILE", help="replay a run of a sweep's results (with --row)")
        p.add_argument("--row", type=int, metavar="N", help="the run to replay (the summary's `worst run`)")
        p.add_argument("--preset", metavar="FILE", help="scenario fields of a preset (`afsmc tune` output)")


def _gains(field: str, text: str) -> float | tuple[float, ...]:
    """A gain given as one number or a comma-separated list (one per controlled joint)."""
    try:
        values = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise InvalidParameterError(flag(field), text, "a number or comma-separated numbers") from None
    return values[0] if len(values) == 1 else values


def _range(field: str, text: str) -> tuple[float, float]:
    """A range given as two comma-separated numbers ``LOW,HIGH``."""
    try:
        low, high = (float(x) for x in text.split(","))
    except ValueError:
        raise InvalidParameterError(flag(field), text, "two numbers LOW,HIGH") from None
    return low, high


def scenario_entries(args: argparse.Namespace) -> dict[str, Any]:
    """The scenario options that were given, parsed, by the names of a ``[scenario]`` table's entries
    (``targets`` and ``uncertainty`` as tables): what ``falsify`` hands its workers and what the
    other commands apply to their scenario, one reading for both."""
    entries: dict[str, Any] = {}
    for name in (*GAIN_FIELDS, "kf_range"):
        if getattr(args, name, None) is not None:
            entries[name] = (_range if name == "kf_range" else _gains)(name, getattr(args, name))
    for name in ("duration", "design", "supervisor_scale", "supervisor", "torque_limits"):
        if getattr(args, name, None) is not None:
            entries[name] = getattr(args, name)
    if getattr(args, "bandwidth", None) is not None:
        entries["targets"] = {"bandwidth": args.bandwidth}
    uncertainty = uncertainty_entries(getattr(args, "uncertainty", None))
    if uncertainty:
        entries["uncertainty"] = uncertainty
    return entries


def scenario_from_arguments(args: argparse.Namespace, base: Scenario | None = None) -> Scenario:
    """``base`` (or the ``--scenario`` paper scenario) with the scenario flags that were given; a
    refused value names its flag (``--kf-range``, not ``kf_range``)."""
    with flag_names(typed_flag(args)):
        return _scenario(args, base)


def _scenario(args: argparse.Namespace, base: Scenario | None) -> Scenario:
    scenario = base or get_scenario(args.scenario or "tracking")
    entries = scenario_entries(args)
    changes = {k: v for k, v in entries.items() if k not in ("targets", "uncertainty")}
    if "targets" in entries:  # typed, so a refusal names the flag (scenario_from_arguments)
        changes["targets"] = replace(scenario.targets, **entries["targets"])
    if "uncertainty" in entries:
        changes["uncertainty"] = scenario.uncertainty.with_changes(**entries["uncertainty"])
    mismatch = scenario.mismatch
    if not hasattr(args, "payload"):  # design: no plant options
        return scenario.with_changes(**changes)
    if args.payload_frame is not None:
        check_needs(
            args.command, {"payload_frame": args.payload_frame}, {"payload": args.payload or mismatch.payload}
        )
    if args.grasp is not None:
        share = number("--grasp", args.grasp, minimum=0.0)
        changes["grasp"] = (
            None if share == 0.0 else replace(scenario.grasp or Grasp(), share=share, mass=None)
        )
    if any(getattr(args, f) is not None for f in ("payload", "payload_frame", "mass_scale")):
        changes["mismatch"] = ModelMismatch(
            mismatch.mass_scale if args.mass_scale is None else args.mass_scale,
            mismatch.payload if args.payload is None else args.payload,
            mismatch.payload_frame if args.payload_frame is None else args.payload_frame,
        )
    return scenario.with_changes(**changes)


def request_from_arguments(args: argparse.Namespace) -> RunRequest:
    """The run the options describe, by the rule of this module's docstring.

    Raises:
        InvalidParameterError: Inconsistent replay options, a flag that conflicts with
            ``--from-sweep`` or ``--preset``, or any invalid value.
    """
    from_sweep, row, preset = (getattr(args, k, None) for k in ("from_sweep", "row", "preset"))
    if row is not None and from_sweep is None:
        raise InvalidParameterError(
            "--row", row, "given with --from-sweep FILE (the campaign's results file it is a row of)"
        )
    if from_sweep is not None:
        if row is None:
            raise InvalidParameterError(
                "--from-sweep", from_sweep, "given with --row N (the run to replay, as in the summary)"
            )
        given = [k for k in REPLAYED_OPTIONS if getattr(args, k, None) not in (None, [])]
        if given:
            raise InvalidParameterError(
                flag(given[0]),
                getattr(args, given[0]),
                "left out with --from-sweep (a row is replayed exactly)",
            )
        from afsmc.experiments.campaign.replay import sweep_run

        return sweep_run(from_sweep, row)
    robot = robot_from_arguments(args)
    base, label, controller, loop = None, None, "afsmc", None
    if preset is not None:
        if args.scenario is not None:
            raise InvalidParameterError(
                "--scenario", args.scenario, "left out with --preset (the preset names its base)"
            )
        from pathlib import Path

        from afsmc.experiments.campaign.preset_files import read_preset

        if not Path(preset).is_file():
            raise InvalidParameterError(
                "--preset", preset, "an existing preset file (`afsmc tune` writes them)"
            )
        loaded = read_preset(preset)
        base, label, controller, loop = loaded.scenario, Path(preset).stem, loaded.controller, loaded.loop
    with flag_names(typed_flag(args)):  # --kf-range, not kf_range
        scenario = scenario_from_arguments(args, base)
        controller = args.controller or controller
        controllers = COMPARED if args.command == "compare" else (controller,)
        check_scenario(scenario, controllers, robot, field_namer(args, preset))
        loop = digital_loop(args, loop)
        check_loop_robot(args, loop, robot)
        return RunRequest(
            scenario,
            controller,
            robot,
            dt=1e-4 if args.dt is None else args.dt,
            control_dt=args.control_dt,
            integrator=args.integrator or "euler",
            plant_backend=args.plant or "pinocchio",
            digital_loop=loop,
            label=label or "",
        )


def add_controller_option(p: argparse.ArgumentParser) -> None:
    """``--controller NAME`` (default: afsmc, or the preset's)."""
    p.add_argument(
        "--controller", choices=list(CONTROLLERS), help="controller (default afsmc, or the preset's)"
    )
