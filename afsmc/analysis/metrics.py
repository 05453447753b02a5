"""Performance indices of a run, one value per joint: tracking accuracy and chattering.

They are computed from the signals at every physics step. A result logged at a lower rate
(:func:`at_log_rate`) keeps the indices of its full-rate signals, and every function here
returns those (a setting other than the kept one is refused: it would need the full log).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from afsmc.analysis import sums
from afsmc.analysis.spectrum import high_power_share
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import positive_float
from afsmc.simulation.result import KeptMetrics, SimulationResult, first_bad_time

#: Default sample time of the paper-style per-sample sums [s].
SAMPLE_TIME = 1e-3
#: Default frequency above which torque power counts as chattering [Hz].
CUTOFF = 50.0


#: The kept indices of each signal a thinned result answers for: (chattering, high-frequency fraction).
_SIGNAL_INDEX = {
    "tau": ("chattering", "high_frequency_fraction"),
    "u_r": ("reaching_chattering", "reaching_high_frequency_fraction"),
}


def _kept(result: SimulationResult, name: str, **settings: float) -> Vector | None:
    """The full-rate value of index ``name`` that a thinned result kept; ``None`` at full rate.

    Raises:
        InvalidParameterError: A setting (``sample_time``, ``cutoff``) differs from the kept one.
    """
    kept = result.kept
    if kept is None:
        return None
    for field, value in settings.items():
        if value != getattr(kept, field):
            raise InvalidParameterError(
                field,
                value,
                f"{getattr(kept, field):g}, the setting of the full-rate metrics kept by this result "
                f"(logged at {result.log_rate:g} Hz; log every step for other settings)",
            )
    if name not in kept.values:
        raise InvalidParameterError("metric", name, "one this thinned result kept (log every step for more)")
    return kept.values[name]


def _rows(values: Vector) -> Vector:
    """A signal [step, joint] as contiguous rows [joint, step]: each sum below runs along a row."""
    return np.ascontiguousarray(np.asarray(values, dtype=float).T)


def _integral(rows: Vector, t: Vector) -> Vector:
    """Trapezoidal integral over time of each row of ``rows`` [joint, step]: Σ_k w_k y_k."""
    if t.size < 2:
        return np.zeros(rows.shape[0])
    half = 0.5 * np.diff(t)
    weights = np.zeros(t.size)
    weights[:-1] += half
    weights[1:] += half
    return np.asarray((rows * weights).sum(axis=1))


def _variation(rows: Vector, duration: float) -> Vector:
    """Σ_k |x_{k+1} − x_k| / duration of each row [joint, step] (0 for a single sample)."""
    if rows.shape[1] < 2:
        return np.zeros(rows.shape[0])
    return np.asarray(np.abs(np.diff(rows, axis=1)).sum(axis=1) / duration)


def _high_fraction(signals: list[Vector], result: SimulationResult, cutoff: float) -> Vector:
    """Share of the power above ``cutoff`` [Hz] of each column of ``signals`` [step, column] of
    ``result``, tapered (:func:`afsmc.analysis.spectrum.high_power_share`); 0 below four samples."""
    t = result.t
    if t.size < 4:
        return np.zeros(sum(s.shape[1] for s in signals))
    return high_power_share([np.asarray(s, dtype=float).T for s in signals], float(t[1] - t[0]), cutoff)


def _stride(result: SimulationResult, sample_time: float) -> int:
    """Steps between the samples of the per-sample sums: ``sample_time`` [s] over the first time step."""
    dt = float(result.t[1] - result.t[0]) if result.t.size > 1 else sample_time
    return max(1, round(positive_float("sample_time", sample_time) / dt))


def iae(result: SimulationResult) -> Vector:
    """Integral of |e| dt [rad·s]."""
    kept = _kept(result, "iae")
    return _integral(np.abs(_rows(result.e)), result.t) if kept is None else kept


def itae(result: SimulationResult) -> Vector:
    """Integral of t |e| dt [rad·s^2]."""
    kept = _kept(result, "itae")
    return _integral(np.abs(_rows(result.e)) * result.t, result.t) if kept is None else kept


def ise(result: SimulationResult) -> Vector:
    """Integral of e^2 dt [rad^2·s]."""
    kept = _kept(result, "ise")
    error = _rows(result.e)
    return _integral(error * error, result.t) if kept is None else kept


def energy(result: SimulationResult) -> Vector:
    """Integral of τ² dt [N²·m²·s]."""
    kept = _kept(result, "energy")
    torque = _rows(result.tau)
    return _integral(torque * torque, result.t) if kept is None else kept


def per_sample_sums(result: SimulationResult, sample_time: float = SAMPLE_TIME) -> tuple[Vector, Vector]:
    """The paper's reading of IAE and ITAE: Σ|e(t_k)| and Σ t_k |e(t_k)| with no dt.

    Samples are taken every ``sample_time`` seconds (t_k = 0, T, 2T, ...), which is how
    Table 4's magnitudes (about 1400 over 12 s) can arise. Units: rad and rad·s.
    """
    sample_time = positive_float("sample_time", sample_time)
    kept = _kept(result, "iae_paper", sample_time=sample_time)
    if kept is not None:
        return kept, _kept(result, "itae_paper")  # type: ignore[return-value]
    stride = _stride(result, sample_time)
    t = result.t[::stride]
    err = np.abs(result.e[::stride])
    return err.sum(axis=0), (t[:, None] * err).sum(axis=0)


def total_variation_rate(result: SimulationResult, signal: str = "tau") -> Vector:
    """Chattering index: Σ|x_{k+1} − x_k| / duration of τ (or of u_r with ``signal="u_r"``) [N·m/s].

    Of τ it includes the smooth variation of u_eq along the motion; of u_r, the reaching
    torque alone, it is the switching the robust term adds.
    """
    kept = _kept(result, _SIGNAL_INDEX.get(signal, (f"chattering of {signal}",))[0])
    return _variation(_rows(getattr(result, signal)), result.duration) if kept is None else kept


def high_frequency_fraction(result: SimulationResult, cutoff: float = CUTOFF, signal: str = "tau") -> Vector:
    """Fraction of the power of τ (or u_r) above ``cutoff`` [Hz] over the tapered run, in [0, 1]."""
    cutoff = positive_float("cutoff", cutoff)
    name = _SIGNAL_INDEX.get(signal, ("", f"high-frequency fraction of {signal}"))[1]
    kept = _kept(result, name, cutoff=cutoff)
    return _high_fraction([getattr(result, signal)], result, cutoff) if kept is None else kept


@dataclass(frozen=True)
class Metrics:
    """All indices of one run, one value per joint (see the functions of this module).

    ``energy`` is ∫τ² dt [N²·m²·s]; the ``reaching_`` indices are those of u_r alone.
    """

    iae: Vector
    itae: Vector
    iae_paper: Vector
    itae_paper: Vector
    ise: Vector
    max_abs_error: Vector
    rms_torque: Vector
    chattering: Vector
    high_frequency_fraction: Vector
    reaching_chattering: Vector
    reaching_high_frequency_fraction: Vector
    energy: Vector

    def to_dict(self) -> dict[str, list[float]]:
        """Plain lists, for JSON."""
        return {key: [float(x) for x in value] for key, value in asdict(self).items()}


def compute_metrics(
    result: SimulationResult, sample_time: float = SAMPLE_TIME, cutoff: float = CUTOFF
) -> Metrics:
    """Every index of a run (those of its full-rate signals, for a thinned result).

    Args:
        result: A simulation result.
        sample_time: Sample time of the paper-style per-sample sums [s].
        cutoff: Frequency above which torque power counts as chattering [Hz].

    Raises:
        InvalidParameterError: Not a result, a result without samples, or whose times do not
            increase; a thinned result, and settings other than the kept metrics'.
    """
    if not isinstance(result, SimulationResult):
        raise InvalidParameterError(
            "result", type(result).__name__, "a SimulationResult (of simulate or run_scenario)"
        )
    if result.t.size == 0:
        raise InvalidParameterError("result", "0 samples", "a run of at least one sample")
    k = first_bad_time(result.t, strict=True)
    if k == 0:
        raise InvalidParameterError("result.t", float(result.t[0]), "finite times")
    if k is not None:
        before = float(result.t[k - 1])
        expected = f"finite increasing times (sample {k} is not; the one before is {before!r})"
        raise InvalidParameterError("result.t", float(result.t[k]), expected)
    if result.kept is not None:
        _kept(result, "iae_paper", sample_time=positive_float("sample_time", sample_time))
        _kept(result, "high_frequency_fraction", cutoff=positive_float("cutoff", cutoff))
        return Metrics(**{f.name: _kept(result, f.name) for f in fields(Metrics)})  # type: ignore[arg-type]
    cutoff = positive_float("cutoff", cutoff)
    t = result.t
    totals = signal_totals(result, sample_time)
    torque = result.tau.shape[1]  # both spectra at once: one kernel for τ and u_r
    fractions = _high_fraction([result.tau, result.u_r], result, cutoff)
    duration = variation_time(result)
    return Metrics(
        iae=totals[sums.IAE],
        itae=totals[sums.ITAE],
        iae_paper=totals[sums.IAE_PAPER],
        itae_paper=totals[sums.ITAE_PAPER],
        ise=totals[sums.ISE],
        max_abs_error=totals[sums.MAX_ERROR],
        rms_torque=np.sqrt(totals[sums.SQUARED_TORQUE] / t.size),
        chattering=totals[sums.VARIATION] / duration,
        high_frequency_fraction=fractions[:torque],
        reaching_chattering=totals[sums.REACHING_VARIATION] / duration,
        reaching_high_frequency_fraction=fractions[torque:],
        energy=totals[sums.ENERGY],
    )


def signal_totals(result: SimulationResult, sample_time: float = SAMPLE_TIME) -> Vector:
    """Every sum of the time-domain indices, one row each (the rows of :mod:`afsmc.analysis.sums`)
    per joint, in one compiled pass over the log (numpy's functions where numba cannot be imported).
    """
    try:
        return sums.signal_sums(result.t, result.e, result.tau, result.u_r, _stride(result, sample_time))
    except ImportError:  # no numba (a broken install, which the simulator also allows)
        return _numpy_sums(result, sample_time)


def variation_time(result: SimulationResult) -> float:
    """What a total variation is divided by for a rate [s]: the run's duration (∞ for one sample)."""
    return result.duration if result.t.size > 1 else math.inf


def _numpy_sums(result: SimulationResult, sample_time: float) -> Vector:
    """The rows of :func:`afsmc.analysis.sums.signal_sums` by this module's numpy functions."""
    error, torque = np.abs(result.e), result.tau
    totals = np.empty((sums.ROWS, result.joint_count))
    totals[[sums.IAE, sums.ITAE, sums.ISE, sums.ENERGY]] = [
        iae(result),
        itae(result),
        ise(result),
        energy(result),
    ]
    totals[[sums.IAE_PAPER, sums.ITAE_PAPER]] = per_sample_sums(result, sample_time)
    totals[sums.MAX_ERROR], totals[sums.SQUARED_TORQUE] = error.max(axis=0), (torque * torque).sum(axis=0)
    variations = [total_variation_rate(result), total_variation_rate(result, "u_r")]
    totals[[sums.VARIATION, sums.REACHING_VARIATION]] = np.multiply(variations, result.duration)
    return totals


def at_log_rate(
    result: SimulationResult,
    log_rate: float | None,
    sample_time: float = SAMPLE_TIME,
    cutoff: float = CUTOFF,
) -> SimulationResult:
    """The result logged at ``log_rate`` or a little above, keeping the metrics of its full-rate signals.

    Samples are kept every whole number of physics steps (the most that gives at least
    ``log_rate``), and the last one. A result already logged at that rate or below, or
    ``log_rate=None``, is returned as it is.

    Args:
        result: A result of :func:`afsmc.simulate` (its ``info`` gives the physics step, else
            its first time step does).
        log_rate: Logged samples per second [Hz]; ``None`` for every physics step.
        sample_time: Sample time of the kept per-sample sums [s].
        cutoff: Cutoff of the kept high-frequency fractions [Hz].

    Raises:
        InvalidParameterError: A rate that is not positive, or a result of one sample without ``info["dt"]``.
    """
    return keeping_metrics(log_samples(result, log_rate), result, sample_time, cutoff)


def log_samples(result: SimulationResult, log_rate: float | None) -> SimulationResult:
    """The samples :func:`at_log_rate` keeps, and none of the metrics: what a figure draws while
    they are computed (a metric asked of it is refused, as of any thinned result that lacks it).

    Raises:
        InvalidParameterError: As :func:`at_log_rate`.
    """
    every = _log_stride(result, log_rate)
    return result if every <= 1 else result.thinned(every, KeptMetrics({}, SAMPLE_TIME, CUTOFF))


def keeping_metrics(
    samples: SimulationResult,
    result: SimulationResult,
    sample_time: float = SAMPLE_TIME,
    cutoff: float = CUTOFF,
) -> SimulationResult:
    """``samples`` (:func:`log_samples` of ``result``) keeping the metrics of every step of ``result``:
    the second half of :func:`at_log_rate`, apart so that a figure can draw the samples meanwhile."""
    if samples is result:
        return result
    kept = result.kept
    if kept is None:
        kept = KeptMetrics(asdict(compute_metrics(result, sample_time, cutoff)), sample_time, cutoff)
    return replace(samples, kept=kept)


def _log_stride(result: SimulationResult, log_rate: float | None) -> int:
    """The physics steps between the samples logged at ``log_rate`` or a little above (1: every one)."""
    if log_rate is None:
        return 1
    log_rate = positive_float("log_rate", log_rate)
    if not math.isfinite(result.log_rate):
        raise InvalidParameterError("result", result.t.size, "a result whose info or times give its dt")
    return max(1, math.floor(result.log_rate / log_rate * (1.0 + 1e-9)))
