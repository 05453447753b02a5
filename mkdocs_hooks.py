"""MkDocs hook: the site's nav, built from the pages that exist (others may add pages).

Known pages come first in reading order, then any other Markdown page alphabetically, then
the notebooks of ``docs/tutorials`` (a link to ``notebooks/``), then the API reference.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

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
    return config
