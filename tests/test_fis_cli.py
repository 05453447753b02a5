"""The ``afsmc fis`` commands: export, eval and plot, and their one-line errors with exit code 2."""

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
        (["fis", "export", "reaching", "/nonexistent/dir/x.fis"], "/nonexistent/dir/x.fis"),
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
