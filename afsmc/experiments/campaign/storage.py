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

from pathlib import Path
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.experiments.campaign.csv_store import CsvStore
from afsmc.experiments.campaign.errors import ResultStoreError
from afsmc.experiments.campaign.parquet_store import ParquetStore
from afsmc.experiments.campaign.result_store import ResultStore, ResultTable

__all__ = ["CsvStore", "ParquetStore", "ResultStore", "ResultTable", "open_store", "recorded_run"]


def open_store(path: str | Path) -> ResultStore:
    """A CSV store for ``*.csv`` paths, a Parquet folder otherwise."""
    return CsvStore(path) if Path(path).suffix.lower() == ".csv" else ParquetStore(path)


def recorded_run(path: str | Path, kind: str, run: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """(metadata, row) of run ``run`` in a store of results of ``kind`` (for ``--replay``).

    Raises:
        ResultStoreError: The store holds no results of that kind.
        InvalidParameterError: No such run is recorded.
    """
    store = open_store(path)
    meta = store.read_meta()
    if meta.get("kind") != kind:
        raise ResultStoreError(str(store.path), f"holds no {kind} results")
    row = store.read().row_of_run(run)
    if row is None:
        raise InvalidParameterError(
            "--replay", run, f"a run recorded in {store.path} (0 to {meta['runs'] - 1})"
        )
    return meta, row
