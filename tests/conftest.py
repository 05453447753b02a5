"""Shared fixtures: the bundled arm, a Dask cluster (each made once per session), a busy loopback port."""

from __future__ import annotations

import logging
import socket
from collections.abc import Iterator

import pytest

from afsmc import RobotModel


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


@pytest.fixture
def busy_port() -> Iterator[int]:
    """A TCP port on 127.0.0.1 that a socket is listening on (for servers that must fail to bind)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen()
    yield int(sock.getsockname()[1])
    sock.close()
