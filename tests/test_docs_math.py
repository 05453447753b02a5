"""The docs' Markdown (pages, README, the notebooks' Markdown cells) keeps its TeX whole: no
control character, and no macro whose backslash and first letter a string escape turned into a
character (``\\rho`` written through a non-raw string becomes a carriage return or a line break
followed by ``ho``)."""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _markdown(path: Path) -> str:
    """A page's text, or a notebook's Markdown cells one after another."""
    if path.suffix != ".ipynb":
        return path.read_text(encoding="utf-8")
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return "\n\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


PAGES = sorted([*(ROOT / "docs").glob("*.md"), ROOT / "README.md", *(ROOT / "notebooks").glob("*.ipynb")])
#: The letters Python's string escapes eat with the backslash: \a \b \f \n \r \t \v.
ESCAPES = "abfnrtv"


def _prose(text: str) -> str:
    """``text`` without fenced code blocks and inline code (where a ``$`` is no math)."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def _macros() -> set[str]:
    """Every TeX macro name the pages use."""
    return {m for page in PAGES for m in re.findall(r"\\([a-zA-Z]+)", _prose(_markdown(page)))}


def broken_math(text: str, macros: set[str]) -> list[str]:
    """The lines of ``text`` that start inside a math span with what is left of a macro whose
    backslash and first letter became a line break (``ho`` of ``\\rho``, ``au`` of ``\\tau``)."""
    eaten = {m[1:] for m in macros if m[0] in ESCAPES and len(m) > 1}
    found = []
    for paragraph in re.split(r"\n\s*\n", _prose(text)):
        inside = False
        lines = paragraph.split("\n")
        for before, line in itertools.pairwise(lines):
            inside ^= len(re.findall(r"(?<![\\$])\$(?!\$)", before)) % 2 == 1
            word = re.match(r"[a-zA-Z]+", line)
            if inside and word and any(word.group(0).startswith(tail) for tail in eaten):
                found.append(f"{before!r} / {line!r}")
    return found


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_no_control_character_and_no_eaten_macro(page: Path) -> None:
    """A page holds no control character but the line break, and no math span broken where a
    macro's backslash was."""
    text = _markdown(page)
    controls = sorted({f"{ord(c):#04x}" for c in text if (ord(c) < 32 and c != "\n") or ord(c) == 127})
    assert not controls, f"{page.name}: control characters {controls}"
    assert not broken_math(text, _macros()), page.name


def test_the_check_finds_a_macro_a_string_escape_ate() -> None:
    """The check flags decisions.md's density as it once was (``$`` / ``ho$``) and passes it whole."""
    whole = "  density\n  $\\rho$ = 1000 kg/m³: edge $a = (m/\\rho)^{1/3}$, inertia\n"
    eaten = whole.replace("\\r", "\n")
    assert broken_math(eaten, {"rho"}) and not broken_math(whole, {"rho"})
    assert not broken_math(whole.replace("\\rho", "\\tau"), _macros())
