"""The share of a signal's power above a frequency, from the spectrum of the tapered run.

A run's torque is a slow motion (≤ a few Hz, large) plus chattering (small). The DFT of the
raw run treats it as one period of a periodic signal, so the jump between its last sample
and its first, and the motion's whole number of periods that it is not, spread power over
every bin: on the planar arm's tracking that leakage is most of what lies above 50 Hz, and
the share falls as the run gets longer (docs/decisions.md). The run is therefore tapered
first: a Tukey window, flat but for a raised-cosine ramp of :data:`TAPER_CYCLES` periods of
the cutoff at each end, after which the motion's leakage above the cutoff is below 1e-9 of
its power. The rfft is taken on a zero-padded length of factors 2, 3 and 5, where numpy's FFT
runs at full speed; padding only samples the same spectrum more finely.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from afsmc.core.fft import fast_length
from afsmc.core.types import Vector

#: Periods of the cutoff that each end's ramp lasts: long against the cutoff's period, so the
#: window's own spectrum (falling as 1/f³ past the ramp's frequency) leaks nothing above it,
#: short against a run, so every sample but the first and last 0.2 s (at 50 Hz) counts in full.
TAPER_CYCLES = 10


def taper(samples: int, dt: float, cutoff: float) -> Vector:
    """The Tukey window of ``samples`` samples ``dt`` [s] apart: sin² ramps of ``TAPER_CYCLES / cutoff``
    [s] (at most half the run, a Hann window then) at each end, 1 between them."""
    span = (samples - 1) * dt
    ramp = min(TAPER_CYCLES / cutoff, span / 2)
    ends = min(samples, int(ramp / dt) + 1)  # the samples t < ramp (and their mirror)
    rising = np.sin(0.5 * np.pi * np.arange(ends) * dt / ramp) ** 2
    window = np.ones(samples)
    window[:ends] = rising
    window[samples - ends :] = np.minimum(window[samples - ends :], rising[::-1])
    return window


def high_power_share(rows: Vector | Sequence[Vector], dt: float, cutoff: float) -> Vector:
    """Share of each row's power above ``cutoff`` [Hz] once tapered (:func:`taper`), its weighted
    mean removed, in [0, 1]; 0 without power.

    The rows are taken one at a time through three buffers of a row, written in place: a run's
    rows are long (640 000 samples in 64 s at 0.1 ms), and three rows at a time with their
    temporaries took 1.2–1.5 times the CPU time (ur5, τ and u_r of 64 s, alternating processes).

    Args:
        rows: Signals [row, sample] at least four samples long, ``dt`` [s] apart, or several such
            arrays (their rows one after another); a view (the columns of a log) is read a row at
            a time.
        dt: Time between samples [s].
        cutoff: Frequency above which power counts as high [Hz].
    """
    blocks = [rows] if isinstance(rows, np.ndarray) else list(rows)
    samples = blocks[0].shape[1]
    window = taper(samples, dt, cutoff)
    size = fast_length(samples)
    first_high = 2 * int(np.searchsorted(np.fft.rfftfreq(size, dt), cutoff, side="right"))
    weights = np.full(2 * (size // 2 + 1), 2.0)  # per (Re, Im): a bin but 0 and size/2 stands for ±f
    weights[:2] = 1.0
    if size % 2 == 0:
        weights[-2:] = 1.0
    tapered, mean, spectrum = np.empty(samples), np.empty(samples), np.empty(size // 2 + 1, dtype=complex)
    pairs, window_sum = spectrum.view(float), window.sum()
    shares = []
    for block in blocks:
        for row in block:
            np.multiply(row, window, out=tapered)
            tapered -= np.multiply(tapered.sum() / window_sum, window, out=mean)
            np.fft.rfft(tapered, size, out=spectrum)
            total = np.einsum("j,j,j->", pairs, pairs, weights)
            high = np.einsum("j,j,j->", pairs[first_high:], pairs[first_high:], weights[first_high:])
            shares.append(high / total if total > 0 else 0.0)
    return np.array(shares, dtype=float)
