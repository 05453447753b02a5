"""Results written as they arrive, one row per run, in a file that survives interruption.

Two formats, chosen by the path:

- ``*.csv``: one CSV file, appended and flushed to disk after every batch, with a sidecar
  ``*.csv.campaign.json``. A line cut short by a crash is dropped on reading and trimmed
  before appending again.
- anything else (``*.parquet``): a folder of Parquet files, one per batch, each written
  to a temporary name and renamed, so a file is either whole or absent; ``_campaign.json``
  holds the metadata. Any Parquet reader (``pyarrow.parquet.read_table(folder)``,
  ``pandas.read_parquet(folder)``) reads the folder as one table. When a campaign ends,
  :meth:`ParquetStore.finish` merges the parts into one; the merged file names the parts
  it replaces, so a crash during the merge never counts a row twice.
"""

from __future__ import annotations

import csv
import io
import json
import os
from abc import ABC, abstractmethod
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.dependencies import optional_import
from afsmc.experiments.campaign.errors import ResultStoreError

CAMPAIGN = "'afsmc[campaign]'"

#: Version of the metadata layout.
FORMAT = "afsmc-campaign/1"
_NUMPY = {"int": np.int64, "float": np.float64, "str": object}


@dataclass
class ResultTable:
    """Rows of a campaign as named columns (numpy arrays, strings as object arrays).

    Attributes:
        columns: Column name → values, all of the same length.
    """

    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def rows(self) -> Iterator[dict[str, Any]]:
        """Each row as a dict of Python values."""
        for i in range(len(self)):
            yield {name: _plain(values[i]) for name, values in self.columns.items()}

    def select(self, mask: np.ndarray) -> ResultTable:
        """The rows where ``mask`` is true."""
        return ResultTable({name: values[mask] for name, values in self.columns.items()})

    def sorted(self) -> ResultTable:
        """The rows in run order."""
        order = np.argsort(self.columns["run"], kind="stable")
        return ResultTable({name: values[order] for name, values in self.columns.items()})

    def row_of_run(self, run: int) -> dict[str, Any] | None:
        """The row of one run, or ``None`` when it is not recorded."""
        hits = np.flatnonzero(self.columns["run"] == run)
        return None if hits.size == 0 else next(self.select(hits[:1]).rows())


def _table(schema: Sequence[tuple[str, str]], data: dict[str, list[Any]]) -> ResultTable:
    return ResultTable({name: np.array(data.get(name, []), dtype=_NUMPY[kind]) for name, kind in schema})


class ResultStore(ABC):
    """Where a campaign's rows go. Use :func:`open_store` to get one for a path."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._meta: dict[str, Any] | None = None

    @property
    @abstractmethod
    def meta_path(self) -> Path:
        """The metadata file."""

    def exists(self) -> bool:
        """True when a campaign was started at this path."""
        return self.meta_path.is_file()

    def read_meta(self) -> dict[str, Any]:
        """The metadata written by :meth:`create`."""
        if self._meta is not None:
            return self._meta
        if not self.meta_path.is_file():
            raise ResultStoreError(str(self.path), "is not an afsmc campaign (no metadata file)")
        try:
            meta = json.loads(self.meta_path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ResultStoreError(
                str(self.path), f"unreadable metadata {self.meta_path.name} ({exc})"
            ) from exc
        if not isinstance(meta, dict) or meta.get("format") != FORMAT:
            raise ResultStoreError(str(self.path), f"metadata is not in the {FORMAT} format")
        self._meta = meta
        return meta

    def schema(self) -> list[tuple[str, str]]:
        """(column, type) pairs recorded in the metadata."""
        return [(str(name), str(kind)) for name, kind in self.read_meta()["columns"]]

    def create(self, meta: dict[str, Any]) -> None:
        """Start a new campaign here; ``meta`` must hold ``columns`` as (name, type) pairs."""
        if self.exists() or self.path.exists():
            raise ResultStoreError(
                str(self.path), "already exists; pass --resume to continue it or choose another output"
            )
        self._create_files(meta)
        _write_atomic(self.meta_path, json.dumps({"format": FORMAT, **meta}, indent=2, default=str))

    @abstractmethod
    def _create_files(self, meta: dict[str, Any]) -> None: ...

    @abstractmethod
    def append(self, rows: Sequence[dict[str, Any]]) -> None:
        """Write rows durably before returning."""

    @abstractmethod
    def read(self) -> ResultTable:
        """Every recorded row, in the order written."""

    @abstractmethod
    def finish(self) -> None:
        """Tidy up after the last row."""


class CsvStore(ResultStore):
    """One CSV file with a JSON sidecar."""

    @property
    def meta_path(self) -> Path:
        """``<file>.campaign.json``."""
        return self.path.with_name(self.path.name + ".campaign.json")

    def _create_files(self, meta: dict[str, Any]) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("w", newline="") as f:
            csv.writer(f).writerow([name for name, _ in meta["columns"]])
            _sync(f)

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
        """Rows of the file; a last line without its newline (a crash mid-write) is dropped."""
        schema = self.schema()
        if not self.path.is_file():
            raise ResultStoreError(str(self.path), "results file is missing (only its metadata exists)")
        text = self.path.read_text()
        if text and not text.endswith("\n"):
            text = text[: text.rfind("\n") + 1]
        records = list(csv.reader(io.StringIO(text)))
        header = [name for name, _ in schema]
        if not records or records[0] != header:
            raise ResultStoreError(str(self.path), "header does not match the campaign's columns")
        data: dict[str, list[Any]] = {name: [] for name in header}
        casts = {"int": int, "float": float, "str": str}
        for record in records[1:]:
            if len(record) != len(header):
                continue
            for (name, kind), value in zip(schema, record, strict=True):
                data[name].append(casts[kind](value) if kind != "float" or value != "" else float("nan"))
        return _table(schema, data)

    def finish(self) -> None:
        """Nothing to tidy: the file is complete after every append."""


class ParquetStore(ResultStore):
    """A folder of Parquet files, one per batch."""

    @property
    def meta_path(self) -> Path:
        """``<folder>/_campaign.json`` (Parquet readers skip names starting with ``_``)."""
        return self.path / "_campaign.json"

    def _create_files(self, meta: dict[str, Any]) -> None:
        optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        self.path.mkdir(parents=True)

    def _schema(self) -> Any:
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        types = {"int": pa.int64(), "float": pa.float64(), "str": pa.string()}
        return pa.schema([(name, types[kind]) for name, kind in self.schema()])

    def _parts(self) -> list[Path]:
        return sorted(self.path.glob("part-*.parquet"))

    def _live_parts(self) -> list[Path]:
        """Parts not replaced by a merged part."""
        pq = optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        parts = self._parts()
        replaced: set[str] = set()
        for part in parts:
            metadata = pq.read_schema(part).metadata or {}
            replaced.update(json.loads(metadata.get(b"afsmc_replaces", b"[]")))
        return [p for p in parts if p.name not in replaced]

    def _write_part(self, table: Any, replaces: Sequence[str] = ()) -> Path:
        pq = optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        index = max((int(p.stem.split("-")[1]) for p in self._parts()), default=-1) + 1
        path = self.path / f"part-{index:06d}.parquet"
        if replaces:
            table = table.replace_schema_metadata({"afsmc_replaces": json.dumps(list(replaces))})
        tmp = path.with_suffix(".parquet.tmp")
        pq.write_table(table, tmp)
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
        return path

    def append(self, rows: Sequence[dict[str, Any]]) -> None:
        """Write the rows as one new part file."""
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        names = [name for name, _ in self.schema()]
        records = [{n: _one_line(row.get(n)) for n in names} for row in rows]
        self._write_part(pa.Table.from_pylist(records, schema=self._schema()))

    def _read_arrow(self) -> Any:
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        pq = optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        schema = self._schema()
        tables = [pq.read_table(p, schema=schema).replace_schema_metadata(None) for p in self._live_parts()]
        return pa.concat_tables(tables) if tables else schema.empty_table()

    def read(self) -> ResultTable:
        """Rows of every live part."""
        if not self.path.is_dir():
            raise ResultStoreError(str(self.path), "results folder is missing")
        return _table(self.schema(), self._read_arrow().to_pydict())

    def finish(self) -> None:
        """Merge the parts into one file, then delete the parts it replaces."""
        live = self._live_parts()
        if len(live) > 1:
            self._write_part(self._read_arrow(), [p.name for p in live])
        keep = set(p.name for p in self._live_parts())
        for part in self._parts():
            if part.name not in keep:
                part.unlink(missing_ok=True)
        for tmp in self.path.glob("*.tmp"):
            tmp.unlink(missing_ok=True)


def open_store(path: str | Path) -> ResultStore:
    """A CSV store for ``*.csv`` paths, a Parquet folder otherwise."""
    return CsvStore(path) if Path(path).suffix.lower() == ".csv" else ParquetStore(path)


def _plain(value: Any) -> Any:
    """A Python scalar for a numpy scalar."""
    return value.item() if isinstance(value, np.generic) else value


def _one_line(value: Any) -> Any:
    """Strings on one line (both formats store one row per line of text)."""
    return " ".join(value.splitlines()) if isinstance(value, str) else value


def _csv_value(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)  # round-trips exactly
    return str(_one_line(str(value)))


def _sync(f: Any) -> None:
    f.flush()
    os.fsync(f.fileno())


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
