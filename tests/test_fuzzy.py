"""Tests of afsmc.fuzzy: the paper's two rule tables and the Mamdani engine that evaluates them."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from afsmc import GainSupervisor, InvalidParameterError, UnknownNameError
from afsmc.fuzzy import (
    GAIN_TERMS,
    PAPER_SYSTEMS,
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    SUPERVISOR_TABLE,
    FuzzySystem,
    RuleTable,
    TriangularPartition,
    paper_system,
    reaching_law,
    supervisor,
)

SEED = 7
CELLS = list(itertools.product(range(7), range(7)))


@pytest.mark.parametrize(("i", "j"), CELLS)
def test_reaching_law_table_cell(i: int, j: int) -> None:
    """Table 1, row ṡ = i, column s = j, is term clamp(i + j − 3, 0, 6)."""
    assert REACHING_LAW_TABLE.labels[i][j] == SIGNED_TERMS[min(max(i + j - 3, 0), 6)]


@pytest.mark.parametrize(("i", "j"), CELLS)
def test_supervisor_table_cell(i: int, j: int) -> None:
    """Table 2, row ė = i, column e = j, is term 3 + |j − 3| − |i − 3|."""
    assert SUPERVISOR_TABLE.labels[i][j] == GAIN_TERMS[3 + abs(j - 3) - abs(i - 3)]


def test_paper_examples_of_the_tables() -> None:
    """The notes' examples: (PS, NM) → NS, (PB, PB) → PB, (Z, Z) → M, (PB, Z) → VVB, (Z, NB) → VVS."""
    idx = SIGNED_TERMS.index
    assert REACHING_LAW_TABLE.label(idx("PS"), idx("NM")) == "NS"
    assert REACHING_LAW_TABLE.label(idx("PB"), idx("PB")) == "PB"
    assert SUPERVISOR_TABLE.label(idx("Z"), idx("Z")) == "M"
    assert SUPERVISOR_TABLE.label(idx("PB"), idx("Z")) == "VVB"
    assert SUPERVISOR_TABLE.label(idx("Z"), idx("NB")) == "VVS"


@pytest.mark.parametrize("factory", [reaching_law, supervisor], ids=["reaching", "supervisor"])
def test_output_at_grid_points_is_rule_consequent(factory) -> None:  # type: ignore[no-untyped-def]
    """At the centres of an x term and a y term, the output is the centre of that rule's consequent."""
    system = factory()
    for i, j in CELLS:
        label = system.rules.labels[i][j]
        expected = system.output.centers[system.output.terms.index(label)]
        out = system(system.x.centers[j], system.y.centers[i])
        assert out == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_supervisor_output_centres_are_uniform() -> None:
    """The supervisor's consequents VVS..VVB are centred uniformly on [4000, 7500] N·m."""
    np.testing.assert_allclose(supervisor().output.centers, 4000.0 + 3500.0 * np.arange(7) / 6.0, rtol=1e-15)


def test_reaching_law_is_odd() -> None:
    """FSMC(−s, −ṡ) = −FSMC(s, ṡ) on a random grid covering and exceeding the universe."""
    rng = np.random.default_rng(SEED)
    x, y = rng.uniform(-1.5, 1.5, (2, 500))
    system = reaching_law()
    np.testing.assert_allclose(system(-x, -y), -system(x, y), atol=1e-12)


def test_supervisor_is_even_in_e() -> None:
    """SUP(−e, ė) = SUP(e, ė): the gain depends on |e| only."""
    rng = np.random.default_rng(SEED)
    e, de = rng.uniform(-0.015, 0.015, (2, 500))
    system = supervisor()
    np.testing.assert_allclose(system(-e, de), system(e, de), rtol=1e-12)


def test_supervisor_is_even_in_e_dot() -> None:
    """SUP(e, −ė) = SUP(e, ė): the gain depends on |ė| only."""
    rng = np.random.default_rng(SEED + 1)
    e, de = rng.uniform(-0.015, 0.015, (2, 500))
    system = supervisor()
    np.testing.assert_allclose(system(e, -de), system(e, de), rtol=1e-12)


def test_supervisor_output_within_gain_range() -> None:
    """K_f stays within [4000, 7500] N·m for any input, including far outside the universe."""
    rng = np.random.default_rng(SEED)
    e = np.concatenate([rng.uniform(-0.02, 0.02, 1000), rng.normal(0.0, 1e3, 200), [1e12, -1e12]])
    de = np.concatenate([rng.uniform(-0.02, 0.02, 1000), rng.normal(0.0, 1e3, 200), [-1e12, 0.0]])
    gains = GainSupervisor(0.01, 0.01, (4000.0, 7500.0), e.size)(0.0, e, de)
    assert np.all(gains >= 4000.0 - 1e-9)
    assert np.all(gains <= 7500.0 + 1e-9)


@pytest.mark.parametrize("factory", [reaching_law, supervisor], ids=["reaching", "supervisor"])
def test_inputs_beyond_universe_are_clamped(factory) -> None:  # type: ignore[no-untyped-def]
    """An input beyond its universe gives the same output as the nearest edge."""
    system = factory()
    rng = np.random.default_rng(SEED)
    lo_x, hi_x, lo_y, hi_y = system.x.low, system.x.high, system.y.low, system.y.high
    span = hi_x - lo_x
    inner = rng.uniform(lo_y, hi_y, 50)
    far = rng.uniform(0.01, 10.0, 50) * span
    np.testing.assert_allclose(system(hi_x + far, inner), system(np.full(50, hi_x), inner), rtol=1e-12)
    np.testing.assert_allclose(system(lo_x - far, inner), system(np.full(50, lo_x), inner), rtol=1e-12)
    inner_x = rng.uniform(lo_x, hi_x, 50)
    np.testing.assert_allclose(system(inner_x, hi_y + far), system(inner_x, np.full(50, hi_y)), rtol=1e-12)
    np.testing.assert_allclose(system(inner_x, lo_y - far), system(inner_x, np.full(50, lo_y)), rtol=1e-12)


def reference_mamdani(system: FuzzySystem, x: float, y: float) -> float:
    """Straightforward evaluation: all 49 rules, min of triangular memberships, center average."""

    def memberships(value: float, low: float, high: float, size: int) -> list[float]:
        width = (high - low) / (size - 1)
        value = min(max(value, low), high)
        return [max(0.0, 1.0 - abs(value - (low + k * width)) / width) for k in range(size)]

    out = system.output
    out_centres = {
        term: out.low + k * (out.high - out.low) / (out.size - 1) for k, term in enumerate(out.terms)
    }
    mu_x = memberships(x, system.x.low, system.x.high, system.x.size)
    mu_y = memberships(y, system.y.low, system.y.high, system.y.size)
    num = den = 0.0
    for i in range(system.y.size):
        for j in range(system.x.size):
            w = min(mu_x[j], mu_y[i])
            num += w * out_centres[system.rules.labels[i][j]]
            den += w
    return num / den


@pytest.mark.parametrize("factory", [reaching_law, supervisor], ids=["reaching", "supervisor"])
def test_center_average_matches_reference(factory) -> None:  # type: ignore[no-untyped-def]
    """The engine equals a naive 49-rule Mamdani evaluation to 1e-12 (relative to the output range)."""
    system = factory()
    rng = np.random.default_rng(SEED)
    margin = 0.2 * (system.x.high - system.x.low)
    x = rng.uniform(system.x.low - margin, system.x.high + margin, 300)
    y = rng.uniform(system.y.low - margin, system.y.high + margin, 300)
    fast = system(x, y)
    scale = max(abs(system.output.low), abs(system.output.high))
    for k in range(x.size):
        assert fast[k] == pytest.approx(reference_mamdani(system, x[k], y[k]), abs=1e-12 * scale)


def test_scalar_and_array_evaluation_agree() -> None:
    """Evaluating point by point gives the same values as evaluating the whole array (any shape)."""
    system = reaching_law()
    rng = np.random.default_rng(SEED)
    x, y = rng.uniform(-1.2, 1.2, (2, 4, 5))
    grid = system(x, y)
    assert grid.shape == (4, 5)
    for idx in np.ndindex(x.shape):
        assert float(system(float(x[idx]), float(y[idx]))) == grid[idx]


def test_membership_is_a_partition_of_unity() -> None:
    """Memberships lie in [0, 1], sum to one, and at most two are non-zero at any point."""
    part = TriangularPartition("s", -1.0, 1.0, SIGNED_TERMS)
    x = np.random.default_rng(SEED).uniform(-2.0, 2.0, 1000)
    mu = part.membership(x)
    assert mu.shape == (1000, 7)
    assert np.all((mu >= 0.0) & (mu <= 1.0))
    np.testing.assert_allclose(mu.sum(axis=1), 1.0, atol=1e-12)
    assert np.all((mu > 0.0).sum(axis=1) <= 2)


@pytest.mark.parametrize(("low", "high"), [(1.0, -1.0), (0.5, 0.5), (-np.inf, 1.0), (0.0, np.nan)])
def test_bad_universe_raises(low: float, high: float) -> None:
    """A universe with low >= high or a non-finite edge raises InvalidParameterError naming the variable."""
    with pytest.raises(InvalidParameterError, match=r"^s\.universe must be") as info:
        TriangularPartition("s", low, high, SIGNED_TERMS)
    assert info.value.field == "s.universe"


def test_duplicate_terms_raise() -> None:
    """Repeated term labels raise InvalidParameterError naming the variable's terms."""
    with pytest.raises(InvalidParameterError, match=r"^e\.terms must be distinct labels") as info:
        TriangularPartition("e", -1.0, 1.0, ("NB", "Z", "Z", "PB"))
    assert info.value.field == "e.terms"


def test_single_term_raises() -> None:
    """A partition of fewer than two terms raises InvalidParameterError naming the variable's terms."""
    with pytest.raises(InvalidParameterError, match=r"^e\.terms must be at least two labels"):
        TriangularPartition("e", -1.0, 1.0, ("Z",))


def test_unknown_term_lookup_lists_terms() -> None:
    """index() of a label that is not a term raises UnknownNameError listing the terms."""
    part = TriangularPartition("s", -1.0, 1.0, SIGNED_TERMS)
    with pytest.raises(UnknownNameError, match="unknown term of s 'PX'; known: NB, NM") as info:
        part.index("PX")
    assert info.value.known == SIGNED_TERMS


def _system_with(rules: RuleTable) -> FuzzySystem:
    """A reaching-law-shaped system with the given rule table."""
    signed = TriangularPartition("s", -1.0, 1.0, SIGNED_TERMS)
    rate = TriangularPartition("s_dot", -1.0, 1.0, SIGNED_TERMS)
    out = TriangularPartition("u_f", -1.0, 1.0, SIGNED_TERMS)
    return FuzzySystem(name="test", x=signed, y=rate, output=out, rules=rules)


def test_rule_table_with_unknown_term_raises() -> None:
    """A rule whose consequent is not an output term raises UnknownNameError naming the output variable."""
    labels = [list(row) for row in REACHING_LAW_TABLE.labels]
    labels[2][5] = "HUGE"
    with pytest.raises(UnknownNameError, match="unknown term of u_f 'HUGE'") as info:
        _system_with(RuleTable(tuple(tuple(row) for row in labels)))
    assert info.value.field == "term of u_f"


@pytest.mark.parametrize(
    "labels",
    [
        REACHING_LAW_TABLE.labels[:6],
        tuple(row[:6] for row in REACHING_LAW_TABLE.labels),
        (*REACHING_LAW_TABLE.labels[:6], REACHING_LAW_TABLE.labels[6][:5]),
        (),
    ],
    ids=["six-rows", "six-columns", "ragged", "empty"],
)
def test_rule_table_of_wrong_shape_raises(labels: tuple[tuple[str, ...], ...]) -> None:
    """A rule table whose shape does not match the inputs' terms raises InvalidParameterError naming it."""
    with pytest.raises(
        InvalidParameterError, match=r"^rule table must be 7 rows \(s_dot\) x 7 columns \(s\)"
    ):
        _system_with(RuleTable(labels))


def test_paper_systems_by_name() -> None:
    """paper_system(name) builds the reaching law or the supervisor; another name lists the two."""
    assert list(PAPER_SYSTEMS) == ["reaching", "supervisor"]
    assert paper_system("reaching") == reaching_law() and paper_system("supervisor") == supervisor()
    with pytest.raises(
        UnknownNameError, match=r"unknown paper's fuzzy system 'tipper'; known: reaching, supervisor"
    ):
        paper_system("tipper")


def test_supervisor_rate_range_scales_only_the_rate_axis() -> None:
    """With rate_range r, K_f(e, ė) equals the paper's K_f(e, ė · 0.01 / r): only the ė universe changes."""
    wide = supervisor(rate_range=0.5)
    assert (wide.x.low, wide.x.high) == (-0.01, 0.01) and (wide.y.low, wide.y.high) == (-0.5, 0.5)
    rng = np.random.default_rng(3)
    e, rate = rng.uniform(-0.012, 0.012, 200), rng.uniform(-0.6, 0.6, 200)
    np.testing.assert_allclose(wide(e, rate), supervisor()(e, rate * 0.01 / 0.5), rtol=1e-12)
    assert supervisor(0.02, 4000.0, 7500.0) == supervisor(0.02, rate_range=0.02)  # positional arguments kept
    with pytest.raises(InvalidParameterError, match=r"^e_dot\.universe must be an interval with low < high"):
        supervisor(rate_range=0.0)
