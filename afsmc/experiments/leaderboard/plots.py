"""Figures of a leaderboard, per robot: the score per perturbation and track, and the settled
error along each range.

Functions return figures and never show them; :func:`save_plots` writes them as PNG files
through afsmc's one writer.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from afsmc.analysis.plotting import pyplot
from afsmc.core.dependencies import optional_import
from afsmc.core.files import write_figure
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS
from afsmc.experiments.leaderboard.scores import passing
from afsmc.experiments.leaderboard.summary import BoardSummary

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_scores(summary: BoardSummary, robot: str, config: LeaderboardConfig) -> Figure:
    """Grouped bars, one panel per track: for each perturbation, each controller's share of runs that pass."""
    plt = pyplot()
    names, controllers, tracks = config.perturbations, config.controllers, summary.tracks
    fig, axes = plt.subplots(len(tracks), 1, figsize=(max(8.0, 1.3 * len(names)), 3.2 * len(tracks) + 1.0))
    axes = np.atleast_1d(axes)
    width = 0.8 / len(controllers)
    x = np.arange(len(names))
    for ax, track in zip(axes, tracks, strict=True):
        score = {
            (c.perturbation, c.controller): c.score
            for c in summary.cells
            if c.robot == robot and c.track == track
        }
        for k, controller in enumerate(controllers):
            heights = [score[(p, controller)] for p in names]
            ax.bar(x + (k - (len(controllers) - 1) / 2) * width, heights, width, label=controller.upper())
        ax.set_xticks(x, [PERTURBATIONS[p].label for p in names] if ax is axes[-1] else [""] * len(names))
        ax.set_ylim(0.0, 1.05)
        ax.set_ylabel(f"{track}: share passing", fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
    plt.setp(axes[-1].get_xticklabels(), rotation=25, ha="right")
    axes[0].set_title(f"{config.name}: {robot} (tolerance {100 * config.tolerance:g} % of the amplitude)")
    axes[-1].legend(
        ncol=min(len(controllers), 7), fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.45)
    )
    fig.tight_layout()
    return fig


def plot_errors(table: ResultTable, robot: str, config: LeaderboardConfig) -> Figure:
    """One panel per perturbation, the designed track: the settled error over the amplitude against
    the value, per controller (median over the seeds of the runs that finished).

    Values where some seed did not pass are crosses at the top of the panel, one row per
    controller; the dashed line is the tolerance.
    """
    plt = pyplot()
    names = config.perturbations
    columns = min(5, len(names))
    rows = -(-len(names) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.2 * columns, 2.8 * rows), squeeze=False)
    mine = table.select((table["robot"] == robot) & (table["track"] == "designed"))
    ok = passing(mine, config.tolerance)
    ratios = mine["settled_ratio"].astype(float)
    finite = ratios[np.isfinite(ratios) & ok]
    top = 3 * max(float(np.max(finite)) if finite.size else 1.0, config.tolerance)
    bottom = max(float(np.min(finite[finite > 0])) / 2 if np.any(finite > 0) else 1e-4, 1e-8)
    ticker = optional_import("matplotlib.ticker", "plotting", "'afsmc[plot]'")
    for ax, name in zip(axes.flat, names, strict=False):
        here = mine["perturbation"] == name
        for k, controller in enumerate(config.controllers):
            mask = here & (mine["controller"] == controller)
            values = np.unique(mine["value"][mask].astype(float))
            median = [
                np.nanmedian(np.where(ok, ratios, np.nan)[mask & (mine["value"] == v)])
                if np.any(ok[mask & (mine["value"] == v)])
                else np.nan
                for v in values
            ]
            failed = [v for v in values if not np.all(ok[mask & (mine["value"] == v)])]
            (line,) = ax.plot(values, median, marker="o", ms=3, lw=1, label=controller.upper())
            ax.plot(failed, np.full(len(failed), top * 1.4**k), "x", color=line.get_color(), ms=5)
        ax.axhline(config.tolerance, color="k", ls="--", lw=0.8)
        ax.set_yscale("log")
        ax.set_ylim(bottom, top * 1.4 ** len(config.controllers))
        ax.xaxis.set_major_locator(ticker.MaxNLocator(4))
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
        p = PERTURBATIONS[name]
        ax.set_title(p.label, fontsize=9)
        ax.set_xlabel(p.unit, fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(names) :]:
        ax.set_visible(False)
    axes[0, 0].set_ylabel("max |e| / amplitude, 2nd half")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(config.controllers), fontsize=8)
    fig.suptitle(f"{config.name}: {robot}, designed track (× : some seed did not pass)")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 0.96))
    return fig


def save_plots(
    table: ResultTable, summary: BoardSummary, config: LeaderboardConfig, folder: Path
) -> list[Path]:
    """Write ``<robot>_scores.png`` and ``<robot>_errors.png`` for each robot into ``folder``."""
    paths = []
    for robot in config.robots:
        name = Path(robot).stem
        scores = plot_scores(summary, robot, config)
        paths.append(write_figure(folder / f"{name}_scores.png", scores, close=True))
        errors = plot_errors(table, robot, config)
        paths.append(write_figure(folder / f"{name}_errors.png", errors, close=True))
    return paths
