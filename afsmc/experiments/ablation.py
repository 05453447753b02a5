"""Where AFSMC's advantage comes from: FSMC at fixed gains across the supervisor's range, beside AFSMC.

Every FSMC run uses the same design, hence the same normalization S, Ṡ, as AFSMC: only
K_f differs. The fixed gains are the ends of AFSMC's range, its middle and the design's
K_f; AFSMC runs with its input scales derived from the error bound and with the paper's
±0.01. The strongest simple baseline is FSMC at the top of the range, which the coupled
normalization keeps stable.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from afsmc.analysis.metrics import Metrics, compute_metrics
from afsmc.core.markdown import markdown_table
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import design
from afsmc.experiments.comparison import Progress, numbers_text
from afsmc.experiments.runner import run_scenario
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult


@dataclass(frozen=True)
class AblationRow:
    """One variant: its metrics, its mean gain per joint, and how its run ended.

    Attributes:
        label: What ran, e.g. ``"FSMC K_f = mid"``.
        controller: Controller name.
        metrics: Its indices.
        mean_gain: Mean K_f over the run, per joint [N·m].
        status: The run's status.
    """

    label: str
    controller: str
    metrics: Metrics
    mean_gain: np.ndarray
    status: str


@dataclass(frozen=True)
class Ablation:
    """The variants of one scenario, in the order they ran."""

    scenario: Scenario
    rows: tuple[AblationRow, ...]

    def row(self, label: str) -> AblationRow:
        """The variant with this label."""
        return next(r for r in self.rows if r.label == label)


def variants(
    scenario: Scenario, robot: RobotModel, control_dt: float, loop: DigitalLoop | None
) -> list[tuple[str, str, Scenario]]:
    """(label, controller, scenario) of each variant, FSMC's gains from the design of ``scenario``.

    A variant that is a run of ``scenario`` itself is ``scenario`` (the same object): FSMC at
    the design's K_f, and AFSMC with derived scales when the scenario derives them.
    """
    plan = design(robot, scenario, control_dt, loop)
    low, high = plan.kf_low, plan.kf_high
    fixed = [("K_low", low), ("mid", 0.5 * (low + high)), ("K_high", high)]
    rows = [(f"FSMC K_f = {name}", "fsmc", scenario.with_changes(k_f=tuple(gain))) for name, gain in fixed]
    rows.insert(1, ("FSMC K_f = design K_f", "fsmc", scenario))
    derived = (
        scenario
        if scenario.supervisor_scale == "derived"
        else scenario.with_changes(supervisor_scale="derived")
    )
    rows.append(("AFSMC, derived scales", "afsmc", derived))
    rows.append(("AFSMC, paper's ±0.01", "afsmc", scenario.with_changes(supervisor_scale="paper")))
    return rows


def run_ablation(
    scenario: Scenario,
    robot: RobotModel,
    dt: float = 1e-4,
    control_dt: float | None = None,
    loop: DigitalLoop | None = None,
    progress: Progress | None = None,
    known: Mapping[str, SimulationResult] | None = None,
) -> Ablation:
    """Run every variant of :func:`variants` on the same plant and measure them.

    ``known``: results of ``scenario`` itself by controller, on the same robot, steps and loop
    (a :func:`~afsmc.experiments.comparison.compare`'s); a variant that is such a run takes
    its result instead of simulating it again (and is not passed to ``progress``).
    """
    control_dt = dt if control_dt is None else control_dt
    known = known or {}
    rows = []
    for label, controller, changed in variants(scenario, robot, control_dt, loop):
        if changed is scenario and controller in known:
            result = known[controller]
        else:
            result = run_scenario(changed, controller, robot, dt=dt, control_dt=control_dt, digital_loop=loop)
            if progress is not None:
                progress(label, result)
        metrics = compute_metrics(result)
        rows.append(AblationRow(label, controller, metrics, result.gain.mean(axis=0), result.status))
    return Ablation(scenario, tuple(rows))


def format_ablation(ablation: Ablation) -> str:
    """A Markdown table: IAE, ITAE, chattering of τ and of u_r, high-frequency share, mean K_f."""
    n = ablation.rows[0].metrics.iae.size
    head = ["variant", "status", "IAE [rad·s]", "ITAE [rad·s²]", "chattering τ [N·m/s]"]
    head += ["chattering u_r [N·m/s]", "HF share of u_r", "mean K_f [N·m]"]

    def cells(values: np.ndarray, spec: str = ".3g") -> str:
        return ", ".join(format(float(v), spec) for v in values[:n])

    rows = [
        [
            *(r.label, r.status, cells(r.metrics.iae), cells(r.metrics.itae), cells(r.metrics.chattering)),
            *(cells(r.metrics.reaching_chattering), cells(r.metrics.reaching_high_frequency_fraction, ".2f")),
            cells(r.mean_gain, ".4g"),
        ]
        for r in ablation.rows
    ]
    return "\n".join(markdown_table(head, rows))


def findings(ablation: Ablation) -> list[str]:
    """What the table says, in sentences computed from it (ratios per joint)."""
    adaptive = ablation.row("AFSMC, derived scales")
    afsmc, mid = adaptive.metrics, ablation.row("FSMC K_f = mid").metrics
    top, fixed = ablation.row("FSMC K_f = K_high").metrics, ablation.row("FSMC K_f = design K_f").metrics

    lines = [
        f"- AFSMC / FSMC at the middle of the range: IAE {numbers_text(afsmc.iae / mid.iae)}; "
        f"ITAE {numbers_text(afsmc.itae / mid.itae)}; "
        f"chattering of τ {numbers_text(afsmc.chattering / mid.chattering)}.",
        f"- AFSMC / FSMC at the top of the range (the strongest fixed gain): IAE "
        f"{numbers_text(afsmc.iae / top.iae)}; chattering of u_r "
        f"{numbers_text(afsmc.reaching_chattering / top.reaching_chattering)}.",
        f"- FSMC at the top / at the design's K_f: chattering of τ "
        f"{numbers_text(top.chattering / fixed.chattering)}.",
        f"- AFSMC's mean gain / the middle of the range: "
        f"{numbers_text(adaptive.mean_gain / ablation.row('FSMC K_f = mid').mean_gain)}.",
    ]
    beats_mid = bool(np.all(afsmc.iae < mid.iae) and np.all(afsmc.itae < mid.itae))
    beats_top = bool(np.all(afsmc.iae < top.iae) and np.all(afsmc.itae < top.itae))
    if beats_top:
        lines.append(
            "- Reading: AFSMC's IAE and ITAE are below even the strongest fixed gain's on every joint."
        )
    else:
        lines.append(
            "- Reading: AFSMC's IAE and ITAE are "
            + ("below" if beats_mid else "not below")
            + " those of FSMC at the middle of its range on every joint, and not below those of FSMC "
            "at the top of it. Near s = 0 both laws are linear with slope K_f/S, so a larger gain "
            "is a faster loop: what AFSMC gains over the middle is the average gain it adds, and "
            "the strongest fixed gain, which the normalization keeps stable, does better still."
        )
    return lines


def pareto_points(ablation: Ablation) -> dict[str, tuple[float, float]]:
    """Label → (Σ IAE, Σ chattering of u_r) over joints: one point per variant."""
    return {
        r.label: (float(np.sum(r.metrics.iae)), float(np.sum(r.metrics.reaching_chattering)))
        for r in ablation.rows
    }
