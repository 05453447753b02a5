"""Which scenario fields each controller and each design mode reads: one table, checked in one place.

A field that none of a command's controllers reads, or that its design mode does not read,
would change nothing; it is refused, naming it and why, instead of being ignored. Two fields
that would set the same quantity are refused together. ``tests/test_applicability.py``
checks the table against runs both ways: each field changes the runs of the controllers it
lists, and of no other. ``docs/cli.md`` shows it
(:mod:`afsmc.cli.option_table`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields

from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.scenario import Scenario
from afsmc.design.targets import DesignTargets

#: Every controller, by its name in :data:`afsmc.experiments.runner.CONTROLLERS`.
CONTROLLERS = ("ctc", "smc", "smc-bl", "fsmc", "afsmc", "smc-sta", "smc-dob")
#: The design modes, as :func:`afsmc.design.conditions.design_mode` resolves them.
DESIGNS = ("paper", "derived")
#: The controllers whose law works within the layer S of the design's normalization.
LAYERED = ("smc-bl", "fsmc", "afsmc", "smc-dob")


@dataclass(frozen=True)
class Use:
    """Who reads one scenario field.

    Attributes:
        sets: What the field sets (for messages and the docs).
        controllers: The controllers whose runs it changes.
        designs: The design modes that read it.
    """

    sets: str
    controllers: tuple[str, ...] = CONTROLLERS
    designs: tuple[str, ...] = DESIGNS


#: The fields whose reach is limited, by their Scenario name (``targets.X``: a design target).
#: A field not listed here reaches every controller in every design mode.
FIELD_USE: dict[str, Use] = {
    "k_r": Use("the switching gain K_r", ("smc", "smc-bl", "smc-dob")),
    "k_f": Use("FSMC's fixed gain K_f", ("fsmc",)),
    "kf_range": Use(
        "the supervisor's range [K_low, K_high] (derived: also K_r = K_low, K_f and the layer S)",
        ("smc", *LAYERED),
    ),
    "error_scale": Use("the supervisor's input scale E", ("afsmc",)),
    "error_rate_scale": Use("the supervisor's input scale Ė", ("afsmc",)),
    "supervisor_scale": Use("where the supervisor's input scales come from", ("afsmc",)),
    "loop_gain": Use(
        "the per-period loop gain ρ: the layer S, and computed torque's rate ω = ρ/T", ("ctc", *LAYERED)
    ),
    "rate_loop_gain": Use("the gain ρ_ṡ of the fuzzy laws' ṡ input", ("fsmc", "afsmc")),
    "rate_filter_time": Use("the filter of the fuzzy laws' ṡ input", ("fsmc", "afsmc")),
    "targets.bandwidth": Use("the surface bandwidth λ the derived design sizes for", designs=("derived",)),
    **{
        f"targets.{name}": Use("the motion fitted to the actuators", designs=("derived",))
        for name in ("motion_torque_fraction", "motion_speed_fraction")
    },
    **{
        f"targets.{name}": Use("the derived plant friction and disturbance", designs=("derived",))
        for name in ("disturbance_fraction", "friction_fraction", "disturbance_acceleration")
    },
}
#: Fields that set the same quantity: (field, the other, why they cannot both be given).
CONFLICTS: tuple[tuple[str, str, str], ...] = (
    ("targets.bandwidth", "kp", "K_p sets the bandwidth λ = K_p/(2 K_d)"),
    ("supervisor_scale", "error_scale", "a given E replaces the scales it chooses"),
)

#: Fields read only at one value of another: (field, the other, its value, why).
REQUIRES: tuple[tuple[str, str, str, str], ...] = (
    (
        "error_rate_scale",
        "supervisor",
        "paper",
        "only Table 2 reads ė; the frontier supervisor reads e and the chattering of u_r",
    ),
)

Name = Callable[[str], str]


def given(scenario: Scenario) -> dict[str, object]:
    """The fields of :data:`FIELD_USE` and :data:`CONFLICTS` that ``scenario`` sets, with their values.

    A field is set when it differs from its default (``None`` for a gain, ``"derived"``
    for ``supervisor_scale``, the default target).
    """
    defaults = DesignTargets()
    values: dict[str, object] = {
        **{f.name: getattr(scenario, f.name) for f in fields(scenario) if f.name in _CHECKED},
        **{
            f"targets.{f.name}": getattr(scenario.targets, f.name)
            for f in fields(defaults)
            if getattr(scenario.targets, f.name) != getattr(defaults, f.name)
        },
    }
    unset = {"supervisor_scale": "derived"}
    return {k: v for k, v in values.items() if v is not None and unset.get(k) != v}


def check_controllers(scenario: Scenario, controllers: Sequence[str], name: Name = str) -> None:
    """Refuse a field that none of ``controllers`` reads.

    Args:
        scenario: The scenario as the user gave it.
        controllers: The controllers the command runs or designs for.
        name: How the message names a field (a flag, a dotted TOML key).

    Raises:
        InvalidParameterError: Naming the first such field, what it sets and who reads it.
    """
    check_fields(given(scenario), controllers, name)


def check_fields(values: Mapping[str, object], controllers: Sequence[str], name: Name = str) -> None:
    """Refuse a field of ``values`` (field → value) that none of ``controllers`` reads.

    Raises:
        InvalidParameterError: Naming the first such field, what it sets and who reads it.
    """
    for field, value in values.items():
        use = FIELD_USE.get(field)
        if use is not None and not set(controllers) & set(use.controllers):
            raise InvalidParameterError(
                name(field),
                value,
                f"left out with {_controllers(controllers)}: it sets {use.sets}, "
                f"which only {', '.join(use.controllers)} use{'s' if len(use.controllers) == 1 else ''}",
            )


def check_design(scenario: Scenario, mode: str, name: Name = str) -> None:
    """Refuse a field the ``mode`` design does not read, two fields that set the same quantity, and a
    field read only at another's value it does not have.

    Raises:
        InvalidParameterError: Naming the first such field and why.
    """
    values = given(scenario)
    for field, value in values.items():
        use = FIELD_USE.get(field)
        if use is not None and mode not in use.designs:
            raise InvalidParameterError(
                name(field),
                value,
                f"left out with the {mode} design: it sets {use.sets} "
                f"(give design {' or '.join(repr(d) for d in use.designs)})",
            )
    for field, other, why in CONFLICTS:
        if field in values and other in values:
            raise InvalidParameterError(name(field), values[field], f"left out with {name(other)} ({why})")
    for field, other, needed, why in REQUIRES:
        if field in values and getattr(scenario, other) != needed:
            raise InvalidParameterError(
                name(field), values[field], f"left out unless {name(other)} is {needed!r} ({why})"
            )


def _controllers(controllers: Sequence[str]) -> str:
    names = ", ".join(controllers)
    return f"controller {names}" if len(controllers) == 1 else f"controllers {names}"


#: Scenario fields :func:`given` looks at.
_CHECKED = {name for name in (*FIELD_USE, *(f for c in CONFLICTS for f in c[:2])) if "." not in name}
