"""Figures of a run, like the paper's Figs. 12-16; functions return figures and never show them.

A curve of more samples than its axes have pixel columns is drawn as its envelope: the
smallest and the largest value in each column (:func:`envelope`), so that a figure of a
long run costs little and a chattering torque still shows its full band.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from afsmc.core.dependencies import optional_import
from afsmc.simulation.result import SimulationResult

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Signals that :func:`plot_signal` can draw, with their axis labels.
SIGNALS = {
    "q": "q [rad]",
    "e": "e = q_d - q [rad]",
    "tau": "τ [N·m]",
    "s": "s [rad]",
    "gain": "reaching gain [N·m]",
}


#: Joints drawn at most (a figure of 300 joints would take minutes and show nothing legible).
MAX_JOINT_PANELS = 8
#: Values beyond this magnitude (a diverged run) are left out of a figure, as non-finite ones are.
PLOT_LIMIT = 1e100


#: The overview's margins [in]: left (tick labels and the y label), right, top (the title and
#: the joints' names), bottom (the t axis), and the gaps between columns and rows. Fixed, where
#: ``tight_layout`` measured every tick label first (half the cost of the figure); they are its
#: widest margins on the arms of ``afsmc robots`` (tick labels of up to eight characters).
OVERVIEW_MARGINS = {"left": 1.1, "right": 0.2, "top": 0.7, "bottom": 0.6, "column_gap": 1.0, "row_gap": 0.35}


#: Envelope columns per pixel column of the axes (2: still one per pixel when saved at up to 2x the dpi).
COLUMNS_PER_PIXEL = 2


def envelope(t: np.ndarray, values: np.ndarray, columns: int) -> tuple[np.ndarray, np.ndarray]:
    """(t, values) reduced to the minimum and maximum of each of ``columns`` runs of samples.

    Each run gives two points at its first time, its minimum and its maximum, the minimum
    first in every other run: the line goes down one column and up the next, joining them at
    their near ends, where min then max everywhere drew each column's band twice (down again
    to the next minimum), twice the strokes to render on a chattering or long run (NaN are
    ignored; a run of NaN only gives NaN, a gap). A curve of at most ``2 * columns`` samples
    is returned as it is.
    """
    if values.size <= 2 * columns:
        return t, values
    starts = np.unique(np.linspace(0, values.size, columns, endpoint=False).astype(int))
    with np.errstate(invalid="ignore"):
        low, high = np.fmin.reduceat(values, starts), np.fmax.reduceat(values, starts)
    extremes = np.column_stack([low, high])
    extremes[1::2] = extremes[1::2, ::-1]
    return np.repeat(t[starts], 2), extremes.ravel()


def _curve(ax: Any, t: np.ndarray, values: np.ndarray, *style: str, **options: Any) -> None:
    """Draw ``values`` against ``t`` on ``ax``, as its envelope per pixel column when it is longer."""
    columns = max(1, int(COLUMNS_PER_PIXEL * ax.bbox.width))
    ax.plot(*envelope(t, plottable(values), columns), *style, **options)


def plottable(values: np.ndarray) -> np.ndarray:
    """``values`` with non-finite and huge entries (beyond :data:`PLOT_LIMIT`) as NaN (not drawn)."""
    values = np.asarray(values, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(values) & (np.abs(values) <= PLOT_LIMIT), values, np.nan)


def shown_joints(result: SimulationResult) -> tuple[int, str]:
    """How many joints a figure draws, and a note for its title when that is not all of them."""
    n = result.joint_count
    if n <= MAX_JOINT_PANELS:
        return n, ""
    return MAX_JOINT_PANELS, f" (joints 1-{MAX_JOINT_PANELS} of {n})"


def _controller(result: SimulationResult) -> str:
    return str(result.info.get("controller", ""))


def _status_note(result: SimulationResult) -> str:
    return "" if result.success else f" [{result.status} at t = {result.t[-1]:.3g} s]"


def pyplot() -> Any:
    """matplotlib.pyplot, imported on first use with an install hint."""
    return optional_import("matplotlib.pyplot", "plotting", "'afsmc[plot]'")


def plot_signal(
    results: Sequence[SimulationResult], signal: str, title: str = "", apart: Sequence[str] = ()
) -> Figure:
    """One row per joint (at most :data:`MAX_JOINT_PANELS`): the signal of each result (and q_d for q).

    The controllers named in ``apart`` (e.g. the relay SMC, whose torque band would flatten
    the others) get a column of their own with its own scale, on the left.
    """
    plt = pyplot()
    n, note = shown_joints(results[0])
    alone = [r for r in results if _controller(r) in apart]
    together = [r for r in results if _controller(r) not in apart]
    groups = [g for g in (alone, together) if g]
    fig, axes = plt.subplots(
        n, len(groups), sharex=True, figsize=(8 if len(groups) == 1 else 12, 2.2 * n), squeeze=False
    )
    for col, group in enumerate(groups):
        for j, ax in enumerate(axes[:, col]):
            if signal == "q":
                _curve(ax, results[0].t, results[0].q_d[:, j], "k--", lw=1.2, label="q_d")
            for r in group:  # one colour per controller across the columns
                color = f"C{next(i for i, x in enumerate(results) if x is r)}"
                label = _controller(r) + _status_note(r)
                _curve(ax, r.t, getattr(r, signal)[:, j], lw=0.9, color=color, label=label)
            if col == 0:
                ax.set_ylabel(f"joint {j + 1}\n{SIGNALS[signal]}")
            ax.grid(True, alpha=0.3)
        axes[0, col].legend(loc="upper right", fontsize=8, ncol=len(group) + 1)
        axes[-1, col].set_xlabel("t [s]")
    fig.suptitle((title or SIGNALS[signal]) + note)
    fig.tight_layout()
    return fig


def plot_overview(result: SimulationResult) -> Figure:
    """Position, error, torque, s and gain of one run, one column per joint (at most the first eight)."""
    plt = pyplot()
    n, note = shown_joints(result)
    names = ["q", "e", "tau", "s", "gain"]
    fig, axes = plt.subplots(len(names), n, sharex=True, figsize=(3.6 * n, 9), squeeze=False)
    _fixed_margins(fig, len(names), n)
    for row, name in enumerate(names):
        for j in range(n):
            ax = axes[row, j]
            _curve(ax, result.t, getattr(result, name)[:, j], lw=0.9, label=name)
            if name == "q":  # over q, so that it shows where the run tracks
                _curve(ax, result.t, result.q_d[:, j], "k--", lw=1.0, label="q_d (desired)")
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel(SIGNALS[name])
            if row == 0:
                ax.set_title(f"joint {j + 1}")
    axes[0, 0].legend(loc="best", fontsize=7)  # which of the two curves of q is the motion asked for
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    what = f"{result.info.get('controller', '')} on {result.info.get('scenario', '')}"
    fig.suptitle(what + _status_note(result) + note)
    return fig


def _fixed_margins(fig: Figure, rows: int, columns: int) -> None:
    """Lay out a grid of axes by :data:`OVERVIEW_MARGINS` (inches), before any curve is drawn."""
    m = OVERVIEW_MARGINS
    width, height = fig.get_size_inches()
    axes_width = (width - m["left"] - m["right"] - (columns - 1) * m["column_gap"]) / columns
    axes_height = (height - m["top"] - m["bottom"] - (rows - 1) * m["row_gap"]) / rows
    fig.subplots_adjust(
        left=m["left"] / width,
        right=1 - m["right"] / width,
        top=1 - m["top"] / height,
        bottom=m["bottom"] / height,
        wspace=m["column_gap"] / axes_width,
        hspace=m["row_gap"] / axes_height,
    )


def plot_error_log(results: Sequence[SimulationResult]) -> Figure:
    """|e| on a log scale per joint, where controllers that differ by decades can be told apart."""
    plt = pyplot()
    n, note = shown_joints(results[0])
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.2 * n), squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        for r in results:
            label = str(r.info.get("controller")) + _status_note(r)
            _curve(ax, r.t, np.maximum(np.abs(plottable(r.e[:, j])), 1e-12), lw=0.8, label=label)
        ax.set_yscale("log")
        ax.set_ylabel(f"joint {j + 1}\n|e| [rad]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    if note:
        fig.suptitle("|e|" + note)
    fig.tight_layout()
    return fig
