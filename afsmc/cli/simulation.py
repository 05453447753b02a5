"""Subcommands ``run``, ``compare`` and ``reproduce``: simulate, compare controllers, reproduce the paper."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from afsmc.cli.run_options import add_controller_option, add_run_options, request_from_arguments
from afsmc.cli.viewer import add_viewer_options, show_live, start_live
from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.scenario import Scenario
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult


def _progress(name: str, result: SimulationResult) -> None:
    status = "" if result.success else f" ({result.status}: {result.message})"
    print(f"  {result.info.get('scenario')}: {name} done{status}", file=sys.stderr, flush=True)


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

    request = request_from_arguments(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    replayed = args.from_sweep is not None  # campaigns perturb the robot in memory, as they ran
    plant_model = None if replayed else _plant_model(request.robot, request.scenario, out)
    live = start_live(request.robot, args.meshcat) if args.meshcat else None
    start = time.perf_counter()
    result = request.run(plant_model)
    elapsed = time.perf_counter() - start
    stem = f"{request.label}_{request.controller}"
    result.save(out / f"{stem}.npz")
    metrics = compute_metrics(result)
    (out / f"{stem}.json").write_text(
        json.dumps({**result.info, "status": result.status, **metrics.to_dict()}, indent=2)
    )
    from afsmc.analysis.plotting import plot_overview, pyplot

    fig = plot_overview(result)
    fig.savefig(out / f"{stem}.png", dpi=110)
    pyplot().close(fig)  # main() may run in a long-lived process (tests, notebooks)
    summary = f"{result.duration:g} s simulated in {elapsed:.2f} s"
    print(f"{request.controller} on {request.label}: {result.status}, {summary}")
    print("IAE  [rad·s] " + " ".join(f"{x:.4g}" for x in metrics.iae))
    print("ITAE [rad·s²] " + " ".join(f"{x:.4g}" for x in metrics.itae))
    print(f"wrote {out / stem}.npz, .json, .png")
    if live is not None:
        show_live(live, result, args.speed)
    return 0 if result.success else 1


def _cmd_compare(args: argparse.Namespace) -> int:
    from afsmc.experiments.comparison import compare, format_orderings, format_table

    request = request_from_arguments(args)
    if args.json and not Path(args.json).resolve().parent.is_dir():
        raise InvalidParameterError("--json", args.json, "a file in an existing folder")
    plant_model = _plant_model(
        request.robot, request.scenario, Path(args.json).parent if args.json else Path(".")
    )
    comparison = compare(
        request.scenario,
        robot=request.robot,
        dt=request.dt,
        control_dt=request.control_dt,
        progress=_progress,
        plant_model=plant_model,
        plant_backend=request.plant_backend,
        digital_loop=request.digital_loop,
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


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``run``, ``compare`` and ``reproduce`` to the ``afsmc`` parser."""

    run = sub.add_parser("run", help="simulate one controller on one scenario")
    add_controller_option(run)
    add_run_options(run, replay=True)
    run.add_argument("--integrator", choices=["euler", "rk4", "native"], help="integrator (default euler)")
    run.add_argument("--out", default="afsmc-out", help="output folder (default afsmc-out)")
    add_viewer_options(run)
    run.set_defaults(handler=_cmd_run)

    cmp_ = sub.add_parser("compare", help="SMC, FSMC and AFSMC on the same plant, beside the paper")
    add_run_options(cmp_, replay=False)
    cmp_.set_defaults(controller=None, integrator=None)
    cmp_.add_argument("--json", help="write the metrics as JSON (and a perturbed plant.urdf) here")
    cmp_.set_defaults(handler=_cmd_compare)

    rep = sub.add_parser("reproduce", help="both scenarios; writes report.md and figures")
    rep.add_argument("--out", default="afsmc-report", help="output folder (default afsmc-report)")
    rep.add_argument("--dt", type=float, default=1e-4, help="physics step [s] (default 1e-4)")
    rep.add_argument("--control-dt", type=float, default=None, help="control period [s] (default: dt)")
    rep.set_defaults(handler=_cmd_reproduce)
