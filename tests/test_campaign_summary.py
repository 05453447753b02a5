"""Campaign statistics, figures and the progress bar."""

from __future__ import annotations

import io
import time
from pathlib import Path

import numpy as np
import pytest

from afsmc.experiments.campaign.plots import save_summary_plot
from afsmc.experiments.campaign.progress import ProgressBar, format_duration
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.campaign.summary import format_summary, summarize, worst_runs


def _table() -> ResultTable:
    rng = np.random.default_rng(0)
    n = 40
    controllers = np.array(["smc", "afsmc"] * (n // 2), dtype=object)
    status = np.array(["ok"] * n, dtype=object)
    status[[0, 6]] = "diverged"  # two SMC runs
    status[3] = "error"  # one AFSMC run
    return ResultTable(
        {
            "run": np.arange(n),
            "controller": controllers,
            "status": status,
            "iae": rng.uniform(0.0, 1.0, n),
            "itae": rng.uniform(0.0, 1.0, n),
            "chattering": rng.uniform(1.0, 1e4, n),
        }
    )


def test_statistics_match_an_independent_computation() -> None:
    """Mean, median, p95 and worst equal numpy's over the finished runs of each controller."""
    table = _table()
    summaries = summarize(table)
    for s in summaries:
        mask = (table["controller"] == s.controller) & (table["status"] == "ok")
        values = table["iae"][mask]
        st = s.stats["iae"]
        assert st.mean == np.mean(values) and st.median == np.median(values)
        assert st.p95 == np.percentile(values, 95) and st.worst == values.max()
        assert table["iae"][st.worst_run] == values.max()


def test_divergence_rate_and_counts() -> None:
    """Diverged and failed runs are counted, and the divergence rate is diverged over runs."""
    smc, afsmc = summarize(_table())
    assert (smc.runs, smc.ok, smc.diverged, smc.errors) == (20, 18, 2, 0)
    assert smc.divergence_rate == 0.1 and smc.diverged_runs == (0, 6)
    assert (afsmc.ok, afsmc.errors, afsmc.divergence_rate) == (19, 1, 0.0)


def test_a_run_that_ended_without_tracking_is_counted_and_in_the_statistics() -> None:
    """A row that reached its final time but lost tracking is counted apart, shown in the table, and
    its indices are in the statistics: here it is SMC's worst IAE (it was left out of both)."""
    table = _table()
    table["status"][4] = "lost tracking"  # an SMC run, with the largest IAE of all
    table["iae"][4] = 10.0
    smc = summarize(table)[0]
    assert (smc.ok, smc.untracked, smc.diverged) == (17, 1, 2)
    assert smc.stats["iae"].worst == 10.0 and smc.stats["iae"].worst_run == 4
    assert worst_runs([smc])["smc"] == 4
    header, _, first = format_summary([smc]).splitlines()[:3]
    assert "did not track" in header and first.split()[:6] == ["SMC", "20", "10.0", "%", "0", "1"]


def test_table_lists_each_controller_and_index() -> None:
    """The text table has a line per controller and index, and Markdown has a header rule."""
    summaries = summarize(_table())
    text = format_summary(summaries)
    assert "SMC" in text and "AFSMC" in text and "10.0 %" in text
    assert text.count("IAE [rad·s]") == 2 and text.count("chattering [N·m/s]") == 2
    assert format_summary(summaries, markdown=True).splitlines()[1].startswith("|---")
    assert set(worst_runs(summaries)) == {"smc", "afsmc"}


def test_summary_plot_is_written(tmp_path: Path) -> None:
    """The box and violin figures are written as PNG files."""
    for kind in ("box", "violin"):
        path = save_summary_plot(_table(), tmp_path / f"s_{kind}.png", kind=kind, title="t")
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_progress_shows_done_failed_and_time_left() -> None:
    """The bar counts runs and failures and estimates the time left once runs finish."""
    stream = io.StringIO()
    bar = ProgressBar(10, done=2, failed=1, stream=stream)
    bar.update(3, 1)
    line = bar.line()
    assert "5/10 runs" in line and "2 failed" in line and "left" in line
    bar.update(5, 0)
    assert bar.line().endswith("done") and stream.getvalue()


def test_a_bar_of_work_estimates_the_time_left_from_the_work_done() -> None:
    """With the runs' work given, the time left is the work left at the work rate so far, not the
    runs left at the run rate: one run of a quarter of the work leaves three times its time."""
    bar = ProgressBar(4, stream=None, work=100.0)
    time.sleep(0.2)
    bar.update(1, 0, work=25.0)
    left = bar.eta()
    assert 2.9 * bar.elapsed() < left <= 3.0 * bar.elapsed()
    counted = ProgressBar(4, stream=None)
    time.sleep(0.2)
    counted.update(1, 0)
    assert counted.eta() == pytest.approx(3.0 * counted.elapsed(), rel=0.05)
    bar.update(3, 0, work=75.0)  # all the work done: nothing left
    assert bar.eta() == 0.0


def test_progress_names_what_is_not_a_failure() -> None:
    """A leaderboard's bar calls its runs that lost tracking 'did not track', not 'failed'."""
    bar = ProgressBar(4, label="leaderboard", stream=None, failure="did not track")
    bar.update(2, 1)
    assert "2/4 runs, 1 did not track," in bar.line() and "failed" not in bar.line()


def test_durations_read_naturally() -> None:
    """Durations are shown in s, min:s or h:min."""
    assert (format_duration(42), format_duration(187), format_duration(7500)) == ("42s", "3m07s", "2h05m")
    assert format_duration(float("inf")) == "?"


def test_summary_plot_uses_a_log_scale_beyond_a_decade() -> None:
    """SMC's IAE 15 times the fuzzy laws' puts the IAE panel on a log scale, so theirs are not squashed."""
    from afsmc.analysis.plotting import pyplot
    from afsmc.experiments.campaign.plots import plot_summary

    runs = np.arange(6)
    table = ResultTable(
        {
            "run": runs,
            "controller": np.array(["smc", "fsmc", "afsmc"] * 2),
            "status": np.array(["ok"] * 6),
            "iae": np.array([0.09, 0.006, 0.0058, 0.095, 0.0062, 0.006]),
            "itae": np.array([0.05, 0.04, 0.04, 0.05, 0.04, 0.04]),
            "chattering": np.array([9e8, 1e4, 1.8e4, 9e8, 1.1e4, 1.9e4]),
        }
    )
    fig = plot_summary(table)
    assert [ax.get_yscale() for ax in fig.axes] == ["log", "linear", "log"]
    pyplot().close(fig)
