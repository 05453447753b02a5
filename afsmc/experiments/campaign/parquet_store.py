"""Results as a folder of Parquet files, one per batch, each whole or absent.

Each part is written to a temporary name and renamed; ``_campaign.json`` holds the
metadata. Any Parquet reader (``pyarrow.parquet.read_table(folder)``,
``pandas.read_parquet(folder)``) reads the folder as one table. When a campaign ends,
:meth:`ParquetStore.finish` merges the parts into one; the merged file names the parts it
replaces, so a crash during the merge never counts a row twice.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from afsmc.core.dependencies import optional_import
from afsmc.core.files import atomic_file
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.result_store import ResultStore, ResultTable, make_table, one_line

CAMPAIGN = "'afsmc[campaign]'"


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
            with self._reading(part):
                metadata = pq.read_schema(part).metadata or {}
                replaced.update(json.loads(metadata.get(b"afsmc_replaces", b"[]")))
        return [p for p in parts if p.name not in replaced]

    @contextmanager
    def _reading(self, part: Path) -> Iterator[None]:
        """Turn what pyarrow raises for a damaged part into one line naming it."""
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        try:
            yield
        except (pa.ArrowException, OSError, ValueError) as exc:
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ResultStoreError(
                str(self.path),
                f"{part.name} is not a whole Parquet file ({reason}); move it out of the folder and "
                "--resume runs its rows again",
            ) from None

    def _write_part(self, table: Any, replaces: Sequence[str] = ()) -> Path:
        pq = optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        index = max((int(p.stem.split("-")[1]) for p in self._parts()), default=-1) + 1
        path = self.path / f"part-{index:06d}.parquet"
        if replaces:
            table = table.replace_schema_metadata({"afsmc_replaces": json.dumps(list(replaces))})
        with atomic_file(path, binary=True) as f:
            pq.write_table(table, f)
        return path

    def append(self, rows: Sequence[dict[str, Any]]) -> None:
        """Write the rows as one new part file."""
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        names = [name for name, _ in self.schema()]
        records = [{n: one_line(row.get(n)) for n in names} for row in rows]
        self._write_part(pa.Table.from_pylist(records, schema=self._schema()))

    def _read_arrow(self) -> Any:
        pa = optional_import("pyarrow", "Parquet results", CAMPAIGN)
        pq = optional_import("pyarrow.parquet", "Parquet results", CAMPAIGN)
        schema = self._schema()
        tables = []
        for part in self._live_parts():
            with self._reading(part):
                tables.append(pq.read_table(part, schema=schema).replace_schema_metadata(None))
        return pa.concat_tables(tables) if tables else schema.empty_table()

    def read(self) -> ResultTable:
        """Rows of every live part."""
        if not self.path.is_dir():
            raise ResultStoreError(str(self.path), "results folder is missing")
        return make_table(self.schema(), self._read_arrow().to_pydict())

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
