"""A fuzzy-logic engine in pure numpy; it knows nothing of robots.

* Sets: :mod:`~afsmc.fuzzy.membership` (trimf, trapmf, gaussmf, gbellmf, sigmf),
  :class:`Variable`, :func:`uniform_partition`, :func:`automf`.
* Rules: :class:`Rule` (any number of inputs, weights), :class:`RuleTable` (a label matrix).
* Systems: :class:`MamdaniSystem` (exact centroid, bisector, mom, som, lom, center-average),
  :class:`SugenoSystem` (wtaver, wtsum), and :class:`FuzzySystem`, the paper's compiled
  two-input form that the controllers call every step.
* Files: :func:`read_fis`, :func:`write_fis` (MATLAB's .fis format).
* Plots: :mod:`afsmc.fuzzy.plotting` (imported on demand; needs matplotlib).
"""

from afsmc.fuzzy.fis import parse_fis, read_fis
from afsmc.fuzzy.fis_writer import format_fis, write_fis
from afsmc.fuzzy.fuzzification import Fuzzifier
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.membership import (
    MEMBERSHIP_TYPES,
    Gaussian,
    GeneralizedBell,
    MembershipFunction,
    Sigmoid,
    Trapezoidal,
    Triangular,
    membership_function,
)
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.partition import TriangularPartition, automf, uniform_partition
from afsmc.fuzzy.presets import (
    GAIN_TERMS,
    PRESETS,
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    SUPERVISOR_TABLE,
    preset,
    reaching_law,
    supervisor,
)
from afsmc.fuzzy.rule_table import RuleTable
from afsmc.fuzzy.rules import Rule, RuleBase
from afsmc.fuzzy.sugeno import Linear, SugenoOutput, SugenoSystem
from afsmc.fuzzy.system import FuzzySystem, TwoInputSystem
from afsmc.fuzzy.variable import Variable

__all__ = [
    "GAIN_TERMS",
    "MEMBERSHIP_TYPES",
    "PRESETS",
    "REACHING_LAW_TABLE",
    "SIGNED_TERMS",
    "SUPERVISOR_TABLE",
    "Fuzzifier",
    "FuzzySystem",
    "Gaussian",
    "GeneralizedBell",
    "Linear",
    "MamdaniSystem",
    "MembershipFunction",
    "Operators",
    "Rule",
    "RuleBase",
    "RuleTable",
    "Sigmoid",
    "SugenoOutput",
    "SugenoSystem",
    "Trapezoidal",
    "Triangular",
    "TriangularPartition",
    "TwoInputSystem",
    "Variable",
    "automf",
    "format_fis",
    "membership_function",
    "parse_fis",
    "preset",
    "reaching_law",
    "read_fis",
    "supervisor",
    "uniform_partition",
    "write_fis",
]
