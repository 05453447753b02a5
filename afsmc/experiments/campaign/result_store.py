"""A campaign's results as a table, and the store they are appended to as runs finish.

Backends: :class:`~afsmc.experiments.campaign.csv_store.CsvStore` and
:class:`~afsmc.experiments.campaign.parquet_store.ParquetStore`;
:func:`~afsmc.experiments.campaign.storage.open_store` picks one by the path.
"""

from __future__ import annotations

import contextlib
import json
import math
from abc import ABC, abstractmethod
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.files import write_json
from afsmc.experiments.campaign.errors import ResultStoreError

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


def make_table(schema: Sequence[tuple[str, str]], data: dict[str, list[Any]]) -> ResultTable:
    return ResultTable({name: np.array(data.get(name, []), dtype=_NUMPY[kind]) for name, kind in schema})


class ResultStore(ABC):
    """Where a campaign's rows go. Use :func:`open_store` to get one for a path."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._meta: dict[str, Any] | None = None
        self.created = False  # by this object's create(): what discard_if_empty may remove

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
            reason = "is not an afsmc campaign (no metadata file)" if self.path.exists() else "no such file"
            raise ResultStoreError(str(self.path), reason)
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
        if self.exists():
            raise ResultStoreError(
                str(self.path), "already exists; pass --resume to continue it or choose another output"
            )
        if self.path.exists():
            raise ResultStoreError(
                str(self.path),
                f"exists and holds no campaign (no {self.meta_path.name}); choose another output",
            )
        self._create_files(meta)
        write_json(self.meta_path, {"format": FORMAT, **meta})
        self.created = True

    def amend_meta(self, changes: dict[str, Any]) -> None:
        """Rewrite the metadata with ``changes`` (a search whose budget grew)."""
        meta = {**self.read_meta(), **changes}
        write_json(self.meta_path, meta)
        self._meta = meta

    def discard_if_empty(self) -> None:
        """Remove the campaign this object started if it holds no row yet: a command that fails
        before its first row (a scheduler that does not answer) leaves nothing a rerun would refuse
        as "already exists"."""
        if not self.created or len(self.read()):
            return
        self.meta_path.unlink(missing_ok=True)
        if self.path.is_dir():
            with contextlib.suppress(OSError):  # something else in it: left as it is
                self.path.rmdir()
        else:
            self.path.unlink(missing_ok=True)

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


def _plain(value: Any) -> Any:
    """A Python scalar for a numpy scalar."""
    return value.item() if isinstance(value, np.generic) else value


def one_line(value: Any) -> Any:
    """A value as stored: strings on one line, NaN and infinities as missing (``None``).

    Both formats store one row per line of text, and neither holds NaN or Infinity: the
    metrics of a run that did not finish are missing, and its status says why.
    """
    if isinstance(value, str):
        return " ".join(value.splitlines())
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        return None
    return value
