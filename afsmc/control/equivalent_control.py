"""The equivalent control of eq. 7 as one inverse-dynamics call."""

from __future__ import annotations

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel


def reference_acceleration(gains: SurfaceGains, ddq_d: Vector, e: Vector, de: Vector) -> Vector:
    """a_ref = q̈_d + K_d⁻¹ (K_p ė + K_i e), the acceleration that makes ṡ = 0 [rad/s^2]."""
    return ddq_d + (gains.kp * de + gains.ki * e) / gains.kd


def equivalent_control(
    robot: RobotModel,
    gains: SurfaceGains,
    q: Vector,
    dq: Vector,
    ddq_d: Vector,
    e: Vector,
    de: Vector,
) -> Vector:
    """u_eq of eq. 7 [N·m].

    With D = B⁻¹C and E = F = B⁻¹, eq. 7 reads

    .. math:: u_{eq} = B(q)\\,[\\ddot q_d + K_d^{-1}(K_p \\dot e + K_i e)] + C(q,\\dot q)\\dot q + g(q)

    which is the recursive Newton-Euler algorithm evaluated at (q, q̇, a_ref).
    """
    return robot.inverse_dynamics(q, dq, reference_acceleration(gains, ddq_d, e, de))
