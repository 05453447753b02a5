"""Subcommand ``falsify``: search the uncertainty set for a run that breaks the certificate's bound."""

from __future__ import annotations

import argparse
import sys
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

from afsmc.cli.cluster_options import add_cluster_options, check_cluster_options
from afsmc.cli.design import add_certificate_options
from afsmc.cli.option_table import check_alone, flag_names
from afsmc.cli.plant_options import add_loop_options, digital_loop
from afsmc.cli.resuming import resumable
from afsmc.cli.run_options import (
    add_scenario_options,
    add_timing_options,
    scenario_entries,
    scenario_from_arguments,
)
from afsmc.core.exceptions import InvalidParameterError


def scenario_table(args: argparse.Namespace) -> dict[str, Any]:
    """The ``[scenario]`` table the scenario options describe (what the workers build it from), with
    the certificate's ``--tolerance`` among its targets."""
    table: dict[str, Any] = {"base": args.scenario or "tracking", **scenario_entries(args)}
    if args.tolerance is not None:
        table["targets"] = {**table.get("targets", {}), "tolerance": args.tolerance}
    return _as_data(table)


def _as_data(value: Any) -> Any:
    """``value`` with its tuples as lists, in its tables too: a table as a file holds it."""
    if isinstance(value, dict):
        return {k: _as_data(v) for k, v in value.items()}
    return list(value) if isinstance(value, tuple) else value


def _setup(args: argparse.Namespace) -> Any:
    from afsmc.core.validation import MAX_RUNS, integer, positive_float, steps_per_period
    from afsmc.design.certificate import certify
    from afsmc.experiments.campaign.scenario_table import scenario_from_table
    from afsmc.model.registry import BUNDLED
    from afsmc.verification.runs import FalsifySetup, nominal_design

    integer("--runs", args.runs, minimum=1, maximum=MAX_RUNS)  # as a campaign's trials
    integer("--search-seed", args.search_seed, minimum=0)
    scenario_from_arguments(args)  # a mistake is one line naming its flag, before anything runs
    table = scenario_table(args)
    scenario_from_table(table, "the options")  # and the workers' reading of it
    dt = positive_float("--dt", 1e-4 if args.dt is None else args.dt)
    control_dt = dt if args.control_dt is None else positive_float("--control-dt", args.control_dt)
    steps_per_period(control_dt, dt)
    loop = digital_loop(args)
    joints = None if args.joints is None else tuple(j.strip() for j in args.joints.split(","))
    robot = BUNDLED if args.robot is None else args.robot
    if robot.lower().endswith(".urdf"):
        robot = str(Path(robot).resolve())
    draft = FalsifySetup(
        table,
        robot,
        joints,
        dt,
        control_dt,
        "euler",
        {} if loop is None else asdict(loop),
        args.controller,
        (),
        0.0,
        args.search_seed,
    )
    certificate = certify(nominal_design(draft), args.controller, args.tolerance)
    bound = certificate.bounds[args.controller]
    if not bound.bounded:
        print(f"afsmc: {args.controller} has no error bound to falsify: {bound.reason}", file=sys.stderr)
        return None, certificate
    setup = replace(draft, bound=tuple(float(x) for x in bound.total), settle_time=bound.settle_time)
    return setup, certificate


def _folder(args: argparse.Namespace) -> Path:
    from afsmc.core.files import check_folder

    if args.out is not None:
        return check_folder(args.out, "--out")
    robot = Path(args.robot or "planar_3dof").stem
    return check_folder(f"falsify-{robot}-{args.controller}", "--out")


def _replay(folder: Path, run: int) -> int:
    from afsmc.analysis.metrics import compute_metrics
    from afsmc.analysis.plotting import plot_overview
    from afsmc.core.files import write_figure, write_json
    from afsmc.core.validation import integer
    from afsmc.verification.falsifier import replay
    from afsmc.verification.runs import late_error

    run = integer("--replay", run, minimum=0)
    if not folder.is_dir():
        raise InvalidParameterError("--out", str(folder), "the folder of an earlier search")
    result, trial, setup = replay(folder, run)
    out = folder / "replay"
    stem = f"run{run}_{setup.controller}"
    metrics = compute_metrics(result)
    error = late_error(result, setup.settle_time, len(setup.bound))
    result.save(out / f"{stem}.npz")
    write_json(out / f"{stem}.json", {**result.info, "status": result.status, **metrics.to_dict()})
    write_figure(out / f"{stem}.png", plot_overview(result), close=True)
    print(f"run {run} ({trial.phase}): {result.status}{': ' + result.message if result.message else ''}")
    print("max |e| after the settling time [rad]: " + " ".join(f"{x:.4g}" for x in error))
    print("bound [rad]:                           " + " ".join(f"{x:.4g}" for x in setup.bound))
    print(f"wrote {out / stem}.npz, .json, .png")
    return 0 if all(e <= b for e, b in zip(error, setup.bound, strict=True)) else 1


def _cmd_falsify(args: argparse.Namespace) -> int:
    from afsmc.core.files import output_folder, write_json
    from afsmc.experiments.campaign.settings import ExecutionSettings
    from afsmc.verification.falsifier import RESULTS, falsify, plan_search, started_budget
    from afsmc.verification.report import broken_runs, findings, findings_json, format_findings, statuses

    check_cluster_options(args, "--workers", "--batch-size", "--timeout")
    folder = _folder(args)
    if args.replay is not None:
        check_alone(args, "replay", ("out", "quiet"))
        return _replay(folder, args.replay)
    with flag_names(lambda field: "--runs" if field == "runs" else None):
        started = started_budget(folder, args.runs) if args.resume else None  # before the certificate
    setup, certificate = _setup(args)
    if setup is None:
        return 1
    verdict = "ok" if certificate.ok else "fails: " + certificate.failures()[0]
    print(f"certificate of {args.controller}: {verdict}")
    plan = plan_search(setup, args.runs, certificate.bounds[args.controller], started)
    execution = ExecutionSettings(args.scheduler, args.workers, args.batch_size, args.timeout or 10.0)
    with output_folder(folder, "--out"):
        with resumable(folder / RESULTS, args.resume, folder):
            outcome = falsify(
                plan,
                folder,
                resume=args.resume,
                execution=execution,
                progress=None if args.quiet else sys.stderr,
            )
        rows = findings(outcome.table, plan.joints, setup.bound)
        broken = broken_runs(outcome.table)
        write_json(
            folder / "falsify.json",
            findings_json(rows, len(outcome.table), broken) | {"certificate": certificate.to_json()},
        )
    print(f"falsify {args.controller} on {certificate.robot} ({certificate.scenario})")
    print(f"uncertainty set: {plan.stated.describe()}")
    print(f"{len(outcome.table)} runs in {outcome.path} ({outcome.ran} now, {outcome.elapsed:.0f} s)")
    ended = statuses(outcome.table)
    if ended:
        print("runs that did not end ok: " + ", ".join(f"{n} {k}" for k, n in ended.items()))
    worst = max(rows, key=lambda r: r.worst / r.bound if r.bound > 0 else 0.0)
    print(
        format_findings(
            rows, len(outcome.table), broken, f"afsmc falsify --out {folder} --replay {worst.run}"
        )
    )
    print(f"wrote {folder / 'falsify.json'}")
    return 1 if broken else 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``falsify`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "falsify",
        help="search the uncertainty set for a run that breaks the certificate's bound (exit 1 if one does)",
    )
    add_scenario_options(p)
    add_timing_options(p)
    add_loop_options(p)
    add_certificate_options(p)
    p.add_argument("--runs", type=int, default=200, help="runs to search (default 200)")
    p.add_argument("--search-seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument("--out", help="folder of the results (default falsify-ROBOT-CONTROLLER)")
    p.add_argument(
        "--resume", action="store_true", help="continue an interrupted search or extend it to a larger --runs"
    )
    p.add_argument("--replay", type=int, metavar="RUN", help="simulate run RUN of the folder's results again")
    add_cluster_options(
        p,
        *("--scheduler", "--workers", "--batch-size", "--timeout", "--quiet"),
        timeout_help="seconds to wait for the scheduler (default 10)",
    )
    p.set_defaults(handler=_cmd_falsify)
