"""Computed torque's error bound over the set: the acceleration error through its surface and its
s-loop (:func:`computed_torque_bound`, one of :func:`afsmc.design.tracking_bounds.error_bounds`)."""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from afsmc.core.types import Vector
from afsmc.design.error_bounds import PASSES, ErrorBound, SetDynamics
from afsmc.design.grid_filters import CausalFilter, joint_max
from afsmc.design.layer_model import SETTLE_FRACTION, rectangle_grid, torque_corners
from afsmc.design.sizing import Design
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty import PAPER_PEAK


def _ctc_kernels(plan: Design, times: Vector) -> tuple[np.ndarray, Vector, Vector]:
    """Computed torque's filter from the acceleration error ε to e, and its ‖·‖₁ and its rate's.

    With τ = B̂ (a_ref + (ω/K_d) s) + n̂, ṡ = −ω s − K_d ε, so e = −H ε with
    H(p) = K_d p / ((K_d p² + K_p p + K_i)(p + ω)). Returns the impulse response of H at ``times``
    [sample, joint] (exact at the samples: the matrix exponential of its companion form), ‖h‖₁
    and the ‖·‖₁ of p H (ė from ε) per joint.
    """
    ctc = plan.ctc
    kp, ki, kd, rate = ctc.surface.kp, ctc.surface.ki, ctc.surface.kd, ctc.rate
    a2, a1, a0 = kp / kd + rate, ki / kd + rate * kp / kd, rate * ki / kd
    matrices = np.zeros((plan.robot.nv, 3, 3))
    matrices[:, 0, 1] = matrices[:, 1, 2] = 1.0
    matrices[:, 2] = -np.column_stack([a0, a1, a2])
    slowest = float(np.min(-np.linalg.eigvals(matrices).real))

    def states(grid: Vector) -> np.ndarray:
        """x(t) = e^{A t} (0, 0, 1) at the evenly spaced ``grid``, [sample, joint, state]: the first
        2^i samples moved on by e^{A h 2^i} (squared each time) give the next 2^i, log₂ N array
        products for N samples where a step per sample is N small ones (x the same to 3e-14 of its
        largest)."""
        power = np.array([expm(m * (grid[1] - grid[0])) for m in matrices])
        out = np.empty((grid.size, plan.robot.nv, 3))
        out[0] = (0.0, 0.0, 1.0)
        filled = 1
        while filled < grid.size:
            count = min(filled, grid.size - filled)
            out[filled : filled + count] = np.einsum("jab,kjb->kja", power, out[:count])
            power = np.einsum("jab,jbc->jac", power, power)
            filled += count
        return out

    fine = np.linspace(0.0, 40.0 / slowest, 40001)
    response = states(fine)
    rate_response = np.einsum("jb,kjb->kj", matrices[:, 1], response)  # C A x: the output's rate
    l1 = np.trapezoid(np.abs(response[:, :, 1]), fine, axis=0)
    rate_l1 = np.trapezoid(np.abs(rate_response), fine, axis=0)
    return states(times)[:, :, 1], l1, rate_l1


def computed_torque_bound(dyn: SetDynamics) -> ErrorBound:
    """CTC: e = −H ε with ε = B_p⁻¹(Δ − ΔB ë) the acceleration error at the set's corners, Δ taken
    at the state (:func:`_ctc_kernels`); the state dependence and the inertia error's feedback as a
    fixed point."""
    plan = dyn.plan
    gains = plan.ctc.surface
    noise, k = dyn.noise_term
    layer = rectangle_grid(plan, dyn.layer.grid)
    basis, times = layer.basis, layer.times
    every = max(1, times.size // 200)
    q = sample(plan.trajectory, times[::every])[0]
    index = np.minimum(np.arange(times.size) // every, q.shape[0] - 1)
    kernel, l1, rate_l1 = _ctc_kernels(plan, times)
    response = CausalFilter(kernel, layer.step)
    worst = np.zeros(plan.robot.nv)
    stated = plan.uncertainty_set
    plants: dict[object, np.ndarray] = {}
    for case in torque_corners(stated):
        if case.mismatch not in plants:
            model = plan.robot.perturbed(case.mismatch)
            plants[case.mismatch] = np.linalg.inv(model.mass_matrices(q))
        acceleration = np.einsum("kij,kj->ki", plants[case.mismatch][index], basis.model_torque(case))
        worst = np.maximum(worst, joint_max(np.abs(response(acceleration, layer.settled))[layer.late]))
    reach = dyn.inverse  # max |B_p⁻¹| over the corners, the motion and the start
    peak = stated.disturbance_scale[1] * basis.disturbance * PAPER_PEAK
    disturbance = l1 * (reach @ peak)
    base = worst + disturbance + noise
    error, omega = dyn.inertia[1], plan.ctc.rate
    position, velocity = dyn.slopes
    # ë = −(K_p ė + K_i e)/K_d − p/(p + ω) ε: the high-pass of ε is its rate over ω where it is
    # smooth, and a jump J decaying at ω, which H turns into at most J max|h|/ω (two steps and a
    # reversal may overlap: twice)
    smooth = reach @ (dyn.uncertain_swing + dyn.disturbance_rate) / omega
    jumps = 2.0 * np.max(np.abs(kernel), axis=0) / omega * (reach @ (error @ (reach @ dyn.jump)))
    epsilon = reach @ plan.uncertainty.total
    bound = base
    for _ in range(PASSES):
        rate = rate_l1 * (epsilon + np.maximum(bound - base, 0.0) / l1)  # ė = p H ε
        state = reach @ (position @ bound + velocity @ rate)
        acceleration_error = smooth + (gains.kp * rate + gains.ki * bound) / gains.kd
        bound = base + jumps + l1 * (state + reach @ (error @ acceleration_error))
    if not np.all(np.isfinite(bound)) or np.any(bound > 1e3):
        return ErrorBound("ctc", noise=noise, quantile=k, reason="the computed-torque error does not settle")
    terms = {"layer": worst + disturbance, "model": bound - base}
    return ErrorBound("ctc", terms, noise, k, SETTLE_FRACTION * plan.scenario.duration)
