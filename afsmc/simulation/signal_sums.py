"""The sums behind a run's time-domain metrics, sample by sample: after a run, or as the fast loop runs.

One function adds a sample's terms (:func:`_add_sample`): the trapezoidal integrals of |e|,
t|e|, e² and τ², max|e|, Σ τ², the total variations of τ and u_r and the paper's per-sample
sums. :func:`array_sums` adds every sample of signals [step, joint] in step order
(:func:`afsmc.analysis.sums.signal_sums`, for any result); :func:`accumulate` and
:func:`close` add the samples of the fast loop's log as it runs, each once the step after
it is logged, so that a run's result arrives with its sums
(:class:`~afsmc.simulation.result.RunSums`). Both add the same terms in the same order: the
sums are the same to the bit.

Importing this module imports numba. Every numba function here calls only functions of this
module (numba's cache follows a function's own file), so the log's rows and the run's
fields of :mod:`afsmc.simulation.fast.step` are written here again
(``tests/test_sums.py`` checks them).
"""

from __future__ import annotations

from numba import njit

from afsmc.core.types import Vector

#: Rows of the sums, one value per joint each (:mod:`afsmc.analysis.sums` names them too).
IAE, ITAE, ISE, ENERGY, MAX_ERROR, SQUARED_TORQUE, VARIATION, REACHING_VARIATION = range(8)
IAE_PAPER, ITAE_PAPER = 8, 9
ROWS = 10

# Of afsmc.simulation.fast.step: the log's rows, the run's fields and its status.
_L_Q, _L_TAU, _L_UR, _L_QD = 0, 3, 5, 6
_DT, _STEPS, _STATUS, _LAST = 0, 2, 21, 22
_RUNNING = 0.0

_jit = njit(cache=True, error_model="numpy", nogil=True)


@_jit
def _add_sample(
    out: Vector,
    j: int,
    t: float,
    weight: float,
    error: float,
    torque: float,
    torque_before: float,
    reaching: float,
    reaching_before: float,
    later: bool,
    sampled: bool,
) -> None:
    """Add joint j's terms of a sample at time t [s] with trapezoid weight ``weight`` [s] to ``out``.

    ``later`` says the sample has one before it (whose τ and u_r are ``*_before``);
    ``sampled`` that it is one of the paper's per-sample sums.
    """
    magnitude, squared = abs(error), torque * torque
    out[IAE, j] += magnitude * weight
    out[ITAE, j] += magnitude * t * weight
    out[ISE, j] += error * error * weight
    out[ENERGY, j] += squared * weight
    largest = out[MAX_ERROR, j]
    if largest == largest and not largest >= magnitude:  # a NaN stays, as in numpy's max
        out[MAX_ERROR, j] = magnitude
    out[SQUARED_TORQUE, j] += squared
    if later:
        out[VARIATION, j] += abs(torque - torque_before)
        out[REACHING_VARIATION, j] += abs(reaching - reaching_before)
    if sampled:
        out[IAE_PAPER, j] += magnitude
        out[ITAE_PAPER, j] += t * magnitude


@_jit
def array_sums(t: Vector, e: Vector, tau: Vector, u_r: Vector, stride: int, out: Vector) -> None:
    """Add every sample of the signals [step, joint] at times ``t`` [s] to ``out`` [row, joint].

    The per-sample sums take every ``stride``-th sample from the first.
    """
    steps, joints = e.shape
    for k in range(steps):
        # the trapezoid's weight of sample k: half of each time step beside it
        weight = 0.0
        if k + 1 < steps:
            weight += 0.5 * (t[k + 1] - t[k])
        if k > 0:
            weight += 0.5 * (t[k] - t[k - 1])
        before = max(k - 1, 0)
        for j in range(joints):
            _add_sample(
                out, j, t[k], weight, e[k, j], tau[k, j], tau[before, j], u_r[k, j], u_r[before, j],
                k > 0, k % stride == 0,
            )  # fmt: skip


@_jit
def _add_logged(run: Vector, log: Vector, sums: Vector, r: int, k: int, later: bool, stride: int) -> None:
    """Add sample k of run r's log (e = q_d − q) to ``sums[r]``; ``later``: a sample follows it."""
    dt = run[r, _DT]
    t = k * dt  # the result's times, np.arange(steps + 1) * dt
    weight = 0.0
    if later:
        weight += 0.5 * ((k + 1) * dt - t)
    if k > 0:
        weight += 0.5 * (t - (k - 1) * dt)
    before = max(k - 1, 0)
    for j in range(log.shape[3]):
        _add_sample(
            sums[r], j, t, weight, log[_L_QD, r, k, j] - log[_L_Q, r, k, j],
            log[_L_TAU, r, k, j], log[_L_TAU, r, before, j], log[_L_UR, r, k, j], log[_L_UR, r, before, j],
            k > 0, k % stride == 0,
        )  # fmt: skip


@_jit
def accumulate(k: int, run: Vector, log: Vector, sums: Vector, stride: int) -> None:
    """Once step k is logged (q_d too): add sample k − 1 of each run that logged k to ``sums``."""
    if k == 0:
        return
    for r in range(run.shape[0]):
        if run[r, _STATUS] == _RUNNING:
            _add_logged(run, log, sums, r, k - 1, True, stride)


@_jit
def close(run: Vector, log: Vector, sums: Vector, stride: int) -> None:
    """After the loop: add each run's last sample (its final step, or the one it diverged at)."""
    for r in range(run.shape[0]):
        last = int(run[r, _STEPS]) if run[r, _STATUS] == _RUNNING else int(run[r, _LAST])
        _add_logged(run, log, sums, r, last, False, stride)
