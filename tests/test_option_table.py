"""The options table of the command line (afsmc.cli.option_table): checked in one place (docs/cli.md
shows it as a generated block, tests/test_docs_blocks.py keeps it current)."""

from __future__ import annotations

from functools import partial
from pathlib import Path

import pytest
from bounded import returned_within

from afsmc.cli import build_parser, main
from afsmc.cli.option_table import NEEDS, check_command, check_needs, flag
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
    """--seed is refused on design and export (they draw no noise) and falsify (its search draws the
    seeds), and accepted elsewhere."""
    for command in ("design", "export", "falsify"):
        with pytest.raises(InvalidParameterError, match=rf"^--seed must be left out with {command}"):
            check_command(command, {"seed": 3})
    check_command("run", {"seed": 3})


@pytest.mark.parametrize("command", ["export", "falsify", "serve-robot"])
def test_the_commands_that_ignored_seed_refuse_it(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`export`, `falsify` and `serve-robot` (without noise) took --seed and did nothing with it:
    one line naming it, exit 2, nothing written."""
    out = tmp_path / "out"
    argv = [command, "--seed", "4"] + ([] if command == "serve-robot" else ["--out", str(out)])
    assert returned_within(60.0, partial(main, argv)) == 2
    assert capsys.readouterr().err.startswith("afsmc: error: --seed must be ")
    assert not out.exists()


def test_an_option_a_command_refuses_is_not_in_its_help(capsys: pytest.CaptureFixture[str]) -> None:
    """Each option NOT_ON refuses on a command is out of that command's --help (falsify showed
    --seed, 'seed of the measurement noise (default 0)', then refused it), and still in the others'."""
    from afsmc.cli.option_table import NOT_ON

    for command in {on for on, _ in NOT_ON} | {"run"}:
        with pytest.raises(SystemExit):
            main([command, "--help"])
        shown = capsys.readouterr().out.split()
        for dest in {dest for _, dest in NOT_ON}:
            assert (flag(dest) in shown) == ((command, dest) not in NOT_ON), (command, dest)
