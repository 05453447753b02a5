"""S and Ṡ of the fuzzy reaching law, sized from the robot's inertia and the control period."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float
from afsmc.model.robot import RobotModel


def normalization_from_inertia(
    robot: RobotModel,
    configurations: Iterable[ArrayLike],
    kd: ArrayLike,
    max_gain: float,
    control_dt: float,
    loop_gain: float = 1.0,
    rate_loop_gain: float = 0.25,
) -> tuple[Vector, Vector]:
    """Per-joint S and Ṡ from the robot's inertia, so the sampled loop stays well damped.

    Near s = 0 the reaching law is about linear, u_r ≈ K_f (s/S + ṡ/Ṡ), and one control
    period T changes s by about -K_d (B⁻¹)_jj K_f T s / S. Choosing

    .. math:: S_j = \\frac{K_{d,j}\\, K_{f,\\max}\\, T\\, \\max_q (B^{-1})_{jj}}{\\rho}, \\qquad
              \\dot S_j = \\frac{K_{d,j}\\, K_{f,\\max}\\, \\max_q (B^{-1})_{jj}}{\\rho_{\\dot s}}

    makes the per-period loop gain of the s channel at most ρ (``loop_gain``; 1 is a
    dead-beat step, 2 the stability limit) and that of the ṡ channel at most ρ_ṡ
    (``rate_loop_gain``) over the given configurations, with the largest gain K_f.

    Args:
        robot: The controller's nominal model.
        configurations: Configurations to take the worst case over (e.g. samples of q_d).
        kd: Derivative gain of the surface, scalar or per joint.
        max_gain: Largest reaching gain K_f the law will be used with [N·m].
        control_dt: Control period T [s].
        loop_gain: ρ, target loop gain of the s channel per period.
        rate_loop_gain: ρ_ṡ, target loop gain of the ṡ channel.
    """
    kd_vec = per_joint("kd", kd, robot.nv)
    max_gain = positive_float("max_gain", max_gain)
    control_dt = positive_float("control_dt", control_dt)
    loop_gain = positive_float("loop_gain", loop_gain)
    rate_loop_gain = positive_float("rate_loop_gain", rate_loop_gain)
    mobility = np.zeros(robot.nv)
    for q in configurations:
        inv_b = np.linalg.inv(robot.mass_matrix(robot.check_configuration("configuration", q)))
        mobility = np.maximum(mobility, np.diag(inv_b))
    bandwidth = kd_vec * max_gain * mobility
    return bandwidth * control_dt / loop_gain, bandwidth / rate_loop_gain
