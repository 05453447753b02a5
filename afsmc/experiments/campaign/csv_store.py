"""Results as one CSV file, appended and fsynced after every batch, with a JSON sidecar.

A line cut short by a crash is dropped on reading and trimmed before appending again; a
line that is not a row of the campaign (e.g. junk appended by hand) is an error naming it.
"""

from __future__ import annotations

import codecs
import csv
import io
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from afsmc.core.files import atomic_file
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.result_store import ResultStore, ResultTable, make_table, one_line


class CsvStore(ResultStore):
    """One CSV file with a JSON sidecar."""

    @property
    def meta_path(self) -> Path:
        """``<file>.campaign.json``."""
        return self.path.with_name(self.path.name + ".campaign.json")

    def _create_files(self, meta: dict[str, Any]) -> None:
        header = io.StringIO()
        csv.writer(header).writerow([name for name, _ in meta["columns"]])
        with atomic_file(self.path) as f:  # rows are appended to it in place afterwards
            f.write(header.getvalue())

    def append(self, rows: Sequence[dict[str, Any]]) -> None:
        """Append rows and fsync; trims a line cut short by an earlier crash first."""
        names = [name for name, _ in self.schema()]
        self._trim_partial_line()
        buffer = io.StringIO()
        writer = csv.writer(buffer)
        for row in rows:
            writer.writerow([_csv_value(row.get(name)) for name in names])
        with self.path.open("a", newline="") as f:
            f.write(buffer.getvalue())
            _sync(f)

    def _trim_partial_line(self) -> None:
        with self.path.open("rb+") as f:
            size = f.seek(0, os.SEEK_END)
            if size == 0:
                return
            f.seek(size - 1)
            if f.read(1) == b"\n":
                return
            start = max(0, size - (1 << 20))
            f.seek(start)
            tail = f.read()
            cut = tail.rfind(b"\n")
            f.truncate(start + cut + 1 if cut >= 0 else 0)

    def read(self) -> ResultTable:
        """Rows of the file; a last line without its newline (a crash mid-write) is dropped.

        Raises:
            ResultStoreError: The file is missing, its header is not the campaign's, or a
                line is not one of its rows (the line is named).
        """
        schema = self.schema()
        if not self.path.is_file():
            raise ResultStoreError(str(self.path), "results file is missing (only its metadata exists)")
        data_bytes = self.path.read_bytes()
        if data_bytes and not data_bytes.endswith(b"\n"):
            cut = data_bytes.rfind(b"\n") + 1
            if not _could_be_cut_row(data_bytes[cut:]):
                last = data_bytes.count(b"\n") + 1
                raise ResultStoreError(
                    str(self.path),
                    f"line {last} is not a row of this campaign (binary data, not a row cut short "
                    "by a crash); remove it or choose another output",
                )
            data_bytes = data_bytes[:cut]
        header = [name for name, _ in schema]
        data: dict[str, list[Any]] = {name: [] for name in header}
        casts = {"int": int, "float": float, "str": str}
        for number, line in enumerate(data_bytes.splitlines(keepends=True), start=1):
            try:
                record = next(csv.reader([line.decode("utf-8")]))
                if number == 1:
                    if record != header:
                        raise ValueError("header")
                    continue
                if len(record) != len(header):
                    raise ValueError("width")
                values = [
                    casts[kind](value) if kind != "float" or value != "" else float("nan")
                    for (_, kind), value in zip(schema, record, strict=True)
                ]
            except (UnicodeDecodeError, ValueError, StopIteration) as exc:
                what = "header does not match the campaign's columns" if number == 1 else "is not a row"
                raise ResultStoreError(
                    str(self.path),
                    f"line {number} {what} of this campaign; remove it or choose another output",
                ) from exc
            for name, value in zip(header, values, strict=True):
                data[name].append(value)
        if not data_bytes:
            raise ResultStoreError(str(self.path), "header does not match the campaign's columns")
        return make_table(schema, data)

    def finish(self) -> None:
        """Nothing to tidy: the file is complete after every append."""


def _could_be_cut_row(tail: bytes) -> bool:
    """True when ``tail`` may be the start of a row (UTF-8 text, possibly cut mid-character)."""
    try:
        text = codecs.getincrementaldecoder("utf-8")().decode(tail, final=False)
    except UnicodeDecodeError:
        return False
    return text.isprintable()


def _csv_value(value: Any) -> str:
    value = one_line(value)
    if value is None:
        return ""  # read back as NaN
    if isinstance(value, float):
        return repr(value)  # round-trips exactly
    return str(one_line(str(value)))


def _sync(f: Any) -> None:
    f.flush()
    os.fsync(f.fileno())
