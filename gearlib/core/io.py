"""Parquet files with gearlib metadata, written atomically; tables of several files; checksums and package versions.

Every table gearlib writes carries, in the Parquet schema metadata, a JSON document under the
key ``gearlib`` (parameters used, gearlib version, anything the writer adds) and the unit of
each column under ``gearlib_units``. A file is written to a temporary name in the same folder
and renamed into place, so a killed job never leaves a truncated file behind.

A table is a Parquet file or a hive-partitioned directory of them,
``<column>=<value>/part-<i>.parquet`` (:mod:`gearlib.core.partitioned` writes them), each part
with the same schema and metadata; the table's rows are its parts' in :func:`table_files` order.
:func:`read_table`, :func:`read_metadata`, :func:`read_units` and :func:`table_sha256` take either.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import shutil
import tempfile
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from gearlib import __version__

META_KEY = b"gearlib"
UNITS_KEY = b"gearlib_units"
PART_GLOB = "*=*/part-*.parquet"
"""The part files of a partitioned table directory, relative to it."""


def _jsonable(value: Any) -> Any:
    """Convert numpy scalars and arrays, tuples and dataclass-like objects for JSON."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def atomic_path(path: str | Path):
    """Context manager yielding a temporary path that is renamed to ``path`` on success.

    The temporary file lives in the target folder (so the rename is atomic) and is removed if
    the block raises.
    """
    return _AtomicPath(Path(path))


class _AtomicPath:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.tmp: Path | None = None

    def __enter__(self) -> Path:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=self.path.parent)
        os.close(fd)
        self.tmp = Path(name)
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> None:
        assert self.tmp is not None
        if exc_type is None:
            # mkstemp creates the file owner-only (0600); give it the permissions of a plain open()
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.tmp, 0o666 & ~umask)
            os.replace(self.tmp, self.path)
        else:
            self.tmp.unlink(missing_ok=True)


def atomic_dir(path: str | Path):
    """Context manager yielding a temporary folder beside ``path`` that replaces ``path`` on success.

    Like :func:`atomic_path`: a block that raises leaves no folder behind (the temporary one is
    removed) and an existing ``path`` untouched.
    """
    return _AtomicDir(Path(path))


class _AtomicDir:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.tmp: Path | None = None

    def __enter__(self) -> Path:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=self.path.parent))
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> None:
        assert self.tmp is not None
        if exc_type is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(self.tmp, 0o777 & ~umask)  # mkdtemp's folder is owner-only
        # a folder cannot replace a non-empty one in one rename: move the old one aside first
        old = self.tmp.with_name(self.tmp.name + ".old") if self.path.exists() else None
        if old is not None:
            os.replace(self.path, old)
        os.replace(self.tmp, self.path)
        if old is not None:
            shutil.rmtree(old)


def gearlib_schema(schema: pa.Schema, metadata: dict[str, Any] | None = None,
                   units: dict[str, str] | None = None) -> pa.Schema:
    """``schema`` with the gearlib metadata (see :func:`write_parquet`) added to its own."""
    meta = {"gearlib_version": __version__, **_jsonable(metadata or {})}
    schema_meta = dict(schema.metadata or {})
    schema_meta[META_KEY] = json.dumps(meta, sort_keys=True).encode()
    if units:
        schema_meta[UNITS_KEY] = json.dumps(units, sort_keys=True).encode()
    return schema.with_metadata(schema_meta)


def write_parquet(
    df: pd.DataFrame,
    path: str | Path,
    metadata: dict[str, Any] | None = None,
    units: dict[str, str] | None = None,
    write_options: dict[str, Any] | None = None,
) -> Path:
    """Write ``df`` to ``path`` atomically with gearlib metadata.

    Parameters
    ----------
    df : DataFrame
        The table; its index is not stored.
    path : str or Path
        Destination file.
    metadata : dict, optional
        JSON-serialisable provenance (parameters, operating point, seeds). The gearlib version
        is added as ``gearlib_version``.
    units : dict, optional
        Unit of each column, e.g. ``{"time_s": "s"}``.
    write_options : dict, optional
        Keyword arguments of :func:`pyarrow.parquet.write_table` (e.g. ``use_dictionary``).

    Returns
    -------
    Path
        The written file.
    """
    table = pa.Table.from_pandas(df, preserve_index=False)
    table = table.replace_schema_metadata(gearlib_schema(table.schema, metadata, units).metadata)
    path = Path(path)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, **(write_options or {}))
    return path


def table_files(path: str | Path) -> list[Path]:
    """The Parquet files of a table, in its row order: ``path`` itself if it is a file, else the parts
    :data:`PART_GLOB` of the partitioned directory ``path``, by partition value then part number.

    Raises
    ------
    FileNotFoundError
        If ``path`` is neither a file nor a folder holding parts.
    """
    path = Path(path)
    if path.is_file():
        return [path]
    # the partition values and the zero-padded part numbers sort as the writer wrote them
    files = sorted(path.glob(PART_GLOB)) if path.is_dir() else []
    if not files:
        raise FileNotFoundError(f"{path} is neither a Parquet file nor a partitioned table folder "
                                f"(no {PART_GLOB} in it)")
    return files


def read_table(path: str | Path, columns: list[str] | None = None,
               filters: list[tuple] | None = None) -> pd.DataFrame:
    """A table (a file or a partitioned directory, :func:`table_files`) as one DataFrame.

    The parts are read as plain files (the partition column is stored in them), so the dtypes are
    those of the same table in one file: no categorical partition column. ``columns`` and
    ``filters`` are those of :func:`pandas.read_parquet`.
    """
    files = table_files(path)
    return pq.read_table(files, columns=columns, filters=filters, partitioning=None).to_pandas()


def read_list_lengths(path: str | Path, column: str, columns: list[str],
                      batch_rows: int = 1024) -> pd.DataFrame:
    """``columns`` of a table (:func:`table_files`) and the length of each row's list in the list
    column ``column``, as ``<column>_length``, read in batches of ``batch_rows`` rows.

    The lists are never held beyond a batch, so the memory needed is that of ``columns`` and one
    batch whatever the size of the table (the windows' ``samples`` of a large grid are gigabytes).
    """
    frames = []
    for f in table_files(path):
        for batch in pq.ParquetFile(f).iter_batches(batch_size=batch_rows, columns=[*columns, column]):
            frame = batch.select(columns).to_pandas()
            frame[f"{column}_length"] = pc.list_value_length(batch.column(column)).to_numpy()
            frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def read_schema(path: str | Path) -> pa.Schema:
    """The Arrow schema of a table (of its first file: every part has the same)."""
    return pq.read_schema(table_files(path)[0])


def table_rows(path: str | Path) -> int:
    """The number of rows of a table, from its files' footers."""
    return sum(pq.read_metadata(f).num_rows for f in table_files(path))


def read_metadata(path: str | Path) -> dict[str, Any]:
    """Return the gearlib metadata of a table (empty if it has none)."""
    raw = read_schema(path).metadata or {}
    return json.loads(raw[META_KEY]) if META_KEY in raw else {}


def read_units(path: str | Path) -> dict[str, str]:
    """Return the column units stored in a table (empty if it has none)."""
    raw = read_schema(path).metadata or {}
    return json.loads(raw[UNITS_KEY]) if UNITS_KEY in raw else {}


PACKAGES = ("numpy", "scipy", "numba", "pandas", "pyarrow", "pyyaml", "snakemake", "scikit-learn")
"""Packages whose versions the dataset card records."""


def sha256(path: str | Path) -> str:
    """Hex sha256 of a file."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def table_sha256(path: str | Path) -> str:
    """Hex sha256 of a table: that of the file, or for a partitioned directory the sha256 of the
    UTF-8 lines ``<part path relative to path, with />  <its sha256>\\n``, one per part in
    :func:`table_files` order (the digest changes when any part, name or order does)."""
    path = Path(path)
    if path.is_file():
        return sha256(path)
    lines = "".join(f"{f.relative_to(path).as_posix()}  {sha256(f)}\n" for f in table_files(path))
    return hashlib.sha256(lines.encode()).hexdigest()


def package_versions() -> dict[str, str]:
    """Python and the versions of the packages the dataset was made with."""
    versions = {"python": platform.python_version(), "gearlib": __version__}
    for name in PACKAGES:
        try:
            versions[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions
