"""Filters and reductions on the prediction's grid: a causal filter by FFTs from the first sample a
bound reads, sliding extremes, delays, and the maxima over the late samples per joint."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from afsmc.core.fft import fast_length
from afsmc.core.types import Vector


class CausalFilter:
    """step Σ kernel[k−i] signal[i] for each column: a causal filter [sample, joint], by FFTs of
    a length of factors 2, 3 and 5; the kernel's spectrum is computed once per length. From
    sample 0 the length holds the whole linear convolution (no wrap-around).

    Asked from sample ``start`` on (what a bound reads after the settling time), it takes the
    inputs those samples see, from ``start − L + 1`` (L the kernel's length), and the shortest
    length whose wrap-around falls before ``start``: N + L − 1 − start for N samples (a sample k
    of the circular convolution wraps onto index k − m + P ≥ N, past the signal, for every lag
    m < L once P ≥ N + L − 1 − k). The samples before ``start`` are NaN: not computed, never read.

    Each column is transformed on its own (numpy's FFT gives a column the same digits whatever
    its neighbours), so a column equal to an earlier one, to the byte (joints of the same gains,
    the same signal on every joint), is transformed once and copied. The spectra are multiplied
    as whole arrays, the copied one taking the product: numpy's complex product is not always
    the same to the last digit on a single column, or with its output elsewhere.

    Args:
        kernel: The impulse response per joint [sample, joint].
        step: The grid step [s].
    """

    def __init__(self, kernel: np.ndarray, step: float) -> None:
        self.kernel, self.step = kernel, step
        self._spectra: dict[int, np.ndarray] = {}

    def __call__(self, signal: np.ndarray, start: int = 0) -> np.ndarray:
        """The filtered signal, shaped as ``signal``, from sample ``start`` on (NaN before)."""
        count, length = signal.shape[0], self.kernel.shape[0]
        first = max(0, start - length + 1)  # the first input a sample from ``start`` on sees
        size = fast_length(count + length - 1 - start)
        if size not in self._spectra:
            self._spectra[size] = np.fft.rfft(self.kernel, size, axis=0)
        spectrum = self._spectra[size] * _each_column(np.fft.rfft, signal[first:], size)
        filtered = _each_column(np.fft.irfft, spectrum, size)[start - first : count - first]
        out = np.empty(signal.shape)
        out[:start] = np.nan
        np.multiply(self.step, filtered, out=out[start:])
        return out


def _each_column(transform: Callable[..., np.ndarray], values: np.ndarray, size: int) -> np.ndarray:
    """``transform(values, size, axis=0)``, each distinct column (to the byte) transformed once: a
    new array, C-ordered, as the whole transform gives it."""
    first = _first_equal(values)
    distinct = list(dict.fromkeys(first))
    if len(distinct) == len(first):
        return transform(values, size, axis=0)
    at = {column: i for i, column in enumerate(distinct)}
    return np.take(transform(values[:, distinct], size, axis=0), [at[j] for j in first], axis=1)


def _first_equal(columns: np.ndarray) -> list[int]:
    """For each column of ``columns`` [row, column], the first one equal to it byte for byte (a few
    rows compared first: columns that differ mostly differ there)."""
    probe = columns[[(columns.shape[0] - 1) * i // 8 for i in range(9)]]
    keys = [probe[:, j].tobytes() for j in range(columns.shape[1])]

    def same(i: int, j: int) -> bool:
        return keys[i] == keys[j] and columns[:, i].tobytes() == columns[:, j].tobytes()

    first: list[int] = []
    for j in range(columns.shape[1]):
        first.append(next((i for i in dict.fromkeys(first) if same(i, j)), j))
    return first


def sliding_maxima(signal: np.ndarray, width: int) -> np.ndarray:
    """max of each window signal[p : p + width] along axis 0, NaN left out (−inf where a window has
    nothing else).

    van Herk–Gil-Werman: cut into blocks of ``width``, window p is the larger of the maximum from
    p to its block's end and the one from the next block's start to p + width − 1. Each running
    maximum is taken only over the rows a window reads it at, on rows of a transposed copy
    (numpy runs along memory).
    """
    count = signal.shape[0] - width + 1
    rows = signal.reshape(signal.shape[0], -1).T
    reach = min(rows.shape[1], -(-count // width) * width)  # to the end of the last window's first block
    ends = -(-reach // width) * width
    backward = np.full((rows.shape[0], ends), -np.inf)
    backward[:, ends - reach :] = rows[:, reach - 1 :: -1]
    suffix = _running_maxima(backward, width)[:, ::-1]  # reversed, whole blocks: the same blocks
    prefix = _running_maxima(rows[:, width:], width)  # from the second block's start
    out = np.empty((rows.shape[0], count))
    out[:, 0] = suffix[:, 0]  # the first window is the first block
    np.fmax(suffix[:, 1:count], prefix[:, : count - 1], out=out[:, 1:])
    out[np.isnan(out)] = -np.inf
    return np.ascontiguousarray(out.T).reshape(count, *signal.shape[1:])


def _running_maxima(rows: np.ndarray, width: int) -> np.ndarray:
    """The running maximum along each row, started again every ``width`` entries, NaN left out."""
    length = rows.shape[1]
    blocks = -(-length // width)
    padded = np.full((rows.shape[0], blocks * width), -np.inf)
    padded[:, :length] = rows
    shaped = padded.reshape(rows.shape[0], blocks, width)
    return np.fmax.accumulate(shaped, axis=2).reshape(padded.shape)[:, :length]


def sliding_extremes(signal: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) of each window signal[p : p + width] along axis 0 (:func:`sliding_maxima`; a
    minimum is minus the maximum of the negated signal, exactly)."""
    return -sliding_maxima(-signal, width), sliding_maxima(signal, width)


def delayed(signal: np.ndarray, samples: int) -> np.ndarray:
    """The signal ``samples`` later, zero before [sample, ...]."""
    out = np.zeros_like(signal)
    if samples < signal.shape[0]:
        out[samples:] = signal[: signal.shape[0] - samples]
    return out


def joint_max(values: np.ndarray) -> Vector:
    """max over every axis but the last (the joints), as ``np.max`` gives it (a max is exact in
    any order): the leading axes element by element, then the samples on a transposed copy, where
    numpy reduces a long axis about ten times faster than down a few columns."""
    values = np.asarray(values)
    while values.ndim > 2:
        values = values.max(axis=0)
    return np.asarray(np.ascontiguousarray(values.reshape(-1, values.shape[-1]).T).max(axis=1), dtype=float)


def read_only(values: np.ndarray) -> np.ndarray:
    """``values``, no longer writable: a cached array that callers (a bound's terms) hold too."""
    values.setflags(write=False)
    return values
