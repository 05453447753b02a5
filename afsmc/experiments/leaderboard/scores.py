"""Scores of a leaderboard: per track, robot, perturbation and controller, the share of runs that pass.

A run passes (:func:`passing`) when it reached its end, its settled error is within the
tolerance times each joint's amplitude and its torque stayed below the ceiling but for the
allowed share of the time, both limits times a factor (1 for the board, the sweep's others
to show what hangs on them). A cell's score is the share of its points and seeds that pass;
its indices (IAE, chattering, energy, reaching time) are means over its passing runs.

A controller's score on a robot is the mean of its cells over the perturbations. Its
uncertainty comes from a paired bootstrap (:func:`rankings`): each resample draws, for every
perturbation, the points and the seeds with replacement, the same draw for every controller;
the interval is the 2.5–97.5 % range of the resampled scores. One controller is ahead of
another when the same range of their paired differences excludes zero; a controller's rank is
one plus the number of controllers ahead of it, so that controllers none is ahead of share it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.leaderboard.protocol import FINISHED, SATURATION_SHARE

#: The indices averaged over a cell's passing runs.
CELL_METRICS = ("iae", "chattering", "torque_variation", "energy", "reaching_time")
#: Resamples of the bootstrap, and its interval's tails [-].
RESAMPLES, TAIL = 2000, 0.025


def passes(status: Any, settled_ratio: Any, over_budget: Any, tolerance: float, factor: float = 1.0) -> Any:
    """Whether runs pass: finished, settled within ``factor`` × the tolerance, over the budget at
    most ``factor`` × the allowed share of the time."""
    finished = np.isin(np.asarray(status, dtype=object), FINISHED)
    settled = np.asarray(settled_ratio, dtype=float) <= factor * tolerance
    budget = np.asarray(over_budget, dtype=float) <= factor * SATURATION_SHARE
    return finished & settled & budget


def passing(table: ResultTable, tolerance: float, factor: float = 1.0) -> np.ndarray:
    """Mask of the rows that pass (:func:`passes`)."""
    return np.asarray(
        passes(table["status"], table["settled_ratio"], table["over_budget"], tolerance, factor)
    )


@dataclass(frozen=True)
class CellScore:
    """One controller on one perturbation of one robot, on one track.

    Attributes:
        track, robot, perturbation, controller: The cell.
        points: Runs recorded (points times seeds).
        passed: Of those, runs that passed.
        means: Index → mean over the passing runs (NaN when none passed or none is finite).
        worst_run: The run to replay: the one with the largest settled error relative to the
            amplitude (a run that did not finish counts as the largest).
    """

    track: str
    robot: str
    perturbation: str
    controller: str
    points: int
    passed: int
    means: dict[str, float]
    worst_run: int

    @property
    def score(self) -> float:
        """Share of the cell's runs that pass, in [0, 1] (NaN without runs)."""
        return self.passed / self.points if self.points else float("nan")


def _mask(table: ResultTable, **values: str) -> np.ndarray:
    mask = np.ones(len(table), dtype=bool)
    for name, value in values.items():
        mask &= table[name] == value
    return mask


class Axes(NamedTuple):
    """What a leaderboard's cells run over, each in the order of the tables."""

    robots: tuple[str, ...]
    perturbations: tuple[str, ...]
    controllers: tuple[str, ...]
    tracks: tuple[str, ...]


def score_cells(table: ResultTable, tolerance: float, axes: Axes, factor: float = 1.0) -> list[CellScore]:
    """Every cell, track by track, robot by robot, perturbation by perturbation, in the controllers' order."""
    robots, perturbations, controllers, tracks = axes
    ok = passing(table, tolerance, factor)
    finished = np.isin(table["status"].astype(object), FINISHED)
    badness = np.where(finished, table["settled_ratio"].astype(float), np.inf)
    badness = np.where(np.isnan(badness), np.inf, badness)
    cells = []
    for track in tracks:
        for robot in robots:
            for perturbation in perturbations:
                for controller in controllers:
                    mask = _mask(
                        table, track=track, robot=robot, perturbation=perturbation, controller=controller
                    )
                    good = mask & ok
                    means = {m: _mean(table[m][good].astype(float)) for m in CELL_METRICS}
                    runs = table["run"][mask]
                    worst = int(runs[int(np.argmax(badness[mask]))]) if runs.size else -1
                    cell = CellScore(
                        track, robot, perturbation, controller, int(mask.sum()), int(good.sum()), means, worst
                    )
                    cells.append(cell)
    return cells


def _mean(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(np.mean(finite)) if finite.size else float("nan")


@dataclass(frozen=True)
class Ranking:
    """The controllers of one robot on one track, with their bootstrap.

    Attributes:
        track, robot: Whose.
        controllers: In the config's order.
        score: Each controller's mean score over the perturbations [-].
        samples: The bootstrap's scores [-], indexed (resample, controller).
    """

    track: str
    robot: str
    controllers: tuple[str, ...]
    score: np.ndarray
    samples: np.ndarray

    def _index(self, controller: str) -> int:
        return self.controllers.index(controller)

    def interval(self, controller: str) -> tuple[float, float]:
        """The 95 % bootstrap interval of a controller's score."""
        values = self.samples[:, self._index(controller)]
        return float(np.quantile(values, TAIL)), float(np.quantile(values, 1.0 - TAIL))

    @cached_property
    def _differences(self) -> np.ndarray:
        """The 95 % interval of every paired difference, [tail, a, b]."""
        d = self.samples[:, :, None] - self.samples[:, None, :]
        return np.asarray(np.quantile(d, [TAIL, 1.0 - TAIL], axis=0))

    @cached_property
    def _ranks(self) -> dict[str, int]:
        ahead = self._differences[0] > 0.0
        return {c: 1 + int(np.sum(ahead[:, k])) for k, c in enumerate(self.controllers)}

    def difference(self, a: str, b: str) -> tuple[float, float, float]:
        """Score of ``a`` minus that of ``b``, with the 95 % interval of the paired bootstrap."""
        i, j = self._index(a), self._index(b)
        low, high = self._differences[:, i, j]
        return float(self.score[i] - self.score[j]), float(low), float(high)

    def ahead(self, a: str, b: str) -> bool:
        """True when ``a`` scores above ``b`` beyond the bootstrap's doubt."""
        return bool(self._differences[0, self._index(a), self._index(b)] > 0.0)

    def rank(self, controller: str) -> int:
        """One plus the number of controllers ahead of it."""
        return self._ranks[controller]

    def tied(self, controller: str) -> bool:
        """True when another controller has the same rank."""
        mine = self.rank(controller)
        return any(self.rank(other) == mine for other in self.controllers if other != controller)

    def place(self, controller: str) -> str:
        """The rank as the page shows it: ``"2"``, or ``"2="`` when shared."""
        return f"{self.rank(controller)}{'=' if self.tied(controller) else ''}"


def _grid(table: ResultTable, ok: np.ndarray, controllers: tuple[str, ...]) -> np.ndarray:
    """Pass (1), fail (0) or missing (NaN) of one perturbation's runs, [controller, point, seed]."""
    points = np.unique(table["point"].astype(int))
    seeds = np.unique(table["seed"].astype(int))
    grid = np.full((len(controllers), points.size, seeds.size), np.nan)
    where = {name: k for k, name in enumerate(controllers)}
    p = np.searchsorted(points, table["point"].astype(int))
    s = np.searchsorted(seeds, table["seed"].astype(int))
    for row in range(len(table)):
        c = where.get(str(table["controller"][row]))
        if c is not None:
            grid[c, p[row], s[row]] = float(ok[row])
    return grid


def rankings(
    table: ResultTable,
    tolerance: float,
    axes: Axes,
    factor: float = 1.0,
    seed: int = 0,
    resamples: int = RESAMPLES,
) -> list[Ranking]:
    """Each track and robot's controllers with their paired bootstrap (see the module docstring)."""
    robots, perturbations, controllers, tracks = axes
    ok = passing(table, tolerance, factor)
    result: list[Ranking] = []
    for track in tracks:
        for robot in robots:
            rng = np.random.default_rng([seed, len(result)])
            scores, samples = [], []
            for perturbation in perturbations:
                mask = _mask(table, track=track, robot=robot, perturbation=perturbation)
                if not mask.any():
                    continue
                grid = _grid(table.select(mask), ok[mask], controllers)
                n_points, n_seeds = grid.shape[1:]
                points = rng.multinomial(n_points, np.full(n_points, 1.0 / n_points), resamples)
                seeds = rng.multinomial(n_seeds, np.full(n_seeds, 1.0 / n_seeds), resamples)
                weights = np.einsum("bi,bs->bis", points, seeds) * ~np.isnan(grid)[:, None]
                passed = np.einsum("cbis,cis->bc", weights, np.nan_to_num(grid))
                counted = np.einsum("cbis->bc", weights)
                samples.append(passed / np.maximum(counted, 1))
                scores.append(np.nanmean(grid, axis=(1, 2)))
            score = np.mean(scores, axis=0) if scores else np.full(len(controllers), np.nan)
            drawn = np.mean(samples, axis=0) if samples else np.full((resamples, len(controllers)), np.nan)
            result.append(Ranking(track, robot, controllers, score, drawn))
    return result


def scores_json(cells: list[CellScore], ranked: list[Ranking], tolerance: float) -> dict[str, Any]:
    """Plain data for JSON: the tolerance, each cell's counts, score and means, and the standings."""
    return {
        "tolerance": tolerance,
        "saturation_share": SATURATION_SHARE,
        "cells": [
            {
                "track": c.track,
                "robot": c.robot,
                "perturbation": c.perturbation,
                "controller": c.controller,
                "points": c.points,
                "passed": c.passed,
                "score": c.score,
                **c.means,
                "worst_run": c.worst_run,
            }
            for c in cells
        ],
        "standings": [
            {
                "track": r.track,
                "robot": r.robot,
                "controller": name,
                "score": float(r.score[k]),
                "interval": list(r.interval(name)),
                "rank": r.rank(name),
                "tied": r.tied(name),
            }
            for r in ranked
            for k, name in enumerate(r.controllers)
        ],
    }
