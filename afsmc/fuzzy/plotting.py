"""Figures of fuzzy systems: membership functions and control surfaces (the paper's Figs. 3-5, 7-10).

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot and never
shows it, so it renders inline in Jupyter and leaves no global state behind. matplotlib is
imported when a function is called (``pip install 'afsmc[plot]'``).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.presets import reaching_law, supervisor
from afsmc.fuzzy.sugeno import Linear, SugenoOutput, SugenoSystem
from afsmc.fuzzy.system import FuzzySystem
from afsmc.fuzzy.variable import Variable

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

AnySystem = FuzzySystem | MamdaniSystem | SugenoSystem


def _figure(**kwargs: Any) -> Figure:
    """A new figure, not registered with pyplot; ImportError with an install hint."""
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("fuzzy plots need matplotlib: pip install 'afsmc[plot]'") from exc
    return Figure(**kwargs)


def _general(system: AnySystem) -> MamdaniSystem | SugenoSystem:
    return system.to_mamdani() if isinstance(system, FuzzySystem) else system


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
    fig: Any = _figure(figsize=(7.0, 2.8), layout="constrained") if ax is None else ax.get_figure()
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
    general = _general(system)
    variables: list[Variable | SugenoOutput] = [*general.inputs, *general.outputs]
    fig = _figure(figsize=(7.0, 2.4 * len(variables)), layout="constrained")
    axes = fig.subplots(len(variables), 1, squeeze=False)[:, 0]
    for ax, var in zip(axes, variables, strict=True):
        role = "input" if var in general.inputs else "output"
        plot_variable(var, ax=ax, resolution=resolution, title=f"{general.name}: {role} {var.name}")
    return fig


def surface_grid(
    system: AnySystem,
    resolution: int = 61,
    inputs: tuple[int, int] = (0, 1),
    output: int = 0,
    fixed: Sequence[float] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(X, Y, Z)``: the output over a grid of two inputs, the others held at ``fixed``.

    Args:
        system: The system.
        resolution: Grid points along each input.
        inputs: Which two inputs span the grid.
        output: Which output to evaluate.
        fixed: Values of all inputs (those in ``inputs`` are ignored); default: mid-universe.
    """
    general = _general(system)
    n = len(general.inputs)
    i, j = inputs
    if not (0 <= i < n and 0 <= j < n and i != j):
        raise InvalidParameterError("inputs", inputs, f"two different input indices below {n}")
    if not 0 <= output < len(general.outputs):
        raise InvalidParameterError("output", output, f"an output index below {len(general.outputs)}")
    base = [0.5 * (v.low + v.high) for v in general.inputs] if fixed is None else [float(v) for v in fixed]
    if len(base) != n:
        raise InvalidParameterError("fixed", fixed, f"{n} values")
    xs = np.linspace(general.inputs[i].low, general.inputs[i].high, resolution)
    ys = np.linspace(general.inputs[j].low, general.inputs[j].high, resolution)
    X, Y = np.meshgrid(xs, ys)
    points = np.broadcast_to(np.array(base), (*X.shape, n)).copy()
    points[..., i], points[..., j] = X, Y
    return X, Y, general.evaluate(points)[..., output]


def plot_surface(
    system: AnySystem,
    kind: Literal["3d", "heatmap"] = "3d",
    points: tuple[ArrayLike, ArrayLike] | None = None,
    resolution: int = 61,
    inputs: tuple[int, int] = (0, 1),
    output: int = 0,
    fixed: Sequence[float] | None = None,
    ax: Axes | None = None,
) -> Figure:
    """The control surface as a 3-D surface or a heat map, optionally with operating points.

    Args:
        system: The system.
        kind: ``"3d"`` or ``"heatmap"``.
        points: ``(x, y)`` values of the two inputs that a simulation passed through; they
            are drawn clamped to the universe (where the system evaluates them).
        resolution: Grid points along each input.
        inputs: Which two inputs span the grid.
        output: Which output to draw.
        fixed: Values of the other inputs (see :func:`surface_grid`).
        ax: Axes to draw into (3-D axes for ``"3d"``); a new figure when None.
    """
    general = _general(system)
    X, Y, Z = surface_grid(general, resolution, inputs, output, fixed)
    vx, vy = general.inputs[inputs[0]], general.inputs[inputs[1]]
    out_name = general.outputs[output].name
    if kind not in ("3d", "heatmap"):
        raise InvalidParameterError("kind", kind, "'3d' or 'heatmap'")
    fig: Any = _figure(figsize=(6.4, 5.0), layout="constrained") if ax is None else ax.get_figure()
    axes: Any = ax
    if axes is None:
        axes = fig.add_subplot(projection="3d") if kind == "3d" else fig.add_subplot()
    px = py = pz = None
    if points is not None:
        px = np.clip(np.ravel(np.asarray(points[0], dtype=float)), vx.low, vx.high)
        py = np.clip(np.ravel(np.asarray(points[1], dtype=float)), vy.low, vy.high)
        full = np.broadcast_to(
            np.array([0.5 * (v.low + v.high) for v in general.inputs]), (px.size, len(general.inputs))
        )
        full = full.copy()
        if fixed is not None:
            full[:] = np.asarray(fixed, dtype=float)
        full[:, inputs[0]], full[:, inputs[1]] = px, py
        pz = general.evaluate(full)[:, output]
    if kind == "3d":
        axes.plot_surface(X, Y, Z, cmap="viridis", linewidth=0.0, antialiased=True, alpha=0.9)
        if px is not None:
            axes.scatter(px, py, pz, color="crimson", s=4, depthshade=False, label="operating points")
        axes.set_zlabel(out_name)
    else:
        mesh = axes.pcolormesh(X, Y, Z, shading="auto", cmap="viridis")
        axes.contour(X, Y, Z, levels=9, colors="white", linewidths=0.5, alpha=0.6)
        fig.colorbar(mesh, ax=axes, label=out_name)
        if px is not None:
            axes.scatter(px, py, color="crimson", s=4, label="operating points")
    if px is not None:
        axes.legend(loc="upper left", fontsize=8, markerscale=3)
    from matplotlib.ticker import MaxNLocator

    for axis in (axes.xaxis, axes.yaxis):
        axis.set_major_locator(MaxNLocator(5))
    axes.set_xlabel(vx.name)
    axes.set_ylabel(vy.name)
    axes.set_title(f"{general.name}: {out_name}({vx.name}, {vy.name})")
    return fig  # type: ignore[no-any-return]


def plot_control_surface(
    system: AnySystem, points: tuple[ArrayLike, ArrayLike] | None = None, resolution: int = 61
) -> Figure:
    """The control surface as a 3-D surface beside its heat map (the paper's Figs. 5 and 10)."""
    fig = _figure(figsize=(12.0, 5.0), layout="constrained")
    plot_surface(system, "3d", points, resolution, ax=fig.add_subplot(1, 2, 1, projection="3d"))
    plot_surface(system, "heatmap", points, resolution, ax=fig.add_subplot(1, 2, 2))
    return fig


def save_figure(fig: Figure, path: str | os.PathLike[str], dpi: int = 110) -> Path:
    """Save a figure as a complete file or not at all (temporary file, then rename)."""
    target = Path(path)
    handle, temp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
    os.close(handle)
    try:
        fig.savefig(temp, dpi=dpi, format=target.suffix.lstrip(".") or "png")
        os.replace(temp, target)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise
    return target


def save_system_figures(
    system: AnySystem,
    out: str | os.PathLike[str],
    stem: str,
    points: tuple[ArrayLike, ArrayLike] | None = None,
) -> list[Path]:
    """Write the sets of each variable and the control surface of a two-input system as PNGs.

    Files: ``<stem>_sets_<variable>.png`` for each variable, ``<stem>_surface.png`` (3-D
    surface and heat map side by side). Returns the paths written.
    """
    general = _general(system)
    folder = Path(out)
    paths = []
    for var in (*general.inputs, *general.outputs):
        if isinstance(var, SugenoOutput) and var.order:
            continue
        paths.append(save_figure(plot_variable(var), folder / f"{stem}_sets_{var.name}.png"))
    if len(general.inputs) >= 2:
        paths.append(save_figure(plot_control_surface(general, points), folder / f"{stem}_surface.png"))
    return paths


def save_paper_surfaces(
    out: str | os.PathLike[str], supervisor_points: tuple[ArrayLike, ArrayLike] | None = None
) -> list[Path]:
    """The control surfaces of the paper's reaching law (Fig. 5) and supervisor (Fig. 10) as PNGs.

    Args:
        out: Existing folder.
        supervisor_points: ``(e [rad], ė [rad/s])`` a run passed through, drawn on Fig. 10.

    Returns:
        ``fuzzy_reaching_surface.png`` and ``fuzzy_supervisor_surface.png`` in ``out``.
    """
    folder = Path(out)
    return [
        save_figure(plot_control_surface(reaching_law()), folder / "fuzzy_reaching_surface.png"),
        save_figure(
            plot_control_surface(supervisor(), supervisor_points), folder / "fuzzy_supervisor_surface.png"
        ),
    ]
