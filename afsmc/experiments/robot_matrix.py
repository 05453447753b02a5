"""The robot matrix: every arm of ``afsmc robots``, each controller, the defaults, one table.

For each robot the design and its certificate come first; then each controller runs the
tracking scenario with the defaults (derived gains, effort limits on where the URDF gives
them, the ideal 10 kHz loop). A row says whether the run tracked, how far, with how much
torque, and whether the measured error stayed under the certificate's bound.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from afsmc.analysis.metrics import compute_metrics
from afsmc.core.exceptions import AfsmcError
from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.comparison import markdown_table
from afsmc.experiments.runner import run_scenario
from afsmc.model.registry import load_robot, robot_names

#: Controllers of the matrix.
CONTROLLERS = ("ctc", "smc", "fsmc", "afsmc")
#: Simulated time of each run [s], and the time after which the error is measured [s].
DURATION, SETTLE = 1.5, 0.5
#: Physics step and control period of each run [s].
DT = 1e-4
#: The tracking requirement of the matrix [rad].
TOLERANCE = 0.01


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
        certified: The certificate holds.
        within_bound: The measured late error is under the certificate's bound on every joint.
    """

    robot: str
    controller: str
    status: str
    late_error: np.ndarray
    iae: float
    torque_ratio: float
    chattering: float
    certified: bool
    within_bound: bool

    @property
    def tracks(self) -> bool:
        """ok and within the tolerance on every joint after the settling time."""
        return self.status == "ok" and bool(np.all(self.late_error <= TOLERANCE))


def robot_rows(
    name: str, controllers: Sequence[str] = CONTROLLERS, duration: float = DURATION
) -> list[MatrixRow]:
    """The matrix rows of one robot (one row saying why, if it cannot be designed)."""
    scenario = get_scenario("tracking").with_changes(duration=duration)
    try:
        robot = load_robot(name)
        certificate = certify(design(robot, scenario, DT))
    except AfsmcError as exc:
        return [
            MatrixRow(
                name, "-", f"not designed: {exc}", np.full(1, np.nan), np.nan, np.nan, np.nan, False, False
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
        bound = np.array([j.error_bounds.get(controller, np.inf) for j in certificate.joints])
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
                certified=certificate.ok,
                within_bound=bool(np.all(late <= bound)),
            )
        )
    return rows


def robot_matrix(
    names: Sequence[str] | None = None,
    controllers: Sequence[str] = CONTROLLERS,
    duration: float = DURATION,
    progress: Callable[[MatrixRow], None] | None = None,
) -> list[MatrixRow]:
    """The rows of every robot (all of ``afsmc robots`` by default)."""
    rows = []
    for name in names or robot_names():
        for row in robot_rows(name, controllers, duration):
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
        "certificate",
        "|e| ≤ bound",
        f"tracks (≤ {TOLERANCE:g})",
    ]
    lines = markdown_table(head)
    for r in rows:
        ratio = "no limits" if np.isnan(r.torque_ratio) else f"{r.torque_ratio:.2f}"
        lines.append(
            f"| {r.robot} | {r.controller} | {r.status} | {np.max(r.late_error):.3g} | {r.iae:.3g} | "
            f"{ratio} | "
            f"{r.chattering:.3g} | {'✓' if r.certified else '✗'} | {'✓' if r.within_bound else '✗'} | "
            f"{'✓' if r.tracks else '✗'} |"
        )
    return "\n".join(lines)
