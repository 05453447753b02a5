"""The prediction grid's filters and window extremes give the numbers of their plain definitions, to
the bit (issue 28: the certificate's digits do not move when they get faster)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.core.fft import fast_length
from afsmc.design.grid_filters import CausalFilter, sliding_extremes, sliding_maxima


def _windows(signal: np.ndarray, width: int) -> np.ndarray:
    """Each window signal[p : p + width] along axis 0, stacked [window, row, ...]."""
    return np.stack([signal[p : p + width] for p in range(signal.shape[0] - width + 1)])


@pytest.mark.parametrize(
    ("rows", "width", "shape"),
    [(1, 1, (3,)), (40, 1, (2,)), (40, 7, (3,)), (41, 13, (2, 3)), (60, 60, (4,)), (90, 61, (2,))],
)
def test_sliding_extremes_are_each_windows_largest_and_smallest_nan_left_out(
    rows: int, width: int, shape: tuple[int, ...]
) -> None:
    """sliding_maxima and sliding_extremes equal the largest and smallest non-NaN entry of every
    window, bit for bit, and ∓inf where a window holds only NaN."""
    rng = np.random.default_rng(rows + width)
    signal = rng.standard_normal((rows, *shape))
    signal[rng.random(signal.shape) < 0.25] = np.nan
    if rows >= width + 5:
        signal[5 : 5 + width, 0] = np.nan  # a window of NaN alone
    windows = _windows(signal, width)
    empty = np.all(np.isnan(windows), axis=1)
    largest = np.where(empty, -np.inf, np.fmax.reduce(windows, axis=1))
    smallest = np.where(empty, np.inf, np.fmin.reduce(windows, axis=1))
    low, high = sliding_extremes(signal, width)
    assert sliding_maxima(signal, width).tobytes() == largest.tobytes()
    assert high.shape == largest.shape and high.tobytes() == largest.tobytes()
    assert low.tobytes() == smallest.tobytes()


@pytest.mark.parametrize("rows", [300, 7000], ids=["small arrays", "arrays numpy multiplies in place"])
def test_a_filter_of_repeated_columns_is_the_whole_transforms_to_the_bit(rows: int) -> None:
    """CausalFilter, which transforms a repeated column once, gives the bytes of the plain
    whole-array rfft, product and irfft, from sample 0 and from a later start (NaN before it)."""
    rng = np.random.default_rng(5)
    column = rng.standard_normal(rows // 3)
    kernel = np.column_stack([column, column, rng.standard_normal(column.size), column])
    shared = rng.standard_normal(rows)
    signal = np.column_stack([shared, shared, shared, rng.standard_normal(rows)])
    for start in (0, rows // 2):
        first = max(0, start - kernel.shape[0] + 1)
        size = fast_length(rows + kernel.shape[0] - 1 - start)
        spectra = np.fft.rfft(kernel, size, axis=0)
        spectrum = spectra * np.fft.rfft(signal[first:], size, axis=0)
        expected = 0.01 * np.fft.irfft(spectrum, size, axis=0)[start - first : rows - first]
        got = CausalFilter(kernel, 0.01)(signal, start)
        assert got[start:].tobytes() == np.ascontiguousarray(expected).tobytes()
        assert np.all(np.isnan(got[:start]))
