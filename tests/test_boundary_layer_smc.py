"""Tests of boundary-layer SMC on a double integrator: once s is in the layer |s| ≤ Φ, it stays."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from double_integrator import D0, A, closed_loop, disturbance, rotor, tracking

from afsmc import BoundaryLayerSlidingModeControl

#: The layer Φ (units of s).
PHI = 0.05


def test_stays_in_the_layer_after_reaching(tmp_path: Path) -> None:
    """With K_r above max|d| s enters |s| ≤ Φ from outside, never leaves, and settles within Φ max|d|/K_r."""
    k_r = 10.0
    law = BoundaryLayerSlidingModeControl(tracking(rotor(tmp_path)), k_r, PHI)
    run = closed_loop(law, disturbance, 2.0, dt=1e-4, offset=0.05)
    assert abs(run.s[0]) > 10 * PHI
    inside = np.flatnonzero(np.abs(run.s) <= PHI)
    reached = inside[0]
    assert 0.0 < run.t[reached] < 0.5
    assert np.all(np.abs(run.s[reached:]) <= PHI)
    settled = run.t > 1.0
    assert np.max(np.abs(run.s[settled])) <= 1.02 * PHI * (D0 + A) / k_r


def test_leaves_the_layer_when_the_gain_is_below_the_disturbance(tmp_path: Path) -> None:
    """With K_r below max|d| the layer cannot hold s: it leaves |s| ≤ Φ after reaching it."""
    law = BoundaryLayerSlidingModeControl(tracking(rotor(tmp_path)), 4.0, PHI)
    run = closed_loop(law, disturbance, 2.0, dt=1e-4, offset=0.05)
    reached = np.flatnonzero(np.abs(run.s) <= PHI)[0]
    assert np.max(np.abs(run.s[reached:])) > 1.1 * PHI
