"""The compiled control step: trajectory, error, PID surface, a_ref, reaching law, supervisor.

Every function works on several runs at once, arrays indexed ``[run, field, joint]``
(``joint``), ``[run, field]`` (``run``) and ``[system, cell, corner]`` per run (``cells``);
the field indices are the constants below. Each one repeats, operation for operation, the
numpy code of :mod:`afsmc.control` (same operands, same order, no fast-math), so that the
results are bit for bit those of :meth:`Controller.step <afsmc.control.controllers.Controller.step>`;
``tests/test_control_kernels.py`` checks it.

The equivalent control's RNEA is not here: Pinocchio cannot be called from numba, so the
caller runs it between :func:`prepare` (which leaves a_ref in the signals) and
:func:`react` (which takes u_eq). Nor is a trajectory that is not one of the analytic
motions: for a ``GIVEN`` one the caller writes (q_d, q̇_d, q̈_d) into the signals before
:func:`prepare` (:meth:`~afsmc.control.kernels.control_kernel.ControlKernel.desire`).

Every numba function of this module calls only functions of this module, and the
constants are defined here: numba's cache is invalidated by changes to a function's own
file only.
"""

from __future__ import annotations

import math

from numba import njit

from afsmc.core.types import Vector

#: Rows of the signals array ``[signal, run, joint]`` that the caller and the kernels exchange.
SIGNALS = ("q", "dq", "a_ref", "command", "s", "gain", "u_r", "q_d", "dq_d", "ddq_d")
X_Q, X_DQ, X_AREF, X_COMMAND, X_S, X_GAIN, X_UR, X_QD, X_DQD, X_DDQD = range(len(SIGNALS))

#: Controller kinds (``run[:, KIND]``); those from AFSMC on keep a clock of their own.
CTC, SMC, SMC_BL, FSMC, AFSMC, STA, DOB = range(7)
#: Trajectory kinds (``run[:, TRAJECTORY]``): offset + amplitude · m(t) for the first three;
#: a ``GIVEN`` one is evaluated by the caller (its values are in the signals).
COSINE, TANH, QUINTIC, GIVEN = range(4)

# Per-joint fields: parameters, then state. GAIN is K_r, K_f, α (STA), K_r (DOB) or ω/K_d (CTC);
# INTEGRAL_GAIN is β (STA); BANDWIDTH ℓ and INJECTION ℓ/b̂ are the observer's (DOB); INV_C is
# 1/C of a supervisor whose second input is the chattering.
KP, KI, KD, GAIN, INV_LAYER, INV_S, INV_RATE, INV_E, INV_DE, LOW, SPAN = range(11)
HOME, FACTOR, AMPLITUDE, OFFSET, INTEGRAL_GAIN, BANDWIDTH, INJECTION, INV_C = range(11, 19)
# LAW_STATE is the STA's integral v or the observer's z; ESTIMATE is Δ̂, LAST_U the previous u_r;
# CHATTER is the supervisor's low-passed |Δu_r|/h.
INTEGRAL, RATE, LAST_S, FILTERED, E, DE, LAW_STATE, ESTIMATE, LAST_U, CHATTER = range(19, 29)
JOINT_FIELDS = 29

# Per-run fields: parameters, the two fuzzy grids (6 numbers each), then state. The motion's
# two numbers are (ω [rad/s], k) of the cosine and pick-and-place, (duration, t0) [s] of the quintic.
# CHATTER_FILTER is the time constant of the supervisor's chattering (0: its second input is ė).
KIND, TRAJECTORY, HOMED, RATE_FILTER, GAIN_FILTER, MOTION_A, MOTION_B = range(7)
REACHING_GRID, SUPERVISOR_GRID, CHATTER_FILTER = 7, 13, 19
# LAW_T, LAW_STARTED: the reaching law's own clock (the supervisor's, the STA's, the observer's).
ACTIVE, STARTED, LAST_T, LAW_STARTED, LAW_T = range(20, 25)
RUN_FIELDS = 25
#: Systems of ``cells``: the reaching law and the supervisor.
REACHING, SUPERVISOR = 0, 1

_jit = njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _motion(run: Vector, r: int, t: float) -> tuple[float, float, float]:
    """(m, ṁ, m̈) of the run's trajectory at t: its offsets are offset + amplitude · m."""
    kind = run[r, TRAJECTORY]
    if kind == COSINE:
        w = run[r, MOTION_A]
        c = math.cos(w * t)
        return c, -w * math.sin(w * t), -w * w * c
    if kind == QUINTIC:  # the rest-to-rest polynomial of QuinticTrajectory, its operations in order
        duration, t0 = run[r, MOTION_A], run[r, MOTION_B]
        x = min(max((t - t0) / duration, 0.0), 1.0)
        p = math.pow(x, 3.0) * (10.0 - 15.0 * x + 6.0 * x * x)  # libm's pow, as Python's x**3
        dp = 30.0 * x * x * math.pow(1.0 - x, 2.0) / duration
        ddp = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (duration * duration)
        return p, dp, ddp
    k, w = run[r, MOTION_B], run[r, MOTION_A]
    c, s = math.cos(w * t), math.sin(w * t)
    th = math.tanh(k * c)
    sech2 = 1.0 - th * th
    x_dot = -k * w * s
    x_ddot = -k * w * w * c
    return th, sech2 * x_dot, sech2 * x_ddot - 2.0 * th * sech2 * x_dot * x_dot


@_jit
def _desired(
    joint: Vector, run: Vector, r: int, j: int, m: tuple[float, float, float]
) -> tuple[float, float, float]:
    """(q_d, q̇_d, q̈_d) of joint j: home + factor · (offset + amplitude · m) [rad]."""
    a, factor = joint[r, AMPLITUDE, j], joint[r, FACTOR, j]
    q = factor * (joint[r, OFFSET, j] + a * m[0])
    if run[r, HOMED] != 0.0:
        q = joint[r, HOME, j] + q
    return q, factor * (a * m[1]), factor * (a * m[2])


@_jit
def sample_reference(joint: Vector, run: Vector, r: int, dt: float, q_d: Vector, dq_d: Vector) -> None:
    """q_d and q̇_d of run r at t = k·dt for every row k of ``q_d`` and ``dq_d`` (the result's columns).

    Analytic motions only: the caller samples a ``GIVEN`` trajectory itself.
    """
    for k in range(q_d.shape[0]):
        m = _motion(run, r, k * dt)
        for j in range(q_d.shape[1]):
            q_d[k, j], dq_d[k, j], _ = _desired(joint, run, r, j, m)


@_jit
def prepare(t: float, joint: Vector, run: Vector, signals: Vector) -> None:
    """Error, surface and a_ref of every active run from the measured (q, q̇) in ``signals``.

    Leaves s in ``signals[X_S]`` and a_ref = q̈_d + K_d⁻¹(K_p ė + K_i e) in ``signals[X_AREF]``
    (plus (ω/K_d) s for computed torque), the acceleration the caller's RNEA turns into u_eq.
    """
    for r in range(joint.shape[0]):
        if run[r, ACTIVE] == 0.0:
            continue
        given = run[r, TRAJECTORY] == GIVEN
        m = (0.0, 0.0, 0.0) if given else _motion(run, r, t)
        computed = run[r, KIND] == CTC
        started = run[r, STARTED] != 0.0
        h = t - run[r, LAST_T]
        coefficient = h / (run[r, RATE_FILTER] + h)
        for j in range(joint.shape[2]):
            if given:
                q_d, dq_d, ddq_d = signals[X_QD, r, j], signals[X_DQD, r, j], signals[X_DDQD, r, j]
            else:
                q_d, dq_d, ddq_d = _desired(joint, run, r, j, m)
            e = q_d - signals[X_Q, r, j]
            de = dq_d - signals[X_DQ, r, j]
            kp, ki, kd = joint[r, KP, j], joint[r, KI, j], joint[r, KD, j]
            if not started:
                s = kp * e + kd * de
            else:
                joint[r, INTEGRAL, j] += e * h
                s = kp * e + ki * joint[r, INTEGRAL, j] + kd * de
                if h > 0.0:
                    rate = joint[r, RATE, j]
                    joint[r, RATE, j] = rate + coefficient * ((s - joint[r, LAST_S, j]) / h - rate)
            joint[r, LAST_S, j] = s
            joint[r, E, j] = e
            joint[r, DE, j] = de
            signals[X_S, r, j] = s
            a_ref = ddq_d + (kp * de + ki * e) / kd
            signals[X_AREF, r, j] = a_ref + joint[r, GAIN, j] * s if computed else a_ref
        run[r, LAST_T] = t
        run[r, STARTED] = 1.0


@_jit
def _grid(run: Vector, cells: Vector, r: int, system: int, x: float, y: float) -> float:
    """The compiled two-input fuzzy grid (``FuzzySystem.evaluate_scalar``) of one run at (x, y)."""
    base = REACHING_GRID if system == REACHING else SUPERVISOR_GRID
    x_low, x_inv, y_low, y_inv = run[r, base], run[r, base + 1], run[r, base + 2], run[r, base + 3]
    nx, ny = int(run[r, base + 4]), int(run[r, base + 5])
    u = (x - x_low) * x_inv
    u = 0.0 if u < 0.0 else (nx - 1.0 if u > nx - 1.0 else u)
    w = (y - y_low) * y_inv
    w = 0.0 if w < 0.0 else (ny - 1.0 if w > ny - 1.0 else w)
    i = max(min(int(u), nx - 2), 0)  # max(): a NaN input (a diverged run) must not index outside
    k = max(min(int(w), ny - 2), 0)
    f = u - i
    g = w - k
    f1 = 1.0 - f
    g1 = 1.0 - g
    corners = cells[r, system, k * (nx - 1) + i]
    w00 = f1 if f1 < g1 else g1
    w01 = f if f < g1 else g1
    w10 = f1 if f1 < g else g
    w11 = f if f < g else g
    num = w00 * corners[0] + w01 * corners[1] + w10 * corners[2] + w11 * corners[3]
    return num / (w00 + w01 + w10 + w11)


@_jit
def _sign(v: float) -> float:
    """numpy's sign: 0 for ±0, NaN for NaN."""
    if v > 0.0:
        return 1.0
    if v < 0.0:
        return -1.0
    return 0.0 if v == 0.0 else v


@_jit
def react(t: float, joint: Vector, run: Vector, cells: Vector, u_eq: Vector, signals: Vector) -> None:
    """Reaching torque, gain and command τ = u_eq + u_r of every active run, after :func:`prepare`.

    ``u_eq`` is indexed [run, joint] (the caller's RNEA at a_ref).
    """
    for r in range(joint.shape[0]):
        if run[r, ACTIVE] == 0.0:
            continue
        kind = run[r, KIND]
        if kind >= AFSMC:  # AFSMC, STA and DOB keep the reaching law's own clock
            h = t - run[r, LAW_T]
            stepped = run[r, LAW_STARTED] != 0.0
            filtered = stepped and run[r, GAIN_FILTER] != 0.0
            coefficient = h / (run[r, GAIN_FILTER] + h)
            chattering = run[r, CHATTER_FILTER] != 0.0
            chatter_coefficient = h / (run[r, CHATTER_FILTER] + h)
            run[r, LAW_T] = t
            run[r, LAW_STARTED] = 1.0
        for j in range(joint.shape[2]):
            s = signals[X_S, r, j]
            if kind == CTC:
                gain, u_r = 0.0, 0.0
            elif kind == STA:
                sign = _sign(s)
                if stepped:
                    joint[r, LAW_STATE, j] += h * joint[r, INTEGRAL_GAIN, j] * sign
                v = joint[r, LAW_STATE, j]
                u_r = joint[r, GAIN, j] * math.sqrt(abs(s)) * sign + v
                gain = abs(v)
            elif kind == DOB:
                if not stepped:
                    joint[r, LAW_STATE, j] = joint[r, INJECTION, j] * s
                else:
                    pushed = joint[r, LAST_U, j] + joint[r, ESTIMATE, j]
                    joint[r, LAW_STATE, j] -= h * joint[r, BANDWIDTH, j] * pushed
                estimate = joint[r, LAW_STATE, j] - joint[r, INJECTION, j] * s
                layer = min(max(s * joint[r, INV_LAYER, j], -1.0), 1.0)
                u_r = joint[r, GAIN, j] * layer - estimate
                joint[r, ESTIMATE, j] = estimate
                joint[r, LAST_U, j] = u_r
                gain = abs(estimate) + joint[r, GAIN, j]
            elif kind == SMC:
                gain = joint[r, GAIN, j]
                u_r = gain * _sign(s)
            elif kind == SMC_BL:
                gain = joint[r, GAIN, j]
                u_r = gain * min(max(s * joint[r, INV_LAYER, j], -1.0), 1.0)
            else:
                x = s * joint[r, INV_S, j]
                y = joint[r, RATE, j] * joint[r, INV_RATE, j]
                if kind == FSMC:
                    gain = joint[r, GAIN, j]
                else:
                    e = joint[r, E, j] * joint[r, INV_E, j]
                    if chattering:
                        second = joint[r, CHATTER, j] * joint[r, INV_C, j]
                    else:
                        second = joint[r, DE, j] * joint[r, INV_DE, j]
                    sup = _grid(run, cells, r, SUPERVISOR, e, second)
                    target = joint[r, LOW, j] + joint[r, SPAN, j] * sup
                    if filtered:
                        previous = joint[r, FILTERED, j]
                        target = previous + coefficient * (target - previous)
                    joint[r, FILTERED, j] = target
                    gain = target
                u_r = gain * _grid(run, cells, r, REACHING, x, y)
                if kind == AFSMC and chattering:
                    if stepped and h > 0.0:
                        rate = abs(u_r - joint[r, LAST_U, j]) / h
                        c = joint[r, CHATTER, j]
                        joint[r, CHATTER, j] = c + chatter_coefficient * (rate - c)
                    joint[r, LAST_U, j] = u_r
            signals[X_GAIN, r, j] = gain
            signals[X_UR, r, j] = u_r
            signals[X_COMMAND, r, j] = u_eq[r, j] + u_r
