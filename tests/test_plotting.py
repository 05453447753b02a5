"""Figures of a run: any run gives a figure, a diverged one and one of 300 joints included."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from test_result import synthetic

from afsmc.analysis.plotting import MAX_JOINT_PANELS, plot_error_log, plot_overview, plot_signal, pyplot
from afsmc.core.files import write_figure


def test_a_diverged_run_with_huge_values_still_gives_a_figure(tmp_path: Path) -> None:
    """Values up to 1e308, infinities and NaN are left out of the axes instead of overflowing matplotlib."""
    result = synthetic()
    result.tau[-5:] = 1e308
    result.s[-3:] = np.inf
    result.e[-2:] = np.nan
    result.status, result.message = "diverged", "joint speed beyond 1000 rad/s"
    for fig in (plot_overview(result), plot_signal([result], "tau"), plot_error_log([result])):
        path = write_figure(tmp_path / "f.png", fig)
        pyplot().close(fig)
        assert path.stat().st_size > 0


def test_a_robot_of_300_joints_is_drawn_with_a_few_panels() -> None:
    """A 300-joint run is drawn with the first joints' panels only (what keeps it quick), saying how
    many joints there are."""
    result = synthetic(steps=200, joints=300)
    fig = plot_overview(result)
    fig.canvas.draw()
    title = fig._suptitle.get_text()  # type: ignore[union-attr]
    pyplot().close(fig)
    assert len(fig.axes) == 5 * MAX_JOINT_PANELS
    assert "of 300" in title


def test_a_relay_gets_a_column_of_its_own_and_keeps_its_colour() -> None:
    """With apart=("smc",) SMC is drawn alone on the left, the others on the right, each its own colour."""
    runs = []
    for name, size in (("smc", 1e4), ("fsmc", 1.0), ("afsmc", 2.0)):
        result = synthetic(joints=2)
        result.tau[:] = size * np.sign(np.sin(np.arange(result.t.size)))[:, None]
        result.info["controller"] = name
        runs.append(result)
    fig = plot_signal(runs, "tau", apart=("smc",))
    left, right = fig.axes[0], fig.axes[1]
    labels = [[line.get_label() for line in ax.get_lines()] for ax in (left, right)]
    colours = {line.get_label(): line.get_color() for ax in fig.axes for line in ax.get_lines()}
    pyplot().close(fig)
    assert len(fig.axes) == 4 and labels == [["smc"], ["fsmc", "afsmc"]]
    assert right.get_ylim()[1] < 10.0 < left.get_ylim()[1]  # the relay does not flatten the others
    assert len(set(colours.values())) == 3
