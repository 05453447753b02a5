"""MATLAB Fuzzy Logic Toolbox .fis files: read and write Mamdani and Sugeno systems.

The format, as MATLAB's ``writefis`` produces it::

    [System]
    Name='supervisor'
    Type='mamdani'
    Version=2.0
    NumInputs=2
    NumOutputs=1
    NumRules=49
    AndMethod='min'
    OrMethod='max'
    ImpMethod='min'
    AggMethod='max'
    DefuzzMethod='centroid'

    [Input1]
    Name='e'
    Range=[-0.01 0.01]
    NumMFs=7
    MF1='NB':'trimf',[-0.01 -0.01 -0.00666666666666667]
    ...

    [Rules]
    1 1, 4 (1) : 1

A rule line lists the term index of each input (0: not used, negative: NOT), then of
each output, the weight in parentheses, and the connective (1: AND, 2: OR). The reader
checks every section, count and line, and reports the first problem as a
:class:`~afsmc.core.exceptions.FisFormatError` with its line number. Unknown keys of a section
are ignored, for files from newer MATLAB releases. ``out_of_range``, ``default`` and
``resolution`` are not part of the format: a file read back has the defaults.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path

from afsmc.core.exceptions import AfsmcError, FisFormatError, InvalidParameterError, UnknownNameError
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.membership import MEMBERSHIP_TYPES, membership_function
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rules import Rule
from afsmc.fuzzy.sugeno import Linear, OutputFunction, SugenoOutput, SugenoSystem
from afsmc.fuzzy.variable import Variable

FuzzyInferenceSystem = MamdaniSystem | SugenoSystem

_SECTION = re.compile(r"^\[(System|Input\d+|Output\d+|Rules)\]$")
_MF = re.compile(r"^'(?P<name>[^']*)'\s*:\s*'(?P<type>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]$")
_RULE = re.compile(
    r"^(?P<ante>[-+\d\s]+?)\s*,\s*(?P<cons>[-+\d\s]+?)\s*\((?P<weight>[^)]*)\)\s*:\s*(?P<conn>\S+)$"
)
_DEFAULTS = {
    "mamdani": ("min", "max", "min", "max", "centroid"),
    "sugeno": ("prod", "probor", "prod", "sum", "wtaver"),
}


class _Section:
    """One ``[Name]`` block: its header line and its ``key=value`` lines."""

    def __init__(self, name: str, line: int) -> None:
        self.name = name
        self.line = line
        self.items: dict[str, tuple[int, str]] = {}
        self.rows: list[tuple[int, str]] = []


class _Parser:
    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.sections: dict[str, _Section] = {}
        current: _Section | None = None
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.startswith("%"):
                continue
            header = _SECTION.match(line)
            if header:
                if header.group(1) in self.sections:
                    raise self.error(number, f"duplicate section [{header.group(1)}]")
                current = self.sections[header.group(1)] = _Section(header.group(1), number)
            elif line.startswith("["):
                raise self.error(
                    number, f"unknown section {line} (known: [System], [InputN], [OutputN], [Rules])"
                )
            elif current is None:
                raise self.error(number, "expected a section header such as [System]")
            elif current.name == "Rules":
                current.rows.append((number, line))
            else:
                key, eq, value = line.partition("=")
                if not eq:
                    raise self.error(number, f"expected key=value in [{current.name}], got {line!r}")
                key = key.strip()
                if key in current.items:
                    raise self.error(number, f"duplicate field {key} in [{current.name}]")
                current.items[key] = (number, value.strip())

    def error(self, line: int, reason: str) -> FisFormatError:
        return FisFormatError(self.source, line, reason)

    def section(self, name: str, why: str = "") -> _Section:
        try:
            return self.sections[name]
        except KeyError:
            raise self.error(0, f"missing section [{name}]{why}") from None

    def field(self, section: _Section, key: str, default: str | None = None) -> tuple[int, str]:
        if key in section.items:
            line, value = section.items[key]
            return line, value[1:-1] if len(value) >= 2 and value[0] == value[-1] == "'" else value
        if default is None:
            raise self.error(section.line, f"missing field {key} in [{section.name}]")
        return section.line, default

    def integer(self, section: _Section, key: str) -> int | None:
        if key not in section.items:
            return None
        line, value = self.field(section, key)
        try:
            number = int(value)
        except ValueError:
            raise self.error(line, f"{key} must be a whole number, got {value!r}") from None
        if number < 0:
            raise self.error(line, f"{key} must not be negative, got {number}")
        return number

    def numbers(self, line: int, text: str, what: str) -> list[float]:
        body = text.strip()
        if body.startswith("[") and body.endswith("]"):
            body = body[1:-1]
        try:
            return [float(tok) for tok in body.replace(",", " ").split()]
        except ValueError:
            raise self.error(line, f"{what} must be numbers, got {text!r}") from None

    def count(self, prefix: str, declared: int | None, what: str, line: int) -> int:
        present = sorted(int(name[len(prefix) :]) for name in self.sections if name.startswith(prefix))
        n = declared if declared is not None else len(present)
        if present != list(range(1, len(present) + 1)) or len(present) < n:
            missing = next(k for k in range(1, n + 2) if k not in present)
            if missing <= n:
                raise self.error(0, f"missing section [{prefix}{missing}] ({what}={n})")
        if len(present) > n:
            raise self.error(line, f"{what}={n} but the file has {len(present)} [{prefix}N] sections")
        return n

    def functions(self, section: _Section, sugeno_output: int = 0) -> tuple[dict[str, object], int]:
        """The MF<k> lines of a variable; ``sugeno_output`` > 0 means constant/linear terms."""
        keys = sorted((k for k in section.items if re.fullmatch(r"MF\d+", k)), key=lambda k: int(k[2:]))
        declared = self.integer(section, "NumMFs")
        if [int(k[2:]) for k in keys] != list(range(1, len(keys) + 1)):
            raise self.error(
                section.line, f"[{section.name}] must number its sets MF1, MF2, ... without gaps"
            )
        if declared is not None and declared != len(keys):
            line = section.items["NumMFs"][0]
            raise self.error(line, f"NumMFs={declared} but [{section.name}] has {len(keys)} MF lines")
        if not keys:
            raise self.error(section.line, f"[{section.name}] has no membership functions")
        terms: dict[str, object] = {}
        for key in keys:
            line, value = section.items[key]
            match = _MF.match(value)
            if not match:
                raise self.error(line, f"{key} must look like 'name':'trimf',[a b c], got {value!r}")
            name, kind = match.group("name"), match.group("type")
            params = self.numbers(line, match.group("params"), f"{key} parameters")
            if name in terms:
                raise self.error(line, f"duplicate term name {name!r} in [{section.name}]")
            try:
                terms[name] = (
                    _output_function(kind, params, sugeno_output)
                    if sugeno_output
                    else membership_function(kind, params)
                )
            except UnknownNameError:
                known = "constant, linear" if sugeno_output else ", ".join(MEMBERSHIP_TYPES)
                raise self.error(
                    line, f"unknown membership function type {kind!r} (known: {known})"
                ) from None
            except InvalidParameterError as exc:
                raise self.error(line, f"{key} {name!r}: {exc}") from None
        return terms, section.line

    def variable(self, section: _Section, sugeno_inputs: int = 0) -> Variable | SugenoOutput:
        """An [InputN] or [OutputN] section; ``sugeno_inputs`` > 0 for a Sugeno output."""
        _, name = self.field(section, "Name")
        line, text = self.field(section, "Range")
        bounds = self.numbers(line, text, "Range")
        if len(bounds) != 2:
            raise self.error(line, f"Range must be [low high], got {text!r}")
        terms, _ = self.functions(section, sugeno_inputs)
        try:
            if sugeno_inputs:
                return SugenoOutput(name, (bounds[0], bounds[1]), terms)  # type: ignore[arg-type]
            return Variable(name, (bounds[0], bounds[1]), terms)  # type: ignore[arg-type]
        except InvalidParameterError as exc:
            raise self.error(line, str(exc)) from None

    def input_variable(self, section: _Section) -> Variable:
        """An [InputN] section."""
        var = self.variable(section)
        assert isinstance(var, Variable)  # sugeno_inputs = 0 builds a Variable
        return var


def _output_function(kind: str, params: list[float], inputs: int) -> OutputFunction:
    if kind == "constant":
        if len(params) != 1:
            raise InvalidParameterError("constant", params, "1 parameter")
        return params[0]
    if kind == "linear":
        if len(params) != inputs + 1:
            raise InvalidParameterError("linear", params, f"{inputs + 1} parameters (one per input, then c)")
        return Linear(tuple(params[:-1]), params[-1])
    raise UnknownNameError("output function type", kind, ("constant", "linear"))


def parse_fis(text: str, source: str = "<string>") -> FuzzyInferenceSystem:
    """A Mamdani or Sugeno system from the text of a .fis file.

    Raises:
        FisFormatError: A missing section or field, a wrong count, an unknown type or
            method, a bad membership function or rule line; the message names the line.
    """
    p = _Parser(text, source)
    system = p.section("System")
    type_line, kind = p.field(system, "Type", "mamdani")
    kind = kind.lower()
    if kind not in _DEFAULTS:
        raise p.error(type_line, f"Type must be 'mamdani' or 'sugeno', got {kind!r}")
    _, name = p.field(system, "Name", Path(source).stem)
    n_in = p.count(
        "Input", p.integer(system, "NumInputs"), "NumInputs", system.items.get("NumInputs", (0,))[0]
    )
    n_out = p.count(
        "Output", p.integer(system, "NumOutputs"), "NumOutputs", system.items.get("NumOutputs", (0,))[0]
    )
    if n_in == 0 or n_out == 0:
        raise p.error(system.line, "a system needs at least one [InputN] and one [OutputN] section")
    inputs = [p.input_variable(p.section(f"Input{k}")) for k in range(1, n_in + 1)]
    outputs = [
        p.variable(p.section(f"Output{k}"), n_in if kind == "sugeno" else 0) for k in range(1, n_out + 1)
    ]
    rules_section = p.section("Rules")
    rules = [_rule(p, line, text, inputs, outputs) for line, text in rules_section.rows]
    declared = p.integer(system, "NumRules")
    if declared is not None and declared != len(rules):
        raise p.error(
            system.items["NumRules"][0], f"NumRules={declared} but [Rules] has {len(rules)} rule lines"
        )
    methods = [
        p.field(system, key, default)
        for key, default in zip(
            ("AndMethod", "OrMethod", "ImpMethod", "AggMethod", "DefuzzMethod"), _DEFAULTS[kind], strict=True
        )
    ]
    (and_line, and_m), (or_line, or_m), (imp_line, imp_m), (agg_line, agg_m), (dfz_line, dfz_m) = methods
    if kind == "sugeno":
        imp_m, agg_m = "min", "max"  # not used by Sugeno systems
    try:
        operators = Operators(and_m, or_m, imp_m, agg_m)  # type: ignore[arg-type]
    except InvalidParameterError as exc:
        line = {
            "and_method": and_line,
            "or_method": or_line,
            "implication": imp_line,
            "aggregation": agg_line,
        }[exc.field]
        raise p.error(line, f"unsupported method: {exc}") from None
    try:
        if kind == "sugeno":
            return SugenoSystem(name, inputs, outputs, rules, operators, dfz_m)  # type: ignore[arg-type]
        return MamdaniSystem(name, inputs, outputs, rules, operators, dfz_m)  # type: ignore[arg-type]
    except AfsmcError as exc:
        raise p.error(_line_of(exc, p, dfz_line, rules_section), str(exc)) from None


def _line_of(exc: AfsmcError, p: _Parser, defuzz_line: int, rules: _Section) -> int:
    """The line a construction error points at: the rule, the variable, or the method."""
    field = str(getattr(exc, "field", ""))
    match = re.match(r"rules\[(\d+)\]", field)
    if match:
        return rules.rows[int(match.group(1))][0]
    if field == "defuzzification":
        return defuzz_line
    for section in p.sections.values():
        if section.items.get("Name", (0, ""))[1].strip("'") == field.split(".")[0]:
            return section.line
    return 0


def _rule(
    p: _Parser, line: int, text: str, inputs: Sequence[Variable], outputs: Sequence[Variable | SugenoOutput]
) -> Rule:
    match = _RULE.match(text)
    if not match:
        raise p.error(line, f"rule line must look like '1 4, 7 (1) : 1', got {text!r}")
    ante, cons = match.group("ante").split(), match.group("cons").split()
    if len(ante) != len(inputs) or len(cons) != len(outputs):
        raise p.error(
            line,
            f"rule needs {len(inputs)} input and {len(outputs)} output indices, "
            f"got {len(ante)} and {len(cons)}",
        )
    weight_text, conn = match.group("weight").strip(), match.group("conn")
    try:
        weight = float(weight_text)
    except ValueError:
        raise p.error(line, f"rule weight must be a number, got {weight_text!r}") from None
    if conn not in ("1", "2"):
        raise p.error(line, f"rule connective must be 1 (AND) or 2 (OR), got {conn!r}")
    antecedent, consequent, negated = {}, {}, []
    for var, token in zip(inputs, ante, strict=True):
        k = int(token)
        if abs(k) > len(var.terms):
            raise p.error(line, f"input {var.name} has {len(var.terms)} terms, rule uses index {k}")
        if k:
            antecedent[var.name] = var.terms[abs(k) - 1]
            if k < 0:
                negated.append(var.name)
    for out, token in zip(outputs, cons, strict=True):
        k = int(token)
        if k < 0:
            raise p.error(line, f"negated consequents are not supported (output {out.name}, index {k})")
        if k > len(out.terms):
            raise p.error(line, f"output {out.name} has {len(out.terms)} terms, rule uses index {k}")
        if k:
            consequent[out.name] = out.terms[k - 1]
    if not antecedent or not consequent:
        raise p.error(line, "a rule needs at least one input and one output index other than 0")
    try:
        return Rule(antecedent, consequent, weight, "and" if conn == "1" else "or", negated)
    except InvalidParameterError as exc:
        raise p.error(line, str(exc)) from None


def read_fis(path: str | os.PathLike[str]) -> FuzzyInferenceSystem:
    """Read a MATLAB .fis file.

    Raises:
        FisFormatError: The file cannot be read, or is malformed (see :func:`parse_fis`).
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise FisFormatError(str(path), 0, f"cannot read: {exc}") from exc
    return parse_fis(text, str(path))
