"""The high-frequency power share of a tapered run: what leaks, what counts, what a run's length changes."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.analysis.spectrum import TAPER_CYCLES, high_power_share, taper
from afsmc.core.fft import fast_length

DT, CUTOFF = 1e-4, 50.0
#: A slow motion's share above the cutoff, tapered (at most) and untapered (at least).
LEAK, RAW_LEAK = 1e-9, 1e-7
#: How closely a run's shares agree ended at two points of the motion (relative), and the least
#: ratio of the untapered shares there.
END_AGREEMENT, RAW_END_RATIO = 0.1, 4


def motion(duration: float) -> np.ndarray:
    """A run's slow motion: an offset and two sines of no whole number of periods in the run."""
    t = np.arange(round(duration / DT) + 1) * DT
    return 40.0 + np.sin(2 * np.pi * 0.37 * t) + 0.3 * np.cos(2 * np.pi * 1.1 * t + 0.4)


def raw_share(row: np.ndarray) -> float:
    """The share above the cutoff of the untapered run's rfft (mean removed): what the taper replaces."""
    power = np.abs(np.fft.rfft(row - row.mean())) ** 2
    above = np.fft.rfftfreq(row.size, DT) > CUTOFF
    return float(power[above].sum() / power.sum())


@pytest.mark.parametrize("duration", [12.0, 12.3456, 3.7])
def test_slow_motion_leaks_nothing_above_the_cutoff(duration: float) -> None:
    """A motion of a few tenths of a hertz has a share below 1e-9, where the untapered run's is above 1e-7."""
    row = motion(duration)[None, :]
    assert high_power_share(row, DT, CUTOFF)[0] < LEAK
    assert raw_share(row[0]) > RAW_LEAK


@pytest.mark.parametrize("duration", [4.0, 12.0, 31.4159])
def test_a_tone_above_the_cutoff_counts_by_its_power(duration: float) -> None:
    """A 700 Hz tone beside the motion has the share of its power in the tapered run (its power over
    the motion's plus its own), whatever the run's length, and a 20 Hz tone counts for nothing."""
    slow = motion(duration)
    t = np.arange(slow.size) * DT
    window = taper(slow.size, DT, CUTOFF)
    for frequency, high in ((700.0, True), (20.0, False)):
        tone = 0.01 * np.sin(2 * np.pi * frequency * t)
        share = high_power_share((slow + tone)[None, :], DT, CUTOFF)[0]
        centred = slow - slow @ window / window.sum()
        expected = (
            (tone * window) @ (tone * window) / ((centred + tone) * window @ ((centred + tone) * window))
        )
        if high:
            np.testing.assert_allclose(share, expected, rtol=1e-4)
        else:
            assert share < 1e-9


def test_white_noise_spreads_by_bandwidth() -> None:
    """White noise has the share of the band above the cutoff: 1 − cutoff / Nyquist, to its scatter."""
    noise = np.random.default_rng(3).standard_normal((4, 200001))
    share = high_power_share(noise, DT, CUTOFF)
    np.testing.assert_allclose(share, 1.0 - CUTOFF / (0.5 / DT), atol=2e-3)


def test_the_taper_ramps_over_its_cycles_and_is_a_hann_window_on_short_runs() -> None:
    """The window is 0 at both ends, ½ after half a ramp of TAPER_CYCLES / cutoff, 1 between the
    ramps, symmetric; a run shorter than two ramps gets a Hann window."""
    samples = 40001
    window = taper(samples, DT, CUTOFF)
    ramp = round(TAPER_CYCLES / CUTOFF / DT)
    assert window[0] == 0.0 and window[-1] == 0.0
    np.testing.assert_allclose(window[ramp // 2], 0.5, atol=1e-12)
    assert np.all(window[ramp:-ramp] == 1.0) and np.all(window[1:ramp] < 1.0)
    np.testing.assert_allclose(window, window[::-1], atol=1e-12)
    short = taper(1001, DT, CUTOFF)
    np.testing.assert_allclose(short, np.hanning(1001), atol=1e-12)


def test_columns_of_logs_give_the_share_of_their_rows() -> None:
    """Several [step, column] logs read as views, a few columns at a time, give the contiguous rows' share."""
    rng = np.random.default_rng(5)
    rows = motion(2.0) + 0.1 * rng.standard_normal((7, 20001))
    logs = [np.ascontiguousarray(rows[:4].T), np.ascontiguousarray(rows[4:].T)]  # [step, column]
    share = high_power_share([log.T for log in logs], DT, CUTOFF)
    np.testing.assert_allclose(share, high_power_share(rows, DT, CUTOFF), rtol=1e-12)


def test_zero_rows_have_no_high_share() -> None:
    """Rows without power (zero or constant) give 0, not a ratio of rounding."""
    rows = np.stack([np.zeros(20001), np.full(20001, 42.0), motion(2.0)])
    share = high_power_share(rows, DT, CUTOFF)
    assert share[0] == 0.0 and share[1] < 1e-25


def test_fast_length_is_the_next_length_of_twos_threes_and_fives() -> None:
    """fast_length(n) is the smallest 2^a 3^b 5^c at or above n."""
    smooth = [m for m in range(1, 4100) if _smooth(m)]
    for n in range(1, 4000):
        assert fast_length(n) == next(m for m in smooth if m >= n)


def _smooth(m: int) -> bool:
    """True if m has no prime factor above 5."""
    for prime in (2, 3, 5):
        while m % prime == 0:
            m //= prime
    return m == 1


def test_a_runs_share_does_not_hang_on_where_the_run_ends() -> None:
    """AFSMC on the planar arm's tracking, ended at the motion's start posture (12 s) and half a
    period later (11.5 s, full speed), gives the same shares to 10 %, where the untapered run's
    differ by over 4 times on every joint (its end-to-start jump; 160 on the first)."""
    from afsmc import run_scenario
    from afsmc.model.robot import RobotModel

    robot = RobotModel.planar_arm()
    ends = [run_scenario("tracking", "afsmc", robot, duration=d, dt=DT).tau.T for d in (11.5, 12.0)]
    tapered = [high_power_share(rows, DT, CUTOFF) for rows in ends]
    np.testing.assert_allclose(tapered[0], tapered[1], rtol=END_AGREEMENT)
    raw = [np.array([raw_share(row) for row in rows]) for rows in ends]
    assert np.all(raw[0] > RAW_END_RATIO * raw[1])


def test_ramps_of_half_and_twice_the_cycles_give_the_same_shares(monkeypatch: pytest.MonkeyPatch) -> None:
    """The 12 s planar AFSMC tracking run's shares with ramps of TAPER_CYCLES / 2 and 2 TAPER_CYCLES
    cutoff periods are within END_AGREEMENT of TAPER_CYCLES': the leakage is gone by then."""
    from afsmc import run_scenario
    from afsmc.analysis import spectrum
    from afsmc.model.robot import RobotModel

    rows = run_scenario("tracking", "afsmc", RobotModel.planar_arm(), duration=12.0, dt=DT).tau.T
    shares = {}
    for cycles in (TAPER_CYCLES // 2, TAPER_CYCLES, 2 * TAPER_CYCLES):
        monkeypatch.setattr(spectrum, "TAPER_CYCLES", cycles)
        shares[cycles] = high_power_share(rows, DT, CUTOFF)
    for cycles in (TAPER_CYCLES // 2, 2 * TAPER_CYCLES):
        np.testing.assert_allclose(shares[cycles], shares[TAPER_CYCLES], rtol=END_AGREEMENT)
