"""The fixed-gain frontier, the yardstick of every claim about the supervisor.

* :mod:`~afsmc.experiments.frontier.runs`: the settings, FSMC at fixed gains across the
  supervisor's range, AFSMC with each supervisor and FSMC at its mean gain.
* :mod:`~afsmc.experiments.frontier.geometry`: where a point lies against the fixed gains.
* :mod:`~afsmc.experiments.frontier.report`: verdicts, tables, figures, the report's section.
"""

from afsmc.experiments.frontier.geometry import dominated, frontier_edge, frontier_iae, margins, outside
from afsmc.experiments.frontier.report import Verdict, findings, frontier_section, plot_frontier, verdict
from afsmc.experiments.frontier.runs import (
    SETTINGS,
    SWEEP_POINTS,
    Frontier,
    FrontierPoint,
    FrontierSetting,
    run_frontier,
    sweep_gains,
)

__all__ = [
    "SETTINGS",
    "SWEEP_POINTS",
    "Frontier",
    "FrontierPoint",
    "FrontierSetting",
    "Verdict",
    "dominated",
    "findings",
    "frontier_edge",
    "frontier_iae",
    "frontier_section",
    "margins",
    "outside",
    "plot_frontier",
    "run_frontier",
    "sweep_gains",
    "verdict",
]
