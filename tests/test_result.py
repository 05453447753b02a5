"""Saving and loading a SimulationResult: written through the output writer, refused when inconsistent."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from afsmc import SimulationResult
from afsmc.core.exceptions import ResultFileError
from afsmc.simulation.result import ARRAYS


def synthetic(steps: int = 50, joints: int = 3, value: float = 0.1) -> SimulationResult:
    """A result of ``steps`` samples of constant signals."""
    arrays = {name: np.full((steps, joints), value) for name in ARRAYS[1:]}
    return SimulationResult(t=np.linspace(0.0, 0.1, steps), **arrays, info={"controller": "smc", "x": np.nan})


def test_a_saved_result_loads_back_equal(tmp_path: Path) -> None:
    """save then load returns the same arrays, and the saved metadata is strict JSON (NaN became null)."""
    path = synthetic().save(tmp_path / "r.npz")
    loaded = SimulationResult.load(path)
    assert np.array_equal(loaded.q, synthetic().q) and loaded.info["x"] is None
    with np.load(path) as npz:
        json.loads(str(npz["meta"]), parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))


@pytest.mark.parametrize(
    ("name", "shape", "message"),
    [
        ("q", (49, 3), r"q has shape \(49, 3\) of float64; t has shape \(50,\)"),
        ("tau", (50, 2), "tau has 2 columns, e has 3"),
        ("t", (50, 1), "t must be a non-empty 1-D array"),
        ("q_d", (50, 4), "q and q_d have 3 and 4 columns"),
    ],
)
def test_arrays_that_disagree_are_refused_on_loading(
    name: str, shape: tuple[int, ...], message: str, tmp_path: Path
) -> None:
    """An .npz whose arrays disagree in length or joint count is not taken for a result."""
    path = synthetic().save(tmp_path / "r.npz")
    with np.load(path) as npz:
        arrays = {k: npz[k] for k in npz.files}
    arrays[name] = np.zeros(shape)
    np.savez(path, **arrays)  # type: ignore[arg-type]
    with pytest.raises(ResultFileError, match=message):
        SimulationResult.load(path)


@pytest.mark.parametrize("change", ["nan", "back"])
def test_times_that_are_not_finite_or_go_back_are_refused_on_loading(change: str, tmp_path: Path) -> None:
    """An .npz whose t holds a NaN, or goes back once, is not taken for a result."""
    path = synthetic().save(tmp_path / "r.npz")
    with np.load(path) as npz:
        arrays = {k: npz[k] for k in npz.files}
    t = arrays["t"].copy()
    t[10] = np.nan if change == "nan" else t[9] - 1e-3
    arrays["t"] = t
    np.savez(path, **arrays)  # type: ignore[arg-type]
    with pytest.raises(ResultFileError, match="t must be finite times that do not go back"):
        SimulationResult.load(path)
