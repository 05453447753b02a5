"""A decision drawn: the aggregated output set with the defuzzified value marked (``fis plot --input``)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.explain import Explanation
from afsmc.fuzzy.plotting.figures import new_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def plot_explanation(explanation: Explanation, output: int = 0, ax: Axes | None = None) -> Figure:
    """The output set that a decision aggregated, and the crisp value it defuzzified to.

    For a Mamdani output: the aggregated set over the universe (filled), each shaped set's
    height as a dotted level, and a vertical line at the value, labelled with the method.
    For a Sugeno output: each fired rule as a stem at its value ``z_l`` with its strength
    ``w_l`` as height, and the line at the weighted average (or sum).

    Args:
        explanation: ``system.explain(x)``.
        output: Which output to draw.
        ax: Axes to draw into; a new figure when None.
    """
    if not 0 <= output < len(explanation.outputs):
        raise InvalidParameterError("output", output, f"an output index below {len(explanation.outputs)}")
    decision = explanation.outputs[output]
    fig: Any = new_figure(figsize=(7.0, 3.2), layout="constrained") if ax is None else ax.get_figure()
    axes: Any = fig.add_subplot() if ax is None else ax
    low, high = decision.universe
    if decision.z is not None and decision.mu is not None:
        axes.fill_between(decision.z, decision.mu, alpha=0.35, color="tab:blue", label="aggregated set")
        axes.plot(decision.z, decision.mu, color="tab:blue", linewidth=1.4)
        for s in decision.sets:
            label = f"{'NOT ' if s.negated else ''}{s.term} {s.height:.3g}"
            axes.axhline(s.height, color="grey", linestyle=":", linewidth=0.8)
            axes.annotate(label, (high, s.height), ha="right", va="bottom", fontsize=7, color="grey")
    else:
        for fired in explanation.fired:
            z = fired.values[output] if output < len(fired.values) else None
            if z is not None:
                axes.vlines(z, 0.0, fired.strength, color="tab:blue", linewidth=2.0)
                axes.annotate(f"{fired.index + 1}", (z, fired.strength), ha="center", va="bottom", fontsize=7)
    axes.axvline(
        decision.value, color="crimson", linewidth=1.6, label=f"{decision.method} = {decision.value:.4g}"
    )
    pad = 0.02 * (high - low) if high > low else 1.0
    axes.set_xlim(min(low, decision.value) - pad, max(high, decision.value) + pad)
    axes.set_ylim(0.0, max(1.05, float(np.max(decision.mu)) * 1.05 if decision.mu is not None else 1.05))
    axes.set_xlabel(decision.name)
    axes.set_ylabel("membership" if decision.z is not None else "rule strength")
    at = ", ".join(f"{name} = {value:.4g}" for name, value in explanation.inputs)
    axes.set_title(f"{explanation.system} at {at}", fontsize=9)
    axes.legend(loc="upper left", fontsize=8)
    axes.grid(alpha=0.3)
    return fig  # type: ignore[no-any-return]
