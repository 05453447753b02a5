"""Performance indices of a run, one value per joint: tracking accuracy and chattering."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.core.validation import positive_float
from afsmc.simulation.result import SimulationResult


def _integral(values: Vector, t: Vector) -> Vector:
    """Trapezoidal integral over time of an array indexed [step, joint]."""
    if t.size < 2:
        return np.zeros(values.shape[1])
    return np.asarray(np.trapezoid(values, t, axis=0))


def iae(result: SimulationResult) -> Vector:
    """Integral of |e| dt [rad·s]."""
    return _integral(np.abs(result.e), result.t)


def itae(result: SimulationResult) -> Vector:
    """Integral of t |e| dt [rad·s^2]."""
    return _integral(result.t[:, None] * np.abs(result.e), result.t)


def ise(result: SimulationResult) -> Vector:
    """Integral of e^2 dt [rad^2·s]."""
    return _integral(result.e**2, result.t)


def energy(result: SimulationResult) -> Vector:
    """Integral of τ² dt [N²·m²·s]."""
    return _integral(result.tau**2, result.t)


def per_sample_sums(result: SimulationResult, sample_time: float = 1e-3) -> tuple[Vector, Vector]:
    """The paper's reading of IAE and ITAE: Σ|e(t_k)| and Σ t_k |e(t_k)| with no dt.

    Samples are taken every ``sample_time`` seconds (t_k = 0, T, 2T, ...), which is how
    Table 4's magnitudes (about 1400 over 12 s) can arise. Units: rad and rad·s.
    """
    sample_time = positive_float("sample_time", sample_time)
    dt = float(result.t[1] - result.t[0]) if result.t.size > 1 else sample_time
    stride = max(1, round(sample_time / dt))
    t = result.t[::stride]
    err = np.abs(result.e[::stride])
    return err.sum(axis=0), (t[:, None] * err).sum(axis=0)


def total_variation_rate(result: SimulationResult, signal: str = "tau") -> Vector:
    """Chattering index: Σ|x_{k+1} − x_k| / duration of τ (or of u_r with ``signal="u_r"``) [N·m/s].

    Of τ it includes the smooth variation of u_eq along the motion; of u_r, the reaching
    torque alone, it is the switching the robust term adds.
    """
    if result.t.size < 2:
        return np.zeros(result.joint_count)
    values = getattr(result, signal)
    return np.abs(np.diff(values, axis=0)).sum(axis=0) / result.duration


def high_frequency_fraction(result: SimulationResult, cutoff: float = 50.0, signal: str = "tau") -> Vector:
    """Fraction of the power (mean removed) of τ (or u_r) above ``cutoff`` [Hz], in [0, 1]."""
    cutoff = positive_float("cutoff", cutoff)
    if result.t.size < 4:
        return np.zeros(result.joint_count)
    dt = float(result.t[1] - result.t[0])
    values = getattr(result, signal)
    tau = values - values.mean(axis=0)
    power = np.abs(np.fft.rfft(tau, axis=0)) ** 2
    freq = np.fft.rfftfreq(tau.shape[0], dt)
    total = power.sum(axis=0)
    high = power[freq > cutoff].sum(axis=0)
    return np.divide(high, total, out=np.zeros_like(total), where=total > 0)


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


def compute_metrics(result: SimulationResult, sample_time: float = 1e-3, cutoff: float = 50.0) -> Metrics:
    """Every index of a run.

    Args:
        result: A simulation result.
        sample_time: Sample time of the paper-style per-sample sums [s].
        cutoff: Frequency above which torque power counts as chattering [Hz].
    """
    iae_paper, itae_paper = per_sample_sums(result, sample_time)
    return Metrics(
        iae=iae(result),
        itae=itae(result),
        iae_paper=iae_paper,
        itae_paper=itae_paper,
        ise=ise(result),
        max_abs_error=np.abs(result.e).max(axis=0),
        rms_torque=np.sqrt((result.tau**2).mean(axis=0)),
        chattering=total_variation_rate(result),
        high_frequency_fraction=high_frequency_fraction(result, cutoff),
        reaching_chattering=total_variation_rate(result, "u_r"),
        reaching_high_frequency_fraction=high_frequency_fraction(result, cutoff, "u_r"),
        energy=energy(result),
    )
