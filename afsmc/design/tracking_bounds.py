"""Each controller's error bound over the set, from the terms of :mod:`afsmc.design.error_bounds`.

:func:`error_bounds` is the entry point; one function per kind of law:

- :func:`~afsmc.design.layer_bounds.smooth_bound`: the laws linear in a layer (FSMC,
  boundary-layer SMC), :mod:`afsmc.design.layer_bounds`;
- :func:`~afsmc.design.adaptive_bound.adaptive_bound`: AFSMC, whose gain moves within the range
  its supervisor reaches while the error stays in the bound;
- :func:`relay_bound`: the sampled relay SMC, whose s stays in the band one sample moves it;
- :func:`super_twisting_bound`: the Lyapunov bound on |s| after the largest jump of Δ;
- :func:`afsmc.design.ctc_bound.computed_torque_bound`: CTC, the acceleration error through its
  surface and its s-loop.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from afsmc.design.adaptive_bound import adaptive_bound
from afsmc.design.bounds import surface_to_error_gain
from afsmc.design.ctc_bound import computed_torque_bound
from afsmc.design.error_bounds import BOUNDED, ErrorBound, SetDynamics
from afsmc.design.grid_filters import joint_max
from afsmc.design.layer_bounds import smooth_bound, start_errors
from afsmc.design.layer_model import SETTLE_FRACTION
from afsmc.design.sizing import Design
from afsmc.design.super_twisting import super_twisting_gains


def relay_bound(dyn: SetDynamics) -> ErrorBound:
    """SMC: joint j's s stays within the band one sample moves it, T K_d Σ_k |B_p⁻¹|_jk (K_r + Δ̄)_k
    (1 + d), once every joint's relay dominates what the others push it with."""
    plan, gains = dyn.plan, dyn.plan.gains
    noise, k = dyn.noise_term
    delta, k_r = plan.uncertainty.total, plan.k_r
    others = dyn.inverse @ (k_r + delta) - np.diag(dyn.inverse) * k_r
    dominant = dyn.smallest_diagonal * k_r - others
    if np.any(dominant <= 0.0):
        j = int(np.argmin(dominant))
        reason = f"the relay of joint {plan.robot.joint_names[j]} does not dominate the others' push"
        return ErrorBound("smc", noise=noise, quantile=k, reason=reason, gain_range=(k_r, k_r))
    delay = plan.uncertainty_set.delay[1] + 1
    band = plan.control_dt * gains.kd * (dyn.inverse @ (k_r + delta)) * delay
    transient, reason = start_errors(dyn, band, k_r, k_r)
    if reason:
        return ErrorBound("smc", noise=noise, quantile=k, reason=reason, gain_range=(k_r, k_r))
    terms = {
        "layer": surface_to_error_gain(gains.kp, gains.ki, gains.kd) * band,
        "sampling": dyn.layer.worst_sampling_error(),
        "transient": joint_max(transient),
    }
    return ErrorBound("smc", terms, noise, k, SETTLE_FRACTION * plan.scenario.duration, gain_range=(k_r, k_r))


def super_twisting_bound(dyn: SetDynamics) -> ErrorBound:
    """smc-sta: ‖g‖₁ times the Lyapunov bound on |s| after the largest jump of Δ, and its band."""
    plan, gains = dyn.plan, dyn.plan.gains
    noise, k = dyn.noise_term
    sta = super_twisting_gains(plan)
    surface = surface_to_error_gain(gains.kp, gains.ki, gains.kd)
    transient, reason = start_errors(dyn, sta.peak_surface, plan.k_r, plan.k_r)
    terms = {
        "layer": surface * (sta.peak_surface + sta.sampling_band),
        "sampling": dyn.layer.worst_sampling_error(),
        "transient": joint_max(transient),
    }
    return ErrorBound("smc-sta", terms, noise, k, SETTLE_FRACTION * plan.scenario.duration, reason=reason)


def error_bounds(plan: Design, controllers: tuple[str, ...] = BOUNDED) -> dict[str, ErrorBound]:
    """The error bound of each of ``controllers`` (of :data:`BOUNDED`) over the design's set."""
    dyn = SetDynamics(plan)
    layer = plan.surface_scale
    bounders: dict[str, Callable[[], ErrorBound]] = {
        "ctc": lambda: computed_torque_bound(dyn),
        "smc": lambda: relay_bound(dyn),
        "smc-bl": lambda: smooth_bound(dyn, "smc-bl", plan.boundary_layer, plan.k_r, False),
        "fsmc": lambda: smooth_bound(dyn, "fsmc", layer, plan.k_f, True),
        "afsmc": lambda: adaptive_bound(dyn),
        "smc-sta": lambda: super_twisting_bound(dyn),
    }
    return {name: bounders[name]() for name in BOUNDED if name in controllers}
