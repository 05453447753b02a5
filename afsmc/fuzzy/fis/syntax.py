"""The text of a .fis file, as MATLAB's readfis takes it: sections, fields, MF lines, numbers.

Tolerated as readfis tolerates them: ``%`` and ``#`` comment lines (fuzzylite writes
``#Code automatically generated with fuzzylite 6.0.``), blank lines, spaces around ``=``
and after ``,``, CRLF endings, unknown fields, MF lines numbered out of order or twice
(read in the order they stand, with a warning), and numbers written as MATLAB
expressions such as ``-pi/4`` (``pi``, ``Inf``, ``NaN``, ``eps``, ``+ - * / ^``).
"""

from __future__ import annotations

import ast
import math
import operator
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

from afsmc.core.exceptions import FisFormatError

_SECTION = re.compile(r"^\[(System|Input\d+|Output\d+|Rules)\]$")
_MF_KEY = re.compile(r"^MF(\d+)$")
_CONSTANTS = {
    "pi": math.pi,
    "Inf": math.inf,
    "inf": math.inf,
    "NaN": math.nan,
    "nan": math.nan,
    "eps": 2.0**-52,
}
_OPERATORS: dict[type, Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}


class FisWarning(UserWarning):
    """A .fis file has a quirk that MATLAB reads and afsmc reads alike (the message names the line)."""


@dataclass
class Section:
    """One ``[Name]`` block: its header line, its ``key=value`` fields, its MF lines and rows."""

    name: str
    line: int
    items: dict[str, tuple[int, str]] = field(default_factory=dict)
    mfs: list[tuple[int, str, str]] = field(default_factory=list)
    rows: list[tuple[int, str]] = field(default_factory=list)


def _evaluate(node: ast.expr) -> float:
    if (
        isinstance(node, ast.Constant)
        and isinstance(node.value, (int, float))
        and not isinstance(node.value, bool)
    ):
        return float(node.value)
    if isinstance(node, ast.Name) and node.id in _CONSTANTS:
        return _CONSTANTS[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        value = _evaluate(node.operand)
        return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
        return _OPERATORS[type(node.op)](_evaluate(node.left), _evaluate(node.right))
    raise ValueError("not an arithmetic expression")


def number(token: str) -> float:
    """One number of a vector: a float literal, or an arithmetic expression of MATLAB's constants.

    Raises:
        ValueError: Neither.
    """
    try:
        return float(token)
    except ValueError:
        pass
    try:
        return float(_evaluate(ast.parse(token.replace("^", "**"), mode="eval").body))
    except (SyntaxError, ValueError, ArithmeticError, RecursionError):
        raise ValueError(token) from None


class FisText:
    """The sections of a .fis file, each line checked for its form; errors and warnings name the line.

    Args:
        text: The file's text.
        source: The file's name, for messages.

    Raises:
        FisFormatError: A duplicate section or field, an unknown section, a line outside any
            section, a field line without ``=``.
    """

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.sections: dict[str, Section] = {}
        current: Section | None = None
        for number_, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line[0] in "%#":
                continue
            header = _SECTION.match(line)
            if header:
                if header.group(1) in self.sections:
                    raise self.error(number_, f"duplicate section [{header.group(1)}]")
                current = self.sections[header.group(1)] = Section(header.group(1), number_)
            elif line.startswith("["):
                raise self.error(
                    number_, f"unknown section {line} (known: [System], [InputN], [OutputN], [Rules])"
                )
            elif current is None:
                raise self.error(number_, "expected a section header such as [System]")
            elif current.name == "Rules":
                current.rows.append((number_, line))
            else:
                key, eq, value = line.partition("=")
                key = key.strip()
                if not eq:
                    raise self.error(number_, f"expected key=value in [{current.name}], got {line!r}")
                if _MF_KEY.match(key):
                    current.mfs.append((number_, key, value.strip()))
                elif key in current.items:
                    raise self.error(number_, f"duplicate field {key} in [{current.name}]")
                else:
                    current.items[key] = (number_, value.strip())

    def error(self, line: int, reason: str) -> FisFormatError:
        """A :class:`FisFormatError` for this file at ``line`` (0: the whole file)."""
        return FisFormatError(self.source, line, reason)

    def warn(self, line: int, message: str) -> None:
        """A :class:`FisWarning` naming this file and ``line``."""
        warnings.warn(FisWarning(f"{self.source}:{line}: {message}"), stacklevel=4)

    def section(self, name: str, why: str = "") -> Section:
        """The section ``[name]``, or FisFormatError saying it is missing."""
        try:
            return self.sections[name]
        except KeyError:
            raise self.error(0, f"missing section [{name}]{why}") from None

    def field(self, section: Section, key: str, default: str | None = None) -> tuple[int, str]:
        """``(line, value)`` of a field, quotes removed; ``default`` (at the header) if absent."""
        if key in section.items:
            line, value = section.items[key]
            return line, value[1:-1] if len(value) >= 2 and value[0] == value[-1] == "'" else value
        if default is None:
            raise self.error(section.line, f"missing field {key} in [{section.name}]")
        return section.line, default

    def integer(self, section: Section, key: str) -> int | None:
        """A whole, non-negative field such as ``NumMFs``, or None if absent."""
        if key not in section.items:
            return None
        line, value = self.field(section, key)
        try:
            count = int(value)
        except ValueError:
            raise self.error(line, f"{key} must be a whole number, got {value!r}") from None
        if count < 0:
            raise self.error(line, f"{key} must not be negative, got {count}")
        return count

    def numbers(self, line: int, text: str, what: str) -> list[float]:
        """The numbers of a vector such as ``[0 0.5 1]`` or ``[-pi/4 pi/4]``."""
        body = text.strip()
        if body.startswith("[") and body.endswith("]"):
            body = body[1:-1]
        try:
            return [number(tok) for tok in body.replace(",", " ").split()]
        except ValueError:
            raise self.error(line, f"{what} must be numbers, got {text!r}") from None

    def count(self, prefix: str, declared: int | None, what: str, line: int) -> int:
        """How many ``[InputN]`` (or ``[OutputN]``) sections there are, checked against ``NumInputs``."""
        present = sorted(int(name[len(prefix) :]) for name in self.sections if name.startswith(prefix))
        n = declared if declared is not None else len(present)
        if present != list(range(1, len(present) + 1)) or len(present) < n:
            missing = next(k for k in range(1, n + 2) if k not in present)
            if missing <= n:
                raise self.error(0, f"missing section [{prefix}{missing}] ({what}={n})")
        if len(present) > n:
            raise self.error(line, f"{what}={n} but the file has {len(present)} [{prefix}N] sections")
        return n
