"""Sugeno (Takagi-Sugeno-Kang) fuzzy systems: each rule's output is a constant or a linear function."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.defuzzify import SUGENO_METHODS, SugenoDefuzzification
from afsmc.fuzzy.fuzzification import OutOfRange, Uncovered
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rule_system import RuleSystem
from afsmc.fuzzy.rules import Rule
from afsmc.fuzzy.variable import Variable, check_universe

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Linear:
    """``z = p_1 x_1 + ... + p_n x_n + c`` (MATLAB's ``linear`` with params ``[p_1 ... p_n c]``).

    Attributes:
        coefficients: One per input.
        constant: The offset ``c``.
    """

    coefficients: tuple[float, ...]
    constant: float = 0.0

    def __post_init__(self) -> None:
        values = (*self.coefficients, self.constant)
        if not all(math.isfinite(v) for v in values):
            raise InvalidParameterError("linear", values, "finite coefficients")
        object.__setattr__(self, "coefficients", tuple(float(c) for c in self.coefficients))


#: A Sugeno output term: a constant (zero order) or a linear function of the inputs (first order).
OutputFunction = float | Linear


class SugenoOutput:
    """An output of a Sugeno system: its range and its terms' output functions.

    Args:
        name: Variable name.
        universe: ``(low, high)``, used for the default output and for plots; ``low ==
            high`` is allowed (MATLAB's anfis writes ``[0 0]``).
        terms: Term name to a constant or a :class:`Linear` function.
    """

    __slots__ = ("functions", "high", "low", "name", "terms")

    def __init__(self, name: str, universe: tuple[float, float], terms: Mapping[str, OutputFunction]) -> None:
        self.name = str(name)
        self.low, self.high = check_universe(self.name, *universe, point=True)
        if not terms:
            raise InvalidParameterError(f"{self.name}.terms", dict(terms), "at least one term")
        functions: list[OutputFunction] = []
        for term, f in terms.items():
            if isinstance(f, Linear):
                functions.append(f)
            elif isinstance(f, (int, float)) and math.isfinite(f):
                functions.append(float(f))
            else:
                raise InvalidParameterError(f"{self.name}.{term}", f, "a finite constant or a Linear")
        self.terms = tuple(str(t) for t in terms)
        self.functions = tuple(functions)

    def __iter__(self) -> Iterator[tuple[str, OutputFunction]]:
        return iter(zip(self.terms, self.functions, strict=True))

    def __len__(self) -> int:
        return len(self.terms)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SugenoOutput):
            return NotImplemented
        return (self.name, self.low, self.high, self.terms, self.functions) == (
            other.name,
            other.low,
            other.high,
            other.terms,
            other.functions,
        )

    def __hash__(self) -> int:
        return hash((self.name, self.low, self.high, self.terms, self.functions))

    @property
    def universe(self) -> tuple[float, float]:
        """``(low, high)``."""
        return self.low, self.high

    @property
    def order(self) -> int:
        """0 when every term is a constant, 1 when some are linear."""
        return int(any(isinstance(f, Linear) for f in self.functions))


class SugenoSystem(RuleSystem):
    """A zero- or first-order Sugeno system: ``z = sum w_l z_l / sum w_l`` (wtaver) or ``sum w_l z_l``.

    Args:
        name: Name of the system.
        inputs: Input variables.
        outputs: Output variables with their terms' functions.
        rules: The rules (their consequents name the output terms, never negated).
        operators: AND and OR methods (MATLAB's Sugeno defaults are prod and probor;
            implication and aggregation do not apply).
        defuzzification: ``"wtaver"`` (weighted average, default) or ``"wtsum"``.
        out_of_range: Inputs beyond their universe: ``"clamp"`` or ``"raise"``.
        default: Output where no rule fires (wtaver), one per output; default: mid-range.
        uncovered: Inputs whose sets leave gaps: ``"raise"`` (default) or ``"allow"``.

    Raises:
        InvalidParameterError: A bad method, default or variable, an uncovered input, a
            duplicate rule, a negated consequent, a linear term with the wrong number of
            coefficients.
        UnknownNameError: A rule names an unknown variable or term.
    """

    KIND: ClassVar[str] = "sugeno"
    OUTPUT_TYPE: ClassVar[type] = SugenoOutput
    METHODS: ClassVar[tuple[str, ...]] = SUGENO_METHODS
    DEFAULT_OPERATORS: ClassVar[Operators] = Operators(and_method="prod", or_method="probor")

    def __init__(
        self,
        name: str,
        inputs: Sequence[Variable],
        outputs: Sequence[SugenoOutput],
        rules: Sequence[Rule],
        operators: Operators | None = None,
        defuzzification: SugenoDefuzzification = "wtaver",
        out_of_range: OutOfRange = "clamp",
        default: Sequence[float] | None = None,
        *,
        uncovered: Uncovered = "raise",
    ) -> None:
        super().__init__(
            name, inputs, outputs, rules, operators, defuzzification, out_of_range, default, uncovered
        )
        self.defuzzification: SugenoDefuzzification = defuzzification
        negated = self.rule_base.negated_consequents
        if negated.any():
            k = int(np.argwhere(negated)[0][0])
            raise InvalidParameterError(f"rules[{k}]", str(self.rules[k]), "a consequent that is not negated")
        n = len(self.inputs)
        for v in self.outputs:
            for term, f in v:
                if isinstance(f, Linear) and len(f.coefficients) != n:
                    raise InvalidParameterError(f"{v.name}.{term}", f.coefficients, f"{n} coefficients")
        self._tables = []
        self._scalar_tables = []
        for o, v in enumerate(self.outputs):
            column = self.rule_base.consequents[:, o]
            rules_o = np.flatnonzero(column >= 0)
            coef = np.zeros((len(v), n + 1))  # [p_1 ... p_n c] per term
            for t, f in enumerate(v.functions):
                coef[t] = [*f.coefficients, f.constant] if isinstance(f, Linear) else [0.0] * n + [f]
            self._tables.append((rules_o, coef[column[rules_o]]))
            by_rule = [tuple(coef[t].tolist()) if t >= 0 else None for t in column.tolist()]
            self._scalar_tables.append(tuple(by_rule))

    def rule_outputs(self, x: Sequence[float], o: int = 0) -> list[float | None]:
        """Each rule's output value ``z_l`` at the point ``x`` (None for rules not acting on output ``o``)."""
        return [None if row is None else _linear(row, x) for row in self._scalar_tables[o]]

    def evaluate(self, x: ArrayLike) -> Array:
        """Crisp outputs, vectorized: ``x`` has a last axis of inputs, the result one of outputs."""
        flat, shape = self.fuzzifier.points(x)
        strengths = self.rule_base.firing(self.fuzzifier.memberships(flat))
        augmented = np.concatenate([flat, np.ones((flat.shape[0], 1))], axis=1)
        result = np.empty((flat.shape[0], len(self.outputs)))
        for o, (rules_o, coef) in enumerate(self._tables):
            w = strengths[:, rules_o]
            z = augmented @ coef.T  # (points, rules)
            num = (w * z).sum(axis=1)
            total = w.sum(axis=1)
            nothing = total == 0.0
            if nothing.any():
                self._nothing_fired(o)
            if self.defuzzification == "wtsum":
                result[:, o] = num
                continue
            with np.errstate(invalid="ignore", divide="ignore"):
                result[:, o] = np.where(nothing, self.default[o], num / total)
            result[np.isnan(total), o] = np.nan
        return result.reshape((*shape, len(self.outputs)))

    def _output_scalar(self, o: int, x: list[float], fired: list[tuple[int, float]]) -> float:
        by_rule = self._scalar_tables[o]
        num = total = 0.0
        for r, w in fired:
            row = by_rule[r]
            if row is not None:
                num += w * _linear(row, x)
                total += w
        if not total > 0.0:
            default = self._nothing_fired(o)
            return num if self.defuzzification == "wtsum" else default
        return num if self.defuzzification == "wtsum" else num / total


def _linear(row: tuple[float, ...], x: Sequence[float]) -> float:
    """``p_1 x_1 + ... + p_n x_n + c`` for ``row = (p_1, ..., p_n, c)``."""
    z = row[-1]
    for p, xi in zip(row, x, strict=False):
        z += p * xi
    return z
