"""The controller interface, and the sliding-mode step that every concrete controller shares."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

from afsmc.control.equivalent_control import equivalent_control
from afsmc.control.sliding_surface import PIDSlidingSurface, SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory


class ControlOutput(NamedTuple):
    """What a controller returns at each update.

    Attributes:
        tau: Joint torques τ = u_eq + u_r [N·m].
        s: Sliding variable of each joint.
        gain: Reaching gain in effect (K_r for SMC, K_f for FSMC/AFSMC, 0 for CTC) [N·m].
    """

    tau: Vector
    s: Vector
    gain: Vector


class Controller(ABC):
    """A feedback law called at each control period with the measured state.

    Subclasses implement :meth:`reaching`; the equivalent control, the sliding surface
    and the tracking error are computed here once for all of them.

    Args:
        robot: The controller's nominal model.
        trajectory: Desired motion, ``t -> (q_d, q̇_d, q̈_d)``.
        gains: PID sliding-surface gains.
        rate_filter_time: Time constant of the ṡ estimate [s].
    """

    #: Short name used by the CLI and in results.
    name = "controller"

    def __init__(
        self,
        robot: RobotModel,
        trajectory: Trajectory,
        gains: SurfaceGains,
        rate_filter_time: float = 2e-3,
    ) -> None:
        if gains.n != robot.nv:
            raise InvalidParameterError("gains", gains.n, f"sized for {robot.nv} joints")
        self.robot = robot
        self.trajectory = trajectory
        self.gains = gains
        self.surface = PIDSlidingSurface(gains, rate_filter_time)
        self._flat = robot.nq == robot.nv  # else q_d - q is Pinocchio's difference

    def reset(self) -> None:
        """Return to the initial internal state (surface integral, filters, adaptation)."""
        self.surface.reset()

    def step(self, t: float, q: Vector, dq: Vector) -> ControlOutput:
        """Torque for time ``t`` [s] at joint positions q [rad] and velocities q̇ [rad/s]."""
        q_d, dq_d, ddq_d = self.trajectory(t)
        e = q_d - q if self._flat else self.robot.difference(q, q_d)
        de = dq_d - dq
        s, s_rate = self.surface.update(t, e, de)
        u_eq = equivalent_control(self.robot, self.gains, q, dq, ddq_d, e, de)
        u_r, gain = self.reaching(s, s_rate, e, de)
        return ControlOutput(u_eq + u_r, s, gain)

    @abstractmethod
    def reaching(self, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """Reaching torque u_r [N·m] and the gain in effect, from the surface and the error."""
