"""Creating and saving the figures: figures that Jupyter shows once, files written whole.

matplotlib is imported when a figure is made (``pip install 'afsmc[plot]'``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afsmc.core.files import write_figure
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.paper.grid import FuzzySystem
from afsmc.fuzzy.sugeno import SugenoSystem

if TYPE_CHECKING:
    from matplotlib.figure import Figure

AnySystem = FuzzySystem | MamdaniSystem | SugenoSystem


def new_figure(**kwargs: Any) -> Figure:
    """A new figure that shows once in Jupyter and with ``plt.show()`` in a script; ImportError with a hint.

    Under Jupyter's inline backend (notebooks, nbconvert, the docs site) the figure is not
    registered with pyplot: it shows once, as the value of the cell that makes it, and a
    later pyplot figure does not show it again. Elsewhere it is a pyplot figure, which
    ``plt.show()`` shows and ``plt.close(fig)`` frees.
    """
    try:
        import matplotlib
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("fuzzy plots need matplotlib: pip install 'afsmc[plot]'") from exc
    plt.draw_if_interactive()  # type: ignore[no-untyped-call]  # loads the backend: Jupyter's display hook
    if "inline" in matplotlib.get_backend():
        from matplotlib.figure import Figure

        return Figure(**kwargs)
    return plt.figure(**kwargs)


def general(system: AnySystem) -> MamdaniSystem | SugenoSystem:
    """The system on the general engine (the compiled grid as its center-average Mamdani system)."""
    return system.to_mamdani() if isinstance(system, FuzzySystem) else system


def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: int = 110, close: bool = True) -> Path:
    """Save a figure as a complete file or not at all (afsmc's one writer, :mod:`afsmc.core.files`).

    Args:
        fig: The figure.
        path: The file; its suffix gives the format (PNG by default). Missing folders are
            created.
        dpi: Resolution [dots per inch].
        close: Close the figure afterwards (pyplot keeps every open figure).
    """
    return write_figure(Path(path), fig, dpi, close=close)
