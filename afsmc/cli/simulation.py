"""Subcommands ``run``, ``compare`` and ``reproduce``: simulate, compare controllers, reproduce the paper.

Each command checks every input and every output path first, then writes through the one
output writer (:mod:`afsmc.core.files`): a mistake leaves the files already on disk as
they were, and a failed command removes the folders it created.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections.abc import Iterable
from concurrent.futures import Future, wait
from contextlib import ExitStack
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

import numpy as np

from afsmc.cli.option_table import check_needs, flag_names, given_options, typed_flag
from afsmc.cli.plant_options import add_loop_options, digital_loop
from afsmc.cli.progress import RunProgress, engine_text, stages, status_text
from afsmc.cli.run_options import add_controller_option, add_run_options, request_from_arguments
from afsmc.cli.viewer import add_viewer_options, check_speed_option, show_live, start_live
from afsmc.core.background import in_thread
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import (
    check_folder,
    check_output_path,
    output_folder,
    replaced_together,
    write_figure,
    write_json,
)
from afsmc.core.memory import collecting_new_only, small_pages
from afsmc.core.validation import positive_float
from afsmc.design.certificate import Certificate
from afsmc.design.sizing import Design
from afsmc.experiments.run_certificate import certificate_record
from afsmc.experiments.run_request import RunRequest
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

if TYPE_CHECKING:
    from afsmc.analysis.metrics import Metrics

#: A run's preparation (its compiled loop made ready) is named in its summary from this long on [s].
PREPARED_NOTED = 1.0


def preparation_note(seconds: float) -> str:
    """What a run's summary adds when making its engine ready took ``seconds`` [s]."""
    return f" ({seconds:.1f} s of it preparing the engine: a first run)"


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


def output_stem(request: RunRequest) -> str:
    """The stem of ``run``'s files: ``<robot>_<scenario or preset>_<controller>`` (then ``_library`` for
    an exported controller library), safe as a file name."""
    stem = f"{request.robot.name}_{request.label}_{request.controller}"
    stem += "_library" if request.controller_library else ""
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", stem)


def _replacing_notice(paths: dict[str, Path]) -> None:
    """Say on stderr that an earlier result of the same stem is about to be replaced (the rule: same
    stem, replaced)."""
    earlier = [path for path in paths.values() if path.exists()]
    if earlier:
        names = ", ".join(p.suffix for p in earlier)
        print(
            f"afsmc: replacing {earlier[0].with_suffix('')}{names} of an earlier run of the same robot, "
            "scenario and controller (another --out keeps both)",
            file=sys.stderr,
        )


def _log_rate(text: str) -> float | None:
    """``--log-rate``: a rate [Hz], or ``None`` for ``full`` (every physics step)."""
    if text.strip().lower() == "full":
        return None
    try:
        value = float(text)
    except ValueError:
        raise InvalidParameterError("--log-rate", text, "a rate in Hz or 'full'") from None
    return positive_float("--log-rate", value)


@small_pages()  # its arrays, beside the run's: the certificate's, the metrics' spectra, the files'
def _cmd_run(args: argparse.Namespace) -> int:
    from afsmc.analysis.metrics import compute_metrics, keeping_metrics, log_samples
    from afsmc.simulation.watch import RunWatch

    log_rate = _log_rate(args.log_rate)
    given = given_options(args)
    if "speed" in given:
        check_needs("run", {"speed": given["speed"]}, given)
    request = request_from_arguments(args)
    # checked before a server starts or the run goes
    speed = check_speed_option(request.scenario.duration, args.speed) if args.meshcat else 1.0
    if args.controller_library is not None:
        request = _with_library(request, args)
    out = check_folder(args.out, "--out")
    stem = output_stem(request)
    kinds = ("npz", "json") if args.no_plot else ("npz", "json", "png")
    paths = {kind: check_output_path(out / f"{stem}.{kind}", "--out") for kind in kinds}
    replayed = args.from_sweep is not None  # campaigns perturb the robot in memory, as they ran
    plant_file = (
        None if replayed or not _writes_plant(request) else check_output_path(out / "plant.urdf", "--out")
    )
    # the plant file and the result replace the earlier ones together, once all are written
    with output_folder(out, "--out"), replaced_together():
        plant_model = None if plant_file is None else _plant_model(request, plant_file)
        certifying = _certifying(request, (request.controller,))
        live = start_live(request.robot, args.meshcat) if args.meshcat else None
        watch = RunWatch()
        progress = RunProgress("run", 1, _stream(args), every_run=False, watch=watch)
        start = time.perf_counter()
        with progress.running(), np.errstate(all="ignore"):  # divergence is the result's status
            full = request.run(plant_model, watch=watch)
        elapsed = time.perf_counter() - start
        progress.finished(request.controller, full)
        _replacing_notice(paths)  # once the run has a result: a refused one replaces nothing
        checked = _certified("run", certifying, _stream(args))[request.controller]
        record = {} if checked is None else {"certificate": certificate_record(checked[0])}

        samples = log_samples(full, log_rate)  # what the figure draws and the .npz holds

        def write_result() -> tuple[SimulationResult, Metrics]:
            """The samples with the metrics of every step (at_log_rate's result), written."""
            with np.errstate(all="ignore"):  # a diverged run: its non-finite metrics are written as null
                logged = keeping_metrics(samples, full)
                metrics = compute_metrics(logged)
            logged.save(paths["npz"])
            write_json(
                paths["json"],
                {
                    **logged.info,
                    **record,
                    "status": logged.status,
                    "message": logged.message,
                    "log_rate": logged.log_rate,
                    **metrics.to_dict(),
                },
            )
            return logged, metrics

        # beside the figure: the spectra's FFTs, zlib and the disk hold no GIL
        written = in_thread(write_result, "files")
        try:
            if "png" in paths:
                from afsmc.analysis.plotting import plot_overview

                # closed once written: main() may run in a long-lived process (tests, notebooks)
                with collecting_new_only():  # matplotlib's and the run's objects left alone too
                    write_figure(paths["png"], plot_overview(samples), close=True)
        finally:
            wait([written])  # the files join the block before it ends, whatever the figure did
        result, metrics = written.result()
    engine = result.info.get("engine")
    summary = f"{result.duration:g} s simulated in {elapsed:.2f} s"
    if engine:
        summary += f" on the {engine_text(str(engine), result.info.get('engine_fallback'))}"
    if watch.prepared >= PREPARED_NOTED:
        summary += preparation_note(watch.prepared)
    print(f"{request.controller} on {request.robot.name}, {request.label}: {status_text(result)}, {summary}")
    print("IAE  [rad·s] " + _per_joint(metrics.iae))
    print("ITAE [rad·s²] " + _per_joint(metrics.itae))
    print(_actuator_line(result.info))
    _warn(result.info)
    _warn_certificate(request, [checked])
    print(f"wrote {out / stem}." + ", .".join(paths) + f" ({_command_time(args)})")
    if live is not None:
        show_live(live, result, speed)
    return 0 if result.success else 1


def _with_library(request: RunRequest, args: argparse.Namespace) -> RunRequest:
    """The request with the exported library as its controller (the library's unless --controller)."""
    from pathlib import Path

    from afsmc.export.binding import read_manifest

    manifest = read_manifest(Path(args.controller_library))
    controller = args.controller or manifest["controller"]
    return request.with_changes(controller=controller, controller_library=args.controller_library)


def _command_time(args: argparse.Namespace) -> str:
    """``the command took N s``: its wall time, imports, design and figures included."""
    from afsmc.experiments.campaign.progress import format_duration

    seconds = time.perf_counter() - args.started
    return (
        f"the command took {seconds:.1f} s"
        if seconds < 60
        else f"the command took {format_duration(seconds)}"
    )


def _per_joint(values: np.ndarray, shown: int = 8) -> str:
    """Per-joint values on one line; for many joints the first ``shown`` (all are in the .json)."""
    from afsmc.experiments.comparison import number_text

    text = " ".join(number_text(float(x)) for x in values[:shown])
    return text if values.size <= shown else f"{text} ... ({values.size} joints, all in the .json)"


def _actuator_line(info: dict[str, object]) -> str:
    """How much of each actuator the run used, and how long it was saturated."""
    ratio = np.asarray(info.get("peak_torque_ratio", []), dtype=float)
    if not np.any(np.isfinite(ratio)):
        if info.get("torque_limits") is False:
            return "peak |τ|/effort: not measured, the effort limits are off (--no-torque-limits)"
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


#: The certificates of a command's controllers, by name (``None`` where it bounds none).
Certified = dict[str, tuple[Certificate, Design] | None]


def _certifying(request: RunRequest, controllers: tuple[str, ...]) -> Future[Certified]:
    """:func:`_certificate` of each of ``controllers``, computed in a thread while the command runs.

    The certificate is the design's, not the run's, so it needs nothing of the run, and its work
    (numpy's FFTs for the most part) goes on beside the fast engine's compiled loop, which holds
    no GIL: on a machine of two cores or more the command takes about the run's time. The thread
    has Pinocchio data of its own (:meth:`~afsmc.model.robot.RobotModel.twin`).
    """
    alone = request.with_changes(robot=request.robot.twin())
    return in_thread(lambda: {name: _certificate(alone, name) for name in controllers}, "certificate")


def _certified(command: str, certifying: Future[Certified], stream: TextIO | None) -> Certified:
    """What :func:`_certifying` computes, saying so while the command waits long for it (a first run
    compiles the sampled loop's model); its error, if it raised one."""
    with stages(command, stream) as doing:
        doing("certifying the design")
        return certifying.result()


def _warn_certificate(request: RunRequest, certified: Iterable[tuple[Certificate, Design] | None]) -> None:
    """For each certificate, one line when it fails, and once one when the run's plant is outside the set."""
    from afsmc.experiments.run_certificate import certificate_warnings

    lines = [line for c in certified if c is not None for line in certificate_warnings(*c, request.scenario)]
    for line in dict.fromkeys(lines):  # the plant's line is every controller's: said once
        print(f"afsmc: warning: {line}", file=sys.stderr)


def _engine_note(results: Iterable[SimulationResult]) -> None:
    """One line on standard error for each reason the fast engine did not run a result."""
    reasons = dict.fromkeys(str(r.info["engine_fallback"]) for r in results if "engine_fallback" in r.info)
    for reason in reasons:
        print(f"afsmc: note: ran on the {engine_text('reference', reason)}", file=sys.stderr)


@small_pages()
def _cmd_compare(args: argparse.Namespace) -> int:
    from afsmc.experiments.comparison import FIGURES, compare, format_orderings, format_table, save_figures
    from afsmc.experiments.runner import COMPARED

    request = request_from_arguments(args)
    json_path = None if args.json is None else check_output_path(args.json, "--json")
    out = None if args.out is None else check_folder(args.out, "--out")
    prefix = re.sub(r"[^A-Za-z0-9_.+-]+", "_", f"{request.robot.name}_{request.label}")
    figures = [] if out is None else [check_output_path(out / f"{prefix}_{f}.png", "--out") for f in FIGURES]
    # The perturbed plant is written beside --json (or in --out); with neither nothing is
    # written and the plant is perturbed in memory (the same model: see afsmc.model.perturbed_urdf).
    folder_path = json_path.parent if json_path is not None else out
    plant_file = None
    if folder_path is not None and _writes_plant(request):
        plant_file = check_output_path(folder_path / "plant.urdf", "--json" if json_path else "--out")
    with ExitStack() as folders:
        for folder, flag in ((None if json_path is None else json_path.parent, "--json"), (out, "--out")):
            if folder is not None:
                folders.enter_context(output_folder(folder, flag))
        plant_model = None if plant_file is None else _plant_model(request, plant_file)
        certifying = _certifying(request, COMPARED)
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
        checked = _certified("compare", certifying, _stream(args))
        if json_path is not None:
            certificates = {k: certificate_record(v[0]) for k, v in checked.items() if v is not None}
            write_json(json_path, {**comparison.to_json(), "certificates": certificates})
        if out is not None:
            figures = save_figures(comparison, out, prefix)
    print(format_table(comparison))
    print(format_orderings(comparison))
    _warn(next(iter(comparison.results.values())).info)
    _warn_certificate(request, [checked[name] for name in COMPARED])
    _engine_note(comparison.results.values())
    if json_path is not None:
        print(f"wrote {json_path}")
    if out is not None:
        print(f"wrote {len(figures)} figures: {out / prefix}_{{{','.join(FIGURES)}}}.png")
    return 0 if all(r.success for r in comparison.results.values()) else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from afsmc.experiments.reproduction import (
        REPORT,
        check_report_inputs,
        planned_work,
        result_work,
        write_report,
    )

    with flag_names(typed_flag(args)):  # --dt, --noise-q, not dt, noise_q
        check_report_inputs(args.dt, args.control_dt)
        loop = digital_loop(args)
    out = check_folder(args.out, "--out")
    check_output_path(out / REPORT, "--out")  # before the runs: a folder named report.md in it
    work = planned_work(args.dt, args.control_dt, loop=loop)
    progress = RunProgress(
        "reproduce", len(work), _stream(args), scenario=False, work=(sum(work), result_work)
    )
    # the report and its figures replace an earlier report together, once all are written
    with output_folder(out, "--out"), replaced_together(), progress.running(), np.errstate(all="ignore"):
        report = write_report(
            out, dt=args.dt, control_dt=args.control_dt, progress=progress.finished, loop=loop
        )
    bar = progress.bar
    ok = bar.done - bar.failed - bar.expected
    expected = f", {bar.expected} lost tracking as expected (comparison runs)" if bar.expected else ""
    print(f"reproduce: {bar.done} runs, {ok} ok{expected}, {bar.failed} failed; {_command_time(args)}")
    for line in report.summary:
        print(f"- {line}")
    print(f"report: {report.path} ({report.figures} figures beside it)")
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
    run.add_argument(
        "--log-rate",
        default="1000",
        metavar="HZ",
        help="samples per second in the .npz and the figure, or 'full' for every physics step "
        "(default 1000; the metrics are always those of every step)",
    )
    run.add_argument("--no-plot", action="store_true", help="write no figure (.png)")
    run.add_argument(
        "--controller-library",
        metavar="DIR",
        help="run the C library `afsmc export` wrote for this run's design as the controller",
    )
    _quiet_option(run)
    add_viewer_options(run)
    run.set_defaults(handler=_cmd_run)

    cmp_ = sub.add_parser("compare", help="SMC, FSMC and AFSMC on the same plant, beside the paper")
    add_run_options(cmp_, replay=False)
    cmp_.set_defaults(controller=None, integrator=None)
    cmp_.add_argument("--json", help="write the metrics as JSON (and a perturbed plant.urdf) here")
    cmp_.add_argument(
        "--out",
        help="write the figures here (<robot>_<scenario>_tracking.png, _error.png, ...; default: none), "
        "and a perturbed plant.urdf without --json",
    )
    _quiet_option(cmp_)
    cmp_.set_defaults(handler=_cmd_compare)

    rep = sub.add_parser("reproduce", help="both scenarios; writes report.md and figures")
    rep.add_argument("--out", default="afsmc-report", help="output folder (default afsmc-report)")
    rep.add_argument("--dt", type=float, default=1e-4, help="physics step [s] (default 1e-4)")
    rep.add_argument("--control-dt", type=float, default=None, help="control period [s] (default: dt)")
    add_loop_options(rep, "realistic section's loop (default: the three of docs/results.md, at 1 kHz)")
    _quiet_option(rep)
    rep.set_defaults(handler=_cmd_reproduce)
