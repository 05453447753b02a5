"""Gains of the super-twisting algorithm from the design, and its Lyapunov bounds.

Per joint the law is u_r = α |s|^{1/2} sign(s) + v, v̇ = β sign(s), on the sliding dynamics
ṡ = −b (u_r + Δ) (:mod:`afsmc.design.sliding_dynamics`). With x₁ = s and x₂ = −b (v + Δ),

.. math:: \\dot x_1 = -k_1 |x_1|^{1/2}\\operatorname{sign} x_1 + x_2, \\qquad
          \\dot x_2 = -k_2 \\operatorname{sign} x_1 + \\rho(t), \\qquad |\\rho| \\le L

with k₁ = b α, k₂ = b β and L = b D̄ (D̄ the rate bound of Δ). Moreno and Osorio's quadratic
Lyapunov function V = ζᵀPζ, ζ = (|x₁|^{1/2} sign x₁, x₂), P = ½[[4k₂ + k₁², −k₁], [−k₁, 2]]
(IEEE TAC 57(4), 2012) gives, with the perturbation taken at its worst,

.. math:: \\dot V \\le -|\\zeta_1|^{-1}\\,|\\zeta|^\\top \\tilde Q\\,|\\zeta|, \\qquad
          \\tilde Q = \\begin{bmatrix} k_1 k_2 + k_1^3/2 - L k_1 & -(k_1^2/2 + L) \\\\
          -(k_1^2/2 + L) & k_1/2 \\end{bmatrix}

and Q̃ > 0 exactly when k₂ > 3L + 2L²/k₁² (:func:`integral_gain_needed`). Then
V̇ ≤ −γ√V with the γ of :func:`decay_rate` (at least λ_min(Q̃)/√λ_max(P), and far larger
for gains of unequal scale): s and ṡ reach zero within 2√V(0)/γ (:func:`convergence_time`),
and V never grows, so |s| ≤ V(0)/(2k₂ + k₁²/4) (:func:`peak_surface`: the smallest V at a
given s).

The design takes k₁ = c √L and k₂ = (1 + μ)(3 + 2/c²) L at the smallest coefficient b_min,
with μ the design's sliding margin; a larger b only raises both gains, for which the
condition holds a fortiori. c = 2: a larger c shortens the bound on the convergence time
little (by a fifth from c = 2 to c = 4) and widens the band the sampled loop moves within,
(T b α)², as c².
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.sizing import Design
from afsmc.design.sliding_dynamics import SlidingDynamics, sliding_dynamics

#: c in k₁ = c √L (see the module docstring).
ROOT_GAIN_FACTOR = 2.0
#: Values of the control coefficient, log-spaced over [b_min, b_max], the recovery time is taken over.
COEFFICIENT_SAMPLES = 9


def integral_gain_needed(k1: float, rate: float) -> float:
    """3L + 2L²/k₁²: k₂ must exceed it for finite-time convergence (Moreno and Osorio, 2012)."""
    return 3.0 * rate + 2.0 * rate * rate / (k1 * k1)


def lyapunov_matrices(k1: float, k2: float, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """(P, Q̃) of the module docstring for gains k₁, k₂ and the perturbation bound L = ``rate``."""
    p = 0.5 * np.array([[4.0 * k2 + k1 * k1, -k1], [-k1, 2.0]])
    cross = 0.5 * k1 * k1 + rate
    q = np.array([[k1 * k2 + 0.5 * k1**3 - rate * k1, -cross], [-cross, 0.5 * k1]])
    return p, q


def decay_rate(k1: float, k2: float, rate: float, directions: int = 2048) -> float:
    """The largest γ with V̇ ≤ −γ√V from the bound on V̇; 0 when the gains do not meet the condition.

    Both sides are homogeneous of degree two in ζ, so γ is the minimum over the directions of
    |ζ|ᵀQ̃|ζ| / (|ζ₁| √(|ζ|ᵀP₊|ζ|)) in the first quadrant, P₊ being P with its off-diagonal
    term made positive (the sign pattern of ζ that makes V largest). The minimum over a grid
    of ``directions`` angles is refined on a finer grid around it.
    """
    p, q = lyapunov_matrices(k1, k2, rate)
    if float(np.linalg.eigvalsh(q)[0]) <= 0.0:
        return 0.0
    p_plus = np.abs(p)

    def ratio(angles: np.ndarray) -> np.ndarray:
        u = np.stack([np.cos(angles), np.sin(angles)])
        quadratic = np.einsum("in,ij,jn->n", u, q, u)
        return np.asarray(quadratic / (u[0] * np.sqrt(np.einsum("in,ij,jn->n", u, p_plus, u))))

    step = 0.5 * np.pi / directions
    grid = np.arange(directions) * step
    best = float(grid[int(np.argmin(ratio(grid)))])
    fine = np.linspace(max(best - step, 0.0), min(best + step, 0.5 * np.pi - 1e-12), 257)
    return float(np.min(ratio(fine)))


def lyapunov_value(k1: float, k2: float, s: float, x2: float) -> float:
    """V(ζ) at x₁ = s, x₂ = x2."""
    p, _ = lyapunov_matrices(k1, k2, 0.0)
    zeta = np.array([np.sign(s) * np.sqrt(abs(s)), x2])
    return float(zeta @ p @ zeta)


def convergence_time(k1: float, k2: float, rate: float, s: float, x2: float) -> float:
    """2√V(0)/γ: s and ṡ are zero from then on, from x₁ = s, x₂ = x2 [s] (inf if γ = 0)."""
    gamma = decay_rate(k1, k2, rate)
    return 2.0 * np.sqrt(lyapunov_value(k1, k2, s, x2)) / gamma if gamma > 0.0 else float("inf")


def peak_surface(k1: float, k2: float, s: float, x2: float) -> float:
    """V(0)/(2k₂ + k₁²/4): the largest |s| can become from x₁ = s, x₂ = x2 (V never grows)."""
    return lyapunov_value(k1, k2, s, x2) / (2.0 * k2 + 0.25 * k1 * k1)


def root_and_integral_gains(rate: Vector, coefficient_low: Vector, margin: float) -> tuple[Vector, Vector]:
    """α = c √(D̄/b_min) and β = (1 + μ)(3 + 2/c²) D̄: k₁ = c√L and k₂ above the condition at b_min.

    Args:
        rate: D̄, the bound on the rate of Δ [N·m/s].
        coefficient_low: b_min, the smallest control coefficient.
        margin: μ, the factor by which k₂ exceeds the condition, minus one [-].
    """
    c = ROOT_GAIN_FACTOR
    return c * np.sqrt(rate / coefficient_low), (1.0 + margin) * (3.0 + 2.0 / (c * c)) * rate


@dataclass(frozen=True)
class SuperTwistingGains:
    """The super-twisting law of a design, per joint.

    Attributes:
        root_gain: α, the gain of |s|^{1/2} sign(s) [N·m per unit of s^{1/2}].
        integral_gain: β, the rate of the integral term [N·m/s].
        dynamics: The sliding dynamics they were derived from.
        recovery_time: Time to reach s = ṡ = 0 again after the largest jump of Δ from the
            origin, the longest over :data:`COEFFICIENT_SAMPLES` values of b from b_min to b_max [s].
        peak_surface: The largest |s| after that jump (at b_max, where it is largest) [units of s].
        sampling_band: (T b_max α)², the order of the |s| the sampled loop moves within
            (the O(T²) accuracy of a sampled super-twisting loop: an estimate, not a bound).
    """

    root_gain: Vector
    integral_gain: Vector
    dynamics: SlidingDynamics
    recovery_time: Vector
    peak_surface: Vector
    sampling_band: Vector


def twisting_gains(plan: Design, dyn: SlidingDynamics) -> tuple[Vector, Vector]:
    """(α, β) of each joint from the design's sliding dynamics (:func:`root_and_integral_gains`)."""
    rate = np.maximum(dyn.uncertainty_rate, 1e-9 * np.maximum(plan.effort, 1.0))
    return root_and_integral_gains(rate, dyn.coefficient_low, plan.scenario.targets.sliding_margin)


def super_twisting_gains(plan: Design) -> SuperTwistingGains:
    """α and β of each joint from the design's Δ̄, its rate, the inertia bounds and the period."""
    dyn = sliding_dynamics(plan)
    rate = np.maximum(dyn.uncertainty_rate, 1e-9 * np.maximum(plan.effort, 1.0))
    alpha, beta = twisting_gains(plan, dyn)
    recovery = [
        max(
            convergence_time(b * alpha[j], b * beta[j], b * rate[j], 0.0, b * dyn.jump[j])
            for b in np.geomspace(dyn.coefficient_low[j], dyn.coefficient_high[j], COEFFICIENT_SAMPLES)
        )
        for j in range(plan.robot.nv)
    ]
    b = dyn.coefficient_high
    peak = [peak_surface(b[j] * alpha[j], b[j] * beta[j], 0.0, b[j] * dyn.jump[j]) for j in range(b.size)]
    band = (plan.control_dt * b * alpha) ** 2
    return SuperTwistingGains(alpha, beta, dyn, np.array(recovery), np.array(peak), band)
