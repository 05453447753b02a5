"""Shared fixtures: the bundled arm, a Dask cluster, a short report (each made once per session), a busy
loopback port; and commands' heartbeats held back for every test."""

from __future__ import annotations

import logging
import socket
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

import pytest

from afsmc import RobotModel

if TYPE_CHECKING:
    from afsmc.experiments.reproduction import ReportOutcome


@pytest.fixture(autouse=True)
def no_heartbeat_after_the_default_start(monkeypatch: pytest.MonkeyPatch) -> None:
    """No heartbeat where a command would start one after :data:`~afsmc.cli.progress.QUIET_START`: on
    a loaded machine a run of a few hundredths of a second can outlast it, and a test reading the
    command's standard error line by line would then read a heartbeat. Heartbeats asked with
    another start (the tests of progress) come as asked."""
    from afsmc.cli import progress

    beating = progress.beating

    def held(beat: Callable[[], None], on: bool, start: float, every: float) -> object:
        return beating(beat, on and start != progress.QUIET_START, start, every)

    monkeypatch.setattr(progress, "beating", held)


@pytest.fixture(scope="session")
def arm() -> RobotModel:
    """The bundled 3-DOF planar arm with in-plane gravity."""
    return RobotModel.planar_arm()


@pytest.fixture(scope="session")
def scheduler() -> Iterator[str]:
    """Address of a Dask LocalCluster with two single-threaded worker processes."""
    import distributed

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.ERROR
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="session")
def short_report(tmp_path_factory: pytest.TempPathFactory) -> ReportOutcome:
    """`afsmc reproduce`'s report at dt = 1 ms and 0.5 % of the paper's durations, written once."""
    from afsmc.experiments.reproduction import write_report

    return write_report(tmp_path_factory.mktemp("report"), dt=1e-3, duration_scale=0.005)


@pytest.fixture
def busy_port() -> Iterator[int]:
    """A TCP port on 127.0.0.1 that a socket is listening on (for servers that must fail to bind)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen()
    yield int(sock.getsockname()[1])
    sock.close()
