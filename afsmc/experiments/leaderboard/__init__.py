"""A robustness leaderboard of the controllers on manipulators, on Dask.

Each controller is designed once per robot for the nominal scenario and keeps that design
while one perturbation at a time (link masses, payload, friction, disturbance, measurement
noise with and without a velocity filter, torque noise, actuator lag, control delay,
control period) is swept over a stated range; a run passes when it ends ``ok`` with its
settled error within a tolerance, and each controller's score on a perturbation is the share
of the range that passes (``docs/leaderboard.md``).

Modules, in the order data flows through them:

- ``protocol``: the perturbations, their ranges, the start and the pass rule.
- ``config``: the TOML file (or the defaults), validated.
- ``runs``: one run on a worker, from plain data to one row.
- ``board``: plan and run on Dask through the campaigns' execution and storage (resumable),
  write the page and the figures, replay one run.
- ``scores``, ``report`` and ``plots``: scores, Markdown and figures.
"""

from afsmc.experiments.leaderboard.board import (
    BoardPlan,
    plan_leaderboard,
    replay_run,
    run_leaderboard,
    write_board,
)
from afsmc.experiments.leaderboard.config import LeaderboardConfig, load_config, parse_config
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS, TOLERANCE, Perturbation
from afsmc.experiments.leaderboard.scores import CellScore, Standing, score_cells, standings

__all__ = [
    "PERTURBATIONS",
    "TOLERANCE",
    "BoardPlan",
    "CellScore",
    "LeaderboardConfig",
    "Perturbation",
    "Standing",
    "load_config",
    "parse_config",
    "plan_leaderboard",
    "replay_run",
    "run_leaderboard",
    "score_cells",
    "standings",
    "write_board",
]
