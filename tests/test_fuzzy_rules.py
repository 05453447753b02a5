"""Tests of afsmc.fuzzy.rules and operators: checks at construction and firing strengths."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from afsmc import InvalidParameterError, UnknownNameError
from afsmc.fuzzy import (
    REACHING_LAW_TABLE,
    SIGNED_TERMS,
    MamdaniSystem,
    Operators,
    Rule,
    RuleBase,
    Triangular,
    Variable,
    uniform_partition,
)

SEED = 5
A = uniform_partition("a", 0.0, 1.0, ("lo", "mid", "hi"))
B = uniform_partition("b", -1.0, 1.0, ("neg", "pos"))
C = uniform_partition("c", 0.0, 10.0, ("small", "large"))
OUT = uniform_partition("z", 0.0, 1.0, ("low", "high"))


def _system(rules: list[Rule], inputs: tuple[Variable, ...] = (A, B)) -> MamdaniSystem:
    return MamdaniSystem("t", inputs, [OUT], rules)


def test_rule_needs_a_condition_and_a_consequent() -> None:
    """A rule without conditions or without consequents raises InvalidParameterError."""
    with pytest.raises(InvalidParameterError, match=r"^rule\.antecedent must be at least one condition"):
        Rule({}, {"z": "low"})
    with pytest.raises(InvalidParameterError, match=r"^rule\.consequent must be at least one output term"):
        Rule({"a": "lo"}, {})


@pytest.mark.parametrize("weight", [-0.1, 1.5, float("nan")])
def test_rule_weight_must_be_in_unit_interval(weight: float) -> None:
    """A weight outside [0, 1] raises InvalidParameterError naming rule.weight."""
    with pytest.raises(InvalidParameterError, match=r"^rule\.weight must be a number in \[0, 1\]"):
        Rule({"a": "lo"}, {"z": "low"}, weight=weight)


def test_rule_connective_and_negation_are_checked() -> None:
    """An unknown connective, or negating a variable the rule does not test, raises."""
    with pytest.raises(InvalidParameterError, match=r"^rule\.connective must be 'and' or 'or'"):
        Rule({"a": "lo"}, {"z": "low"}, connective="xor")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match=r"^rule\.negated must be variables of the antecedent"):
        Rule({"a": "lo"}, {"z": "low"}, negated=["b"])


def test_unknown_input_variable_names_the_rule() -> None:
    """A rule on a variable that is not an input raises UnknownNameError naming rules[k] and the inputs."""
    rules = [Rule({"a": "lo"}, {"z": "low"}), Rule({"speed": "lo"}, {"z": "low"})]
    with pytest.raises(UnknownNameError, match=r"unknown rules\[1\]: input variable 'speed'; known: a, b"):
        _system(rules)


def test_unknown_term_names_the_rule_and_lists_terms() -> None:
    """A rule naming an unknown term raises UnknownNameError naming rules[k], the variable and its terms."""
    rules = [Rule({"a": "lo", "b": "zero"}, {"z": "low"})]
    with pytest.raises(UnknownNameError, match=r"unknown rules\[0\]: term of b 'zero'; known: neg, pos"):
        _system(rules)
    with pytest.raises(UnknownNameError, match=r"unknown rules\[0\]: term of z 'huge'; known: low, high"):
        _system([Rule({"a": "lo"}, {"z": "huge"})])


def test_unknown_output_variable_names_the_rule() -> None:
    """A consequent on a variable that is not an output raises UnknownNameError."""
    with pytest.raises(UnknownNameError, match=r"unknown rules\[0\]: output variable 'a'; known: z"):
        _system([Rule({"a": "lo"}, {"a": "lo"})])


def test_duplicate_rule_names_both_rules() -> None:
    """Two rules with the same conditions and consequent (any weight) raise, naming both."""
    rules = [
        Rule({"a": "lo", "b": "neg"}, {"z": "low"}),
        Rule({"b": "pos"}, {"z": "high"}),
        Rule({"b": "neg", "a": "lo"}, {"z": "low"}, weight=0.5),
    ]
    with pytest.raises(InvalidParameterError, match=r"^rules\[2\] must be distinct from rules\[0\]"):
        _system(rules)


def test_rules_differing_in_connective_or_negation_are_distinct() -> None:
    """The same terms joined by OR, or with a negation, make a different rule."""
    rules = [
        Rule({"a": "lo", "b": "neg"}, {"z": "low"}),
        Rule({"a": "lo", "b": "neg"}, {"z": "low"}, connective="or"),
        Rule({"a": "lo", "b": "neg"}, {"z": "low"}, negated=["b"]),
    ]
    assert len(_system(rules).rules) == 3


def test_empty_rule_base_raises() -> None:
    """A system needs at least one rule."""
    with pytest.raises(InvalidParameterError, match=r"^rules must be at least one rule"):
        _system([])


def test_uncovered_input_universe_raises() -> None:
    """An input whose sets leave a gap in its universe raises, naming the variable and the gap."""
    holey = Variable("h", (0.0, 1.0), {"l": Triangular(0.0, 0.0, 0.3), "r": Triangular(0.6, 1.0, 1.0)})
    with pytest.raises(InvalidParameterError, match=r"^h\.terms must be sets covering the universe \[0, 1\]"):
        _system([Rule({"h": "l"}, {"z": "low"})], inputs=(holey,))


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("and_method", "avg", r"^and_method must be 'min' or 'prod'"),
        ("or_method", "sum", r"^or_method must be 'max' or 'probor'"),
        ("implication", "max", r"^implication must be 'min' or 'prod'"),
        ("aggregation", "bounded_sum", r"^aggregation must be 'max' or 'sum' or 'probor'"),
    ],
)
def test_unknown_operator_raises(field: str, value: str, message: str) -> None:
    """An operator outside MATLAB's supported set raises InvalidParameterError naming it."""
    with pytest.raises(InvalidParameterError, match=message):
        Operators(**{field: value})  # type: ignore[arg-type]


def _naive_strength(
    rule: Rule, values: dict[str, float], variables: dict[str, Variable], ops: Operators
) -> float:
    """One rule's strength by the textbook definition, term by term."""
    grades = []
    for name, term in rule.antecedent:
        mu = float(variables[name][term](np.array(values[name])))
        grades.append(1.0 - mu if name in rule.negated else mu)
    if rule.connective == "and":
        w = min(grades) if ops.and_method == "min" else float(np.prod(grades))
    else:
        w = max(grades) if ops.or_method == "max" else 1.0 - float(np.prod([1.0 - g for g in grades]))
    return w * rule.weight


@pytest.mark.parametrize(
    ("and_method", "or_method"), list(itertools.product(["min", "prod"], ["max", "probor"]))
)
def test_firing_strengths_match_the_definition(and_method: str, or_method: str) -> None:
    """Array and scalar firing equal a rule-by-rule evaluation, for AND/OR, NOT, don't-care and weights."""
    ops = Operators(and_method, or_method)  # type: ignore[arg-type]
    rules = [
        Rule({"a": "lo", "b": "neg", "c": "small"}, {"z": "low"}),
        Rule({"a": "mid", "b": "pos", "c": "large"}, {"z": "high"}, weight=0.7),
        Rule({"a": "hi", "c": "small"}, {"z": "high"}, connective="or"),
        Rule({"a": "mid", "b": "neg"}, {"z": "low"}, negated=["b"], weight=0.4),
        Rule({"b": "pos"}, {"z": "high"}),
        Rule({"a": "lo", "b": "pos", "c": "large"}, {"z": "low"}, connective="or", negated=["a"]),
    ]
    variables = {v.name: v for v in (A, B, C)}
    base = RuleBase([A, B, C], [("z", OUT.terms)], rules, ops)
    rng = np.random.default_rng(SEED)
    points = np.column_stack([rng.uniform(0, 1, 200), rng.uniform(-1, 1, 200), rng.uniform(0, 10, 200)])
    batch = base.firing([v.membership(points[:, i]) for i, v in enumerate((A, B, C))])
    for k, p in enumerate(points):
        values = dict(zip("abc", p.tolist(), strict=True))
        expected = [_naive_strength(r, values, variables, ops) for r in rules]
        np.testing.assert_allclose(batch[k], expected, atol=1e-15)
        sparse = dict(base.firing_scalar([v.membership_scalar(values[v.name]) for v in (A, B, C)]))
        np.testing.assert_allclose([sparse.get(r, 0.0) for r in range(len(rules))], expected, atol=1e-15)


def test_scalar_firing_lists_only_the_rules_that_fire() -> None:
    """With the paper's table, at most 4 of the 49 rules fire at any point, and those are listed."""
    s = uniform_partition("s", -1.0, 1.0, SIGNED_TERMS)
    ds = uniform_partition("s_dot", -1.0, 1.0, SIGNED_TERMS)
    rules = REACHING_LAW_TABLE.to_rules("s", "s_dot", "u_f", SIGNED_TERMS, SIGNED_TERMS)
    base = RuleBase([s, ds], [("u_f", SIGNED_TERMS)], rules, Operators())
    rng = np.random.default_rng(SEED)
    for x, y in rng.uniform(-1, 1, (300, 2)).tolist():
        fired = base.firing_scalar([s.membership_scalar(x), ds.membership_scalar(y)])
        assert 1 <= len(fired) <= 4 and all(w > 0.0 for _, w in fired)


def test_rule_text_reads_like_the_rule() -> None:
    """str(rule) spells the rule out with its negations, connective and weight."""
    rule = Rule({"a": "lo", "b": "neg"}, {"z": "low"}, weight=0.5, connective="or", negated=["b"])
    assert str(rule) == "IF a IS lo OR b IS NOT neg THEN z IS low (0.5)"
