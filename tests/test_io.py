"""Atomic Parquet writes with metadata."""

import pandas as pd
import pytest

from gearlib import __version__
from gearlib.core.io import atomic_path, read_metadata, read_units, write_parquet


def test_metadata_and_units_round_trip(tmp_path):
    df = pd.DataFrame({"time_s": [0.0, 1.0], "dte": [1e-6, 2e-6]})
    path = write_parquet(df, tmp_path / "a.parquet", {"speed_rpm": 1000.0}, {"time_s": "s", "dte": "m"})
    assert read_metadata(path) == {"speed_rpm": 1000.0, "gearlib_version": __version__}
    assert read_units(path) == {"time_s": "s", "dte": "m"}
    pd.testing.assert_frame_equal(pd.read_parquet(path), df)


def test_same_input_same_bytes(tmp_path):
    df = pd.DataFrame({"x": [0.5, 1.5]})
    a = write_parquet(df, tmp_path / "a.parquet", {"seed": 1}).read_bytes()
    b = write_parquet(df, tmp_path / "b.parquet", {"seed": 1}).read_bytes()
    assert a == b


def test_failed_write_leaves_nothing_behind(tmp_path):
    target = tmp_path / "out.parquet"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"partial")
            raise RuntimeError("killed")
    assert list(tmp_path.iterdir()) == []
