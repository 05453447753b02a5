"""The controller interface, and the sliding-mode step that every concrete controller shares."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import NamedTuple

from afsmc.control.equivalent_control import reference_acceleration
from afsmc.control.sliding_surface import PIDSlidingSurface, SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import positive_float
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory, check_trajectory


class ControlOutput(NamedTuple):
    """What a controller returns at each update.

    Attributes:
        tau: Joint torques τ = u_eq + u_r [N·m].
        s: Sliding variable of each joint.
        gain: Reaching gain in effect (K_r for SMC, K_f for FSMC/AFSMC, 0 for CTC) [N·m].
        u_r: The reaching torque alone [N·m].
    """

    tau: Vector
    s: Vector
    gain: Vector
    u_r: Vector


@dataclass(frozen=True)
class Tracking:
    """What every controller is built on: the model, the motion and the sliding surface.

    Attributes:
        robot: The controller's nominal model.
        trajectory: Desired motion, ``t -> (q_d, q̇_d, q̈_d)``.
        gains: PID sliding-surface gains.
        rate_filter_time: Time constant of the ṡ estimate [s].
    """

    robot: RobotModel
    trajectory: Trajectory
    gains: SurfaceGains
    rate_filter_time: float = 2e-3

    def __post_init__(self) -> None:
        """Raises InvalidParameterError for gains, or a motion at t = 0, of another size than the robot's."""
        if self.gains.n != self.robot.nv:
            raise InvalidParameterError("gains", self.gains.n, f"sized for {self.robot.nv} joints")
        positive_float("rate_filter_time", self.rate_filter_time)
        check_trajectory(self.trajectory, self.robot.nq, self.robot.nv, self.robot.name)


class Controller(ABC):
    """A feedback law called at each control period with the measured state.

    Subclasses implement :meth:`reaching`; the equivalent control, the sliding surface
    and the tracking error are computed here once for all of them.

    Args:
        tracking: The model, motion and sliding surface.
    """

    #: Short name used by the CLI and in results.
    name = "controller"

    def __init__(self, tracking: Tracking) -> None:
        self.tracking = tracking
        self.robot = tracking.robot
        self.trajectory = tracking.trajectory
        self.gains = tracking.gains
        self.surface = PIDSlidingSurface(tracking.gains, tracking.rate_filter_time)
        self._flat = self.robot.nq == self.robot.nv  # else q_d - q is Pinocchio's difference

    def reset(self) -> None:
        """Return to the initial internal state (surface integral, filters, adaptation)."""
        self.surface.reset()

    def step(self, t: float, q: Vector, dq: Vector) -> ControlOutput:
        """Torque for time ``t`` [s] at joint positions q [rad] and velocities q̇ [rad/s]."""
        q_d, dq_d, ddq_d = self.trajectory(t)
        e = q_d - q if self._flat else self.robot.difference(q, q_d)
        de = dq_d - dq
        s, s_rate = self.surface.update(t, e, de)
        u_eq = self.robot.inverse_dynamics(q, dq, self.acceleration(ddq_d, e, de, s))
        u_r, gain = self.reaching(t, s, s_rate, e, de)
        return ControlOutput(u_eq + u_r, s, gain, u_r)

    def acceleration(self, ddq_d: Vector, e: Vector, de: Vector, s: Vector) -> Vector:
        """The acceleration u_eq is the inverse dynamics at: a_ref of eq. 7 [rad/s²]."""
        return reference_acceleration(self.gains, ddq_d, e, de)

    @abstractmethod
    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """Reaching torque u_r [N·m] and the gain in effect, from the surface and the error."""
