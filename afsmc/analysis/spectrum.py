"""The share of a signal's power above a frequency, by the real DFT of all its samples.

The share is Σ_{k≥K} |X_k|² / Σ_k |X_k|² over the bins k = 0 … ⌊N/2⌋ of ``numpy.fft.rfft``
of N samples (mean removed). A run's N = T/dt + 1 is often a product with a large prime
(320 001 = 3·11·9697 for 32 s at 10 kHz), on which numpy's FFT falls to Bluestein's
algorithm on a length above 2N, about 15× slower than on a round length. There the same
sums come from an identity: Parseval gives the total (N Σ x² spreads over the bins k and
N − k alike), and the few low bins k < K come from a chirp-z transform on a round length
just above N + 2K, two rows at a time as the real and imaginary parts of one complex row.
The high share is then the total less the low bins, equal to the direct sums to rounding
(an absolute error of about 1e-15 of the total power, the direct FFT's own order).
"""

from __future__ import annotations

import numpy as np

from afsmc.core.types import Vector

#: The primes numpy's FFT takes directly at full speed (pocketfft's radices).
_FAST_PRIMES = (2, 3, 5, 7, 11)
#: The chirp-z path serves a low band of at most this share of the N bins (else rfft is cheaper).
_LOW_BAND_SHARE = 0.125


def _is_fast(n: int) -> bool:
    """True if ``n`` has no prime factor above 11: numpy's FFT is at full speed on it."""
    for prime in _FAST_PRIMES:
        while n % prime == 0:
            n //= prime
    return n == 1


def fast_length(n: int) -> int:
    """The smallest length ≥ ``n`` with prime factors 2, 3 and 5 only."""
    best, power5 = 2 * max(n, 1), 1
    while power5 < best:
        power35 = power5
        while power35 < best:
            length = power35
            while length < n:
                length *= 2
            best = min(best, length)
            power35 *= 3
        power5 *= 5
    return best


def _chirp(n: int, size: int) -> np.ndarray:
    """exp(−iπ m²/n) for m = 0 … size − 1, its phase reduced exactly in integers."""
    m = np.arange(size, dtype=np.int64)
    return np.asarray(np.exp(-1j * np.pi * ((m * m) % (2 * n)) / n))


def _low_bins(rows: Vector, bins: int) -> Vector:
    """|X_k|² of each real row for k = 0 … bins − 1, by a chirp-z transform on a fast length."""
    count, n = rows.shape
    span = 2 * bins - 1  # the bins −(bins − 1) … bins − 1 of a packed pair
    size = fast_length(n + span - 1)
    chirp = _chirp(n, n + bins)
    kernel = np.fft.fft(np.conj(chirp[np.abs(np.arange(-(n + bins - 2), bins))]), size)
    outer = chirp[np.abs(np.arange(-(bins - 1), bins))]
    power = np.empty((count, bins))
    for first in range(0, count, 2):
        pair = rows[first] + 1j * rows[first + 1] if first + 1 < count else rows[first] + 0j
        convolved = np.fft.ifft(np.fft.fft(pair * chirp[:n], size) * kernel)
        packed = outer * convolved[n - 1 : n - 1 + span]  # Z_k, k = −(bins − 1) … bins − 1
        ahead, mirrored = packed[bins - 1 :], np.conj(packed[bins - 1 :: -1])
        real, imaginary = (ahead + mirrored) / 2, (ahead - mirrored) / 2
        power[first] = real.real**2 + real.imag**2
        if first + 1 < count:
            power[first + 1] = imaginary.real**2 + imaginary.imag**2
    return power


def high_power_share(rows: Vector, above: int) -> Vector:
    """Σ_{k≥above} |X_k|² / Σ_k |X_k|² of each row (mean removed) over its rfft bins; 0 without power.

    Args:
        rows: Signals [row, sample], at least four samples.
        above: The first bin counted as high (bin k is the frequency k / (N dt)).
    """
    rows = rows - rows.mean(axis=1, keepdims=True)
    n = rows.shape[1]
    if _is_fast(n) or 2 * above > _LOW_BAND_SHARE * n:
        spectrum = np.fft.rfft(rows, axis=1)
        power = spectrum.real * spectrum.real + spectrum.imag * spectrum.imag
        total, high = power.sum(axis=1), power[:, above:].sum(axis=1)
    else:
        low = _low_bins(rows, above)
        # Parseval: N Σ x² = Σ_{k<N} |X_k|², where bins k and N − k are equal but 0 (and N/2) are single
        single = low[:, 0] + (rows[:, ::2].sum(axis=1) - rows[:, 1::2].sum(axis=1)) ** 2 * (n % 2 == 0)
        total = (n * np.einsum("ij,ij->i", rows, rows) + single) / 2
        high = np.maximum(total - low.sum(axis=1), 0.0)
    return np.divide(high, total, out=np.zeros_like(total), where=total > 0)
