"""`afsmc reproduce`: both scenarios, the three controllers, a Markdown report with figures."""

from __future__ import annotations

from pathlib import Path

from afsmc.report import Progress, compare, format_orderings, format_table, save_figures
from afsmc.robot import RobotModel
from afsmc.scenarios import SCENARIOS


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
    for name, base in SCENARIOS.items():
        scenario = base.with_changes(duration=base.duration * duration_scale)
        comparison = compare(scenario, robot=robot, dt=dt, control_dt=control_dt, progress=progress)
        figures = save_figures(comparison, out, name.replace("-", "_"))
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
    path = out / "report.md"
    path.write_text("\n".join(sections), encoding="utf-8")
    return path
