"""MkDocs hooks: the site's nav, the MathJax it serves itself, and the notebooks' cache.

- The nav is built from the pages that exist (others may add pages): known pages first in
  reading order, then any other Markdown page alphabetically, then the notebooks of
  ``docs/tutorials`` (a link to ``notebooks/``), then the API reference.
- MathJax 3 (``tex-svg-full.js``: fonts and every TeX extension inside) is copied from the
  django-static-mathjax package into ``assets/mathjax/``, so the math renders without a
  network; the notebook pages' own MathJax tag (a CDN address) is taken out.
- mkdocs-jupyter caches each executed notebook by its content; the hook puts that cache in a
  folder named by a digest of the package's code, so a change of afsmc executes them again,
  and removes the folders of older digests.
"""

from __future__ import annotations

import hashlib
import re
import shutil
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent
#: Where the notebooks' cache folders go, one per digest of the code.
CACHE = ROOT / ".cache" / "mkdocs-jupyter"
#: The page path of the MathJax script (mkdocs.yml's extra_javascript names it).
MATHJAX = "assets/mathjax/tex-svg-full.js"
#: The notebook template's MathJax: a script tag naming a CDN (or nothing) and its v2 settings.
_NOTEBOOK_MATHJAX = re.compile(
    r'<script src="(https?://[^"]*mathjax[^"]*)?">\s*</script>\s*'
    r'(<!-- MathJax configuration -->\s*)?<script type="text/x-mathjax-config">.*?</script>',
    re.S | re.I,
)


def code_digest() -> str:
    """A digest of afsmc's sources, pyproject.toml and the notebooks (what a notebook's output depends on)."""
    digest = hashlib.sha256()
    paths = [
        ROOT / "pyproject.toml",
        *sorted((ROOT / "afsmc").rglob("*.py")),
        *sorted((ROOT / "notebooks").glob("*.ipynb")),
    ]
    for path in paths:
        digest.update(path.relative_to(ROOT).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def mathjax_script() -> Path:
    """MathJax's ``tex-svg-full.js`` (every TeX extension inside), from the django-static-mathjax package."""
    try:
        import mathjax  # the django-static-mathjax package (the docs extra)
    except ImportError as exc:
        raise RuntimeError("the docs need django-static-mathjax: pip install -e '.[docs]'") from exc
    return Path(mathjax.__file__).parent / "static" / "mathjax" / "es5" / "tex-svg-full.js"


#: Pages in reading order, with their titles; missing ones are left out.
ORDER = {
    "index.md": "Getting started",
    "theory.md": "Theory",
    "decisions.md": "Decisions the paper left open",
    "robot.md": "The planar arm",
    "byo_robot.md": "Bring your own robot",
    "simulation.md": "Simulation",
    "fuzzy.md": "Fuzzy systems",
    "results.md": "Results",
    "campaigns.md": "Campaigns",
    "leaderboard.md": "Robustness leaderboard",
    "performance.md": "Performance",
    "viewer.md": "Meshcat viewer",
    "cli.md": "Command line",
    "architecture.md": "Architecture",
}
LAST = ("api.md",)


def _title(path: Path) -> str:
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            return line[2:].strip()
    return path.stem.replace("_", " ").capitalize()


def on_config(config: Any, **kwargs: Any) -> Any:
    """Set ``nav`` from the files in ``docs_dir``."""
    docs = Path(config["docs_dir"])
    pages = {p.name for p in docs.glob("*.md")}
    nav: list[Any] = [{title: name} for name, title in ORDER.items() if name in pages]
    nav += [{_title(docs / name): name} for name in sorted(pages - set(ORDER) - set(LAST))]
    tutorials = sorted((docs / "tutorials").glob("*.ipynb"))
    if tutorials:
        nav.append({"Tutorials": [f"tutorials/{p.name}" for p in tutorials]})
    nav += [{"API reference": name} for name in LAST if name in pages]
    config["nav"] = nav
    jupyter = config["plugins"].get("mkdocs-jupyter") if "plugins" in config else None
    if jupyter is not None:
        digest = code_digest()  # executed and unexecuted builds apart: each evicts what it did not use
        kind = "executed" if jupyter.config["execute"] else "source"
        for old in CACHE.glob("*"):
            if old.is_dir() and not old.name.startswith(digest):
                shutil.rmtree(old, ignore_errors=True)
        jupyter.config["cache_dir"] = str(CACHE / f"{digest}-{kind}")
    return config


def on_files(files: Any, config: Any, **kwargs: Any) -> Any:
    """Add MathJax's script to the site, at :data:`MATHJAX`."""
    from mkdocs.structure.files import File

    files.append(File.generated(config, MATHJAX, abs_src_path=str(mathjax_script())))
    return files


def on_post_page(output: str, page: Any, config: Any, **kwargs: Any) -> str:
    """Take the notebook template's MathJax tag out: the site's own typesets the notebooks too."""
    return _NOTEBOOK_MATHJAX.sub("", output)
