"""The notebooks in notebooks/: committed without outputs, and every cell runs headless."""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
NAMES = [path.stem for path in NOTEBOOKS]


def test_the_five_tutorial_notebooks_exist() -> None:
    """Quickstart, paper, fuzzy design, bring-your-own-robot and interactive notebooks are there."""
    assert [name[:3] for name in NAMES] == ["01_", "02_", "03_", "04_", "05_"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_is_committed_without_outputs(path: Path) -> None:
    """No code cell carries outputs or an execution count, and a duration parameter comes first."""
    book = nbformat.read(path, as_version=4)
    code = [cell for cell in book.cells if cell.cell_type == "code"]
    assert all(not cell.outputs and cell.execution_count is None for cell in code)
    assert "DURATION" in code[0].source


def test_notebooks_run_on_this_interpreter() -> None:
    """The ``python3`` kernel the notebooks name runs the project's own Python (the venv's)."""
    book = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("import sys; print(sys.executable)")])
    NotebookClient(book, timeout=60, kernel_name="python3").execute()
    assert book.cells[0].outputs[0]["text"].strip() == sys.executable


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_runs_without_error(path: Path, tmp_path: Path) -> None:
    """Every cell executes in a fresh kernel of this interpreter; a failing cell fails the test."""
    book = nbformat.read(path, as_version=4)
    client = NotebookClient(
        book,
        timeout=120,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}},
    )
    client.execute()
    errors = [out for cell in book.cells for out in cell.get("outputs", []) if out.output_type == "error"]
    assert not errors
