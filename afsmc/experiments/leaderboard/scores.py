"""Scores of a leaderboard: per robot, perturbation and controller, the share of the range that passes.

A run passes when it ends ``ok`` and its largest |e| over the second half is within the
tolerance. The indices of a cell (IAE, chattering of u_r, energy, reaching time) are means
over its passing points, so that they describe the controller where it works; the score
says where that is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from afsmc.experiments.campaign.storage import ResultTable

#: The indices averaged over a cell's passing points.
CELL_METRICS = ("iae", "chattering", "energy", "reaching_time")


@dataclass(frozen=True)
class CellScore:
    """One controller on one perturbation of one robot.

    Attributes:
        robot, perturbation, controller: The cell.
        points: Runs recorded.
        passed: Of those, runs that passed.
        means: Index → mean over the passing runs (NaN when none passed or none is finite).
        worst_run: The run to replay: the one with the largest settled |e| (a run that did
            not end ``ok`` counts as the largest).
    """

    robot: str
    perturbation: str
    controller: str
    points: int
    passed: int
    means: dict[str, float]
    worst_run: int

    @property
    def score(self) -> float:
        """Share of the range that passes, in [0, 1] (NaN without runs)."""
        return self.passed / self.points if self.points else float("nan")


def passing(table: ResultTable, tolerance: float) -> np.ndarray:
    """Mask of the rows that pass: status ``ok`` and settled |e| within ``tolerance`` [rad]."""
    settled = table["settled_error"].astype(float)
    return np.asarray((table["status"] == "ok") & (settled <= tolerance))


def score_cells(
    table: ResultTable,
    tolerance: float,
    robots: tuple[str, ...],
    perturbations: tuple[str, ...],
    controllers: tuple[str, ...],
) -> list[CellScore]:
    """Every cell, robot by robot, perturbation by perturbation, in the controllers' order."""
    ok = passing(table, tolerance)
    badness = np.where(table["status"] == "ok", table["settled_error"].astype(float), np.inf)
    badness = np.where(np.isnan(badness), np.inf, badness)
    cells = []
    for robot in robots:
        for perturbation in perturbations:
            for controller in controllers:
                mask = (
                    (table["robot"] == robot)
                    & (table["perturbation"] == perturbation)
                    & (table["controller"] == controller)
                )
                good = mask & ok
                means = {m: _mean(table[m][good].astype(float)) for m in CELL_METRICS}
                runs = table["run"][mask]
                worst = int(runs[int(np.argmax(badness[mask]))]) if runs.size else -1
                cells.append(
                    CellScore(robot, perturbation, controller, int(mask.sum()), int(good.sum()), means, worst)
                )
    return cells


def _mean(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(np.mean(finite)) if finite.size else float("nan")


@dataclass(frozen=True)
class Standing:
    """A controller's place on one robot.

    Attributes:
        robot, controller: Whose.
        score: Mean of its scores over the perturbations.
        rank: 1 for the best mean score; equal scores share a rank.
    """

    robot: str
    controller: str
    score: float
    rank: int


def standings(cells: list[CellScore]) -> list[Standing]:
    """Each robot's controllers by mean score, best first (ties keep the controllers' order)."""
    by_robot: dict[str, dict[str, list[float]]] = {}
    for c in cells:
        by_robot.setdefault(c.robot, {}).setdefault(c.controller, []).append(c.score)
    result = []
    for robot, scores in by_robot.items():
        means = {name: float(np.nanmean(v)) if np.any(np.isfinite(v)) else 0.0 for name, v in scores.items()}
        ordered = sorted(means, key=lambda name: -means[name])
        for name in ordered:
            rank = 1 + sum(means[other] > means[name] + 1e-12 for other in means)
            result.append(Standing(robot, name, means[name], rank))
    return result


def scores_json(cells: list[CellScore], tolerance: float) -> dict[str, Any]:
    """Plain data for JSON: the tolerance, each cell's counts, score and means, and the standings."""
    return {
        "tolerance": tolerance,
        "cells": [
            {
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
        "standings": [s.__dict__ for s in standings(cells)],
    }
