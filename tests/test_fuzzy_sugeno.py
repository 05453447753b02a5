"""Tests of afsmc.fuzzy.sugeno: weighted average and sum, first-order terms, center-average equivalence."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import InvalidParameterError
from afsmc.fuzzy import Linear, Rule, SugenoOutput, SugenoSystem, reaching_law, supervisor, uniform_partition

SEED = 9
X = uniform_partition("x", 0.0, 1.0, ("lo", "hi"))
Y = uniform_partition("y", -2.0, 2.0, ("neg", "zero", "pos"))


def _first_order(method: str = "wtaver") -> SugenoSystem:
    out = SugenoOutput("z", (-10.0, 10.0), {"flat": 1.5, "slope": Linear((2.0, -1.0), 0.5)})
    rules = [
        Rule({"x": "lo", "y": "neg"}, {"z": "flat"}),
        Rule({"x": "hi"}, {"z": "slope"}, weight=0.5),
        Rule({"y": "pos"}, {"z": "slope"}),
    ]
    return SugenoSystem("tsk", [X, Y], [out], rules, defuzzification=method)  # type: ignore[arg-type]


@pytest.mark.parametrize("factory", [reaching_law, supervisor], ids=["reaching", "supervisor"])
def test_zero_order_sugeno_equals_center_average(factory) -> None:  # type: ignore[no-untyped-def]
    """The paper's systems as zero-order Sugeno (wtaver, min) equal their center-average form."""
    grid = factory()
    sugeno = grid.to_sugeno()
    rng = np.random.default_rng(SEED)
    r = grid.x.high
    x, y = rng.uniform(-1.2 * r, 1.2 * r, (2, 400))
    scale = grid.output_range[1]
    np.testing.assert_allclose(sugeno(x, y), grid(x, y), rtol=0.0, atol=1e-12 * scale)
    scalar = [sugeno.evaluate_scalar(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)]
    np.testing.assert_allclose(scalar, grid(x, y), rtol=0.0, atol=1e-12 * scale)


def _expected(system: SugenoSystem, x: float, y: float, method: str) -> float:
    mx = dict(zip(X.terms, X.membership_scalar(x), strict=True))
    my = dict(zip(Y.terms, Y.membership_scalar(y), strict=True))
    w = [mx["lo"] * my["neg"], 0.5 * mx["hi"], my["pos"]]  # AND = prod, MATLAB's Sugeno default
    z = [1.5, 2.0 * x - y + 0.5, 2.0 * x - y + 0.5]
    num = sum(wi * zi for wi, zi in zip(w, z, strict=True))
    return num if method == "wtsum" else (num / sum(w) if sum(w) > 0 else 0.0)


@pytest.mark.parametrize("method", ["wtaver", "wtsum"])
def test_first_order_outputs_match_the_definition(method: str) -> None:
    """wtaver = Σ w z / Σ w and wtsum = Σ w z, with z = p·x + c for linear terms, batch and scalar."""
    system = _first_order(method)
    rng = np.random.default_rng(SEED)
    points = np.column_stack([rng.uniform(0.0, 1.0, 200), rng.uniform(-2.0, 2.0, 200)])
    expected = [_expected(system, x, y, method) for x, y in points.tolist()]
    np.testing.assert_allclose(system.evaluate(points)[:, 0], expected, atol=1e-12)
    np.testing.assert_allclose([system.evaluate_scalar(*p) for p in points.tolist()], expected, atol=1e-12)


def test_linear_term_needs_one_coefficient_per_input() -> None:
    """A linear term with the wrong number of coefficients raises, naming the term."""
    out = SugenoOutput("z", (0.0, 1.0), {"l": Linear((1.0,), 0.0)})
    with pytest.raises(InvalidParameterError, match=r"^z\.l must be 2 coefficients"):
        SugenoSystem("bad", [X, Y], [out], [Rule({"x": "lo"}, {"z": "l"})])


def test_sugeno_rejects_mamdani_methods() -> None:
    """Sugeno systems defuzzify by wtaver or wtsum only."""
    with pytest.raises(InvalidParameterError, match=r"^defuzzification must be 'wtaver' or 'wtsum'"):
        _first_order("centroid")


def test_output_terms_must_be_numbers_or_linear() -> None:
    """A Sugeno term that is neither a finite constant nor a Linear raises InvalidParameterError."""
    with pytest.raises(InvalidParameterError, match=r"^z\.bad must be a finite constant or a Linear"):
        SugenoOutput("z", (0.0, 1.0), {"bad": float("inf")})


def test_default_sugeno_operators_are_matlabs() -> None:
    """Without operators a Sugeno system uses MATLAB's defaults: AND prod, OR probor."""
    ops = _first_order().operators
    assert (ops.and_method, ops.or_method) == ("prod", "probor")
