"""The documentation: the MkDocs site builds strictly, and the README's examples run as written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site of ``mkdocs build --strict``, notebooks not executed (tests/test_notebooks.py runs them)."""
    folder = tmp_path_factory.mktemp("site") / "site"
    env = {**os.environ, "AFSMC_DOCS_EXECUTE": "false", "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(folder)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return folder


def test_docs_build_strictly(site: Path) -> None:
    """``mkdocs build --strict`` succeeds and renders the pages, the tutorials and the API reference."""
    for page in ("index.html", "theory/index.html", "cli/index.html", "viewer/index.html", "api/index.html"):
        assert (site / page).is_file(), page
    assert len(list((site / "tutorials").glob("*/index.html"))) == 5
    api = (site / "api" / "index.html").read_text(encoding="utf-8")
    assert "run_scenario" in api and "LiveViewer" in api
    fuzzy = (site / "fuzzy" / "index.html").read_text(encoding="utf-8")
    embedded = (ROOT / "docs" / "fuzzy.md").read_text(encoding="utf-8").count("](img/")
    assert embedded >= 3 and fuzzy.count("<img") == embedded  # the fuzzy page shows its figures


def test_a_broken_link_or_anchor_fails_the_strict_build() -> None:
    """mkdocs.yml makes every link check a warning, and strict mode makes a warning an error."""
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    assert "strict: true" in text
    for check in ("omitted_files", "absolute_links", "unrecognized_links", "anchors"):
        assert f"  {check}: warn" in text


def test_math_is_served_by_the_site_and_typeset_offline(site: Path) -> None:
    """No page asks a CDN for MathJax; in Chromium without a network every formula of the theory and
    decisions pages is typeset from the site's own copy."""
    import re

    from browser_support import start_browser, stop_browser, wait_for

    for page in site.rglob("*.html"):
        scripts = re.findall(r'<script[^>]*src="([^"]*)"', page.read_text(encoding="utf-8"))
        assert not [s for s in scripts if "mathjax" in s.lower() and "//" in s], page
    assert (site / "assets" / "mathjax" / "tex-svg-full.js").stat().st_size > 1_000_000
    driver = start_browser()
    try:
        for page in ("theory/index.html", "decisions/index.html"):
            driver.get((site / page).as_uri())
            typeset = wait_for(driver, "document.querySelectorAll('.arithmatex mjx-container').length")
            spans, raw = driver.execute_script(
                "const s = [...document.querySelectorAll('.arithmatex')];"
                "return [s.length, s.filter(e => !e.querySelector('mjx-container')).length];"
            )
            assert spans > 20 and typeset >= spans and raw == 0, (page, spans, typeset, raw)
    finally:
        stop_browser(driver)


def test_docs_nav_lists_every_page_once() -> None:
    """The nav hook puts each Markdown page and notebook in the nav exactly once."""
    sys.path.insert(0, str(ROOT))
    try:
        from mkdocs_hooks import on_config
    finally:
        sys.path.remove(str(ROOT))
    nav = on_config({"docs_dir": str(ROOT / "docs")})["nav"]
    entries = [v for item in nav for v in item.values()]
    flat = [e for entry in entries for e in (entry if isinstance(entry, list) else [entry])]
    expected = {p.name for p in (ROOT / "docs").glob("*.md")}
    expected |= {f"tutorials/{p.name}" for p in (ROOT / "notebooks").glob("*.ipynb")}
    assert sorted(flat) == sorted(expected)
    assert flat[0] == "index.md"


def test_readme_python_examples_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's Python blocks run as written (durations shortened) and their runs track."""
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    code = "\n".join(blocks).replace("duration=2.0", "duration=0.2")
    code = code.replace(
        'afsmc.run_scenario("tracking", "afsmc")', 'afsmc.run_scenario("tracking", "afsmc", duration=0.2)'
    )
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, Any] = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["result"].status == "ok"
    assert namespace["plan"].loop.delay == 1
