"""FFT lengths on which numpy's FFT runs at full speed: products of 2, 3 and 5."""

from __future__ import annotations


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
