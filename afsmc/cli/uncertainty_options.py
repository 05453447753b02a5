"""``--uncertainty KEY=VALUE``: the uncertainty set a certificate covers, entry by entry.

Keys are the entries of :class:`~afsmc.model.uncertainty_set.UncertaintySet` (the same as the
``[uncertainty]`` table of campaign and preset files); a range is ``LOW,HIGH``, a largest value
one number::

    afsmc design --robot ur5 --uncertainty payload_share=0,0.2 --uncertainty mass_scale=0.8,1.2
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import fields
from typing import Any

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.model.uncertainty_set import UncertaintySet

#: Entries of the set, by name.
KEYS = tuple(f.name for f in fields(UncertaintySet))
#: Entries that are one largest value rather than a range.
SCALARS = ("noise_q", "noise_dq", "quantization", "delay", "actuator_lag")


def add_uncertainty_option(p: argparse.ArgumentParser) -> None:
    """Add ``--uncertainty KEY=VALUE`` (repeatable)."""
    p.add_argument(
        "--uncertainty",
        action="append",
        metavar="KEY=VALUE",
        help="an entry of the uncertainty set the certificate covers, e.g. payload_share=0,0.2 "
        f"(repeatable; keys: {', '.join(KEYS)}; default: payload up to 10 %% of the arm's mass, "
        "masses ±10 %%, friction and disturbance up to their stated bounds at any time)",
    )


def uncertainty_from_options(given: Sequence[str] | None, base: UncertaintySet) -> UncertaintySet:
    """``base`` with the entries of the ``--uncertainty`` options.

    Raises:
        InvalidParameterError: An option that is not ``KEY=VALUE`` or a value of the wrong form.
        UnknownNameError: A key that is not an entry of the set.
    """
    changes = uncertainty_entries(given)
    return base.with_changes(**changes) if changes else base


def uncertainty_entries(given: Sequence[str] | None) -> dict[str, Any]:
    """The entries the ``--uncertainty`` options give, as an ``[uncertainty]`` table would.

    Raises:
        InvalidParameterError: An option that is not ``KEY=VALUE`` or a value of the wrong form.
        UnknownNameError: A key that is not an entry of the set.
    """
    changes: dict[str, Any] = {}
    for option in given or ():
        key, sep, text = option.partition("=")
        key = key.strip()
        if not sep:
            raise InvalidParameterError("--uncertainty", option, "KEY=VALUE, e.g. payload_share=0,0.2")
        if key not in KEYS:
            raise UnknownNameError("--uncertainty key", key, KEYS)
        changes[key] = _value(key, text)
    return changes


def _value(key: str, text: str) -> Any:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise InvalidParameterError(f"--uncertainty {key}", text, "numbers: LOW,HIGH or one number") from None
    if key in SCALARS:
        if len(values) != 1:
            raise InvalidParameterError(f"--uncertainty {key}", text, "one number (the largest)")
        return int(values[0]) if key == "delay" and values[0].is_integer() else values[0]
    if len(values) != 2:
        raise InvalidParameterError(f"--uncertainty {key}", text, "LOW,HIGH")
    return tuple(values)
