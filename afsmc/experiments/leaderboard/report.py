"""The leaderboard as Markdown: the protocol, the standings, the scores and the indices of each cell."""

from __future__ import annotations

from pathlib import Path

from afsmc.core.markdown import markdown_table
from afsmc.experiments.comparison import number_text
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS, SETTLE_FRACTION
from afsmc.experiments.leaderboard.scores import CellScore, standings

#: Columns of the indices table, with their headers.
INDEX_HEADERS = {
    "iae": "IAE [rad·s]",
    "chattering": "chattering of u_r [N·m/s]",
    "energy": "∫τ² dt [N²·m²·s]",
    "reaching_time": "reaching time [s]",
}


def replay_command(folder: str, run: int) -> str:
    """The command that simulates run ``run`` of the results in ``folder`` again."""
    return f"afsmc leaderboard --out {folder} --replay {run}"


def protocol_lines(config: LeaderboardConfig) -> list[str]:
    """What was run: the nominal conditions, the ranges and the pass rule."""
    sim = config.simulation
    table = ", ".join(f"{k} = {v}" for k, v in config.scenario_table.items())
    lines = [
        f"Controllers {', '.join(config.controllers)} on {', '.join(config.robots)}; each designed once per "
        f"robot for the nominal scenario ({table}) at the control period {sim.control_dt:g} s with the "
        f"ideal loop, and kept at every point. Physics step {sim.dt:g} s ({sim.integrator}), seed "
        f"{config.seed}. A run passes when it ends ok and max |e| over its last "
        f"{100 * (1 - SETTLE_FRACTION):g} % stays within {config.tolerance:g} rad.",
        "",
    ]
    rows = []
    for name in config.perturbations:
        p = PERTURBATIONS[name]
        values = p.values(config.points, *config.ranges[name])
        rows.append([p.label, p.unit, ", ".join(f"{v:.3g}" for v in values)])
    return lines + markdown_table(["perturbation", "unit", "points"], rows)


def standings_lines(cells: list[CellScore], config: LeaderboardConfig) -> list[str]:
    """Mean score over the perturbations of each controller on each robot, with its rank."""
    places = {(s.robot, s.controller): s for s in standings(cells)}
    rows = [
        [c.upper(), *(f"{100 * places[(r, c)].score:.1f} % ({places[(r, c)].rank})" for r in config.robots)]
        for c in config.controllers
    ]
    return markdown_table(["controller", *config.robots], rows)


def scores_lines(cells: list[CellScore], robot: str, config: LeaderboardConfig) -> list[str]:
    """Passing points over recorded points, controller by perturbation, on one robot."""
    score = {(c.perturbation, c.controller): c for c in cells if c.robot == robot}
    labels = [PERTURBATIONS[p].label for p in config.perturbations]
    rows = [
        [c.upper(), *(f"{score[(p, c)].passed}/{score[(p, c)].points}" for p in config.perturbations)]
        for c in config.controllers
    ]
    return markdown_table(["controller", *labels], rows)


def indices_lines(cells: list[CellScore], robot: str, folder: str) -> list[str]:
    """Each cell of one robot: its score, the means of its indices, and its worst run to replay."""
    head = ["perturbation", "controller", "score", *INDEX_HEADERS.values(), "replay the worst run"]
    rows = [
        [
            PERTURBATIONS[c.perturbation].label,
            c.controller.upper(),
            f"{c.passed}/{c.points}",
            *(number_text(c.means[m], ".3g", "–") for m in INDEX_HEADERS),
            f"`{replay_command(folder, c.worst_run)}`" if c.worst_run >= 0 else "–",
        ]
        for c in cells
        if c.robot == robot
    ]
    return markdown_table(head, rows)


def format_report(cells: list[CellScore], config: LeaderboardConfig, folder: str) -> str:
    """The whole Markdown page of a leaderboard's results (``folder`` as the replay commands name it)."""
    lines = [f"# Leaderboard: {config.name}", "", *protocol_lines(config), "", "## Standings", ""]
    lines += [
        "Mean over the perturbations of the share of each range that passes, and the rank on each robot.",
        "",
        *standings_lines(cells, config),
        "",
    ]
    for robot in config.robots:
        stem = Path(robot).stem
        lines += [f"## {robot}", "", f"![scores on {robot}]({stem}_scores.png)", ""]
        lines += [*scores_lines(cells, robot, config), "", f"![errors on {robot}]({stem}_errors.png)", ""]
    lines += ["## Indices of each cell", "", "Means over the passing points of the range.", ""]
    for robot in config.robots:
        lines += [f"### {robot}", "", *indices_lines(cells, robot, folder), ""]
    return "\n".join(lines)
