"""The linearized sampled loop of :class:`afsmc.design.loop_model.LoopStep`, compiled: every lane
of every corner through every control period in one call.

It repeats :meth:`~afsmc.design.loop_model.LoopStep.advance` operation for operation (its sums in
another order: the digits agree to rounding, ``tests/test_loop_kernel.py``), with the torques sent
but not yet applied as a ring.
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
    observer: np.ndarray,
    transition: np.ndarray,
    kick: np.ndarray,
    jacobians: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    weight: np.ndarray,
) -> np.ndarray:
    """e at every period, [corner, lane, sample, joint], from rest, under ``torque`` [corner, lane,
    sample, joint]; ``model``, ``model_inverse`` [sample, i, j] (B̂, B̂⁻¹), ``inverse`` [corner,
    sample, i, j] (B_p⁻¹); ``gains`` [slope, K_p, K_i, K_d] per joint; ``delay`` periods of the
    torque; an observer when its gain ``observer`` [joint, 4] is not empty (``transition`` [4, 4] and
    ``kick`` [4] its prediction over a period), which predicts over the torques sent and delays them
    whole (without one only u waits); less J times (e, ė) when ``jacobians`` [corner, knot, joint,
    2·joint] is not empty, J linear between the knots ``low`` and ``high`` of each sample with
    ``weight`` on the higher."""
    corners, lanes, count, n = torque.shape
    observed, coupled = observer.shape[1] > 0, jacobians.shape[1] > 0
    slope, kp, ki, kd = gains[0], gains[1], gains[2], gains[3]
    h = period
    out = np.empty(torque.shape)
    e, v, integral = np.zeros(n), np.zeros(n), np.zeros(n)
    estimate, applied, ahead, step = np.zeros((n, 4)), np.zeros(n), np.zeros((n, 4)), np.zeros(4)
    queue = np.zeros((max(delay, 1), 2 * n))  # f in the first half (with an observer), u in the second
    e_hat, v_hat, u, feedback = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    force, acceleration, nominal = np.zeros(n), np.zeros(n), np.zeros(n)
    for c in range(corners):
        for lane in range(lanes):
            for state in (e, v, integral, applied):
                state[:] = 0.0
            estimate[:] = 0.0
            queue[:] = 0.0
            for k in range(count):
                out[c, lane, k] = e
                e_hat[:] = e
                v_hat[:] = v
                if observed:
                    for j in range(n):  # predict over the last period, correct with the measured e
                        for a in range(4):
                            step[a] = kick[a] * applied[j]
                            for b in range(4):
                                step[a] += transition[a, b] * estimate[j, b]
                        innovation = e[j] - step[0]
                        for a in range(4):
                            estimate[j, a] = step[a] + innovation * observer[j, a]
                            ahead[j, a] = estimate[j, a]
                    for i in range(delay):  # predict over the torques sent, oldest first
                        slot = (k + i) % delay
                        for j in range(n):
                            total = queue[slot, j]
                            for m in range(n):
                                total += queue[slot, n + m] * model_inverse[k, j, m]
                            nominal[j] = -total
                        for j in range(n):
                            for a in range(4):
                                step[a] = kick[a] * nominal[j]
                                for b in range(4):
                                    step[a] += transition[a, b] * ahead[j, b]
                            for a in range(4):
                                ahead[j, a] = step[a]
                    for j in range(n):
                        e_hat[j], v_hat[j] = ahead[j, 0], ahead[j, 1]
                for j in range(n):
                    integral[j] = integral[j] + h * e_hat[j]
                    u[j] = slope[j] * (kp[j] * e_hat[j] + ki[j] * integral[j] + kd[j] * v_hat[j])
                for j in range(n):
                    feedback[j] = (kp[j] * v_hat[j] + ki[j] * e_hat[j]) / kd[j]
                if delay:
                    slot = k % delay
                    for j in range(n):
                        u[j], queue[slot, n + j] = queue[slot, n + j], u[j]
                        if observed:
                            feedback[j], queue[slot, j] = queue[slot, j], feedback[j]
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
                if observed:
                    for i in range(n):
                        total = feedback[i]
                        for j in range(n):
                            total += u[j] * model_inverse[k, i, j]
                        applied[i] = -total
                for j in range(n):
                    e[j], v[j] = e[j] + h * v[j] + 0.5 * h * h * acceleration[j], v[j] + h * acceleration[j]
    return out
