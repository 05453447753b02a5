"""The notebooks in notebooks/: committed without outputs, every cell runs headless, figures show."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from pathlib import Path

import nbformat
import pytest
from markdown_tables import broken_tables
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
NAMES = [path.stem for path in NOTEBOOKS]
#: A cell that calls a plotting function (afsmc.plotting's, afsmc.fuzzy.plotting's, pyplot's).
PLOTTING = re.compile(r"\bplot_\w+\(|\bplt\.")
#: A cell whose value (its last line) is a figure made by a plotting function.
FIGURE_VALUE = re.compile(r"^plot_\w+\(.*\)$")


@pytest.fixture(scope="module")
def executed(tmp_path_factory: pytest.TempPathFactory) -> Callable[[Path], nbformat.NotebookNode]:
    """Each notebook executed once in a fresh kernel of this interpreter, for all the tests below."""
    cache: dict[Path, nbformat.NotebookNode] = {}

    def run(path: Path) -> nbformat.NotebookNode:
        if path not in cache:
            book = nbformat.read(path, as_version=4)
            folder = tmp_path_factory.mktemp(path.stem)
            client = NotebookClient(
                book, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(folder)}}
            )
            with pytest.MonkeyPatch.context() as env:  # the kernel inherits it: short runs
                env.setenv("AFSMC_NOTEBOOK_QUICK", "1")
                client.execute()
            cache[path] = book
        return cache[path]

    return run


def _images(cell: nbformat.NotebookNode) -> int:
    return sum("image/png" in out.get("data", {}) for out in cell.get("outputs", []))


def test_the_five_tutorial_notebooks_exist() -> None:
    """Quickstart, paper, fuzzy design, bring-your-own-robot and interactive notebooks are there."""
    assert [name[:3] for name in NAMES] == ["01_", "02_", "03_", "04_", "05_"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_is_committed_without_outputs(path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """No code cell carries outputs or an execution count, and the first sets the duration: full
    length for a person, short only when the tests ask for it (AFSMC_NOTEBOOK_QUICK=1)."""
    book = nbformat.read(path, as_version=4)
    code = [cell for cell in book.cells if cell.cell_type == "code"]
    assert all(not cell.outputs and cell.execution_count is None for cell in code)
    assert "DURATION" in code[0].source and "AFSMC_NOTEBOOK_QUICK" in code[0].source
    monkeypatch.delenv("AFSMC_NOTEBOOK_QUICK", raising=False)
    values: dict[str, object] = {}
    exec(code[0].source, values)  # the parameter cell as a person runs it, without the variable
    duration = values.get("DURATION", values.get("DURATION_SCALE"))
    assert isinstance(duration, float) and duration >= 1.0


def test_notebooks_run_on_this_interpreter() -> None:
    """The ``python3`` kernel the notebooks name runs the project's own Python (the venv's)."""
    book = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("import sys; print(sys.executable)")])
    NotebookClient(book, timeout=60, kernel_name="python3").execute()
    assert book.cells[0].outputs[0]["text"].strip() == sys.executable


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_runs_without_error(path: Path, executed: Callable[[Path], nbformat.NotebookNode]) -> None:
    """Every cell executes in a fresh kernel of this interpreter; a failing cell fails the test."""
    book = executed(path)
    errors = [out for cell in book.cells for out in cell.get("outputs", []) if out.output_type == "error"]
    assert not errors


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_figures_show_as_images(
    path: Path, executed: Callable[[Path], nbformat.NotebookNode]
) -> None:
    """A notebook that plots has image/png outputs, and a cell whose value is a figure shows it once."""
    book = executed(path)
    code = [cell for cell in book.cells if cell.cell_type == "code"]
    if any(PLOTTING.search(cell.source) for cell in code):
        assert sum(_images(cell) for cell in code) > 0
    for cell in code:
        if FIGURE_VALUE.match(cell.source.strip().splitlines()[-1]):
            assert _images(cell) == 1, cell.source


@pytest.mark.parametrize("path", NOTEBOOKS, ids=NAMES)
def test_notebook_markdown_tables_render_whole(
    path: Path, executed: Callable[[Path], nbformat.NotebookNode]
) -> None:
    """The Markdown cells and every Markdown output (notebook 02's tables) render with every table whole."""
    book = executed(path)
    texts = [cell.source for cell in book.cells if cell.cell_type == "markdown"]
    for cell in book.cells:
        for out in cell.get("outputs", []):
            texts.append(out.get("data", {}).get("text/markdown", ""))
    assert not [problem for text in texts for problem in broken_tables(text)]
    if path.stem.startswith("02_"):
        assert sum("peak \\|τ\\|/effort" in text for text in texts) == 2  # both scenarios' tables
