"""Results files: rows survive exactly, a torn CSV line is dropped, a merge never doubles a row."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from afsmc.experiments.campaign import ResultStoreError, open_store
from afsmc.experiments.campaign.parquet_store import ParquetStore

SCHEMA = [["run", "int"], ["controller", "str"], ["status", "str"], ["message", "str"], ["iae", "float"]]


def _rows(start: int, count: int) -> list[dict[str, Any]]:
    return [
        {"run": i, "controller": "smc", "status": "ok", "message": "", "iae": 0.1 + i / 3.0}
        for i in range(start, start + count)
    ]


def _csv_with_two_rows(folder: Path) -> Path:
    """``folder/r.csv``: a CSV store holding runs 0 and 1."""
    path = folder / "r.csv"
    store = open_store(path)
    store.create({"columns": SCHEMA})
    store.append(_rows(0, 2))
    return path


@pytest.fixture(params=["results.parquet", "results.csv"])
def store_path(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    """A fresh results path of each format."""
    return tmp_path / str(request.param)


def test_rows_round_trip_exactly(store_path: Path) -> None:
    """Appended rows read back with the same values, floats bit for bit, NaN included."""
    store = open_store(store_path)
    store.create({"columns": SCHEMA})
    rows = _rows(0, 3)
    rows[1]["message"] = "line one\nline two"
    rows[2].update(status="error", iae=float("nan"))
    store.append(rows[:2])
    store.append(rows[2:])
    table = open_store(store_path).read()
    assert list(table["run"]) == [0, 1, 2]
    assert table["iae"][0] == rows[0]["iae"] and table["iae"][1] == rows[1]["iae"]
    assert math.isnan(table["iae"][2]) and table["status"][2] == "error"
    assert table["message"][1] == "line one line two"


def test_an_existing_path_is_never_overwritten(store_path: Path) -> None:
    """Creating a store where one exists raises, naming --resume."""
    open_store(store_path).create({"columns": SCHEMA})
    with pytest.raises(ResultStoreError, match="--resume"):
        open_store(store_path).create({"columns": SCHEMA})


def test_a_torn_csv_line_is_dropped_then_trimmed(tmp_path: Path) -> None:
    """A last CSV line cut by a crash is not read, and the next append starts a clean line."""
    path = _csv_with_two_rows(tmp_path)
    with path.open("a") as f:
        f.write("2,smc,ok,,0.12")  # no newline: the process died mid-write
    assert list(open_store(path).read()["run"]) == [0, 1]
    open_store(path).append(_rows(2, 1))
    assert list(open_store(path).read()["run"]) == [0, 1, 2]


def test_merging_parts_keeps_every_row_once(tmp_path: Path) -> None:
    """finish() merges the Parquet parts into one file holding every row once."""
    store = ParquetStore(tmp_path / "r.parquet")
    store.create({"columns": SCHEMA})
    for start in range(0, 9, 3):
        store.append(_rows(start, 3))
    store.finish()
    assert len(list((tmp_path / "r.parquet").glob("part-*.parquet"))) == 1
    np.testing.assert_array_equal(store.read()["run"], np.arange(9))


def test_a_merge_cut_short_counts_no_row_twice(tmp_path: Path) -> None:
    """A merged part written but whose old parts were not yet deleted does not double rows."""
    store = ParquetStore(tmp_path / "r.parquet")
    store.create({"columns": SCHEMA})
    store.append(_rows(0, 2))
    store.append(_rows(2, 2))
    live = [p.name for p in store._live_parts()]
    store._write_part(store._read_arrow(), live)  # the crash happens before the old parts go
    assert len(list((tmp_path / "r.parquet").glob("part-*.parquet"))) == 3
    np.testing.assert_array_equal(np.sort(store.read()["run"]), np.arange(4))


def test_parquet_folder_reads_with_pyarrow(tmp_path: Path) -> None:
    """Any Parquet reader opens the results folder as one table."""
    import pyarrow.parquet as pq

    store = open_store(tmp_path / "r.parquet")
    store.create({"columns": SCHEMA})
    store.append(_rows(0, 4))
    store.append(_rows(4, 2))
    assert pq.read_table(tmp_path / "r.parquet").num_rows == 6


def test_reading_a_non_campaign_path_is_a_clear_error(tmp_path: Path) -> None:
    """A folder without campaign metadata is reported as not a campaign."""
    (tmp_path / "x.parquet").mkdir()
    with pytest.raises(ResultStoreError, match="not an afsmc campaign"):
        open_store(tmp_path / "x.parquet").read()


def test_reading_a_missing_path_says_so(tmp_path: Path) -> None:
    """A path with nothing there is not called a non-campaign: it says there is no such file."""
    with pytest.raises(ResultStoreError, match=r"gone\.parquet: no such file"):
        open_store(tmp_path / "gone.parquet").read_meta()


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_metrics_are_stored_as_missing(value: float, store_path: Path) -> None:
    """A diverged run's NaN or infinite metric is stored as a missing value (Parquet null, empty CSV cell)."""
    store = open_store(store_path)
    store.create({"columns": SCHEMA})
    store.append([{**_rows(0, 1)[0], "status": "diverged", "iae": value}])
    store.finish()
    if store_path.suffix == ".csv":
        text = store_path.read_text().lower()
        assert "nan" not in text and "inf" not in text
    else:
        import pyarrow.parquet as pq

        column = pq.read_table(store_path, schema=ParquetStore(store_path)._schema())["iae"]
        assert column.null_count == 1
    assert math.isnan(open_store(store_path).read()["iae"][0])


def test_binary_junk_after_the_last_row_is_not_taken_for_a_torn_line(tmp_path: Path) -> None:
    """Bytes that cannot start a row (not UTF-8 text) at the end of a CSV are an error naming the line."""
    path = _csv_with_two_rows(tmp_path)
    with path.open("ab") as f:
        f.write(b"\x00\xff\xfe junk")
    with pytest.raises(ResultStoreError, match="line 4 is not a row"):
        open_store(path).read()
