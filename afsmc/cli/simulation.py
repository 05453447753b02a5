"""Subcommands ``run``, ``compare`` and ``reproduce``: simulate, compare controllers, reproduce the paper."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from afsmc.cli.plant_options import add_plant_options, digital_loop
from afsmc.cli.robot_options import add_robot_arguments, robot_from_arguments
from afsmc.cli.viewer import add_viewer_options, show_live, start_live
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import positive_float
from afsmc.experiments.scenarios import CONTROLLERS, SCENARIOS, Scenario, get_scenario, run_scenario
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult


def _progress(name: str, result: SimulationResult) -> None:
    status = "" if result.success else f" ({result.status}: {result.message})"
    print(f"  {result.info.get('scenario')}: {name} done{status}", file=sys.stderr, flush=True)


def _gains(field: str, text: str) -> float | tuple[float, ...]:
    """A gain given as one number or a comma-separated list (one per controlled joint)."""
    try:
        values = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise InvalidParameterError(field, text, "a number or comma-separated numbers") from None
    return values[0] if len(values) == 1 else values


def _setup(args: argparse.Namespace) -> tuple[RobotModel, Scenario]:
    """The nominal robot and the scenario with the command line's changes."""
    robot = robot_from_arguments(args)
    scenario = get_scenario(args.scenario)
    if args.duration is not None:
        positive_float("duration", args.duration)
    changes: dict[str, object] = {}
    for field in ("kp", "ki", "kd", "k_r", "k_f"):
        text = getattr(args, field)
        if text is not None:
            changes[field] = _gains(field, text)
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.payload or args.mass_scale != 1.0:
        changes["mismatch"] = ModelMismatch(args.mass_scale, args.payload, args.payload_frame)
    if args.torque_limits:
        changes["torque_limits"] = True
    return robot, scenario.with_changes(**changes)


def _plant_model(robot: RobotModel, scenario: Scenario, out: Path) -> RobotModel | None:
    """Write the perturbed plant as ``out/plant.urdf`` and load it; ``None`` if nominal."""
    if scenario.mismatch.is_nominal or robot.urdf is None:
        return None
    from afsmc.model.perturbed_urdf import perturbed_model_file

    plant = perturbed_model_file(robot, scenario.mismatch, out / "plant.urdf")
    print(f"plant: {out / 'plant.urdf'} ({scenario.mismatch.describe()})", file=sys.stderr)
    return plant


def _cmd_run(args: argparse.Namespace) -> int:
    from afsmc.analysis.metrics import compute_metrics

    robot, scenario = _setup(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plant_model = _plant_model(robot, scenario, out)
    replay: dict[str, object] = {}
    if args.from_sweep is not None or args.row is not None or args.preset is not None:
        from afsmc.experiments.campaign.replay import resolve_run  # a campaign's run, or a tuned preset

        robot, scenario, plant_model, replay = resolve_run(args, robot, plant_model)
    live = start_live(robot, args.meshcat) if args.meshcat else None
    start = time.perf_counter()
    result = run_scenario(
        scenario,
        args.controller,
        robot,
        dt=args.dt,
        control_dt=args.control_dt,
        integrator=args.integrator,
        plant_model=plant_model,
        plant_backend=args.plant,
        digital_loop=digital_loop(args),
        **replay,  # type: ignore[arg-type]
    )
    elapsed = time.perf_counter() - start
    stem = f"{args.scenario}_{args.controller}"
    result.save(out / f"{stem}.npz")
    metrics = compute_metrics(result)
    (out / f"{stem}.json").write_text(
        json.dumps({**result.info, "status": result.status, **metrics.to_dict()}, indent=2)
    )
    from afsmc.analysis.plotting import plot_overview

    fig = plot_overview(result)
    fig.savefig(out / f"{stem}.png", dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)  # main() may run in a long-lived process (tests, notebooks)
    summary = f"{result.duration:g} s simulated in {elapsed:.2f} s"
    print(f"{args.controller} on {args.scenario}: {result.status}, {summary}")
    print("IAE  [rad·s] " + " ".join(f"{x:.4g}" for x in metrics.iae))
    print("ITAE [rad·s²] " + " ".join(f"{x:.4g}" for x in metrics.itae))
    print(f"wrote {out / stem}.npz, .json, .png")
    if live is not None:
        show_live(live, result, args.speed)
    return 0 if result.success else 1


def _cmd_compare(args: argparse.Namespace) -> int:
    from afsmc.experiments.comparison import compare, format_orderings, format_table

    robot, scenario = _setup(args)
    if args.json and not Path(args.json).resolve().parent.is_dir():
        raise InvalidParameterError("--json", args.json, "a file in an existing folder")
    plant_model = _plant_model(robot, scenario, Path(args.json).parent if args.json else Path("."))
    comparison = compare(
        scenario,
        robot=robot,
        dt=args.dt,
        control_dt=args.control_dt,
        progress=_progress,
        plant_model=plant_model,
        plant_backend=args.plant,
        digital_loop=digital_loop(args),
    )
    print(format_table(comparison))
    print(format_orderings(comparison))
    if args.json:
        Path(args.json).write_text(json.dumps(comparison.to_json(), indent=2))
        print(f"wrote {args.json}")
    return 0 if all(r.success for r in comparison.results.values()) else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from afsmc.experiments.reproduction import write_report

    path = write_report(Path(args.out), dt=args.dt, control_dt=args.control_dt, progress=_progress)
    print(f"wrote {path}")
    return 0


def _add_timing(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dt", type=float, default=1e-4, help="physics step [s] (default 1e-4)")
    p.add_argument("--control-dt", type=float, default=None, help="control period [s] (default: dt)")


def _add_robot(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scenario", choices=list(SCENARIOS), default="tracking")
    add_robot_arguments(p)
    p.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's)")
    p.add_argument("--payload", type=float, default=0.0, help="plant payload at the end effector [kg]")
    p.add_argument("--payload-frame", help="link carrying the payload (default: the end effector)")
    p.add_argument("--mass-scale", type=float, default=1.0, help="plant link masses x this factor")
    p.add_argument("--torque-limits", action="store_true", help="saturate torques at the effort limits")
    for field in ("kp", "ki", "kd", "k_r", "k_f"):
        p.add_argument(
            f"--{field.replace('_', '-')}", dest=field, help=f"{field}: a number or one per joint (a,b,...)"
        )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``run``, ``compare`` and ``reproduce`` to the ``afsmc`` parser."""

    run = sub.add_parser("run", help="simulate one controller on one scenario")
    run.add_argument("--controller", choices=list(CONTROLLERS), default="afsmc")
    _add_robot(run)
    run.add_argument("--integrator", choices=["euler", "rk4", "native"], default="euler")
    run.add_argument("--out", default="afsmc-out", help="output folder (default afsmc-out)")
    run.add_argument("--from-sweep", metavar="FILE", help="replay a run of a sweep's results (with --row)")
    run.add_argument("--row", type=int, metavar="N", help="the run to replay (the summary's `worst run`)")
    run.add_argument("--preset", metavar="FILE", help="scenario fields of a preset (`afsmc tune` output)")
    add_viewer_options(run)
    _add_timing(run)
    add_plant_options(run)
    run.set_defaults(handler=_cmd_run)

    cmp_ = sub.add_parser("compare", help="SMC, FSMC and AFSMC on the same plant, beside the paper")
    _add_robot(cmp_)
    cmp_.add_argument("--json", help="write the metrics as JSON (and a perturbed plant.urdf) here")
    _add_timing(cmp_)
    add_plant_options(cmp_)
    cmp_.set_defaults(handler=_cmd_compare)

    rep = sub.add_parser("reproduce", help="both scenarios; writes report.md and figures")
    rep.add_argument("--out", default="afsmc-report", help="output folder (default afsmc-report)")
    _add_timing(rep)
    rep.set_defaults(handler=_cmd_reproduce)
