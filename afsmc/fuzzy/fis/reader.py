"""Reading .fis files as MATLAB's readfis does: what recent and older MATLAB and fuzzylite write.

The format (see :mod:`afsmc.fuzzy.fis.writer` for the exact layout afsmc writes)::

    [System]
    Name='supervisor'
    Type='mamdani'
    NumInputs=2
    ...
    [Input1]
    Name='e'
    Range=[-0.01 0.01]
    NumMFs=7
    MF1='NB':'trimf',[-0.01 -0.01 -0.00666666666666667]
    ...
    [Rules]
    1 1, 4 (1) : 1

A rule line lists the term index of each input (0: not used, negative: NOT), then of
each output (negative: the complement of the set, Mamdani only), the weight in
parentheses, and the connective (1: AND, 2: OR). Beyond :mod:`~afsmc.fuzzy.fis.syntax`,
the reader accepts: indices and weights in any float layout (fuzzylite's ``1.000 , 2.000
(1.000) : 1``; an index must be whole), parameter vectors padded with trailing zeros to
the longest of the file (older MATLAB; a non-zero extra value is an error), inputs with
no sets (``NumMFs=0``), repeated set names (renamed ``name_k`` for the ``k``-th set, with
a warning), Sugeno output ranges of zero width, and universes that the sets leave
uncovered (evaluated: where no rule fires, the output is the middle of its range, with a
warning). Missing methods take MATLAB's defaults; a custom method (a function of the
user's) is refused, naming it. Every problem is a
:class:`~afsmc.core.exceptions.FisFormatError` naming the line. ``out_of_range``, ``default``
and ``resolution`` are not part of the format: a file read back has the defaults.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

from afsmc.core.exceptions import AfsmcError, FisFormatError, InvalidParameterError
from afsmc.fuzzy.defuzzify import AREA_METHODS, SUGENO_METHODS
from afsmc.fuzzy.fis.syntax import FisText, Section, number
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.membership import MEMBERSHIP_TYPES, MembershipFunction, membership_function, parameter_count
from afsmc.fuzzy.operators import Operators
from afsmc.fuzzy.rules import Rule, repeated_rule
from afsmc.fuzzy.sugeno import Linear, OutputFunction, SugenoOutput, SugenoSystem
from afsmc.fuzzy.variable import Variable

FuzzyInferenceSystem = MamdaniSystem | SugenoSystem

_MF = re.compile(r"^'(?P<name>[^']*)'\s*:\s*'(?P<type>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]$")
_RULE = re.compile(
    r"^(?P<ante>[^,()]*?)\s*,\s*(?P<cons>[^,()]*?)\s*\(\s*(?P<weight>[^)]*?)\s*\)\s*:\s*(?P<conn>\S+)$"
)
#: Each method field, MATLAB's built-in choices, and the default per system type.
_METHODS = {
    "AndMethod": (("min", "prod"), "min", "prod"),
    "OrMethod": (("max", "probor"), "max", "probor"),
    "ImpMethod": (("min", "prod"), "min", "prod"),
    "AggMethod": (("max", "sum", "probor"), "max", "sum"),
    "DefuzzMethod": (AREA_METHODS, "centroid", "wtaver"),
}


def _method(p: FisText, system: Section, key: str, kind: str) -> str:
    choices, mamdani, sugeno = _METHODS[key]
    if key == "DefuzzMethod" and kind == "sugeno":
        choices = SUGENO_METHODS
    line, value = p.field(system, key, mamdani if kind == "mamdani" else sugeno)
    if value.lower() not in choices:
        raise p.error(
            line,
            f"{key} {value!r} is not one of MATLAB's built-in methods ({', '.join(choices)}); "
            "a custom method cannot be read",
        )
    return value.lower()


def _trim(
    p: FisText, line: int, key: str, name: str, kind: str, params: list[float], count: int
) -> list[float]:
    """The first ``count`` parameters; older MATLAB pads every vector with zeros to the file's longest."""
    if len(params) < count:
        raise p.error(line, f"{key} {name!r}: {kind} takes {count} parameters, got {len(params)}")
    extra = params[count:]
    if any(v != 0.0 for v in extra):
        raise p.error(
            line,
            f"{key} {name!r}: {kind} takes {count} parameters; the extra values "
            f"{' '.join(f'{v:g}' for v in extra)} must be 0 (the padding of older MATLAB files)",
        )
    return params[:count]


def _function(
    p: FisText, line: int, key: str, name: str, kind: str, params: list[float], inputs: int
) -> MembershipFunction | OutputFunction:
    """A membership function, or (``inputs`` > 0) a Sugeno output's constant or linear function."""
    if inputs:
        if kind not in ("constant", "linear"):
            raise p.error(line, f"unknown Sugeno output function type {kind!r} (known: constant, linear)")
        if kind == "constant":
            return _trim(p, line, key, name, kind, params, 1)[0]
        values = _trim(p, line, key, name, kind, params, inputs + 1)
        return Linear(tuple(values[:-1]), values[-1])
    if kind not in MEMBERSHIP_TYPES:
        known = ", ".join(MEMBERSHIP_TYPES)
        raise p.error(line, f"unknown membership function type {kind!r} (known: {known})")
    return membership_function(kind, _trim(p, line, key, name, kind, params, parameter_count(kind)))


def _terms(p: FisText, section: Section, sugeno_inputs: int) -> dict[str, object]:
    """The MF lines of a variable, in the order they stand."""
    declared = p.integer(section, "NumMFs")
    if declared is not None and declared != len(section.mfs):
        line = section.items["NumMFs"][0]
        raise p.error(line, f"NumMFs={declared} but [{section.name}] has {len(section.mfs)} MF lines")
    terms: dict[str, object] = {}
    for k, (line, key, value) in enumerate(section.mfs, start=1):
        if key != f"MF{k}":
            p.warn(line, f"{key} is the MF line number {k} of [{section.name}]; read in order, as MF{k}")
        match = _MF.match(value)
        if not match:
            raise p.error(line, f"{key} must look like 'name':'trimf',[a b c], got {value!r}")
        name, kind = match.group("name"), match.group("type").strip().lower()
        params = p.numbers(line, match.group("params"), f"{key} parameters")
        if name in terms:
            renamed = f"{name}_{k}"
            while renamed in terms:
                renamed += "_"
            p.warn(line, f"[{section.name}] repeats the set name {name!r}; this set is read as {renamed!r}")
            name = renamed
        try:
            terms[name] = _function(p, line, key, name, kind, params, sugeno_inputs)
        except InvalidParameterError as exc:
            raise p.error(line, f"{key} {name!r}: {exc}") from None
    return terms


def _variable(p: FisText, section: Section, sugeno_inputs: int = 0) -> Variable | SugenoOutput:
    """An [InputN] or [OutputN] section; ``sugeno_inputs`` > 0 for a Sugeno output."""
    _, name = p.field(section, "Name")
    line, text = p.field(section, "Range")
    bounds = p.numbers(line, text, "Range")
    if len(bounds) != 2:
        raise p.error(line, f"Range must be [low high], got {text!r}")
    terms = _terms(p, section, sugeno_inputs)
    try:
        if sugeno_inputs:
            return SugenoOutput(name, (bounds[0], bounds[1]), terms)  # type: ignore[arg-type]
        return Variable(name, (bounds[0], bounds[1]), terms)  # type: ignore[arg-type]
    except InvalidParameterError as exc:
        raise p.error(line, str(exc)) from None


def _index(p: FisText, line: int, token: str, what: str) -> int:
    """A term index written in any float layout (``4``, ``4.000``, ``-1e0``); it must be whole."""
    try:
        value = number(token)
    except ValueError:
        raise p.error(line, f"{what} must be a number, got {token!r}") from None
    if not math.isfinite(value) or value != int(value):
        raise p.error(line, f"{what} must be a whole number, got {token!r}")
    return int(value)


def _rule(
    p: FisText, line: int, text: str, inputs: Sequence[Variable], outputs: Sequence[Variable | SugenoOutput]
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
    try:
        weight = number(match.group("weight"))
    except ValueError:
        raise p.error(line, f"rule weight must be a number, got {match.group('weight')!r}") from None
    conn = match.group("conn")
    connective = _index(p, line, conn, "rule connective") if re.fullmatch(r"[-+.\deE]+", conn) else 0
    if connective not in (1, 2):
        raise p.error(line, f"rule connective must be 1 (AND) or 2 (OR), got {conn!r}")
    antecedent: dict[str, str] = {}
    consequent: dict[str, str] = {}
    negated = []
    for variables, tokens, role, target in (
        (inputs, ante, "input", antecedent),
        (outputs, cons, "output", consequent),
    ):
        for var, token in zip(variables, tokens, strict=True):
            k = _index(p, line, token, f"rule index of {role} {var.name}")
            if abs(k) > len(var.terms):
                raise p.error(line, f"{role} {var.name} has {len(var.terms)} terms, rule uses index {k}")
            if k:
                target[var.name] = var.terms[abs(k) - 1]
                if k < 0:
                    negated.append(var.name)
    if not antecedent or not consequent:
        raise p.error(line, "a rule needs at least one input and one output index other than 0")
    try:
        return Rule(antecedent, consequent, weight, "and" if connective == 1 else "or", negated)
    except InvalidParameterError as exc:
        raise p.error(line, str(exc)) from None


def _rules(
    p: FisText, section: Section, inputs: Sequence[Variable], outputs: Sequence[Variable | SugenoOutput]
) -> list[Rule]:
    """The rule lines in order; a rule that repeats an earlier one is refused at its line, before the
    lines after it are read (so a file of repeated rules costs no more than its distinct ones)."""
    rules: list[Rule] = []
    seen: dict[tuple[object, ...], int] = {}
    for k, (line, text) in enumerate(section.rows):
        rule = _rule(p, line, text, inputs, outputs)
        first = seen.setdefault(rule.key(), k)
        if first != k:
            raise p.error(line, str(repeated_rule(k, rule, first)))
        rules.append(rule)
    return rules


def parse_fis(text: str, source: str = "<string>") -> FuzzyInferenceSystem:
    """A Mamdani or Sugeno system from the text of a .fis file.

    Warns:
        FisWarning: For each quirk that is read as MATLAB reads it (a repeated set name, MF
            lines out of order), naming the line.

    Raises:
        FisFormatError: A missing section or field, a wrong count, an unknown type or
            method, a bad membership function or rule line; the message names the line.
    """
    p = FisText(text, source)
    system = p.section("System")
    type_line, kind = p.field(system, "Type", "mamdani")
    kind = kind.lower()
    if kind not in ("mamdani", "sugeno"):
        raise p.error(type_line, f"Type must be 'mamdani' or 'sugeno' (a type-1 system), got {kind!r}")
    _, name = p.field(system, "Name", Path(source).stem)
    n_in = p.count(
        "Input", p.integer(system, "NumInputs"), "NumInputs", system.items.get("NumInputs", (0,))[0]
    )
    n_out = p.count(
        "Output", p.integer(system, "NumOutputs"), "NumOutputs", system.items.get("NumOutputs", (0,))[0]
    )
    if n_in == 0 or n_out == 0:
        raise p.error(system.line, "a system needs at least one [InputN] and one [OutputN] section")
    inputs = [_variable(p, p.section(f"Input{k}")) for k in range(1, n_in + 1)]
    sugeno = n_in if kind == "sugeno" else 0
    outputs = [_variable(p, p.section(f"Output{k}"), sugeno) for k in range(1, n_out + 1)]
    rules_section = p.section("Rules")
    declared = p.integer(system, "NumRules")
    if declared is not None and declared != len(rules_section.rows):  # before any rule is read
        raise p.error(
            system.items["NumRules"][0],
            f"NumRules={declared} but [Rules] has {len(rules_section.rows)} rule lines",
        )
    rules = _rules(p, rules_section, inputs, outputs)  # type: ignore[arg-type]
    and_m, or_m, defuzz = (_method(p, system, key, kind) for key in ("AndMethod", "OrMethod", "DefuzzMethod"))
    if kind == "sugeno":  # implication and aggregation do not apply to Sugeno systems
        operators = Operators(and_m, or_m)  # type: ignore[arg-type]
    else:
        imp, agg = _method(p, system, "ImpMethod", kind), _method(p, system, "AggMethod", kind)
        operators = Operators(and_m, or_m, imp, agg)  # type: ignore[arg-type]
    try:
        if kind == "sugeno":
            return SugenoSystem(name, inputs, outputs, rules, operators, defuzz, uncovered="allow")  # type: ignore[arg-type]
        return MamdaniSystem(name, inputs, outputs, rules, operators, defuzz, uncovered="allow")  # type: ignore[arg-type]
    except AfsmcError as exc:
        raise p.error(_line_of(exc, p, rules_section), str(exc)) from None


def _line_of(exc: AfsmcError, p: FisText, rules: Section) -> int:
    """The line a construction error points at: the rule, or the variable."""
    field = str(getattr(exc, "field", ""))
    match = re.match(r"rules\[(\d+)\]", field)
    if match:
        return rules.rows[int(match.group(1))][0]
    for section in p.sections.values():
        if section.items.get("Name", (0, ""))[1].strip("'") == field.split(".")[0]:
            return section.line
    return 0


def read_fis(path: str | os.PathLike[str]) -> FuzzyInferenceSystem:
    """Read a .fis file (MATLAB's or fuzzylite's).

    The text is read as UTF-8, or else as Latin-1 (older MATLAB files are not UTF-8).

    Raises:
        FisFormatError: The file cannot be read, or is malformed (see :func:`parse_fis`).
    """
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise FisFormatError(str(path), 0, f"cannot read: {exc}") from exc
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return parse_fis(text, str(path))
