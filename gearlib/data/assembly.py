"""Dataset assembly: the published tables from every run's features and windows files.

The per-run files of the workflow's simulate jobs are labelled
(:func:`gearlib.data.runs.with_labels`), sorted and written run by run as the partitioned tables
``features/``, ``windows/`` and ``records/`` (``variant=<name>/part-<i>.parquet``,
:mod:`gearlib.core.partitioned`), with ``runs.parquet``: one row per run from the files' metadata, with its
specimen's physical variation. The card and the descriptors are written after the benchmark
(:func:`gearlib.publish.card.write_card`).

The tables hold the rows, values and dtypes of the per-run files concatenated and sorted by
:data:`_SORT` (stable): as a run's rows share the leading keys :data:`_RUN_SORT`, the runs are put in
that order from their metadata and each run's rows sorted by the rest. Only one run, and one row group
of each table, is in memory at a time.
"""

from __future__ import annotations

from contextlib import ExitStack
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from gearlib.core.io import package_versions, read_metadata, write_parquet
from gearlib.core.partitioned import FILE_BYTES, GROUP_BYTES, partitioned_table
from gearlib.core.noise_levels import noise_sort_key
from gearlib.data.runs import check_classes, fault_of, labels, profile_of, run_key, with_labels
from gearlib.data.schema import (PARTITION, TABLE_PATHS, WINDOW_UNITS, error_columns, factor_column, feature_units,
                                 record_units, run_units, window_write_options)
from gearlib.dynamics.profile_points import CONSTANT, profile_points
from gearlib.physics.faults import fault_cases
from gearlib.signals.features import FEATURE_NAMES


def _read_runs(feature_paths: Sequence[str | Path], classes: dict,
               profiles: Sequence[str]) -> tuple[pd.DataFrame, dict[str, str], list[int]]:
    """One row per run from the features files' metadata, in the order of :data:`_RUN_SORT` (its
    class ``label`` from ``classes``, :func:`gearlib.data.runs.labels`; the profile by
    :func:`_sort_key` of ``profiles``), the channels' units, and each row's position in ``feature_paths``."""
    rows, channel_units = [], {}
    for path in feature_paths:
        meta = read_metadata(path)
        run, variation = meta["run"], meta["variation"]
        channel_units.update(meta.get("channel_units", {}))
        rows.append({
            "run_id": run_key(run),
            "variant": str(run["variant"]),
            **fault_of(run),
            "crack_depth_mm": float(run["crack_depth_mm"]),
            "input_torque_Nm": float(run["input_torque_Nm"]),
            "speed_rpm": float(run["speed_rpm"]),
            "profile": profile_of(run),
            "specimen": int(run["specimen"]),
            "applied_input_torque_Nm": float(meta["applied_input_torque_Nm"]),
            "applied_load_torque_Nm": float(meta["applied_load_torque_Nm"]),
            **error_columns(variation["errors"]),
            "static_error_rms_m": float(variation["static_error_rms_m"]),
            **{factor_column(k): float(v) for k, v in sorted({**variation["stiffness_factors"],
                                                               **variation["damping_factors"]}.items())},
            "fs_hz": float(run["fs_hz"]),
            "dt_s": float(meta["dt_s"]),
            **_record_columns(meta["record"]),
        })
    runs = pd.DataFrame(rows).astype({"specimen": "int32"})
    keys = list(zip(runs["fault"], runs["severity"]))
    check_classes(keys, classes)
    ranked = runs.assign(label=[classes[k][0] for k in keys])
    twins = ranked[ranked.duplicated(_RUN_SORT, keep=False)]
    if len(twins):
        raise ValueError(f"runs {twins['run_id'].tolist()} share their {_RUN_SORT}: one run given twice?")
    order = ranked.sort_values(_RUN_SORT, kind="mergesort", key=_sort_key(profiles)).index
    return runs.loc[order].reset_index(drop=True), channel_units, order.tolist()


def _record_columns(record: dict[str, Any]) -> dict[str, Any]:
    """The runs table's columns of a run's record (:func:`gearlib.dynamics.record.simulate_record`, and
    the revolutions :func:`gearlib.data.runs.write_run_tables` adds)."""
    error = record.get("periodicity_error")
    return {"record_revolutions": int(record["revolutions"]),
            "record_method": str(record["method"]),
            "periodicity_error": float(max(error.values())) if error else float("nan")}


# The class (label, its int index) orders the faults: healthy, the pitch crack by depth, then the tooth faults;
# within a class the constant-speed rows come first, in their order without profile points, then each profile
# point's. The leading keys are a run's own (_RUN_SORT); the records sort by revolutions_averaged for window_id.
_RUN_SORT = ["variant", "label", "profile", "input_torque_Nm", "speed_rpm", "specimen"]
_SORT = [*_RUN_SORT, "noise_level", "channel", "window_id"]
_ROW_SORT = {"features": _SORT[len(_RUN_SORT):], "windows": _SORT[len(_RUN_SORT):],
             "records": ["noise_level", "channel", "revolutions_averaged"]}


def _sort_key(profiles: Sequence[str]):
    """``key`` of :meth:`pandas.DataFrame.sort_values`: ``profile`` by its rank (``constant`` 0, then the
    profile points in the order of ``profiles``), noise levels by theirs
    (:func:`gearlib.core.noise_levels.noise_sort_key`), every other column as it is."""
    ranks = {name: rank for rank, name in enumerate([CONSTANT, *profiles])}

    def key(column: pd.Series) -> pd.Series:
        return column.map(ranks) if column.name == "profile" else noise_sort_key(column)

    return key


def _heads(paths: Sequence[str | Path]) -> pd.DataFrame:
    """The first row of one file of each schema among ``paths``, concatenated: their concatenation's
    columns and dtypes are those of all the files' (what :func:`pandas.concat` makes of a column
    missing from some, of a run without baselines, say), read from one row per schema."""
    seen: dict[pa.Schema, Path] = {}
    for path in paths:
        seen.setdefault(pq.read_schema(path).remove_metadata(), Path(path))
    return pd.concat([pq.ParquetFile(p).read_row_group(0).slice(0, 1).to_pandas() for p in seen.values()],
                     ignore_index=True)


def _run_rows(name: str, path: str | Path, heads: pd.DataFrame, run: pd.Series, label: int,
              config: dict[str, Any], profiles: Sequence[str]) -> pd.DataFrame:
    """One run's rows of table ``name``: as in the table's concatenation (``heads``: :func:`_heads`),
    labelled (class ``label``), sorted by :data:`_ROW_SORT`; checked to carry ``run``'s keys and finite
    features."""
    rows = pd.concat([heads, pd.read_parquet(path)], ignore_index=True).iloc[len(heads):]
    rows = with_labels(rows, config["grid"]["crack_depth_mm"], fault_cases(config)).sort_values(
        _ROW_SORT[name], kind="mergesort", ignore_index=True, key=_sort_key(profiles))
    keys, want = rows[_RUN_SORT].drop_duplicates(), [*run[["variant"]], label, *run[_RUN_SORT[2:]]]
    if len(keys) != 1 or keys.iloc[0].tolist() != want:
        raise ValueError(f"{path}: its rows' {_RUN_SORT} are not all its run's {want} (from the features' metadata)")
    if name != "windows" and not np.isfinite(rows[list(FEATURE_NAMES)].to_numpy(dtype=float)).all():
        raise ValueError(f"{name} of run {run['run_id']} contain NaN or infinite values ({path})")
    return rows


def build_dataset(feature_paths: Sequence[str | Path], window_paths: Sequence[str | Path],
                  record_paths: Sequence[str | Path], out_dir: str | Path, config: dict[str, Any],
                  group_bytes: int = GROUP_BYTES, file_bytes: int = FILE_BYTES) -> dict[str, Path]:
    """Assemble the published tables from the per-run features, windows and records files, run by run.

    The card and the two descriptors, which report the benchmark of these tables, are written
    after it by :func:`gearlib.publish.card.write_card`.

    Parameters
    ----------
    feature_paths, window_paths, record_paths : sequence of path
        Per-run files written by the workflow's simulate rule (same order).
    out_dir : path
        Destination folder; it receives the partitioned tables ``features/``, ``windows/`` and
        ``records/`` (by ``variant``) and ``runs.parquet``, all of them only if every run's rows are
        good (no NaN or infinite feature, the keys of its run).
    config : dict
        The configuration the runs were made with (its ``grid.crack_depth_mm`` and ``faults`` are the
        classes, :func:`gearlib.data.runs.labels`; ``grid.profiles`` orders the profile points).
    group_bytes, file_bytes : int
        Row-group and part size of the tables [bytes of Arrow memory]
        (:func:`gearlib.core.partitioned.partitioned_table`).

    Returns
    -------
    dict
        Table name (:data:`gearlib.data.schema.TABLES`) -> path.
    """
    inputs = {"features": list(feature_paths), "windows": list(window_paths), "records": list(record_paths)}
    if len({len(paths) for paths in inputs.values()}) != 1:
        raise ValueError(f"one features, windows and records file per run, got {[len(p) for p in inputs.values()]}")
    out = Path(out_dir)
    crack_depths, cases = config["grid"]["crack_depth_mm"], fault_cases(config)
    profiles = [p.name for p in profile_points(config)]
    classes = labels(crack_depths, cases)
    runs, channel_units, order = _read_runs(feature_paths, classes, profiles)
    provenance = {"config": config, "channel_units": channel_units, "package_versions": package_versions()}
    heads = {name: _heads(paths) for name, paths in inputs.items()}
    units = {"features": feature_units(), "windows": WINDOW_UNITS, "records": record_units()}
    with ExitStack() as stack:
        writers = {}
        for name, head in heads.items():
            labelled = with_labels(head, crack_depths, cases)
            writers[name] = stack.enter_context(partitioned_table(
                out / TABLE_PATHS[name], PARTITION, pa.Schema.from_pandas(labelled, preserve_index=False), provenance,
                units[name], window_write_options(labelled) if name != "features" else None, group_bytes, file_bytes))
        for position, (_, run) in zip(order, runs.iterrows()):
            label = classes[(run["fault"], run["severity"])][0]
            for name, paths in inputs.items():
                writers[name].write(_run_rows(name, paths[position], heads[name], run, label, config, profiles))
        write_parquet(runs, out / TABLE_PATHS["runs"], provenance, run_units(runs))
    return {name: out / path for name, path in TABLE_PATHS.items()}
