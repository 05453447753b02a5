"""Scenarios as TOML tables, and preset files: a tuned ``[scenario]`` that ``afsmc run --preset`` takes.

A scenario table names a paper scenario as its ``base`` and overrides some of its fields::

    [scenario]
    base = "tracking"
    duration = 1.0          # [s]
    kp = 300.0
    kf_range = [4000.0, 7500.0]   # [N·m]
    kd = [20.0, 20.0, 15.0] # gains: one number, or one per joint
    mismatch = { mass_scale = 1.0, payload = 0.5 }   # payload [kg]
    friction = false        # no friction

The same table is the ``[scenario]`` of a campaign config and of a preset file.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afsmc.core.exceptions import AfsmcError
from afsmc.experiments.campaign.errors import ConfigError, UnknownKeyError
from afsmc.experiments.scenarios import CONTROLLERS, SCENARIOS, Scenario
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.uncertainty import Friction, PaperDisturbance

#: Scenario fields a table may set that must be positive numbers.
POSITIVE_FIELDS = ("duration", "error_range", "loop_gain", "rate_loop_gain", "rate_filter_time")
#: Gains: a positive number, or a list of them (one per joint).
GAIN_FIELDS = ("kp", "ki", "kd", "k_r", "k_f")
#: Every key a scenario table accepts.
SCENARIO_KEYS = (
    "base",
    *POSITIVE_FIELDS,
    *GAIN_FIELDS,
    "kf_range",
    "start",
    "torque_limits",
    "friction",
    "disturbance",
    "mismatch",
)
_SUBTABLES: dict[str, tuple[type, tuple[str, ...]]] = {
    "friction": (Friction, ("viscous", "coulomb", "scale")),
    "disturbance": (PaperDisturbance, ("scale",)),
    "mismatch": (ModelMismatch, ("mass_scale", "payload", "payload_frame")),
}
PRESET_KEYS = ("controller", "objective", "trials", "seed", "config", "created", "note")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file.

    Raises:
        ConfigError: The file is missing or is not valid TOML.
    """
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    path = Path(path)
    if not path.is_file():
        raise ConfigError(str(path), "", "no such file")
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(str(path), "", f"not valid TOML ({exc})") from exc


def check_keys(source: str, table: str, data: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    """Raise :class:`UnknownKeyError` naming the first key of ``data`` not in ``allowed``."""
    for key in data:
        if key not in allowed:
            raise UnknownKeyError(source, table, key, allowed)


def number(
    source: str, field: str, value: Any, *, positive: bool = False, minimum: float | None = None
) -> float:
    """``value`` as a finite float, or a :class:`ConfigError` naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(source, field, f"must be a finite number; got {value!r}")
    if positive and value <= 0:
        raise ConfigError(source, field, f"must be a positive number; got {value!r}")
    if minimum is not None and value < minimum:
        raise ConfigError(source, field, f"must be >= {minimum:g}; got {value!r}")
    return float(value)


def scenario_from_table(
    table: Mapping[str, Any], source: str = "<dict>", prefix: str = "scenario"
) -> Scenario:
    """The scenario a table describes: its ``base`` paper scenario with the fields it sets.

    Raises:
        ConfigError: Unknown keys, an unknown base, or values of the wrong type or sign.
    """
    check_keys(source, prefix, table, SCENARIO_KEYS)
    base = table.get("base", "tracking")
    if base not in SCENARIOS:
        raise ConfigError(
            source, f"{prefix}.base", f"unknown scenario {base!r}; known: {', '.join(SCENARIOS)}"
        )
    changes: dict[str, Any] = {}
    for key in POSITIVE_FIELDS:
        if key in table:
            changes[key] = number(source, f"{prefix}.{key}", table[key], positive=True)
    for key in GAIN_FIELDS:
        if key in table:
            value = table[key]
            if isinstance(value, list | tuple) and value:
                changes[key] = tuple(number(source, f"{prefix}.{key}", v, positive=True) for v in value)
            else:
                changes[key] = number(source, f"{prefix}.{key}", value, positive=True)
    if "torque_limits" in table:
        if not isinstance(table["torque_limits"], bool):
            raise ConfigError(
                source, f"{prefix}.torque_limits", f"must be true or false; got {table['torque_limits']!r}"
            )
        changes["torque_limits"] = table["torque_limits"]
    if "kf_range" in table:
        value = table["kf_range"]
        if not isinstance(value, list | tuple) or len(value) != 2:
            raise ConfigError(source, f"{prefix}.kf_range", f"must be [low, high] in N·m; got {value!r}")
        low = number(source, f"{prefix}.kf_range", value[0], minimum=0.0)
        high = number(source, f"{prefix}.kf_range", value[1])
        if high <= low:
            raise ConfigError(source, f"{prefix}.kf_range", f"needs low < high; got {value!r}")
        changes["kf_range"] = (low, high)
    if "start" in table:
        if table["start"] not in ("on-trajectory", "home"):
            raise ConfigError(
                source, f"{prefix}.start", f"must be 'on-trajectory' or 'home'; got {table['start']!r}"
            )
        changes["start"] = table["start"]
    for key, (cls, fields) in _SUBTABLES.items():
        if key in table:
            changes[key] = _subtable(source, f"{prefix}.{key}", table[key], cls, fields)
    return SCENARIOS[base].with_changes(**changes)


def _subtable(source: str, field: str, value: Any, cls: type, fields: tuple[str, ...]) -> Any:
    if value is False and cls is not ModelMismatch:
        return None
    if not isinstance(value, Mapping):
        hint = "a table" if cls is ModelMismatch else "a table or false"
        raise ConfigError(source, field, f"must be {hint}; got {value!r}")
    check_keys(source, field, value, fields)
    frame = value.get("payload_frame")
    if frame is not None and (not isinstance(frame, str) or not frame):
        raise ConfigError(source, f"{field}.payload_frame", f"must be a frame name; got {frame!r}")
    kwargs = {
        k: v if k == "payload_frame" else number(source, f"{field}.{k}", v, minimum=0.0)
        for k, v in value.items()
    }
    try:
        return cls(**kwargs)
    except AfsmcError as exc:
        raise ConfigError(source, field, str(exc)) from exc


@dataclass(frozen=True)
class Preset:
    """A preset file: scenario fields and the controller they were tuned for.

    Attributes:
        table: The ``[scenario]`` table.
        scenario: The scenario it describes.
        controller: Controller the fields were tuned for.
        info: The rest of the ``[preset]`` table (objective, trials, ...).
    """

    table: dict[str, Any]
    scenario: Scenario
    controller: str
    info: dict[str, Any]


def read_preset(path: str | Path) -> Preset:
    """Read a preset file written by :func:`write_preset` (or by hand).

    Raises:
        ConfigError: Missing file, bad TOML, unknown keys or invalid values.
    """
    source = str(path)
    data = read_toml(path)
    check_keys(source, "", data, ("preset", "scenario"))
    info = dict(data.get("preset", {}))
    check_keys(source, "preset", info, PRESET_KEYS)
    controller = info.pop("controller", "afsmc")
    if controller not in CONTROLLERS:
        raise ConfigError(
            source, "preset.controller", f"unknown controller {controller!r}; known: {', '.join(CONTROLLERS)}"
        )
    table = dict(data.get("scenario", {}))
    return Preset(table, scenario_from_table(table, source), controller, info)


def write_preset(
    path: str | Path, table: Mapping[str, Any], controller: str, info: Mapping[str, Any]
) -> Path:
    """Write a preset file; ``info`` goes to ``[preset]`` beside the controller."""
    path = Path(path)
    scenario_from_table(table, str(path))  # refuse to write what could not be read back
    lines = ["# afsmc preset: scenario fields for `afsmc run --preset FILE` (written by `afsmc tune`).", ""]
    lines += ["[preset]", f"controller = {_toml(controller)}"]
    lines += [f"{k} = {_toml(v)}" for k, v in info.items() if k in PRESET_KEYS and k != "controller"]
    lines += ["", "[scenario]"]
    lines += [f"{k} = {_toml(v)}" for k, v in table.items()]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def _toml(value: Any) -> str:
    """A TOML literal for a string, number, boolean, list or inline table."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return (
            repr(value)
            if math.isfinite(value)
            else ("nan" if math.isnan(value) else f"{'-' if value < 0 else ''}inf")
        )
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {value!r} as TOML")
