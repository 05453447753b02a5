"""The reaching gains and the loop-gain rule of a design.

In ``derived`` mode the gains are shares of the torque budget b = τ̄ − max|u_eq| left after
the equivalent control over the motion: the supervisor's range is [K_low, b] with
K_low = max((1 + μ) Δ̄, b/2) (the sliding condition with margin μ against the uncertainty
bound Δ̄, and at least half the budget), FSMC's fixed gain is the middle of that range, and
SMC's relay, whose chattering grows with its gain, takes the smallest of them, K_low. The
supervisor's inputs are normalized by the error the design predicts, E, and Ė = E K_p/K_d.
"""

from __future__ import annotations

import numpy as np

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint
from afsmc.design.scenario import Scenario, paper_values
from afsmc.design.torque_set import UncertaintyBound

#: The paper's half-width of the supervisor's input universes [rad, rad/s].
PAPER_SUPERVISOR_SCALE = 0.01


def loop_gain_rule(delay: int, inertia_uncertainty: float) -> float:
    """ρ = (1 − δ) d^d/(d + 1)^(d+1): the largest per-period loop gain whose slowest mode does not
    oscillate.

    With a delay of d samples the loop is s_{k+1} = s_k − ρ s_{k−d}, whose dominant root stays
    real and positive up to ρ = d^d/(d+1)^(d+1), a double root there: 1 without delay, 1/4
    with one sample, 4/27 with two (the other roots are smaller; for even d one is negative).
    The factor 1 − δ keeps that on a plant lighter than the model by the stated inertia error δ.
    """
    return (1.0 - inertia_uncertainty) * delay**delay / (delay + 1) ** (delay + 1)


def paper_gains(scenario: Scenario, n: int) -> tuple[Vector, Vector, Vector, Vector]:
    """(K_r, K_f, K_low, K_high) of the paper, with the scenario's overrides [N·m]."""
    paper = paper_values(scenario)
    k_r = per_joint("k_r", paper.k_r if scenario.k_r is None else scenario.k_r, n)
    k_f = per_joint("k_f", paper.k_f if scenario.k_f is None else scenario.k_f, n)
    low, high = paper.kf_range if scenario.kf_range is None else scenario.kf_range
    return k_r, k_f, np.full(n, low), np.full(n, high)


def derived_gains(
    scenario: Scenario, budget: Vector, uncertainty: UncertaintyBound, n: int
) -> tuple[Vector, Vector, Vector, Vector]:
    """(K_r, K_f, K_low, K_high) from the torque budget and the uncertainty bound [N·m]."""
    high = np.maximum(budget, 1e-9)
    wanted = (1.0 + scenario.targets.sliding_margin) * uncertainty.total
    low = np.where(wanted < high, np.maximum(wanted, 0.5 * high), 0.5 * high)
    if scenario.kf_range is not None:
        low, high = np.full(n, scenario.kf_range[0]), np.full(n, scenario.kf_range[1])
    k_f = 0.5 * (low + high) if scenario.k_f is None else per_joint("k_f", scenario.k_f, n)
    k_r = low.copy() if scenario.k_r is None else per_joint("k_r", scenario.k_r, n)
    return k_r, k_f, low, high


def supervisor_scales(scenario: Scenario, gains: SurfaceGains, error_bound: Vector) -> tuple[Vector, Vector]:
    """(E, Ė): the supervisor's input scales [rad, rad/s].

    The scenario's values when given; the paper's ±0.01 with ``supervisor_scale="paper"``;
    otherwise E is the predicted error bound (1 where there is none: the certificate then
    fails) and Ė = E K_p/K_d, the rate of an error of that size at the surface's time scale.
    """
    n = gains.n
    if scenario.error_scale is not None:
        error = per_joint("error_scale", scenario.error_scale, n)
    elif scenario.supervisor_scale == "paper":
        error = np.full(n, PAPER_SUPERVISOR_SCALE)
    else:
        error = np.where(np.isfinite(error_bound), error_bound, 1.0)
    if scenario.error_rate_scale is not None:
        return error, per_joint("error_rate_scale", scenario.error_rate_scale, n)
    if scenario.supervisor_scale == "paper" and scenario.error_scale is None:
        return error, np.full(n, PAPER_SUPERVISOR_SCALE)
    return error, error * gains.kp / gains.kd
