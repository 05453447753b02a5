"""Conventional sliding mode control with a PID surface (eq. 10 with u_r = K_r sign(s))."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import Trajectory


class SlidingModeControl(Controller):
    """τ = u_eq + K_r sign(s), or K_r sat(s/φ) with a boundary layer of width φ.

    Args:
        robot: The controller's nominal model.
        trajectory: Desired motion.
        gains: PID sliding-surface gains.
        k_r: Switching gain K_r [N·m], scalar or per joint (paper: 15000, 20000).
        boundary_layer: Width φ of the boundary layer; ``None`` is the pure sign function.
        rate_filter_time: Time constant of the ṡ estimate [s] (unused by the law itself).
    """

    name = "smc"

    def __init__(
        self,
        robot: RobotModel,
        trajectory: Trajectory,
        gains: SurfaceGains,
        k_r: ArrayLike,
        boundary_layer: float | None = None,
        rate_filter_time: float = 2e-3,
    ) -> None:
        super().__init__(robot, trajectory, gains, rate_filter_time)
        self.k_r = per_joint("k_r", k_r, robot.nv)
        self.boundary_layer = (
            None if boundary_layer is None else positive_float("boundary_layer", boundary_layer)
        )

    def reaching(self, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        switch = np.sign(s) if self.boundary_layer is None else np.clip(s / self.boundary_layer, -1.0, 1.0)
        return self.k_r * switch, self.k_r.copy()
