"""A small fuzzy-logic engine in pure numpy; it knows nothing of robots."""

from afsmc.fuzzy.partition import TriangularPartition
from afsmc.fuzzy.presets import (
    GAIN_TERMS,
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    SUPERVISOR_TABLE,
    reaching_law,
    supervisor,
)
from afsmc.fuzzy.rule_table import RuleTable
from afsmc.fuzzy.system import FuzzySystem

__all__ = [
    "GAIN_TERMS",
    "REACHING_LAW_TABLE",
    "SIGNED_TERMS",
    "SUPERVISOR_TABLE",
    "FuzzySystem",
    "RuleTable",
    "TriangularPartition",
    "reaching_law",
    "supervisor",
]
