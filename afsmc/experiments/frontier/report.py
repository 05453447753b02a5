"""The frontier in words, tables and figures: where each AFSMC lies against the fixed gains."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from afsmc.core.files import write_figure
from afsmc.core.markdown import markdown_table
from afsmc.core.types import Mask, Vector
from afsmc.experiments.comparison import number_text, numbers_text
from afsmc.experiments.frontier.geometry import dominated, margins
from afsmc.experiments.frontier.runs import Frontier, FrontierPoint

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: IAE an adaptive gain must save on every joint, against FSMC at its own mean gain [-].
MEAN_GAIN_ADVANTAGE = 0.05
#: How far outside the frontier a point must be [-]: with this much more IAE and more chattering it
#: would still be outside, so that runs whose chattering differs in the fourth digit (tracking's,
#: where the frontier stands almost vertical) are not told apart.
OUTSIDE_MARGIN = 0.01


class Verdict(NamedTuple):
    """Where one AFSMC lies, per joint and then for the sums over joints.

    Attributes:
        margin: ln(frontier IAE at its chattering / its IAE); > 0 is below the frontier.
        outside: Outside the frontier by :data:`OUTSIDE_MARGIN`: with that much more IAE and
            chattering, still below it and dominated by no fixed gain.
        iae_ratio: Its IAE / that of FSMC at its own mean gain (joints only).
        chattering_ratio: Its chattering / that of FSMC at its own mean gain (joints only).
    """

    margin: Vector
    outside: Mask
    iae_ratio: Vector
    chattering_ratio: Vector

    @property
    def beats_its_mean_gain(self) -> bool:
        """At least 5 % less IAE on every joint than FSMC at its own mean gain, at no more chattering."""
        return bool(
            np.all(self.iae_ratio <= 1.0 - MEAN_GAIN_ADVANTAGE) and np.all(self.chattering_ratio <= 1.0)
        )


def verdict(frontier: Frontier, supervisor: str) -> Verdict:
    """Where the AFSMC of ``supervisor`` lies against every fixed gain (the sweep and the mean gains)."""
    point, at_mean = frontier.adaptive[supervisor]
    fixed_iae, fixed_chattering = frontier.fixed_arrays()
    iae, chattering = (
        np.append(point.iae, point.iae.sum()),
        np.append(point.chattering, point.chattering.sum()),
    )
    below = margins(fixed_iae, fixed_chattering, iae, chattering)
    worse = (1.0 + OUTSIDE_MARGIN) * iae, (1.0 + OUTSIDE_MARGIN) * chattering
    clear = (margins(fixed_iae, fixed_chattering, *worse) > 0.0) & ~dominated(
        fixed_iae, fixed_chattering, *worse
    )
    return Verdict(below, clear, point.iae / at_mean.iae, point.chattering / at_mean.chattering)


def format_points(frontier: Frontier) -> str:
    """A Markdown table of every run: mean gain, IAE, chattering of u_r and saturation per joint."""
    head = ["run", "status", "mean K_f [N·m]", "IAE [rad·s]", "Σ IAE", "chattering of u_r [N·m/s]", "Σ"]
    lines = markdown_table([*head, "saturated [%]"])
    rows: list[FrontierPoint] = [*frontier.fixed]
    for point, at_mean in frontier.adaptive.values():
        rows += [point, at_mean]
    for p in rows:
        cells = [p.label, p.status, numbers_text(p.gain, ".4g"), numbers_text(p.iae, ".4g")]
        cells += [number_text(float(p.iae.sum())), numbers_text(p.chattering, ".4g")]
        cells += [
            number_text(float(p.chattering.sum())),
            number_text(100.0 * float(np.max(p.saturation)), ".2g"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def format_verdicts(frontier: Frontier) -> str:
    """A Markdown table per supervisor: how far below the frontier, and against its mean gain."""
    head = ["supervisor", "below the frontier, per joint [%]", "Σ [%]", "outside (joints; Σ)"]
    lines = markdown_table([*head, "IAE / FSMC at its mean K_f", "chattering / same"])
    for name in frontier.adaptive:
        v = verdict(frontier, name)
        below = 100.0 * (np.exp(v.margin) - 1.0)
        joints = ", ".join("yes" if x else "no" for x in v.outside[:-1])
        cells = [
            frontier.adaptive[name][0].label,
            numbers_text(below[:-1], ".2g"),
            number_text(float(below[-1]), ".2g"),
        ]
        cells += [
            f"{joints}; {'yes' if v.outside[-1] else 'no'}",
            numbers_text(v.iae_ratio),
            numbers_text(v.chattering_ratio),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def findings(frontier: Frontier) -> list[str]:
    """What the tables say, one sentence per supervisor, computed from them."""
    lines = []
    for name, (point, _) in frontier.adaptive.items():
        v = verdict(frontier, name)
        below = f"{100.0 * (np.exp(v.margin[-1]) - 1.0):.2g} %"
        where = (
            f"strictly outside the fixed-gain frontier in the sums over joints ({below} less IAE than the "
            "frontier at its chattering)"
            if v.outside[-1]
            else f"not outside the fixed-gain frontier in the sums over joints (margin {below})"
        )
        joints = f"outside on {int(np.sum(v.outside[:-1]))} of {v.outside.size - 1} joints"
        mean = "at least" if v.beats_its_mean_gain else "not"
        lines.append(
            f"- {point.label}: {where}; {joints}. It is {mean} 5 % better in IAE on every joint than FSMC "
            f"at its own mean gain at no more chattering (IAE ratios {numbers_text(v.iae_ratio)}, "
            f"chattering ratios {numbers_text(v.chattering_ratio)})."
        )
    return lines


def plot_frontier(frontier: Frontier) -> Figure:
    """IAE against chattering of u_r (log-log), one panel per joint and one for the sums."""
    from afsmc.analysis.plotting import pyplot

    plt = pyplot()
    fixed_iae, fixed_chattering = frontier.fixed_arrays()
    columns = fixed_iae.shape[1]
    fig, axes = plt.subplots(1, columns, figsize=(3.2 * columns, 3.4), squeeze=False)
    for j, ax in enumerate(axes[0]):
        sweep = len(frontier.fixed)
        label = "FSMC, fixed K_f" if j == 0 else None
        ax.loglog(fixed_chattering[:sweep, j], fixed_iae[:sweep, j], "o-", color="0.4", ms=3, label=label)
        for k, (point, at_mean) in enumerate(frontier.adaptive.values()):
            for p, fill in ((point, None), (at_mean, "none")):
                iae = p.iae.sum() if j == columns - 1 else p.iae[j]
                chattering = p.chattering.sum() if j == columns - 1 else p.chattering[j]
                style = {"color": f"C{k}", "mfc": fill, "ms": 7, "label": p.label if j == 0 else None}
                ax.loglog(chattering, iae, "s^v"[k % 3], **style)
        ax.set_title("Σ over joints" if j == columns - 1 else f"joint {j + 1}", fontsize=9)
        ax.set_xlabel("chattering of u_r [N·m/s]", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        _label_log_axes(ax)
    axes[0][0].set_ylabel("IAE [rad·s]", fontsize=8)
    fig.legend(loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.suptitle(frontier.setting.label, fontsize=10)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    return fig


def _label_log_axes(ax: Axes) -> None:
    """Readable ticks on log axes: a sweep spanning less than a decade gets three plain linear ticks
    (matplotlib's own fallback there crowds a narrow panel), a wider one keeps the decades."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator, NullFormatter

    for axis, limits in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        low, high = sorted(limits)
        if high < 10.0 * low:
            axis.set_major_locator(MaxNLocator(nbins=3))
            axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
            axis.set_minor_formatter(NullFormatter())


def frontier_section(frontiers: Sequence[Frontier], out: Path) -> list[str]:
    """The report's section: per setting the runs, the verdicts, what they say and the figure."""
    lines = [
        "## Where adaptation pays: AFSMC against the fixed-gain frontier",
        "",
        "In each setting FSMC runs at fixed gains evenly over the supervisor's range (the same design, "
        "hence the same S, Ṡ), and each AFSMC beside FSMC at its own mean gain. The frontier is the "
        "lower-left edge of the fixed gains' IAE against the chattering of the reaching torque u_r "
        "(interpolated in log-log) of every fixed gain that ran, the mean gains included; an AFSMC is "
        "strictly outside it when, with 1 % more IAE and 1 % more chattering, it would still be below the "
        "frontier and no fixed gain would be as good in both. The frontier supervisor sets K_f from the "
        "error and u_r's own chattering; Table 2 is the paper's, from e and ė (docs/decisions.md).",
        "",
    ]
    for frontier in frontiers:
        name = frontier.setting.label
        figure = write_figure(out / f"frontier_{_slug(name)}.png", plot_frontier(frontier), close=True)
        lines += [f"### {name}", "", format_points(frontier), "", format_verdicts(frontier), ""]
        lines += [*findings(frontier), "", f"![frontier, {name}]({figure.name})", ""]
    return lines


def _slug(label: str) -> str:
    """A file name part for a setting's label."""
    return "_".join("".join(c if c.isalnum() else " " for c in label).split())
