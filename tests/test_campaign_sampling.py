"""Seeded sampling of uncertain parameters, and what a sample changes in a run."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.paper import get_scenario
from afsmc.experiments.campaign.parameters import apply_sample
from afsmc.experiments.campaign.sampling import Constant, LogUniform, Normal, Uniform, draw_samples

DISTS = {"payload": Uniform(0.0, 2.0), "mass_scale": Normal(1.0, 0.1, 0.7, 1.3)}


def test_same_seed_same_samples() -> None:
    """The same distributions and seed give bit-identical samples."""
    a = draw_samples(DISTS, {}, 50, seed=7)
    b = draw_samples(DISTS, {}, 50, seed=7)
    assert a.columns.keys() == b.columns.keys()
    for name in a.columns:
        np.testing.assert_array_equal(a.columns[name], b.columns[name])


def test_other_seed_other_samples() -> None:
    """A different seed gives different samples."""
    a = draw_samples(DISTS, {}, 50, seed=7)
    b = draw_samples(DISTS, {}, 50, seed=8)
    assert not np.array_equal(a.columns["payload"], b.columns["payload"])


def test_adding_a_parameter_leaves_the_others_unchanged() -> None:
    """Each parameter has its own stream: adding one does not move the others' values."""
    a = draw_samples(DISTS, {}, 20, seed=3)
    b = draw_samples({**DISTS, "friction_viscous": Uniform(1.0, 9.0)}, {}, 20, seed=3)
    np.testing.assert_array_equal(a.columns["payload"], b.columns["payload"])
    np.testing.assert_array_equal(a.columns["mass_scale"], b.columns["mass_scale"])


@pytest.mark.parametrize(
    "dist, low, high",
    [
        (Uniform(-1.0, 3.0), -1.0, 3.0),
        (LogUniform(0.1, 10.0), 0.1, 10.0),
        (Normal(0.0, 1.0, low=-0.5, high=0.25), -0.5, 0.25),
        (Normal(5.0, 2.0, low=4.9), 4.9, np.inf),
        (Constant(2.5), 2.5, 2.5),
    ],
)
def test_draws_stay_in_the_support(dist: Uniform, low: float, high: float) -> None:
    """Every value drawn lies within the distribution's support."""
    values = draw_samples({"payload": dist}, {}, 2000, seed=0).columns["payload"]
    assert values.min() >= low and values.max() <= high
    assert dist.support() == (low, high)


def test_truncated_normal_keeps_its_shape() -> None:
    """A lightly truncated normal has about the mean and spread of the normal."""
    values = draw_samples({"payload": Normal(1.0, 0.1, 0.0, 2.0)}, {}, 20000, seed=1).columns["payload"]
    assert abs(values.mean() - 1.0) < 0.005 and abs(values.std() - 0.1) < 0.005


def test_per_joint_parameters_get_one_column_per_joint() -> None:
    """A per-joint parameter draws independent columns name_1 … name_n."""
    table = draw_samples({"q0_offset": Normal(0.0, 0.01)}, {"q0_offset": 3}, 10, seed=0)
    assert list(table.columns) == ["q0_offset_1", "q0_offset_2", "q0_offset_3"]
    assert not np.array_equal(table.columns["q0_offset_1"], table.columns["q0_offset_2"])


@pytest.mark.parametrize("samples", [0, -1, 1.5, True])
def test_sample_count_must_be_positive(samples: object) -> None:
    """N <= 0 (or not a whole number) is refused."""
    with pytest.raises(InvalidParameterError, match="samples"):
        draw_samples(DISTS, {}, samples, seed=0)  # type: ignore[arg-type]


def test_a_sample_changes_the_scenario_and_initial_state() -> None:
    """Sample values land in the plant's fields, the noise levels and the q(0) offset."""
    base = get_scenario("tracking")
    values = {
        "payload": 1.5,
        "mass_scale": 0.9,
        "friction_viscous": 3.0,
        "friction_coulomb": 4.0,
        "disturbance_scale": 0.5,
        "q0_offset_2": 0.01,
        "noise_q": 1e-4,
    }
    inputs = apply_sample(base, values, 3)
    s = inputs.scenario
    assert s.mismatch.payload == 1.5 and s.mismatch.mass_scale == 0.9
    assert s.friction is not None and (s.friction.viscous, s.friction.coulomb) == (3.0, 4.0)
    assert s.disturbance is not None and s.disturbance.scale == 0.5
    assert inputs.q0_offset == (0.0, 0.01, 0.0) and inputs.noise_q == 1e-4
    assert base.mismatch.payload == 0.0  # the base scenario is unchanged


def test_an_unknown_sample_column_is_refused() -> None:
    """A column that is no parameter is named."""
    with pytest.raises(InvalidParameterError, match="bogus"):
        apply_sample(get_scenario("tracking"), {"bogus": 1.0}, 3)
