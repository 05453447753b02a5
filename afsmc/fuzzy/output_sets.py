"""One Mamdani output compiled for evaluation: the sets its rules shape, exactly or sampled.

A rule names a term of the output, or (MATLAB's negative index) the complement of one.
Each such *shaped set* is either a few trapezoid pieces (a term is one trapezoid, its
complement ``1 - mu`` the two shoulders outside it, whose supports do not overlap, so that
their max and their sum agree) or a row of samples. Which rules' strengths become the
level of which copy depends on the operators:

* ``max`` aggregation, or ``sum`` with ``prod`` implication: one copy per set, at the max
  (or sum) of its rules' strengths, since ``max_r min(mu, w_r) = min(mu, max_r w_r)``;
* ``sum`` with ``min`` implication, and ``probor``: one copy per rule.

Trapezoid pieces give the exact piecewise-linear aggregate of :mod:`afsmc.fuzzy.aggregate`
unless the aggregation is ``probor``, whose result is curved: then, as for Gaussian, bell
or sigmoid sets, the sets are sampled on ``resolution`` points of the universe.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from afsmc.fuzzy.aggregate import finite_traps, has_inner_jump
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.variable import Variable

Array = NDArray[np.float64]
Trap = tuple[float, float, float, float]


def complement_pieces(trap: Trap) -> list[Trap]:
    """``1 - mu`` of a trapezoid as the left and right shoulders outside it (none if it is 1 everywhere)."""
    a, b, c, d = trap
    pieces = []
    if a > -math.inf:
        pieces.append((-math.inf, -math.inf, a, b))
    if d < math.inf:
        pieces.append((c, d, math.inf, math.inf))
    return pieces


@dataclass(frozen=True)
class CompiledOutput:
    """What one output needs at evaluation time, compiled once (arrays, and tuples for the scalar path).

    Attributes:
        low: Lower edge of the universe; the arithmetic is relative to it.
        span: Width of the universe.
        default: Output where no rule fires.
        rules: Positions in the rule base of the rules acting on this output.
        centers: Centers of their terms (for center-average).
        count: Number of shaped sets.
        per_rule: Whether each rule shapes its own copy (else one copy per set).
        by_set: Positions in ``rules`` sorted by set, for reducing strengths to levels.
        starts: Where each used set's run starts in ``by_set``.
        used_sets: The sets some rule names.
        columns: Exact path: the level column of each trapezoid piece (None if sampled).
        traps: Exact path: the pieces, shifted by ``-low`` and made finite, shape (pieces, 4).
        jumps: Whether some piece has a vertical edge inside the universe.
        grid: Sampled path: the grid, relative to ``low``.
        sampled: Sampled path: the membership of each level column on the grid.
        set_of_rule: For every rule of the base, its shaped set, -1 if it does not act here.
        center_of_rule: For every rule of the base, its term's center (0 if none).
        pieces: For every shaped set, its shifted finite trapezoid pieces (scalar path).
    """

    low: float
    span: float
    default: float
    rules: NDArray[np.intp]
    centers: Array
    count: int
    per_rule: bool
    by_set: NDArray[np.intp]
    starts: NDArray[np.intp]
    used_sets: NDArray[np.intp]
    columns: NDArray[np.intp] | None
    traps: Array | None
    jumps: bool
    grid: Array | None
    sampled: Array | None
    set_of_rule: tuple[int, ...]
    center_of_rule: tuple[float, ...]
    pieces: tuple[tuple[Trap, ...], ...]

    def levels(self, w: Array, use_max: bool) -> Array:
        """The level of every copy for strengths ``w`` (points, rules acting here)."""
        if self.per_rule:
            return w
        levels = np.zeros((w.shape[0], self.count))
        if self.rules.size:
            reduce = np.maximum.reduceat if use_max else np.add.reduceat
            levels[:, self.used_sets] = reduce(w[:, self.by_set], self.starts, axis=1)
        return levels


def compile_output(
    var: Variable,
    terms: NDArray[np.intp],
    negated: NDArray[np.bool_],
    default: float,
    operators: Operators,
    resolution: int,
) -> CompiledOutput:
    """Compile one output of a Mamdani system.

    Args:
        var: The output variable.
        terms: Term index of each rule of the base on this output, -1 where it does not act.
        negated: Whether each rule negates that term.
        default: Output where no rule fires.
        operators: The system's operators.
        resolution: Samples of the universe for the sampled path.
    """
    n_terms = len(var)
    rules = np.flatnonzero(terms >= 0)
    with_not = bool(negated[rules].any())
    sets = terms[rules] + np.where(negated[rules], n_terms, 0)
    count = 2 * n_terms if with_not else n_terms
    clip, aggregation = operators.implication == "min", operators.aggregation
    per_rule = aggregation == "probor" or (aggregation == "sum" and clip)
    shapes = [mf.trapezoid() for mf in var.functions]
    exact = aggregation != "probor" and all(t is not None for t in shapes)
    span = var.high - var.low
    by_set = np.argsort(sets, kind="stable")
    used_sets, starts = np.unique(sets[by_set], return_index=True)
    raw: list[list[Trap]] = [[t] if t is not None else [] for t in shapes]
    if with_not:
        raw += [complement_pieces(t) if t is not None else [] for t in shapes]
    shifted = [
        finite_traps(np.array(p, dtype=float), var.low, var.high) if p else np.zeros((0, 4)) for p in raw
    ]
    pieces = tuple(tuple((t[0], t[1], t[2], t[3]) for t in s.tolist()) for s in shifted)
    column_sets = sets if per_rule else np.arange(count)
    columns = traps = grid = sampled = None
    jumps = False
    if exact:
        columns = np.array([k for k, s in enumerate(column_sets) for _ in pieces[s]], dtype=np.intp)
        traps = np.array([p for s in column_sets for p in pieces[s]], dtype=float).reshape(-1, 4)
        flat = [p for s in raw for p in s]
        jumps = bool(flat) and has_inner_jump(np.array(flat, dtype=float), var.low, var.high)
    else:
        grid = np.linspace(0.0, span, resolution)
        mu = var.membership(grid + var.low).T
        rows = np.concatenate([mu, 1.0 - mu]) if with_not else mu
        sampled = rows[column_sets].copy()
    all_centers = np.append(var.centers, 0.0)  # index -1: no term
    return CompiledOutput(
        low=var.low,
        span=span,
        default=default,
        rules=rules,
        centers=all_centers[terms[rules]],
        count=count,
        per_rule=per_rule,
        by_set=by_set,
        starts=starts,
        used_sets=used_sets,
        columns=columns,
        traps=traps,
        jumps=jumps,
        grid=grid,
        sampled=sampled,
        set_of_rule=tuple(np.where(terms >= 0, terms + np.where(negated, n_terms, 0), -1).tolist()),
        center_of_rule=tuple(all_centers[terms].tolist()),
        pieces=pieces,
    )
