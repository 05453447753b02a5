"""The report's section on realistic control loops: a 1 kHz board with an encoder, noise and a delay.

Each loop runs beside the exact-state loop at the same rate, on the planar arm (both paper
scenarios) and on ur5 and panda (tracking, designed gains, effort limits on), so that the
ratios say what the sensor and the delay cost and nothing else.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afsmc.analysis.metrics import Metrics, compute_metrics
from afsmc.core.markdown import markdown_table
from afsmc.design.scenario import Scenario
from afsmc.experiments.comparison import Progress, number_text, numbers_text
from afsmc.experiments.runner import run_scenario
from afsmc.model.digital_loop import ESTIMATED_VELOCITY, OBSERVED_VELOCITY, TYPICAL, DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Control period of the realistic runs [s] (1 kHz).
CONTROL_DT = 1e-3
#: The loops compared with the exact state at the same rate, by label.
LOOPS: dict[str, DigitalLoop] = {
    "q̇ measured (σ 1e-3 rad/s)": TYPICAL,
    "q̇ by filtered difference": ESTIMATED_VELOCITY,
    "q̇ by observer, delay predicted": OBSERVED_VELOCITY,
}
#: Controllers of the realistic tables.
CONTROLLERS = ("smc", "fsmc", "afsmc")
#: The project's requirement for FSMC and AFSMC on the observer loop: IAE and chattering at most
#: these multiples of the exact-state loop's, on every joint.
IAE_LIMIT, CHATTERING_LIMIT = 3.0, 5.0
#: The loop the requirement is stated for (the best estimator).
REQUIRED_LOOP = "q̇ by observer, delay predicted"
#: Why a run of this section is shown although it may lose tracking: SMC's relay at 1 kHz,
#: and the estimator that the observer improves on.
RELAY_AT_1_KHZ = "a relay needs a faster loop than 1 kHz"
MAY_LOSE = {"q̇ by filtered difference": "a filtered difference lags; the observer is the remedy"}


def expected_loss(controller: str, loop_label: str | None) -> str:
    """Why ``controller`` on the loop ``loop_label`` (``None``: exact state) may lose tracking, or ``""``."""
    if controller == "smc":
        return RELAY_AT_1_KHZ
    return MAY_LOSE.get(loop_label or "", "")


@dataclass(frozen=True)
class LoopComparison:
    """One robot and scenario: each controller's metrics on the exact loop and on each loop.

    Attributes:
        label: What ran, e.g. ``"planar_3dof, tracking"``.
        exact: Controller → metrics with the exact state at 1 kHz.
        loops: Loop label → controller → (metrics, status).
    """

    label: str
    exact: dict[str, Metrics]
    loops: dict[str, dict[str, tuple[Metrics, str]]]


def compare_loops(
    label: str,
    scenario: Scenario,
    robot: RobotModel,
    dt: float = 1e-4,
    loops: dict[str, DigitalLoop] | None = None,
    controllers: Sequence[str] = CONTROLLERS,
    progress: Progress | None = None,
) -> LoopComparison:
    """Run each controller with the exact state and on each loop, all at 1 kHz."""
    loops = LOOPS if loops is None else loops

    def run(name: str, loop_label: str | None) -> SimulationResult:
        loop = None if loop_label is None else loops[loop_label]
        result = run_scenario(scenario, name, robot, dt=dt, control_dt=CONTROL_DT, digital_loop=loop)
        if expected_loss(name, loop_label):
            result.info["expected_loss"] = expected_loss(name, loop_label)
        if progress is not None:
            progress(f"{label}, {loop_label or 'exact state'}: {name}", result)
        return result

    exact = {c: compute_metrics(run(c, None)) for c in controllers}
    measured: dict[str, dict[str, tuple[Metrics, str]]] = {}
    for loop_label in loops:
        measured[loop_label] = {}
        for c in controllers:
            result = run(c, loop_label)
            measured[loop_label][c] = (compute_metrics(result), result.status)
    return LoopComparison(label, exact, measured)


def format_loops(comparison: LoopComparison) -> str:
    """A Markdown table of IAE and chattering per joint relative to the exact state, and the status."""
    head = ["controller", "loop", "status", "IAE / exact, per joint", "chattering / exact, per joint"]
    head.append("max IAE ratio, max chattering ratio")
    rows = []
    for c, base in comparison.exact.items():
        for loop_label, runs in comparison.loops.items():
            m, status = runs[c]
            iae, chat = m.iae / base.iae, m.chattering / base.chattering
            largest = f"{number_text(float(np.max(iae)), '.3g')}, {number_text(float(np.max(chat)), '.3g')}"
            rows.append([c.upper(), loop_label, status, numbers_text(iae), numbers_text(chat), largest])
    return "\n".join(markdown_table(head, rows))


def section(
    comparisons: Sequence[LoopComparison], dt: float, loops: dict[str, DigitalLoop] | None = None
) -> list[str]:
    """The report's Markdown section on the realistic loops (``loops``: those of :data:`LOOPS`)."""
    described = "; ".join(f"{label}: {loop.describe()}" for label, loop in (loops or LOOPS).items())
    lines = [
        "## The controllers on realistic control loops",
        "",
        f"Each run is sampled at {1 / CONTROL_DT:g} Hz (sample and hold, physics step {dt:g} s) and "
        f"compared with the same 1 kHz loop given the exact state. The loops: {described}. "
        "The design knows the loop: it sizes S, Ṡ and the estimator for its delay and noise "
        f"(docs/decisions.md). Ratios are per joint; the project's requirement for FSMC and AFSMC "
        f"on the observer loop is IAE at most {IAE_LIMIT:g} times and chattering at most "
        f"{CHATTERING_LIMIT:g} times the exact-state loop's. SMC's relay and the filtered "
        "difference are shown for comparison: they may lose tracking at 1 kHz. AFSMC runs the "
        "scenario's supervisor (Table 2 in the report; the frontier section has the frontier "
        "supervisor on this loop).",
        "",
    ]
    for comparison in comparisons:
        lines += [f"### {comparison.label}", "", format_loops(comparison), ""]
    return lines


def requirement_holds(comparison: LoopComparison, controller: str) -> bool | None:
    """Whether ``controller`` meets the requirement on :data:`REQUIRED_LOOP` (``None``: it did not run)."""
    runs = comparison.loops.get(REQUIRED_LOOP)
    if runs is None or controller not in runs:
        return None
    metrics, status = runs[controller]
    base = comparison.exact[controller]
    with np.errstate(all="ignore"):
        iae, chattering = metrics.iae / base.iae, metrics.chattering / base.chattering
    return bool(status == "ok" and np.all(iae <= IAE_LIMIT) and np.all(chattering <= CHATTERING_LIMIT))
