"""A result logged at a lower rate: full-rate metrics kept, its rate recorded, old files loaded, envelopes."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pytest

from afsmc import InvalidParameterError, SimulationResult, compute_metrics, run_scenario
from afsmc.analysis.metrics import at_log_rate, iae, log_samples, total_variation_rate
from afsmc.analysis.plotting import envelope
from afsmc.cli import main
from afsmc.simulation.result import ARRAYS

#: A result written by afsmc before results recorded their log rate (0.01 s of AFSMC tracking).
OLD_RESULT = Path(__file__).parent / "data" / "result_before_log_rate.npz"


@pytest.fixture(scope="module")
def chattering() -> SimulationResult:
    """0.3 s of relay SMC on the paper's tracking task: a torque that switches every step."""
    return run_scenario("tracking", "smc", duration=0.3)


def test_metrics_of_a_thinned_result_are_the_full_rate_metrics(chattering: SimulationResult) -> None:
    """At 1 kHz the result keeps the metrics of every step, bit for bit; its own samples would give others."""
    full = compute_metrics(chattering)
    thinned = at_log_rate(chattering, 1000.0)
    assert thinned.t.size == 301 and thinned.log_every == 10 and thinned.log_rate == pytest.approx(1000.0)
    assert compute_metrics(thinned).to_dict() == full.to_dict()
    np.testing.assert_array_equal(iae(thinned), full.iae)
    np.testing.assert_array_equal(total_variation_rate(thinned, "u_r"), full.reaching_chattering)
    alone = SimulationResult(**{name: getattr(thinned, name) for name in ARRAYS}, info=thinned.info)
    assert not np.allclose(compute_metrics(alone).chattering, full.chattering, rtol=1e-3)


def test_a_thinned_result_saves_its_rate_and_metrics_and_loads_them_back(
    chattering: SimulationResult, tmp_path: Path
) -> None:
    """The .npz records the log rate and the kept metrics; loading gives the same result and metrics."""
    thinned = at_log_rate(chattering, 500.0)
    loaded = SimulationResult.load(thinned.save(tmp_path / "r.npz"))
    assert (loaded.log_every, loaded.log_rate) == (20, thinned.log_rate)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(loaded, name), getattr(thinned, name), err_msg=name)
    assert compute_metrics(loaded).to_dict() == compute_metrics(chattering).to_dict()
    with np.load(tmp_path / "r.npz") as npz:
        meta = json.loads(str(npz["meta"]))
    assert meta["log_every"] == 20 and meta["log_rate"] == pytest.approx(500.0)


def test_a_result_file_of_before_the_log_rate_loads_as_a_full_rate_result() -> None:
    """The old format (no log rate, no kept metrics, e stored) loads, logged at every step of its dt."""
    old = SimulationResult.load(OLD_RESULT)
    assert old.log_every == 1 and old.kept is None and old.t.size == 101
    assert old.log_rate == pytest.approx(1.0 / old.info["dt"])
    np.testing.assert_array_equal(old.e, old.q_d - old.q)
    assert np.all(np.isfinite(compute_metrics(old).iae))


def test_thinning_keeps_the_last_sample_and_at_least_the_rate_asked(chattering: SimulationResult) -> None:
    """3 kHz of a 10 kHz log is every 3rd step (3333 Hz) and the last; at or above the log's rate, a no-op."""
    thinned = at_log_rate(chattering, 3000.0)
    assert thinned.log_every == 3 and thinned.t[-1] == chattering.t[-1]
    np.testing.assert_array_equal(thinned.t[:-1], chattering.t[:-1:3])
    assert thinned.duration == chattering.duration
    assert at_log_rate(chattering, 1e4) is chattering and at_log_rate(chattering, None) is chattering
    assert at_log_rate(thinned, 100.0).kept is thinned.kept  # thinned again: the same full-rate metrics


def test_other_metric_settings_on_a_thinned_result_are_refused(chattering: SimulationResult) -> None:
    """A sample time or cutoff other than the kept one would need the full log: a clear error."""
    thinned = at_log_rate(chattering, 1000.0)
    with pytest.raises(InvalidParameterError, match="cutoff must be 50"):
        compute_metrics(thinned, cutoff=20.0)
    with pytest.raises(InvalidParameterError, match=r"sample_time must be 0\.001"):
        compute_metrics(thinned, sample_time=1e-2)
    with pytest.raises(InvalidParameterError, match="log_rate"):
        at_log_rate(chattering, -1.0)


def test_kept_metrics_are_exactly_those_of_compute_metrics(chattering: SimulationResult) -> None:
    """Every field of Metrics is kept (a new metric cannot be forgotten by the thinned format)."""
    kept = at_log_rate(chattering, 1000.0).kept
    assert kept is not None
    assert set(kept.values) == set(asdict(compute_metrics(chattering)))


def test_the_samples_to_draw_are_the_logged_ones_and_answer_for_no_metric(
    chattering: SimulationResult,
) -> None:
    """log_samples gives at_log_rate's samples to the bit, before any metric is computed, and refuses
    a metric rather than give one of its own samples; at full rate it is the result itself."""
    drawn, logged = log_samples(chattering, 1000.0), at_log_rate(chattering, 1000.0)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(drawn, name), getattr(logged, name), err_msg=name)
    assert (drawn.log_every, drawn.status) == (logged.log_every, logged.status)
    with pytest.raises(InvalidParameterError, match="metric"):
        compute_metrics(drawn)
    with pytest.raises(InvalidParameterError, match="metric"):
        iae(drawn)
    assert log_samples(chattering, None) is chattering and log_samples(chattering, 1e9) is chattering


def test_an_envelope_keeps_each_columns_extremes() -> None:
    """Reduced to 100 columns, a ±1 relay over a sine keeps its band; a short curve is drawn as it is."""
    t = np.linspace(0.0, 1.0, 100_001)
    y = np.sin(2 * np.pi * t) + np.where(np.arange(t.size) % 2, 1.0, -1.0)
    te, ye = envelope(t, y, 100)
    assert te.size == ye.size == 200
    assert ye.max() == y.max() and ye.min() == y.min()
    starts = np.searchsorted(t, te[::2])
    pairs = ye.reshape(-1, 2)
    np.testing.assert_array_equal(pairs.max(axis=1), np.maximum.reduceat(y, starts))
    np.testing.assert_array_equal(pairs.min(axis=1), np.minimum.reduceat(y, starts))
    assert np.all(pairs[::2, 0] <= pairs[::2, 1]) and np.all(pairs[1::2, 0] >= pairs[1::2, 1])


def test_an_envelope_joins_columns_at_their_near_ends() -> None:
    """The line through a chattering band goes down one column and up the next: its strokes are
    about the band once (the zigzag of min then max in every column drew it twice)."""
    t = np.linspace(0.0, 1.0, 100_001)
    y = np.where(np.arange(t.size) % 2, 1.0, -1.0)  # a ±1 relay: every column spans [-1, 1]
    _, ye = envelope(t, y, 100)
    assert np.abs(np.diff(ye)).sum() == pytest.approx(2.0 * 100, abs=2.0)
    short = np.arange(150.0)
    assert envelope(short, short, 100)[1] is short


def test_an_envelope_leaves_a_gap_where_a_column_is_all_nan() -> None:
    """NaN samples are ignored within a column, and a column of NaN only is a gap (NaN), not a value."""
    y = np.arange(1000.0)
    y[100:300] = np.nan
    _, ye = envelope(np.arange(1000.0), y, 10)
    assert np.isnan(ye[2:6]).all() and np.isfinite(ye[:2]).all() and np.nanmax(ye[-2:]) == 999.0


def test_the_command_line_logs_at_1_khz_and_writes_the_full_rate_metrics(tmp_path: Path) -> None:
    """By default run writes 1 kHz signals with every-step metrics; --log-rate full writes every step."""
    base = ["run", "--controller", "smc", "--duration", "0.1", "--quiet"]
    assert main([*base, "--out", str(tmp_path / "a"), "--no-plot"]) == 0
    assert main([*base, "--out", str(tmp_path / "b"), "--log-rate", "full"]) == 0
    a, b = (SimulationResult.load(tmp_path / x / "planar_3dof_tracking_smc.npz") for x in "ab")
    assert (a.t.size, a.log_rate, b.t.size, b.log_every) == (101, pytest.approx(1000.0), 1001, 1)
    assert not (tmp_path / "a" / "planar_3dof_tracking_smc.png").exists()
    assert (tmp_path / "b" / "planar_3dof_tracking_smc.png").exists()
    ja, jb = (json.loads((tmp_path / x / "planar_3dof_tracking_smc.json").read_text()) for x in "ab")
    assert ja["iae"] == jb["iae"] and ja["chattering"] == jb["chattering"] and ja["log_rate"] == 1000.0
