"""The compiled parts of a simulation step: sensor, actuators, unmodelled torques, Euler, logging.

Like :mod:`afsmc.control.kernels.law`, every function works on a batch of runs and repeats
the numpy code of the reference loop (:mod:`afsmc.simulation.simulator`,
:class:`~afsmc.simulation.plants.plant.Plant`, :class:`~afsmc.simulation.sensor.Sensor`)
operation for operation. Arrays: ``joint`` [run, field, joint] (with the true state and
the torque handed to ABA), ``run`` [run, field], ``series`` [run, row, joint] (pre-drawn
noise, then the delay queue), ``signals`` (the control kernel's, [signal, run, joint]) and
``log`` [field, run, step, joint].

Every numba function here calls only functions of this module: numba's cache is
invalidated by changes to a function's own file only. For the same reason the positions
of the control kernel's signals are written here again (``tests/test_fast_loop.py``
checks them against :data:`afsmc.control.kernels.law.SIGNALS`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from afsmc.core.types import Vector

#: Rows of the control kernel's signals this module reads or writes.
SIGNAL_Q, SIGNAL_DQ, SIGNAL_COMMAND, SIGNAL_S, SIGNAL_GAIN, SIGNAL_UR = 0, 1, 3, 4, 5, 6

# Per-joint fields: parameters, state, then the true state and the torque ABA gets.
VISCOUS, COULOMB, WEIGHT, LIMIT, NOISE, ALPHA = range(6)
APPLIED, COMMAND, PREVIOUS, VELOCITY = range(6, 10)
Q, DQ, LOAD = range(10, 13)
JOINT_FIELDS = 13

# Per-run fields: loop settings, plant and sensor settings, then state.
DT, HOLD, STEPS, SPEED_SQUARED, FRICTION, DISTURBANCE, LIMITED, LAG, ACTUATOR_NOISE = range(9)
DYNAMIC, SENSOR, NOISE_Q, NOISE_DQ, QUANTIZATION, DELAY, DIFFERENCE, PERIOD, CHANNELS = range(9, 18)
SENSOR_ROWS, QUEUE_ROWS = 18, 19
STATUS, LAST, STARTED, QUEUE_HEAD, QUEUE_LENGTH, SAMPLE = range(20, 26)
SHIFT = 26
RUN_FIELDS = 27
#: Values of ``run[:, STATUS]``.
RUNNING, DIVERGED = 0.0, 1.0

# Rows of ``log``; q_d and q̇_d are filled after the loop.
L_Q, L_DQ, L_S, L_TAU, L_GAIN, L_UR, L_QD, L_DQD = range(8)
LOG_FIELDS = 8

_jit = njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _saturate(joint: Vector, run: Vector, r: int, j: int, tau: float) -> float:
    """``np.clip(τ, -limit, limit)`` when the plant saturates, else τ [N·m]."""
    if run[r, LIMITED] == 0.0:
        return tau
    limit = joint[r, LIMIT, j]
    return min(max(tau, -limit), limit)


@_jit
def measure(joint: Vector, run: Vector, series: Vector, signals: Vector) -> None:
    """What each active run's controller gets at its next control sample: (q, q̇), or the sensor's."""
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING:
            continue
        if run[r, SENSOR] == 0.0:
            signals[SIGNAL_Q, r] = joint[r, Q]
            signals[SIGNAL_DQ, r] = joint[r, DQ]
            continue
        row = int(run[r, SENSOR_ROWS] + run[r, SAMPLE] * run[r, CHANNELS])
        noise_q, noise_dq, step = run[r, NOISE_Q], run[r, NOISE_DQ], run[r, QUANTIZATION]
        for j in range(joint.shape[2]):
            q, dq = joint[r, Q, j], joint[r, DQ, j]
            if noise_q > 0.0:
                q = q + (0.0 + noise_q * series[r, row, j])
            if step != 0.0:
                q = step * np.round(q / step)
            if run[r, DIFFERENCE] != 0.0:
                raw = (q - joint[r, PREVIOUS, j]) / run[r, PERIOD]
                velocity = joint[r, VELOCITY, j]
                dq = velocity + joint[r, ALPHA, j] * (raw - velocity)
                joint[r, VELOCITY, j] = dq
                joint[r, PREVIOUS, j] = q
            elif noise_dq > 0.0:
                dq = dq + (0.0 + noise_dq * series[r, row + (noise_q > 0.0), j])
            signals[SIGNAL_Q, r, j] = q
            signals[SIGNAL_DQ, r, j] = dq
        run[r, SAMPLE] += 1.0


@_jit
def _hold_command(joint: Vector, run: Vector, series: Vector, signals: Vector, r: int) -> None:
    """The command held until the next sample: the controller's, or through saturation and delay."""
    n = joint.shape[2]
    if run[r, SENSOR] == 0.0:
        joint[r, COMMAND] = signals[SIGNAL_COMMAND, r]
        return
    delay = int(run[r, DELAY])
    for j in range(n):
        joint[r, COMMAND, j] = _saturate(joint, run, r, j, signals[SIGNAL_COMMAND, r, j])
    if delay == 0:
        return
    head, length = int(run[r, QUEUE_HEAD]), int(run[r, QUEUE_LENGTH])
    base = int(run[r, QUEUE_ROWS])
    series[r, base + (head + length) % (delay + 1)] = joint[r, COMMAND]
    length += 1
    joint[r, COMMAND] = series[r, base + head]
    if length > delay:
        head, length = (head + 1) % (delay + 1), length - 1
    run[r, QUEUE_HEAD], run[r, QUEUE_LENGTH] = head, length


@_jit
def _disturbance_shape(t: float) -> float:
    """``afsmc.model.uncertainty.paper_disturbance_shape`` [N·m]."""
    steps = (20.0 if t >= 0.5 else 0.0) + (20.0 if t >= 1.0 else 0.0)
    return 20.0 + 2.0 * math.sin(20.0 * (t - 1.0)) + 30.0 * math.sin(10.0 * (t - 0.5)) + steps


@_jit
def act(k: int, joint: Vector, run: Vector, series: Vector, signals: Vector, log: Vector) -> None:
    """Step k of each active run: hold the new command, actuate, log, and the torque ABA gets.

    The torque ABA gets, τ − friction(q̇) − τ_d(t), is left in ``joint[:, LOAD]``.
    """
    t = k * run[0, DT]
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING:
            continue
        shape = _disturbance_shape(t - run[r, SHIFT])
        control = k % int(run[r, HOLD]) == 0
        if control:
            _hold_command(joint, run, series, signals, r)
        fresh = run[r, STARTED] == 0.0 or run[r, LAG] == 0.0
        coefficient = run[r, DT] / (run[r, LAG] + run[r, DT])
        for j in range(joint.shape[2]):
            if control or run[r, DYNAMIC] != 0.0:
                target = _saturate(joint, run, r, j, joint[r, COMMAND, j])
                applied = joint[r, APPLIED, j]
                applied = target if fresh else applied + coefficient * (target - applied)
                joint[r, APPLIED, j] = applied
                tau = applied
                if run[r, ACTUATOR_NOISE] != 0.0:
                    draw = 0.0 + 1.0 * series[r, k, j]
                    tau = _saturate(joint, run, r, j, applied + draw * joint[r, NOISE, j])
            else:
                tau = log[L_TAU, r, k - 1, j]
            dq = joint[r, DQ, j]
            log[L_Q, r, k, j], log[L_DQ, r, k, j] = joint[r, Q, j], dq
            log[L_S, r, k, j], log[L_TAU, r, k, j] = signals[SIGNAL_S, r, j], tau
            log[L_GAIN, r, k, j], log[L_UR, r, k, j] = signals[SIGNAL_GAIN, r, j], signals[SIGNAL_UR, r, j]
            external = 0.0
            if run[r, FRICTION] != 0.0:
                sign = 1.0 if dq > 0.0 else (-1.0 if dq < 0.0 else (0.0 if dq == 0.0 else dq))
                external = joint[r, VISCOUS, j] * dq + joint[r, COULOMB, j] * sign
            if run[r, DISTURBANCE] != 0.0:
                external = external + joint[r, WEIGHT, j] * shape
            joint[r, LOAD, j] = tau - external
        if control or run[r, DYNAMIC] != 0.0:
            run[r, STARTED] = 1.0


@_jit
def advance(k: int, joint: Vector, run: Vector, series: Vector, signals: Vector, ddq: Vector) -> int:
    """Semi-implicit Euler from step k to k + 1 with the accelerations ``ddq`` [run, joint].

    A run whose speed norm passes the limit (or turns non-finite) stops, at step k; the
    others measure their next control sample. Returns how many runs stopped.
    """
    stopped = 0
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING:
            continue
        dt = run[r, DT]
        speed = 0.0
        for j in range(joint.shape[2]):
            dq = joint[r, DQ, j] + dt * ddq[r, j]
            joint[r, DQ, j] = dq
            joint[r, Q, j] = joint[r, Q, j] + dt * dq
            speed += dq * dq
        if not speed <= run[r, SPEED_SQUARED]:
            run[r, STATUS], run[r, LAST] = DIVERGED, k
            stopped += 1
    if (k + 1) % int(run[0, HOLD]) == 0:
        measure(joint, run, series, signals)
    return stopped
