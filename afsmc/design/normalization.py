"""S and Ṡ of the fuzzy reaching law, sized so that the sampled loop is stable for every gain.

Near s = 0 the reaching law is linear, u_f ≈ s/S + ṡ/Ṡ (Table 1 with 50 % overlap is
exactly u_f = s/S along ṡ = 0). Under u_eq the surface obeys ṡ = −K_d B⁻¹(q) u_r + …, so
one control period T with a gain K_f moves s by −M s with

.. math:: M(q) = T\\,K_d\\,B^{-1}(q)\\,\\mathrm{diag}(K_{f,j}/S_j)

M is similar to a symmetric positive definite matrix, so its eigenvalues are real and
positive, and the sampled loop neither diverges nor alternates in sign while the largest
(its spectral radius) stays at most 1. The diagonal of B⁻¹ alone does not bound it: on the
planar arm the spectral radius of B⁻¹ diag(1/max_q (B⁻¹)_jj) reaches 2.36 at q = 0.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float
from afsmc.model.robot import RobotModel


def coupling_factor(robot: RobotModel, configurations: Iterable[ArrayLike]) -> tuple[float, Vector]:
    """(r, m): m_j = max_q (B⁻¹)_jj and r = max_q spectral radius of B⁻¹(q) diag(1/m) [-].

    r ≥ 1, with equality when B is diagonal; it measures how much the joints' coupling
    adds to the loop gain of the worst joint alone.
    """
    inverses = [
        np.linalg.inv(robot.mass_matrix(robot.check_configuration("configuration", q)))
        for q in configurations
    ]
    mobility = np.max([np.diag(b) for b in inverses], axis=0)
    scale = np.diag(1.0 / mobility)
    radius = max(float(np.max(np.abs(np.linalg.eigvals(b @ scale)))) for b in inverses)
    return radius, mobility


def spectral_loop_gain(
    robot: RobotModel,
    configurations: Iterable[ArrayLike],
    kd: ArrayLike,
    gain: ArrayLike,
    surface_scale: ArrayLike,
    control_dt: float,
) -> float:
    """max over the configurations of the spectral radius of T K_d B⁻¹ diag(K_f/S) [-]."""
    n = robot.nv
    weights = (
        per_joint("kd", kd, n) * per_joint("gain", gain, n) / per_joint("surface_scale", surface_scale, n)
    )
    radii = []
    for q in configurations:
        inverse = np.linalg.inv(robot.mass_matrix(robot.check_configuration("configuration", q)))
        radii.append(float(np.max(np.abs(np.linalg.eigvals(inverse * weights[None, :])))))
    return positive_float("control_dt", control_dt) * max(radii)


def normalization_from_inertia(
    robot: RobotModel,
    configurations: Iterable[ArrayLike],
    kd: ArrayLike,
    max_gain: ArrayLike,
    control_dt: float,
    loop_gain: float = 1.0,
    rate_loop_gain: float = 0.25,
) -> tuple[Vector, Vector]:
    """Per-joint S and Ṡ so that the loop gain is at most ρ for every gain up to ``max_gain``.

    .. math:: S_j = \\frac{K_{d,j}\\, K_{f,\\max,j}\\, T\\, m_j\\, r}{\\rho}, \\qquad
              \\dot S_j = \\frac{K_{d,j}\\, K_{f,\\max,j}\\, m_j\\, r}{\\rho_{\\dot s}}

    with m_j and r from :func:`coupling_factor`: the spectral radius of
    T K_d B⁻¹ diag(K_f,max/S) is then at most ρ (``loop_gain``) over the configurations,
    and the static gain of the ṡ channel at most ρ_ṡ (``rate_loop_gain``).

    Args:
        robot: The controller's nominal model.
        configurations: Configurations to take the worst case over (e.g. samples of q_d).
        kd: Derivative gain of the surface, one or per joint.
        max_gain: Largest reaching gain K_f the law will be used with [N·m], one or per joint.
        control_dt: Control period T [s].
        loop_gain: ρ, the largest per-period loop gain of the s channel.
        rate_loop_gain: ρ_ṡ, the largest static loop gain of the ṡ channel.
    """
    n = robot.nv
    kd_vec = per_joint("kd", kd, n)
    gain = per_joint("max_gain", max_gain, n)
    control_dt = positive_float("control_dt", control_dt)
    rho = positive_float("loop_gain", loop_gain)
    rho_rate = positive_float("rate_loop_gain", rate_loop_gain)
    radius, mobility = coupling_factor(robot, configurations)
    base = kd_vec * gain * mobility * radius
    return base * control_dt / rho, base / rho_rate
