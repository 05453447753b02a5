"""Subcommands ``run``, ``compare`` and ``reproduce``: simulate, compare controllers, reproduce the paper.

Each command checks every input and every output path first, then writes through the one
output writer (:mod:`afsmc.core.files`): a mistake leaves the files already on disk as
they were, and a failed command removes the folders it created.
"""

from __future__ import annotations

import argparse
import sys
import time
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path
from typing import TextIO

import numpy as np

from afsmc.cli.plant_options import add_loop_options, digital_loop
from afsmc.cli.progress import RunProgress
from afsmc.cli.run_options import add_controller_option, add_run_options, request_from_arguments
from afsmc.cli.viewer import add_viewer_options, show_live, start_live
from afsmc.core.files import check_folder, check_output_path, output_folder, write_figure, write_json
from afsmc.design.certificate import Certificate
from afsmc.design.sizing import Design
from afsmc.experiments.run_certificate import certificate_record
from afsmc.experiments.run_request import RunRequest
from afsmc.model.robot import RobotModel


def _stream(args: argparse.Namespace) -> TextIO | None:
    return None if args.quiet else sys.stderr


def _writes_plant(request: RunRequest) -> bool:
    """True when the run's perturbed plant is written as ``plant.urdf`` (a URDF robot with a mismatch)."""
    return not request.scenario.mismatch.is_nominal and request.robot.urdf is not None


def _plant_model(request: RunRequest, path: Path) -> RobotModel:
    """Write the perturbed plant to ``path`` and load it."""
    from afsmc.model.perturbed_urdf import perturbed_model_file

    plant = perturbed_model_file(request.robot, request.scenario.mismatch, path)
    print(f"plant: {path} ({request.scenario.mismatch.describe()})", file=sys.stderr)
    return plant


def _cmd_run(args: argparse.Namespace) -> int:
    from afsmc.analysis.metrics import compute_metrics
    from afsmc.analysis.plotting import plot_overview

    request = request_from_arguments(args)
    out = check_folder(args.out, "--out")
    stem = f"{request.label}_{request.controller}"
    paths = {kind: check_output_path(out / f"{stem}.{kind}", "--out") for kind in ("npz", "json", "png")}
    replayed = args.from_sweep is not None  # campaigns perturb the robot in memory, as they ran
    plant_file = (
        None if replayed or not _writes_plant(request) else check_output_path(out / "plant.urdf", "--out")
    )
    with output_folder(out, "--out"):
        plant_model = None if plant_file is None else _plant_model(request, plant_file)
        checked = _certificate(request, request.controller)
        live = start_live(request.robot, args.meshcat) if args.meshcat else None
        progress = RunProgress("run", 1, _stream(args), every_run=False)
        start = time.perf_counter()
        with progress.running(), np.errstate(all="ignore"):  # divergence is the result's status
            result = request.run(plant_model)
        elapsed = time.perf_counter() - start
        progress.finished(request.controller, result)
        result.save(paths["npz"])
        with np.errstate(all="ignore"):  # a diverged run: its non-finite metrics are written as null
            metrics = compute_metrics(result)
        record = {} if checked is None else {"certificate": certificate_record(checked[0])}
        write_json(
            paths["json"],
            {
                **result.info,
                **record,
                "status": result.status,
                "message": result.message,
                **metrics.to_dict(),
            },
        )
        # closed once written: main() may run in a long-lived process (tests, notebooks)
        write_figure(paths["png"], plot_overview(result), close=True)
    summary = f"{result.duration:g} s simulated in {elapsed:.2f} s"
    status = result.status if result.success else f"{result.status} ({result.message})"
    print(f"{request.controller} on {request.label}: {status}, {summary}")
    print("IAE  [rad·s] " + _per_joint(metrics.iae))
    print("ITAE [rad·s²] " + _per_joint(metrics.itae))
    print(_actuator_line(result.info))
    _warn(result.info)
    _warn_certificate(request, checked)
    print(f"wrote {out / stem}.npz, .json, .png")
    if live is not None:
        show_live(live, result, args.speed)
    return 0 if result.success else 1


def _per_joint(values: np.ndarray, shown: int = 8) -> str:
    """Per-joint values on one line; for many joints the first ``shown`` (all are in the .json)."""
    from afsmc.experiments.comparison import number_text

    text = " ".join(number_text(float(x)) for x in values[:shown])
    return text if values.size <= shown else f"{text} ... ({values.size} joints, all in the .json)"


def _actuator_line(info: dict[str, object]) -> str:
    """How much of each actuator the run used, and how long it was saturated."""
    ratio = np.asarray(info.get("peak_torque_ratio", []), dtype=float)
    if not np.any(np.isfinite(ratio)):
        return "peak |τ|/effort: the URDF gives no effort limits"
    share = float(np.max(np.asarray(info.get("saturation_share", [0.0]), dtype=float)))
    line = "peak |τ|/effort " + _per_joint(ratio)
    return line + (f"; saturated {100 * share:.3g} % of the time (worst joint)" if share > 0 else "")


def _warn(info: dict[str, object]) -> None:
    """The design's warnings (assumed limits, ...) on standard error."""
    warnings = info.get("warnings", [])
    for warning in warnings if isinstance(warnings, list) else []:
        print(f"afsmc: warning: {warning}", file=sys.stderr)


def _certificate(request: RunRequest, controller: str) -> tuple[Certificate, Design] | None:
    """The certificate of the request's design for ``controller`` (``None`` if it bounds none)."""
    from afsmc.experiments.run_certificate import run_certificate

    return run_certificate(
        request.scenario, controller, request.robot, request.control_dt or request.dt, request.digital_loop
    )


def _warn_certificate(request: RunRequest, checked: tuple[Certificate, Design] | None) -> None:
    """One line when the certificate fails, one when the run's plant is outside its set."""
    from afsmc.experiments.run_certificate import certificate_warnings

    if checked is not None:
        for line in certificate_warnings(*checked, request.scenario):
            print(f"afsmc: warning: {line}", file=sys.stderr)


def _cmd_compare(args: argparse.Namespace) -> int:
    from afsmc.experiments.comparison import compare, format_orderings, format_table
    from afsmc.experiments.runner import COMPARED

    request = request_from_arguments(args)
    json_path = None if args.json is None else check_output_path(args.json, "--json")
    # The perturbed plant is written beside --json; without --json nothing is written and
    # the plant is perturbed in memory (the same model: see afsmc.model.perturbed_urdf).
    plant_file = None
    if json_path is not None and _writes_plant(request):
        plant_file = check_output_path(json_path.parent / "plant.urdf", "--json")
    folder: AbstractContextManager[object] = (
        nullcontext() if json_path is None else output_folder(json_path.parent, "--json")
    )
    with folder:
        plant_model = None if plant_file is None else _plant_model(request, plant_file)
        checked = {name: _certificate(request, name) for name in COMPARED}
        progress = RunProgress("compare", len(COMPARED), _stream(args))
        with progress.running(), np.errstate(all="ignore"):
            comparison = compare(
                request.scenario,
                robot=request.robot,
                dt=request.dt,
                control_dt=request.control_dt,
                progress=progress.finished,
                plant_model=plant_model,
                plant_backend=request.plant_backend,
                digital_loop=request.digital_loop,
            )
        if json_path is not None:
            certificates = {k: certificate_record(v[0]) for k, v in checked.items() if v is not None}
            write_json(json_path, {**comparison.to_json(), "certificates": certificates})
    print(format_table(comparison))
    print(format_orderings(comparison))
    _warn(next(iter(comparison.results.values())).info)
    for name in COMPARED:
        _warn_certificate(request, checked[name])
    if json_path is not None:
        print(f"wrote {json_path}")
    return 0 if all(r.success for r in comparison.results.values()) else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from afsmc.experiments.reproduction import check_report_inputs, write_report

    check_report_inputs(args.dt, args.control_dt)
    loop = digital_loop(args)
    out = check_folder(args.out, "--out")
    progress = RunProgress("reproduce", None, _stream(args), scenario=False)
    with output_folder(out, "--out"), progress.running(), np.errstate(all="ignore"):
        path = write_report(
            out, dt=args.dt, control_dt=args.control_dt, progress=progress.finished, loop=loop
        )
    print(f"wrote {path}")
    return 0


def _quiet_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``run``, ``compare`` and ``reproduce`` to the ``afsmc`` parser."""

    run = sub.add_parser("run", help="simulate one controller on one scenario")
    add_controller_option(run)
    add_run_options(run, replay=True)
    run.add_argument("--integrator", choices=["euler", "rk4", "native"], help="integrator (default euler)")
    run.add_argument("--out", default="afsmc-out", help="output folder (default afsmc-out)")
    _quiet_option(run)
    add_viewer_options(run)
    run.set_defaults(handler=_cmd_run)

    cmp_ = sub.add_parser("compare", help="SMC, FSMC and AFSMC on the same plant, beside the paper")
    add_run_options(cmp_, replay=False)
    cmp_.set_defaults(controller=None, integrator=None)
    cmp_.add_argument("--json", help="write the metrics as JSON (and a perturbed plant.urdf) here")
    _quiet_option(cmp_)
    cmp_.set_defaults(handler=_cmd_compare)

    rep = sub.add_parser("reproduce", help="both scenarios; writes report.md and figures")
    rep.add_argument("--out", default="afsmc-report", help="output folder (default afsmc-report)")
    rep.add_argument("--dt", type=float, default=1e-4, help="physics step [s] (default 1e-4)")
    rep.add_argument("--control-dt", type=float, default=None, help="control period [s] (default: dt)")
    add_loop_options(rep, "realistic section's loop (default: the three of docs/results.md, at 1 kHz)")
    _quiet_option(rep)
    rep.set_defaults(handler=_cmd_reproduce)
