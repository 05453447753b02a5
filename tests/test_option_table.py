"""The options table of the command line (afsmc.cli.option_table): checked in one place (docs/cli.md
shows it as a generated block, tests/test_docs_blocks.py keeps it current)."""

from __future__ import annotations

import pytest

from afsmc.cli import build_parser
from afsmc.cli.option_table import NEEDS, check_command, check_needs
from afsmc.core.exceptions import InvalidParameterError


def test_every_option_of_the_table_is_an_option_of_its_commands() -> None:
    """Each option with a need exists on the commands the table names, and so do those it needs."""
    parser = build_parser()
    commands = {
        c: sub for a in parser._actions if hasattr(a, "choices") and a.choices for c, sub in a.choices.items()
    }  # type: ignore[union-attr]
    for dest, need in NEEDS.items():
        for command in need.commands:
            dests = {a.dest for a in commands[command]._actions}
            assert dest in dests and set(need.options) <= dests, (command, dest)


@pytest.mark.parametrize(
    ("given", "effective", "message"),
    [
        ({"seed": 3}, {"noise_q": 0.0}, r"^--seed must be given with --noise-q or --noise-dq"),
        (
            {"observer_bandwidth": 5.0},
            {"velocity": "difference"},
            r"^--observer-bandwidth must be given with --velocity observer",
        ),
        ({"payload_frame": "link2"}, {"payload": 0.0}, r"^--payload-frame must be given with --payload"),
    ],
)
def test_an_option_without_what_it_needs_is_refused(
    given: dict[str, object], effective: dict[str, object], message: str
) -> None:
    """An option whose need the run's values do not meet is refused, naming what it needs."""
    with pytest.raises(InvalidParameterError, match=message):
        check_needs("run", given, effective)


def test_an_option_with_what_it_needs_or_on_another_command_passes() -> None:
    """The need met (by a flag or a preset's value), or on a command it does not bind, nothing is refused."""
    check_needs("run", {"seed": 3}, {"noise_dq": 1e-3})
    check_needs("run", {"joints": "joint1"}, {})  # --joints needs --robot only on animate
    with pytest.raises(InvalidParameterError, match=r"^--joints must be given with --robot"):
        check_needs("animate", {"joints": "joint1"}, {})


def test_an_option_a_command_does_not_use_is_refused_there_only() -> None:
    """--seed is refused on design (it draws no noise) and accepted elsewhere."""
    with pytest.raises(InvalidParameterError, match=r"^--seed must be left out with design"):
        check_command("design", {"seed": 3})
    check_command("run", {"seed": 3})
