"""Parquet files with gearlib metadata, written atomically; file checksums and package versions.

Every table gearlib writes carries, in the Parquet schema metadata, a JSON document under the
key ``gearlib`` (parameters used, gearlib version, anything the writer adds) and the unit of
each column under ``gearlib_units``. A file is written to a temporary name in the same folder
and renamed into place, so a killed job never leaves a truncated file behind.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import tempfile
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearlib import __version__

META_KEY = b"gearlib"
UNITS_KEY = b"gearlib_units"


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
    meta = {"gearlib_version": __version__, **_jsonable(metadata or {})}
    table = pa.Table.from_pandas(df, preserve_index=False)
    schema_meta = dict(table.schema.metadata or {})
    schema_meta[META_KEY] = json.dumps(meta, sort_keys=True).encode()
    if units:
        schema_meta[UNITS_KEY] = json.dumps(units, sort_keys=True).encode()
    table = table.replace_schema_metadata(schema_meta)
    path = Path(path)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, **(write_options or {}))
    return path


def read_metadata(path: str | Path) -> dict[str, Any]:
    """Return the gearlib metadata of a Parquet file (empty if it has none)."""
    raw = pq.read_schema(path).metadata or {}
    return json.loads(raw[META_KEY]) if META_KEY in raw else {}


def read_units(path: str | Path) -> dict[str, str]:
    """Return the column units stored in a Parquet file (empty if it has none)."""
    raw = pq.read_schema(path).metadata or {}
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


def package_versions() -> dict[str, str]:
    """Python and the versions of the packages the dataset was made with."""
    versions = {"python": platform.python_version(), "gearlib": __version__}
    for name in PACKAGES:
        try:
            versions[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions
