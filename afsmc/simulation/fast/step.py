"""The compiled parts of a simulation step: sensor, observer, actuators, unmodelled torques, integrators.

Like :mod:`afsmc.control.kernels.law`, every function works on a batch of runs and repeats
the numpy code of the reference loop (:mod:`afsmc.simulation.simulator`,
:class:`~afsmc.simulation.plants.plant.Plant`, :class:`~afsmc.simulation.sensor.Sensor`)
operation for operation. Arrays: ``joint`` [run, field, joint] (with the true state and
the torque handed to ABA), ``run`` [run, field], ``series`` [run, row, joint] (pre-drawn
noise, then the delay queue), ``signals`` (the control kernel's, [signal, run, joint]) and
``log`` [field, run, step, joint].

Where the reference calls the dynamics in the middle of its arithmetic (the rk4 stages,
the observer's predictions), a function here stops at the call: it leaves the ABA's
arguments in ``joint`` and is called again, with the stage's number, once the caller has
run the ABA (:mod:`afsmc.simulation.fast.loop`).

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
# rk4: the step's torque, its start (q, q̇), the weighted sums of the stages' q̇ and q̈.
TORQUE, BASE_Q, BASE_DQ, SUM_V, SUM_A = range(13, 18)
# Observer: gain on (q, q̇, d, ḋ), estimate, prediction (the nominal ABA's q, q̇, τ), measured q.
GAIN_Q, GAIN_V, GAIN_D, GAIN_RATE = range(18, 22)
EST_Q, EST_V, EST_D, EST_RATE = range(22, 26)
PRED_Q, PRED_V, PRED_D, PRED_TAU, MEASURED = range(26, 31)
JOINT_FIELDS = 31

# Per-run fields: loop settings, plant and sensor settings, then state.
DT, HOLD, STEPS, SPEED_SQUARED, FRICTION, DISTURBANCE, LIMITED, LAG, ACTUATOR_NOISE = range(9)
DYNAMIC, SENSOR, NOISE_Q, NOISE_DQ, QUANTIZATION, DELAY, DIFFERENCE, PERIOD, CHANNELS = range(9, 18)
SENSOR_ROWS, QUEUE_ROWS, OBSERVER = 18, 19, 20
STATUS, LAST, STARTED, QUEUE_HEAD, QUEUE_LENGTH, SAMPLE = range(21, 27)
# OBSERVED: the observer has had a sample; NEXT: the torque sent it predicts with (-1: the one applied).
OBSERVED, NEXT = 27, 28
DISTURBANCE_DELAY = 29
RUN_FIELDS = 30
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
def _encoder(joint: Vector, run: Vector, series: Vector, r: int, j: int, row: int) -> float:
    """The measured position of joint j of run r: the true one plus the sample's noise, quantized [rad]."""
    q = joint[r, Q, j]
    if run[r, NOISE_Q] > 0.0:
        q = q + (0.0 + run[r, NOISE_Q] * series[r, row, j])
    step = run[r, QUANTIZATION]
    if step != 0.0:
        q = step * np.round(q / step)
    return q


@_jit
def measure(joint: Vector, run: Vector, series: Vector, signals: Vector) -> None:
    """What each active run's controller gets at its next control sample: (q, q̇), or the sensor's.

    Runs with an observer are left to :func:`observe`.
    """
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING or run[r, OBSERVER] != 0.0:
            continue
        if run[r, SENSOR] == 0.0:
            signals[SIGNAL_Q, r] = joint[r, Q]
            signals[SIGNAL_DQ, r] = joint[r, DQ]
            continue
        row = int(run[r, SENSOR_ROWS] + run[r, SAMPLE] * run[r, CHANNELS])
        noise_q, noise_dq = run[r, NOISE_Q], run[r, NOISE_DQ]
        for j in range(joint.shape[2]):
            q, dq = _encoder(joint, run, series, r, j, row), joint[r, DQ, j]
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
def _predict(joint: Vector, run: Vector, r: int, ddq: Vector) -> None:
    """One period of the observer's prediction of run r, with the nominal model's q̈ = ``ddq[r]``.

    ``Sensor._step``: a = q̈ + d; q += h q̇ + h²/2 a + h³/6 ḋ; q̇ += h a + h²/2 ḋ; d += h ḋ.
    """
    h = run[r, PERIOD]
    half_square, sixth_cube = 0.5 * h * h, h * h * h / 6.0
    for j in range(joint.shape[2]):
        q, v, d, rate = joint[r, PRED_Q, j], joint[r, PRED_V, j], joint[r, PRED_D, j], joint[r, EST_RATE, j]
        a = ddq[r, j] + d
        joint[r, PRED_Q, j] = q + h * v + half_square * a + sixth_cube * rate
        joint[r, PRED_V, j] = v + h * a + half_square * rate
        joint[r, PRED_D, j] = d + h * rate


@_jit
def _correct(joint: Vector, run: Vector, r: int) -> None:
    """The estimate of run r: the prediction (q, q̇, d, ḋ) plus the gain times the position innovation."""
    for j in range(joint.shape[2]):
        innovation = joint[r, MEASURED, j] - joint[r, PRED_Q, j]
        joint[r, EST_Q, j] = joint[r, PRED_Q, j] + joint[r, GAIN_Q, j] * innovation
        joint[r, EST_V, j] = joint[r, PRED_V, j] + joint[r, GAIN_V, j] * innovation
        joint[r, EST_D, j] = joint[r, PRED_D, j] + joint[r, GAIN_D, j] * innovation
        joint[r, EST_RATE, j] = joint[r, EST_RATE, j] + joint[r, GAIN_RATE, j] * innovation
        joint[r, PRED_Q, j], joint[r, PRED_V, j] = joint[r, EST_Q, j], joint[r, EST_V, j]
        joint[r, PRED_D, j] = joint[r, EST_D, j]


@_jit
def observe(stage: int, joint: Vector, run: Vector, series: Vector, signals: Vector, ddq: Vector) -> int:
    """Stage ``stage`` of the observers' sample (``Sensor._observe``); returns 1 while an ABA is wanted.

    Stage 0 measures; each later stage takes the nominal model's q̈ at the last prediction's
    (q, q̇, τ) from ``ddq`` [run, joint]. The observer predicts over the last period with the
    torque applied (from its second sample on), corrects with the measured position, then
    predicts over the torques sent but not yet applied; the controller gets the state so
    predicted. Each wanted ABA's arguments are left in ``joint[:, PRED_Q]``, ``PRED_V`` and
    ``PRED_TAU``.
    """
    wanted = 0
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING or run[r, OBSERVER] == 0.0:
            continue
        if stage == 0:
            row = int(run[r, SENSOR_ROWS] + run[r, SAMPLE] * run[r, CHANNELS])
            for j in range(joint.shape[2]):
                joint[r, MEASURED, j] = _encoder(joint, run, series, r, j, row)
                joint[r, PRED_Q, j], joint[r, PRED_V, j] = joint[r, EST_Q, j], joint[r, EST_V, j]
                joint[r, PRED_D, j], joint[r, PRED_TAU, j] = joint[r, EST_D, j], joint[r, COMMAND, j]
            run[r, SAMPLE] += 1.0
            if run[r, OBSERVED] != 0.0:
                run[r, NEXT] = -1.0
                wanted = 1
                continue
            run[r, OBSERVED] = 1.0
            _correct(joint, run, r)
            following = 0
        else:
            _predict(joint, run, r, ddq)
            if run[r, NEXT] < 0.0:
                _correct(joint, run, r)
            following = int(run[r, NEXT]) + 1
        if following < run[r, QUEUE_LENGTH]:
            slot = int(run[r, QUEUE_ROWS]) + (int(run[r, QUEUE_HEAD]) + following) % int(run[r, DELAY] + 1)
            joint[r, PRED_TAU] = series[r, slot]
            run[r, NEXT] = following
            wanted = 1
        else:
            signals[SIGNAL_Q, r] = joint[r, PRED_Q]
            signals[SIGNAL_DQ, r] = joint[r, PRED_V]
    return wanted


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
        shape = _disturbance_shape(t - run[r, DISTURBANCE_DELAY]) if run[r, DISTURBANCE] != 0.0 else 0.0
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
            log[L_Q, r, k, j], log[L_DQ, r, k, j] = joint[r, Q, j], joint[r, DQ, j]
            log[L_S, r, k, j], log[L_TAU, r, k, j] = signals[SIGNAL_S, r, j], tau
            log[L_GAIN, r, k, j], log[L_UR, r, k, j] = signals[SIGNAL_GAIN, r, j], signals[SIGNAL_UR, r, j]
            joint[r, TORQUE, j] = tau
            joint[r, LOAD, j] = _load(joint, run, r, j, joint[r, DQ, j], shape)
        if control or run[r, DYNAMIC] != 0.0:
            run[r, STARTED] = 1.0


@_jit
def _load(joint: Vector, run: Vector, r: int, j: int, dq: float, shape: float) -> float:
    """τ − friction(q̇) − τ_d of joint j of run r at speed ``dq``, τ_d's shape at the time given [N·m]."""
    external = 0.0
    if run[r, FRICTION] != 0.0:
        sign = 1.0 if dq > 0.0 else (-1.0 if dq < 0.0 else (0.0 if dq == 0.0 else dq))
        external = joint[r, VISCOUS, j] * dq + joint[r, COULOMB, j] * sign
    if run[r, DISTURBANCE] != 0.0:
        external = external + joint[r, WEIGHT, j] * shape
    return joint[r, TORQUE, j] - external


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
        stopped += _diverged(run, r, k, speed)
    if (k + 1) % int(run[0, HOLD]) == 0:
        measure(joint, run, series, signals)
    return stopped


@_jit
def _diverged(run: Vector, r: int, k: int, speed: float) -> int:
    """Stop run r at step k when its speed norm squared passed the limit (or is NaN); 1 if it stopped."""
    if speed <= run[r, SPEED_SQUARED]:
        return 0
    run[r, STATUS], run[r, LAST] = DIVERGED, k
    return 1


@_jit
def rk4(stage: int, k: int, joint: Vector, run: Vector, series: Vector, signals: Vector, ddq: Vector) -> int:
    """Stage ``stage`` (1 to 4) of the classical Runge-Kutta step k, with stage ``stage``'s q̈ in ``ddq``.

    Stages 1 to 3 leave the next stage's (q, q̇) in ``joint[:, Q]``, ``DQ`` and its torque
    in ``LOAD``, τ held (``_rk4_step`` of the simulator); stage 4 ends the step as
    :func:`advance` does and returns how many runs stopped.
    """
    stopped = 0
    for r in range(joint.shape[0]):
        if run[r, STATUS] != RUNNING:
            continue
        h = run[r, DT]
        half = 0.5 * h
        t = k * h
        weight = 1.0 if stage == 1 or stage == 4 else 2.0
        shape = _disturbance_shape(t + half if stage < 3 else t + h)
        speed = 0.0
        for j in range(joint.shape[2]):
            a, v = ddq[r, j], joint[r, DQ, j]
            if stage == 1:
                joint[r, BASE_Q, j], joint[r, BASE_DQ, j] = joint[r, Q, j], v
                joint[r, SUM_V, j], joint[r, SUM_A, j] = v, a
            else:
                joint[r, SUM_V, j] = joint[r, SUM_V, j] + weight * v
                joint[r, SUM_A, j] = joint[r, SUM_A, j] + weight * a
            q0, v0 = joint[r, BASE_Q, j], joint[r, BASE_DQ, j]
            if stage == 4:
                joint[r, Q, j] = q0 + (h / 6.0) * joint[r, SUM_V, j]
                v = v0 + (h / 6.0) * joint[r, SUM_A, j]
                joint[r, DQ, j] = v
                speed += v * v
                continue
            step = half if stage < 3 else h
            joint[r, Q, j] = q0 + step * v
            joint[r, DQ, j] = v0 + step * a
            joint[r, LOAD, j] = _load(joint, run, r, j, joint[r, DQ, j], shape)
        if stage == 4:
            stopped += _diverged(run, r, k, speed)
    if stage == 4 and (k + 1) % int(run[0, HOLD]) == 0:
        measure(joint, run, series, signals)
    return stopped
