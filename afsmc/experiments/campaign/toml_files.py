"""TOML files of campaigns and presets: reading, key checks, and the one place field errors become
:class:`~afsmc.experiments.campaign.errors.ConfigError`.

The value types (:class:`~afsmc.design.scenario.Scenario`, the settings of
:mod:`~afsmc.experiments.campaign.settings`, the distributions) validate themselves; a reader
maps a table's keys to their fields inside :func:`reading`, which names the dotted key of
whatever was refused.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.experiments.campaign.errors import ConfigError, UnknownKeyError

T = TypeVar("T")

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file.

    Raises:
        ConfigError: The file is missing, is not UTF-8 text, or is not valid TOML.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(str(path), "", "a folder, not a TOML file" if path.is_dir() else "no such file")
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except UnicodeDecodeError as exc:
        raise ConfigError(str(path), "", f"not UTF-8 text (byte {exc.start})") from exc
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(str(path), "", f"not valid TOML ({exc})") from exc


def load_file(path: str | Path, parse: Callable[[dict[str, Any], str, Path, str], T]) -> T:
    """``parse(data, source, folder, stem)`` of a TOML file: relative paths in it are relative to its folder.

    Raises:
        ConfigError: The file is missing, is not UTF-8 text, or is not valid TOML (and what
            ``parse`` raises).
    """
    path = Path(path)
    return parse(read_toml(path), str(path), path.resolve().parent, path.stem)


def check_keys(source: str, table: str, data: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    """Raise :class:`UnknownKeyError` naming the first key of ``data`` not in ``allowed``."""
    for key in data:
        if key not in allowed:
            raise UnknownKeyError(source, table, key, allowed)


def table(source: str, data: Mapping[str, Any], key: str) -> dict[str, Any]:
    """The sub-table ``data[key]`` (empty when absent)."""
    value = data.get(key, {})
    if not isinstance(value, Mapping):
        raise ConfigError(source, key, f"must be a table; got {value!r}")
    return dict(value)


def name_list(
    source: str, where: str, what: str, value: Any, known: tuple[str, ...] | None
) -> tuple[str, ...]:
    """A non-empty list of distinct names (each one of ``known`` when given) as a tuple.

    Raises:
        ConfigError: Naming ``where``: not a list, empty, a repeat, or a name that is not a
            non-empty string of ``known``.
    """
    if not isinstance(value, list) or not value or len(set(map(str, value))) != len(value):
        raise ConfigError(source, where, f"must be a non-empty list without repeats; got {value!r}")
    for v in value:
        if not isinstance(v, str) or not v or (known is not None and v not in known):
            hint = "" if known is None else f"; known: {', '.join(known)}"
            raise ConfigError(source, where, f"unknown {what} {v!r}{hint}")
    return tuple(value)


@contextmanager
def reading(source: str, prefix: str, keys: Mapping[str, str] | None = None) -> Iterator[None]:
    """Turn a field error raised inside into a :class:`ConfigError` naming ``prefix.field``; with
    ``keys``, only a field it names, as the key it maps it to (the others pass unchanged)."""
    try:
        yield
    except (InvalidParameterError, UnknownNameError) as exc:
        if keys is not None and exc.field not in keys:
            raise
        key = _key(prefix, exc.field) if keys is None else keys[exc.field]
        if isinstance(exc, UnknownNameError):
            message = f"unknown {exc.field} {exc.value!r}; known: {', '.join(exc.known)}"
        else:
            message = f"must be {exc.expected}; got {exc.value!r}"
        raise ConfigError(source, key, message) from exc


def _key(prefix: str, field: str) -> str:
    """``prefix.field``, without repeating the part of the prefix the field already carries."""
    if not prefix or field == prefix or field.startswith(f"{prefix}."):
        return field
    parent, _, last = prefix.rpartition(".")
    if field == last or field.startswith(f"{last}."):
        return f"{parent}.{field}" if parent else field
    return f"{prefix}.{field}"


def toml_literal(value: Any) -> str:
    """A TOML literal for a string, finite number, boolean, list or inline table."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"cannot write the non-finite number {value!r} to a preset")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{k} = {toml_literal(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {value!r} as TOML")
