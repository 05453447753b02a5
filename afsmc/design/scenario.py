"""A scenario: the task (motion, duration, start) and the conditions it is run under, as one value.

Scenarios are data: the paper's two are in :mod:`afsmc.design.paper`; any field can be
changed with :meth:`Scenario.with_changes`, which validates like the constructor.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, fields, replace

import numpy as np

from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.core.validation import choice, flag, number, positive_float
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory
from afsmc.model.uncertainty import Friction, PaperDisturbance

#: How a run starts: at rest at q_d(0), or at rest at the robot's home configuration.
START_RULES = ("on-trajectory", "home")
#: Gains that are one positive number or one per joint.
GAIN_FIELDS = ("kp", "ki", "kd", "k_r", "k_f")


@dataclass(frozen=True)
class PaperTable:
    """A results table of the paper: IAE and ITAE per joint for each controller."""

    iae: dict[str, tuple[float, ...]]
    itae: dict[str, tuple[float, ...]]


@dataclass(frozen=True)
class Scenario:
    """Everything that defines one of the paper's test cases.

    Attributes:
        name: Scenario name.
        duration: Simulated time [s].
        trajectory: Factory ``robot -> Trajectory``: the motion around the robot's home.
        kp, ki, kd: PID sliding-surface gains, scalar or one per joint.
        k_r: SMC switching gain [N·m], scalar or one per joint.
        k_f: FSMC output gain [N·m], scalar or one per joint.
        kf_range: AFSMC supervisor output range [N·m].
        error_range: Half-width of the supervisor's input universes [rad, rad/s].
        start: ``"on-trajectory"`` starts at q_d(0) at rest; ``"home"`` at the robot's home
            configuration at rest (q = 0 for the planar arm).
        loop_gain, rate_loop_gain: Targets of :func:`normalization_from_inertia`.
        rate_filter_time: Time constant of the ṡ estimate [s].
        friction: Joint friction of the plant; ``None`` for none.
        disturbance: Torque disturbance of the plant; ``None`` for none.
        mismatch: Plant parameters relative to the controller's model (eq. 4).
        torque_limits: Saturate the plant's torque at the URDF's effort limits.
        paper: The paper's table for this scenario.
    """

    name: str
    duration: float
    trajectory: Callable[[RobotModel], Trajectory]
    kp: float | tuple[float, ...]
    ki: float | tuple[float, ...]
    kd: float | tuple[float, ...]
    k_r: float | tuple[float, ...]
    k_f: float | tuple[float, ...]
    kf_range: tuple[float, float] = (4000.0, 7500.0)
    error_range: float = 0.01
    start: str = "on-trajectory"
    loop_gain: float = 1.0
    rate_loop_gain: float = 0.25
    rate_filter_time: float = 2e-3
    friction: Friction | None = Friction()
    disturbance: PaperDisturbance | None = PaperDisturbance()
    mismatch: ModelMismatch = ModelMismatch()
    torque_limits: bool = False
    paper: PaperTable | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidParameterError("name", self.name, "a non-empty string")
        if not callable(self.trajectory):
            raise InvalidParameterError("trajectory", self.trajectory, "a function robot -> Trajectory")
        for name in ("duration", "error_range", "loop_gain", "rate_loop_gain", "rate_filter_time"):
            object.__setattr__(self, name, positive_float(name, getattr(self, name)))
        for name in GAIN_FIELDS:
            object.__setattr__(self, name, _gain(name, getattr(self, name)))
        object.__setattr__(self, "kf_range", _gain_range("kf_range", self.kf_range))
        choice("start", self.start, START_RULES)
        flag("torque_limits", self.torque_limits)
        _instance("friction", self.friction, Friction, optional=True)
        _instance("disturbance", self.disturbance, PaperDisturbance, optional=True)
        _instance("mismatch", self.mismatch, ModelMismatch)

    def with_changes(self, **changes: object) -> Scenario:
        """A copy with some fields replaced, validated like a new scenario."""
        unknown = sorted(set(changes) - {f.name for f in fields(self)})
        if unknown:
            raise UnknownNameError("scenario field", unknown[0], [f.name for f in fields(self)])
        return replace(self, **changes)  # type: ignore[arg-type]


def _gain(field: str, value: object) -> float | tuple[float, ...]:
    """A positive gain, or a non-empty tuple of them (one per joint)."""
    if isinstance(value, list | tuple | np.ndarray):
        if len(value) == 0:
            raise InvalidParameterError(field, value, "a positive number or one per joint")
        return tuple(positive_float(field, v) for v in value)
    return positive_float(field, value)


def _gain_range(field: str, value: object) -> tuple[float, float]:
    """(low, high) with 0 <= low < high [N·m]."""
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise InvalidParameterError(field, value, "[low, high] in N·m")
    low, high = (number(field, v, minimum=0.0) for v in value)
    if high <= low:
        raise InvalidParameterError(field, value, "[low, high] with low < high")
    return low, high


def _instance(field: str, value: object, kind: type, *, optional: bool = False) -> None:
    if not (isinstance(value, kind) or (optional and value is None)):
        expected = f"a {kind.__name__}" + (" or None" if optional else "")
        raise InvalidParameterError(field, value, expected)
