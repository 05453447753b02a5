"""The paper's two fuzzy systems, compiled on their grid of input cells for the controllers' hot path.

* :mod:`~afsmc.fuzzy.paper.partition`: :class:`TriangularPartition`, uniform triangles.
* :mod:`~afsmc.fuzzy.paper.rule_table`: :class:`RuleTable`, a matrix of output labels.
* :mod:`~afsmc.fuzzy.paper.grid`: :class:`FuzzySystem`, both compiled into the corners of each
  cell (min inference, center-average), and :class:`TwoInputSystem`, what the controllers need.
* :mod:`~afsmc.fuzzy.paper.systems`: Tables 1 and 2, :func:`reaching_law`, :func:`supervisor`.

Each converts to the general engine (:meth:`FuzzySystem.to_mamdani`, ``to_sugeno``), which
it imports; the general engine never imports this package.
"""

from afsmc.fuzzy.paper.grid import FuzzySystem, TwoInputSystem
from afsmc.fuzzy.paper.partition import TriangularPartition
from afsmc.fuzzy.paper.rule_table import RuleTable
from afsmc.fuzzy.paper.systems import (
    GAIN_TERMS,
    PAPER_SYSTEMS,
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    SUPERVISOR_TABLE,
    paper_system,
    reaching_law,
    supervisor,
)

__all__ = [
    "GAIN_TERMS",
    "PAPER_SYSTEMS",
    "REACHING_LAW_TABLE",
    "SIGNED_TERMS",
    "SUPERVISOR_TABLE",
    "FuzzySystem",
    "RuleTable",
    "TriangularPartition",
    "TwoInputSystem",
    "paper_system",
    "reaching_law",
    "supervisor",
]
