"""Shared fixtures: the bundled arm, loaded once per test session."""

from __future__ import annotations

import pytest

from afsmc import RobotModel


@pytest.fixture(scope="session")
def arm() -> RobotModel:
    """The bundled 3-DOF planar arm with in-plane gravity."""
    return RobotModel.planar_arm()
