"""Straight-line C code from scalar arithmetic, with the literals of the model folded in.

A :data:`Scalar` is a number known when the code is generated (a ``float``) or the name of
a C expression known only at run time (a ``str``: ``"q[2]"``, ``"t17"``). :class:`Code`
combines them: an operation whose operands are all numbers gives a number, a zero factor
drops its term, a unit factor disappears, and anything else becomes one
``const double tN = ...;`` line. Generating the algorithms of :mod:`afsmc.codegen` through it
unrolls them for one model: a joint placement's zeros and ones, an inertia's zero products
and the zero velocity of the base cost nothing at run time.

Sums keep the order in which their terms are given (C compilers do not reassociate without
``-ffast-math``), and no literal is rounded other than by the operations Python does in
double precision, which are the ones C does.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence

#: A value known at generation (a number) or at run time (the C expression that holds it).
Scalar = float | str
#: A term c·a·b of :meth:`Code.dot`: a number c (±1 for a plain sum) and two factors.
Term = tuple[float, Scalar, Scalar]

#: A literal within this of 0 or ±1 in a joint placement is taken exactly (see :func:`snapped`).
SNAP = 1e-15


def literal(value: float) -> str:
    """``value`` as a C double literal that reads back to the same bits."""
    if not math.isfinite(value):
        raise ValueError(f"no C literal for {value!r}")
    text = repr(float(value))
    return f"({text})" if text.startswith("-") else text


def snapped(value: float) -> float:
    """``value`` with the rounding noise of a rotation removed: within :data:`SNAP` of 0, 1 or -1 it is that.

    URDF angles such as π/2 give cos = 6.1e-17 where the rotation means 0; taking it as 0
    changes the result by about that much relative, and lets the product vanish.
    """
    for exact in (0.0, 1.0, -1.0):
        if abs(value - exact) <= SNAP:
            return exact
    return float(value)


def _text(value: Scalar) -> str:
    return literal(value) if isinstance(value, float) else value


class Code:
    """Lines of straight-line C, each a new temporary, built from :data:`Scalar` arithmetic.

    Args:
        prefix: Name stem of the temporaries (``t`` gives ``t0``, ``t1``, ...).
    """

    def __init__(self, prefix: str = "t") -> None:
        self.prefix = prefix
        self.lines: list[str] = []
        self._count = 0

    def let(self, expression: str) -> str:
        """A new temporary holding ``expression``; its name."""
        name = f"{self.prefix}{self._count}"
        self._count += 1
        self.lines.append(f"const double {name} = {expression};")
        return name

    def value(self, value: Scalar) -> Scalar:
        """A number as it is; a run-time expression held in a temporary unless it is a name already."""
        if isinstance(value, float) or _NAME.fullmatch(value):
            return value
        return self.let(value)

    def call(self, function: str, argument: Scalar) -> Scalar:
        """``function(argument)`` (a libm function of one double): a number if the argument is one."""
        if isinstance(argument, float):
            return float(getattr(math, function)(argument))
        return self.let(f"{function}({argument})")

    def dot(self, terms: Iterable[Term], constant: Scalar = 0.0) -> Scalar:
        """``constant + Σ c·a·b`` over the terms (c, a, b), in that order, zero terms dropped, numbers folded.

        c is a number (±1 for a plain sum or difference). A product of numbers is folded;
        the additions are folded only when every term is a number, so that a run-time sum
        adds in the order given.
        """
        products = (_product(c, a, b) for c, a, b in [(1.0, constant, 1.0), *terms])
        parts = [p for p in products if p is not None]
        if not parts:
            return 0.0
        if all(isinstance(p, float) for p in parts):
            total = 0.0
            for p in parts:
                total += p  # type: ignore[operator]
            return total
        signed = [_signed(p) for p in parts]
        if len(signed) == 1 and signed[0][0] == "+":
            return self.value(signed[0][1])
        text = ("-" if signed[0][0] == "-" else "") + signed[0][1]
        for sign, part in signed[1:]:
            text += f" {sign} {part}"
        return self.let(text)

    def add(self, a: Scalar, b: Scalar) -> Scalar:
        """a + b."""
        return self.dot([(1.0, a, 1.0), (1.0, b, 1.0)])

    def sub(self, a: Scalar, b: Scalar) -> Scalar:
        """a − b."""
        return self.dot([(1.0, a, 1.0), (-1.0, b, 1.0)])

    def mul(self, a: Scalar, b: Scalar) -> Scalar:
        """a · b."""
        return self.dot([(1.0, a, b)])

    def div(self, a: Scalar, b: Scalar) -> Scalar:
        """a / b (b must not be the number 0)."""
        if isinstance(a, float) and isinstance(b, float):
            return a / b
        if a == 0.0:
            return 0.0
        if b == 1.0:
            return a
        return self.let(f"{_text(a)} / {_text(b)}")

    def assign(self, target: str, value: Scalar) -> None:
        """``target = value;`` (an output array element)."""
        self.lines.append(f"{target} = {_text(value)};")

    def used_lines(self) -> list[str]:
        """The lines that lead to an output: temporaries nothing reads are left out."""
        temporary = re.compile(rf"\b{re.escape(self.prefix)}[0-9]+\b")
        needed: set[str] = set()
        kept: list[str] = []
        for line in reversed(self.lines):
            if line.startswith("const double "):
                name = line.split()[2]
                if name not in needed:
                    continue
                line_reads = temporary.findall(line.split("=", 1)[1])
            else:
                line_reads = temporary.findall(line)
            needed.update(line_reads)
            kept.append(line)
        return kept[::-1]


_NAME = re.compile(r"[A-Za-z_][A-Za-z_0-9]*(\[[0-9]+\])?")


def _signed(term: tuple[str, str] | float) -> tuple[str, str]:
    """A term as (sign, C text)."""
    if isinstance(term, float):
        return ("+", literal(term)) if term >= 0.0 else ("-", literal(-term))
    return term


def _product(c: float, a: Scalar, b: Scalar) -> tuple[str, str] | float | None:
    """The term c·a·b as (sign, C text), a number, or ``None`` when it is zero."""
    if c == 0.0 or a == 0.0 or b == 0.0:
        return None
    if isinstance(a, float):
        a, b = b, a
    if isinstance(a, float) and isinstance(b, float):
        return c * a * b
    if isinstance(b, float):  # a is run-time: fold c into the number
        factor = c * b
        if abs(factor) == 1.0:
            return ("+" if factor > 0 else "-", str(a))
        return ("+" if factor > 0 else "-", f"{a} * {literal(abs(factor))}")
    product = f"{a} * {b}"
    if abs(c) == 1.0:
        return ("+" if c > 0 else "-", product)
    return ("+" if c > 0 else "-", f"{product} * {literal(abs(c))}")


def vector(code: Code, values: Sequence[Scalar]) -> list[Scalar]:
    """Each value held in a temporary when it is an expression (numbers stay numbers)."""
    return [code.value(v) for v in values]
