"""Figures of a run, like the paper's Figs. 12-16; functions return figures and never show them."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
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
    "s": "s",
    "gain": "reaching gain [N·m]",
}


#: Joints drawn at most (a figure of 300 joints would take minutes and show nothing legible).
MAX_JOINT_PANELS = 8
#: Values beyond this magnitude (a diverged run) are left out of a figure, as non-finite ones are.
PLOT_LIMIT = 1e100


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
                ax.plot(results[0].t, plottable(results[0].q_d[:, j]), "k--", lw=1.2, label="q_d")
            for r in group:  # one colour per controller across the columns
                color = f"C{next(i for i, x in enumerate(results) if x is r)}"
                values = plottable(getattr(r, signal)[:, j])
                ax.plot(r.t, values, lw=0.9, color=color, label=_controller(r) + _status_note(r))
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
    for row, name in enumerate(names):
        for j in range(n):
            ax = axes[row, j]
            if name == "q":
                ax.plot(result.t, plottable(result.q_d[:, j]), "k--", lw=1.0)
            ax.plot(result.t, plottable(getattr(result, name)[:, j]), lw=0.9)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel(SIGNALS[name])
            if row == 0:
                ax.set_title(f"joint {j + 1}")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    what = f"{result.info.get('controller', '')} on {result.info.get('scenario', '')}"
    fig.suptitle(what + _status_note(result) + note)
    fig.tight_layout()
    return fig


def plot_error_log(results: Sequence[SimulationResult]) -> Figure:
    """|e| on a log scale per joint, where controllers that differ by decades can be told apart."""
    plt = pyplot()
    n, note = shown_joints(results[0])
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.2 * n), squeeze=False)
    for j, ax in enumerate(axes[:, 0]):
        for r in results:
            label = str(r.info.get("controller")) + _status_note(r)
            ax.semilogy(r.t, np.maximum(np.abs(plottable(r.e[:, j])), 1e-12), lw=0.8, label=label)
        ax.set_ylabel(f"joint {j + 1}\n|e| [rad]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    if note:
        fig.suptitle("|e|" + note)
    fig.tight_layout()
    return fig


def plot_pareto(points: Mapping[str, tuple[float, float]], title: str = "") -> Figure:
    """IAE against chattering, one point per controller and gain, named in the legend.

    A legend rather than labels beside the points: variants that land on the same spot (the
    strongest fixed gain and AFSMC, say) would write their names over each other. An axis is
    logarithmic when its values span more than a decade, else linear, with a few ticks either
    way (log ticks across less than a decade pile up into an unreadable string).
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = "osD^vP*Xh"
    for k, (label, (error, chattering)) in enumerate(points.items()):
        ax.plot(chattering, error, markers[k % len(markers)], ms=7, alpha=0.8, label=label)
    values = np.array(list(points.values()), dtype=float).reshape(-1, 2)
    _scale(ax.yaxis, values[:, 0], ax.set_yscale)
    _scale(ax.xaxis, values[:, 1], ax.set_xscale)
    ax.set_xlabel("Σ chattering of u_r over joints [N·m/s]")
    ax.set_ylabel("Σ IAE over joints [rad·s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title or "IAE against chattering")
    fig.tight_layout()
    return fig


def _scale(axis: Any, values: np.ndarray, set_scale: Callable[[str], None]) -> None:
    """Log scale (a few labelled decades) when ``values`` span more than a decade, else linear."""
    from matplotlib.ticker import LogLocator, MaxNLocator, NullFormatter

    positive = values[np.isfinite(values) & (values > 0)]
    if positive.size and positive.max() / positive.min() > 10.0:
        set_scale("log")
        axis.set_major_locator(LogLocator(base=10.0, numticks=6))
        axis.set_minor_formatter(NullFormatter())
    else:
        axis.set_major_locator(MaxNLocator(5))
