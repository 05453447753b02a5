"""`afsmc reproduce`: both scenarios, the three controllers, a Markdown report with figures."""

from __future__ import annotations

from pathlib import Path

from afsmc.design.paper import SCENARIOS
from afsmc.experiments.comparison import (
    Comparison,
    Progress,
    compare,
    format_orderings,
    format_table,
    save_figures,
)
from afsmc.model.digital_loop import ESTIMATED_VELOCITY, TYPICAL, DigitalLoop
from afsmc.model.robot import RobotModel


def write_report(
    out: Path,
    dt: float = 1e-4,
    control_dt: float | None = None,
    duration_scale: float = 1.0,
    progress: Progress | None = None,
) -> Path:
    """Run both paper scenarios, write ``report.md`` and the figures into ``out``; return its path."""
    out.mkdir(parents=True, exist_ok=True)
    robot = RobotModel.planar_arm()
    sections = [
        "# afsmc: reproduction of the paper's Tables 3 and 4",
        "",
        f"Robot: `{Path(robot.source).name}` (3-DOF planar arm, vertical plane). "
        f"Physics step {dt:g} s, control period {control_dt or dt:g} s, semi-implicit Euler.",
        "IAE/ITAE are integrals over time; the `Σ@1ms` rows are the paper's per-sample sums "
        "(no dt) at a 1 ms sample time. The paper's robot parameters are unknown, so its absolute "
        "numbers cannot be matched: compare orderings and ratios.",
        "",
    ]
    afsmc_runs = []
    ideal: dict[str, Comparison] = {}
    for name, base in SCENARIOS.items():
        scenario = base.with_changes(duration=base.duration * duration_scale)
        comparison = compare(scenario, robot=robot, dt=dt, control_dt=control_dt, progress=progress)
        figures = save_figures(comparison, out, name.replace("-", "_"))
        afsmc_runs.append(comparison.results.get("afsmc"))
        ideal[name] = comparison
        sections += [
            f"## {name} ({scenario.duration:g} s, start: {scenario.start})",
            "",
            f"Plant: {next(iter(comparison.results.values())).info['plant']}.",
            "",
            format_table(comparison, markdown=True),
            "",
            "Does the paper's ordering hold?",
            "",
            format_orderings(comparison),
            "",
            *[f"![{p.stem}]({p.name})" for p in figures],
            "",
        ]
    from afsmc.fuzzy.plotting import save_paper_surfaces

    run = afsmc_runs[0]  # tracking: its (e, ė) on the supervisor's surface
    points = None if run is None else (run.e[::20].ravel(), (run.dq_d - run.dq)[::20].ravel())
    surfaces = save_paper_surfaces(out, points)
    sections += [
        "## The fuzzy systems (Figs. 5 and 10)",
        "",
        *[f"![{p.stem}]({p.name})" for p in surfaces],
        "",
    ]
    sections += digital_loop_section(ideal, robot, dt, progress)
    path = out / "report.md"
    path.write_text("\n".join(sections), encoding="utf-8")
    return path


#: Control period of the report's digital-loop runs [s] (1 kHz).
DIGITAL_CONTROL_DT = 1e-3
#: The loops of the digital section beside the ideal one, by label.
DIGITAL_LOOPS: dict[str, DigitalLoop | None] = {
    "1 kHz, exact state": None,
    "1 kHz, noise + encoder + delay": TYPICAL,
    "1 kHz, + q̇ estimated": ESTIMATED_VELOCITY,
}


def digital_loop_section(
    ideal: dict[str, Comparison], robot: RobotModel, dt: float, progress: Progress | None = None
) -> list[str]:
    """The report's section on IAE and chattering under a digital loop, beside the ideal loop."""
    lines = [
        "## The controllers on a digital control loop",
        "",
        f"The same runs with the controller sampled at {1 / DIGITAL_CONTROL_DT:g} Hz "
        f"(sample and hold, physics step still {dt:g} s): first with the exact state, then with "
        f"{TYPICAL.describe()}, then also with q̇ estimated from the encoder "
        f"({ESTIMATED_VELOCITY.describe()}). `/ ideal` is the sum over joints relative to the "
        "ideal loop of the tables above. See docs/simulation.md.",
        "",
    ]
    ratio = DIGITAL_CONTROL_DT / dt
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        return [*lines, f"(skipped: {DIGITAL_CONTROL_DT:g} s is not a whole multiple of dt = {dt:g} s)", ""]
    for name, reference in ideal.items():
        runs = {"ideal": reference}
        for label, loop in DIGITAL_LOOPS.items():
            runs[label] = compare(
                reference.scenario,
                controllers=list(reference.metrics),
                robot=robot,
                dt=dt,
                control_dt=DIGITAL_CONTROL_DT,
                progress=progress,
                digital_loop=loop,
            )
        lines += [f"### {name}", "", _digital_table(reference, runs), ""]
    return lines


def _digital_table(reference: Comparison, runs: dict[str, Comparison]) -> str:
    n = next(iter(reference.metrics.values())).iae.size
    joints = [f"j{j + 1}" for j in range(n)]
    head = ["controller", "loop", *[f"IAE {j} [rad·s]" for j in joints], "IAE / ideal"]
    head += [*[f"chattering {j} [N·m/s]" for j in joints], "chattering / ideal"]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for controller, base in reference.metrics.items():
        for label, comparison in runs.items():
            m = comparison.metrics[controller]
            status = comparison.results[controller].status
            cells = [controller.upper(), label if status == "ok" else f"{label} ({status})"]
            cells += [f"{x:.3g}" for x in m.iae] + [f"{m.iae.sum() / base.iae.sum():.3g}"]
            cells += [f"{x:.3g}" for x in m.chattering]
            cells += [f"{m.chattering.sum() / base.chattering.sum():.3g}"]
            rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows)
