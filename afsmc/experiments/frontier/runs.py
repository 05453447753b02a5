"""The runs of a frontier: FSMC at fixed gains across the supervisor's range, and AFSMC beside them.

Every run of a setting uses one design, hence one normalization S, Ṡ: only K_f differs
between the FSMC runs, and AFSMC's supervisor moves K_f within the same range. Each AFSMC
variant is also compared with FSMC at its own mean gain, per joint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afsmc.analysis.metrics import iae, total_variation_rate
from afsmc.core.types import Vector
from afsmc.design.paper import get_scenario
from afsmc.design.scenario import SUPERVISORS, Scenario
from afsmc.design.sizing import design
from afsmc.experiments.comparison import Progress
from afsmc.experiments.runner import run_scenario
from afsmc.model.digital_loop import OBSERVED_VELOCITY, DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Fixed gains of a sweep, evenly spaced over [K_low, K_high] on each joint.
SWEEP_POINTS = 8
#: Control period of the realistic settings [s] (a 1 kHz board).
REALISTIC_PERIOD = 1e-3
#: How each supervisor's runs are labelled.
SUPERVISOR_LABELS = {"frontier": "AFSMC, frontier supervisor", "paper": "AFSMC, Table 2"}


@dataclass(frozen=True)
class FrontierSetting:
    """A scenario and the loop it runs on.

    Attributes:
        label: Name in tables and figures.
        scenario: The paper scenario (or ``pick-place-grasp``) it runs.
        control_dt: Control period [s]; ``None``: every physics step.
        loop: The digital loop; ``None`` is the exact state.
    """

    label: str
    scenario: str
    control_dt: float | None = None
    loop: DigitalLoop | None = None


#: The settings of the report: the paper's two tasks, the grasp, and the grasp and tracking on a
#: realistic loop (1 kHz, noisy 16-bit encoder, one-sample delay, the velocity observer).
SETTINGS: tuple[FrontierSetting, ...] = (
    FrontierSetting("tracking", "tracking"),
    FrontierSetting("pick-and-place", "pick-place"),
    FrontierSetting("pick-and-place with the grasp", "pick-place-grasp"),
    FrontierSetting("realistic loop, grasp", "pick-place-grasp", REALISTIC_PERIOD, OBSERVED_VELOCITY),
    FrontierSetting("realistic loop, tracking", "tracking", REALISTIC_PERIOD, OBSERVED_VELOCITY),
)


@dataclass(frozen=True)
class FrontierPoint:
    """One run, as the frontier sees it (one value per joint).

    Attributes:
        label: What ran.
        gain: Mean K_f over the run [N·m].
        iae: ∫|e| dt [rad·s].
        chattering: Total variation per second of the reaching torque u_r [N·m/s].
        saturation: Share of the samples at the effort limit [-] (NaN when the run did not finish).
        status: The run's status.
    """

    label: str
    gain: Vector
    iae: Vector
    chattering: Vector
    saturation: Vector
    status: str

    @classmethod
    def of(cls, label: str, result: SimulationResult) -> FrontierPoint:
        """The point of a run."""
        share = result.info.get("saturation_share")
        saturation = np.full(result.joint_count, np.nan) if share is None else np.array(share, dtype=float)
        return cls(
            label,
            result.gain.mean(axis=0),
            iae(result),
            total_variation_rate(result, "u_r"),
            saturation,
            result.status,
        )


@dataclass(frozen=True)
class Frontier:
    """A setting's fixed gains and its AFSMC variants.

    Attributes:
        setting: What ran.
        fixed: FSMC at each fixed gain of the sweep, by growing gain.
        adaptive: Per supervisor: (AFSMC with it, FSMC at that AFSMC's mean gain).
    """

    setting: FrontierSetting
    fixed: tuple[FrontierPoint, ...]
    adaptive: dict[str, tuple[FrontierPoint, FrontierPoint]]

    @property
    def fixed_gains(self) -> tuple[FrontierPoint, ...]:
        """Every FSMC run: the sweep, then FSMC at each AFSMC's mean gain (one gain per joint)."""
        return (*self.fixed, *(at_mean for _, at_mean in self.adaptive.values()))

    def fixed_arrays(self) -> tuple[Vector, Vector]:
        """(IAE, chattering) of :attr:`fixed_gains`, [point, column]: the joints, then their sums."""
        iae = np.array([np.append(p.iae, p.iae.sum()) for p in self.fixed_gains])
        chattering = np.array([np.append(p.chattering, p.chattering.sum()) for p in self.fixed_gains])
        return iae, chattering


def sweep_gains(k_low: Vector, k_high: Vector, points: int = SWEEP_POINTS) -> list[Vector]:
    """``points`` gains evenly over [K_low, K_high], each one per joint [N·m]."""
    return [k_low + w * (k_high - k_low) for w in np.linspace(0.0, 1.0, points)]


def run_frontier(
    setting: FrontierSetting,
    robot: RobotModel | None = None,
    dt: float = 1e-4,
    points: int = SWEEP_POINTS,
    supervisors: Sequence[str] = SUPERVISORS,
    scenario: Scenario | None = None,
    progress: Progress | None = None,
) -> Frontier:
    """Run the sweep and each supervisor's AFSMC with FSMC at its mean gain, on the same plant.

    Args:
        setting: The scenario and loop.
        robot: The nominal model; the planar arm by default.
        dt: Physics step [s].
        points: Fixed gains of the sweep.
        supervisors: AFSMC's supervisors (of :data:`~afsmc.design.scenario.SUPERVISORS`).
        scenario: The scenario to run instead of the setting's (e.g. shortened, or another plant).
        progress: Called after each run with a label and the result.
    """
    robot = robot or RobotModel.planar_arm()
    base = scenario or get_scenario(setting.scenario)
    period = setting.control_dt or dt
    plan = design(robot, base, period, setting.loop)

    def run(label: str, controller: str, changed: Scenario) -> FrontierPoint:
        result = run_scenario(changed, controller, robot, dt, setting.control_dt, digital_loop=setting.loop)
        if progress is not None:
            progress(f"{setting.label}: {label}", result)
        return FrontierPoint.of(label, result)

    fixed = tuple(
        run(f"FSMC K_f = {_gains(k)}", "fsmc", base.with_changes(k_f=tuple(k)))
        for k in sweep_gains(plan.kf_low, plan.kf_high, points)
    )
    adaptive = {}
    for name in supervisors:
        point = run(SUPERVISOR_LABELS[name], "afsmc", base.with_changes(supervisor=name))
        mean = tuple(float(k) for k in point.gain)
        adaptive[name] = (
            point,
            run(f"FSMC at its mean K_f = {_gains(point.gain)}", "fsmc", base.with_changes(k_f=mean)),
        )
    return Frontier(setting, fixed, adaptive)


def _gains(values: Vector) -> str:
    """Gains per joint as text, one number when all are equal [N·m]."""
    if np.all(values == values[0]):
        return f"{float(values[0]):.0f}"
    return ", ".join(f"{float(v):.0f}" for v in values)
