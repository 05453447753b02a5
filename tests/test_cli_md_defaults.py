"""docs/cli.md's option tables state the defaults the command line has: every literal default
(`tracking`, `1e-4`, off, none, 0, 1) is compared with the parser's, or with what the run resolves
when the parser leaves the option unset."""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from afsmc.cli import build_parser
from afsmc.cli.run_options import request_from_arguments
from afsmc.experiments.run_request import RunRequest

CLI_MD = Path(__file__).resolve().parent.parent / "docs" / "cli.md"
#: Commands of the tables above the first ``## `afsmc X` `` heading (ROBOT AND PLANT OPTIONS).
SHARED = ("run", "compare")
#: What ``run`` and ``compare`` resolve for an option the parser leaves as ``None``.
RESOLVED: dict[str, Callable[[RunRequest], object]] = {
    "--scenario": lambda r: r.scenario.name,
    "--robot": lambda r: r.robot.name,
    "--controller": lambda r: r.controller,
    "--payload": lambda r: r.scenario.mismatch.payload,
    "--mass-scale": lambda r: r.scenario.mismatch.mass_scale,
    "--design": lambda r: r.scenario.design,
    "--supervisor-scale": lambda r: r.scenario.supervisor_scale,
    "--supervisor": lambda r: r.scenario.supervisor,
    "--integrator": lambda r: r.integrator,
    "--dt": lambda r: r.dt,
}
#: A literal default: a backtick word (alone or before a colon), or a bare word or number.
LITERAL = re.compile(r"^(?:`(?P<code>[^`]+)`(?::.*)?|(?P<bare>off|on|none|-?[0-9.]+(?:e-?[0-9]+)?))$")


def _rows() -> Iterator[tuple[str, str, str]]:
    """(command, flag, literal default) of every row of cli.md's option-default tables."""
    commands, in_table = SHARED, False
    for line in CLI_MD.read_text(encoding="utf-8").splitlines():
        heading = re.match(r"^## `afsmc ([a-z-]+)`", line)
        if heading:
            commands = (heading.group(1),)
        if line.startswith("| option | default |"):
            in_table = True
            continue
        if not line.startswith("|"):
            in_table = False
        if not in_table or line.startswith("|---"):
            continue
        option, default = (cell.strip() for cell in line.strip("|").split(" | ")[:2])
        flag, literal = re.match(r"`(--[a-z-]+)", option), LITERAL.match(default)
        if flag and literal:
            for command in commands:
                yield command, flag.group(1), literal.group("code") or literal.group("bare")


def _subparser(command: str) -> argparse.ArgumentParser:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[command]


def _default(command: str, flag: str) -> object:
    """The value ``afsmc COMMAND`` runs with when ``flag`` is not given."""
    parser = _subparser(command)
    action = next(a for a in parser._actions if flag in a.option_strings)
    if action.default is not None:
        return action.default
    if flag == "--control-dt":
        return "dt"  # every physics step: the period is dt
    if command in SHARED and flag in RESOLVED:
        args = build_parser().parse_args([command])
        return RESOLVED[flag](request_from_arguments(args))
    return None


def _text(value: object) -> str:
    """How cli.md writes a default value."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "on" if value else "off"
    return str(value)


def _same(text: str, value: object) -> bool:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(text) == float(value)
    return text == _text(value)


ROWS = list(_rows())


def test_the_tables_have_literal_defaults_to_check() -> None:
    """The tables are read: at least the run table's literal defaults are found."""
    flags = {flag for command, flag, _ in ROWS if command == "run"}
    assert {"--scenario", "--robot", "--controller", "--out", "--dt", "--log-rate", "--no-plot"} <= flags


@pytest.mark.parametrize(("command", "flag", "text"), ROWS, ids=[f"{c}{f}" for c, f, _ in ROWS])
def test_a_documented_default_is_the_commands(command: str, flag: str, text: str) -> None:
    """The default cli.md gives an option of a command is the one the command runs with."""
    value = _default(command, flag)
    assert _same(text, value), f"cli.md: {command} {flag} defaults to {text!r}; the command: {value!r}"
