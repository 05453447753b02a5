"""The supervisor designed for the fixed-gain frontier: the gain from the error and the chattering.

Table 2 of the paper sets K_f from (e, ė). This one keeps e and replaces ė by c, the
chattering of the reaching torque that the supervisor's own gains produce (the low-passed
rate of change |Δu_r|/h, normalized by its allowance). The rules say where a gain is worth
its cost: while the reaching torque is calm, more gain costs no chattering, so it is the
largest; when the torque chatters at its allowance and the error is small (a hold, a noisy
loop near the surface), the gain buys nothing and costs chattering, so it is the smallest;
a large error (reaching, a load change) takes the largest gain whatever it costs.

The table is the bilinear rule ``K = 1 − c (1 − |e|)`` on the nodes |e| ∈ {0, ⅓, ⅔, 1},
c ∈ {0, ⅓, ⅔, 1}, rounded to the seven gain terms (``docs/decisions.md`` derives it).
"""

from __future__ import annotations

from afsmc.fuzzy.paper.grid import FuzzySystem
from afsmc.fuzzy.paper.partition import TriangularPartition
from afsmc.fuzzy.paper.rule_table import RuleTable
from afsmc.fuzzy.paper.systems import GAIN_TERMS, SIGNED_TERMS

#: Terms of the chattering input, from calm to its allowance.
CHATTERING_TERMS = ("Z", "PS", "PM", "PB")

#: Rows c (Z..PB), columns e (NB..PB), entries the normalized gain K_f.
FRONTIER_SUPERVISOR_TABLE = RuleTable(
    (
        ("VVB", "VVB", "VVB", "VVB", "VVB", "VVB", "VVB"),
        ("VVB", "VB", "VB", "B", "VB", "VB", "VVB"),
        ("VVB", "VB", "M", "S", "M", "VB", "VVB"),
        ("VVB", "B", "S", "VVS", "S", "B", "VVB"),
    )
)


def frontier_supervisor() -> FuzzySystem:
    """The frontier supervisor on normalized inputs: e/E in [-1, 1], c/C in [0, 1], gain in [0, 1]."""
    return FuzzySystem(
        name="frontier supervisor",
        x=TriangularPartition("e", -1.0, 1.0, SIGNED_TERMS),
        y=TriangularPartition("chattering", 0.0, 1.0, CHATTERING_TERMS),
        output=TriangularPartition("K_f", 0.0, 1.0, GAIN_TERMS),
        rules=FRONTIER_SUPERVISOR_TABLE,
    )
