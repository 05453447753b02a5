"""Writing MATLAB .fis files, in the layout of MATLAB's ``writefis`` (see :mod:`afsmc.fuzzy.fis.reader`).

Numbers are written with the fewest digits that read back to the same double, so a
system written and read back evaluates identically. The file appears complete or not at
all (afsmc's one output writer, :mod:`afsmc.core.files`).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.files import write_text
from afsmc.fuzzy.mamdani import MamdaniSystem
from afsmc.fuzzy.membership import MembershipFunction
from afsmc.fuzzy.rules import Rule
from afsmc.fuzzy.sugeno import Linear, SugenoOutput, SugenoSystem
from afsmc.fuzzy.variable import Variable


def _number(x: float) -> str:
    """A float as MATLAB reads it back exactly: ``4000``, ``-0.01``, ``1e-05``, ``-Inf``."""
    if x in (float("inf"), float("-inf")):
        return "Inf" if x > 0 else "-Inf"
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _vector(values: tuple[float, ...] | list[float]) -> str:
    return "[" + " ".join(_number(v) for v in values) + "]"


def _name(kind: str, name: str) -> str:
    if "'" in name or "\n" in name or "\r" in name:
        raise InvalidParameterError(kind, name, "a name without quotes or line breaks")
    return f"'{name}'"


def _rule_line(
    rule: Rule,
    inputs: tuple[str, ...],
    in_terms: list[tuple[str, ...]],
    outputs: list[tuple[str, tuple[str, ...]]],
) -> str:
    idx = _indices(rule, dict(rule.antecedent), zip(inputs, in_terms, strict=True))
    outs = _indices(rule, dict(rule.consequent), outputs)
    connective = "1" if rule.connective == "and" else "2"
    return f"{idx}, {outs} ({_number(rule.weight)}) : {connective}"


def _indices(rule: Rule, named: dict[str, str], variables: Iterable[tuple[str, tuple[str, ...]]]) -> str:
    """The rule's index of each variable's term: 0 if it names none, negative for NOT."""
    indices = []
    for name, terms in variables:
        k = terms.index(named[name]) + 1 if name in named else 0
        indices.append(str(-k if name in rule.negated else k))
    return " ".join(indices)


def format_fis(system: MamdaniSystem | SugenoSystem) -> str:
    """The text of a .fis file for a Mamdani or Sugeno system.

    Raises:
        InvalidParameterError: A Mamdani system with center-average defuzzification, which
            MATLAB's format cannot express (write ``system.to_sugeno()``, its exact
            equivalent), or a name containing a quote or a line break.
    """
    ops = system.operators
    if isinstance(system, MamdaniSystem):
        if system.defuzzification == "center-average":
            raise InvalidParameterError(
                "defuzzification",
                "center-average",
                "one that MATLAB's .fis format knows for Mamdani systems "
                "(centroid, bisector, mom, som, lom); write system.to_sugeno(), its exact equivalent",
            )
        kind, imp, agg = "mamdani", ops.implication, ops.aggregation
    else:
        kind, imp, agg = "sugeno", "prod", "sum"
    lines = [
        "[System]",
        f"Name={_name('name', system.name)}",
        f"Type='{kind}'",
        "Version=2.0",
        f"NumInputs={len(system.inputs)}",
        f"NumOutputs={len(system.outputs)}",
        f"NumRules={len(system.rules)}",
        f"AndMethod='{ops.and_method}'",
        f"OrMethod='{ops.or_method}'",
        f"ImpMethod='{imp}'",
        f"AggMethod='{agg}'",
        f"DefuzzMethod='{system.defuzzification}'",
    ]
    for k, var in enumerate(system.inputs, start=1):
        lines += ["", f"[Input{k}]", *_variable_lines(var)]
    outputs: tuple[Variable | SugenoOutput, ...] = system.outputs
    for k, out in enumerate(outputs, start=1):
        lines += [
            "",
            f"[Output{k}]",
            f"Name={_name('output', out.name)}",
            f"Range={_vector([out.low, out.high])}",
        ]
        lines.append(f"NumMFs={len(out.terms)}")
        for m, (term, f) in enumerate(zip(out.terms, out.functions, strict=True), start=1):
            if isinstance(f, Linear):
                body = f"'linear',{_vector([*f.coefficients, f.constant])}"
            elif isinstance(f, MembershipFunction):
                body = f"'{f.matlab_name}',{_vector(f.params)}"
            else:
                body = f"'constant',{_vector([f])}"
            lines.append(f"MF{m}={_name('term', term)}:{body}")
    in_names = tuple(v.name for v in system.inputs)
    in_terms = [v.terms for v in system.inputs]
    out_terms = [(v.name, v.terms) for v in system.outputs]
    lines += ["", "[Rules]", *(_rule_line(r, in_names, in_terms, out_terms) for r in system.rules)]
    return "\n".join(lines) + "\n"


def _variable_lines(var: Variable) -> list[str]:
    lines = [
        f"Name={_name('input', var.name)}",
        f"Range={_vector([var.low, var.high])}",
        f"NumMFs={len(var)}",
    ]
    for m, (term, mf) in enumerate(var, start=1):
        lines.append(f"MF{m}={_name('term', term)}:'{mf.matlab_name}',{_vector(mf.params)}")
    return lines


def write_fis(system: MamdaniSystem | SugenoSystem, path: str | os.PathLike[str]) -> Path:
    """Write a system as a MATLAB .fis file (complete or not at all); returns the path.

    Missing folders are created; the file is written through
    :func:`afsmc.core.files.write_text` (temporary file, rename, the umask's permissions).

    Raises:
        InvalidParameterError: The system cannot be expressed in the format (see
            :func:`format_fis`), or the path is empty, a folder, or below a file; nothing
            is written then.
    """
    return write_text(Path(path), format_fis(system))
