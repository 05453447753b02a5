"""Subcommands ``export`` (the designed controller as a C library) and ``serve-robot`` (a run's plant on UDP).

Both take the options of ``run``: the same flags design the same controller, so that the
library ``export`` writes is the controller ``run --controller-library`` and ``serve-robot``
expect. ``export`` refuses the options that change only the plant.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.cli.option_table import flag, flag_names
from afsmc.cli.run_options import add_controller_option, add_run_options, request_from_arguments
from afsmc.core.exceptions import CompilerError, InvalidParameterError
from afsmc.design.sizing import Design
from afsmc.experiments.run_request import RunRequest
from afsmc.experiments.runner import PreparedRun

#: Options of ``run`` that change the plant only: ``export`` refuses them.
PLANT_ONLY = ("payload", "payload_frame", "mass_scale", "grasp", "plant")


def _prepared(request: RunRequest) -> tuple[PreparedRun, Design]:
    """The request's run, designed, and its design."""
    from afsmc.experiments.runner import checked_design, prepare_run

    plans: list[Design] = []

    def designer(*arguments: Any) -> Design:
        plans.append(checked_design(*arguments))
        return plans[-1]

    run = prepare_run(
        request.scenario,
        request.controller,
        request.robot,
        request.dt,
        request.control_dt,
        q0=request.q0,
        q0_offset=request.q0_offset,
        plant_backend=request.plant_backend,
        digital_loop=request.digital_loop,
        designer=designer,
    )
    return run, plans[0]


def _options(args: argparse.Namespace) -> dict[str, Any]:
    """The options given, for the manifest."""
    return {k: v for k, v in sorted(vars(args).items()) if v is not None and k != "handler"}


def _cmd_export(args: argparse.Namespace) -> int:
    from afsmc.codegen import FLAGS, shared_library
    from afsmc.core.files import check_folder, check_output_path, output_folder, write_json, write_text
    from afsmc.export import MANIFEST, export_controller
    from afsmc.export.library import check_prefix

    for name in PLANT_ONLY:
        if getattr(args, name, None) is not None:
            raise InvalidParameterError(
                flag(name), getattr(args, name), "left out of export (it changes the plant only)"
            )
    with flag_names(flag):  # --prefix, before the design
        check_prefix(args.prefix)
    request = request_from_arguments(args)
    out = check_folder(args.out, "--out")
    run, plan = _prepared(request)
    exported = export_controller(
        run.controller, plan, run.digital_loop, np.asarray(run.q0, dtype=float), args.prefix, _options(args)
    )
    paths = {name: check_output_path(out / name, "--out") for name in [*exported.files, MANIFEST]}
    earlier = _earlier_prefix(out / MANIFEST)
    with output_folder(out, "--out"):
        for name, text in exported.files.items():
            write_text(paths[name], text)
        write_json(paths[MANIFEST], exported.manifest)
    try:
        shared_library(args.prefix, exported.library_files())
        compiled = f"compiles warning-free with cc {' '.join(FLAGS)}"
    except CompilerError as exc:
        if exc.command:  # the sources stay: the target's toolchain is not the host's
            where = f"the sources are written in {out}, where the files it names are"
            raise CompilerError(list(exc.command), f"{exc.output.strip()}\n{where}") from None
        compiled = f"not compiled here ({exc})"
    certificate = exported.manifest["certificate"]
    verdict = "ok" if certificate["ok"] else f"{len(certificate['failures'])} condition(s) fail"
    what = f"{run.controller.name} for {plan.robot.name} ({plan.scenario.name}, T = {plan.control_dt:g} s)"
    print(f"{what}: {compiled}")
    print(f"certificate: {verdict}")
    print(f"wrote {len(paths)} files to {out}; build with `make -C {out}` or `cmake -S {out} -B {out}/build`")
    if earlier not in (None, args.prefix):
        print(
            f"afsmc: warning: {out} held an export of prefix {earlier!r}; its files are still there",
            file=sys.stderr,
        )
    return 0


def _earlier_prefix(manifest: Path) -> str | None:
    """The prefix of the export a folder's manifest records (``None``: none, or not readable)."""
    try:
        prefix = json.loads(manifest.read_text(encoding="utf-8")).get("prefix")
    except (OSError, ValueError, AttributeError):
        return None
    return prefix if isinstance(prefix, str) else None


def _cmd_serve_robot(args: argparse.Namespace) -> int:
    from afsmc.core.validation import integer
    from afsmc.design.certificate import certify
    from afsmc.export.robot_server import RobotServer, Session, SimulatedRobot, real_time

    sessions = integer("--sessions", args.sessions, minimum=0)
    port = integer("--port", args.port, minimum=0, maximum=65535)
    priority = integer("--priority", args.priority, minimum=0, maximum=99)
    request = request_from_arguments(args)
    run, plan = _prepared(request)
    bound = np.array([j.error_bounds.get(request.controller, np.nan) for j in certify(plan).joints])
    robot = SimulatedRobot(
        run.plant, run.q0, request.dt, run.control_dt, run.digital_loop, run.controller.trajectory
    )
    with flag_names(flag):  # --host, --port
        server = RobotServer(robot, port, args.host)
    scheduler = real_time(priority)
    print(
        f"robot {plan.robot.name} on udp {args.host}:{server.port} ({scheduler}): control period "
        f"{run.control_dt:g} s, physics step {request.dt:g} s, {run.plant.describe()}",
        flush=True,
    )

    def report(session: Session) -> None:
        errors = " ".join(f"{e:.3g}" for e in session.max_error)
        if session.diverged:
            verdict = "diverged"
        elif np.all(np.isnan(bound)):
            verdict = f"the certificate bounds no error of {request.controller}"
        else:
            within = "within" if np.all(session.max_error <= bound) else "outside"
            verdict = f"{within} the certificate's bound {' '.join(f'{b:.3g}' for b in bound)}"
        print(
            f"session: {session.commands} commands, {session.ignored} ignored, t = {session.duration:.4g} s; "
            f"max |e| after {session.settle:.3g} s [rad]: {errors} ({verdict})",
            flush=True,
        )

    try:
        server.serve(sessions or None, report)
    except KeyboardInterrupt:
        print("serve-robot: stopped", file=sys.stderr)
    finally:
        server.close()
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``export`` and ``serve-robot`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "export", help="the designed controller as a dependency-free C99 library (docs/deploy.md)"
    )
    add_controller_option(p)
    add_run_options(p, replay=True, designs=True)
    for action in p._actions:  # the plant's options are refused (not shown)
        if action.dest in PLANT_ONLY:
            action.help = argparse.SUPPRESS
    p.set_defaults(integrator=None)
    p.add_argument("--out", default="afsmc-export", help="output folder (default afsmc-export)")
    p.add_argument("--prefix", default="afsmc", help="prefix of the C symbols and files (default afsmc)")
    p.set_defaults(handler=_cmd_export)

    s = sub.add_parser("serve-robot", help="a run's simulated plant as a robot on UDP, for the exported loop")
    add_controller_option(s)
    add_run_options(s, replay=True, designs=True)
    s.set_defaults(integrator=None)
    s.add_argument("--port", type=int, default=5005, help="UDP port (default 5005; 0: any free one)")
    s.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    s.add_argument(
        "--sessions", type=int, default=1, help="sessions to serve before exiting (0: for ever; default 1)"
    )
    s.add_argument(
        "--priority",
        type=int,
        default=70,
        help="SCHED_FIFO priority where allowed (0: the default scheduler; default 70)",
    )
    s.set_defaults(handler=_cmd_serve_robot)
