"""Rules of any number of inputs, with weights, and their firing strengths.

A :class:`Rule` names variables and terms; a :class:`RuleBase` checks them against the
system's variables once, then turns inputs into firing strengths, for arrays (numpy) or
for one point (plain Python).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.operators import (
    Operators,
    conjunction,
    conjunction_scalar,
    disjunction,
    disjunction_scalar,
)
from afsmc.fuzzy.variable import Variable, index_of

Connective = Literal["and", "or"]


class Rule:
    """``IF x1 is A AND x2 is not B ... THEN y is C`` with a weight in [0, 1].

    Args:
        antecedent: Input variable to term; inputs not named are "don't care".
        consequent: Output variable to term (one entry per output the rule acts on).
        weight: Multiplies the firing strength, in [0, 1] (MATLAB's rule weight).
        connective: ``"and"`` or ``"or"`` between the conditions.
        negated: Variables whose term is negated (``1 - mu``): inputs of the antecedent
            (``x2 is not B``) and outputs of the consequent (``THEN y is not C``, Mamdani
            only: the rule shapes the complement of C), MATLAB's negative indices.

    Raises:
        InvalidParameterError: No condition or consequent, a bad weight or connective, or a
            negated variable that the rule does not name.
    """

    __slots__ = ("antecedent", "connective", "consequent", "negated", "weight")

    def __init__(
        self,
        antecedent: Mapping[str, str],
        consequent: Mapping[str, str],
        weight: float = 1.0,
        connective: Connective = "and",
        negated: Iterable[str] = (),
    ) -> None:
        self.antecedent: tuple[tuple[str, str], ...] = tuple((str(k), str(v)) for k, v in antecedent.items())
        self.consequent: tuple[tuple[str, str], ...] = tuple((str(k), str(v)) for k, v in consequent.items())
        self.weight = float(weight)
        self.connective: Connective = connective
        self.negated: frozenset[str] = frozenset(negated)
        if not self.antecedent:
            raise InvalidParameterError("rule.antecedent", dict(antecedent), "at least one condition")
        if not self.consequent:
            raise InvalidParameterError("rule.consequent", dict(consequent), "at least one output term")
        if not (math.isfinite(self.weight) and 0.0 <= self.weight <= 1.0):
            raise InvalidParameterError("rule.weight", weight, "a number in [0, 1]")
        if connective not in ("and", "or"):
            raise InvalidParameterError("rule.connective", connective, "'and' or 'or'")
        if not self.negated <= {name for name, _ in (*self.antecedent, *self.consequent)}:
            raise InvalidParameterError(
                "rule.negated", sorted(self.negated), "variables of the antecedent or the consequent"
            )

    def key(self) -> tuple[object, ...]:
        """What makes two rules the same rule (everything but the weight)."""
        return (frozenset(self.antecedent), self.negated, self.connective, frozenset(self.consequent))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Rule):
            return NotImplemented
        return self.key() == other.key() and self.weight == other.weight

    def __hash__(self) -> int:
        return hash((self.key(), self.weight))

    def __repr__(self) -> str:
        return f"Rule({self})"

    def __str__(self) -> str:
        joiner = f" {self.connective.upper()} "
        conds = joiner.join(f"{v} IS {'NOT ' if v in self.negated else ''}{t}" for v, t in self.antecedent)
        then = " AND ".join(f"{v} IS {'NOT ' if v in self.negated else ''}{t}" for v, t in self.consequent)
        return f"IF {conds} THEN {then} ({self.weight:g})"


def repeated_rule(k: int, rule: Rule, first: int) -> InvalidParameterError:
    """The error for rule ``k`` repeating rule ``first`` (same conditions and consequents)."""
    return InvalidParameterError(f"rules[{k}]", str(rule), f"distinct from rules[{first}]")


class RuleBase:
    """Rules checked against the system's variables, compiled for evaluation.

    Args:
        inputs: The input variables, in the order inputs are given.
        outputs: Names and terms of the outputs, as ``(name, terms)`` pairs.
        rules: The rules.
        operators: AND and OR methods (implication and aggregation are the system's).

    Raises:
        UnknownNameError: A rule names an unknown variable or term (field ``rules[k]...``).
        InvalidParameterError: No rules, or two rules with the same conditions and
            consequents (field ``rules[k]``).
    """

    def __init__(
        self,
        inputs: Sequence[Variable],
        outputs: Sequence[tuple[str, tuple[str, ...]]],
        rules: Sequence[Rule],
        operators: Operators,
    ) -> None:
        self.rules = tuple(rules)
        self.operators = operators
        if not self.rules:
            raise InvalidParameterError("rules", (), "at least one rule")
        in_names = tuple(v.name for v in inputs)
        out_names = tuple(name for name, _ in outputs)
        terms = np.zeros((len(self.rules), len(inputs)), dtype=np.intp)
        used = np.zeros(terms.shape, dtype=bool)
        negated = np.zeros(terms.shape, dtype=bool)
        self.consequents = np.full((len(self.rules), len(outputs)), -1, dtype=np.intp)
        #: Whether each rule negates its term of each output (MATLAB's negative index).
        self.negated_consequents = np.zeros(self.consequents.shape, dtype=bool)
        seen: dict[tuple[object, ...], int] = {}
        for k, rule in enumerate(self.rules):
            if not isinstance(rule, Rule):
                raise InvalidParameterError(f"rules[{k}]", rule, "a Rule")
            for var, term in rule.antecedent:
                i = index_of(f"rules[{k}]: input variable", in_names, var)
                terms[k, i] = index_of(f"rules[{k}]: term of {inputs[i].name}", inputs[i].terms, term)
                used[k, i] = True
                negated[k, i] = var in rule.negated
            for var, term in rule.consequent:
                o = index_of(f"rules[{k}]: output variable", out_names, var)
                self.consequents[k, o] = index_of(f"rules[{k}]: term of {out_names[o]}", outputs[o][1], term)
                self.negated_consequents[k, o] = var in rule.negated
            if rule.key() in seen:
                raise repeated_rule(k, rule, seen[rule.key()])
            seen[rule.key()] = k
        self._terms, self._used, self._negated = terms, used, negated
        self._is_and = np.array([r.connective == "and" for r in self.rules])
        self.weights = np.array([r.weight for r in self.rules])
        self._simple = bool(self._is_and.all() and used.all() and not negated.any())
        self._unit_weights = bool(np.all(self.weights == 1.0))
        # Scalar path: AND rules that test every input, un-negated, are found by looking up
        # the active terms' combinations; the others are evaluated one by one.
        self._grid: dict[tuple[int, ...], list[tuple[int, float]]] = {}
        others = []
        for k, r in enumerate(self.rules):
            if r.connective == "and" and used[k].all() and not negated[k].any():
                self._grid.setdefault(tuple(terms[k].tolist()), []).append((k, r.weight))
            else:
                conditions = tuple(
                    (i, int(terms[k, i]), bool(negated[k, i])) for i in range(len(inputs)) if used[k, i]
                )
                others.append((k, conditions, r.connective == "and", r.weight))
        self._others = tuple(others)
        self._lookup_limit = len(self.rules)

    def firing(self, memberships: Sequence[NDArray[np.float64]]) -> NDArray[np.float64]:
        """Weighted firing strength of every rule, shape ``(points, rules)``.

        Args:
            memberships: For each input, its terms' memberships, shape ``(points, terms)``.
        """
        ops = self.operators
        if self._simple:  # every rule an AND of all inputs, none negated
            strength = memberships[0][:, self._terms[:, 0]]
            combine = np.minimum if ops.and_method == "min" else np.multiply
            for i in range(1, len(memberships)):
                combine(strength, memberships[i][:, self._terms[:, i]], out=strength)
            return strength if self._unit_weights else strength * self.weights
        n = memberships[0].shape[0]
        grades = np.empty((n, len(self.rules), len(memberships)))
        for i, mu in enumerate(memberships):
            if not mu.shape[1]:  # an input without sets: no rule tests it
                grades[:, :, i] = 0.0
                continue
            g = mu[:, self._terms[:, i]]
            grades[:, :, i] = np.where(self._negated[:, i], 1.0 - g, g)
        strength = conjunction(np.where(self._used, grades, 1.0), ops.and_method)
        if not self._is_and.all():
            alternative = disjunction(np.where(self._used, grades, 0.0), ops.or_method)
            strength = np.where(self._is_and, strength, alternative)
        return strength * self.weights

    def firing_scalar(self, memberships: Sequence[Sequence[float]]) -> list[tuple[int, float]]:
        """The rules that fire at one point and their weighted strengths, in plain Python.

        Returns:
            ``(rule index, strength)`` for every rule whose strength is not 0.
        """
        and_method, or_method = self.operators.and_method, self.operators.or_method
        fired: list[tuple[int, float]] = []
        if self._grid:
            active = [[(t, m) for t, m in enumerate(mu) if m != 0.0] for mu in memberships]
            combinations = 1
            for a in active:
                combinations *= len(a)
            if combinations <= self._lookup_limit:
                grid, use_min = self._grid, and_method == "min"
                for combo in itertools.product(*active):
                    hits = grid.get(tuple([t for t, _ in combo]))
                    if hits:
                        grades = [m for _, m in combo]
                        w = min(grades) if use_min else conjunction_scalar(grades, and_method)
                        for k, weight in hits:
                            fired.append((k, w * weight))
            else:
                for key, hits in self._grid.items():
                    w = conjunction_scalar([memberships[i][t] for i, t in enumerate(key)], and_method)
                    if w != 0.0:
                        fired.extend((k, w * weight) for k, weight in hits)
        for k, conditions, is_and, weight in self._others:
            grades = [1.0 - memberships[i][t] if neg else memberships[i][t] for i, t, neg in conditions]
            w = conjunction_scalar(grades, and_method) if is_and else disjunction_scalar(grades, or_method)
            if w * weight != 0.0:
                fired.append((k, w * weight))
        return fired
