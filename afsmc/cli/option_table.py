"""The options table: which option applies to which command, controller and design, checked in one place.

Declarative data, checked where the options become a request:

- :data:`NEEDS`: an option that changes nothing unless another one is given (with one of
  some values), checked by :func:`check_needs`;
- :data:`NOT_ON`: an option a command takes with its group but does not use, checked by
  :func:`check_command`;
- :data:`afsmc.design.applicability.FIELD_USE`: the controllers and design modes a scenario
  field reaches (``--k-f`` only FSMC's, ``--bandwidth`` only the derived design), checked by
  :func:`check_scenario` for the command line and by the library for every file.

An option that does not apply is refused, exit 2, naming it and why. ``docs/cli.md`` shows
the tables as :func:`markdown` writes them (a generated block of ``docs_blocks.py``).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.applicability import (
    CONFLICTS,
    CONTROLLERS,
    DESIGNS,
    FIELD_USE,
    REQUIRES,
    check_controllers,
    check_design,
)
from afsmc.design.conditions import design_mode
from afsmc.design.scenario import Scenario
from afsmc.model.robot import RobotModel


@dataclass(frozen=True)
class Needs:
    """What makes an option count.

    Attributes:
        options: Destinations of the options it needs: any one of them given counts.
        values: The values of that option that count (empty: any value).
        commands: The commands where the need holds (empty: every command).
        why: What the option sets.
    """

    options: tuple[str, ...]
    values: tuple[str, ...] = ()
    commands: tuple[str, ...] = ()
    why: str = ""


#: Options (by argparse destination) that change nothing unless another one is given.
NEEDS: dict[str, Needs] = {
    "payload_frame": Needs(("payload",), why="the link that carries the payload"),
    "velocity_filter_time": Needs(("velocity",), ("difference",), why="the filter of the difference of q"),
    "observer_bandwidth": Needs(("velocity",), ("observer",), why="the bandwidth of the model observer"),
    "seed": Needs(
        ("noise_q", "noise_dq"),
        commands=("run", "compare", "reproduce", "serve-robot"),
        why="the noise's seed",
    ),
    "joints": Needs(("robot",), commands=("animate",), why="without --robot the result's own robot is shown"),
    "package_dirs": Needs(
        ("robot",), commands=("animate",), why="the mesh folders of the robot --robot names"
    ),
    "speed": Needs(("meshcat",), commands=("run",), why="the live viewer's playback speed"),
}
#: Options a command takes with their group but does not use: (command, destination) → why.
NOT_ON: dict[tuple[str, str], str] = {
    ("design", "seed"): "the design sizes for the noise's level and draws no noise",
    ("export", "seed"): "the design sizes for the noise's level; the exported controller draws no noise",
    ("falsify", "seed"): "the search draws each run's noise seed; --search-seed seeds the search",
}


def flag(dest: str) -> str:
    """The option of an argparse destination (``package_dirs`` is ``--package-dir``)."""
    return {"package_dirs": "--package-dir"}.get(dest, "--" + dest.replace("_", "-"))


@contextmanager
def flag_names(name: Callable[[str], str | None]) -> Iterator[None]:
    """A refusal raised within the block names the flag the user typed: ``name(field)``, where it
    gives one (the library names its own fields: ``package_dirs``, ``targets.bandwidth``, ``port``)."""
    try:
        yield
    except InvalidParameterError as error:
        typed = name(error.field)
        if typed is None:
            raise
        raise InvalidParameterError(typed, error.value, error.expected) from None


def check_alone(args: argparse.Namespace, option: str, kept: Sequence[str]) -> None:
    """Refuse every option typed beside ``option`` (``replay``) but those of ``kept``: ``option``
    reads the rest from what it replays, so any other would be ignored. An option is typed where
    its value differs from the one the command line ``COMMAND --OPTION VALUE`` gives it.

    Raises:
        InvalidParameterError: Naming the first such option and its value.
    """
    from afsmc.cli import build_parser

    value = getattr(args, option)
    alone = vars(build_parser().parse_args([args.command, flag(option), str(value)]))
    for dest, given in vars(args).items():
        if dest in alone and dest not in (option, *kept) and given != alone[dest]:
            raise InvalidParameterError(
                flag(dest), given, f"left out with {flag(option)} (the run is replayed as it ran)"
            )


def given_options(args: argparse.Namespace) -> dict[str, object]:
    """The options the user typed: every destination whose value is not ``None`` or empty."""
    return {k: v for k, v in vars(args).items() if v is not None and v != [] and v is not False}


def check_needs(command: str, given: Mapping[str, object], effective: Mapping[str, object]) -> None:
    """Refuse an option of ``given`` whose need :data:`NEEDS` says ``effective`` does not meet.

    Args:
        command: The subcommand.
        given: Options the user typed (destination → value) whose needs ``effective`` can tell.
        effective: The values the run will have, typed or from a preset (destination →
            value); a zero or empty value does not count.

    Raises:
        InvalidParameterError: Naming the option, the ones it needs, and what it sets.
    """
    for dest, need in NEEDS.items():
        if dest not in given or (need.commands and command not in need.commands):
            continue
        met = any(
            effective.get(o) and (not need.values or effective.get(o) in need.values) for o in need.options
        )
        if not met:
            alternatives = " or ".join(
                " or ".join(f"{flag(o)} {v}" for v in need.values) if need.values else flag(o)
                for o in need.options
            )
            raise InvalidParameterError(flag(dest), given[dest], f"given with {alternatives} ({need.why})")


def check_command(command: str, given: Mapping[str, object]) -> None:
    """Refuse an option :data:`NOT_ON` says ``command`` does not use.

    Raises:
        InvalidParameterError: Naming the option and why.
    """
    for (on, dest), why in NOT_ON.items():
        if on == command and dest in given:
            raise InvalidParameterError(flag(dest), given[dest], f"left out with {command} ({why})")


def typed_flag(args: argparse.Namespace) -> Callable[[str], str | None]:
    """A field's flag where the user typed its option (``kf_range`` is ``--kf-range``), else
    ``None``: for :func:`flag_names`, so that the library's refusal of a value names what was typed."""

    def name(field: str) -> str | None:
        if field.startswith("uncertainty.") and getattr(args, "uncertainty", None):
            return f"--uncertainty {field.removeprefix('uncertainty.')}"
        dest = field.removeprefix("targets.")
        return flag(dest) if getattr(args, dest, None) is not None else None

    return name


def field_namer(args: argparse.Namespace, preset: str | None) -> Callable[[str], str]:
    """How messages name a scenario field: the option the user typed, else the preset's key."""

    def name(field: str) -> str:
        dest = field.removeprefix("targets.")
        if getattr(args, dest, None) is not None:
            return flag(dest)
        return f"{preset}: scenario.{field}" if preset else f"scenario.{field}"

    return name


def check_scenario(
    scenario: Scenario, controllers: Sequence[str], robot: RobotModel, name: Callable[[str], str]
) -> None:
    """Refuse a scenario field that none of ``controllers``, or the design mode on ``robot``, reads.

    Raises:
        InvalidParameterError: Naming the field as the user gave it (see :func:`field_namer`).
    """
    check_controllers(scenario, controllers, name)
    check_design(scenario, design_mode(scenario, robot), name)


def markdown(parser: argparse.ArgumentParser) -> str:
    """The options table of ``docs/cli.md``, from the tables above and the parser itself: each
    option's needs, the fields refused together, and each scenario field's controllers and designs."""
    from afsmc.core.markdown import markdown_table

    commands = _commands(parser)

    def needed(need: Needs) -> str:
        return " or ".join(
            " or ".join(f"`{flag(o)} {v}`" for v in need.values) if need.values else f"`{flag(o)}`"
            for o in need.options
        )

    needs = [
        [f"`{flag(dest)}`", ", ".join(need.commands or _taking(commands, dest)), needed(need), need.why]
        for dest, need in NEEDS.items()
    ]
    needs += [[f"`{flag(dest)}`", command, f"refused: {why}", "–"] for (command, dest), why in NOT_ON.items()]
    conflicts = [[_shown(field, commands), _shown(other, commands), why] for field, other, why in CONFLICTS]
    conflicts += [
        [_shown(field, commands), f"{_shown(other, commands)} other than `{needed}`", why]
        for field, other, needed, why in REQUIRES
    ]
    fields = [
        [
            _shown(field, commands),
            "all" if use.controllers == CONTROLLERS else ", ".join(use.controllers),
            "both" if use.designs == DESIGNS else ", ".join(use.designs),
            use.sets,
        ]
        for field, use in FIELD_USE.items()
    ]
    return "\n".join(
        [
            *markdown_table(["option", "on", "counts only with", "it sets"], needs),
            "",
            *markdown_table(["given", "refused with", "because"], conflicts),
            "",
            *markdown_table(["scenario field (option)", "controllers", "design", "it sets"], fields),
        ]
    )


def _taking(commands: dict[str, list[str]], dest: str) -> list[str]:
    """The commands that take option ``dest`` and use it."""
    return [c for c in commands.get(dest, []) if (c, dest) not in NOT_ON]


def _shown(field: str, commands: dict[str, list[str]]) -> str:
    """A scenario field and its option, when it has one: ``targets.bandwidth`` (``--bandwidth``)."""
    dest = field.removeprefix("targets.")
    return f"`{field}` (`{flag(dest)}`)" if dest in commands else f"`{field}`"


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """Each subcommand's name and parser, in the order of ``afsmc --help``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def _commands(parser: argparse.ArgumentParser) -> dict[str, list[str]]:
    """Destination → the subcommands that take that option, in the order of ``afsmc --help``."""
    found: dict[str, list[str]] = {}
    for command, sub in _subcommands(parser):
        for option in sub._actions:
            if option.option_strings:
                found.setdefault(option.dest, []).append(command)
    return found


def hide_unused(parser: argparse.ArgumentParser) -> None:
    """Leave out of a command's help each option :data:`NOT_ON` says it does not use (``falsify
    --help`` showed ``--seed``); it still parses, to be refused by name (:func:`check_command`)."""
    for command, sub in _subcommands(parser):
        for option in sub._actions:
            if (command, option.dest) in NOT_ON:
                option.help = argparse.SUPPRESS
