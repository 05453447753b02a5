"""Subcommand ``leaderboard``: the robustness protocol for every controller and robot, on Dask."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from afsmc.cli.campaign import report_errors
from afsmc.cli.cluster_options import add_cluster_options, check_cluster_options
from afsmc.cli.option_table import check_alone
from afsmc.cli.resuming import resumable

if TYPE_CHECKING:
    from afsmc.experiments.leaderboard import LeaderboardConfig


def _shown(folder: str) -> str:
    """The folder as a command should name it: relative to here when it is below here."""
    path = Path(folder).resolve()
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _config(args: argparse.Namespace) -> LeaderboardConfig:
    """The leaderboard of the arguments: the file (or the defaults), quickened, with their cluster."""
    from afsmc.core.files import check_folder
    from afsmc.experiments.leaderboard import load_config

    check_cluster_options(args, "--workers", "--batch-size", "--timeout")
    config = load_config(args.config)
    if args.quick:
        config = config.quickened()
    if args.out is not None:
        config = replace(config, folder=str(check_folder(args.out, "--out").resolve()))
    else:
        check_folder(config.folder, "output.folder")  # written to before the first run ends
    execution = config.execution.overridden(args.scheduler, args.workers, args.batch_size, args.timeout)
    return replace(config, execution=execution)


def _replay(args: argparse.Namespace, folder: str) -> int:
    from afsmc.analysis.metrics import compute_metrics
    from afsmc.analysis.plotting import plot_overview
    from afsmc.core.exceptions import InvalidParameterError
    from afsmc.core.files import replaced_together, write_figure, write_json
    from afsmc.core.validation import integer
    from afsmc.experiments.leaderboard import replay_run
    from afsmc.experiments.leaderboard.board import RESULTS

    run = integer("--replay", args.replay, minimum=0)
    if not (Path(folder) / RESULTS).exists():  # no folder, or one no leaderboard ran in
        shown = _shown(folder)
        raise InvalidParameterError(
            "--out", shown, f"a folder holding a leaderboard's {RESULTS} (none there; run one first)"
        )
    result, spec = replay_run(folder, run)
    out = Path(folder) / "replay"
    stem = f"run{run}_{Path(spec.robot).stem}_{spec.perturbation}_{spec.controller}"
    metrics = compute_metrics(result)
    with replaced_together():  # the three files of the replay replace an earlier replay whole
        result.save(out / f"{stem}.npz")
        write_json(out / f"{stem}.json", {**result.info, "status": result.status, **metrics.to_dict()})
        if not args.no_plot:
            write_figure(out / f"{stem}.png", plot_overview(result), close=True)
    print(
        f"run {run}: {spec.controller} on {spec.robot}, {spec.perturbation} = {spec.value:g}: "
        f"{result.status}{': ' + result.message if result.message else ''}"
    )
    print(f"max |e| {float(metrics.max_abs_error.max()):.4g} rad, IAE {float(metrics.iae.sum()):.4g} rad·s")
    print(f"wrote {out / stem}.npz, .json" + ("" if args.no_plot else ", .png"))
    return 0 if result.success else 1


def _cmd_leaderboard(args: argparse.Namespace) -> int:
    from afsmc.core.files import output_folder
    from afsmc.experiments.leaderboard import run_leaderboard, summarize, write_board
    from afsmc.experiments.leaderboard.board import RESULTS
    from afsmc.experiments.leaderboard.report import replay_command

    config = _config(args)
    shown = _shown(config.folder)
    if args.replay is not None:
        check_alone(args, "replay", ("config", "out", "quick", "quiet", "no_plot"))  # 3 find the folder
        return _replay(args, config.folder)
    with (
        resumable(Path(config.folder) / RESULTS, args.resume, Path(shown) / RESULTS),
        output_folder(config.folder, "--out"),  # a folder it made is removed if left empty
    ):
        outcome = run_leaderboard(config, resume=args.resume, progress=None if args.quiet else sys.stderr)
    table = outcome.table
    trials = f" and {len(outcome.trials)} tuning trials" if len(outcome.trials) else ""
    print(
        f"{config.name}: {len(table)} runs in {outcome.path}{trials} ({outcome.ran} of them now, "
        f"{outcome.skipped} already there, {outcome.elapsed:.0f} s)"
    )
    summary = summarize(outcome, config)
    for track in config.tracks:
        for robot in config.robots:
            ranking = summary.ranking(track, robot)
            for controller in sorted(ranking.controllers, key=ranking.rank):
                low, high = ranking.interval(controller)
                score = 100 * ranking.score[ranking.controllers.index(controller)]
                print(
                    f"  {track:<8} {robot:<14} {ranking.place(controller):>3} {controller:<8} "
                    f"{score:5.1f} % [{100 * low:.0f}, {100 * high:.0f}]"
                )
    for path in write_board(outcome, config, shown, plots=not args.no_plot, summary=summary):
        print(f"wrote {path}")
    worst = max(summary.cells, key=lambda c: c.points - c.passed)  # the first cell with the most failures
    print(f"replay a run, e.g. the worst of {worst.controller} on {worst.robot}, {worst.perturbation}:")
    print(f"  {replay_command(shown, worst.worst_run)}")
    return 1 if report_errors(table) else 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``leaderboard`` to the ``afsmc`` parser."""
    p = sub.add_parser(
        "leaderboard",
        help="robustness leaderboard of the controllers on Dask (resumable); docs/leaderboard.md",
    )
    p.add_argument("config", nargs="?", help="leaderboard file (TOML; default: every controller on 3 robots)")
    p.add_argument("--out", help="folder of the results, tables and figures (default: the config's)")
    p.add_argument(
        "--quick",
        action="store_true",
        help="at most 2 points per range, 2 seeds and 6 trials, 0.6 s runs (into <folder>-quick, or "
        "--out DIR itself)",
    )
    p.add_argument("--resume", action="store_true", help="continue an interrupted leaderboard")
    p.add_argument("--replay", type=int, metavar="RUN", help="simulate run RUN of the folder's results again")
    add_cluster_options(
        p,
        "--scheduler",
        "--workers",
        "--batch-size",
        "--timeout",
        timeout_help="seconds to wait for the scheduler (default: the file's [execution] timeout, else 10)",
    )
    p.add_argument("--no-plot", action="store_true", help="do not draw the figures")
    add_cluster_options(p, "--quiet")
    p.set_defaults(handler=_cmd_leaderboard)
