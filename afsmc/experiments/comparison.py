"""Comparisons of controllers on a scenario, laid out beside the paper's Tables 3 and 4."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.analysis.metrics import Metrics, compute_metrics
from afsmc.core.files import write_figure
from afsmc.core.markdown import markdown_table
from afsmc.design.scenario import Scenario
from afsmc.experiments.runner import COMPARED, run_scenario
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Called after each run with (controller, result).
Progress = Callable[[str, SimulationResult], None]

#: Largest chattering index of FSMC and AFSMC, as a share of SMC's, for the paper's claim [-].
SMOOTH_SHARE = 0.05


def number_text(value: float, spec: str = ".4g", missing: str = "n/a") -> str:
    """``value`` formatted, or ``missing`` when it is not finite (a diverged run): tables never say
    nan or inf."""
    return format(value, spec) if math.isfinite(value) else missing


def numbers_text(values: Iterable[float], spec: str = ".3g") -> str:
    """Per-joint values as ``a, b, c`` (each by :func:`number_text`)."""
    return ", ".join(number_text(float(v), spec) for v in values)


@dataclass
class Comparison:
    """The runs and metrics of several controllers on the same scenario and plant."""

    scenario: Scenario
    dt: float
    control_dt: float
    results: dict[str, SimulationResult]
    metrics: dict[str, Metrics]
    sample_time: float

    def to_json(self) -> dict[str, Any]:
        """The shape written by ``afsmc compare --json``; lists hold one value per joint."""
        controllers = {}
        for name, m in self.metrics.items():
            entry: dict[str, Any] = m.to_dict()  # non-finite values are written as null
            info = self.results[name].info
            entry["status"] = self.results[name].status
            entry["message"] = self.results[name].message
            entry["engine"] = info.get("engine")  # and why not the fast one, as run's JSON says
            if info.get("engine_fallback"):
                entry["engine_fallback"] = info["engine_fallback"]
            controllers[name] = entry
        return {
            "scenario": self.scenario.name,
            "duration": self.scenario.duration,
            "dt": self.dt,
            "control_dt": self.control_dt,
            "paper_sample_time": self.sample_time,
            "controllers": controllers,
        }

    def orderings(self) -> list[tuple[str, int, bool]]:
        """For each index (IAE, ITAE) and joint: does AFSMC < FSMC < SMC hold?"""
        checks: list[tuple[str, int, bool]] = []
        if not all(name in self.metrics for name in COMPARED):
            return checks
        for index in ("iae", "itae"):
            values = {name: getattr(self.metrics[name], index) for name in COMPARED}
            for j in range(len(values["smc"])):
                holds = values["afsmc"][j] < values["fsmc"][j] < values["smc"][j]
                checks.append((index, j, bool(holds)))
        return checks

    def chattering_ratios(self) -> dict[str, list[float]]:
        """Chattering index of each controller relative to SMC's, per joint (NaN where undefined)."""
        ref = self.metrics["smc"].chattering
        with np.errstate(all="ignore"):
            ratios = {name: m.chattering / ref for name, m in self.metrics.items()}
        return {name: [float(x) if np.isfinite(x) else math.nan for x in r] for name, r in ratios.items()}


def compare(
    scenario: Scenario,
    controllers: Sequence[str] = COMPARED,
    robot: RobotModel | None = None,
    dt: float = 1e-4,
    control_dt: float | None = None,
    sample_time: float = 1e-3,
    progress: Progress | None = None,
    plant_model: RobotModel | None = None,
    plant_backend: str = "pinocchio",
    digital_loop: DigitalLoop | None = None,
) -> Comparison:
    """Run each controller on the same scenario and plant and measure them.

    ``plant_backend`` (``"pinocchio"`` or ``"mujoco"``) and ``digital_loop`` are passed to
    :func:`afsmc.run_scenario`.
    """
    robot = robot or RobotModel.planar_arm()
    control_dt = dt if control_dt is None else control_dt
    results: dict[str, SimulationResult] = {}
    metrics: dict[str, Metrics] = {}
    for name in controllers:
        result = run_scenario(
            scenario,
            name,
            robot,
            dt=dt,
            control_dt=control_dt,
            plant_model=plant_model,
            plant_backend=plant_backend,
            digital_loop=digital_loop,
        )
        results[name] = result
        metrics[name] = compute_metrics(result, sample_time=sample_time)
        if progress is not None:
            progress(name, result)
    return Comparison(scenario, dt, control_dt, results, metrics, sample_time)


def format_table(comparison: Comparison, markdown: bool = False) -> str:
    """IAE and ITAE per joint, ours beside the paper's, laid out like Table 3 or 4."""
    paper = comparison.scenario.paper
    n = next(iter(comparison.metrics.values())).iae.size
    head = ["controller", "index", *[f"joint {j + 1}" for j in range(n)]]
    rows = []
    for name, m in comparison.metrics.items():
        for index, label in (("iae", "IAE [rad·s]"), ("itae", "ITAE [rad·s²]")):
            rows.append([name.upper(), label, *[number_text(x) for x in getattr(m, index)]])
        t_ms = comparison.sample_time * 1e3
        rows.append([name.upper(), f"IAE Σ@{t_ms:g}ms", *[number_text(x) for x in m.iae_paper]])
        rows.append([name.upper(), f"ITAE Σ@{t_ms:g}ms", *[number_text(x) for x in m.itae_paper]])
        if paper is not None and name in paper.iae and len(paper.iae[name]) == n:
            rows.append([name.upper(), "IAE (paper)", *[f"{x:g}" for x in paper.iae[name]]])
            rows.append([name.upper(), "ITAE (paper)", *[f"{x:g}" for x in paper.itae[name]]])
        rows.append([name.upper(), "chattering [N·m/s]", *[number_text(x, ".3g") for x in m.chattering]])
        ratio = np.asarray(comparison.results[name].info.get("peak_torque_ratio", []), dtype=float)
        if np.any(np.isfinite(ratio)):
            rows.append([name.upper(), "peak |τ|/effort", *[number_text(x, ".3g") for x in ratio]])
        if comparison.results[name].status != "ok":
            rows.append([name.upper(), "status", comparison.results[name].status, *[""] * (n - 1)])
    return _render(head, rows, markdown)


def _render(head: list[str], rows: list[list[str]], markdown: bool) -> str:
    if markdown:
        return "\n".join(markdown_table(head, rows))
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]
    fmt = "  ".join(f"{{:<{w}}}" if i < 2 else f"{{:>{w}}}" for i, w in enumerate(widths))
    return "\n".join(
        [fmt.format(*head), "-" * (sum(widths) + 2 * (len(widths) - 1))] + [fmt.format(*r) for r in rows]
    )


def format_orderings(comparison: Comparison) -> str:
    """One line per index and joint: whether the paper's ordering AFSMC < FSMC < SMC holds."""
    lines = []
    for index, j, holds in comparison.orderings():
        values = [float(getattr(comparison.metrics[c], index)[j]) for c in ("afsmc", "fsmc", "smc")]
        verdict = "holds" if holds else "does NOT hold"
        if not all(math.isfinite(v) for v in values):
            verdict = "cannot tell (a run did not finish)"
        a, f, s = (number_text(v) for v in values)
        lines.append(f"- {index.upper()} joint {j + 1}: AFSMC {a} < FSMC {f} < SMC {s}: {verdict}")
    ratios = comparison.chattering_ratios()
    for name in ("fsmc", "afsmc"):
        if name in ratios:
            pct = ", ".join(f"{number_text(100 * r, '.3g')} %" for r in ratios[name])
            if not all(math.isfinite(r) for r in ratios[name]):
                verdict = f"cannot tell: {name.upper()} or SMC did not finish"
            else:
                share = f"{100 * SMOOTH_SHARE:g} %"
                verdict = f"at most {share}" if max(ratios[name]) <= SMOOTH_SHARE else f"MORE than {share}"
            lines.append(f"- chattering of {name.upper()} relative to SMC: {pct} ({verdict})")
    return "\n".join(lines)


#: Controllers drawn in a column of their own: a relay's band would flatten the smooth laws.
RELAYS = ("smc",)
#: The figures of :func:`save_figures`, each written as ``<prefix>_<name>.png``.
FIGURES = ("tracking", "error", "error_log", "torque", "surface", "gain")


def save_figures(comparison: Comparison, out: Path, prefix: str) -> list[Path]:
    """Figures like the paper's Figs. 12-16 for a comparison; returns the files written."""
    from afsmc.analysis.plotting import plot_error_log, plot_signal

    results = list(comparison.results.values())
    title = f"{comparison.scenario.name}: "
    figures = {
        "tracking": plot_signal(results, "q", title + "joint positions (Figs. 12-14, 16)"),
        "error": plot_signal(results, "e", title + "tracking error (Fig. 15)", apart=RELAYS),
        "error_log": plot_error_log(results),
        "torque": plot_signal(results, "tau", title + "control torque", apart=RELAYS),
        "surface": plot_signal(results, "s", title + "sliding variable s(t)", apart=RELAYS),
        "gain": plot_signal(
            [comparison.results[c] for c in ("fsmc", "afsmc") if c in comparison.results],
            "gain",
            title + "reaching gain K_f(t)",
        ),
    }
    return [write_figure(out / f"{prefix}_{name}.png", figures[name], close=True) for name in FIGURES]
