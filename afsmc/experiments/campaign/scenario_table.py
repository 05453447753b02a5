"""A scenario as a TOML table: a paper scenario as ``base`` and the fields it changes.

::

    [scenario]
    base = "tracking"
    duration = 1.0          # [s]
    kp = 300.0
    kf_range = [4000.0, 7500.0]   # [N·m]
    kd = [20.0, 20.0, 15.0] # gains: one number, or one per joint
    mismatch = { mass_scale = 1.0, payload = 0.5 }   # payload [kg]
    grasp = { share = 0.15, pick = 3.0, place = 9.0 } # a payload picked up and put down [s]
    friction = false        # no friction
    targets = { disturbance_fraction = 0.1 }   # what the design sizes against
    uncertainty = { payload_share = [0.0, 0.2] }  # the set the certificate covers

The same table is the ``[scenario]`` of a campaign config and of a preset file. The table
is mapped to :class:`~afsmc.design.scenario.Scenario` fields here; the scenario validates
them, and :func:`~afsmc.experiments.campaign.toml_files.reading` names the key it refused.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any

from afsmc.design.paper import SCENARIOS
from afsmc.design.scenario import Scenario
from afsmc.design.targets import DesignTargets
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.toml_files import check_keys, reading
from afsmc.model.actuators import Actuators
from afsmc.model.grasp import Grasp
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.model.uncertainty_set import UncertaintySet

#: Sub-tables: the type each builds and its keys; ``false`` switches friction, disturbance or a
#: grasp off.
SUBTABLES: dict[str, tuple[type, tuple[str, ...]]] = {
    "friction": (Friction, ("viscous", "coulomb", "scale")),
    "disturbance": (PaperDisturbance, ("scale", "peak")),
    "mismatch": (ModelMismatch, ("mass_scale", "payload", "payload_frame", "inertia_scale")),
    "grasp": (Grasp, ("share", "mass", "pick", "place", "frame", "density")),
    "targets": (DesignTargets, tuple(f.name for f in fields(DesignTargets))),
    "uncertainty": (UncertaintySet, tuple(f.name for f in fields(UncertaintySet))),
    "actuators": (Actuators, ("lag", "noise", "seed")),
}
#: Scenario fields a table may set directly (lists become per-joint tuples).
FIELDS = (
    "duration",
    "start",
    "design",
    "kp",
    "ki",
    "kd",
    "k_r",
    "k_f",
    "kf_range",
    "error_scale",
    "error_rate_scale",
    "supervisor_scale",
    "supervisor",
    "loop_gain",
    "rate_loop_gain",
    "rate_filter_time",
    "torque_limits",
)
#: Every key a scenario table accepts.
SCENARIO_KEYS = ("base", *FIELDS, *SUBTABLES)


def with_uncertainty(source: str, scenario: Mapping[str, Any], uncertainty: Any) -> dict[str, Any]:
    """A file's ``[scenario]`` table with its top-level ``[uncertainty]`` table moved in.

    Raises:
        ConfigError: Both tables give the set.
    """
    table = dict(scenario)
    if uncertainty is None:
        return table
    if "uncertainty" in table:
        raise ConfigError(
            source, "uncertainty", "is given twice: as [uncertainty] and as scenario.uncertainty"
        )
    _subtable(source, "uncertainty", uncertainty, *SUBTABLES["uncertainty"])  # named as the file has it
    table["uncertainty"] = uncertainty
    return table


def scenario_from_table(
    table: Mapping[str, Any], source: str = "<dict>", prefix: str = "scenario"
) -> Scenario:
    """The scenario a table describes: its ``base`` paper scenario with the fields it sets.

    Raises:
        ConfigError: Unknown keys, an unknown base, or values the scenario refuses.
    """
    check_keys(source, prefix, table, SCENARIO_KEYS)
    base = table.get("base", "tracking")
    if base not in SCENARIOS:
        raise ConfigError(
            source, f"{prefix}.base", f"unknown scenario {base!r}; known: {', '.join(SCENARIOS)}"
        )
    changes = {k: tuple(v) if isinstance(v, list) else v for k, v in table.items() if k in FIELDS}
    for key, (kind, keys) in SUBTABLES.items():
        if key in table:
            changes[key] = _subtable(source, f"{prefix}.{key}", table[key], kind, keys)
    with reading(source, prefix):
        return SCENARIOS[base].with_changes(**changes)


def _subtable(source: str, where: str, value: Any, kind: type, keys: tuple[str, ...]) -> Any:
    if value is False and kind in (Friction, PaperDisturbance, Grasp):
        return None
    if not isinstance(value, Mapping):
        hint = "a table or false" if kind in (Friction, PaperDisturbance, Grasp) else "a table"
        raise ConfigError(source, where, f"must be {hint}; got {value!r}")
    check_keys(source, where, value, keys)
    with reading(source, where):
        return kind(**{k: tuple(v) if isinstance(v, list) else v for k, v in value.items()})
