"""Statistics of a campaign per controller: mean, median, p95 and worst of each index, and divergence."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from afsmc.core.markdown import markdown_table
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.comparison import number_text

#: Indices summarized by default, with their labels (totals over the joints).
SUMMARY_METRICS = {"iae": "IAE [rad·s]", "itae": "ITAE [rad·s²]", "chattering": "chattering [N·m/s]"}


@dataclass(frozen=True)
class Statistics:
    """One index of one controller over its runs that reached their final time (tracking or not).

    Attributes:
        mean, median, p95: Of the index over those runs (p95: 95th percentile, linear).
        worst: The largest value.
        worst_run: Run index of the largest value (-1 when there is no run).
    """

    mean: float
    median: float
    p95: float
    worst: float
    worst_run: int


@dataclass(frozen=True)
class ControllerSummary:
    """The runs of one controller.

    Attributes:
        controller: Its name.
        runs: Rows recorded.
        ok, diverged, errors: Rows by status.
        untracked: Rows that reached their final time without tracking (``lost tracking``,
            ``joint limits``, ``saturated``): counted apart, and in the statistics, whose worst
            they may be.
        stats: Index name → statistics over the runs that reached their final time.
        diverged_runs: Run indices that diverged (at most the first 20).
    """

    controller: str
    runs: int
    ok: int
    diverged: int
    errors: int
    untracked: int
    stats: dict[str, Statistics]
    diverged_runs: tuple[int, ...]

    @property
    def divergence_rate(self) -> float:
        """Diverged runs over recorded runs, in [0, 1]."""
        return self.diverged / self.runs if self.runs else float("nan")


#: The percentile a summary gives beside the mean, the median and the worst [%].
PERCENTILE = 95


def _statistics(values: np.ndarray, runs: np.ndarray) -> Statistics:
    if values.size == 0:
        nan = float("nan")
        return Statistics(nan, nan, nan, nan, -1)
    i = int(np.argmax(values))
    return Statistics(
        float(np.mean(values)),
        float(np.median(values)),
        float(np.percentile(values, PERCENTILE)),
        float(values[i]),
        int(runs[i]),
    )


def summarize(
    table: ResultTable,
    metrics: tuple[str, ...] = tuple(SUMMARY_METRICS),
    controllers: tuple[str, ...] | None = None,
) -> list[ControllerSummary]:
    """One summary per controller, in ``controllers`` order (default: order of first appearance)."""
    names = table["controller"]
    if controllers is None:
        controllers = tuple(dict.fromkeys(str(n) for n in names))
    summaries = []
    for name in controllers:
        rows = table.select(names == name)
        status = rows["status"]
        ended = rows.select((status != "diverged") & (status != "error"))  # every index is finite
        ok = int((status == "ok").sum())
        diverged = rows["run"][status == "diverged"]
        summaries.append(
            ControllerSummary(
                controller=name,
                runs=len(rows),
                ok=ok,
                diverged=int(diverged.size),
                errors=int((status == "error").sum()),
                untracked=len(ended) - ok,
                stats={m: _statistics(ended[m].astype(float), ended["run"]) for m in metrics},
                diverged_runs=tuple(int(r) for r in np.sort(diverged)[:20]),
            )
        )
    return summaries


def summary_json(summaries: list[ControllerSummary]) -> dict[str, Any]:
    """Plain data for JSON: controller → counts, divergence rate and statistics."""
    return {
        s.controller: {
            "runs": s.runs,
            "ok": s.ok,
            "diverged": s.diverged,
            "errors": s.errors,
            "untracked": s.untracked,
            "divergence_rate": s.divergence_rate,
            "stats": {m: asdict(v) for m, v in s.stats.items()},
        }
        for s in summaries
    }


def format_summary(summaries: list[ControllerSummary], markdown: bool = False) -> str:
    """A table: per controller its counts, then one line per index (mean, median, p95, worst)."""
    head = [
        "controller",
        "runs",
        "diverged",
        "errors",
        "did not track",
        "index",
        "mean",
        "median",
        "p95",
        "worst",
        "worst run",
    ]
    rows: list[list[str]] = []
    for s in summaries:
        first = True
        for metric, st in s.stats.items():
            counts = [
                s.controller.upper(),
                str(s.runs),
                f"{number_text(100 * s.divergence_rate, '.1f', '-')} %",
                str(s.errors),
                str(s.untracked),
            ]
            rows.append(
                (counts if first else [""] * len(counts))
                + [SUMMARY_METRICS.get(metric, metric)]
                + [number_text(v, missing="-") for v in (st.mean, st.median, st.p95, st.worst)]
                + [str(st.worst_run) if st.worst_run >= 0 else "-"]
            )
            first = False
    if markdown:
        return "\n".join(markdown_table(head, rows))
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    left = {0, 5}
    fmt = "  ".join(f"{{:<{w}}}" if i in left else f"{{:>{w}}}" for i, w in enumerate(widths))
    rule = "-" * (sum(widths) + 2 * (len(widths) - 1))
    return "\n".join([fmt.format(*head), rule, *(fmt.format(*r) for r in rows)])


def worst_runs(summaries: list[ControllerSummary], metric: str = "iae") -> dict[str, int]:
    """Controller → run index of its worst finished run by ``metric`` (for ``afsmc run --from-sweep``)."""
    return {s.controller: s.stats[metric].worst_run for s in summaries if s.stats[metric].worst_run >= 0}
