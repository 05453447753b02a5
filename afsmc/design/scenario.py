"""A scenario: the task (motion, duration, start), the conditions it runs under, and any gains the
user fixes, as one value.

Gains left at ``None`` come from the design step (:func:`afsmc.design.sizing.design`):
the paper's numbers on the paper's arm, values derived from the robot elsewhere. Scenarios
are data: the paper's two are in :mod:`afsmc.design.paper`; :meth:`Scenario.with_changes`
validates like the constructor.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import (
    bounded,
    choice,
    flag,
    instance,
    number,
    one_or_per_joint,
    per_joint,
    positive_float,
    replaced,
)
from afsmc.design.targets import DesignTargets
from afsmc.model.actuators import Actuators
from afsmc.model.grasp import Grasp
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, check_trajectory
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.model.uncertainty_set import UncertaintySet

#: How a run starts: at rest at q_d(0), or at rest at the robot's home configuration.
START_RULES = ("on-trajectory", "home")
#: Where the gains come from: the paper's on the paper's arm and derived elsewhere ("auto"),
#: always the paper's, or always derived from the robot.
DESIGN_MODES = ("auto", "paper", "derived")
#: Scales of the supervisor's inputs: derived from the error bound, or the paper's ±0.01.
SUPERVISOR_SCALES = ("derived", "paper")
#: The supervisor's rules: the gain from e and the reaching torque's chattering (designed for
#: the fixed-gain frontier), or from e and ė (the paper's Table 2).
SUPERVISORS = ("frontier", "paper")
#: Gains that are one positive number or one per joint.
GAIN_FIELDS = ("kp", "ki", "kd", "k_r", "k_f")
#: Optional positive numbers (``None``: from the design).
DESIGN_FIELDS = ("loop_gain", "rate_loop_gain", "rate_filter_time")

Gain = float | tuple[float, ...]


@dataclass(frozen=True)
class PaperValues:
    """The paper's numbers for one scenario: its gains and its results (Tables 3 and 4).

    Attributes:
        kp, ki, kd: PID sliding-surface gains.
        k_r: SMC switching gain [N·m].
        k_f: FSMC output gain [N·m].
        kf_range: AFSMC supervisor output range [N·m].
        iae, itae: The paper's table: controller → one value per joint.
    """

    kp: float
    ki: float
    kd: float
    k_r: float
    k_f: float
    kf_range: tuple[float, float]
    iae: dict[str, tuple[float, ...]]
    itae: dict[str, tuple[float, ...]]


@dataclass(frozen=True)
class Scenario:
    """Everything that defines a test case; a field left at ``None`` is the design's.

    Attributes:
        name: Scenario name.
        duration: Simulated time [s].
        trajectory: Factory ``robot -> Trajectory``: the motion around the robot's home.
        start: ``"on-trajectory"`` starts at q_d(0) at rest; ``"home"`` at the robot's home
            configuration at rest (q = 0 for the planar arm).
        design: ``"auto"`` (the paper's gains on the paper's arm, derived elsewhere),
            ``"paper"`` or ``"derived"``.
        kp, ki, kd: PID sliding-surface gains, one or one per joint.
        k_r: SMC switching gain [N·m], one or one per joint.
        k_f: FSMC output gain [N·m], one or one per joint.
        kf_range: AFSMC supervisor output range (low, high) [N·m], for every joint.
        error_scale: Half-width E of the supervisor's e universe [rad], one or per joint.
        error_rate_scale: Half-width Ė of its ė universe [rad/s], one or per joint.
        supervisor_scale: Where E and Ė come from when not given: ``"derived"`` (the
            error bound of the design) or ``"paper"`` (±0.01).
        supervisor: AFSMC's supervisor: ``"frontier"`` (K_f from e and the chattering of
            the reaching torque) or ``"paper"`` (Table 2, from e and ė).
        loop_gain: ρ, the per-period loop gain of the reaching law's s channel at the
            largest gain; ``None``: the design's rule (it depends on the delay).
        rate_loop_gain: ρ_ṡ, the static loop gain of its ṡ channel.
        rate_filter_time: Time constant of the ṡ estimate [s].
        friction: Joint friction of the plant; ``None`` for none.
        disturbance: Torque disturbance of the plant; ``None`` for none.
        mismatch: Plant parameters relative to the controller's model (eq. 4).
        grasp: A payload the plant picks up and puts down during the run (unknown to the
            controller and to the design); ``None`` for none.
        torque_limits: Saturate the plant's torque at the URDF's effort limits; ``None``:
            wherever the URDF gives one.
        actuators: Lag and torque noise of the plant's actuators (unknown to the design).
        targets: Bounds and requirements the design sizes against.
        uncertainty: The set of plants, disturbances and sensors the certificate covers.
        paper: The paper's gains and table for this scenario.
    """

    name: str
    duration: float
    trajectory: Callable[[RobotModel], Trajectory]
    start: str = "on-trajectory"
    design: str = "auto"
    kp: Gain | None = None
    ki: Gain | None = None
    kd: Gain | None = None
    k_r: Gain | None = None
    k_f: Gain | None = None
    kf_range: tuple[float, float] | None = None
    error_scale: Gain | None = None
    error_rate_scale: Gain | None = None
    supervisor_scale: str = "derived"
    supervisor: str = "frontier"
    loop_gain: float | None = None
    rate_loop_gain: float | None = None
    rate_filter_time: float | None = None
    friction: Friction | None = Friction()
    disturbance: PaperDisturbance | None = PaperDisturbance()
    mismatch: ModelMismatch = ModelMismatch()
    grasp: Grasp | None = None
    torque_limits: bool | None = None
    actuators: Actuators = Actuators()
    targets: DesignTargets = DesignTargets()
    uncertainty: UncertaintySet = field(default_factory=UncertaintySet)
    paper: PaperValues | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidParameterError("name", self.name, "a non-empty string")
        if not callable(self.trajectory):
            raise InvalidParameterError("trajectory", self.trajectory, "a function robot -> Trajectory")
        object.__setattr__(self, "duration", positive_float("duration", self.duration))
        for name in (*GAIN_FIELDS, "error_scale", "error_rate_scale"):
            object.__setattr__(self, name, one_or_per_joint(name, getattr(self, name)))
        for name in DESIGN_FIELDS:
            if getattr(self, name) is not None:
                value = getattr(self, name)
                object.__setattr__(self, name, bounded(name, positive_float(name, value), value))
        if self.kf_range is not None:
            object.__setattr__(self, "kf_range", _gain_range("kf_range", self.kf_range))
        choice("start", self.start, START_RULES)
        choice("design", self.design, DESIGN_MODES)
        choice("supervisor_scale", self.supervisor_scale, SUPERVISOR_SCALES)
        choice("supervisor", self.supervisor, SUPERVISORS)
        if self.torque_limits is not None:
            flag("torque_limits", self.torque_limits)
        instance("friction", self.friction, Friction, optional=True)
        instance("disturbance", self.disturbance, PaperDisturbance, optional=True)
        instance("mismatch", self.mismatch, ModelMismatch)
        instance("grasp", self.grasp, Grasp, optional=True)
        instance("actuators", self.actuators, Actuators)
        instance("targets", self.targets, DesignTargets)
        instance("uncertainty", self.uncertainty, UncertaintySet)

    def check_joints(self, n: int) -> None:
        """Refuse a gain given per joint for another number of joints than ``n`` (before a design).

        Raises:
            InvalidParameterError: Naming the field.
        """
        for name in (*GAIN_FIELDS, "error_scale", "error_rate_scale"):
            value = getattr(self, name)
            if value is not None and np.ndim(value) > 0:
                per_joint(name, value, n, positive=False)

    def motion(self, robot: RobotModel) -> Trajectory:
        """The trajectory the factory makes for ``robot``, checked at t = 0 (its sizes).

        Raises:
            InvalidParameterError: The factory's answer is no trajectory of ``robot``'s size.
        """
        trajectory = self.trajectory(robot)
        check_trajectory(trajectory, robot.nq, robot.nv, robot.name)
        return trajectory

    def initial_state(self, robot: RobotModel, trajectory: Trajectory) -> Vector:
        """q(0) of the start rule (the robot starts at rest) [rad]."""
        if self.start == "home":
            return np.array(robot.home, dtype=float)
        return np.array(trajectory(0.0)[0], dtype=float)

    def with_changes(self, **changes: object) -> Scenario:
        """A copy with some fields replaced, validated like a new scenario."""
        return replaced(self, "scenario field", changes)


def paper_values(scenario: Scenario) -> PaperValues:
    """The scenario's paper gains; refused for a scenario without them (design it ``"derived"``)."""
    if scenario.paper is None:
        raise InvalidParameterError(
            "design", "paper", f"'derived' for scenario {scenario.name!r} (no paper gains)"
        )
    return scenario.paper


def _gain_range(field_name: str, value: object) -> tuple[float, float]:
    """(low, high) with 0 <= low < high [N·m]."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise InvalidParameterError(field_name, value, "[low, high] in N·m")
    low, high = (bounded(field_name, number(field_name, v, minimum=0.0), value) for v in value)
    if high <= low:
        raise InvalidParameterError(field_name, value, "[low, high] with low < high")
    return low, high
