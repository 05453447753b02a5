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
from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.comparison import markdown_table
from afsmc.experiments.runner import run_scenario
from afsmc.model.registry import load_robot, robot_names
from afsmc.model.uncertainty_set import UncertaintySet

#: Controllers of the matrix.
CONTROLLERS = ("ctc", "smc", "fsmc", "afsmc")
#: Simulated time of each run [s], and the time after which the error is measured [s].
DURATION, SETTLE = 1.5, 0.5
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
        certificate = certify(design(robot, scenario))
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
        result = run_scenario(scenario, controller, robot)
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
    lines = markdown_table(head)
    for r in rows:
        ratio = "no limits" if np.isnan(r.torque_ratio) else f"{r.torque_ratio:.2f}"
        bound = "none" if not np.isfinite(r.bound) else f"{r.bound:.3g}"
        within = "-" if r.within_bound is None else "✓" if r.within_bound else "✗"
        lines.append(
            f"| {r.robot} | {r.controller} | {r.status} | {np.max(r.late_error):.3g} | {r.iae:.3g} | "
            f"{ratio} | {r.chattering:.3g} | {bound} | {'✓' if r.certified else '✗'} | "
            f"{within} | {'✓' if r.tracks else '✗'} |"
        )
    return "\n".join(lines)
