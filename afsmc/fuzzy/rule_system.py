"""What Mamdani and Sugeno systems share: named inputs, a rule base, outputs and defaults."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.fuzzification import Fuzzifier, OutOfRange
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rules import Rule, RuleBase
from afsmc.fuzzy.variable import Variable

SystemT = TypeVar("SystemT", bound="RuleSystem")


def output_defaults(outputs: Sequence[Any], default: Sequence[float] | None) -> tuple[float, ...]:
    """Output where no rule fires, one per output; ``None`` gives each universe's middle (as MATLAB)."""
    values = [0.5 * (v.low + v.high) for v in outputs] if default is None else list(default)
    if len(values) != len(outputs) or not all(math.isfinite(d) for d in values):
        raise InvalidParameterError("default", default, f"{len(outputs)} finite values")
    return tuple(float(d) for d in values)


class RuleSystem:
    """Base of :class:`~afsmc.fuzzy.mamdani.MamdaniSystem` and :class:`~afsmc.fuzzy.sugeno.SugenoSystem`."""

    name: str
    fuzzifier: Fuzzifier
    outputs: tuple[Any, ...]
    operators: Operators
    defuzzification: str
    default: tuple[float, ...]
    rule_base: RuleBase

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
    def output_range(self) -> tuple[float, float]:
        """Range of the first output."""
        return self.outputs[0].low, self.outputs[0].high

    def __call__(self, *inputs: ArrayLike) -> NDArray[np.float64]:
        """Crisp outputs for one array per input (broadcast together).

        Returns:
            The broadcast shape for one output, with a last axis of outputs otherwise.
        """
        out = self.evaluate(
            np.stack(np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in inputs)), axis=-1)
        )
        return out[..., 0] if len(self.outputs) == 1 else out

    def evaluate(self, x: ArrayLike) -> NDArray[np.float64]:
        """Crisp outputs, vectorized: ``x`` has a last axis of inputs, the result one of outputs."""
        raise NotImplementedError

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
        }

    def replace(self: SystemT, **changes: Any) -> SystemT:
        """A copy with some constructor arguments changed (e.g. ``defuzzification="mom"``)."""
        args = self.arguments()
        unknown = set(changes) - set(args)
        if unknown:
            raise InvalidParameterError("replace", sorted(unknown), f"among {', '.join(args)}")
        return type(self)(**{**args, **changes})
