"""The share of a signal's power above a frequency, by the real DFT of all its samples.

The share is Σ_{k≥K} |X_k|² / Σ_k |X_k|² over the bins k = 0 … ⌊N/2⌋ of ``numpy.fft.rfft``
of the N samples (mean removed). A run's N = T/dt + 1 is often a product with a large prime
(320 001 = 3·11·9697 for 32 s at 10 kHz), on which numpy's FFT falls to Bluestein's
algorithm, several times slower than on a round length. There the same sums come from two
identities: Parseval gives the total (N Σ x² spreads over the bins k and N − k alike), and
the low band |k| < K is a quadratic form of x, its autocorrelation against a Dirichlet
kernel, which one zero-padded rfft of a round length ≥ 2N − 1 gives. The high share is the
total less the band: the direct sums to rounding, an absolute error of a few 1e-15 in the
share (the direct sums err relatively, so a share of 1e-9 keeps 6 digits here, not 15).
Short signals, round lengths, and a band over half the bins keep the direct rfft.
"""

from __future__ import annotations

import numpy as np

from afsmc.core.fft import fast_length, is_fast
from afsmc.core.types import Vector

#: Below this many samples the direct rfft costs about a millisecond on any length: it is kept.
_DIRECT_BELOW = 2**14


def _low_band_weights(n: int, bins: int, size: int) -> Vector:
    """w with Σ_j w_j (Re² + Im²) of rfft(x, size)_j = Σ_{|k|<bins} |X_k|², any x of n samples.

    The band's power is Σ_d r(d) D(d): the autocorrelation r of x (on ``size`` ≥ 2n − 1 no
    lag wraps) against the Dirichlet kernel D(d) = Σ_{|k|<bins} e^{2πikd/n}
    = sin(π(2 bins − 1)d/n) / sin(πd/n), even and n-periodic; by Parseval on ``size`` it is the
    power spectrum against D's real spectrum. The weights come in (Re, Im) pairs.
    """
    half = n // 2
    d = np.arange(1, half + 1, dtype=np.int64)
    dirichlet = np.sin(np.pi * (((2 * bins - 1) * d) % (2 * n)) / n) / np.sin(np.pi * d / n)
    kernel = np.zeros(size)
    kernel[0] = 2 * bins - 1
    kernel[1 : half + 1] = dirichlet
    kernel[half + 1 : n] = dirichlet[: n - 1 - half][::-1]  # D(d) = D(n − d)
    kernel[size - n + 1 :] = kernel[n - 1 : 0 : -1]  # and D(−d) = D(d)
    weights = np.fft.rfft(kernel).real * (2.0 / size)
    weights[0] /= 2
    if size % 2 == 0:
        weights[-1] /= 2
    return np.repeat(weights, 2)


def high_power_share(rows: Vector, above: int) -> Vector:
    """Σ_{k≥above} |X_k|² / Σ_k |X_k|² of each row (mean removed) over its rfft bins; 0 without power.

    Args:
        rows: Signals [row, sample], at least four samples.
        above: The first bin counted as high (bin k is the frequency k / (N dt)).
    """
    rows = rows - rows.mean(axis=1, keepdims=True)
    n = rows.shape[1]
    if n < _DIRECT_BELOW or is_fast(n) or 2 * above > n:
        spectrum = np.fft.rfft(rows, axis=1)
        power = spectrum.real * spectrum.real + spectrum.imag * spectrum.imag
        total, high = power.sum(axis=1), power[:, above:].sum(axis=1)
    else:
        # Parseval: N Σ x² = Σ_{k<N} |X_k|², the bins k and N − k alike but 0 (and N/2), so the
        # high bins k ≥ above are half of it less the band |k| < above, and with X_{N/2} once more
        size = fast_length(2 * n - 1)
        pairs = np.fft.rfft(rows, size, axis=1).view(float)  # (Re, Im) of each bin
        low = np.einsum("ij,ij,j->i", pairs, pairs, _low_band_weights(n, above, size))
        middle = (rows[:, ::2].sum(axis=1) - rows[:, 1::2].sum(axis=1)) ** 2 * (n % 2 == 0)
        spread = n * np.einsum("ij,ij->i", rows, rows)
        total = (spread + rows.sum(axis=1) ** 2 + middle) / 2
        high = np.maximum((spread + middle - low) / 2, 0.0)
    return np.divide(high, total, out=np.zeros_like(total), where=total > 0)
