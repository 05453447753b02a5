"""Preset files: a tuned ``[scenario]`` table, the controller it was tuned for, and its loop.

``afsmc tune`` writes one; ``afsmc run --preset FILE`` and :func:`read_preset` read it::

    [preset]
    controller = "afsmc"
    objective = 0.123

    [scenario]
    base = "tracking"
    kp = 412.5

    [uncertainty]          # optional: the set its certificate covers
    payload_share = [0.0, 0.2]

    [loop]                 # optional: the controller board it was tuned on
    noise_q = 1e-5
    delay = 1
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import write_text
from afsmc.design.scenario import Scenario
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.loop_table import loop_from_table
from afsmc.experiments.campaign.scenario_table import scenario_from_table, with_uncertainty
from afsmc.experiments.campaign.toml_files import check_keys, read_toml, toml_literal
from afsmc.experiments.runner import CONTROLLERS
from afsmc.model.digital_loop import DigitalLoop

#: Keys of the ``[preset]`` table.
PRESET_KEYS = ("controller", "objective", "trials", "seed", "config", "created", "note")


@dataclass(frozen=True)
class Preset:
    """A preset file: scenario fields and the controller they were tuned for.

    Attributes:
        table: The ``[scenario]`` table.
        scenario: The scenario it describes.
        controller: Controller the fields were tuned for.
        info: The rest of the ``[preset]`` table (objective, trials, ...).
        loop: The ``[loop]`` table's digital loop; ``None`` for the ideal loop.
    """

    table: dict[str, Any]
    scenario: Scenario
    controller: str
    info: dict[str, Any]
    loop: DigitalLoop | None = None


def read_preset(path: str | Path) -> Preset:
    """Read a preset file written by :func:`write_preset` (or by hand).

    Raises:
        ConfigError: Missing file, bad TOML, unknown keys or invalid values, or a file without a
            ``[scenario]`` table (an empty or truncated file is not the defaults).
    """
    source = str(path)
    data = read_toml(path)
    check_keys(source, "", data, ("preset", "scenario", "uncertainty", "loop"))
    if "scenario" not in data:
        raise ConfigError(source, "scenario", "a [scenario] table (a preset names at least its base)")
    info = dict(data.get("preset", {}))
    check_keys(source, "preset", info, PRESET_KEYS)
    controller = info.pop("controller", "afsmc")
    if controller not in CONTROLLERS:
        raise ConfigError(
            source, "preset.controller", f"unknown controller {controller!r}; known: {', '.join(CONTROLLERS)}"
        )
    table = with_uncertainty(source, data.get("scenario", {}), data.get("uncertainty"))
    loop = loop_from_table(dict(data.get("loop", {})), source)
    return Preset(table, scenario_from_table(table, source), controller, info, loop)


def format_preset(
    table: Mapping[str, Any],
    controller: str,
    info: Mapping[str, Any],
    loop: Mapping[str, Any] | None = None,
) -> str:
    """The text of a preset file; ``info`` goes to ``[preset]`` beside the controller, ``loop``
    to ``[loop]``.

    Raises:
        ConfigError: The table would not read back (it is checked first).
    """
    scenario_from_table(table, "<preset>")  # refuse to write what could not be read back
    loop_from_table(loop or {}, "<preset>")
    lines = ["# afsmc preset: scenario fields for `afsmc run --preset FILE` (written by `afsmc tune`).", ""]
    lines += ["[preset]", f"controller = {toml_literal(controller)}"]
    lines += [f"{k} = {toml_literal(v)}" for k, v in info.items() if k in PRESET_KEYS and k != "controller"]
    lines += ["", "[scenario]"]
    lines += [f"{k} = {toml_literal(v)}" for k, v in table.items()]
    if loop:
        lines += ["", "[loop]", *(f"{k} = {toml_literal(v)}" for k, v in loop.items())]
    return "\n".join(lines) + "\n"


def check_replaceable(path: Path, field: str) -> Path:
    """``path``, refused when a file other than a preset is there: an earlier preset is replaced,
    any other file (a campaign's config, notes) is kept.

    Raises:
        InvalidParameterError: The file there is not TOML with a ``[preset]`` table.
    """
    if path.is_file():
        try:
            earlier = read_toml(path)
        except ConfigError:
            earlier = {}
        if "preset" not in earlier:
            raise InvalidParameterError(
                field, str(path), "a new file or an earlier preset (the file there has no [preset] table)"
            )
    return path


def write_preset(
    path: str | Path,
    table: Mapping[str, Any],
    controller: str,
    info: Mapping[str, Any],
    loop: Mapping[str, Any] | None = None,
) -> Path:
    """Write a preset file (see :func:`format_preset`) and return its path."""
    return write_text(path, format_preset(table, controller, info, loop))
