"""The ``afsmc`` command line. Each module of this package adds one group of subcommands."""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections.abc import Sequence
from typing import Any, NoReturn

from afsmc.cli import (
    campaign,
    design,
    export,
    falsify,
    fis,
    leaderboard,
    robots,
    simulation,
    validation,
    viewer,
)
from afsmc.cli.option_table import check_command, given_options, hide_unused
from afsmc.cli.progress import process_started
from afsmc.core.exceptions import AfsmcError
from afsmc.core.memory import collecting_new_only

#: Modules that register subcommands, in the order of ``afsmc --help``.
COMMAND_GROUPS = (simulation, design, export, falsify, robots, viewer, validation, fis, campaign, leaderboard)


#: One number as a user types it: ``2``, ``.5``, ``2e-3``, ``inf``, ``nan``.
_NUMBER = r"((\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|inf|infinity|nan)"
#: What argparse should take for a negative number, not an option: ``-2``, ``-.5``, ``-2e-3``,
#: ``-inf``, and a list that starts with one, ``-100,5000`` (its own pattern misses exponents and
#: lists, so ``--dt -1e-4`` and ``--kf-range -100,5000`` said "expected one argument").
NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}(\s*,\s*[-+]?{_NUMBER})*$", re.IGNORECASE)


def _any_case(kwargs: dict[str, Any]) -> dict[str, Any]:
    """An option's settings, a choice of lower-case names made case-insensitive (``--controller
    AFSMC``), as ``--robot UR5`` is."""
    names = kwargs.get("choices")
    if (
        names is not None
        and "type" not in kwargs
        and all(isinstance(c, str) and c == c.lower() for c in names)
    ):
        return {**kwargs, "type": str.lower}
    return kwargs


class _Group(argparse._ArgumentGroup):
    """A group of options (the digital loop's) whose choices take any case, as the parser's do."""

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        """As argparse's, through :func:`_any_case`."""
        return super().add_argument(*args, **_any_case(kwargs))


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit code 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        """As argparse's, through :func:`_any_case`."""
        return super().add_argument(*args, **_any_case(kwargs))

    def add_argument_group(self, *args: Any, **kwargs: Any) -> argparse._ArgumentGroup:
        """As argparse's, a :class:`_Group`."""
        group = _Group(self, *args, **kwargs)
        self._action_groups.append(group)
        return group

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``afsmc`` command."""
    parser = _Parser(prog="afsmc", description="Adaptive fuzzy sliding mode control of robot manipulators.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for group in COMMAND_GROUPS:
        group.register(sub)
    hide_unused(parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (2 for a user's mistake, with a one-line message)."""
    # the command's wall time starts with the process when it is the command, else here
    started = process_started() if argv is None else time.perf_counter()
    args = build_parser().parse_args(argv)
    args.started = started
    try:
        check_command(args.command, given_options(args))  # an option its command takes but does not use
        with collecting_new_only():  # the imports' objects left alone by the collector
            return int(args.handler(args))
    except AfsmcError as exc:
        print(f"afsmc: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `afsmc robots | head`: the reader left; not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no flush error at exit
        return 0
    except OSError as exc:  # an output folder or file the user named cannot be written
        print(f"afsmc: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return 2
    except ImportError as exc:  # an optional dependency; our messages carry the install hint
        print(f"afsmc: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("afsmc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
