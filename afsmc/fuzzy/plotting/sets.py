"""The sets of a fuzzy system's variables (the paper's Figs. 3, 4, 7, 8 and 9)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.plotting.figures import AnySystem, general, new_figure
from afsmc.fuzzy.sugeno import Linear, SugenoOutput
from afsmc.fuzzy.variable import Variable

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def plot_variable(
    variable: Variable | SugenoOutput, ax: Axes | None = None, resolution: int = 401, title: str | None = None
) -> Figure:
    """The membership function of every term of one variable over its universe.

    A Sugeno output is drawn as its constants (singletons); linear terms cannot be drawn.

    Args:
        variable: The variable.
        ax: Axes to draw into; a new figure when None.
        resolution: Points across the universe.
        title: Title; default: the variable's name.
    """
    fig: Any = new_figure(figsize=(7.0, 2.8), layout="constrained") if ax is None else ax.get_figure()
    axes: Any = fig.add_subplot() if ax is None else ax
    x = np.linspace(variable.low, variable.high, resolution)
    if isinstance(variable, SugenoOutput):
        for term, f in variable:
            if isinstance(f, Linear):
                raise InvalidParameterError(f"{variable.name}.{term}", f, "a constant to be drawn")
            axes.vlines(f, 0.0, 1.0, linewidth=2.0)
            axes.annotate(term, (f, 1.0), ha="center", va="bottom", fontsize=8)
    else:
        for term, mf in variable:
            line = axes.plot(x, mf(x), linewidth=1.6)[0]
            peak = mf.center(variable.low, variable.high)
            axes.annotate(term, (peak, 1.02), ha="center", va="bottom", fontsize=8, color=line.get_color())
    axes.set_xlim(variable.low, variable.high)
    axes.set_ylim(0.0, 1.15)
    axes.set_xlabel(variable.name)
    axes.set_ylabel("membership")
    axes.set_title(title if title is not None else variable.name)
    axes.grid(alpha=0.3)
    return fig  # type: ignore[no-any-return]


def plot_variables(system: AnySystem, resolution: int = 401) -> Figure:
    """The sets of every input and output of a system, one panel per variable."""
    engine = general(system)
    variables: list[Variable | SugenoOutput] = [*engine.inputs, *engine.outputs]
    fig = new_figure(figsize=(7.0, 2.4 * len(variables)), layout="constrained")
    axes = fig.subplots(len(variables), 1, squeeze=False)[:, 0]
    for ax, var in zip(axes, variables, strict=True):
        role = "input" if var in engine.inputs else "output"
        plot_variable(var, ax=ax, resolution=resolution, title=f"{engine.name}: {role} {var.name}")
    return fig
