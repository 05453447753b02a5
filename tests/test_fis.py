"""Tests of afsmc.fuzzy.fis: MATLAB's .fis files read, written, round-tripped, refused."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from afsmc import InvalidParameterError
from afsmc.core.exceptions import FisFormatError
from afsmc.fuzzy import (
    Gaussian,
    GeneralizedBell,
    Linear,
    MamdaniSystem,
    Operators,
    Rule,
    Sigmoid,
    SugenoOutput,
    SugenoSystem,
    Trapezoidal,
    Triangular,
    Variable,
    format_fis,
    parse_fis,
    reaching_law,
    read_fis,
    supervisor,
    uniform_partition,
    write_fis,
)

DATA = Path(__file__).parent / "data"
MATLAB_SUPERVISOR = DATA / "supervisor_matlab.fis"
SEED = 17


def _points(system: MamdaniSystem | SugenoSystem, n: int = 300) -> np.ndarray:
    rng = np.random.default_rng(SEED)
    lows = np.array([v.low for v in system.inputs])
    highs = np.array([v.high for v in system.inputs])
    return rng.uniform(lows - 0.1 * (highs - lows), highs + 0.1 * (highs - lows), (n, len(lows)))


def test_matlab_file_of_the_supervisor_reads_without_edits() -> None:
    """The supervisor as MATLAB writes it reads as a 2-input, 49-rule Mamdani system with centroid."""
    system = read_fis(MATLAB_SUPERVISOR)
    assert isinstance(system, MamdaniSystem)
    assert system.name == "supervisor" and system.defuzzification == "centroid"
    assert [v.name for v in system.inputs] == ["e", "e_dot"] and system.outputs[0].name == "kf"
    assert system.inputs[0].universe == (-0.01, 0.01) and system.outputs[0].universe == (4000.0, 7500.0)
    assert len(system.rules) == 49 and system.operators == Operators("min", "max", "min", "max")
    fourth = system.rules[3]  # the line "1 4, 7 (1) : 1": e is NB and e_dot is Z, then kf is VVB
    assert dict(fourth.antecedent) == {"e": "NB", "e_dot": "Z"} and dict(fourth.consequent) == {"kf": "VVB"}


def test_matlab_file_evaluates_as_the_papers_supervisor_with_centroid() -> None:
    """The MATLAB file's outputs equal afsmc's supervisor with centroid defuzzification (1e-9 relative)."""
    system = read_fis(MATLAB_SUPERVISOR)
    ours = supervisor().to_mamdani("centroid")
    points = _points(system)
    np.testing.assert_allclose(system.evaluate(points), ours.evaluate(points), rtol=1e-9)


@pytest.mark.parametrize("factory", [reaching_law, supervisor], ids=["reaching", "supervisor"])
@pytest.mark.parametrize("form", ["sugeno", "centroid", "mom"])
def test_papers_systems_round_trip(tmp_path: Path, factory, form: str) -> None:  # type: ignore[no-untyped-def]
    """The paper's systems written and read back evaluate identically (bit for bit)."""
    grid = factory()
    system = grid.to_sugeno() if form == "sugeno" else grid.to_mamdani(form)
    back = read_fis(write_fis(system, tmp_path / "system.fis"))
    assert type(back) is type(system)
    points = _points(system)
    np.testing.assert_array_equal(back.evaluate(points), system.evaluate(points))
    if form == "sugeno":
        np.testing.assert_allclose(back.evaluate(points)[:, 0], grid(points[:, 0], points[:, 1]), atol=1e-9)


def _rich_mamdani() -> MamdaniSystem:
    a = Variable(
        "a",
        (-1.0, 1.0),
        {
            "left": Trapezoidal(-math.inf, -math.inf, -0.5, 0.0),
            "mid": Gaussian(0.3, 0.0),
            "right": Sigmoid(8.0, 0.4),
        },
    )
    b = Variable("b", (0.0, 5.0), {"low": GeneralizedBell(1.5, 2.0, 0.0), "high": Triangular(1.0, 5.0, 5.0)})
    y = uniform_partition("y", 0.0, 1.0, 3)
    z = Variable("z", (-2.0, 2.0), {"n": Trapezoidal(-3.0, -2.0, -1.0, 0.5), "p": Triangular(-0.5, 1.0, 2.5)})
    rules = [
        Rule({"a": "left", "b": "low"}, {"y": "mf1", "z": "n"}),
        Rule({"a": "mid"}, {"y": "mf2"}, weight=0.75),
        Rule({"a": "right", "b": "high"}, {"z": "p"}, connective="or"),
        Rule({"a": "mid", "b": "high"}, {"y": "mf3", "z": "p"}, negated=["a"], weight=0.3),
    ]
    ops = Operators("prod", "probor", "prod", "sum")
    return MamdaniSystem("rich", [a, b], [y, z], rules, ops, "bisector")


def _rich_sugeno() -> SugenoSystem:
    base = _rich_mamdani()
    y = SugenoOutput("y", (-1.0, 3.0), {"c": 0.25, "l": Linear((1.5, -0.25), 1.0), "k": -1e-5})
    rules = [
        Rule({"a": "left", "b": "low"}, {"y": "c"}),
        Rule({"a": "mid"}, {"y": "l"}, weight=0.5),
        Rule({"b": "high", "a": "right"}, {"y": "k"}, connective="or", negated=["b"]),
    ]
    return SugenoSystem("tsk", base.inputs, [y], rules, Operators("min", "max"), "wtsum")


@pytest.mark.parametrize("factory", [_rich_mamdani, _rich_sugeno], ids=["mamdani", "sugeno"])
def test_every_feature_round_trips(factory) -> None:  # type: ignore[no-untyped-def]
    """All MF types, shoulders, weights, OR, NOT, don't-care, two outputs and the methods round-trip."""
    system = factory()
    text = format_fis(system)
    back = parse_fis(text)
    assert format_fis(back) == text
    points = _points(system)
    np.testing.assert_array_equal(back.evaluate(points), system.evaluate(points))


def test_written_file_has_matlabs_layout() -> None:
    """The writer's text has MATLAB's sections, fields and rule lines (e.g. '1 4, 7 (1) : 1')."""
    text = format_fis(supervisor().to_mamdani("centroid"))
    for line in ("[System]", "Type='mamdani'", "Version=2.0", "NumRules=49", "DefuzzMethod='centroid'"):
        assert line + "\n" in text
    assert "[Input2]\nName='e_dot'\nRange=[-0.01 0.01]\nNumMFs=7\nMF1='NB':'trimf',[-0.01 -0.01 " in text
    assert "MF1='VVS':'trimf',[4000 4000 4583.333333333333]\n" in text
    assert "\n1 4, 7 (1) : 1\n" in text and text.endswith("7 7, 4 (1) : 1\n")


def test_center_average_mamdani_cannot_be_written(tmp_path: Path) -> None:
    """MATLAB has no center-average Mamdani method: writing one raises and writes nothing."""
    target = tmp_path / "out.fis"
    with pytest.raises(
        InvalidParameterError, match=r"^defuzzification must be one that MATLAB's .fis format"
    ):
        write_fis(reaching_law().to_mamdani(), target)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_the_old_file_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """If the final rename fails, the existing file is untouched and no temporary file is left."""
    target = tmp_path / "out.fis"
    target.write_text("old")

    def broken(*args: object) -> None:
        raise OSError("disk full")

    monkeypatch.setattr("afsmc.core.files.os.replace", broken)
    with pytest.raises(OSError, match="disk full"):
        write_fis(reaching_law().to_sugeno(), target)
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["out.fis"]


def test_missing_folders_are_created_and_a_file_in_the_way_is_refused(tmp_path: Path) -> None:
    """write_fis creates missing folders (with the umask's permissions); a file where a folder goes raises."""
    target = write_fis(reaching_law().to_sugeno(), tmp_path / "new" / "x.fis")
    assert target.is_file() and (target.stat().st_mode & 0o777) == 0o666 & ~_umask()
    (tmp_path / "blocker").write_text("")
    under_a_file = r"^output must be a path under folders \(.*blocker is a file\)"
    with pytest.raises(InvalidParameterError, match=under_a_file):
        write_fis(reaching_law().to_sugeno(), tmp_path / "blocker" / "x.fis")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_reader_is_lenient_where_matlab_is() -> None:
    """Comments, CRLF endings, absent counts and unknown fields are accepted; defaults are MATLAB's."""
    text = (
        "% written by hand\r\n[System]\r\nName='tiny'\r\nFutureField=3\r\n\r\n[Input1]\r\nName='x'\r\n"
        "Range=[0 1]\r\nMF1='lo':'trimf',[0 0 1]\r\nMF2='hi':'trimf',[0 1 1]\r\n\r\n[Output1]\r\nName='y'\r\n"
        "Range=[0 10]\r\nMF1='a':'trapmf',[0 0 2 5]\r\nMF2='b':'trimf',[5 10 10]\r\n\r\n[Rules]\r\n"
        "1, 1 (1) : 1\r\n2, 2 (0.5) : 1\r\n"
    )
    system = parse_fis(text)
    assert isinstance(system, MamdaniSystem) and system.defuzzification == "centroid"
    assert system.rules[1].weight == 0.5 and np.isfinite(system(0.3))


def test_missing_file_raises_fis_format_error(tmp_path: Path) -> None:
    """A file that cannot be read raises FisFormatError naming it."""
    with pytest.raises(FisFormatError, match=r"missing\.fis: cannot read"):
        read_fis(tmp_path / "missing.fis")


def _line_of(text: str, start: str) -> int:
    return next(k for k, line in enumerate(text.splitlines(), start=1) if line.startswith(start))


FIXTURE = MATLAB_SUPERVISOR.read_text()
#: (how to break the file, the line to blame (or the text that starts it), the message).
MALFORMED = {
    "missing-rules": (lambda t: t[: t.index("[Rules]")], 0, r"missing section \[Rules\]"),
    "missing-input": (
        lambda t: t.replace("[Input2]", "[Output9]"),
        0,
        r"missing section \[Input2\] \(NumInputs=2\)",
    ),
    "extra-input": (
        lambda t: t.replace(
            "[Output1]", "[Input3]\nName='w'\nRange=[0 1]\nMF1='a':'trimf',[0 0 1]\n\n[Output1]"
        ),
        "NumInputs",
        r"NumInputs=2 but the file has 3 \[InputN\] sections",
    ),
    "mf-count": (
        lambda t: t.replace("MF7='PB':'trimf',[0.00666666666666667 0.01 0.0133333333333333]\n", "", 1),
        "NumMFs",
        r"NumMFs=7 but \[Input1\] has 6 MF lines",
    ),
    "rule-count": (
        lambda t: t.replace("NumRules=49", "NumRules=50"),
        "NumRules",
        r"NumRules=50 but \[Rules\] has 49",
    ),
    "mf-type": (
        lambda t: t.replace("MF4='Z':'trimf'", "MF4='Z':'rampmf'", 1),
        "MF4='Z'",
        r"unknown membership function type 'rampmf' \(known: trimf, trapmf",
    ),
    "mf-order": (
        lambda t: t.replace("[-0.00333333333333333 0 0.00333333333333333]", "[0.1 0 0.2]", 1),
        "MF4='Z'",
        r"MF4 'Z': trimf must be finite, a <= b <= c",
    ),
    "mf-syntax": (
        lambda t: t.replace("MF4='Z':'trimf',[", "MF4='Z' 'trimf' [", 1),
        "MF4=",
        r"MF4 must look like",
    ),
    "rule-syntax": (
        lambda t: t.replace("1 4, 7 (1) : 1", "1 4 7 (1) : 1"),
        "1 4 7",
        r"rule line must look like",
    ),
    "rule-arity": (
        lambda t: t.replace("1 4, 7 (1) : 1", "1, 7 (1) : 1"),
        "1, 7",
        r"rule needs 2 input and 1 output",
    ),
    "rule-index": (
        lambda t: t.replace("1 4, 7 (1) : 1", "1 9, 7 (1) : 1"),
        "1 9,",
        r"input e_dot has 7 terms, rule uses index 9",
    ),
    "rule-connective": (
        lambda t: t.replace("1 4, 7 (1) : 1", "1 4, 7 (1) : 3"),
        "1 4, 7",
        r"connective must be 1",
    ),
    "rule-weight": (
        lambda t: t.replace("1 4, 7 (1) : 1", "1 4, 7 (2) : 1"),
        "1 4, 7",
        r"rule\.weight must be",
    ),
    "rule-duplicate": (
        lambda t: t.replace("1 5, 6 (1) : 1", "1 4, 7 (0.5) : 1"),
        "1 4, 7 (0.5)",
        r"rules\[4\] must be distinct from rules\[3\]",
    ),
    "range": (
        lambda t: t.replace("Range=[4000 7500]", "Range=[7500 4000]"),
        "Range=[7500",
        r"kf\.universe must",
    ),
    "type": (
        lambda t: t.replace("Type='mamdani'", "Type='fuzzy'"),
        "Type=",
        r"Type must be 'mamdani' or 'sugeno'",
    ),
    "defuzz": (
        lambda t: t.replace("'centroid'", "'cog'"),
        "DefuzzMethod",
        r"DefuzzMethod 'cog' is not one of MATLAB's built-in methods \(centroid, bisector, mom, som, lom\)",
    ),
    "aggregation": (
        lambda t: t.replace("AggMethod='max'", "AggMethod='myagg'"),
        "AggMethod",
        r"AggMethod 'myagg' is not one of MATLAB's built-in methods \(max, sum, probor\); a custom method",
    ),
    "section": (lambda t: t.replace("[Rules]", "[Rulez]"), "[Rulez]", r"unknown section \[Rulez\]"),
    "preamble": (lambda t: "Name='x'\n" + t, 1, r"expected a section header such as \[System\]"),
    "no-equals": (
        lambda t: t.replace("Version=2.0", "Version 2.0"),
        "Version",
        r"expected key=value in \[System\]",
    ),
}


OLDER = (Path(__file__).parent / "data" / "layouts" / "old_matlab_pendulum.fis").read_text()
#: The same, for a file in the layout of older MATLAB releases.
OLDER_MALFORMED = {
    "extra-parameter": (
        lambda t: t.replace("[-10 -6 -2 0]", "[-10 -6 -2 5]"),
        "MF1='push_left'",
        r"MF1 'push_left': trimf takes 3 parameters; the extra values 5 must be 0",
    ),
    "short-vector": (
        lambda t: t.replace("[-4 0 4 0]", "[-4 0]"),
        "MF2='hold'",
        r"MF2 'hold': trimf takes 3 parameters, got 2",
    ),
    "fractional-index": (
        lambda t: t.replace("2 1, 1 (1) : 1", "1.5 1, 1 (1) : 1"),
        "1.5 1",
        r"rule index of input angle must be a whole number, got '1.5'",
    ),
    "expression": (lambda t: t.replace("[-pi/2 pi/2]", "[-pi/2 sqrt(2)]"), "Range", r"Range must be numbers"),
    "custom-method": (
        lambda t: t.replace("AndMethod = 'min'", "AndMethod = 'my_and'"),
        "AndMethod",
        r"AndMethod 'my_and' is not one of MATLAB's built-in methods \(min, prod\); a custom method cannot",
    ),
    "type-2": (
        lambda t: t.replace("Type = 'mamdani'", "Type = 'mamdanitype2'"),
        "Type",
        r"Type must be 'mamdani' or 'sugeno' \(a type-1 system\), got 'mamdanitype2'",
    ),
    "connective": (
        lambda t: t.replace("1 2, 2 (0.7) : 2", "1 2, 2 (0.7) : 2.5"),
        "1 2, 2 (0.7)",
        r"rule connective must be a whole number, got '2.5'",
    ),
}


CASES = [(FIXTURE, MALFORMED, case) for case in MALFORMED] + [
    (OLDER, OLDER_MALFORMED, c) for c in OLDER_MALFORMED
]


@pytest.mark.parametrize(("fixture", "table", "case"), CASES, ids=[c for _, _, c in CASES])
def test_malformed_file_names_the_line(fixture: str, table: dict[str, tuple[object, ...]], case: str) -> None:
    """Each kind of malformed file raises FisFormatError naming the offending line (0: the whole file)."""
    breaker, where, message = table[case]
    text = breaker(fixture)  # type: ignore[operator]
    line = where if isinstance(where, int) else _line_of(text, where)
    with pytest.raises(FisFormatError, match=message) as info:  # type: ignore[arg-type]
        parse_fis(text, "bad.fis")
    assert info.value.line == line
    assert str(info.value).startswith(f"bad.fis:{line}: " if line else "bad.fis: ")


def test_a_repeated_rule_stops_the_reading_at_its_line() -> None:
    """700 000 copies of a rule are refused at the first copy: a broken line after it is never read."""
    head, rules = FIXTURE.split("[Rules]\n")
    first = rules.splitlines()[0]
    text = head.replace("NumRules=49", "NumRules=700050") + "[Rules]\n" + rules
    text += "\n".join([first] * 700_000) + "\nnot a rule at all\n"
    with pytest.raises(FisFormatError, match=r"rules\[49\] must be distinct from rules\[0\]") as info:
        parse_fis(text, "big.fis")
    assert info.value.line == _line_of(text, "[Rules]") + 50


def test_a_wrong_rule_count_is_refused_before_any_rule_is_read() -> None:
    """NumRules that disagrees with the rule lines is the error, even when a rule line is broken."""
    text = FIXTURE.replace("1 4, 7 (1) : 1", "1 4 7 broken").replace("NumRules=49", "NumRules=50")
    with pytest.raises(FisFormatError, match=r"NumRules=50 but \[Rules\] has 49 rule lines"):
        parse_fis(text, "bad.fis")
