"""Subcommand ``animate``, and the ``--meshcat`` option of ``run``: show runs in Meshcat."""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import time
from typing import Any

from afsmc.cli.option_table import check_needs, flag, flag_names, given_options
from afsmc.cli.robot_options import add_robot_arguments, print_warnings, robot_from_arguments
from afsmc.core.exceptions import AfsmcError, InvalidParameterError
from afsmc.core.files import check_output_path
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Longest ``--hold`` [s] (one day).
MAX_HOLD = 86_400.0


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number; got {text!r}") from None


def speed_option(text: str) -> float:
    """``--speed``: a finite number > 0 (how slow a run may be is checked against its length)."""
    value = _number(text)
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be a positive number; got {text!r}")
    return value


def hold_option(text: str) -> float:
    """``--hold``: seconds from 0 to :data:`MAX_HOLD` [s]."""
    value = _number(text)
    if not 0.0 <= value <= MAX_HOLD:
        raise argparse.ArgumentTypeError(f"must be between 0 and {MAX_HOLD:g} s; got {text!r}")
    return value


def zmq_url_option(text: str) -> str:
    """``--meshcat ZMQ_URL``: ``tcp://HOST:PORT`` with a port in 1-65535 (a port in use is the
    server's to find: the run then goes on without a viewer)."""
    if text == "auto":  # what --meshcat alone gives
        return text
    host, _, port = text.removeprefix("tcp://").rpartition(":")
    if not (text.startswith("tcp://") and host and port.isdigit() and 1 <= int(port) <= 65535):
        raise argparse.ArgumentTypeError(f"must be tcp://HOST:PORT with a port in 1-65535; got {text!r}")
    return text


def add_viewer_options(p: argparse.ArgumentParser) -> None:
    """Add ``--meshcat [ZMQ_URL]`` and ``--speed`` to a subcommand that makes a result."""
    p.add_argument(
        "--meshcat",
        nargs="?",
        const="auto",
        type=zmq_url_option,
        metavar="ZMQ_URL",
        help="animate the run in a Meshcat server on 127.0.0.1 (optionally bound at ZMQ_URL)",
    )
    _add_speed(p)


def _add_speed(p: argparse.ArgumentParser) -> None:
    p.add_argument("--speed", type=speed_option, help="playback speed, 1 = real time (default: 1)")


def check_speed_option(span: float, speed: float | None) -> float:
    """``--speed`` (1 when not typed: real time), once checked against a run of ``span`` [s]: slow
    enough to fit the viewer's frame limit."""
    from afsmc.visualization.playback import check_speed

    with flag_names(lambda field: "--speed" if field == "speed" else None):
        return check_speed(span, 1.0 if speed is None else speed)


def _hold(seconds: float | None) -> None:
    """Keep the server up: ``seconds``, or until Enter when interactive, else not at all."""
    if seconds is not None:
        time.sleep(seconds)
    elif sys.stdin is not None and sys.stdin.isatty():
        with contextlib.suppress(EOFError):
            input("press Enter to stop the viewer\n")


def start_live(robot: RobotModel, zmq_url: str | None) -> Any:
    """A :class:`~afsmc.visualization.LiveViewer` with its URL printed, or ``None`` with a warning.

    A viewer that cannot start (meshcat missing, port in use) must not stop a run: this
    prints one line on stderr and returns ``None``.
    """
    try:
        from afsmc.visualization import LiveViewer

        live = LiveViewer(robot, None if zmq_url in (None, "auto") else zmq_url)
    except (ImportError, AfsmcError, OSError, RuntimeError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        print(f"afsmc: warning: no Meshcat viewer ({first}); the run goes on without it", file=sys.stderr)
        return None
    print(f"meshcat: {live.url}", flush=True)
    return live


def show_live(live: Any, result: SimulationResult, speed: float, hold: float | None = None) -> None:
    """Play ``result`` in a live viewer, keep it up (see ``_hold``), then stop the server.

    A viewer failure is a one-line warning: the run has been saved already.
    """
    try:
        live.play(result, speed=speed)
        _hold(hold)
    except (AfsmcError, OSError, RuntimeError) as exc:
        print(f"afsmc: warning: the Meshcat viewer stopped ({exc})", file=sys.stderr)
    finally:
        live.close()


def _robot(args: argparse.Namespace, result: SimulationResult) -> RobotModel:
    if args.robot is None:
        from afsmc.visualization import result_robot

        robot = result_robot(result)
        print_warnings(robot)
        return robot
    return robot_from_arguments(args, visuals=True)


def _cmd_animate(args: argparse.Namespace) -> int:
    from afsmc.visualization import check_result
    from afsmc.visualization.playback import other_robot

    check_needs("animate", given_options(args), given_options(args))
    html = None if args.html is None else check_output_path(args.html, "--html")
    for option in ("hold", "meshcat"):
        if html is not None and getattr(args, option) is not None:
            raise InvalidParameterError(
                flag(option),
                getattr(args, option),
                "left out with --html (the page plays alone: no server starts)",
            )
    result = SimulationResult.load(args.result)
    speed = check_speed_option(float(result.t[-1] - result.t[0]) if result.t.size else 0.0, args.speed)
    robot = _robot(args, result)
    check_result(robot, result)  # all before any server starts or any file is written
    if mismatch := other_robot(robot, result):
        print(f"afsmc: warning: {mismatch}", file=sys.stderr)
    if html is not None:
        from afsmc.visualization import write_html

        path = write_html(result, html, robot=robot, speed=speed, ghost=not args.no_ghost)
        print(f"wrote {path}")
        return 0
    from afsmc.visualization import LiveViewer

    with LiveViewer(robot, None if args.meshcat in (None, "auto") else args.meshcat) as live:
        print(f"meshcat: {live.url}", flush=True)
        live.play(result, speed=speed)
        _hold(args.hold)
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``animate`` to the ``afsmc`` parser."""
    anim = sub.add_parser("animate", help="replay a saved result in Meshcat, or write it as one HTML file")
    anim.add_argument("result", help="a result .npz written by `afsmc run`")
    anim.add_argument("--html", metavar="FILE", help="write a self-contained HTML file that plays the run")
    _add_speed(anim)
    add_robot_arguments(anim, default=None)
    anim.add_argument("--no-ghost", action="store_true", help="hide the translucent arm on q_d")
    anim.add_argument(
        "--meshcat", type=zmq_url_option, metavar="ZMQ_URL", help="bind the live server's ZeroMQ socket here"
    )
    anim.add_argument(
        "--hold",
        type=hold_option,
        help=f"keep the live server up this long [s], up to {MAX_HOLD:g} (default: to Enter if interactive)",
    )
    anim.set_defaults(handler=_cmd_animate)
