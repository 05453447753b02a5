"""Subcommands ``run``, ``compare`` and ``reproduce``: simulate, compare controllers, reproduce the paper."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from afsmc.result import SimulationResult
from afsmc.robot import RobotModel
from afsmc.scenarios import CONTROLLERS, SCENARIOS, get_scenario, run_scenario


def _progress(name: str, result: SimulationResult) -> None:
    status = "" if result.success else f" ({result.status}: {result.message})"
    print(f"  {result.info.get('scenario')}: {name} done{status}", file=sys.stderr, flush=True)


def _robot(path: str | None) -> RobotModel:
    """The bundled planar arm, or a user URDF with Pinocchio's default gravity (-z)."""
    return RobotModel.planar_arm() if path is None else RobotModel.from_urdf(path)


def _cmd_run(args: argparse.Namespace) -> int:
    from afsmc.metrics import compute_metrics

    robot = _robot(args.robot)
    start = time.perf_counter()
    result = run_scenario(
        args.scenario,
        args.controller,
        robot,
        dt=args.dt,
        control_dt=args.control_dt,
        duration=args.duration,
        integrator=args.integrator,
    )
    elapsed = time.perf_counter() - start
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{args.scenario}_{args.controller}"
    result.save(out / f"{stem}.npz")
    metrics = compute_metrics(result)
    (out / f"{stem}.json").write_text(
        json.dumps({**result.info, "status": result.status, **metrics.to_dict()}, indent=2)
    )
    from afsmc.plotting import plot_overview

    fig = plot_overview(result)
    fig.savefig(out / f"{stem}.png", dpi=110)
    summary = f"{result.duration:g} s simulated in {elapsed:.2f} s"
    print(f"{args.controller} on {args.scenario}: {result.status}, {summary}")
    print("IAE  [rad·s] " + " ".join(f"{x:.4g}" for x in metrics.iae))
    print("ITAE [rad·s²] " + " ".join(f"{x:.4g}" for x in metrics.itae))
    print(f"wrote {out / stem}.npz, .json, .png")
    return 0 if result.success else 1


def _cmd_compare(args: argparse.Namespace) -> int:
    from afsmc.report import compare, format_orderings, format_table

    scenario = get_scenario(args.scenario)
    if args.duration is not None:
        scenario = scenario.with_changes(duration=args.duration)
    comparison = compare(
        scenario, robot=_robot(args.robot), dt=args.dt, control_dt=args.control_dt, progress=_progress
    )
    print(format_table(comparison))
    print(format_orderings(comparison))
    if args.json:
        Path(args.json).write_text(json.dumps(comparison.to_json(), indent=2))
        print(f"wrote {args.json}")
    return 0 if all(r.success for r in comparison.results.values()) else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from afsmc.reproduce import write_report

    path = write_report(Path(args.out), dt=args.dt, control_dt=args.control_dt, progress=_progress)
    print(f"wrote {path}")
    return 0


def _add_timing(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dt", type=float, default=1e-4, help="physics step [s] (default 1e-4)")
    p.add_argument("--control-dt", type=float, default=None, help="control period [s] (default: dt)")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``run``, ``compare`` and ``reproduce`` to the ``afsmc`` parser."""

    run = sub.add_parser("run", help="simulate one controller on one scenario")
    run.add_argument("--scenario", choices=list(SCENARIOS), default="tracking")
    run.add_argument("--controller", choices=list(CONTROLLERS), default="afsmc")
    run.add_argument("--robot", help="URDF file (default: the bundled planar arm)")
    run.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's)")
    run.add_argument("--integrator", choices=["euler", "rk4"], default="euler")
    run.add_argument("--out", default="afsmc-out", help="output folder (default afsmc-out)")
    _add_timing(run)
    run.set_defaults(handler=_cmd_run)

    cmp_ = sub.add_parser("compare", help="SMC, FSMC and AFSMC on the same plant, beside the paper")
    cmp_.add_argument("--scenario", choices=list(SCENARIOS), default="tracking")
    cmp_.add_argument("--robot", help="URDF file (default: the bundled planar arm)")
    cmp_.add_argument("--duration", type=float, help="simulated time [s] (default: the scenario's)")
    cmp_.add_argument("--json", help="write the metrics as JSON to this file")
    _add_timing(cmp_)
    cmp_.set_defaults(handler=_cmd_compare)

    rep = sub.add_parser("reproduce", help="both scenarios; writes report.md and figures")
    rep.add_argument("--out", default="afsmc-report", help="output folder (default afsmc-report)")
    _add_timing(rep)
    rep.set_defaults(handler=_cmd_reproduce)
