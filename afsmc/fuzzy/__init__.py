"""A fuzzy-logic engine in pure numpy; it knows nothing of robots.

The general engine, one concept per module:

* Sets: :mod:`~afsmc.fuzzy.membership` (MATLAB's type-1 vocabulary: trimf, trapmf, linzmf,
  linsmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf),
  :class:`Variable`, :func:`uniform_partition`, :func:`automf`.
* Rules: :class:`Rule` (any number of inputs, weights, OR, NOT), :class:`RuleBase`;
  :class:`Operators`; :class:`Fuzzifier` (the input side).
* Systems: :class:`MamdaniSystem` (exact centroid, bisector, mom, som, lom, center-average)
  and :class:`SugenoSystem` (wtaver, wtsum), on one base (:mod:`~afsmc.fuzzy.rule_system`);
  ``system.explain(x)`` says why (:mod:`~afsmc.fuzzy.explain`).
* Files: :func:`read_fis`, :func:`write_fis` (:mod:`~afsmc.fuzzy.fis`: MATLAB's .fis format,
  read with readfis's tolerance).
* Plots: :mod:`afsmc.fuzzy.plotting` (imported on demand; needs matplotlib).

The paper's two systems, compiled for the controllers' hot path, in :mod:`afsmc.fuzzy.paper`:
:class:`FuzzySystem` (:class:`TriangularPartition` inputs, a :class:`RuleTable`),
:func:`reaching_law`, :func:`supervisor`, :data:`PAPER_SYSTEMS`; and the supervisor designed
for the fixed-gain frontier, :func:`frontier_supervisor` (:mod:`~afsmc.fuzzy.frontier_supervisor`).
"""

from afsmc.fuzzy.explain import Explanation
from afsmc.fuzzy.fis import FisWarning, format_fis, parse_fis, read_fis, write_fis
from afsmc.fuzzy.frontier_supervisor import CHATTERING_TERMS, FRONTIER_SUPERVISOR_TABLE, frontier_supervisor
from afsmc.fuzzy.fuzzification import Fuzzifier
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.membership import (
    MEMBERSHIP_TYPES,
    DifferenceSigmoid,
    Gaussian,
    Gaussian2,
    GeneralizedBell,
    LinearS,
    LinearZ,
    MembershipFunction,
    PiCurve,
    ProductSigmoid,
    SCurve,
    Sigmoid,
    Trapezoidal,
    Triangular,
    ZCurve,
    membership_function,
)
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.paper import (
    GAIN_TERMS,
    PAPER_SYSTEMS,
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    SUPERVISOR_TABLE,
    FuzzySystem,
    RuleTable,
    TriangularPartition,
    TwoInputSystem,
    paper_system,
    reaching_law,
    supervisor,
)
from afsmc.fuzzy.partition import automf, uniform_partition
from afsmc.fuzzy.rule_system import NoRuleFiredWarning
from afsmc.fuzzy.rules import Rule, RuleBase
from afsmc.fuzzy.sugeno import Linear, SugenoOutput, SugenoSystem
from afsmc.fuzzy.variable import Variable

__all__ = [
    "CHATTERING_TERMS",
    "FRONTIER_SUPERVISOR_TABLE",
    "GAIN_TERMS",
    "MEMBERSHIP_TYPES",
    "PAPER_SYSTEMS",
    "REACHING_LAW_TABLE",
    "SIGNED_TERMS",
    "SUPERVISOR_TABLE",
    "DifferenceSigmoid",
    "Explanation",
    "FisWarning",
    "Fuzzifier",
    "FuzzySystem",
    "Gaussian",
    "Gaussian2",
    "GeneralizedBell",
    "Linear",
    "LinearS",
    "LinearZ",
    "MamdaniSystem",
    "MembershipFunction",
    "NoRuleFiredWarning",
    "Operators",
    "PiCurve",
    "ProductSigmoid",
    "Rule",
    "RuleBase",
    "RuleTable",
    "SCurve",
    "Sigmoid",
    "SugenoOutput",
    "SugenoSystem",
    "Trapezoidal",
    "Triangular",
    "TriangularPartition",
    "TwoInputSystem",
    "Variable",
    "ZCurve",
    "automf",
    "format_fis",
    "frontier_supervisor",
    "membership_function",
    "paper_system",
    "parse_fis",
    "reaching_law",
    "read_fis",
    "supervisor",
    "uniform_partition",
    "write_fis",
]
