"""Tests of afsmc.fuzzy.membership, variable and partition: shapes, checks at construction, coverage."""

from __future__ import annotations

import math

import numpy as np
import pytest
import skfuzzy as fuzz

from afsmc import InvalidParameterError, UnknownNameError
from afsmc.fuzzy import (
    MEMBERSHIP_TYPES,
    DifferenceSigmoid,
    Gaussian,
    Gaussian2,
    GeneralizedBell,
    LinearS,
    LinearZ,
    MembershipFunction,
    PiCurve,
    ProductSigmoid,
    SCurve,
    Sigmoid,
    Trapezoidal,
    Triangular,
    TriangularPartition,
    Variable,
    ZCurve,
    automf,
    membership_function,
    uniform_partition,
)

SEED = 11
X = np.random.default_rng(SEED).uniform(-3.0, 3.0, 2000)

SHAPES: list[tuple[MembershipFunction, object]] = [
    (Triangular(-1.0, 0.2, 1.5), lambda x: fuzz.trimf(x, [-1.0, 0.2, 1.5])),
    (Triangular(-1.0, -1.0, 0.5), lambda x: fuzz.trimf(x, [-1.0, -1.0, 0.5])),
    (Triangular(-0.5, 1.0, 1.0), lambda x: fuzz.trimf(x, [-0.5, 1.0, 1.0])),
    (Trapezoidal(-2.0, -0.5, 0.5, 2.0), lambda x: fuzz.trapmf(x, [-2.0, -0.5, 0.5, 2.0])),
    (Trapezoidal(-1.0, -1.0, 0.0, 2.0), lambda x: fuzz.trapmf(x, [-1.0, -1.0, 0.0, 2.0])),
    (Gaussian(0.7, 0.3), lambda x: fuzz.gaussmf(x, 0.3, 0.7)),
    (GeneralizedBell(0.8, 2.5, -0.4), lambda x: fuzz.gbellmf(x, 0.8, 2.5, -0.4)),
    (Sigmoid(3.0, 0.5), lambda x: fuzz.sigmf(x, 0.5, 3.0)),
    (Sigmoid(-2.0, -1.0), lambda x: fuzz.sigmf(x, -1.0, -2.0)),
    # scikit-fuzzy's sigmoids take (center, slope), MATLAB's (slope, center).
    (ProductSigmoid(4.0, -1.0, -3.0, 1.5), lambda x: fuzz.psigmf(x, -1.0, 4.0, 1.5, -3.0)),
    # scikit-fuzzy's dsigmf has no absolute value: equal slopes, c1 < c2 keep it positive.
    (DifferenceSigmoid(3.0, -1.0, 3.0, 1.0), lambda x: fuzz.dsigmf(x, -1.0, 3.0, 1.0, 3.0)),
    (Gaussian2(0.5, -1.0, 1.2, 0.5), lambda x: fuzz.gauss2mf(x, -1.0, 0.5, 0.5, 1.2)),
    (SCurve(-1.0, 2.0), lambda x: fuzz.smf(x, -1.0, 2.0)),
    (ZCurve(-2.0, 0.5), lambda x: fuzz.zmf(x, -2.0, 0.5)),
    (PiCurve(-2.5, -1.0, 0.5, 2.5), lambda x: fuzz.pimf(x, -2.5, -1.0, 0.5, 2.5)),
    (LinearZ(-1.0, 1.0), lambda x: fuzz.trapmf(x, [-9.0, -9.0, -1.0, 1.0])),
    (LinearS(-0.5, 2.0), lambda x: fuzz.trapmf(x, [-0.5, 2.0, 9.0, 9.0])),
]
IDS = [f"{mf.matlab_name}{mf.params}" for mf, _ in SHAPES]


@pytest.mark.parametrize(("mf", "reference"), SHAPES, ids=IDS)
def test_membership_matches_scikit_fuzzy(mf: MembershipFunction, reference) -> None:  # type: ignore[no-untyped-def]
    """Every shape equals scikit-fuzzy's function of the same MATLAB parameters, vertices included."""
    x = np.concatenate([X, [p for p in mf.params if math.isfinite(p)]])
    np.testing.assert_allclose(mf(x), reference(x), atol=1e-12)


@pytest.mark.parametrize(("mf", "reference"), SHAPES, ids=IDS)
def test_scalar_and_array_membership_agree(mf: MembershipFunction, reference) -> None:  # type: ignore[no-untyped-def]
    """The plain-Python path gives the array path's values at every point."""
    x = np.concatenate([X, [p for p in mf.params if math.isfinite(p)]])
    np.testing.assert_allclose([mf.scalar(v) for v in x.tolist()], mf(x), atol=1e-15)


@pytest.mark.parametrize(("mf", "reference"), SHAPES, ids=IDS)
def test_membership_function_from_matlab_name(mf: MembershipFunction, reference) -> None:  # type: ignore[no-untyped-def]
    """Building from the MATLAB type name and parameter vector gives the same function."""
    assert membership_function(mf.matlab_name, mf.params) == mf


def test_shoulders_stay_at_one_beyond_the_core() -> None:
    """trapmf with a = b = -inf or c = d = inf stays at 1 beyond its core, and is exact inside."""
    left, right = Trapezoidal(-math.inf, -math.inf, -0.5, 0.5), Trapezoidal(0.0, 1.0, math.inf, math.inf)
    np.testing.assert_array_equal(left(np.array([-1e9, -0.5, 0.0, 0.5, 2.0])), [1.0, 1.0, 0.5, 0.0, 0.0])
    np.testing.assert_array_equal(right(np.array([-1.0, 0.5, 1.0, 1e9])), [0.0, 0.5, 1.0, 1.0])
    assert left.scalar(-1e300) == 1.0 and right.scalar(1e300) == 1.0


def test_new_shapes_take_hand_derived_values() -> None:
    """smf is 1/8, 1/2, 7/8 at 1/4, 1/2, 3/4; gauss2mf with c1 > c2 peaks below 1; dsigmf is |.|."""
    s, z = SCurve(0.0, 4.0), ZCurve(0.0, 4.0)
    np.testing.assert_allclose(s(np.array([0.0, 1.0, 2.0, 3.0, 4.0])), [0.0, 0.125, 0.5, 0.875, 1.0])
    np.testing.assert_allclose(z(np.array([0.0, 1.0, 2.0, 3.0, 4.0])), [1.0, 0.875, 0.5, 0.125, 0.0])
    np.testing.assert_allclose(PiCurve(0.0, 4.0, 5.0, 9.0)(np.array([1.0, 4.5, 8.0])), [0.125, 1.0, 0.125])
    low = Gaussian2(1.0, 2.0, 1.0, 0.0)  # the product of exp(-(x-2)^2/2) and exp(-x^2/2), peak at 1
    assert low.scalar(1.0) == pytest.approx(math.exp(-1.0)) and low.center(-5.0, 5.0) == pytest.approx(1.0)
    # |1 / (1 + e^2) - 1 / (1 + e^-2)| = tanh(1): the absolute value of a negative difference.
    assert DifferenceSigmoid(2.0, 1.0, 2.0, -1.0).scalar(0.0) == pytest.approx(math.tanh(1.0))
    assert LinearZ(1.0, 3.0).scalar(2.5) == 0.25 and LinearS(1.0, 3.0).scalar(2.5) == 0.75


def test_new_shapes_centers_are_the_middle_of_their_highest_part() -> None:
    """center() of smf, zmf, pimf, linzmf, linsmf and gauss2mf is the middle of the part where they are 1."""
    assert SCurve(2.0, 6.0).center(0.0, 10.0) == 8.0 and ZCurve(2.0, 6.0).center(0.0, 10.0) == 1.0
    assert PiCurve(1.0, 3.0, 5.0, 9.0).center(0.0, 10.0) == 4.0
    assert LinearS(2.0, 6.0).center(0.0, 10.0) == 8.0 and LinearZ(2.0, 6.0).center(0.0, 10.0) == 1.0
    assert Gaussian2(1.0, 3.0, 1.0, 7.0).center(0.0, 10.0) == 5.0
    assert ProductSigmoid(5.0, 2.0, -5.0, 6.0).center(0.0, 8.0) == pytest.approx(4.0, abs=0.01)


def test_s_and_z_sets_can_leave_a_gap() -> None:
    """zmf [1 2] and smf [3 4] are 0 together on (2, 3): the coverage check finds the gap."""
    gap = Variable("x", (0.0, 5.0), {"near": ZCurve(1.0, 2.0), "far": SCurve(3.0, 4.0)})
    point = gap.uncovered_point()
    assert point is not None and 2.0 <= point <= 3.0
    closed = Variable("x", (0.0, 5.0), {"near": ZCurve(1.0, 3.5), "far": SCurve(3.0, 4.0)})
    assert closed.uncovered_point() is None


def test_smooth_functions_do_not_overflow() -> None:
    """Gaussian, bell and sigmoid stay in [0, 1] without warnings far from their centres."""
    x = np.array([-1e308, -1e6, 0.0, 1e6, 1e308])
    with np.errstate(all="raise"):
        for mf in (Gaussian(0.1, 0.0), GeneralizedBell(0.1, 4.0, 0.0), Sigmoid(50.0, 0.0)):
            values = mf(x)
            assert np.all((values >= 0.0) & (values <= 1.0))
            assert all(0.0 <= mf.scalar(v) <= 1.0 for v in x.tolist())


@pytest.mark.parametrize(
    ("kind", "params", "message"),
    [
        ("trimf", (0.0, -1.0, 1.0), r"^trimf must be finite, a <= b <= c, a < c; got \(0.0, -1.0, 1.0\)"),
        ("trimf", (1.0, 1.0, 1.0), r"^trimf must be finite, a <= b <= c, a < c"),
        ("trimf", (0.0, math.nan, 1.0), r"^trimf must be finite"),
        ("trapmf", (0.0, 2.0, 1.0, 3.0), r"^trapmf must be a <= b <= c <= d with a < d"),
        ("trapmf", (-math.inf, 0.0, 1.0, 2.0), r"^trapmf must be .* infinite only as a = b = -inf"),
        ("gaussmf", (0.0, 1.0), r"^gaussmf must be finite with sigma > 0; got \(0.0, 1.0\)"),
        ("gbellmf", (1.0, -2.0, 0.0), r"^gbellmf must be finite with a > 0 and b > 0"),
        ("sigmf", (0.0, 1.0), r"^sigmf must be finite with a != 0"),
        ("trimf", (0.0, 1.0), r"^trimf must be 3 parameters; got \(0.0, 1.0\)"),
        ("smf", (2.0, 2.0), r"^smf must be finite with a < b; got \(2.0, 2.0\)"),
        ("zmf", (3.0, 1.0), r"^zmf must be finite with a < b"),
        ("pimf", (0.0, 1.0, 3.0, 3.0), r"^pimf must be finite with a < b and c < d"),
        ("gauss2mf", (1.0, 0.0, 0.0, 1.0), r"^gauss2mf must be finite with sigmas > 0"),
        ("linzmf", (1.0, 0.0), r"^linzmf must be finite with a <= b"),
        ("dsigmf", (1.0, 0.0, math.inf, 1.0), r"^dsigmf must be finite"),
        ("psigmf", (math.nan, 0.0, 1.0, 1.0), r"^psigmf must be finite"),
    ],
)
def test_bad_parameters_raise_naming_the_type(kind: str, params: tuple[float, ...], message: str) -> None:
    """Parameters out of order, non-finite or miscounted raise InvalidParameterError naming the type."""
    with pytest.raises(InvalidParameterError, match=message) as info:
        membership_function(kind, params)
    assert info.value.field == kind


def test_unknown_type_lists_the_known_ones() -> None:
    """An unknown MATLAB type raises UnknownNameError listing the supported types."""
    with pytest.raises(
        UnknownNameError, match="unknown membership function type 'rampmf'; known: trimf"
    ) as info:
        membership_function("rampmf", (0.0, 1.0))
    assert info.value.known == tuple(MEMBERSHIP_TYPES)


def test_centers_are_the_middle_of_the_core_within_the_universe() -> None:
    """center() is the peak, the plateau's middle, or the universe's edge where the set keeps rising."""
    assert Triangular(0.0, 0.3, 1.0).center(0.0, 1.0) == 0.3
    assert Trapezoidal(0.0, 0.2, 0.6, 1.0).center(0.0, 1.0) == pytest.approx(0.4)
    assert Trapezoidal(0.5, 0.8, math.inf, math.inf).center(0.0, 1.0) == pytest.approx(0.9)
    assert Gaussian(1.0, 5.0).center(0.0, 1.0) == 1.0
    assert Sigmoid(2.0, 0.5).center(0.0, 1.0) == 1.0 and Sigmoid(-2.0, 0.5).center(0.0, 1.0) == 0.0


@pytest.mark.parametrize("terms", [3, 5, 7, ("a", "b", "c", "d")])
def test_uniform_partition_is_a_partition_of_unity(terms: int | tuple[str, ...]) -> None:
    """Uniform triangles sum to one everywhere on the universe, and their peaks are evenly spaced."""
    var = uniform_partition("x", -2.0, 3.0, terms)
    x = np.linspace(-2.0, 3.0, 1001)
    np.testing.assert_allclose(var.membership(x).sum(axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(var.centers, np.linspace(-2.0, 3.0, len(var)), atol=1e-15)


def test_uniform_gaussians_cross_at_one_half() -> None:
    """Neighbouring Gaussians of a uniform partition cross at membership 0.5."""
    var = uniform_partition("x", 0.0, 1.0, 5, shape="gaussian")
    midpoints = np.linspace(0.0, 1.0, 5)[:-1] + 0.125
    mu = var.membership(midpoints)
    for k in range(4):
        assert mu[k, k] == pytest.approx(0.5) and mu[k, k + 1] == pytest.approx(0.5)


def test_uniform_partition_default_names_are_matlabs() -> None:
    """A count of terms gives MATLAB's default names mf1 ... mfN."""
    assert uniform_partition("x", 0.0, 1.0, 3).terms == ("mf1", "mf2", "mf3")


@pytest.mark.parametrize(
    ("style", "count", "names"),
    [
        ("signed", 7, ("NB", "NM", "NS", "Z", "PS", "PM", "PB")),
        ("quality", 3, ("poor", "average", "good")),
        ("quant", 5, ("lower", "low", "average", "high", "higher")),
    ],
)
def test_automf_names(style: str, count: int, names: tuple[str, ...]) -> None:
    """automf names its sets like scikit-fuzzy (quality, quant) or the paper (signed)."""
    assert automf("x", 0.0, 1.0, count, style).terms == names  # type: ignore[arg-type]


def test_automf_rejects_other_counts() -> None:
    """automf supports 3, 5 or 7 sets and says so."""
    with pytest.raises(InvalidParameterError, match=r"^count must be 3, 5 or 7; got 4"):
        automf("x", 0.0, 1.0, 4)


def test_triangular_partition_converts_to_the_same_variable() -> None:
    """TriangularPartition.to_variable has the same memberships on the universe."""
    part = TriangularPartition("s", -1.0, 1.0, ("N", "Z", "P"))
    x = np.linspace(-1.0, 1.0, 301)
    np.testing.assert_allclose(part.to_variable().membership(x), part.membership(x), atol=1e-15)


@pytest.mark.parametrize(
    ("universe", "expected"), [((1.0, 0.0), "low < high"), ((0.0, math.inf), "low < high")]
)
def test_bad_universe_raises(universe: tuple[float, float], expected: str) -> None:
    """A reversed, empty or infinite universe raises InvalidParameterError naming <variable>.universe."""
    with pytest.raises(InvalidParameterError, match=rf"^x\.universe must be .*{expected}"):
        Variable("x", universe, {"a": Triangular(0.0, 0.5, 1.0)})


def test_variable_without_terms_has_no_memberships() -> None:
    """A variable may have no sets (MATLAB's NumMFs = 0): its memberships have no columns."""
    var = Variable("x", (0.0, 1.0), {})
    assert len(var) == 0 and var.membership(np.zeros((4, 3))).shape == (4, 3, 0)
    assert var.uncovered_point() == 0.0


def test_unknown_term_lists_the_terms() -> None:
    """Looking up a term that does not exist raises UnknownNameError listing the terms."""
    var = uniform_partition("e", -1.0, 1.0, ("N", "Z", "P"))
    with pytest.raises(UnknownNameError, match=r"unknown term of e 'Q'; known: N, Z, P"):
        var["Q"]


def test_coverage_finds_the_gap_between_sets() -> None:
    """uncovered_point returns a point where every set is 0, and None for covering sets."""
    gap = Variable("x", (0.0, 1.0), {"a": Triangular(0.0, 0.0, 0.4), "b": Triangular(0.5, 1.0, 1.0)})
    point = gap.uncovered_point()
    assert point is not None and 0.4 <= point <= 0.5 and gap.membership(np.array([point])).max() == 0.0
    touching = Variable("x", (0.0, 1.0), {"a": Triangular(0.0, 0.0, 0.5), "b": Triangular(0.5, 1.0, 1.0)})
    assert touching.uncovered_point() == 0.5
    assert uniform_partition("x", 0.0, 1.0, 4).uncovered_point() is None
    smooth = Variable("x", (0.0, 100.0), {"a": Gaussian(0.1, 0.0)})
    assert smooth.uncovered_point() is None


def test_variables_are_values() -> None:
    """Two variables built alike are equal and hash alike."""
    a, b = uniform_partition("x", 0.0, 1.0, 3), uniform_partition("x", 0.0, 1.0, 3)
    assert a == b and hash(a) == hash(b) and a != uniform_partition("x", 0.0, 2.0, 3)
