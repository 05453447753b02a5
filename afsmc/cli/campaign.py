"""Subcommands ``sweep`` and ``tune``: Monte Carlo campaigns and gain tuning on Dask."""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afsmc.cli.cluster_options import add_cluster_options, check_cluster_options
from afsmc.cli.option_table import flag_names
from afsmc.cli.resuming import resumable
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import check_folder, check_not_input, check_output_path, write_json

if TYPE_CHECKING:
    from afsmc.experiments.campaign.storage import ResultTable


def _cluster_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", help="campaign file (TOML); see docs/campaigns.md")
    add_cluster_options(p, "--scheduler", "--workers", "--timeout", "--quiet")


def _cluster(args: argparse.Namespace) -> dict[str, Any]:
    """The cluster options shared by ``sweep`` and ``tune``, checked."""
    check_cluster_options(args, "--workers", "--timeout")
    return {
        "scheduler": args.scheduler,
        "workers": args.workers,
        "timeout": args.timeout,
        "progress": None if args.quiet else sys.stderr,
    }


def report_errors(table: ResultTable) -> bool:
    """One line on stderr when runs raised (status ``error``, even under ``--quiet``): how many and
    the first one's message; True when there were any."""
    errors = [i for i, status in enumerate(table["status"]) if status == "error"]
    if errors:
        first = errors[0]
        print(
            f"afsmc: error: {len(errors)} of {len(table)} runs raised (run {table['run'][first]}: "
            f"{table['message'][first]}); their rows are kept",
            file=sys.stderr,
        )
    return bool(errors)


def _cmd_sweep(args: argparse.Namespace) -> int:
    from afsmc.core.validation import integer, text
    from afsmc.experiments.campaign import format_summary, load_config, run_campaign, summarize
    from afsmc.experiments.campaign.summary import summary_json, worst_runs

    config = load_config(args.config)
    cluster = _cluster(args)
    check_cluster_options(args, "--batch-size")
    changes = {  # named as typed, not as the file's field
        name: integer(f"--{name}", value, minimum=least)
        for name, least in (("samples", 1), ("seed", 0))
        if (value := getattr(args, name)) is not None
    }
    if changes:
        config = config.with_changes(**changes)
    spelled = str(config.output_path if args.out is None else text("--out", args.out))
    path = Path(spelled)  # a CSV or a folder
    where = "--out" if args.out is not None else "output.path"
    if path.suffix.lower() == ".csv":
        if spelled.endswith(("/", os.sep)):  # Path drops the slash that asked for a folder
            raise InvalidParameterError(where, spelled, "a .csv file, or a folder whose name is not *.csv")
        check_output_path(path, where)
    else:
        check_folder(path, where)
    if args.plot is not None and args.no_plot:
        raise InvalidParameterError("--plot", args.plot, "left out with --no-plot")
    plot_path = None
    if args.plot is not None or (config.plot and not args.no_plot):  # --plot draws it whatever the file says
        from afsmc.experiments.campaign.plots import check_figure_path

        plot_path = check_figure_path(args.plot or path.with_name(path.stem + "_summary.png"), "--plot")
    json_path = None if args.json is None else check_output_path(args.json, "--json")
    for given, field in ((path, where), (plot_path, "--plot"), (json_path, "--json")):
        if given is not None:
            check_not_input(given, field, (args.config,))
    with resumable(path, args.resume):
        outcome = run_campaign(config, output=path, resume=args.resume, batch=args.batch_size, **cluster)
    table = outcome.table
    summaries = summarize(table, controllers=config.controllers)
    print(
        f"{config.name}: {len(table)} runs in {path} ({outcome.ran} run now, {outcome.skipped} already there)"
    )
    print(format_summary(summaries))
    for controller, run in worst_runs(summaries).items():
        print(f"worst IAE of {controller.upper()}: afsmc run --from-sweep {path} --row {run}")
    if plot_path is not None:
        from afsmc.experiments.campaign.plots import save_summary_plot

        print(f"wrote {save_summary_plot(table, plot_path, args.plot_kind, config.name)}")
    if json_path is not None:
        print(f"wrote {write_json(json_path, summary_json(summaries))}")
    return 1 if report_errors(table) else 0


def _cmd_tune(args: argparse.Namespace) -> int:
    from afsmc.core.validation import MAX_RUNS, integer
    from afsmc.experiments.campaign import load_config, tune

    config = load_config(args.config)
    cluster = _cluster(args)
    if args.trials is not None:
        integer("--trials", args.trials, minimum=1, maximum=MAX_RUNS)
    preset = (
        None
        if args.out is None
        else check_not_input(check_output_path(args.out, "--out"), "--out", (args.config,))
    )
    with flag_names(lambda field: "--out" if field == "preset" else None):
        outcome = tune(config, trials=args.trials, preset=preset, **cluster)
    own = (
        f"the config's own fields: {outcome.baseline_objective:.6g}"
        if math.isfinite(outcome.baseline_objective)
        else "the config's own fields lie outside the search space: not tried"
    )
    print(f"best objective {outcome.best_objective:.6g} ({own})")
    for name, value in outcome.best_params.items():
        print(f"  {name} = {value:.6g}")
    print(f"wrote {outcome.preset} and {outcome.trials_file}")
    controller = config.tuning.controller if config.tuning else "afsmc"
    print(f"try it: afsmc run --preset {outcome.preset} --controller {controller}")
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sweep`` and ``tune`` to the ``afsmc`` parser."""
    sweep = sub.add_parser("sweep", help="Monte Carlo robustness campaign on Dask (resumable)")
    _cluster_options(sweep)
    sweep.add_argument("--out", help="results: a .parquet folder or a .csv file (default: the config's)")
    sweep.add_argument(
        "--resume", action="store_true", help="continue an interrupted campaign: run what is missing"
    )
    sweep.add_argument("--samples", type=int, help="number of samples N (default: the config's)")
    sweep.add_argument("--seed", type=int, help="sample seed (default: the config's)")
    add_cluster_options(sweep, "--batch-size")
    sweep.add_argument(
        "--plot", help="summary figure, drawn even with output.plot = false (default: <results>_summary.png)"
    )
    sweep.add_argument(
        "--plot-kind",
        choices=["box", "violin"],
        default="box",
        help="summary figure (default box)",
    )
    sweep.add_argument("--no-plot", action="store_true", help="do not draw the summary figure")
    sweep.add_argument("--json", help="write the summary statistics as JSON to this file")
    sweep.set_defaults(handler=_cmd_sweep)

    tune = sub.add_parser("tune", help="tune gains with Optuna on Dask; writes a preset for `run --preset`")
    _cluster_options(tune)
    tune.add_argument("--trials", type=int, help="number of trials (default: the config's [tuning].trials)")
    tune.add_argument("--out", help="preset file to write (default: the config's [tuning].preset)")
    tune.set_defaults(handler=_cmd_tune)
