"""The cluster options of ``sweep``, ``tune`` and ``leaderboard``, declared and checked in one place."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

#: Each cluster option's ``add_argument`` keywords.
CLUSTER_OPTIONS: dict[str, dict[str, Any]] = {
    "--scheduler": {"help": "address of a running Dask scheduler (default: a LocalCluster)"},
    "--workers": {"type": int, "help": "LocalCluster worker processes (default: one per core)"},
    "--batch-size": {"type": int, "help": "runs per Dask task (default: chosen from the run count)"},
    "--timeout": {"type": float, "help": "seconds to wait for the scheduler (default: the config's, 10)"},
    "--quiet": {"action": "store_true", "help": "no progress bar"},
}


def add_cluster_options(p: argparse.ArgumentParser, *flags: str, timeout_help: str | None = None) -> None:
    """Add the options ``flags`` names (keys of :data:`CLUSTER_OPTIONS`), in that order."""
    for flag in flags:
        keywords = CLUSTER_OPTIONS[flag]
        if flag == "--timeout" and timeout_help is not None:
            keywords = {**keywords, "help": timeout_help}
        p.add_argument(flag, **keywords)


def check_cluster_options(args: argparse.Namespace, *flags: str) -> None:
    """Refuse, in the order ``flags`` names them, a ``--workers`` or ``--batch-size`` below 1 or
    above its bound and a ``--timeout`` that is not positive or longer than a day; an option not
    given is not checked.

    Raises:
        InvalidParameterError: The first bad value, named by its flag.
    """
    from afsmc.core.exceptions import InvalidParameterError
    from afsmc.core.validation import MAX_RUNS, integer
    from afsmc.experiments.campaign.settings import MAX_WORKERS, timeout

    checks: dict[str, Callable[[str, Any], object]] = {
        "--workers": lambda f, v: integer(f, v, minimum=1, maximum=MAX_WORKERS),
        "--batch-size": lambda f, v: integer(f, v, minimum=1, maximum=MAX_RUNS),
        "--timeout": timeout,
    }
    for flag in flags:
        value = getattr(args, flag[2:].replace("-", "_"))
        if value is not None:
            checks[flag](flag, value)
    if "--workers" in flags and args.workers is not None and getattr(args, "scheduler", None) is not None:
        raise InvalidParameterError(
            "--workers", args.workers, "left out with --scheduler (the scheduler's workers run the tasks)"
        )
