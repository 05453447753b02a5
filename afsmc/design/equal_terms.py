"""One gain rule for every controller of a comparison: the same budget, loop gain and surface.

Each law's own design rule (``docs/decisions.md``) gives them different shares of what the
robot and the loop allow: the paper's relay takes K_r = 15000 N·m on its arm where the fuzzy
laws' layer is sized for 7500, and derived designs give the relay K_low, half the budget. For
a comparison every controller of a design gets its gains from one rule instead:

- the surface (λ) and the equivalent control are the design's, for every controller;
- the torque budget is K̄ = the design's K_high (the whole budget τ̄ − max|u_eq| in derived
  mode, the paper's 7500 N·m on its arm), and the layer Φ = S is the one the design sizes for
  it, so that the slope K̄/S gives the per-period loop gain ρ at the worst inertia;
- each reaching law's torque reaches K̄ at the layer's edge |s| = Φ (the relay's at once), with
  the slope K̄/Φ: K_r = K̄ for ``smc`` and ``smc-bl`` (Φ = S), K_f = K̄ for ``fsmc``, [K_low, K̄]
  for ``afsmc``. The two laws with a term that learns Δ (the observer's estimate, STA's
  integral, each up to Δ̄) leave it that room: ``smc-dob`` takes K_r = K̄ − Δ̄ with its layer
  shrunk alike (the same slope), ``smc-sta`` α = (K̄ − Δ̄)/√Φ (the design's α where that is
  larger) and the design's β. ``ctc``'s linear law takes ω = the loop bandwidth, the same
  per-period loop gain (:mod:`afsmc.design.computed_torque`); its torque has no ceiling of its
  own, so a comparison must hold it to the budget by measuring it.

:class:`Shares` moves a law inside those limits, never outside them: a smaller K with the layer
shrunk alike (the slope, hence the loop gain, is kept), AFSMC's K_low, STA's β and the
observer's bandwidth. The defaults are the rule itself; a tuner searches the others.
Gains a scenario fixes (``k_r``, ``k_f``) are kept.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from afsmc.core.types import Vector
from afsmc.core.validation import number, positive_float
from afsmc.design.bounds import sliding_error_bound, surface_to_error_gain
from afsmc.design.disturbance_observer import OBSERVER_BANDWIDTH_FACTOR, ObserverDesign, observer_design
from afsmc.design.gains import supervisor_scales
from afsmc.design.sizing import Design
from afsmc.design.sliding_dynamics import SlidingDynamics, sliding_dynamics
from afsmc.design.super_twisting import twisting_gains


@dataclass(frozen=True)
class Shares:
    """Where a controller sits inside the rule's limits (the defaults are the rule).

    Attributes:
        gain: K/K̄, the share of the torque budget the law reaches at its layer's edge (0, 1].
        low: AFSMC's K_low as a multiple of the design's, at most K [-].
        integral: STA's β as a multiple of the design's [-].
        observer: The observer's bandwidth ℓ as a multiple of the design's, before its cap [-].
    """

    gain: float = 1.0
    low: float = 1.0
    integral: float = 1.0
    observer: float = 1.0

    def __post_init__(self) -> None:
        number("shares.gain", self.gain, positive=True, maximum=1.0)
        for name in ("low", "integral", "observer"):
            positive_float(f"shares.{name}", getattr(self, name))


@dataclass(frozen=True)
class ComparedGains:
    """The gains every controller of a design gets under the rule.

    Attributes:
        plan: The design with the rule's K_r, K_f, supervisor range, layer S and Ṡ, and the
            supervisor's scales (what ``build_controller`` reads).
        shares: The shares they were set with.
        root_gain: STA's α [N·m per unit of s^{1/2}].
        integral_gain: STA's β [N·m/s].
        observer: The observer of ``smc-dob``.
        observer_gain: ``smc-dob``'s K_r [N·m].
        observer_layer: ``smc-dob``'s Φ (units of s).
        dynamics: The design's sliding dynamics (:mod:`afsmc.design.sliding_dynamics`).
    """

    plan: Design
    shares: Shares
    root_gain: Vector
    integral_gain: Vector
    observer: ObserverDesign
    observer_gain: Vector
    observer_layer: Vector
    dynamics: SlidingDynamics

    @property
    def budget(self) -> Vector:
        """K, the torque each law reaches at its layer's edge [N·m]."""
        return self.plan.kf_high

    def loop_gains(self) -> dict[str, float]:
        """Per-period loop gain of each controller at its layer's edge [-] (NaN for the relay).

        The linear laws share the design's (the slope K/S is the one S is sized for); STA's is
        T b_max α/√Φ, its s loop's at |s| = Φ; CTC's is T ω. ``smc-dob``'s is the larger of the
        layer's and the observer's own T ℓ b_max/b̂: with b = b̂ its loop's poles are b K/Φ and ℓ.
        """
        plan = self.plan
        linear = plan.loop_gain
        b_max = self.dynamics.coefficient_high
        spread = b_max / self.observer.coefficient
        return {
            "ctc": plan.ctc.loop_gain(plan.control_dt),
            "smc": float("nan"),
            "smc-bl": linear,
            "fsmc": linear,
            "afsmc": linear,
            "smc-sta": float(np.max(plan.control_dt * b_max * self.root_gain / np.sqrt(plan.surface_scale))),
            "smc-dob": max(linear, float(np.max(plan.control_dt * self.observer.bandwidth * spread))),
        }


def equal_terms(plan: Design, shares: Shares = Shares()) -> ComparedGains:
    """The rule of the module docstring applied to a design, with the given shares."""
    top = shares.gain * plan.kf_high
    low = np.minimum(shares.low * plan.kf_low, top)
    scenario = plan.scenario
    layer = shares.gain * plan.surface_scale
    gains = plan.gains
    bound = sliding_error_bound(
        surface_to_error_gain(gains.kp, gains.ki, gains.kd), layer, plan.uncertainty.total, low
    )
    error_scale, error_rate_scale = supervisor_scales(scenario, gains, bound)
    ruled = replace(
        plan,
        k_r=top.copy() if scenario.k_r is None else plan.k_r,
        k_f=top.copy() if scenario.k_f is None else plan.k_f,
        kf_low=low,
        kf_high=top,
        surface_scale=layer,
        rate_scale=shares.gain * plan.rate_scale,
        error_scale=error_scale,
        error_rate_scale=error_rate_scale,
    )
    learned = np.maximum(top - plan.uncertainty.total, 1e-9 * top)  # room left beside a learned Δ
    dyn = sliding_dynamics(plan)
    root, integral = twisting_gains(plan, dyn)
    return ComparedGains(
        ruled,
        shares,
        np.maximum(root, learned / np.sqrt(layer)),
        shares.integral * integral,
        observer_design(plan, shares.observer * OBSERVER_BANDWIDTH_FACTOR, dyn),
        learned,
        layer * learned / top,
        dyn,
    )
