"""A table written batch by batch as a hive-partitioned Parquet directory, in bounded memory.

The directory holds ``<column>=<value>/part-<i>.parquet`` (:data:`gearlib.core.io.PART_GLOB`), the
parts numbered from 0 in each partition, zero-padded so that every reader's lexical order of the
names is the order they were written in. Rows are buffered until they fill a row group of about
``group_bytes`` (Arrow's in-memory size), and a part is closed once it holds ``file_bytes``: the
memory held is one row group and one batch, whatever the table's size. Every part carries the
gearlib schema metadata (:func:`gearlib.core.io.gearlib_schema`). The folder is built beside its
target and renamed into place when the block ends without error (:func:`gearlib.core.io.atomic_dir`).
"""

from __future__ import annotations

import re
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearlib.core.io import atomic_dir, gearlib_schema

GROUP_BYTES = 8 * 2**20
"""Default size of a row group [bytes of Arrow memory]: the rows buffered before a write."""
FILE_BYTES = 512 * 2**20
"""Default size after which a part file is closed and the next one begun [bytes of Arrow memory]."""
_SAFE_VALUE = re.compile(r"^[A-Za-z0-9_.-]+$")


class PartitionedWriter:
    """Appends DataFrames of one partition value each, in partition order, to a partitioned folder.

    Use through :func:`partitioned_table`. A partition ends when a batch of another value comes;
    a value that comes back after its partition ended is refused, since its rows would no longer
    follow each other in the table's order.
    """

    def __init__(self, folder: Path, column: str, schema: pa.Schema, write_options: dict[str, Any],
                 group_bytes: int, file_bytes: int) -> None:
        if group_bytes <= 0 or file_bytes <= 0:
            raise ValueError(f"group_bytes ({group_bytes}) and file_bytes ({file_bytes}) must be positive")
        self.folder, self.column, self.schema = folder, column, schema
        self.write_options, self.group_bytes, self.file_bytes = write_options, group_bytes, file_bytes
        self.value: str | None = None
        self.done: set[str] = set()
        self.pending: list[pa.Table] = []
        self.writer: pq.ParquetWriter | None = None
        self.part, self.part_bytes = 0, 0

    def write(self, df: pd.DataFrame) -> None:
        """Append the rows of ``df`` (all of one value of the partition column; the table's columns)."""
        if df.empty:
            return
        values = pd.unique(df[self.column])
        if len(values) != 1:
            raise ValueError(f"a batch must hold one {self.column}, got {sorted(map(str, values))}")
        value = str(values[0])
        if value != self.value:
            self._end_partition()
            if value in self.done:
                raise ValueError(f"{self.column} = {value!r} comes again after its partition was closed: "
                                 f"batches must come in {self.column} order")
            if not _SAFE_VALUE.match(value):
                raise ValueError(f"{self.column} = {value!r} is not a folder name (letters, digits, _ . - only)")
            self.value = value
        self.pending.append(pa.Table.from_pandas(df, schema=self.schema, preserve_index=False))
        if sum(t.nbytes for t in self.pending) >= self.group_bytes:
            self._flush()

    def _flush(self) -> None:
        """Write the buffered rows as one row group, in a new part if the current one is full."""
        if not self.pending:
            return
        group = pa.concat_tables(self.pending)
        self.pending = []
        if self.writer is None:
            folder = self.folder / f"{self.column}={self.value}"
            folder.mkdir(exist_ok=True)
            self.writer = pq.ParquetWriter(folder / f"part-{self.part:05d}.parquet", self.schema,
                                           **self.write_options)
        self.writer.write_table(group, row_group_size=group.num_rows)
        self.part_bytes += group.nbytes
        if self.part_bytes >= self.file_bytes:
            self._close_part()

    def _close_part(self) -> None:
        if self.writer is not None:
            self.writer.close()
            self.writer, self.part, self.part_bytes = None, self.part + 1, 0

    def _end_partition(self) -> None:
        self._flush()
        self._close_part()
        if self.value is not None:
            self.done.add(self.value)
        self.part = 0

    def close(self) -> None:
        """Write what is buffered and close the last part."""
        self._end_partition()


@contextmanager
def partitioned_table(path: str | Path, column: str, schema: pa.Schema, metadata: dict[str, Any] | None = None,
                      units: dict[str, str] | None = None, write_options: dict[str, Any] | None = None,
                      group_bytes: int = GROUP_BYTES, file_bytes: int = FILE_BYTES) -> Iterator[PartitionedWriter]:
    """Context manager yielding a :class:`PartitionedWriter` of the table folder ``path``.

    Parameters
    ----------
    path : path
        The table's folder; it appears (or replaces the old one) only if the block succeeds.
    column : str
        The partition column; kept in the files too, so that a part read alone is whole.
    schema : pyarrow.Schema
        The schema of every batch (with its pandas metadata, :meth:`pyarrow.Schema.from_pandas`).
    metadata, units : dict, optional
        The gearlib metadata of every part (:func:`gearlib.core.io.write_parquet`).
    write_options : dict, optional
        Keyword arguments of :class:`pyarrow.parquet.ParquetWriter` (e.g. ``use_dictionary``).
    group_bytes, file_bytes : int
        Size of a row group and of a part [bytes of Arrow memory].
    """
    with atomic_dir(path) as tmp:
        writer = PartitionedWriter(tmp, column, gearlib_schema(schema, metadata, units), dict(write_options or {}),
                                   group_bytes, file_bytes)
        try:
            yield writer
        except BaseException:
            if writer.writer is not None:  # release the half-written part; atomic_dir removes the folder
                writer.writer.close()
            raise
        writer.close()
