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

from afsmc.experiments.campaign.csv_store import CsvStore
from afsmc.experiments.campaign.parquet_store import ParquetStore
from afsmc.experiments.campaign.result_store import ResultStore, ResultTable

__all__ = ["CsvStore", "ParquetStore", "ResultStore", "ResultTable", "open_store"]


def open_store(path: str | Path) -> ResultStore:
    """A CSV store for ``*.csv`` paths, a Parquet folder otherwise."""
    return CsvStore(path) if Path(path).suffix.lower() == ".csv" else ParquetStore(path)
