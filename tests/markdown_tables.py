"""Tables of a Markdown text as real renderers see them: the docs site's and a GitHub-flavoured one.

``source_rows`` finds the tables written in a text (outside code fences), ``rendered_tables``
returns the cells of each ``<table>`` a renderer made of it, and ``broken_tables`` says what did
not come out whole: a row that splits into too many cells, a table not rendered, an escape shown.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser

#: A table's rule line: | --- | :---: | ...
_RULE = re.compile(r"^\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_FENCE = re.compile(r"^\s*(```|~~~)")


class _Tables(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.tables: list[list[list[str]]] = []
        self.text: list[str] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "table":
            self.tables.append([])
        elif tag == "tr" and self.tables:
            self.tables[-1].append([])
        elif tag in ("td", "th") and self.tables and self.tables[-1]:
            self._cell = []

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None

    def handle_data(self, data: str) -> None:
        self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)


def _parse(html: str) -> _Tables:
    parser = _Tables()
    parser.feed(html)
    return parser


def _cells(line: str) -> int:
    """Cells of a table line as GitHub splits it: on every ``|`` that no backslash escapes."""
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") and not body.endswith("\\|") else body
    return len(re.split(r"(?<!\\)\|", body))


def site_html(text: str) -> str:
    """``text`` rendered by Python-Markdown with the docs site's extensions (mkdocs.yml's)."""
    import markdown

    extensions = ["tables", "admonition", "toc", "pymdownx.superfences", "pymdownx.arithmatex"]
    return markdown.markdown(
        text, extensions=extensions, extension_configs={"pymdownx.arithmatex": {"generic": True}}
    )


def gfm_html(text: str) -> str:
    """``text`` rendered by markdown-it-py with GitHub's table rule (as GitHub and Jupyter show it)."""
    from markdown_it import MarkdownIt

    return str(MarkdownIt("commonmark").enable("table").render(text))


def rendered_tables(html: str) -> list[list[list[str]]]:
    """Per ``<table>`` of ``html``, the text of each cell of each row, the header row first."""
    return _parse(html).tables


def rendered_text(html: str) -> str:
    """The text of ``html`` without its tags."""
    return "".join(_parse(html).text)


def source_rows(text: str) -> list[list[str]]:
    """The lines of each table written in ``text`` (header, rule, rows), code fences skipped."""
    lines, tables, fenced, k = text.splitlines(), [], False, 0
    while k < len(lines) - 1:
        if _FENCE.match(lines[k]):
            fenced = not fenced
        if not fenced and lines[k].lstrip().startswith("|") and _RULE.match(lines[k + 1]):
            end = k + 2
            while end < len(lines) and lines[end].lstrip().startswith("|"):
                end += 1
            tables.append(lines[k:end])
            k = end
            continue
        k += 1
    return tables


def broken_tables(text: str) -> list[str]:
    """What is wrong with the tables of ``text`` (empty when every table is whole).

    Every row must split into as many cells as the rule has columns (GitHub's rule: a cell
    ends at each unescaped ``|``, so an unescaped pipe in a value shifts the row); both
    renderers must make as many tables as are written, each with the written number of rows and
    columns; and no escape may show as text (``\\|`` in a code span, on the site).
    """
    written = source_rows(text)
    problems = []
    for k, lines in enumerate(written):
        width = _cells(lines[1])
        for line in lines:
            if _cells(line) != width:
                problems.append(f"table {k + 1}: {_cells(line)} cells in {line[:80]!r}, {width} columns")
    for name, render in (("site", site_html), ("gfm", gfm_html)):
        html = render(text)
        tables = rendered_tables(html)
        if len(tables) != len(written):
            problems.append(f"{name}: {len(written)} tables written, {len(tables)} rendered")
            continue
        for k, (lines, rows) in enumerate(zip(written, tables, strict=True)):
            width = _cells(lines[1])
            if len(rows) != len(lines) - 1 or any(len(cells) != width for cells in rows):
                problems.append(f"{name}: table {k + 1} is not {len(lines) - 1} rows of {width} cells")
        words = re.sub(
            r'<(span|div) class="arithmatex">.*?</\1>', "", html, flags=re.S
        )  # TeX's \\| is a norm
        if name == "site" and "\\|" in rendered_text(words):
            problems.append("site: a literal \\| shows (an escaped pipe in a code span)")
    return problems
