"""The paper's two fuzzy systems: the FSMC reaching law (Table 1) and the gain supervisor (Table 2)."""

from __future__ import annotations

from collections.abc import Callable

from afsmc.core.exceptions import UnknownNameError
from afsmc.fuzzy.paper.grid import FuzzySystem
from afsmc.fuzzy.paper.partition import TriangularPartition
from afsmc.fuzzy.paper.rule_table import RuleTable

#: Input and output terms of the reaching law and the supervisor's inputs.
SIGNED_TERMS = ("NB", "NM", "NS", "Z", "PS", "PM", "PB")
#: Output terms of the supervisor, from the smallest gain to the largest.
GAIN_TERMS = ("VVS", "VS", "S", "M", "B", "VB", "VVB")

#: Table 1: rows ṡ (NB..PB), columns s (NB..PB), entries u_f.
REACHING_LAW_TABLE = RuleTable(
    (
        ("NB", "NB", "NB", "NB", "NM", "NS", "Z"),
        ("NB", "NB", "NB", "NM", "NS", "Z", "PS"),
        ("NB", "NB", "NM", "NS", "Z", "PS", "PM"),
        ("NB", "NM", "NS", "Z", "PS", "PM", "PB"),
        ("NM", "NS", "Z", "PS", "PM", "PB", "PB"),
        ("NS", "Z", "PS", "PM", "PB", "PB", "PB"),
        ("Z", "PS", "PM", "PB", "PB", "PB", "PB"),
    )
)

#: Table 2: rows ė (NB..PB), columns e (NB..PB), entries K_f.
SUPERVISOR_TABLE = RuleTable(
    (
        ("M", "S", "VS", "VVS", "VS", "S", "M"),
        ("B", "M", "S", "VS", "S", "M", "B"),
        ("VB", "B", "M", "S", "M", "B", "VB"),
        ("VVB", "VB", "B", "M", "B", "VB", "VVB"),
        ("VB", "B", "M", "S", "M", "B", "VB"),
        ("B", "M", "S", "VS", "S", "M", "B"),
        ("M", "S", "VS", "VVS", "VS", "S", "M"),
    )
)


def reaching_law() -> FuzzySystem:
    """FSMC(s_n, ṡ_n) of eq. 12 on normalized inputs in [-1, 1], output u_f in [-1, 1]."""
    return FuzzySystem(
        name="reaching",
        x=TriangularPartition("s", -1.0, 1.0, SIGNED_TERMS),
        y=TriangularPartition("s_dot", -1.0, 1.0, SIGNED_TERMS),
        output=TriangularPartition("u_f", -1.0, 1.0, SIGNED_TERMS),
        rules=REACHING_LAW_TABLE,
    )


def supervisor(
    error_range: float = 0.01,
    gain_low: float = 4000.0,
    gain_high: float = 7500.0,
    *,
    rate_range: float | None = None,
) -> FuzzySystem:
    """The supervisory system of section V: (e [rad], ė [rad/s]) to K_f [N·m].

    Args:
        error_range: Half-width r of the e universe, from -r to r [rad] (paper: 0.01).
        gain_low: Smallest gain, centre of VVS [N·m] (paper: 4000).
        gain_high: Largest gain, centre of VVB [N·m] (paper: 7500).
        rate_range: Half-width of the ė universe [rad/s]; None: the same number as
            ``error_range`` (the paper's choice).

    Raises:
        InvalidParameterError: A range that is not positive and finite (field
            ``e.universe`` or ``e_dot.universe``), or ``gain_high <= gain_low``.
    """
    rate = error_range if rate_range is None else rate_range
    return FuzzySystem(
        name="supervisor",
        x=TriangularPartition("e", -error_range, error_range, SIGNED_TERMS),
        y=TriangularPartition("e_dot", -rate, rate, SIGNED_TERMS),
        output=TriangularPartition("K_f", gain_low, gain_high, GAIN_TERMS),
        rules=SUPERVISOR_TABLE,
    )


#: The paper's two systems by name, each built with the paper's parameters.
PAPER_SYSTEMS: dict[str, Callable[[], FuzzySystem]] = {"reaching": reaching_law, "supervisor": supervisor}


def paper_system(name: str) -> FuzzySystem:
    """One of the paper's systems by name (``"reaching"`` or ``"supervisor"``), with its parameters.

    Raises:
        UnknownNameError: Not one of :data:`PAPER_SYSTEMS`.
    """
    try:
        return PAPER_SYSTEMS[name]()
    except KeyError:
        raise UnknownNameError("paper's fuzzy system", name, tuple(PAPER_SYSTEMS)) from None
