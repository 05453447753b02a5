"""Figures of a leaderboard, per robot: the score per perturbation, and the settled error along each range.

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
from afsmc.experiments.leaderboard.scores import CellScore

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_scores(cells: list[CellScore], robot: str, config: LeaderboardConfig) -> Figure:
    """Grouped bars: for each perturbation, each controller's share of the range that passes."""
    plt = pyplot()
    names, controllers = config.perturbations, config.controllers
    score = {(c.perturbation, c.controller): c.score for c in cells if c.robot == robot}
    fig, ax = plt.subplots(figsize=(max(8.0, 1.3 * len(names)), 4.2))
    width = 0.8 / len(controllers)
    x = np.arange(len(names))
    for k, controller in enumerate(controllers):
        heights = [score[(p, controller)] for p in names]
        ax.bar(x + (k - (len(controllers) - 1) / 2) * width, heights, width, label=controller.upper())
    ax.set_xticks(x, [PERTURBATIONS[p].label for p in names], rotation=25, ha="right")
    ax.set_ylim(0.0, 1.05)
    ax.set_ylabel("share of the range that passes")
    ax.set_title(f"{config.name}: {robot} (tolerance {config.tolerance:g} rad)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(ncol=min(len(controllers), 7), fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.32))
    fig.tight_layout()
    return fig


def plot_errors(table: ResultTable, robot: str, config: LeaderboardConfig) -> Figure:
    """One panel per perturbation: max |e| over the second half against the value, per controller.

    Runs that did not end ``ok`` are drawn as crosses at the top of the panel, one row per
    controller; the dashed line is the tolerance.
    """
    plt = pyplot()
    names = config.perturbations
    columns = min(5, len(names))
    rows = -(-len(names) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(3.2 * columns, 2.8 * rows), squeeze=False)
    mine = table.select(table["robot"] == robot)
    errors = mine["settled_error"].astype(float)
    finite = errors[np.isfinite(errors) & (mine["status"] == "ok")]
    top = 3 * max(float(np.max(finite)) if finite.size else 1.0, config.tolerance)
    bottom = max(float(np.min(finite[finite > 0])) / 2 if np.any(finite > 0) else 1e-4, 1e-8)
    ticker = optional_import("matplotlib.ticker", "plotting", "'afsmc[plot]'")
    for ax, name in zip(axes.flat, names, strict=False):
        rows_p = mine.select(mine["perturbation"] == name)
        for k, controller in enumerate(config.controllers):
            r = rows_p.select(rows_p["controller"] == controller)
            order = np.argsort(r["value"])
            value, error = r["value"][order], r["settled_error"][order].astype(float)
            ok = r["status"][order] == "ok"
            (line,) = ax.plot(value[ok], error[ok], marker="o", ms=3, lw=1, label=controller.upper())
            failed = np.full(int((~ok).sum()), top * 1.4**k)
            ax.plot(value[~ok], failed, "x", color=line.get_color(), ms=5)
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
    axes[0, 0].set_ylabel("max |e|, 2nd half [rad]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(config.controllers), fontsize=8)
    fig.suptitle(f"{config.name}: {robot} (× : the run did not end ok)")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 0.96))
    return fig


def save_plots(
    table: ResultTable, cells: list[CellScore], config: LeaderboardConfig, folder: Path
) -> list[Path]:
    """Write ``<robot>_scores.png`` and ``<robot>_errors.png`` for each robot into ``folder``."""
    paths = []
    for robot in config.robots:
        name = Path(robot).stem
        scores = plot_scores(cells, robot, config)
        paths.append(write_figure(folder / f"{name}_scores.png", scores, close=True))
        errors = plot_errors(table, robot, config)
        paths.append(write_figure(folder / f"{name}_errors.png", errors, close=True))
    return paths
