"""Tests of afsmc.fuzzy.explain and plotting.explanation: which rules fired, how strongly, and the value."""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterator
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

from afsmc import InvalidParameterError
from afsmc.fuzzy import NoRuleFiredWarning, SugenoSystem, read_fis, supervisor
from afsmc.fuzzy.plotting import plot_explanation

matplotlib.use("Agg")
LAYOUTS = Path(__file__).parent / "data" / "layouts"
#: The supervisor's output centres, VVS ... VVB, 4000 to 7500 N·m in six equal steps.
CENTER = {t: 4000.0 + 3500.0 * k / 6 for k, t in enumerate(("VVS", "VS", "S", "M", "B", "VB", "VVB"))}


@pytest.fixture(autouse=True)
def _close_figures() -> Iterator[None]:
    """No test leaves pyplot figures open."""
    yield
    plt.close("all")


def test_supervisor_decision_is_explained_as_derived_by_hand() -> None:
    """At e = 0.004, ė = -0.002: e is PS 0.8 / PM 0.2, ė NS 0.6 / Z 0.4, four rules fire, K_f = 8633.3/1.4."""
    explanation = supervisor().explain([0.004, -0.002])
    (e, degrees_e), (e_dot, degrees_rate) = explanation.memberships
    assert (e, e_dot) == ("e", "e_dot")
    assert [t for t, _ in degrees_e] == ["PS", "PM"] and [t for t, _ in degrees_rate] == ["NS", "Z"]
    np.testing.assert_allclose([m for _, m in degrees_e] + [m for _, m in degrees_rate], [0.8, 0.2, 0.6, 0.4])
    fired = {(dict(f.rule.antecedent)["e"], dict(f.rule.antecedent)["e_dot"]): f for f in explanation.fired}
    # Table 2: row NS is (VB B M S M B VB), row Z is (VVB VB B M B VB VVB); columns PS, PM are the 5th, 6th.
    expected = {
        ("PS", "NS"): ("M", 0.6),
        ("PS", "Z"): ("B", 0.4),
        ("PM", "NS"): ("B", 0.2),
        ("PM", "Z"): ("VB", 0.2),
    }
    assert set(fired) == set(expected)
    for key, (term, strength) in expected.items():
        assert dict(fired[key].rule.consequent) == {"K_f": term} and fired[key].strength == pytest.approx(
            strength
        )
    out = explanation.outputs[0]
    assert [(s.term, s.negated) for s in out.sets] == [("M", False), ("B", False), ("VB", False)]
    np.testing.assert_allclose([s.height for s in out.sets], [0.6, 0.4, 0.2])
    by_hand = (0.6 * CENTER["M"] + 0.6 * CENTER["B"] + 0.2 * CENTER["VB"]) / 1.4
    assert out.method == "center-average" and out.value == pytest.approx(by_hand, rel=1e-12)
    assert out.value == pytest.approx(supervisor()(0.004, -0.002), rel=1e-12)


def test_explanation_prints_rules_heights_and_value() -> None:
    """The printed report lists the memberships, each fired rule with its number, heights and the value."""
    system = supervisor()
    text = str(system.explain([0.004, -0.002]))
    assert text.splitlines()[0] == "supervisor (mamdani) at e = 0.004, e_dot = -0.002"
    assert "  e: PS 0.8, PM 0.2" in text and "  e_dot: NS 0.6, Z 0.4" in text
    number = 1 + next(
        k for k, r in enumerate(system.to_mamdani().rules) if dict(r.antecedent) == {"e": "PS", "e_dot": "NS"}
    )
    assert f"  {number:>3}  0.6      IF e IS PS AND e_dot IS NS THEN K_f IS M (1)" in text
    assert "  M: height 0.6 (rules " in text and text.endswith("  K_f = 6166.67 (center-average)")


def test_gap_decision_says_no_rule_fired() -> None:
    """In the gap of a file (quality 5), no rule fires: the report says so and the value is the default 10."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        explanation = read_fis(LAYOUTS / "gap_service.fis").explain([5.0, 2.0])
    assert [type(w.message) for w in caught] == [NoRuleFiredWarning]
    assert (
        explanation.fired == () and not explanation.outputs[0].fired and explanation.outputs[0].value == 10.0
    )
    text = str(explanation)
    assert "  quality: none (no set covers this value)" in text and "no rule fired\n" in text
    assert text.endswith("tip = 10 (centroid): no rule fired, so the output is its default")


def test_centroid_is_the_centroid_of_the_drawn_aggregate() -> None:
    """The aggregated set kept for display has its centroid, by quadrature, at the reported value."""
    explanation = supervisor().to_mamdani("centroid").explain([0.0063, 0.0021])
    out = explanation.outputs[0]
    assert out.z is not None and out.mu is not None
    centroid = np.trapezoid(out.z * out.mu, out.z) / np.trapezoid(out.mu, out.z)
    assert out.value == pytest.approx(centroid, abs=1e-3 * 3500.0)


def test_sugeno_decision_lists_each_rules_value() -> None:
    """A Sugeno explanation gives each fired rule's z_l; here the value is -101/46, derived by hand."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        system = read_fis(LAYOUTS / "empty_inputs_sugeno.fis")
    assert isinstance(system, SugenoSystem)
    # load 3: light = zmf = 1 - 2 (1/3)^2 = 7/9, medium = smf(3; 2, 4) = 1/2, heavy = 0; position 0.5.
    explanation = system.explain([0.5, 0.0, 3.0])
    assert [(f.index, f.values) for f in explanation.fired] == [(0, (-2.0,)), (1, (-2.5,))]
    np.testing.assert_allclose([f.strength for f in explanation.fired], [7 / 9, 0.5])
    assert explanation.outputs[0].value == pytest.approx(-101 / 46, rel=1e-12)
    assert "z = -2.5" in str(explanation)


def test_nan_input_is_refused() -> None:
    """Explaining at NaN raises InvalidParameterError instead of printing a NaN decision."""
    with pytest.raises(InvalidParameterError, match=r"^inputs must be numbers, not NaN"):
        supervisor().explain([math.nan, 0.0])


def test_plot_marks_the_value_on_the_aggregated_set() -> None:
    """plot_explanation fills the aggregated set and draws a vertical line at the value, labelled."""
    explanation = supervisor().to_mamdani("centroid").explain([0.004, -0.002])
    fig = plot_explanation(explanation)
    ax = fig.axes[0]
    value = explanation.outputs[0].value
    lines = [line for line in ax.lines if np.allclose(line.get_xdata(), value)]
    assert len(lines) == 1 and lines[0].get_label() == f"centroid = {value:.4g}"
    assert len(ax.collections) == 1 and ax.get_xlabel() == "K_f"


def test_plot_of_a_sugeno_decision_draws_one_stem_per_rule() -> None:
    """A Sugeno decision is drawn as a stem per fired rule at z_l, w_l high."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        explanation = read_fis(LAYOUTS / "empty_inputs_sugeno.fis").explain([0.5, 0.0, 3.0])
    ax = plot_explanation(explanation).axes[0]
    segments = [seg for c in ax.collections for seg in c.get_segments()]
    stems = sorted((s[0][0], s[1][1]) for s in segments)
    np.testing.assert_allclose(stems, [(-2.5, 0.5), (-2.0, 7 / 9)])
    with pytest.raises(InvalidParameterError, match=r"^output must be an output index below 1"):
        plot_explanation(explanation, output=1)
