"""Mamdani fuzzy systems of any number of inputs and outputs, with exact defuzzification."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.aggregate import (
    piecewise_linear_aggregate,
    piecewise_linear_aggregate_scalar,
    sampled_aggregate,
)
from afsmc.fuzzy.defuzzify import (
    MAMDANI_METHODS,
    MamdaniDefuzzification,
    center_average,
    defuzzify,
    defuzzify_scalar,
)
from afsmc.fuzzy.fuzzification import OutOfRange, Uncovered
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.output_sets import CompiledOutput, compile_output
from afsmc.fuzzy.rule_system import RuleSystem
from afsmc.fuzzy.rules import Rule
from afsmc.fuzzy.variable import Variable

if TYPE_CHECKING:
    from afsmc.fuzzy.sugeno import SugenoSystem

Array = NDArray[np.float64]
#: Points evaluated together by the exact defuzzifiers (bounds their temporary arrays).
CHUNK = 2048
#: Largest (points x sets x samples) array of the sampled path.
SAMPLED_BLOCK = 4_000_000


class MamdaniSystem(RuleSystem):
    """A Mamdani rule base: fuzzify, fire the rules, shape and aggregate the output sets, defuzzify.

    Args:
        name: Name of the system.
        inputs: Input variables, in the order values are given.
        outputs: Output variables.
        rules: The rules (see :class:`~afsmc.fuzzy.rules.Rule`); a rule may negate its
            consequent (it then shapes the complement of the set).
        operators: AND, OR, implication and aggregation methods (default min, max, min, max).
        defuzzification: ``"centroid"`` (default), ``"bisector"``, ``"mom"``, ``"som"``,
            ``"lom"`` or ``"center-average"`` (see :mod:`afsmc.fuzzy.defuzzify`).
        out_of_range: Inputs beyond their universe: ``"clamp"`` (default) or ``"raise"``.
        default: Output where no rule fires, one per output; default: the universe's middle
            (as MATLAB). The first time no rule fires, a
            :class:`~afsmc.fuzzy.rule_system.NoRuleFiredWarning` is issued.
        resolution: Samples of the output universe where the aggregate is not piecewise
            linear (Gaussian, bell, sigmoid, S, Z or Pi sets, or ``probor`` aggregation);
            triangles and trapezoids under ``max`` or ``sum`` are handled exactly.
        uncovered: Inputs whose sets leave gaps: ``"raise"`` (default) or ``"allow"`` (see
            :class:`~afsmc.fuzzy.fuzzification.Fuzzifier`).

    Raises:
        InvalidParameterError: A bad method, policy, resolution or default, no outputs,
            repeated variable names, an uncovered input universe, a duplicate rule,
            center-average with a negated consequent.
        UnknownNameError: A rule names an unknown variable or term.
    """

    KIND: ClassVar[str] = "mamdani"
    OUTPUT_TYPE: ClassVar[type] = Variable
    METHODS: ClassVar[tuple[str, ...]] = MAMDANI_METHODS
    DEFAULT_OPERATORS: ClassVar[Operators] = Operators()

    def __init__(
        self,
        name: str,
        inputs: Sequence[Variable],
        outputs: Sequence[Variable],
        rules: Sequence[Rule],
        operators: Operators | None = None,
        defuzzification: MamdaniDefuzzification = "centroid",
        out_of_range: OutOfRange = "clamp",
        default: Sequence[float] | None = None,
        resolution: int = 1001,
        *,
        uncovered: Uncovered = "raise",
    ) -> None:
        super().__init__(
            name, inputs, outputs, rules, operators, defuzzification, out_of_range, default, uncovered
        )
        self.defuzzification: MamdaniDefuzzification = defuzzification
        if not isinstance(resolution, int) or resolution < 3:
            raise InvalidParameterError("resolution", resolution, "an integer >= 3")
        self.resolution = resolution
        negated = self.rule_base.negated_consequents
        if defuzzification == "center-average" and negated.any():
            k = int(np.argwhere(negated)[0][0])
            raise InvalidParameterError(
                "defuzzification",
                defuzzification,
                f"an area method: rules[{k}] negates its consequent, and a complement has no center",
            )
        self._compiled = tuple(
            compile_output(
                var,
                self.rule_base.consequents[:, o],
                negated[:, o],
                self.default[o],
                self.operators,
                resolution,
            )
            for o, var in enumerate(self.outputs)
        )

    def arguments(self) -> dict[str, Any]:
        """The constructor arguments that rebuild this system."""
        return {**super().arguments(), "resolution": self.resolution}

    def to_sugeno(self) -> SugenoSystem:
        """The zero-order Sugeno system with each output set replaced by its center.

        Its ``wtaver`` output equals this system's center-average output exactly.

        Raises:
            InvalidParameterError: A rule negates its consequent (a complement has no center).
        """
        from afsmc.fuzzy.sugeno import SugenoOutput, SugenoSystem

        outputs = [
            SugenoOutput(v.name, v.universe, dict(zip(v.terms, v.centers.tolist(), strict=True)))
            for v in self.outputs
        ]
        return SugenoSystem(
            self.name,
            self.inputs,
            outputs,
            self.rules,
            self.operators,
            "wtaver",
            self.out_of_range,
            self.default,
            uncovered=self.uncovered,
        )

    # ---------------------------------------------------------------- evaluation
    def evaluate(self, x: ArrayLike) -> Array:
        """Crisp outputs, vectorized: ``x`` has a last axis of inputs, the result one of outputs."""
        flat, shape = self.fuzzifier.points(x)
        strengths = self.rule_base.firing(self.fuzzifier.memberships(flat))
        result = np.empty((flat.shape[0], len(self.outputs)))
        defined = ~np.isnan(flat).any(axis=1)
        for o, out in enumerate(self._compiled):
            w = strengths[:, out.rules]
            if self.defuzzification == "center-average":
                z = center_average(w, out.centers)
            else:
                step = self._block(out, w.shape[1])
                z = np.concatenate([self._area(out, w[k : k + step]) for k in range(0, len(w), step)])
            nothing = np.isnan(z) & defined
            if nothing.any():
                self._nothing_fired(o)
            result[:, o] = np.where(nothing, out.default, z)
        return result.reshape((*shape, len(self.outputs)))

    def _block(self, out: CompiledOutput, rules: int) -> int:
        """Points per block of the area defuzzifiers (the sampled path's arrays are larger)."""
        if out.sampled is None:
            return CHUNK
        return max(1, SAMPLED_BLOCK // max(1, min(rules, out.sampled.shape[0]) * out.sampled.shape[1]))

    def _area(self, out: CompiledOutput, w: Array) -> Array:
        """An area-based defuzzifier for a block of points, in the output's unit (NaN: nothing fired)."""
        ops = self.operators
        clip = ops.implication == "min"
        levels = out.levels(w, ops.aggregation == "max")
        if out.columns is not None:
            levels = levels[:, out.columns]
        if levels.shape[1] == 0:  # no set: nothing can fire
            return np.full(len(w), np.nan)
        active = max(int((levels > 0.0).sum(axis=1).max(initial=0)), 1)
        order = np.argsort(-levels, axis=1, kind="stable")[:, :active]
        top = np.take_along_axis(levels, order, axis=1)
        if out.traps is None:
            assert out.sampled is not None and out.grid is not None
            curve = sampled_aggregate(top, out.sampled[order], out.grid, clip, ops.aggregation)
        else:
            curve = piecewise_linear_aggregate(
                top,
                out.traps[order],
                out.span,
                clip,
                ops.aggregation == "max",
                out.jumps,
            )
        return out.low + defuzzify(curve, self.defuzzification)

    def _output_scalar(self, o: int, x: list[float], fired: list[tuple[int, float]]) -> float:
        out = self._compiled[o]
        set_of = out.set_of_rule
        if self.defuzzification == "center-average":
            num = total = 0.0
            center_of = out.center_of_rule
            for r, w in fired:
                if set_of[r] >= 0:
                    num += w * center_of[r]
                    total += w
            return num / total if total > 0.0 else self._nothing_fired(o)
        if out.traps is None:
            dense = np.zeros((1, len(set_of)))
            for r, w in fired:
                dense[0, r] = w
            z = float(self._area(out, dense[:, out.rules])[0])
            return self._nothing_fired(o) if math.isnan(z) else z
        ops = self.operators
        clip, use_max = ops.implication == "min", ops.aggregation == "max"
        pieces = out.pieces
        sets: list[tuple[float, float, float, float, float]]
        if out.per_rule:
            sets = [(w, *p) for r, w in fired if set_of[r] >= 0 for p in pieces[set_of[r]]]
        else:
            level = [0.0] * out.count
            for r, w in fired:
                t = set_of[r]
                if t < 0:
                    continue
                if not use_max:
                    level[t] += w
                elif w > level[t]:
                    level[t] = w
            sets = [(lv, *p) for t, lv in enumerate(level) if lv > 0.0 for p in pieces[t]]
        if not sets:
            return self._nothing_fired(o)
        xs, left, right = piecewise_linear_aggregate_scalar(sets, out.span, clip, use_max, out.jumps)
        z = defuzzify_scalar(xs, left, right, self.defuzzification)
        return self._nothing_fired(o) if math.isnan(z) else out.low + z
