"""Tests of gearlib.core.partitioned and the table readers of gearlib.core.io on its folders."""

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from gearlib.core.io import read_list_lengths, read_metadata, read_table, read_units, table_files, table_rows, write_parquet
from gearlib.core.partitioned import partitioned_table


def _batch(variant, start, n=10):
    return pd.DataFrame({"variant": variant, "i": range(start, start + n), "x_m": [0.5] * n})


SCHEMA = pa.Schema.from_pandas(_batch("a", 0), preserve_index=False)


def test_parts_rows_and_metadata(tmp_path):
    with partitioned_table(tmp_path / "t", "variant", SCHEMA, {"k": 1}, {"x_m": "m"}, group_bytes=1,
                           file_bytes=400) as w:
        for variant, start in (("a", 0), ("a", 10), ("a", 20), ("b", 30)):
            w.write(_batch(variant, start))
    files = table_files(tmp_path / "t")
    assert [f.relative_to(tmp_path / "t").as_posix() for f in files] == [
        "variant=a/part-00000.parquet", "variant=a/part-00001.parquet", "variant=b/part-00000.parquet"]
    assert [pq.ParquetFile(f).metadata.num_row_groups for f in files] == [2, 1, 1]
    table = read_table(tmp_path / "t")
    assert table["i"].tolist() == list(range(40)) and table_rows(tmp_path / "t") == 40
    single = write_parquet(pd.concat([_batch("a", 0, 30), _batch("b", 30)], ignore_index=True),
                           tmp_path / "one.parquet")
    pd.testing.assert_frame_equal(table, pd.read_parquet(single))  # the dtypes of one file
    assert all(read_metadata(f)["k"] == 1 and read_units(f) == {"x_m": "m"} for f in files)


def test_list_lengths_read_in_batches_across_parts(tmp_path):
    lists = [[0.5] * (i % 7) for i in range(40)]
    schema = pa.schema([("variant", pa.string()), ("i", pa.int64()), ("samples", pa.list_(pa.float64()))])
    with partitioned_table(tmp_path / "t", "variant", schema, {}, {}, group_bytes=1, file_bytes=400) as w:
        for variant, start in (("a", 0), ("a", 10), ("a", 20), ("b", 30)):
            w.write(pd.DataFrame({"variant": variant, "i": range(start, start + 10),
                                  "samples": lists[start:start + 10]}))
    assert len(table_files(tmp_path / "t")) == 3
    # batches of 3 rows cut the row groups of 10, so each batch's lengths must land on its own rows
    lengths = read_list_lengths(tmp_path / "t", "samples", ["variant", "i"], batch_rows=3)
    assert lengths["i"].tolist() == list(range(40))
    assert lengths["samples_length"].tolist() == [len(s) for s in lists] == [i % 7 for i in range(40)]
    assert lengths["variant"].tolist() == ["a"] * 30 + ["b"] * 10


def test_refuses_a_partition_out_of_order_and_leaves_nothing(tmp_path):
    (tmp_path / "t").mkdir()
    (tmp_path / "t" / "old").write_text("kept")
    with pytest.raises(ValueError, match="comes again after its partition was closed"):
        with partitioned_table(tmp_path / "t", "variant", SCHEMA, group_bytes=1) as w:
            for variant in ("a", "b", "a"):
                w.write(_batch(variant, 0))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t"] and (tmp_path / "t" / "old").read_text() == "kept"
    for bad, message in ((pd.concat([_batch("a", 0), _batch("b", 0)]), "a batch must hold one variant"),
                         (_batch("x/y", 0), "is not a folder name")):
        with pytest.raises(ValueError, match=message):
            with partitioned_table(tmp_path / "u", "variant", SCHEMA) as w:
                w.write(bad)
    assert not (tmp_path / "u").exists()


def test_a_new_table_replaces_the_old_folder(tmp_path):
    for start in (0, 100):
        with partitioned_table(tmp_path / "t", "variant", SCHEMA) as w:
            w.write(_batch("b" if start else "a", start))
    assert read_table(tmp_path / "t")["i"].tolist() == list(range(100, 110))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t"]
