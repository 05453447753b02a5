"""Figures of a campaign: the distribution of each index per controller, as box or violin plots.

Functions return figures and never show them; ``save_summary_plot`` writes one (PNG by default).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from afsmc.analysis.plotting import pyplot
from afsmc.core.dependencies import optional_import
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import check_output_path, write_figure
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.campaign.summary import SUMMARY_METRICS

if TYPE_CHECKING:
    from matplotlib.figure import Figure

KINDS = ("box", "violin")


def plot_summary(
    table: ResultTable,
    metrics: tuple[str, ...] = tuple(SUMMARY_METRICS),
    kind: str = "box",
    title: str = "",
    controllers: tuple[str, ...] | None = None,
) -> Figure:
    """One panel per index with one box (or violin) per controller, over its ``ok`` runs.

    A panel uses a log scale when its values span more than a decade (SMC's IAE beside the
    fuzzy laws' would squash theirs to zero on a linear one). Each tick label gives the
    controller's divergence rate.
    """
    if kind not in KINDS:
        raise InvalidParameterError("kind", kind, f"one of {', '.join(KINDS)}")
    plt = pyplot()
    names = table["controller"]
    controllers = controllers or tuple(dict.fromkeys(str(n) for n in names))
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 4.0), squeeze=False)
    labels = []
    for c in controllers:
        status = table["status"][names == c]
        rate = 100.0 * float(np.mean(status == "diverged")) if status.size else float("nan")
        labels.append(f"{c.upper()}\n{rate:.0f} % diverged")
    for ax, metric in zip(axes[0], metrics, strict=True):
        data = [table[metric][(names == c) & (table["status"] == "ok")].astype(float) for c in controllers]
        data = [d[np.isfinite(d)] for d in data]
        positions = [i + 1 for i, d in enumerate(data) if d.size]
        present = [d for d in data if d.size]
        if present:
            if kind == "box":
                ax.boxplot(present, positions=positions, widths=0.6, showfliers=True)
            else:
                ax.violinplot(present, positions=positions, showmedians=True)
            values = np.concatenate(present)
            positive = values[values > 0]
            if positive.size and positive.max() / positive.min() > 10.0:
                ax.set_yscale("log")
        ax.set_xticks(range(1, len(controllers) + 1), labels)
        ax.set_title(SUMMARY_METRICS.get(metric, metric))
        ax.grid(True, axis="y", alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def check_figure_path(path: str | Path, field: str = "path") -> Path:
    """``path`` as a figure file matplotlib can write: its suffix one of matplotlib's formats (none:
    PNG), checked before a campaign runs rather than after it.

    Raises:
        InvalidParameterError: Another suffix (the formats are listed), or a path that cannot be
            written (:func:`~afsmc.core.files.check_output_path`).
    """
    path = check_output_path(path, field)
    formats = optional_import("matplotlib.backend_bases", "figures", "'afsmc[plot]'").FigureCanvasBase
    kinds = sorted(formats.get_supported_filetypes())
    if path.suffix and path.suffix[1:].lower() not in kinds:
        raise InvalidParameterError(field, str(path), "a figure file: " + ", ".join(f".{k}" for k in kinds))
    return path


def save_summary_plot(table: ResultTable, path: str | Path, kind: str = "box", title: str = "") -> Path:
    """Write :func:`plot_summary` in the format of the path's suffix (PNG without one) and return
    its path."""
    path = check_figure_path(path)
    fig = plot_summary(table, kind=kind, title=title)
    return write_figure(path, fig, close=True)
