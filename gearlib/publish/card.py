"""The published dataset's card and descriptors, written after the benchmark of its tables.

The card (:func:`gearlib.data.card.dataset_card`) reports what gearlib's benchmark found on
exactly these tables (:func:`benchmark_findings`, from :mod:`gearlib.ml.detection`), so it is
written after the benchmark, with the two descriptors (:mod:`gearlib.data.descriptors`) that
give its sha256.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

import pandas as pd

from gearlib.core.io import (atomic_path, read_list_lengths, read_metadata, read_schema, read_table, sha256, table_files,
                             table_rows, table_sha256)
from gearlib.core.templates import render
from gearlib.data.card import dataset_card
from gearlib.data.descriptors import card_front_matter, croissant, datapackage
from gearlib.data.schema import TABLE_PATHS
from gearlib.ml.config import BenchmarkConfig, DetectionConfig, FaultConfig, SpeedShiftConfig
from gearlib.ml.fault_findings import fault_markdown
from gearlib.ml.findings import findings_markdown
from gearlib.ml.speed_shift_findings import speed_shift_markdown
from gearlib.signals.features import FEATURE_NAMES


def benchmark_findings(features_path: str | Path, detection_metrics_path: str | Path, pod_path: str | Path,
                       benchmark: dict[str, Any], fault_paths: Mapping[str, str | Path] | None = None,
                       speed_shift_paths: Mapping[str, str | Path] | None = None) -> str:
    """The card's section on what the benchmark of these tables found.

    The detection-capability tables of the benchmark's ``summary.md``
    (:func:`gearlib.ml.findings.findings_markdown`), with ``speed_shift_paths`` (its
    ``speed_shift_*.parquet`` by name, :data:`gearlib.ml.speed_shift.COLUMNS`) its cross-speed section
    (:func:`gearlib.ml.speed_shift_findings.speed_shift_markdown`), and with ``fault_paths`` (the benchmark's
    ``fault_*.parquet`` by name, :data:`gearlib.ml.fault_types.COLUMNS`) its fault-type section
    (:func:`gearlib.ml.fault_findings.fault_markdown`), one heading level down, after the words of
    ``gearlib/templates/benchmark_findings.md.j2``: in the summary's order.

    Raises
    ------
    ValueError
        If the benchmark's tables were computed on another ``features`` table (their recorded
        :func:`gearlib.core.io.table_sha256` differs).
    """
    digest = table_sha256(features_path)
    fault_paths, speed_shift_paths = dict(fault_paths or {}), dict(speed_shift_paths or {})
    for path in (detection_metrics_path, pod_path, *fault_paths.values(), *speed_shift_paths.values()):
        recorded = read_metadata(path).get("dataset_sha256")
        if recorded != digest:
            raise ValueError(f"{path} is the benchmark of the features table sha256 {recorded}, not of "
                             f"{features_path} ({digest}): rerun the benchmark")
    section = findings_markdown(pd.read_parquet(detection_metrics_path), pd.read_parquet(pod_path),
                                DetectionConfig.from_dict(benchmark["detection"], FEATURE_NAMES), level=3)
    cfg = BenchmarkConfig.from_dict(benchmark)
    if speed_shift_paths:
        status = {read_metadata(path)["speed_shift_status"] for path in speed_shift_paths.values()}
        if len(status) != 1:
            raise ValueError(f"the speed_shift tables {sorted(speed_shift_paths)} come from different runs: "
                             f"statuses {sorted(status)}")
        shift = speed_shift_markdown({name: pd.read_parquet(path) for name, path in speed_shift_paths.items()},
                                     status.pop(), SpeedShiftConfig.from_dict(cfg.speed_shift, cfg.detection,
                                                                              FEATURE_NAMES), level=3)
        section = section.rstrip() + "\n\n" + shift
    if fault_paths:
        faults = fault_markdown({name: pd.read_parquet(path) for name, path in fault_paths.items()},
                                FaultConfig.from_dict(cfg.faults, cfg.detection, FEATURE_NAMES), level=3)
        section = section.rstrip() + ("\n\n" + faults if faults else "")
    return render("benchmark_findings.md.j2", benchmark=benchmark, section=section.rstrip())


def write_card(out_dir: str | Path, config: dict[str, Any], detection_metrics_path: str | Path,
               pod_path: str | Path, benchmark: dict[str, Any],
               fault_paths: Mapping[str, str | Path] | None = None,
               speed_shift_paths: Mapping[str, str | Path] | None = None) -> dict[str, Path]:
    """Write the card ``README.md`` (Hugging Face front matter), ``croissant.json`` and
    ``datapackage.json`` (last, with the sha256 of every other file) of the tables in ``out_dir``.

    Parameters
    ----------
    out_dir : path
        The folder :func:`gearlib.data.assembly.build_dataset` wrote.
    config : dict
        The configuration the tables were made with (as given to :func:`gearlib.data.assembly.build_dataset`).
    detection_metrics_path, pod_path : path
        The benchmark's ``detection_metrics.parquet`` and ``pod.parquet`` of these tables
        (:func:`benchmark_findings`).
    benchmark : dict
        The ``benchmark`` section of the configuration.
    fault_paths, speed_shift_paths : mapping of str to path, optional
        The benchmark's fault-type and cross-speed tables by name (:func:`benchmark_findings`).

    Returns
    -------
    dict
        Name -> path of each file: the tables, ``card``, ``croissant``, ``datapackage``.
    """
    out = Path(out_dir)
    paths = {name: out / path for name, path in TABLE_PATHS.items()}
    findings = benchmark_findings(paths["features"], detection_metrics_path, pod_path, benchmark, fault_paths,
                                  speed_shift_paths)
    # the card needs the features' channels, rows and whether they have baselines: not their values
    features = read_table(paths["features"], columns=[c for c in ("channel", "baseline_id")
                                                      if c in read_schema(paths["features"]).names])
    runs = read_table(paths["runs"])
    windows = read_list_lengths(paths["windows"], "samples", ["speed_rpm", "profile"])
    records = read_table(paths["records"], columns=["channel", "revolutions_averaged"])
    files = {name: table_files(path) for name, path in paths.items()}
    # each part hashed once, for the card's file list, the datapackage and the Croissant
    digests = {f: sha256(f) for parts in files.values() for f in parts}
    card = card_front_matter(paths, config) + dataset_card(
        features, windows, runs, records, {**config, "benchmark": benchmark}, read_metadata(paths["features"])["channel_units"],
        {name: sum(f.stat().st_size for f in parts) for name, parts in files.items()},
        [(f.relative_to(out).as_posix(), table_rows(f), f.stat().st_size, digests[f]) for parts in files.values()
         for f in parts], findings)
    with atomic_path(out / "README.md") as tmp:
        tmp.write_text(card, encoding="utf-8")
    paths["card"] = out / "README.md"
    for name, file, describe in (("croissant", "croissant.json", croissant), ("datapackage", "datapackage.json", datapackage)):
        with atomic_path(out / file) as tmp:
            tmp.write_text(json.dumps(describe(paths, config, digests), indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
        paths[name] = out / file
    return paths
