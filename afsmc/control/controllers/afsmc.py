"""Adaptive fuzzy sliding mode control (section V): FSMC whose gain K_f a fuzzy supervisor sets."""

from __future__ import annotations

from afsmc.control.controllers.controller import Controller
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.control.supervisor import GainSupervisor
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory


class AdaptiveFuzzySlidingModeControl(Controller):
    """τ = u_eq + K_f(e, ė) u_f(s, ṡ): Table 1's reaching law, Table 2's gain per joint.

    Args:
        robot: The controller's nominal model.
        trajectory: Desired motion.
        gains: PID sliding-surface gains.
        reaching_law: Fuzzy reaching law with its normalization S, Ṡ (shared with FSMC).
        supervisor: Fuzzy gain supervisor; defaults to the paper's, K_f in [4000, 7500] N·m.
        rate_filter_time: Time constant of the ṡ estimate [s].
    """

    name = "afsmc"

    def __init__(
        self,
        robot: RobotModel,
        trajectory: Trajectory,
        gains: SurfaceGains,
        reaching_law: FuzzyReachingLaw,
        supervisor: GainSupervisor | None = None,
        rate_filter_time: float = 2e-3,
    ) -> None:
        super().__init__(robot, trajectory, gains, rate_filter_time)
        self.reaching_law = reaching_law
        self.supervisor = supervisor if supervisor is not None else GainSupervisor()

    def reaching(self, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        k_f = self.supervisor(e, de)
        return k_f * self.reaching_law(s, s_rate), k_f
