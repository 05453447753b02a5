"""The disturbance observer of observer-based SMC, from the design.

On the sliding dynamics ṡ = −b̂ (u_r + Δ_l) with the nominal coefficient b̂ (Δ_l lumps the
uncertainty and the error of b̂, :mod:`afsmc.design.sliding_dynamics`), the observer

.. math:: \\hat\\Delta = z - \\frac{\\ell}{\\hat b}\\, s, \\qquad \\dot z = -\\ell\\,(u_r + \\hat\\Delta)

gives d(Δ̂)/dt = ℓ (Δ_l − Δ̂): a first-order estimate of bandwidth ℓ, whose error settles
within D̄/ℓ against a perturbation of rate D̄. The law u_r = −Δ̂ + K_r sat(s/Φ) keeps the
switching gain and the layer of boundary-layer SMC, so that the two differ by the observer
alone: inside the layer s settles within Φ (D̄/ℓ)/K_r of zero instead of Φ Δ̄/K_r, and a
constant Δ leaves no offset at all, whatever its size. With the layer's slope k = K_r/Φ and
any true coefficient b = r b̂ > 0 the loop's characteristic polynomial is
p² + (b k + r ℓ) p + b k ℓ: stable for every r > 0.

ℓ is :data:`OBSERVER_BANDWIDTH_FACTOR` times the surface bandwidth λ (the usual factor between a
disturbance observer and the loop it serves), capped so that its per-period gain T ℓ b_max/b̂
stays within half the design's loop-gain limit ρ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.sizing import Design
from afsmc.design.sliding_dynamics import SlidingDynamics, sliding_dynamics

#: ℓ as a multiple of the surface bandwidth λ [-].
OBSERVER_BANDWIDTH_FACTOR = 10.0


@dataclass(frozen=True)
class ObserverDesign:
    """Observer-based SMC of a design, per joint.

    Attributes:
        coefficient: b̂, the nominal control coefficient K_d (B⁻¹)_jj [units of s per N·m·s].
        bandwidth: ℓ, the observer's bandwidth [rad/s].
        estimate_error: D̄/ℓ, the bound the observer's error settles within against the
            smooth part of Δ [N·m].
    """

    coefficient: Vector
    bandwidth: Vector
    estimate_error: Vector


def observer_design(
    plan: Design, factor: float = OBSERVER_BANDWIDTH_FACTOR, dynamics: SlidingDynamics | None = None
) -> ObserverDesign:
    """b̂ and ℓ of each joint, and the error bound of the estimate (see the module docstring).

    Args:
        plan: The design.
        factor: ℓ as a multiple of λ before the cap [-].
        dynamics: The design's sliding dynamics, when the caller has them already.
    """
    dyn = dynamics or sliding_dynamics(plan)
    spread = dyn.coefficient_high / dyn.coefficient_nominal
    bandwidth = np.minimum(factor * plan.bandwidth, 0.5 * plan.loop_gain_limit / (plan.control_dt * spread))
    return ObserverDesign(dyn.coefficient_nominal, bandwidth, dyn.uncertainty_rate / bandwidth)
