"""Figures of fuzzy systems: sets, control surfaces and decisions (the paper's Figs. 3-5, 7-10).

Every function returns a :class:`matplotlib.figure.Figure` (see
:func:`~afsmc.fuzzy.plotting.figures.new_figure`): a Jupyter cell shows it once, as the
cell's value; in a script it is a pyplot figure, which ``plt.show()`` shows. Nothing here
calls ``show()``. matplotlib is imported when a function is called
(``pip install 'afsmc[plot]'``).

* :mod:`~afsmc.fuzzy.plotting.sets`: :func:`plot_variable`, :func:`plot_variables`.
* :mod:`~afsmc.fuzzy.plotting.surfaces`: :func:`surface_grid`, :func:`plot_surface`,
  :func:`plot_control_surface`.
* :mod:`~afsmc.fuzzy.plotting.explanation`: :func:`plot_explanation`.
* Files: :func:`save_figure`, :func:`save_system_figures`, :func:`save_paper_surfaces`.
"""

from __future__ import annotations

import os
from pathlib import Path

from numpy.typing import ArrayLike

from afsmc.fuzzy.paper.systems import reaching_law, supervisor
from afsmc.fuzzy.plotting.explanation import plot_explanation
from afsmc.fuzzy.plotting.figures import AnySystem, general, new_figure, save_figure
from afsmc.fuzzy.plotting.sets import plot_variable, plot_variables
from afsmc.fuzzy.plotting.surfaces import plot_control_surface, plot_surface, surface_grid
from afsmc.fuzzy.sugeno import SugenoOutput


def save_system_figures(
    system: AnySystem,
    out: str | os.PathLike[str],
    stem: str,
    points: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Path]:
    """Write the sets of each variable and the control surface of a two-input system as PNGs.

    Files: ``<stem>_sets_<variable>.png`` for each variable with sets that can be drawn,
    ``<stem>_surface.png`` (3-D surface and heat map side by side). Returns the paths written.
    """
    engine = general(system)
    folder = Path(out)
    paths = []
    for var in (*engine.inputs, *engine.outputs):
        if not len(var) or (isinstance(var, SugenoOutput) and var.order):
            continue
        paths.append(save_figure(plot_variable(var), folder / f"{stem}_sets_{var.name}.png"))
    if len(engine.inputs) >= 2:
        paths.append(save_figure(plot_control_surface(engine, points), folder / f"{stem}_surface.png"))
    return paths


def save_paper_surfaces(
    out: str | os.PathLike[str], supervisor_points: tuple[ArrayLike, ArrayLike] | None = None
) -> list[Path]:
    """The control surfaces of the paper's reaching law (Fig. 5) and supervisor (Fig. 10) as PNGs.

    The supervisor is drawn on the inputs it evaluates, e/E and ė/Ė in [-1, 1] (the paper's
    Fig. 10 is that surface with E = Ė = 0.01), so that the operating points of a run whose
    scales were derived sit where its supervisor saw them.

    Args:
        out: Existing folder.
        supervisor_points: ``(e/E, ė/Ė)`` a run passed through [-], normalized by its own
            scales, drawn on Fig. 10.

    Returns:
        ``fuzzy_reaching_surface.png`` and ``fuzzy_supervisor_surface.png`` in ``out``.
    """
    folder = Path(out)
    normalized = supervisor(1.0)
    return [
        save_figure(plot_control_surface(reaching_law()), folder / "fuzzy_reaching_surface.png"),
        save_figure(
            plot_control_surface(normalized, supervisor_points, labels=("e / E", "ė / Ė")),
            folder / "fuzzy_supervisor_surface.png",
        ),
    ]


__all__ = [
    "new_figure",
    "plot_control_surface",
    "plot_explanation",
    "plot_surface",
    "plot_variable",
    "plot_variables",
    "save_figure",
    "save_paper_surfaces",
    "save_system_figures",
    "surface_grid",
]
