"""FFT lengths on which numpy's FFT runs at full speed."""

from __future__ import annotations

#: The primes numpy's FFT takes directly at full speed (pocketfft's radices).
FAST_PRIMES = (2, 3, 5, 7, 11)


def is_fast(n: int) -> bool:
    """True if ``n`` has no prime factor above 11: numpy's FFT is at full speed on it."""
    for prime in FAST_PRIMES:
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
