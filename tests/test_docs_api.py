"""docs/api.md documents what the package has: every module it renders imports, and every member it
lists is there (``standings`` stayed listed after the leaderboard's scores became ``rankings``)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

API = Path(__file__).resolve().parent.parent / "docs" / "api.md"


def test_every_module_and_member_api_md_lists_exists() -> None:
    text = API.read_text(encoding="utf-8")
    entries = re.findall(r"^::: ([\w.]+)\n((?:[ \t]+.*\n)*)", text, flags=re.MULTILINE)
    assert len(entries) > 40, len(entries)
    missing = []
    for module_name, options in entries:
        module = importlib.import_module(module_name)
        listed = re.search(r"members: \[([^\]]*)\]", options)
        names = [] if listed is None else [n.strip() for n in listed.group(1).split(",") if n.strip()]
        missing += [f"{module_name}.{name}" for name in names if not hasattr(module, name)]
    assert missing == []
