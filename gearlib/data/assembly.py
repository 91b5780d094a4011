"""Dataset assembly: the published tables from every run's features and windows files.

The per-run files of the workflow's simulate jobs are concatenated, sorted, labelled
(:func:`gearlib.data.runs.with_labels`) and written as ``features.parquet``,
``windows.parquet`` and ``records.parquet``, with ``runs.parquet``: one row per run from the files' metadata, with its
specimen's physical variation. The card and the descriptors are written after the benchmark
(:func:`gearlib.publish.card.write_card`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

from gearlib.core.io import package_versions, read_metadata, write_parquet
from gearlib.core.noise_levels import noise_sort_key
from gearlib.data.runs import check_classes, fault_of, labels, profile_of, run_key, with_labels
from gearlib.data.schema import (WINDOW_UNITS, error_columns, factor_column, feature_units, record_units, run_units,
                                 window_write_options)
from gearlib.dynamics.profile_points import CONSTANT, profile_points
from gearlib.physics.faults import fault_cases
from gearlib.signals.features import FEATURE_NAMES


def _read_runs(feature_paths: Sequence[str | Path], classes: dict,
               profiles: Sequence[str]) -> tuple[pd.DataFrame, dict[str, str]]:
    """One row per run from the features files' metadata, in the order of its variant, class
    (``classes``: :func:`gearlib.data.runs.labels`) and profile (:func:`_sort_key` of ``profiles``),
    and the channels' units."""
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
    rank = pd.Series([classes[k][0] for k in keys], index=runs.index)
    order = runs.assign(_class=rank).sort_values(["variant", "_class", "profile", "input_torque_Nm", "speed_rpm",
                                                  "specimen"], kind="mergesort", key=_sort_key(profiles)).index
    return runs.loc[order].reset_index(drop=True), channel_units


def _record_columns(record: dict[str, Any]) -> dict[str, Any]:
    """The runs table's columns of a run's record (:func:`gearlib.dynamics.record.simulate_record`, and
    the revolutions :func:`gearlib.data.runs.write_run_tables` adds)."""
    error = record.get("periodicity_error")
    return {"record_revolutions": int(record["revolutions"]),
            "record_method": str(record["method"]),
            "periodicity_error": float(max(error.values())) if error else float("nan")}


# The class (label) orders the faults: healthy, the pitch crack by depth, then the tooth faults; within a class
# the constant-speed rows come first, in their order without profile points, then each profile point's.
_SORT = ["variant", "label", "profile", "input_torque_Nm", "speed_rpm", "specimen", "noise_level", "channel",
         "window_id"]


def _sort_key(profiles: Sequence[str]):
    """``key`` of :meth:`pandas.DataFrame.sort_values`: ``profile`` by its rank (``constant`` 0, then the
    profile points in the order of ``profiles``), noise levels by theirs
    (:func:`gearlib.core.noise_levels.noise_sort_key`), every other column as it is."""
    ranks = {name: rank for rank, name in enumerate([CONSTANT, *profiles])}

    def key(column: pd.Series) -> pd.Series:
        return column.map(ranks) if column.name == "profile" else noise_sort_key(column)

    return key


def build_dataset(feature_paths: Sequence[str | Path], window_paths: Sequence[str | Path],
                  record_paths: Sequence[str | Path], out_dir: str | Path, config: dict[str, Any]) -> dict[str, Path]:
    """Assemble the published tables from the per-run features, windows and records files.

    The card and the two descriptors, which report the benchmark of these tables, are written
    after it by :func:`gearlib.publish.card.write_card`.

    Parameters
    ----------
    feature_paths, window_paths, record_paths : sequence of path
        Per-run files written by the workflow's simulate rule (same order).
    out_dir : path
        Destination folder; it receives ``features.parquet``, ``windows.parquet``,
        ``records.parquet`` and ``runs.parquet`` (each atomically).
    config : dict
        The configuration the runs were made with (its ``grid.crack_depth_mm`` and ``faults`` are the
        classes, :func:`gearlib.data.runs.labels`; ``grid.profiles`` orders the profile points).

    Returns
    -------
    dict
        Table name (:data:`gearlib.data.schema.TABLES`) -> path.
    """
    out = Path(out_dir)
    crack_depths, cases = config["grid"]["crack_depth_mm"], fault_cases(config)
    profiles = [p.name for p in profile_points(config)]
    runs, channel_units = _read_runs(feature_paths, labels(crack_depths, cases), profiles)

    def labelled(files, sort):
        df = with_labels(pd.concat([pd.read_parquet(p) for p in files], ignore_index=True), crack_depths, cases)
        return df.sort_values(sort, kind="mergesort", ignore_index=True, key=_sort_key(profiles))

    features, windows = labelled(feature_paths, _SORT), labelled(window_paths, _SORT)
    records = labelled(record_paths, [c if c != "window_id" else "revolutions_averaged" for c in _SORT])
    for name, table in (("features", features), ("records", records)):
        if not np.isfinite(table[list(FEATURE_NAMES)].to_numpy(dtype=float)).all():
            raise ValueError(f"{name} contain NaN or infinite values")
    provenance = {"config": config, "channel_units": channel_units, "package_versions": package_versions()}
    return {
        "features": write_parquet(features, out / "features.parquet", provenance, feature_units()),
        "windows": write_parquet(windows, out / "windows.parquet", provenance, WINDOW_UNITS,
                                 window_write_options(windows)),
        "runs": write_parquet(runs, out / "runs.parquet", provenance, run_units(runs)),
        "records": write_parquet(records, out / "records.parquet", provenance, record_units(),
                                 window_write_options(records)),
    }

