"""What a leaderboard's page says, computed once: scores, rankings at each tolerance factor, gains.

:func:`summarize` turns the recorded runs and trials into a :class:`BoardSummary`, which the
page (:mod:`~afsmc.experiments.leaderboard.report`), the figures and ``scores.json`` read.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.equal_terms import ComparedGains
from afsmc.experiments.campaign.storage import ResultTable
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.protocol import TOLERANCE_FACTORS
from afsmc.experiments.leaderboard.runs import BoardSetup, Knobs, run_gains
from afsmc.experiments.leaderboard.scores import Axes, CellScore, Ranking, rankings, score_cells, scores_json

if TYPE_CHECKING:
    from afsmc.experiments.leaderboard.board import BoardOutcome


def spread(values: Vector, digits: str = ".3g") -> str:
    """A per-joint value as text: one number when all joints share it, else ``min–max``."""
    low, high = float(np.min(values)), float(np.max(values))
    if np.isclose(low, high, rtol=1e-9, atol=0.0):
        return format(low, digits)
    return f"{low:{digits}}–{high:{digits}}"


@dataclass(frozen=True)
class GainsRow:
    """The gains one controller got on one robot and track, as the page shows them.

    Attributes:
        track, robot, controller: Whose.
        gain: The reaching gain(s) [N·m] (CTC: its rate ω [rad/s]; STA: α and β).
        layer: Its layer Φ or S (units of s), ``"–"`` where it has none.
        loop_gain: Its per-period loop gain at the layer's edge (NaN for the relay) [-].
        knobs: The tuned knobs (empty on the designed track).
    """

    track: str
    robot: str
    controller: str
    gain: str
    layer: str
    loop_gain: float
    knobs: dict[str, float]


def gains_row(track: str, robot: str, controller: str, gains: ComparedGains, knobs: Knobs) -> GainsRow:
    """The row of :class:`GainsRow` for a controller's gains under the rule."""
    plan = gains.plan
    layer = spread(plan.surface_scale)
    text = {
        "ctc": (f"ω {spread(plan.ctc.rate)} rad/s", "–"),
        "smc": (spread(plan.k_r), "– (relay)"),
        "smc-bl": (spread(plan.k_r), layer),
        "fsmc": (spread(plan.k_f), layer),
        "afsmc": (f"{spread(plan.kf_low)} to {spread(plan.kf_high)}", layer),
        "smc-sta": (f"α {spread(gains.root_gain)}, β {spread(gains.integral_gain)}", f"({layer})"),
        "smc-dob": (
            f"{spread(gains.observer_gain)}, ℓ {spread(gains.observer.bandwidth)}/s",
            spread(gains.observer_layer),
        ),
    }
    gain, shown = text.get(controller, ("?", "?"))
    return GainsRow(
        track, robot, controller, gain, shown, gains.loop_gains().get(controller, float("nan")), dict(knobs)
    )


@dataclass(frozen=True)
class BoardSummary:
    """A leaderboard's scores, rankings and gains.

    Attributes:
        cells: Every cell at the tolerance itself (factor 1).
        ranked: Tolerance factor → each track and robot's ranking.
        gains: Each controller's gains on each robot and track.
        tuned: The tuned knobs (robot → controller → knobs).
        trials: Robot → controller → (objective of the rule's own trial, best objective, trials).
        nominal: Robot → controller → the tuner's runs at the nominal point, the rule's own trial
            and the best: each (settled error over the amplitude, share of the time over the
            ceiling, status).
        tolerance: The tolerance [share of the amplitude].
        tracks: The tracks run.
    """

    cells: list[CellScore]
    ranked: dict[float, list[Ranking]]
    gains: list[GainsRow]
    tuned: dict[str, dict[str, Knobs]]
    trials: dict[str, dict[str, tuple[float, float, int]]]
    nominal: dict[str, dict[str, tuple[Nominal, Nominal]]]
    tolerance: float
    tracks: tuple[str, ...]

    def ranking(self, track: str, robot: str, factor: float = 1.0) -> Ranking:
        """One track and robot's ranking at a tolerance factor."""
        return next(r for r in self.ranked[factor] if r.track == track and r.robot == robot)

    def flips(self, track: str) -> list[tuple[str, str, float, int, int]]:
        """(robot, controller, factor, rank at 1, rank at the factor) for each rank the factor changes."""
        found = []
        for factor in self.ranked:
            if factor == 1.0:
                continue
            for r in self.ranked[factor]:
                if r.track != track:
                    continue
                base = self.ranking(track, r.robot)
                found += [
                    (r.robot, c, factor, base.rank(c), r.rank(c))
                    for c in r.controllers
                    if r.rank(c) != base.rank(c)
                ]
        return found

    def to_json(self) -> dict[str, Any]:
        """Plain data: the scores at factor 1, the standings at every factor, the gains and the knobs."""
        data = scores_json(self.cells, self.ranked[1.0], self.tolerance)
        data["sweep"] = {
            str(f): scores_json([], r, f * self.tolerance)["standings"] for f, r in self.ranked.items()
        }
        data["gains"] = [g.__dict__ for g in self.gains]
        data["tuned"] = {robot: {c: dict(k) for c, k in per.items()} for robot, per in self.tuned.items()}
        data["trials"] = {
            robot: {c: {"rule": v[0], "best": v[1], "trials": v[2]} for c, v in per.items()}
            for robot, per in self.trials.items()
        }
        return data


#: A run at the nominal point: (settled error over the amplitude, share of the time over the ceiling, status).
Nominal = tuple[float, float, str]


def _trials(
    table: ResultTable,
) -> tuple[dict[str, dict[str, tuple[float, float, int]]], dict[str, dict[str, tuple[Nominal, Nominal]]]]:
    """Per robot and controller: the rule's and the best objective and the trial count; the two runs."""
    found: dict[str, dict[str, tuple[float, float, int]]] = {}
    nominal: dict[str, dict[str, tuple[Nominal, Nominal]]] = {}
    for robot in sorted(set(table["robot"].tolist())):
        for controller in sorted(set(table["controller"][table["robot"] == robot].tolist())):
            mine = table.select((table["robot"] == robot) & (table["controller"] == controller))
            first, best = int(np.argmin(mine["trial"])), int(np.lexsort((mine["trial"], mine["score"]))[0])
            found.setdefault(robot, {})[controller] = (
                float(mine["score"][first]),
                float(mine["score"][best]),
                len(mine),
            )
            runs = tuple(
                (float(mine["settled_ratio"][k]), float(mine["over_budget"][k]), str(mine["status"][k]))
                for k in (first, best)
            )
            nominal.setdefault(robot, {})[controller] = (runs[0], runs[1])
    return found, nominal


def summarize(outcome: BoardOutcome, config: LeaderboardConfig) -> BoardSummary:
    """Score the outcome's runs (at every factor of the sweep) and describe each controller's gains."""
    table, tracks = outcome.table, config.tracks
    axes = Axes(config.robots, config.perturbations, config.controllers, tracks)
    cells = score_cells(table, config.tolerance, axes)
    ranked = {
        f: rankings(table, config.tolerance, axes, factor=f, seed=config.seed) for f in TOLERANCE_FACTORS
    }
    sim = config.simulation
    setup = BoardSetup(config.scenario_table, sim.dt, sim.control_dt or sim.dt, sim.integrator, config.seed)
    gains = []
    for track in tracks:
        for robot in config.robots:
            for controller in config.controllers:
                knobs = outcome.tuned[robot][controller] if track == "tuned" else ()
                gains.append(gains_row(track, robot, controller, run_gains(setup, robot, knobs), knobs))
    trials, nominal = _trials(outcome.trials) if len(outcome.trials) else ({}, {})
    return BoardSummary(cells, ranked, gains, outcome.tuned, trials, nominal, config.tolerance, tracks)
