"""The robot matrix: every arm of ``afsmc robots``, each controller, the defaults, one table.

For each robot the design and its certificate over the default uncertainty set come first;
then each controller runs the tracking scenario with the defaults (derived gains, effort
limits on where the URDF gives them, the ideal 10 kHz loop, the nominal plant). A row says
whether the run tracked, how far, with how much torque, the controller's certified bound and
verdict, and whether the measured error stayed under that bound.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from afsmc.analysis.metrics import compute_metrics
from afsmc.core.exceptions import AfsmcError
from afsmc.core.markdown import factor, markdown_table, span
from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.runner import run_scenario
from afsmc.model.registry import load_robot, robot_names
from afsmc.model.uncertainty_set import UncertaintySet

#: Controllers of the matrix.
CONTROLLERS = ("ctc", "smc", "fsmc", "afsmc")
#: Simulated time of each run [s], and the time after which the error is measured [s].
DURATION, SETTLE = 1.5, 0.5
#: Physics step and control period of each run [s].
DT = 1e-4
#: The tracking requirement of the matrix [rad].
TOLERANCE = 0.01
#: The ratio of SMC's chattering to FSMC's that the findings count robots above [-].
MANY_TIMES = 1e4


@dataclass(frozen=True)
class MatrixRow:
    """One robot and controller.

    Attributes:
        robot: Registry name.
        controller: Controller name.
        status: The run's status, or why it could not run.
        late_error: max |e| after the settling time, per joint [rad].
        iae: Σ IAE over joints [rad·s].
        torque_ratio: max |τ| / effort limit over joints (NaN without limits) [-].
        chattering: Σ chattering of u_r over joints [N·m/s].
        bound: The certificate's largest bound over the joints [rad] (inf: none).
        certified: The certificate says the controller will track (every condition and bound).
        within_bound: The measured late error is under the certificate's bound on every joint
            (``None``: the controller has no bound).
        failure: The certificate's first failed line for the controller ("" when it holds).
    """

    robot: str
    controller: str
    status: str
    late_error: np.ndarray
    iae: float
    torque_ratio: float
    chattering: float
    bound: float
    certified: bool
    within_bound: bool | None
    failure: str = ""

    @property
    def tracks(self) -> bool:
        """ok and within the tolerance on every joint after the settling time."""
        return self.status == "ok" and bool(np.all(self.late_error <= TOLERANCE))


def robot_rows(
    name: str,
    controllers: Sequence[str] = CONTROLLERS,
    duration: float = DURATION,
    uncertainty: UncertaintySet | None = None,
) -> list[MatrixRow]:
    """The matrix rows of one robot (one row saying why, if it cannot be designed)."""
    scenario = get_scenario("tracking").with_changes(duration=duration)
    if uncertainty is not None:
        scenario = scenario.with_changes(uncertainty=uncertainty)
    try:
        robot = load_robot(name)
        certificate = certify(design(robot, scenario, DT))
    except AfsmcError as exc:
        return [
            MatrixRow(
                name,
                "-",
                f"not designed: {exc}",
                np.full(1, np.nan),
                np.nan,
                np.nan,
                np.nan,
                np.inf,
                False,
                False,
            )
        ]
    rows = []
    for controller in controllers:
        result = run_scenario(scenario, controller, robot, dt=DT)
        metrics = compute_metrics(result)
        late = (
            np.abs(result.e[result.t >= SETTLE]).max(axis=0)
            if result.t[-1] >= SETTLE
            else np.full(robot.nv, np.inf)
        )
        bound = (
            certificate.bounds[controller].total
            if controller in certificate.bounds
            else np.full(robot.nv, np.inf)
        )
        ratios = [r for r in result.info.get("peak_torque_ratio", []) if r is not None]
        rows.append(
            MatrixRow(
                robot=name,
                controller=controller,
                status=result.status,
                late_error=late,
                iae=float(np.sum(metrics.iae)),
                torque_ratio=float(max(ratios)) if ratios else float("nan"),
                chattering=float(np.sum(metrics.reaching_chattering)),
                bound=float(np.max(bound)),
                certified=certificate.verdict(controller),
                within_bound=bool(np.all(late <= bound)) if np.all(np.isfinite(bound)) else None,
                failure=next(iter(certificate.failures(controller)), ""),
            )
        )
    return rows


def robot_matrix(
    names: Sequence[str] | None = None,
    controllers: Sequence[str] = CONTROLLERS,
    duration: float = DURATION,
    progress: Callable[[MatrixRow], None] | None = None,
    uncertainty: UncertaintySet | None = None,
) -> list[MatrixRow]:
    """The rows of every robot (all of ``afsmc robots`` by default)."""
    rows = []
    for name in names or robot_names():
        for row in robot_rows(name, controllers, duration, uncertainty):
            rows.append(row)
            if progress is not None:
                progress(row)
    return rows


def format_matrix(rows: Sequence[MatrixRow]) -> str:
    """The matrix as a Markdown table."""
    head = ["robot", "controller", "status", f"max |e| after {SETTLE:g} s [rad]", "Σ IAE [rad·s]"]
    head += [
        "peak |τ|/effort",
        "Σ chattering u_r [N·m/s]",
        "bound [rad]",
        "certificate",
        "|e| ≤ bound",
        f"tracks (≤ {TOLERANCE:g})",
    ]
    cells = [_cells(r) for r in rows]
    return "\n".join(markdown_table(head, cells))


def matrix_text(rows: Sequence[MatrixRow]) -> str:
    """The table and, below it, its findings as a Markdown list (what ``afsmc matrix`` prints)."""
    return format_matrix(rows) + "\n\n" + "\n".join(f"- {line}" for line in findings(rows))


def _cells(r: MatrixRow) -> list[str]:
    """One row of the table."""
    ratio = "no limits" if np.isnan(r.torque_ratio) else f"{r.torque_ratio:.2f}"
    bound = "none" if not np.isfinite(r.bound) else f"{r.bound:.3g}"
    within = "-" if r.within_bound is None else "✓" if r.within_bound else "✗"
    return [
        *(r.robot, r.controller, r.status, f"{np.max(r.late_error):.3g}", f"{r.iae:.3g}", ratio),
        *(f"{r.chattering:.3g}", bound, "✓" if r.certified else "✗", within, "✓" if r.tracks else "✗"),
    ]


def _count(n: int, of: int, what: str) -> str:
    """``all 20 robots``, ``none of the 20 robots`` or ``9 of 20 robots`` (``the robot`` or ``no
    robot`` of one: ``what`` is a plural in s)."""
    if of == 1:
        return f"the {what[:-1]}" if n else f"no {what[:-1]}"
    if n == of:
        return f"all {of} {what}"
    return f"none of the {of} {what}" if n == 0 else f"{n} of {of} {what}"


def findings(rows: Sequence[MatrixRow]) -> list[str]:
    """What the matrix says, in sentences computed from its columns (``afsmc matrix`` prints them)."""
    by = {(r.robot, r.controller): r for r in rows}
    robots = list(dict.fromkeys(r.robot for r in rows if r.controller != "-"))
    lines = []
    laws = [c for c in ("fsmc", "afsmc") if any((name, c) in by for name in robots)]
    fuzzy = [by[(name, c)] for name in robots for c in laws if (name, c) in by]
    if fuzzy:
        tracked = {r.robot for r in fuzzy if r.tracks}
        both = [name for name in robots if all(by.get((name, c)) and by[(name, c)].tracks for c in laws)]
        errors = {name: max(float(np.max(by[(name, c)].late_error)) for c in laws) for name in both}
        ratios = [r.torque_ratio for r in fuzzy if np.isfinite(r.torque_ratio)]
        named = " and ".join(c.upper() for c in laws) + (" both track" if len(laws) == 2 else " tracks")
        line = f"{named} on {_count(len(both), len(robots), 'robots')}"
        if len(errors) == 1:
            ((name, error),) = errors.items()
            line += f" (largest error after {SETTLE:g} s {1e3 * error:.2g} mrad on {name})"
        elif errors:
            best, worst = min(errors, key=errors.__getitem__), max(errors, key=errors.__getitem__)
            line += (
                f" (largest error after {SETTLE:g} s from {1e3 * errors[best]:.2g} mrad on {best} to "
                f"{1e3 * errors[worst]:.2g} mrad on {worst})"
            )
        bounded = [r.within_bound for r in fuzzy if r.within_bound is not None]
        line += f"; {sum(bounded)} of their {len(bounded)} bounded runs stay within the certificate's bound"
        if ratios:
            line += f", using at most {100 * max(ratios):.0f} % of any actuator"
        lines.append(line + ".")
        if len(tracked) < len(robots):
            lines.append(f"They do not track on {', '.join(n for n in robots if n not in tracked)}.")
        gains = [
            1 - float(np.max(by[(n, "afsmc")].late_error)) / float(np.max(by[(n, "fsmc")].late_error))
            for n in robots
            if (n, "afsmc") in by and (n, "fsmc") in by
        ]
        if gains:
            lower, higher = [100 * g for g in gains if g > 0], [-100 * g for g in gains if g < 0]
            line = f"AFSMC's largest error is below FSMC's on {_count(len(lower), len(gains), 'robots')}"
            line += f" (by {span(lower)} %)" if lower else ""
            line += f" and above it on {len(higher)} (by {span(higher)} %)" if higher else ""
            lines.append(line + ".")
    ctc = [by[(n, "ctc")] for n in robots if (n, "ctc") in by]
    if ctc:
        lost = [r.robot for r in ctc if r.status != "ok"]
        tracking = sum(r.tracks for r in ctc)
        lines.append(
            f"CTC, the model-only baseline without a robust term, tracks to {TOLERANCE:g} rad on "
            f"{_count(tracking, len(ctc), 'robots')}: the stated disturbance moves it by "
            f"{span([float(np.max(r.late_error)) for r in ctc])} rad"
            + (f", and on {len(lost)} robots it loses tracking or leaves the joint limits." if lost else ".")
        )
    smc = [(by[(n, "smc")], by.get((n, "fsmc"))) for n in robots if (n, "smc") in by]
    if smc:
        tracking = sum(r.tracks for r, _ in smc)
        ratios = [r.chattering / f.chattering for r, f in smc if f is not None and f.chattering > 0]
        lost = [r.robot for r, _ in smc if r.status != "ok"]
        line = f"SMC's relay tracks to {TOLERANCE:g} rad on {_count(tracking, len(smc), 'robots')}"
        if ratios:
            above = sum(x >= MANY_TIMES for x in ratios)
            line += (
                f"; its reaching torque chatters {span(ratios, factor)} times as much as FSMC's "
                f"(more than {factor(MANY_TIMES)} times on {_count(above, len(ratios), 'robots')})"
            )
        if lost:
            line += f"; on {', '.join(lost)} it loses tracking or leaves the joint limits"
        lines.append(line + ".")
    return lines
