"""The ``[loop]`` table of campaign and preset files: the controller board the runs are designed for.

Its keys are the fields of :class:`~afsmc.model.digital_loop.DigitalLoop`, the same as the
CLI's loop flags (``noise_q``, ``quantization``, ``delay``, ``velocity``, ...)::

    [loop]
    noise_q = 1e-5
    quantization = 9.587e-5
    delay = 1
    velocity = "observer"
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any

from afsmc.experiments.campaign.toml_files import check_keys, reading
from afsmc.model.digital_loop import DigitalLoop

#: Keys of the ``[loop]`` table.
LOOP_KEYS = tuple(f.name for f in fields(DigitalLoop))


def loop_from_table(values: Mapping[str, Any], source: str) -> DigitalLoop | None:
    """The digital loop a ``[loop]`` table describes; ``None`` for an empty or ideal one.

    Raises:
        ConfigError: An unknown key or an invalid value, named ``loop.KEY``.
    """
    check_keys(source, "loop", values, LOOP_KEYS)
    given: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}
    with reading(source, "loop"):
        loop = DigitalLoop(**given)
    return None if loop.is_ideal else loop
