"""Running batches of runs on Dask distributed: a LocalCluster by default, or an existing scheduler.

Runs are grouped into tasks (:func:`batch_size`) so that Dask's per-task cost (a few
milliseconds) stays small against the runs themselves; a task simulates its runs in
lockstep (:func:`~afsmc.experiments.campaign.lockstep.run_lockstep`). At most a few tasks per worker
are in flight, so memory stays flat however many runs a campaign has. When a worker dies
its tasks are re-run elsewhere by the scheduler; each task's rows reach the caller once.
"""

from __future__ import annotations

import asyncio
import logging
import os
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from afsmc.core.dependencies import optional_import
from afsmc.experiments.campaign.errors import CampaignError, SchedulerUnavailableError
from afsmc.experiments.campaign.lockstep import run_lockstep
from afsmc.experiments.campaign.runs import error_row

#: Called with the rows of each finished task, in completion order.
OnRows = Callable[[list[dict[str, Any]]], None]
#: The body of one task: the shared setup and a batch of specs to their rows.
Task = Callable[[Any, Sequence[Any]], list[dict[str, Any]]]
#: The row of a spec whose task could not run: ``(setup, spec, message) -> row``.
FailedRow = Callable[[Any, Any, str], dict[str, Any]]


def distributed_module() -> Any:
    """``distributed``, or :class:`MissingDependencyError` with the install hint."""
    return optional_import("distributed", "running campaigns on Dask", "'afsmc[campaign]'")


def check_scheduler(address: str, timeout: float) -> dict[str, Any]:
    """Ask a scheduler who it is, giving up after ``timeout`` seconds.

    ``distributed.Client(address, timeout=...)`` can wait forever on a socket that
    accepts connections but never answers; this probe cannot.

    Raises:
        SchedulerUnavailableError: No answer in time, or the address is not a scheduler.
    """
    rpc = distributed_module().core.rpc

    async def identity() -> dict[str, Any]:
        remote = rpc(address, timeout=timeout)
        try:
            return dict(await remote.identity())
        finally:
            await remote.close_rpc()

    try:
        info = asyncio.run(asyncio.wait_for(identity(), timeout))
    except (OSError, asyncio.TimeoutError) as exc:
        raise SchedulerUnavailableError(address, timeout, "did not answer") from exc
    except (ValueError, TypeError) as exc:
        raise SchedulerUnavailableError(
            address, timeout, f"is not a usable address ({exc}) and did not answer"
        ) from exc
    if info.get("type") != "Scheduler":
        raise SchedulerUnavailableError(
            address, timeout, f"answered as a {info.get('type', 'non-Dask')} server, not as a scheduler,"
        )
    return info


@contextmanager
def _interrupts_ignored() -> Iterator[None]:
    """SIGINT ignored while worker processes start (in the main thread; elsewhere nothing changes).

    A Ctrl-C goes to the terminal's whole process group: each worker printed a traceback of its
    KeyboardInterrupt beside the command's one line. A process started while SIGINT is ignored
    keeps it ignored (Python installs its handler only where the parent left the default), so
    a Ctrl-C stops the command alone, which closes the cluster. One pressed while the workers
    start (about a second) is lost.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def local_cluster(workers: int | None = None) -> Any:
    """A LocalCluster of single-threaded worker processes (runs are pure Python and hold the GIL),
    which leave a Ctrl-C to this process (:func:`_interrupts_ignored`).

    Args:
        workers: Worker processes; ``None`` means one per core.
    """
    with _interrupts_ignored():
        return distributed_module().LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
        )


@contextmanager
def dask_client(
    scheduler: str | None = None, workers: int | None = None, timeout: float = 10.0
) -> Iterator[Any]:
    """A Dask client: on a new LocalCluster, or on the scheduler at ``scheduler``.

    Args:
        scheduler: Address such as ``tcp://scheduler-host:8786``; ``None`` starts a LocalCluster
            of single-threaded worker processes (runs are pure Python and hold the GIL).
        workers: Worker processes of the LocalCluster; ``None`` means one per core.
        timeout: Seconds to wait for the scheduler and for a first worker.

    Raises:
        SchedulerUnavailableError: The scheduler did not answer or has no workers in time.
    """
    distributed = distributed_module()
    if scheduler is None:
        cluster = local_cluster(workers)
        try:
            client = distributed.Client(cluster, timeout=timeout, set_as_default=False)
            try:
                yield client
            finally:
                client.close()
        finally:
            cluster.close()
        return
    check_scheduler(scheduler, timeout)
    try:
        client = distributed.Client(scheduler, timeout=timeout, set_as_default=False)
    except OSError as exc:
        raise SchedulerUnavailableError(scheduler, timeout, "did not accept a client") from exc
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (TimeoutError, asyncio.TimeoutError) as exc:
            raise SchedulerUnavailableError(scheduler, timeout, "has no workers") from exc
        yield client
    finally:
        client.close()


def worker_count(client: Any) -> int:
    """Threads available on the cluster (one per worker process on a LocalCluster)."""
    return max(1, sum(client.nthreads().values()))


def batch_size(runs: int, workers: int, largest: int = 16) -> int:
    """Runs per task: at least four tasks per worker, at most ``largest`` runs per task.

    A task's runs advance in lockstep, whose cost per run falls with the batch (about 15 %
    from 8 runs to 16 on the planar arm, docs/performance.md).
    """
    return max(1, min(largest, runs // max(1, 4 * workers)))


def execute(
    client: Any,
    setup: Any,
    specs: Sequence[Any],
    on_rows: OnRows,
    size: int | None = None,
    in_flight: int | None = None,
    task: Task = run_lockstep,
    failed_row: FailedRow = error_row,
) -> None:
    """Run every spec on the cluster, handing each task's rows to ``on_rows`` as it finishes.

    Args:
        client: A Dask client.
        setup: What the runs share.
        specs: The runs.
        on_rows: Called with the rows of each finished task.
        size: Runs per task; ``None`` uses :func:`batch_size`.
        in_flight: Tasks submitted at once; ``None`` means twice the worker count.
        task: The body of a task (a campaign's lockstep batch by default; the leaderboard
            brings its own, with its own setup and specs).
        failed_row: The row of a spec whose worker died each time it ran it.

    Raises:
        CampaignError: A task failed for a reason other than a run (afsmc missing on a
            worker, say). Rows already handed to ``on_rows`` are kept.
    """
    distributed = distributed_module()
    workers = worker_count(client)
    size = size or batch_size(len(specs), workers)
    batches = iter([list(specs[i : i + size]) for i in range(0, len(specs), size)])
    pending: dict[Any, list[Any]] = {}
    completed = distributed.as_completed(loop=client.loop)

    def submit_next() -> None:
        batch = next(batches, None)
        if batch is not None:
            future = client.submit(task, setup, batch, pure=False)
            pending[future] = batch
            completed.add(future)

    for _ in range(in_flight or 2 * workers):
        submit_next()
    try:
        for future in completed:
            batch = pending.pop(future)
            try:
                rows = future.result()
            except distributed.KilledWorker as exc:
                rows = [
                    failed_row(setup, spec, f"worker died each time it ran this batch ({exc})")
                    for spec in batch
                ]
            except Exception as exc:
                raise CampaignError(
                    f"a task failed on the cluster: {type(exc).__name__}: {exc} "
                    "(is the same afsmc installed on every worker?)"
                ) from exc
            future.release()
            on_rows(rows)
            submit_next()
    finally:
        if pending:
            client.cancel(list(pending))
