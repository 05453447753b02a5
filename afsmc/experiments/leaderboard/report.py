"""The leaderboard as Markdown: the protocol, the gains, the standings of both tracks with their
uncertainty, AFSMC against each controller, the tolerance sweep, and each robot's cells."""

from __future__ import annotations

from pathlib import Path

from afsmc.core.markdown import markdown_table
from afsmc.experiments.comparison import number_text
from afsmc.experiments.leaderboard.config import LeaderboardConfig
from afsmc.experiments.leaderboard.contenders import SPACE
from afsmc.experiments.leaderboard.protocol import (
    CHATTERING_WEIGHT,
    PERTURBATIONS,
    SATURATION_SHARE,
    SETTLE_FRACTION,
)
from afsmc.experiments.leaderboard.scores import CellScore, Ranking, passes
from afsmc.experiments.leaderboard.summary import BoardSummary

#: Columns of the indices table, with their headers.
INDEX_HEADERS = {
    "iae": "IAE [rad·s]",
    "chattering": "chattering of u_r [N·m/s]",
    "torque_variation": "Σ|Δτ|/D [N·m/s]",
    "energy": "∫τ² dt [N²·m²·s]",
    "reaching_time": "reaching time [s]",
}
#: The controller whose standing the page spells out.
FOCUS = "afsmc"


def replay_command(folder: str, run: int) -> str:
    """The command that simulates run ``run`` of the results in ``folder`` again."""
    return f"afsmc leaderboard --out {folder} --replay {run}"


def protocol_lines(config: LeaderboardConfig) -> list[str]:
    """What was run: the nominal conditions, the ranges, the seeds, the tuner and the pass rule."""
    sim = config.simulation
    table = ", ".join(f"{k} = {v}" for k, v in config.scenario_table.items())
    tuned = (
        f" The tuned track: each controller tuned on the nominal point by {config.trials} Optuna trials "
        f"(objective: mean |e|/amplitude + {CHATTERING_WEIGHT:g} × the torque's variation per unit of "
        "the budget switched every period; a run outside the budget loses), then scored alike."
        if config.trials
        else ""
    )
    lines = [
        f"Controllers {', '.join(config.controllers)} on {', '.join(config.robots)}; each designed once per "
        f"robot for the nominal scenario ({table}) at the control period {sim.control_dt:g} s with the "
        f"ideal loop, with the gains of the board's rule, and kept at every point. Physics step "
        f"{sim.dt:g} s ({sim.integrator}); {config.seeds} seed(s) per point (seed {config.seed}).{tuned} "
        f"A run passes when it reaches its end, each joint's max |e| over its last "
        f"{100 * (1 - SETTLE_FRACTION):g} % stays within {100 * config.tolerance:g} % of the joint's "
        f"amplitude, and its torque is at the ceiling max |u_eq| + K̄ at most "
        f"{100 * SATURATION_SHARE:g} % of the time.",
        "",
    ]
    rows = []
    for name in config.perturbations:
        p = PERTURBATIONS[name]
        values = p.values(config.points, *config.ranges[name])
        rows.append([p.label, p.unit, ", ".join(f"{v:.3g}" for v in values)])
    return lines + markdown_table(["perturbation", "unit", "points"], rows)


def gains_lines(summary: BoardSummary, robot: str, config: LeaderboardConfig) -> list[str]:
    """Each controller's gains on one robot: the rule's, and the tuned knobs with what they give."""
    rows = {(g.track, g.controller): g for g in summary.gains if g.robot == robot}
    head = ["controller", "K [N·m]", "Φ or S", "loop gain"]
    if "tuned" in summary.tracks:
        head += ["tuned knobs", "tuned K [N·m]", "tuned Φ or S", "tuned loop gain"]
    lines = []
    for c in config.controllers:
        d = rows[("designed", c)]
        cells = [c.upper(), d.gain, d.layer, number_text(d.loop_gain, ".3g", "relay")]
        if "tuned" in summary.tracks:
            t = rows[("tuned", c)]
            knobs = ", ".join(f"{k} {v:.3g}" for k, v in t.knobs.items())
            cells += [knobs, t.gain, t.layer, number_text(t.loop_gain, ".3g", "relay")]
        lines.append(cells)
    return markdown_table(head, lines)


def _score_text(r: Ranking, controller: str) -> str:
    low, high = r.interval(controller)
    k = r.controllers.index(controller)
    return f"{100 * r.score[k]:.1f} % [{100 * low:.0f}, {100 * high:.0f}] ({r.place(controller)})"


def standings_lines(summary: BoardSummary, track: str, config: LeaderboardConfig) -> list[str]:
    """Mean score over the perturbations, its 95 % interval and the rank, controller by robot."""
    rows = [
        [c.upper(), *(_score_text(summary.ranking(track, r), c) for r in config.robots)]
        for c in config.controllers
    ]
    return markdown_table(["controller", *config.robots], rows)


def winners(summary: BoardSummary, config: LeaderboardConfig) -> list[str]:
    """Who ranks first on each robot and track, and who does so on one track only."""
    lines = []
    for robot in config.robots:
        first = {
            t: {c for c in config.controllers if summary.ranking(t, robot).rank(c) == 1}
            for t in summary.tracks
        }
        parts = [f"{t}: {', '.join(sorted(x.upper() for x in first[t]))}" for t in summary.tracks]
        line = f"- {robot}: first, {'; '.join(parts)}."
        if len(summary.tracks) == 2:
            only = [
                f"{c.upper()} only on the {t} track"
                for t, other in (("designed", "tuned"), ("tuned", "designed"))
                for c in sorted(first[t] - first[other])
            ]
            line += f" {'; '.join(only)}." if only else " The same on both tracks."
        lines.append(line)
    return lines


def focus_lines(summary: BoardSummary, config: LeaderboardConfig, focus: str = FOCUS) -> list[str]:
    """Where ``focus`` wins, ties and loses against each other controller, with the paired differences."""
    if focus not in config.controllers:
        return []
    lines = []
    for track in summary.tracks:
        for robot in config.robots:
            r = summary.ranking(track, robot)
            verdicts: dict[str, list[str]] = {"wins against": [], "ties with": [], "loses to": []}
            for other in config.controllers:
                if other == focus:
                    continue
                d, low, high = r.difference(focus, other)
                word = "wins against" if low > 0 else ("loses to" if high < 0 else "ties with")
                verdicts[word].append(
                    f"{other.upper()} ({100 * d:+.1f} pp [{100 * low:+.0f}, {100 * high:+.0f}])"
                )
            said = "; ".join(f"{w} {', '.join(v)}" for w, v in verdicts.items() if v)
            lines.append(f"- {track}, {robot}: {focus.upper()} {_score_text(r, focus)} {said}.")
    return lines


def sweep_lines(summary: BoardSummary, track: str, config: LeaderboardConfig) -> list[str]:
    """Each controller's rank on each robot at each factor of the tolerance, and what flips."""
    factors = sorted(summary.ranked)
    head = ["controller", *(f"{robot} ×{f:g}" for robot in config.robots for f in factors)]
    rows = [
        [c.upper(), *(summary.ranking(track, robot, f).place(c) for robot in config.robots for f in factors)]
        for c in config.controllers
    ]
    flips = summary.flips(track)
    said = [f"- {robot}: {c.upper()} {base} → {rank} at ×{f:g}" for robot, c, f, base, rank in flips] or [
        "- No rank changes with the tolerance."
    ]
    return [*markdown_table(head, rows), "", *said]


def trials_lines(summary: BoardSummary, config: LeaderboardConfig) -> list[str]:
    """The tuner's result per robot and controller: the rule's objective, the best, the trials."""
    rows = [
        [robot, c.upper(), number_text(v[0], ".4g"), number_text(v[1], ".4g"), str(v[2])]
        for robot, per in summary.trials.items()
        for c, v in per.items()
    ]
    return markdown_table(["robot", "controller", "objective of the rule", "best objective", "trials"], rows)


def nominal_lines(summary: BoardSummary, config: LeaderboardConfig) -> list[str]:
    """At the nominal point (the tuner's runs, seed 0): each controller's settled error over the
    amplitude, its time over the ceiling and its status, with the rule's gains and tuned."""

    def text(run: tuple[float, float, str]) -> str:
        ratio, over, status = run
        mark = "✓" if passes(status, ratio, over, config.tolerance) else "✗"
        return f"{number_text(100 * ratio, '.3g', '–')} %, {100 * over:.3g} %, {status} {mark}"

    head = ["controller", *(f"{robot}, {t}" for robot in config.robots for t in ("rule", "tuned"))]
    rows = [
        [c.upper(), *(text(summary.nominal[robot][c][k]) for robot in config.robots for k in (0, 1))]
        for c in config.controllers
    ]
    return markdown_table(head, rows)


def scores_lines(cells: list[CellScore], track: str, robot: str, config: LeaderboardConfig) -> list[str]:
    """Passing runs over recorded runs, controller by perturbation, on one robot and track."""
    score = {(c.perturbation, c.controller): c for c in cells if c.robot == robot and c.track == track}
    labels = [PERTURBATIONS[p].label for p in config.perturbations]
    rows = [
        [c.upper(), *(f"{score[(p, c)].passed}/{score[(p, c)].points}" for p in config.perturbations)]
        for c in config.controllers
    ]
    return markdown_table(["controller", *labels], rows)


def indices_lines(cells: list[CellScore], track: str, robot: str, folder: str) -> list[str]:
    """Each cell of one robot and track: its score, the means of its indices, and its worst run to replay."""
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
        if c.robot == robot and c.track == track
    ]
    return markdown_table(head, rows)


def format_report(summary: BoardSummary, config: LeaderboardConfig, folder: str) -> str:
    """The whole Markdown page of a leaderboard's results (``folder`` as the replay commands name it)."""
    lines = [f"# Leaderboard: {config.name}", "", *protocol_lines(config), ""]
    lines += ["## Gains", "", "What each controller got from the board's rule (and from its tuner).", ""]
    for robot in config.robots:
        lines += [f"### {robot}", "", *gains_lines(summary, robot, config), ""]
    if summary.nominal:
        lines += ["## At the nominal point", ""]
        lines += [
            "Each cell: max |e| over the second half over the amplitude (worst joint), the share of the "
            "time at the torque ceiling, the status, and whether the run passes (the tuner's first "
            "trial, the rule's gains, and its best).",
            "",
            *nominal_lines(summary, config),
            "",
        ]
    lines += ["## Standings", ""]
    lines += [
        "Mean over the perturbations of the share of runs that pass, its 95 % bootstrap interval over "
        "points and seeds, and the rank (= shared: no controller is ahead of the other beyond the "
        "bootstrap's doubt).",
        "",
    ]
    for track in summary.tracks:
        lines += [f"### {track.capitalize()} track", "", *standings_lines(summary, track, config), ""]
    lines += [*winners(summary, config), ""]
    focus = focus_lines(summary, config)
    if focus:
        lines += [f"## {FOCUS.upper()} against each", "", "Differences of the scores in points (pp), "]
        lines[-1] += "with their 95 % paired bootstrap interval."
        lines += ["", *focus, ""]
    lines += ["## Tolerance sweep", ""]
    lines += [
        f"Ranks with the tolerance and the saturation share both times 0.5, 1 and 2 "
        f"({100 * config.tolerance:g} % of the amplitude and {100 * SATURATION_SHARE:g} % of the time "
        "at ×1).",
        "",
    ]
    for track in summary.tracks:
        lines += [f"### {track.capitalize()} track", "", *sweep_lines(summary, track, config), ""]
    if summary.trials:
        lines += ["## Tuning", "", f"Knobs searched on a log scale: {_space_text()}.", ""]
        lines += [*trials_lines(summary, config), ""]
    for robot in config.robots:
        stem = Path(robot).stem
        lines += [f"## {robot}", "", f"![scores on {robot}]({stem}_scores.png)", ""]
        for track in summary.tracks:
            lines += [
                f"{track.capitalize()} track:",
                "",
                *scores_lines(summary.cells, track, robot, config),
                "",
            ]
        lines += [f"![errors on {robot}]({stem}_errors.png)", ""]
    lines += ["## Indices of each cell", "", "Means over the passing runs of the cell.", ""]
    for track in summary.tracks:
        for robot in config.robots:
            lines += [f"### {robot}, {track}", "", *indices_lines(summary.cells, track, robot, folder), ""]
    return "\n".join(lines)


def _space_text() -> str:
    return ", ".join(f"{k} {low:g}–{high:g}" for k, (low, high) in SPACE.items())
