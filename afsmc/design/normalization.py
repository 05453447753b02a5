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

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float
from afsmc.design.noise import Sensing, lag_limit, sensing_options, surface_noise
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel


def inverse_inertias(robot: RobotModel, configurations: Iterable[ArrayLike]) -> np.ndarray:
    """B⁻¹(q) at each configuration, indexed [configuration, i, j]: the worst cases below are
    taken over them, so a design inverts each mass matrix once."""
    checked = np.array([robot.check_configuration("configuration", q) for q in configurations])
    return np.asarray(np.linalg.inv(robot.mass_matrices(checked)))


def coupling_factor(inverses: np.ndarray) -> tuple[float, Vector]:
    """(r, m): m_j = max_q (B⁻¹)_jj and r = max_q spectral radius of B⁻¹(q) diag(1/m) [-].

    r ≥ 1, with equality when B is diagonal; it measures how much the joints' coupling
    adds to the loop gain of the worst joint alone. ``inverses``: from :func:`inverse_inertias`.
    """
    mobility = np.max(np.diagonal(inverses, axis1=1, axis2=2), axis=0)
    return _radius(inverses, 1.0 / mobility), mobility


def cross_coupling(inverses: np.ndarray) -> np.ndarray:
    """c_ji = max_q |(B⁻¹)_ji / (B⁻¹)_jj| for i ≠ j, 0 on the diagonal [-].

    A torque τ_i accelerates joint j as much as c_ji τ_i applied at joint j would.
    """
    ratios = np.zeros(inverses.shape[1:])
    for b in inverses:  # a running maximum: no second stack of matrices
        np.maximum(ratios, np.abs(b / np.diag(b)[:, None]), out=ratios)
    np.fill_diagonal(ratios, 0.0)
    return ratios


def _radius(inverses: np.ndarray, weights: Vector) -> float:
    """max over the stack [configuration, i, j] of the spectral radius of B⁻¹ diag(w), w > 0: the
    largest eigenvalue of the symmetric diag(√w) B⁻¹ diag(√w), which is similar to it."""
    root = np.sqrt(weights)
    return float(np.max(np.linalg.eigvalsh(root[:, None] * inverses * root[None, :])[:, -1]))


def spectral_loop_gain(
    inverses: np.ndarray, kd: ArrayLike, gain: ArrayLike, surface_scale: ArrayLike, control_dt: float
) -> float:
    """max over the configurations of the spectral radius of T K_d B⁻¹ diag(K_f/S) [-]
    (``inverses``: B⁻¹ at each, from :func:`inverse_inertias`)."""
    n = inverses.shape[-1]
    weights = (
        per_joint("kd", kd, n) * per_joint("gain", gain, n) / per_joint("surface_scale", surface_scale, n)
    )
    return positive_float("control_dt", control_dt) * _radius(inverses, weights)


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
    radius, mobility = coupling_factor(inverse_inertias(robot, configurations))
    base = kd_vec * gain * mobility * radius
    return base * control_dt / rho, base / rho_rate


#: A filter must be this many times faster than the surface it feeds [-].
ESTIMATOR_SEPARATION = 5.0
#: The slowest observer tried, in units of the surface bandwidth λ (its lag is predicted) [-].
OBSERVER_SEPARATION = 1.0


@dataclass(frozen=True)
class ReachingScales:
    """S and Ṡ of a design with what they were sized for.

    Attributes:
        surface_scale, rate_scale: S and Ṡ per joint.
        bandwidth: ω_j = K_d K m r / S_j, the s loop's worst-mode bandwidth per joint [rad/s].
        loop: The digital loop with its estimator's setting chosen.
        noise_torque: Predicted RMS of the reaching torque caused by sensor noise [N·m].
        noise_change: Predicted RMS of its sample-to-sample change [N·m].
        loop_gain_limit: ρ for the delay left after compensation [-].
        compensated: True when the observer predicts the delay away.
    """

    surface_scale: Vector
    rate_scale: Vector
    bandwidth: Vector
    loop: DigitalLoop
    noise_torque: Vector
    noise_change: Vector
    loop_gain_limit: float
    compensated: bool


def size_reaching_law(
    base: Vector,
    gains: SurfaceGains,
    gain: Vector,
    allowance: tuple[Vector, Vector],
    loop: DigitalLoop,
    control_dt: float,
    loop_gain_limit: Callable[[int], float],
    rate_loop_gain: float,
    rate_filter_time: float,
    tracking_bandwidth: float,
    predicted_error: Callable[[Sensing, Vector], Vector] | None = None,
) -> ReachingScales:
    """S and Ṡ that keep the loop monotone, within its estimator's lag and its noise budget.

    For each setting of the loop's velocity source (:func:`afsmc.design.noise.sensing_options`)

    .. math:: S_j = \\max\\Big(\\frac{K_{d,j} K_j m_j r}{\\min(\\rho/T,\\ \\omega_{lag})},\\
              \\sqrt 2\\,K_j \\frac{\\sigma_{s,j}}{\\sigma_{max,j}},\\
              \\sqrt 2\\,K_j \\frac{\\sigma_{\\Delta s,j}}{\\sigma_{\\Delta,max,j}}\\Big)

    and Ṡ likewise with the static loop gain ρ_ṡ and the noise of ṡ: with u_f ≈ s/S + ṡ/Ṡ in
    the linear zone, the noise-induced reaching torque then stays within σ_max and its
    sample-to-sample change within σ_Δ,max (``allowance``,
    :func:`afsmc.design.noise.noise_allowance`). The ṡ channel takes what it needs at its
    static loop gain, at most half of each budget's square; the s channel the rest.

    Only estimator settings fast enough to follow the tracking error (the inverse of a filter
    time at least five times the surface's bandwidth λ, an observer bandwidth at least λ:
    the observer's lag is in its predicted error, a filter's is not) are chosen from, unless
    none is: then the fastest. Of the observer's, each joint takes the
    one of least ``predicted_error`` (:class:`afsmc.design.estimation.ErrorPrediction`: the
    sliding layer's error, which grows with S, plus the observer's lag); otherwise, and
    without a prediction, one setting for all joints, the one whose slowest joint gets the
    fastest loop.

    Args:
        base: K_d K m r per joint (the s loop's gain per unit of 1/S).
        gains: Surface gains.
        gain: The largest reaching gain K the law is used with [N·m].
        allowance: (σ_max, σ_Δ,max) per joint [N·m].
        loop: The digital loop (its estimator setting may be left to the design).
        control_dt: Control period T [s].
        loop_gain_limit: ρ for a given number of uncompensated delay samples.
        rate_loop_gain: ρ_ṡ.
        rate_filter_time: Time constant of the ṡ estimate [s].
        tracking_bandwidth: λ, the fastest surface bandwidth of the design [rad/s].
        predicted_error: Per-joint error of an observer setting with given S.
    """
    separation = OBSERVER_SEPARATION if loop.velocity == "observer" else ESTIMATOR_SEPARATION
    slowest_lag = 1.0 / (separation * tracking_bandwidth)
    field = {"difference": "velocity_filter_time", "observer": "observer_bandwidth"}.get(loop.velocity, "")
    fixed = getattr(loop, field) if field else None
    per_joint_given = isinstance(fixed, tuple)
    if isinstance(fixed, tuple) and len(fixed) != gains.n:
        raise InvalidParameterError(field, fixed, f"one value or {gains.n} (one per joint)")
    options = sensing_options(loop, control_dt, 1.0 / slowest_lag)
    fast = [o for o in options if o.lag <= slowest_lag * (1.0 + 1e-9)]
    if not per_joint_given:  # only these can be chosen: the fast ones, or else the fastest
        options = fast or [min(options, key=lambda o: o.lag)]
    candidates = []
    for option in options:
        limit = loop_gain_limit(0 if option.compensated else loop.delay)
        cap = min(limit / control_dt, option.lag_limit)
        noise = [
            surface_noise(option, a, b, control_dt, rate_filter_time)
            for a, b in zip(gains.kp, gains.kd, strict=True)
        ]
        s_noise = np.array([(x.level, x.change) for x in noise]).T
        r_noise = np.array([(x.rate_level, x.rate_change) for x in noise]).T
        rate, r_used = _sized(base / rate_loop_gain, gain, r_noise, np.asarray(allowance) / math.sqrt(2.0))
        left = np.sqrt(np.maximum(np.square(allowance) - np.square(r_used), 0.0))
        surface, s_used = _sized(base / cap, gain, s_noise, left)
        scales = ReachingScales(
            surface_scale=surface,
            rate_scale=rate,
            bandwidth=base / surface,
            loop=option.loop,
            noise_torque=np.hypot(s_used[0], r_used[0]),
            noise_change=np.hypot(s_used[1], r_used[1]),
            loop_gain_limit=limit,
            compensated=option.compensated,
        )
        candidates.append((option, scales))
    if per_joint_given:  # one setting per joint, given: each joint takes its own
        given = np.array(fixed)
        return _per_joint(candidates, lambda o, s: np.where(given == o.setting, 0.0, np.inf), field)
    if not fast:  # the fastest estimator, alone
        return candidates[0][1]
    if predicted_error is None or loop.velocity != "observer":
        return max(candidates, key=lambda c: float(np.min(c[1].bandwidth)))[1]
    return _per_joint(candidates, predicted_error, "observer_bandwidth")


def surface_limits(
    bandwidth: Vector, loop: DigitalLoop, loop_gain_limit: float, control_dt: float
) -> list[str]:
    """What set each joint's S in :func:`size_reaching_law`, from its loop bandwidth ω_j: ``"rate"``
    where the loop gain per period did (ω_j = ρ/T, so S ∝ T), ``"lag"`` where a filtered
    difference's lag did (ω_j = 1/(4τ) below ρ/T), ``"noise"`` where the noise allowance widened S
    past both (ω_j below them)."""
    n = np.size(bandwidth)
    rate = loop_gain_limit / control_dt
    times = loop.velocity_filter_time if loop.velocity == "difference" else 0.0
    lags = [lag_limit(float(t)) for t in np.broadcast_to(np.asarray(times or 0.0, dtype=float), (n,))]
    return [
        "noise" if w < min(rate, lag) * (1.0 - 1e-6) else "rate" if rate <= lag else "lag"
        for w, lag in zip(np.asarray(bandwidth, dtype=float), lags, strict=True)
    ]


def _per_joint(
    candidates: list[tuple[Sensing, ReachingScales]],
    predicted_error: Callable[[Sensing, Vector], Vector],
    field: str,
) -> ReachingScales:
    """Each joint's scales from the estimator setting (the loop's ``field``) of least predicted
    error (ties: smaller S, then the faster estimator)."""
    errors = np.array([predicted_error(o, s.surface_scale) for o, s in candidates])
    surfaces = np.array([s.surface_scale for _, s in candidates])
    lags = np.array([o.lag for o, _ in candidates])
    best = np.array([np.lexsort((lags, surfaces[:, j], errors[:, j]))[0] for j in range(surfaces.shape[1])])

    def pick(field: str) -> Vector:
        return np.array([getattr(candidates[k][1], field)[j] for j, k in enumerate(best)])

    settings = tuple(float(candidates[k][0].setting) for k in best)
    first = candidates[int(best[0])][1]
    chosen = settings[0] if len(set(settings)) == 1 else settings
    return ReachingScales(
        surface_scale=pick("surface_scale"),
        rate_scale=pick("rate_scale"),
        bandwidth=pick("bandwidth"),
        loop=(
            replace(first.loop, observer_bandwidth=chosen)
            if field == "observer_bandwidth"
            else replace(first.loop, velocity_filter_time=chosen)
        ),
        noise_torque=pick("noise_torque"),
        noise_change=pick("noise_change"),
        loop_gain_limit=first.loop_gain_limit,
        compensated=first.compensated,
    )


def _sized(smallest: Vector, gain: Vector, noise: Vector, allowance: Vector) -> tuple[Vector, Vector]:
    """A scale at least ``smallest`` whose noise torques K σ/scale stay within ``allowance``.

    ``noise`` and ``allowance`` hold (level, change) rows; returns the scale and the noise
    torque (level, change) it lets through [N·m].
    """
    scale = np.maximum.reduce([smallest, gain * noise[0] / allowance[0], gain * noise[1] / allowance[1]])
    return scale, gain * noise / scale
