"""The linearized sampled loop of :class:`afsmc.design.loop_model.LoopStep`, compiled: every lane
of every corner through every control period in one call.

It repeats :meth:`~afsmc.design.loop_model.LoopStep.advance` operation for operation (its sums in
another order: the digits agree to rounding, ``tests/test_loop_kernel.py``), with the two queues
(the delayed torque, the observer's estimates handed over ``delay`` periods late) as rings.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def run_loop(
    torque: np.ndarray,
    model: np.ndarray,
    model_inverse: np.ndarray,
    inverse: np.ndarray,
    gains: np.ndarray,
    period: float,
    delay: int,
    transition: np.ndarray,
    ahead: np.ndarray,
    kick: np.ndarray,
    handover: int,
    jacobians: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    weight: np.ndarray,
) -> np.ndarray:
    """e at every period, [corner, lane, sample, joint], from rest, under ``torque`` [corner, lane,
    sample, joint]; ``model``, ``model_inverse`` [sample, i, j] (B̂, B̂⁻¹), ``inverse`` [corner,
    sample, i, j] (B_p⁻¹); ``gains`` [slope, K_p, K_i, K_d] per joint; ``delay`` periods of the
    torque; an observer when ``transition`` [joint, 4, 4] is not empty, its estimates handed
    ``handover`` periods late (``ahead`` [2, 4] predicts them, ``kick`` [4] its input); less J times
    (e, ė) when ``jacobians`` [corner, knot, joint, 2·joint] is not empty, J linear between the
    knots ``low`` and ``high`` of each sample with ``weight`` on the higher."""
    corners, lanes, count, n = torque.shape
    observer, coupled = transition.shape[0] > 0, jacobians.shape[1] > 0
    slope, kp, ki, kd = gains[0], gains[1], gains[2], gains[3]
    h = period
    out = np.empty(torque.shape)
    e, v, integral = np.zeros(n), np.zeros(n), np.zeros(n)
    last_d, last_change, eps = np.zeros(n), np.zeros(n), np.zeros((n, 4))
    queue, estimates = np.zeros((max(delay, 1), n)), np.zeros((max(handover, 1), n, 2))
    e_hat, v_hat, u, feedback = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    force, acceleration = np.zeros(n), np.zeros(n)
    d, change, predicted = np.zeros(n), np.zeros(n), np.zeros((n, 2))
    for c in range(corners):
        for lane in range(lanes):
            for state in (e, v, integral, last_d, last_change):
                state[:] = 0.0
            eps[:] = 0.0
            queue[:] = 0.0
            estimates[:] = 0.0
            for k in range(count):
                out[c, lane, k] = e
                e_hat[:] = e
                v_hat[:] = v
                if observer:
                    for j in range(n):
                        for a in range(2):
                            predicted[j, a] = (
                                eps[j, 0] * ahead[a, 0]
                                + eps[j, 1] * ahead[a, 1]
                                + eps[j, 2] * ahead[a, 2]
                                + eps[j, 3] * ahead[a, 3]
                            )
                    slot = k % handover if handover else 0  # the oldest entry of the ring
                    for j in range(n):
                        handed_e = estimates[slot, j, 0] if handover else predicted[j, 0]
                        handed_v = estimates[slot, j, 1] if handover else predicted[j, 1]
                        e_hat[j], v_hat[j] = e[j] + handed_e, v[j] + handed_v
                    if handover:
                        estimates[slot] = predicted
                for j in range(n):
                    integral[j] = integral[j] + h * e_hat[j]
                    u[j] = slope[j] * (kp[j] * e_hat[j] + ki[j] * integral[j] + kd[j] * v_hat[j])
                if delay:
                    slot = k % delay
                    for j in range(n):
                        u[j], queue[slot, j] = queue[slot, j], u[j]
                for j in range(n):
                    feedback[j] = (kp[j] * v_hat[j] + ki[j] * e_hat[j]) / kd[j]
                for i in range(n):
                    total = torque[c, lane, k, i] - u[i]
                    for j in range(n):
                        total -= feedback[j] * model[k, i, j]
                    force[i] = total
                if coupled:
                    below, above, w = low[k], high[k], weight[k]
                    for i in range(n):
                        pull = 0.0
                        for j in range(n):
                            slope_e = (1.0 - w) * jacobians[c, below, i, j] + w * jacobians[c, above, i, j]
                            slope_v = (1.0 - w) * jacobians[c, below, i, n + j] + w * jacobians[
                                c, above, i, n + j
                            ]
                            pull += slope_e * e[j] + slope_v * v[j]
                        force[i] -= pull
                for i in range(n):
                    total = 0.0
                    for j in range(n):
                        total += inverse[c, k, i, j] * force[j]
                    acceleration[i] = total
                if observer:
                    for i in range(n):
                        total = -acceleration[i] - feedback[i]
                        for j in range(n):
                            total -= u[j] * model_inverse[k, i, j]
                        d[i] = total
                        change[i] = 0.0 if k == 0 else d[i] - last_d[i]
                    for j in range(n):
                        jump = change[j] - last_change[j]
                        x0, x1, x2, x3 = eps[j, 0], eps[j, 1], eps[j, 2], eps[j, 3]
                        for a in range(4):
                            eps[j, a] = (
                                transition[j, a, 0] * x0
                                + transition[j, a, 1] * x1
                                + transition[j, a, 2] * x2
                                + transition[j, a, 3] * x3
                                + jump * kick[a]
                            )
                        last_d[j], last_change[j] = d[j], change[j]
                for j in range(n):
                    e[j], v[j] = e[j] + h * v[j] + 0.5 * h * h * acceleration[j], v[j] + h * acceleration[j]
    return out
