"""Why a fuzzy system decides what it does at one point: the rules that fired, the sets they shaped.

``system.explain([x, y, ...])`` returns an :class:`Explanation`; printing it gives the
memberships of the inputs, each rule that fired with its weighted strength, each output
set's height (the aggregation of the strengths of the rules that name it), and the crisp
value, which is the system's own ``evaluate_point``. For a Mamdani output it also holds
the aggregated output set sampled over the universe, for
:func:`~afsmc.fuzzy.plotting.plot_explanation`; for a Sugeno output, each rule's value.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.aggregate import sampled_aggregate
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.operators import AggregationMethod, disjunction
from afsmc.fuzzy.rules import Rule
from afsmc.fuzzy.sugeno import SugenoSystem

Array = NDArray[np.float64]
#: Points of an output universe at which the aggregated set is sampled for display.
DISPLAY_SAMPLES = 2001


@dataclass(frozen=True)
class FiredRule:
    """A rule with a non-zero strength at the point.

    Attributes:
        index: Position in the system's rules (0-based; printed 1-based, as the .fis lines).
        rule: The rule.
        strength: Its firing strength, weight included.
        values: Sugeno systems: the rule's output value for each output (None where it
            does not act); empty for Mamdani systems.
    """

    index: int
    rule: Rule
    strength: float
    values: tuple[float | None, ...] = ()


@dataclass(frozen=True)
class ShapedSet:
    """An output set that some fired rule names (Mamdani).

    Attributes:
        term: The term.
        negated: Whether the rules name its complement (``NOT term``).
        height: The aggregation (max, sum or probor) of the strengths of those rules: the
            height the set is clipped at (``min`` implication) or scaled to (``prod``).
        rules: Their indices (0-based).
    """

    term: str
    negated: bool
    height: float
    rules: tuple[int, ...]


@dataclass(frozen=True)
class OutputDecision:
    """How one output got its value.

    Attributes:
        name: The output.
        universe: Its range ``(low, high)``.
        method: The defuzzification method.
        value: The crisp output (``evaluate_point``'s).
        fired: Whether any rule acting on this output fired (else ``value`` is the default).
        sets: Mamdani: the shaped sets, in term order.
        z: Mamdani: points of the universe, for display.
        mu: Mamdani: the aggregated output set at ``z``.
    """

    name: str
    universe: tuple[float, float]
    method: str
    value: float
    fired: bool
    sets: tuple[ShapedSet, ...] = ()
    z: Array | None = field(default=None, repr=False, compare=False)
    mu: Array | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class Explanation:
    """A decision of a fuzzy system at one point; ``str()`` gives the printed report.

    Attributes:
        system: The system's name.
        kind: ``"mamdani"`` or ``"sugeno"``.
        inputs: ``(name, value)`` of each input, after the out-of-range policy.
        memberships: ``(name, ((term, degree), ...))`` of each input, non-zero degrees only.
        fired: The rules that fired, in the order of the rule base.
        outputs: One decision per output.
    """

    system: str
    kind: str
    inputs: tuple[tuple[str, float], ...]
    memberships: tuple[tuple[str, tuple[tuple[str, float], ...]], ...]
    fired: tuple[FiredRule, ...]
    outputs: tuple[OutputDecision, ...]

    def __str__(self) -> str:
        at = ", ".join(f"{name} = {value:.6g}" for name, value in self.inputs)
        lines = [f"{self.system} ({self.kind}) at {at}", "memberships:"]
        for name, degrees in self.memberships:
            text = ", ".join(f"{term} {mu:.4g}" for term, mu in degrees) or "none (no set covers this value)"
            lines.append(f"  {name}: {text}")
        lines.append("rules fired (weighted strength):" if self.fired else "no rule fired")
        for fired in self.fired:
            values = ", ".join(f"{v:.6g}" for v in fired.values if v is not None)
            value = f"  z = {values}" if values else ""
            lines.append(f"  {fired.index + 1:>3}  {fired.strength:<8.4g} {fired.rule}{value}")
        for out in self.outputs:
            lines.append(f"output {out.name} in [{out.universe[0]:g}, {out.universe[1]:g}]:")
            for s in out.sets:
                rules = ", ".join(str(k + 1) for k in s.rules)
                lines.append(
                    f"  {'NOT ' if s.negated else ''}{s.term}: height {s.height:.4g} (rules {rules})"
                )
            note = "" if out.fired else ": no rule fired, so the output is its default"
            lines.append(f"  {out.name} = {out.value:.6g} ({out.method}){note}")
        return "\n".join(lines)


def _aggregate(values: Sequence[float], method: AggregationMethod) -> float:
    return sum(values) if method == "sum" else float(disjunction(np.asarray(values), method))


def explain(system: MamdaniSystem | SugenoSystem, values: Sequence[float]) -> Explanation:
    """The explanation of ``system``'s decision at ``values`` (one value per input).

    Raises:
        InvalidParameterError: Not one value per input, or a value that is not a number.
        InputRangeError: A value outside its universe under ``out_of_range="raise"``.
    """
    x = system.fuzzifier.point(values)
    if any(v != v for v in x):
        raise InvalidParameterError("inputs", tuple(values), "numbers, not NaN")
    degrees = system.fuzzifier.memberships_scalar(x)
    fired = sorted(system.rule_base.firing_scalar(degrees))
    crisp = system.evaluate_point(x)
    memberships = tuple(
        (var.name, tuple((t, m) for t, m in zip(var.terms, mu, strict=True) if m != 0.0))
        for var, mu in zip(system.inputs, degrees, strict=True)
    )
    consequents = system.rule_base.consequents
    outputs = []
    if isinstance(system, SugenoSystem):
        per_output = [system.rule_outputs(x, o) for o in range(len(system.outputs))]
        rows = [FiredRule(k, system.rules[k], w, tuple(z[k] for z in per_output)) for k, w in fired]
        for o, var in enumerate(system.outputs):
            acting = any(consequents[k, o] >= 0 for k, _ in fired)
            outputs.append(OutputDecision(var.name, var.universe, system.defuzzification, crisp[o], acting))
    else:
        rows = [FiredRule(k, system.rules[k], w) for k, w in fired]
        outputs = [_mamdani_output(system, o, fired, crisp[o]) for o in range(len(system.outputs))]
    inputs = tuple((var.name, v) for var, v in zip(system.inputs, x, strict=True))
    return Explanation(system.name, system.KIND, inputs, memberships, tuple(rows), tuple(outputs))


def _mamdani_output(
    system: MamdaniSystem, o: int, fired: list[tuple[int, float]], value: float
) -> OutputDecision:
    """The shaped sets of output ``o`` and its aggregated set, sampled for display."""
    var = system.outputs[o]
    ops = system.operators
    terms = system.rule_base.consequents[:, o]
    negated = system.rule_base.negated_consequents[:, o]
    groups: dict[tuple[int, bool], list[tuple[int, float]]] = {}
    for k, w in fired:
        if terms[k] >= 0:
            groups.setdefault((int(terms[k]), bool(negated[k])), []).append((k, w))
    sets = tuple(
        ShapedSet(
            var.terms[t], neg, _aggregate([w for _, w in group], ops.aggregation), tuple(k for k, _ in group)
        )
        for (t, neg), group in sorted(groups.items())
    )
    z = np.linspace(var.low, var.high, DISPLAY_SAMPLES)
    mu = var.membership(z)
    rows, levels = [], []  # one copy of its set per fired rule
    for (t, neg), group in groups.items():
        rows += [1.0 - mu[:, t] if neg else mu[:, t]] * len(group)
        levels += [w for _, w in group]
    curve = np.zeros_like(z)
    if levels:
        clip = ops.implication == "min"
        curve = sampled_aggregate(np.array([levels]), np.array(rows), z, clip, ops.aggregation).left[0]
    return OutputDecision(var.name, var.universe, system.defuzzification, value, bool(groups), sets, z, curve)
