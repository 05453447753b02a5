"""A robustness leaderboard of the controllers on manipulators, on equal terms, on Dask.

Each controller gets its gains from one rule on each robot's nominal design (the same torque
budget, loop-gain limit and surface: :mod:`afsmc.design.equal_terms`), and keeps them while
one perturbation at a time (link masses, payload, friction, disturbance, measurement noise
with and without a velocity filter, torque noise, actuator lag, control delay, control
period) is swept over a stated range, with several seeds per point; a second track does the
same with each controller tuned on the nominal point by the same Optuna budget. A run passes
when it reaches its end with its settled error within a share of each joint's amplitude and its
torque inside the budget; each controller's score on a perturbation is the share of runs that
pass, with a bootstrap interval (``docs/leaderboard.md``).

Modules, in the order data flows through them:

- ``protocol``: the perturbations, their ranges, the seeds' draws, the start and the pass rule.
- ``config``: the TOML file (or the defaults), validated.
- ``contenders``: each controller's gains by the rule or at its tuned knobs.
- ``runs``: runs on a worker, in lockstep, from plain data to rows.
- ``tuning``: the tuned track's studies on Dask.
- ``board``: plan, tune and run on Dask through the campaigns' execution and storage
  (resumable), write the page and the figures, replay one run.
- ``scores``, ``summary``, ``report`` and ``plots``: scores and rankings, Markdown and figures.
"""

from afsmc.experiments.leaderboard.board import (
    BoardOutcome,
    BoardPlan,
    plan_leaderboard,
    replay_run,
    run_leaderboard,
    write_board,
)
from afsmc.experiments.leaderboard.config import LeaderboardConfig, load_config, parse_config
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS, TOLERANCE, Perturbation
from afsmc.experiments.leaderboard.scores import CellScore, Ranking, rankings, score_cells
from afsmc.experiments.leaderboard.summary import BoardSummary, summarize

__all__ = [
    "PERTURBATIONS",
    "TOLERANCE",
    "BoardOutcome",
    "BoardPlan",
    "BoardSummary",
    "CellScore",
    "LeaderboardConfig",
    "Perturbation",
    "Ranking",
    "load_config",
    "parse_config",
    "plan_leaderboard",
    "rankings",
    "replay_run",
    "run_leaderboard",
    "score_cells",
    "summarize",
    "write_board",
]
