"""`afsmc reproduce`: the paper's comparison, the fixed-gain frontier, the fuzzy systems and realistic loops.

Sections of ``report.md``:

1. each paper scenario on the planar arm with the paper's gains and the paper's supervisor
   (Table 2), our IAE and ITAE beside Tables 3 and 4, whether its orderings hold, and figures
   like Figs. 12-16 (the realistic section, 4., runs the same AFSMC);
2. the fixed-gain frontier of each setting (tracking, pick-and-place, the grasp, the grasp and
   tracking on a realistic loop): FSMC at fixed gains beside AFSMC with either supervisor and
   FSMC at its mean gain, with a figure per setting;
3. the fuzzy systems' control surfaces (Figs. 5 and 10);
4. the controllers on realistic 1 kHz loops, on the planar arm, ur5 and panda.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import output_folder, write_text
from afsmc.core.validation import positive_float, step_count, steps_per_period
from afsmc.design.paper import PAPER_SCENARIOS, SCENARIOS
from afsmc.design.scenario import SUPERVISORS, Scenario
from afsmc.design.sizing import design
from afsmc.experiments import realistic
from afsmc.experiments.comparison import (
    SMOOTH_SHARE,
    Comparison,
    Progress,
    compare,
    format_orderings,
    format_table,
    save_figures,
)
from afsmc.experiments.frontier import SETTINGS as FRONTIER_SETTINGS
from afsmc.experiments.frontier import SWEEP_POINTS, frontier_section, run_frontier
from afsmc.experiments.runner import COMPARED
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Robots of the realistic section besides the planar arm (tracking only).
OTHER_ROBOTS = ("ur5", "panda")
#: The report's file in its folder.
REPORT = "report.md"


@dataclass(frozen=True)
class ReportOutcome:
    """What :func:`write_report` wrote, and what it found.

    Attributes:
        path: ``report.md``.
        summary: Sentences on the paper's claims: which orderings held, the chattering, the
            realistic loops' requirement (also at the top of the report).
        figures: The figures it shows, written beside it.
    """

    path: Path
    summary: tuple[str, ...]
    figures: int


def planned_work(
    dt: float = 1e-4,
    control_dt: float | None = None,
    realistic_loops: bool = True,
    loop: DigitalLoop | None = None,
    duration_scale: float = 1.0,
) -> list[float]:
    """The work of each run :func:`write_report` simulates with these arguments, in its order, for
    a progress total and its time left: :func:`run_work` of the run's duration, step and period."""

    def duration(name: str) -> float:
        return SCENARIOS[name].duration * duration_scale

    runs = [run_work(duration(name), dt, control_dt) for name in PAPER_SCENARIOS for _ in COMPARED]
    for setting in FRONTIER_SETTINGS:  # as run_frontier runs them
        runs += [run_work(duration(setting.scenario), dt, setting.control_dt)] * (
            SWEEP_POINTS + 2 * len(SUPERVISORS)
        )
    if realistic_loops:
        durations = [duration(name) for name in PAPER_SCENARIOS] + [duration("tracking")] * len(OTHER_ROBOTS)
        per_case = (1 + (len(realistic.LOOPS) if loop is None else 1)) * len(realistic.CONTROLLERS)
        runs += [run_work(d, dt, realistic.CONTROL_DT) for d in durations for _ in range(per_case)]
    return runs


def run_work(duration: float, dt: float, control_dt: float | None) -> float:
    """Physics steps plus control updates of a run [–]: what its time mostly scales with.

    The report's runs range from 4 s at 1 kHz to 12 s at 10 kHz: weighted so, its time left is
    far closer than by counting runs (``tests/test_cli_outputs.py`` checks the plan's work is the
    runs' own, one by one).
    """
    return duration / dt + duration / (control_dt or dt)


def result_work(result: SimulationResult) -> float:
    """:func:`run_work` of a finished run."""
    dt = float(result.info["dt"])  # type: ignore[arg-type]
    period = result.info.get("control_dt")
    return run_work(result.duration, dt, None if period is None else float(period))  # type: ignore[arg-type]


def write_report(
    out: Path,
    dt: float = 1e-4,
    control_dt: float | None = None,
    duration_scale: float = 1.0,
    progress: Progress | None = None,
    realistic_loops: bool = True,
    loop: DigitalLoop | None = None,
) -> ReportOutcome:
    """Run the report's sections (see the module docstring), write ``report.md`` and the figures.

    Args:
        out: Output folder (created).
        dt: Physics step [s].
        control_dt: Control period of the paper's sections [s]; ``None`` means every step.
        duration_scale: Factor on the scenarios' durations (1: the paper's).
        progress: Called after each run with a label and the result.
        realistic_loops: Include the section on realistic loops.
        loop: The realistic section's one loop; ``None`` compares the three of
            :data:`afsmc.experiments.realistic.LOOPS`.

    Raises:
        InvalidParameterError: See :func:`check_report_inputs` (checked before anything is
            written; a failure later removes the folders it created).
    """
    check_report_inputs(dt, control_dt, duration_scale, realistic_loops)
    with output_folder(out):
        return _write_report(out, dt, control_dt, duration_scale, progress, realistic_loops, loop)


def check_report_inputs(
    dt: float, control_dt: float | None = None, duration_scale: float = 1.0, realistic_loops: bool = True
) -> None:
    """Refuse step sizes that would make a run of the report degenerate, too long, or fail halfway.

    Raises:
        InvalidParameterError: Naming ``dt``, ``control_dt``, ``duration`` or ``duration_scale``.
    """
    dt = positive_float("dt", dt)
    period = dt if control_dt is None else positive_float("control_dt", control_dt)
    steps_per_period(period, dt)
    scale = positive_float("duration_scale", duration_scale)
    for scenario in SCENARIOS.values():
        step_count(scenario.duration * scale, period, name="dt" if control_dt is None else "control_dt")
    if realistic_loops:
        ratio = realistic.CONTROL_DT / dt
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise InvalidParameterError(
                "dt", dt, f"a divisor of the realistic loops' control period {realistic.CONTROL_DT:g} s"
            )
        for scenario in SCENARIOS.values():
            step_count(
                scenario.duration * scale, realistic.CONTROL_DT, name="the realistic loops' control_dt"
            )


@dataclass
class _Tally:
    """The report's runs by how they ended, counted as they finish and passed on to ``progress``:
    a run whose ``info["expected_loss"]`` says why it may lose tracking is lost as expected."""

    progress: Progress | None
    ok: int = 0
    expected: int = 0
    failed: list[str] = field(default_factory=list)

    def __call__(self, label: str, result: SimulationResult) -> None:
        if result.success:
            self.ok += 1
        elif result.info.get("expected_loss"):
            self.expected += 1
        else:
            self.failed.append(f"{label} ({result.status})")
        if self.progress is not None:
            self.progress(label, result)

    def line(self) -> str:
        """``N runs: K ok, E lost tracking as expected (comparison runs), F failed: which``."""
        runs = self.ok + self.expected + len(self.failed)
        failed = f": {', '.join(self.failed)}" if self.failed else ""
        return (
            f"{runs} runs: {self.ok} ok, {self.expected} lost tracking as expected (comparison runs), "
            f"{len(self.failed)} failed{failed}."
        )


def _write_report(
    out: Path,
    dt: float,
    control_dt: float | None,
    duration_scale: float,
    progress: Progress | None,
    realistic_loops: bool,
    loop: DigitalLoop | None,
) -> ReportOutcome:
    robot = RobotModel.planar_arm()
    progress = tally = _Tally(progress)
    sections = [
        "# afsmc: reproduction of the paper's Tables 3 and 4",
        "",
        f"Robot: `{robot.name}` (3-DOF planar arm, vertical plane) with the paper's gains. "
        f"Physics step {dt:g} s, control period {control_dt or dt:g} s, semi-implicit Euler.",
        "IAE/ITAE are integrals over time; the `Σ@1ms` rows are the paper's per-sample sums "
        "(no dt) at a 1 ms sample time. The paper's robot parameters are unknown, so its absolute "
        "numbers cannot be matched: compare orderings and ratios. Chattering is the total "
        "variation of τ per second (it includes the smooth variation of u_eq); the frontier "
        "uses that of the reaching torque u_r alone. AFSMC in the paper's tables is the paper's, "
        "with Table 2's supervisor.",
        "",
    ]
    tracking: Comparison | None = None
    paper: list[Comparison] = []
    scenarios = paper_scenarios(duration_scale)
    for name, scenario in scenarios.items():
        comparison = compare(
            scenario,
            robot=robot,
            dt=dt,
            control_dt=control_dt,
            progress=_labelled(progress, name),
        )
        tracking = tracking or comparison
        paper.append(comparison)
        sections += paper_section(comparison, out)
    frontier_progress = _labelled(progress, "frontier")
    frontiers = [
        run_frontier(
            s, robot, dt, scenario=_scaled(SCENARIOS[s.scenario], duration_scale), progress=frontier_progress
        )
        for s in FRONTIER_SETTINGS
    ]
    sections += frontier_section(frontiers, out)
    sections += surfaces_section(tracking, out)
    comparisons: list[realistic.LoopComparison] = []
    if realistic_loops:
        loops = None if loop is None else {"given loop": loop}
        comparisons = [
            realistic.compare_loops(label, s, r, dt, loops=loops, progress=progress)
            for label, s, r in realistic_cases(scenarios)
        ]
        sections += realistic.section(comparisons, dt, loops)
    summary = summary_lines(paper, comparisons)
    head = [*sections[:1], "", "## Summary", "", f"- {tally.line()}", *(f"- {line}" for line in summary)]
    path = write_text(out / REPORT, "\n".join([*head, *sections[1:]]))
    figures = sum(line.startswith("![") for line in sections)  # written now or, under
    # replaced_together (the CLI), when the command succeeds: counted from the report
    return ReportOutcome(path, tuple(summary), figures)


def summary_lines(paper: list[Comparison], loops: list[realistic.LoopComparison]) -> list[str]:
    """Which of the paper's claims held: its orderings and chattering, and the realistic requirement."""
    lines = []
    for comparison in paper:
        checks = comparison.orderings()
        missed = [f"{index.upper()} joint {j + 1}" for index, j, holds in checks if not holds]
        held = len(checks) - len(missed)
        but = f"; not: {', '.join(missed)}" if missed else ""
        ratios = comparison.chattering_ratios()
        smooth = all(max(ratios[c]) <= SMOOTH_SHARE for c in ("fsmc", "afsmc") if c in ratios)
        lines.append(
            f"{comparison.scenario.name}: the paper's ordering AFSMC < FSMC < SMC holds for {held} of "
            f"{len(checks)} (IAE and ITAE, per joint{but}); FSMC's and AFSMC's chattering is "
            f"{'at most' if smooth else 'MORE than'} {100 * SMOOTH_SHARE:g} % of SMC's."
        )
    verdicts = [realistic.requirement_holds(c, name) for c in loops for name in ("fsmc", "afsmc")]
    if verdicts and None not in verdicts:
        lines.append(
            f"realistic 1 kHz loops with the observer: FSMC and AFSMC keep IAE within "
            f"{realistic.IAE_LIMIT:g}x and chattering within {realistic.CHATTERING_LIMIT:g}x of the "
            f"exact state in {sum(map(bool, verdicts))} of {len(verdicts)} runs."
        )
    return lines


def paper_scenarios(duration_scale: float = 1.0) -> dict[str, Scenario]:
    """The paper's scenarios as the report runs them: with Table 2's supervisor, durations scaled."""
    return {
        name: _scaled(SCENARIOS[name], duration_scale).with_changes(supervisor="paper")
        for name in PAPER_SCENARIOS
    }


def realistic_cases(scenarios: dict[str, Scenario]) -> list[tuple[str, Scenario, RobotModel]]:
    """The realistic section's (label, scenario, robot): the planar arm on each of ``scenarios``,
    then :data:`OTHER_ROBOTS` on its tracking."""
    cases = [(f"planar_3dof, {name}", s, RobotModel.planar_arm()) for name, s in scenarios.items()]
    return cases + [
        (f"{other}, tracking", scenarios["tracking"], load_robot(other)) for other in OTHER_ROBOTS
    ]


def _scaled(scenario: Scenario, duration_scale: float) -> Scenario:
    """``scenario`` with its duration times ``duration_scale``."""
    return scenario.with_changes(duration=scenario.duration * duration_scale)


def _labelled(progress: Progress | None, prefix: str) -> Progress | None:
    """``progress`` with each run's label prefixed by the section it belongs to."""
    if progress is None:
        return None
    return lambda label, result: progress(f"{prefix}: {label}", result)


def paper_section(comparison: Comparison, out: Path) -> list[str]:
    """One scenario beside the paper's table: the table, its orderings and the figures."""
    scenario = comparison.scenario
    figures = save_figures(comparison, out, scenario.name.replace("-", "_"))
    return [
        f"## {scenario.name} ({scenario.duration:g} s, start: {scenario.start})",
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


def surfaces_section(tracking: Comparison | None, out: Path) -> list[str]:
    """The control surfaces of the two fuzzy systems, with the tracking run's (e, ė) on Fig. 10."""
    from afsmc.fuzzy.plotting import save_paper_surfaces

    run = None if tracking is None else tracking.results.get("afsmc")
    points = None
    if tracking is not None and run is not None:  # normalized by the scales the run's supervisor used
        plan = design(RobotModel.planar_arm(), tracking.scenario, tracking.control_dt, None)
        e, rate = run.e / plan.error_scale, (run.dq_d - run.dq) / plan.error_rate_scale
        points = (e[::20].ravel(), rate[::20].ravel())
    surfaces = save_paper_surfaces(out, points)
    return ["## The fuzzy systems (Figs. 5 and 10)", "", *[f"![{p.stem}]({p.name})" for p in surfaces], ""]
