"""Campaigns on a real Dask LocalCluster: reproducibility, resume, divergence, faults, dead schedulers."""

from __future__ import annotations

import os
import signal
import socket
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from afsmc.experiments.campaign import SchedulerUnavailableError, open_store, parse_config, run_campaign
from afsmc.experiments.campaign.config import CampaignConfig
from afsmc.experiments.campaign.runs import RunSpec, run_one
from afsmc.experiments.campaign.summary import summarize
from afsmc.experiments.campaign.sweep import plan_campaign


def _config(samples: int = 6, duration: float = 0.2, dt: float = 5e-4, **uncertain: Any) -> CampaignConfig:
    tables = uncertain or {
        "payload": {"distribution": "uniform", "low": 0.0, "high": 2.0},
        "friction_viscous": {"distribution": "uniform", "low": 2.0, "high": 8.0},
        "q0_offset": {"distribution": "normal", "mean": 0.0, "std": 0.01},
        "noise_q": {"distribution": "uniform", "low": 0.0, "high": 1e-4},
    }
    return parse_config(
        {
            "campaign": {"controllers": ["smc", "afsmc"], "samples": samples, "seed": 11},
            "scenario": {"base": "tracking", "duration": duration},
            "simulation": {"dt": dt},
            "uncertain": tables,
        },
        "test.toml",
    )


def _results(table: Any) -> dict[str, np.ndarray]:
    """Every column but the wall time, which measures the machine, not the run."""
    return {name: values for name, values in table.columns.items() if name != "wall_time"}


def test_every_controller_runs_on_the_same_samples() -> None:
    """The plan pairs each sample with every controller, with identical parameter values."""
    plan = plan_campaign(_config(samples=3))
    assert [(s.run, s.sample, s.controller) for s in plan.specs[:4]] == [
        (0, 0, "smc"),
        (1, 0, "afsmc"),
        (2, 1, "smc"),
        (3, 1, "afsmc"),
    ]
    assert plan.specs[0].values == plan.specs[1].values != plan.specs[2].values


def test_a_run_that_raises_is_an_error_row() -> None:
    """A run whose simulation raises comes back as a row with status 'error' and the reason."""
    plan = plan_campaign(_config(samples=1))
    row = run_one(plan.setup, RunSpec(0, 0, "pid", plan.specs[0].values))
    assert row["status"] == "error" and "unknown controller 'pid'" in row["message"]
    assert np.isnan(row["iae"]) and row["payload"] == dict(plan.specs[0].values)["payload"]


def test_same_config_and_seed_give_identical_results(scheduler: str, tmp_path: Path) -> None:
    """Two campaigns of the same config and seed give bit-identical samples and metrics."""
    config = _config()
    a = run_campaign(config, output=tmp_path / "a.parquet", scheduler=scheduler, batch=2, progress=None)
    b = run_campaign(config, output=tmp_path / "b.csv", scheduler=scheduler, batch=3, progress=None)
    assert len(a.table) == len(b.table) == 12 and a.ran == 12
    ra, rb = _results(a.table), _results(b.table)
    assert ra.keys() == rb.keys()
    for name in ra:
        np.testing.assert_array_equal(ra[name], rb[name], err_msg=name)
    assert set(a.table["status"]) == {"ok"}


@pytest.mark.parametrize("name", ["r.parquet", "r.csv"])
def test_resume_runs_only_what_is_missing(scheduler: str, tmp_path: Path, name: str) -> None:
    """An interrupted campaign keeps its finished rows, and --resume runs only the missing ones."""
    config = _config(samples=8)
    path = tmp_path / name

    def interrupt(rows: list[dict[str, Any]]) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_campaign(config, output=path, scheduler=scheduler, batch=2, progress=None, on_rows=interrupt)
    before = open_store(path).read()
    assert 0 < len(before) < 16
    kept = {row["run"]: row for row in before.rows()}

    seen: list[int] = []
    outcome = run_campaign(
        config,
        output=path,
        resume=True,
        scheduler=scheduler,
        batch=2,
        progress=None,
        on_rows=lambda rows: seen.extend(r["run"] for r in rows),
    )
    assert outcome.ran == 16 - len(kept) and outcome.skipped == len(kept)
    assert sorted(seen) == sorted(set(range(16)) - set(kept))
    assert list(outcome.table["run"]) == list(range(16))
    for row in outcome.table.rows():
        if row["run"] in kept:
            assert row == kept[row["run"]]  # wall_time too: the row was not re-run
    again = run_campaign(config, output=path, resume=True, scheduler=scheduler, progress=None)
    assert again.ran == 0 and len(again.table) == 16


def test_resume_refuses_a_changed_config(scheduler: str, tmp_path: Path) -> None:
    """Resuming with another config (here another seed) is refused instead of mixing campaigns, and
    the refusal says which input changed and how."""
    path = tmp_path / "r.parquet"
    run_campaign(_config(samples=1), output=path, scheduler=scheduler, progress=None)
    seed = _config(samples=1).seed
    with pytest.raises(Exception, match="holds another campaign") as info:
        run_campaign(_config(samples=1).with_changes(seed=12), output=path, resume=True, scheduler=scheduler)
    assert f"inputs.seed was {seed} when it was started, now 12" in str(info.value)
    with pytest.raises(Exception, match="already exists; pass --resume"):
        run_campaign(_config(samples=1), output=path, scheduler=scheduler)


def test_diverged_runs_are_rows_with_their_status(scheduler: str, tmp_path: Path) -> None:
    """Runs that diverge are recorded with status 'diverged' and the time they stopped, never dropped."""
    config = _config(samples=8, mass_scale={"distribution": "uniform", "low": 0.01, "high": 0.3})
    outcome = run_campaign(config, output=tmp_path / "d.parquet", scheduler=scheduler, progress=None)
    table = outcome.table
    assert len(table) == 16
    diverged = table["status"] == "diverged"
    assert diverged.any() and (table["status"] == "ok").any()
    assert np.all(table["t_end"][diverged] < 0.2) and np.all(table["t_end"][~diverged] == 0.2)
    rate = {s.controller: s.divergence_rate for s in summarize(table)}
    assert rate["smc"] == np.mean(diverged[table["controller"] == "smc"])


def test_a_killed_worker_loses_no_run_and_doubles_none(scheduler: str, tmp_path: Path) -> None:
    """When a worker process is killed mid-campaign, every run is still recorded exactly once."""
    import distributed

    config = _config(samples=12, duration=0.3, dt=1e-4)
    path = tmp_path / "k.parquet"
    with distributed.Client(scheduler, timeout=10) as client:
        pids = client.run(os.getpid)
        killed: list[int] = []

        def kill_a_busy_worker(rows: list[dict[str, Any]]) -> None:
            if killed:
                return
            busy = [w for w, tasks in client.processing().items() if tasks] or list(pids)
            killed.append(pids[busy[0]])
            os.kill(pids[busy[0]], signal.SIGKILL)

        outcome = run_campaign(
            config, output=path, scheduler=scheduler, batch=2, progress=None, on_rows=kill_a_busy_worker
        )
        assert killed and killed[0] not in client.run(os.getpid).values()
        client.wait_for_workers(2, timeout=30)  # the nanny restarts it for the next tests
    store = open_store(path)
    runs = store.read()["run"]
    assert len(runs) == 24 and len(set(runs.tolist())) == 24
    assert set(outcome.table["status"]) == {"ok"}
    assert len(list(path.glob("part-*.parquet"))) == 1  # merged once complete


def _silent_listener() -> socket.socket:
    """A TCP socket that accepts connections and never answers."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(8)
    return sock


def _closed_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@pytest.mark.parametrize("kind", ["silent", "refused"])
def test_an_unanswering_scheduler_fails_within_the_timeout(kind: str, tmp_path: Path) -> None:
    """A scheduler address that does not answer is a clear error after the timeout, not a hang."""
    listener = _silent_listener() if kind == "silent" else None
    port = listener.getsockname()[1] if listener else _closed_port()
    address = f"tcp://127.0.0.1:{port}"
    start = time.perf_counter()
    try:
        with pytest.raises(SchedulerUnavailableError) as exc:
            run_campaign(_config(samples=1), output=tmp_path / "x.parquet", scheduler=address, timeout=1.5)
    finally:
        if listener:
            listener.close()
    assert time.perf_counter() - start < 10.0
    assert address in str(exc.value) and "did not answer within 1.5 s" in str(exc.value)
