"""What Mamdani and Sugeno systems share: how they are built and checked, and how they are called.

:class:`RuleSystem` holds the recipe once: the inputs behind a
:class:`~afsmc.fuzzy.fuzzification.Fuzzifier`, the outputs, the operators, the
defuzzification method, the default outputs and the compiled
:class:`~afsmc.fuzzy.rules.RuleBase`. The subclasses add how one output is defuzzified,
for arrays (:meth:`RuleSystem.evaluate`) and for one point (``_output_scalar``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.fuzzification import Fuzzifier, OutOfRange, Uncovered
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rules import Rule, RuleBase
from afsmc.fuzzy.variable import Variable

if TYPE_CHECKING:
    from afsmc.fuzzy.explain import Explanation

SystemT = TypeVar("SystemT", bound="RuleSystem")
Vector = NDArray[np.float64]


class NoRuleFiredWarning(UserWarning):
    """No rule fired for an output, so it took its default value (issued once per system, as MATLAB)."""


class _ScalarSystem(Protocol):
    def evaluate_scalar(self, x: float, y: float, /) -> float: ...


class PairwiseEvaluation:
    """``evaluate_each`` for any system with a two-input ``evaluate_scalar``: the controllers' call."""

    def evaluate_each(self: _ScalarSystem, x: Vector, y: Vector) -> Vector:
        """Output for each pair ``(x[k], y[k])`` of two short vectors (one entry per joint)."""
        scalar = self.evaluate_scalar
        return np.array([scalar(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)])


def output_defaults(outputs: Sequence[Any], default: Sequence[float] | None) -> tuple[float, ...]:
    """Output where no rule fires, one per output; ``None`` gives each universe's middle (as MATLAB)."""
    values = [0.5 * (v.low + v.high) for v in outputs] if default is None else list(default)
    if len(values) != len(outputs) or not all(math.isfinite(d) for d in values):
        raise InvalidParameterError("default", default, f"{len(outputs)} finite values")
    return tuple(float(d) for d in values)


def _choices(methods: tuple[str, ...]) -> str:
    return " or ".join(repr(m) for m in methods) if len(methods) == 2 else f"one of {', '.join(methods)}"


class RuleSystem(PairwiseEvaluation):
    """Base of :class:`~afsmc.fuzzy.mamdani.MamdaniSystem` and :class:`~afsmc.fuzzy.sugeno.SugenoSystem`.

    Subclasses name their output type, methods and default operators, and implement
    :meth:`evaluate` and ``_output_scalar``; the constructor's checks are made here.

    Raises:
        InvalidParameterError: Bad operators, method, policy or default, no outputs,
            repeated variable names (and what :class:`Fuzzifier` and :class:`RuleBase` refuse).
    """

    #: The kind of system, as in a .fis file's ``Type``.
    KIND: ClassVar[str]
    #: The class of the outputs.
    OUTPUT_TYPE: ClassVar[type]
    #: Defuzzification methods, the first being the default.
    METHODS: ClassVar[tuple[str, ...]]
    #: AND, OR, implication and aggregation when none are given (MATLAB's defaults).
    DEFAULT_OPERATORS: ClassVar[Operators]

    def __init__(
        self,
        name: str,
        inputs: Sequence[Variable],
        outputs: Sequence[Any],
        rules: Sequence[Rule],
        operators: Operators | None,
        defuzzification: str,
        out_of_range: OutOfRange,
        default: Sequence[float] | None,
        uncovered: Uncovered,
    ) -> None:
        self.name = str(name)
        self.fuzzifier = Fuzzifier(inputs, out_of_range, uncovered)
        self.outputs: tuple[Any, ...] = tuple(outputs)
        self.operators = operators if operators is not None else self.DEFAULT_OPERATORS
        if not isinstance(self.operators, Operators):
            raise InvalidParameterError("operators", operators, "an Operators")
        if not self.outputs or not all(isinstance(v, self.OUTPUT_TYPE) for v in self.outputs):
            raise InvalidParameterError(
                "outputs", outputs, f"at least one output {self.OUTPUT_TYPE.__name__}"
            )
        names = [*self.fuzzifier.names, *(v.name for v in self.outputs)]
        if len(set(names)) != len(names):
            raise InvalidParameterError("variables", names, "distinct names")
        if defuzzification not in self.METHODS:
            raise InvalidParameterError("defuzzification", defuzzification, _choices(self.METHODS))
        self.defuzzification = defuzzification
        self.default = output_defaults(self.outputs, default)
        self.rule_base = RuleBase(
            self.fuzzifier.inputs, [(v.name, v.terms) for v in self.outputs], rules, self.operators
        )
        self._warned = False

    # ---------------------------------------------------------------- properties
    @property
    def inputs(self) -> tuple[Variable, ...]:
        """Input variables."""
        return self.fuzzifier.inputs

    @property
    def rules(self) -> tuple[Rule, ...]:
        """The rules, in order."""
        return self.rule_base.rules

    @property
    def out_of_range(self) -> OutOfRange:
        """Policy for inputs beyond their universe."""
        return self.fuzzifier.out_of_range

    @property
    def uncovered(self) -> Uncovered:
        """Policy for inputs whose sets leave gaps in their universe."""
        return self.fuzzifier.uncovered

    @property
    def output_range(self) -> tuple[float, float]:
        """Range of the first output."""
        return self.outputs[0].low, self.outputs[0].high

    # ---------------------------------------------------------------- evaluation
    def __call__(self, *inputs: ArrayLike) -> Vector:
        """Crisp outputs for one array per input (broadcast together).

        Returns:
            The broadcast shape for one output, with a last axis of outputs otherwise.
        """
        out = self.evaluate(
            np.stack(np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in inputs)), axis=-1)
        )
        return out[..., 0] if len(self.outputs) == 1 else out

    def evaluate(self, x: ArrayLike) -> Vector:
        """Crisp outputs, vectorized: ``x`` has a last axis of inputs, the result one of outputs."""
        raise NotImplementedError

    def evaluate_point(self, values: Sequence[float]) -> list[float]:
        """Crisp outputs for one point, in plain Python (no numpy on the piecewise-linear path)."""
        x = self.fuzzifier.point(values)
        if any(v != v for v in x):  # NaN
            return [math.nan] * len(self.outputs)
        fired = self.rule_base.firing_scalar(self.fuzzifier.memberships_scalar(x))
        return [self._output_scalar(o, x, fired) for o in range(len(self.outputs))]

    def evaluate_scalar(self, *values: float) -> float:
        """The first output for one point given as floats, in plain Python."""
        x = self.fuzzifier.point(values)
        if any(v != v for v in x):  # NaN
            return math.nan
        return self._output_scalar(0, x, self.rule_base.firing_scalar(self.fuzzifier.memberships_scalar(x)))

    def _output_scalar(self, o: int, x: list[float], fired: list[tuple[int, float]]) -> float:
        """Output ``o`` at the point ``x`` from the rules that fired there."""
        raise NotImplementedError

    def _nothing_fired(self, o: int) -> float:
        """Output ``o``'s default, with a :class:`NoRuleFiredWarning` the first time for this system."""
        if not self._warned:
            self._warned = True
            warnings.warn(
                NoRuleFiredWarning(
                    f"{self.name}: no rule fired for output {self.outputs[o].name}, which takes its "
                    f"default {self.default[o]:g} (warned once per system)"
                ),
                stacklevel=4,
            )
        return self.default[o]

    def explain(self, values: Sequence[float]) -> Explanation:
        """Why the system decides what it does at one point: see :mod:`afsmc.fuzzy.explain`."""
        from afsmc.fuzzy.explain import explain

        return explain(self, values)  # type: ignore[arg-type]  # the two subclasses

    # ---------------------------------------------------------------- copies
    def arguments(self) -> dict[str, Any]:
        """The constructor arguments that rebuild this system."""
        return {
            "name": self.name,
            "inputs": self.inputs,
            "outputs": self.outputs,
            "rules": self.rules,
            "operators": self.operators,
            "defuzzification": self.defuzzification,
            "out_of_range": self.out_of_range,
            "default": self.default,
            "uncovered": self.uncovered,
        }

    def replace(self: SystemT, **changes: Any) -> SystemT:
        """A copy with some constructor arguments changed (e.g. ``defuzzification="mom"``)."""
        args = self.arguments()
        unknown = set(changes) - set(args)
        if unknown:
            raise InvalidParameterError("replace", sorted(unknown), f"among {', '.join(args)}")
        return type(self)(**{**args, **changes})
