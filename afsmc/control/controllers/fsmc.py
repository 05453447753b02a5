"""Fuzzy sliding mode control (eq. 13): u_r = K_f · FSMC(s/S, ṡ/Ṡ) with a fixed gain."""

from __future__ import annotations

from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.control.reaching_law import FuzzyReachingLaw
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory


class FuzzySlidingModeControl(Controller):
    """τ = u_eq + K_f u_f(s, ṡ) with the fuzzy reaching law of Table 1.

    Args:
        robot: The controller's nominal model.
        trajectory: Desired motion.
        gains: PID sliding-surface gains.
        reaching_law: Fuzzy reaching law with its normalization S, Ṡ.
        k_f: Output gain K_f [N·m], scalar or per joint (paper: 5000, 5500).
        rate_filter_time: Time constant of the ṡ estimate [s].
    """

    name = "fsmc"

    def __init__(
        self,
        robot: RobotModel,
        trajectory: Trajectory,
        gains: SurfaceGains,
        reaching_law: FuzzyReachingLaw,
        k_f: ArrayLike,
        rate_filter_time: float = 2e-3,
    ) -> None:
        super().__init__(robot, trajectory, gains, rate_filter_time)
        self.reaching_law = reaching_law
        self.k_f = per_joint("k_f", k_f, robot.nv)

    def reaching(self, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        return self.k_f * self.reaching_law(s, s_rate), self.k_f.copy()
