"""The ``afsmc fis`` commands: export, eval, explain and plot, and their one-line errors with exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from afsmc.cli import main
from afsmc.fuzzy import MamdaniSystem, SugenoSystem, reaching_law, read_fis, supervisor

MATLAB_SUPERVISOR = Path(__file__).parent / "data" / "supervisor_matlab.fis"


def _printed(capsys: pytest.CaptureFixture[str]) -> dict[str, float]:
    lines = capsys.readouterr().out.strip().splitlines()
    return {name: float(value) for name, _, value in (line.partition(" = ") for line in lines)}


def test_export_writes_the_papers_law_as_its_sugeno_equivalent(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`fis export reaching F` writes a Sugeno file that evaluates like the paper's center-average law."""
    target = tmp_path / "reaching.fis"
    assert main(["fis", "export", "reaching", str(target)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert isinstance(read_fis(target), SugenoSystem)
    assert main(["fis", "eval", str(target), "--input", "0.3", "-0.45"]) == 0
    assert _printed(capsys)["u_f"] == pytest.approx(float(reaching_law()(0.3, -0.45)), abs=1e-10)


def test_export_with_a_mamdani_defuzzifier(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`fis export supervisor F --defuzz centroid` writes the Mamdani system that eval then evaluates."""
    target = tmp_path / "supervisor.fis"
    assert main(["fis", "export", "supervisor", str(target), "--defuzz", "centroid"]) == 0
    capsys.readouterr()
    system = read_fis(target)
    assert isinstance(system, MamdaniSystem) and system.defuzzification == "centroid"
    assert main(["fis", "eval", str(target), "--input", "0.004", "-0.002"]) == 0
    expected = supervisor().to_mamdani("centroid").evaluate_scalar(0.004, -0.002)
    assert _printed(capsys)["K_f"] == pytest.approx(expected, rel=1e-12)


def test_eval_reads_a_matlab_file(capsys: pytest.CaptureFixture[str]) -> None:
    """`fis eval` evaluates the MATLAB-written supervisor, and --defuzz overrides its method."""
    assert main(["fis", "eval", str(MATLAB_SUPERVISOR), "--input", "0.004", "-0.002"]) == 0
    centroid = _printed(capsys)["kf"]
    assert centroid == pytest.approx(
        supervisor().to_mamdani("centroid").evaluate_scalar(0.004, -0.002), rel=1e-9
    )
    assert main(["fis", "eval", str(MATLAB_SUPERVISOR), "--input", "0.004", "-0.002", "--defuzz", "mom"]) == 0
    assert _printed(capsys)["kf"] != centroid


def test_plot_writes_the_sets_and_the_surface(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`fis plot supervisor --out DIR` writes one PNG per variable and the control surface."""
    assert main(["fis", "plot", "supervisor", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        "supervisor_sets_K_f.png",
        "supervisor_sets_e.png",
        "supervisor_sets_e_dot.png",
        "supervisor_surface.png",
    ]
    assert all((tmp_path / n).read_bytes().startswith(b"\x89PNG") for n in names)
    assert capsys.readouterr().out.count("wrote") == 4


def test_plot_accepts_a_fis_file(tmp_path: Path) -> None:
    """`fis plot FILE.fis` draws any .fis file, named after the file."""
    assert main(["fis", "plot", str(MATLAB_SUPERVISOR), "--out", str(tmp_path / "figs")]) == 0
    assert (tmp_path / "figs" / "supervisor_matlab_surface.png").is_file()


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["fis", "eval", str(MATLAB_SUPERVISOR), "--input", "0.1"], "2 values (e, e_dot)"),
        (["fis", "eval", "missing.fis", "--input", "0", "0"], "missing.fis: cannot read"),
        (["fis", "eval", str(MATLAB_SUPERVISOR), "--input", "0", "0", "--defuzz", "wtsum"], "--defuzz"),
        (["fis", "export", "reaching", str(MATLAB_SUPERVISOR / "x.fis")], f"{MATLAB_SUPERVISOR} is a file"),
        (["fis", "export", "bogus", "x.fis"], "bogus"),
        (["fis", "plot", "bogus.fis"], "bogus.fis"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    argv: list[str], field: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A user's mistake prints one `afsmc: error:` line naming the offending value and exits with 2."""
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(argv))
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("afsmc") and field in err[0]


def test_malformed_file_error_names_file_and_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A malformed .fis file is reported in one line as FILE:LINE: reason."""
    bad = tmp_path / "bad.fis"
    bad.write_text(MATLAB_SUPERVISOR.read_text().replace("MF4='Z':'trimf'", "MF4='Z':'rampmf'", 1))
    assert main(["fis", "eval", str(bad), "--input", "0", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(
        f"afsmc: error: {bad}:21: unknown membership function type 'rampmf'"
    )


GAP = Path(__file__).parent / "data" / "layouts" / "gap_service.fis"


def test_eval_reads_negative_numbers_in_any_layout(capsys: pytest.CaptureFixture[str]) -> None:
    """`--input 0.004 -2e-3` is two values, not an option: K_f is the paper's supervisor there."""
    assert main(["fis", "eval", "supervisor", "--input", "0.004", "-2e-3"]) == 0
    assert _printed(capsys)["K_f"] == pytest.approx(supervisor()(0.004, -0.002), rel=1e-12)
    assert main(["fis", "eval", "reaching", "--input", "-.5", "-1E-1"]) == 0
    assert _printed(capsys)["u_f"] == pytest.approx(reaching_law()(-0.5, -0.1), rel=1e-12)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "abc"])
def test_input_that_is_not_a_finite_number_is_refused(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    """`--input nan nan` (or inf, or a word) is refused in one line, exit code 2: no `K_f = nan`."""
    with pytest.raises(SystemExit) as exc:
        main(["fis", "eval", "supervisor", "--input", value, value])
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert exc.value.code == 2 and captured.out == ""
    assert len(err) == 1 and "argument --input" in err[0] and repr(value) in err[0]


def test_explain_prints_the_decision_of_a_paper_system(capsys: pytest.CaptureFixture[str]) -> None:
    """`fis explain supervisor --input 0.004 -0.002` prints the four rules that fire and K_f = 6166.67."""
    assert main(["fis", "explain", "supervisor", "--input", "0.004", "-0.002"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("supervisor (mamdani) at e = 0.004, e_dot = -0.002\n")
    assert out.count(" THEN K_f IS ") == 4 and out.rstrip().endswith("K_f = 6166.67 (center-average)")


def test_explain_in_a_gap_warns_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """In a file's gap, explain says no rule fired and stderr carries one `afsmc: warning:` line."""
    assert main(["fis", "explain", str(GAP), "--input", "5", "2"]) == 0
    captured = capsys.readouterr()
    assert "no rule fired" in captured.out and "tip = 10 (centroid)" in captured.out
    err = captured.err.strip().splitlines()
    assert err == [
        "afsmc: warning: gap: no rule fired for output tip, which takes its default 10"
        " (warned once per system)"
    ]


def test_plot_with_input_draws_the_decision(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`fis plot FILE --input X Y` writes the aggregated output set of that decision as a PNG."""
    assert main(["fis", "plot", str(GAP), "--input", "1", "2", "--out", str(tmp_path)]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["gap_service_decision_tip.png"]
    assert (tmp_path / "gap_service_decision_tip.png").read_bytes().startswith(b"\x89PNG")
    assert capsys.readouterr().out.startswith("wrote ")


def test_explain_needs_one_value_per_input(capsys: pytest.CaptureFixture[str]) -> None:
    """Too few values for explain is one error line naming the inputs, exit code 2."""
    assert main(["fis", "explain", "supervisor", "--input", "0.1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "2 values (e, e_dot)" in err[0]
