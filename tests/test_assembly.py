"""Tests of gearlib.data.assembly: the published tables from the per-run files.

The per-run files come from synthetic signals (tests/test_runs.py), written by
gearlib.data.runs.write_run_tables as the workflow's jobs write them. The assembly's memory is
tested in tests/test_assembly_memory.py.
"""

import os

import duckdb
import numpy as np
import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from gearlib.core.channels import channel_unit
from gearlib.core.io import read_metadata, read_table, read_units, table_files, table_sha256, write_parquet
from gearlib.core.noise_levels import noise_rank
from gearlib.core.parameters import GearPair, ParameterError
from gearlib.data.assembly import build_dataset
from gearlib.data.runs import with_labels, write_run_tables
from gearlib.dynamics.profile_points import profile_points
from gearlib.physics.faults import fault_cases
from gearlib.physics.gear_errors import draw_ideal, draw_iso1328
from gearlib.signals.features import FEATURE_NAMES
from gearlib.signals.indices import TIME_DOMAIN_UNITS
from gearlib.signals.windows import recorded_duration_s
from test_runs import FS, _run, config, synthetic_signals  # noqa: F401 (config: a fixture)

GEARS = GearPair.default()
ERRORS = {"idealised": draw_ideal(np.random.SeedSequence(1), GEARS, 1e-8).summary(GEARS),
          "realistic": draw_iso1328(np.random.SeedSequence(2), GEARS, 5).summary(GEARS)}


def _write_runs(tmp_path, config, runs):
    feature_paths, window_paths, record_paths = [], [], []
    for i, run in enumerate(runs):
        duration = recorded_duration_s(FS, run["speed_rpm"], 1, 3)
        signals = synthetic_signals(run["speed_rpm"], duration, crack_pulse=run["crack_depth_mm"])
        sig = tmp_path / f"signals_{i}.parquet"
        meta = {"run": run, "variation": {"errors": ERRORS[run["variant"]], "static_error_rms_m": 1e-6,
                                          "stiffness_factors": {"a.k": 1.01},
                                          "damping_factors": {"a.c": 0.99}},
                "input_torque_Nm": 40.4, "load_torque_Nm": 101.0, "dt_s": 5e-7, "fs_hz": FS,
                "record": {"method": "full", "record_samples": len(signals), "period_samples": 0,
                           "periodic_rtol": 1e-9, "reason": "a synthetic record"}}
        write_parquet(signals, sig, meta, {c: channel_unit(c) for c in signals.columns})
        feature_paths.append(tmp_path / f"f_{i}.parquet")
        window_paths.append(tmp_path / f"w_{i}.parquet")
        record_paths.append(tmp_path / f"r_{i}.parquet")
        write_run_tables(sig, feature_paths[-1], window_paths[-1], record_paths[-1], config)
    return feature_paths, window_paths, record_paths


def grid_runs(config):
    """Eight runs: two crack depths and two speeds of a realistic and an idealised specimen."""
    config["grid"] = {"crack_depth_mm": [0.0, 0.5], "input_torque_Nm": [40.0], "speed_rpm": [1000.0, 1500.0]}
    return [_run(q, s, speed, v) for q in (0.5, 0.0) for speed in (1500.0, 1000.0)
            for v, s in (("realistic", 0), ("idealised", 1))]


@pytest.fixture
def tables(tmp_path, config):
    """The four published tables of :func:`grid_runs` and the configuration."""
    runs = grid_runs(config)
    return build_dataset(*_write_runs(tmp_path, config, runs), tmp_path / "dataset", config), config


def test_build_dataset_tables_units_and_labels(tables):
    paths, config = tables
    features = read_table(paths["features"])
    assert len(features) == 8 * 3 * 2 * 2
    # sorted by variant, then crack depth
    assert features["variant"].tolist() == ["idealised"] * 48 + ["realistic"] * 48
    assert features["label"].tolist() == ([0] * 24 + [1] * 24) * 2
    assert set(features.loc[features["crack_depth_mm"] == 0.0, "label_name"]) == {"healthy"}
    units = read_units(paths["features"])
    assert units["crack_depth_mm"] == "mm" and units["noise_level"] == ""
    assert all(name in units for name in FEATURE_NAMES)
    meta = read_metadata(paths["features"])
    assert meta["channel_units"] == {"acc_y2": "m/s^2", "dte": "m"}
    assert meta["config"]["grid"] == config["grid"]
    windows = read_table(paths["windows"])
    pd.testing.assert_frame_equal(windows[["run_id", "window_id", "channel", "noise_level"]],
                                  features[["run_id", "window_id", "channel", "noise_level"]])
    runs = read_table(paths["runs"])
    assert len(runs) == 8 and runs["run_id"].is_unique
    assert runs["run_id"].iloc[0] == "idealised-q0.0-T40.0-n1000.0-s1"
    assert runs[["variant", "specimen"]].value_counts().to_dict() == {("idealised", 1): 4, ("realistic", 0): 4}
    realistic = runs[runs["variant"] == "realistic"].iloc[0]
    assert realistic["errors_model"] == "iso1328" and realistic["errors_grade"] == 5
    assert len(realistic["gear_flank_position_m"]) == 90 and 0 < realistic["gear_runout_m"] < 18e-6
    assert read_units(paths["runs"])["pinion_cumulative_pitch_m"] == "m"
    assert set(runs["record_method"]) == {"full"} and set(runs["record_revolutions"]) == {3}
    records = read_table(paths["records"])
    assert len(records) == 8 * 2 * 2 * 2  # runs x record channels x N (1, 3) x SNR levels
    assert records.columns[:14].tolist() == ["run_id", "variant", "fault", "severity", "severity_unit", "crack_depth_mm",
                                             "input_torque_Nm", "speed_rpm", "profile", "specimen", "noise_level",
                                             "channel", "label", "label_name"]
    assert set(records["profile"]) == {"constant"} and (records["window_speed_rpm"] == records["speed_rpm"]).all()
    assert set(zip(records["fault"], records["severity"])) == {("healthy", 0.0), ("pitch_crack", 0.5)}
    assert read_units(paths["records"])["revolutions_averaged"] == "revolutions"
    # N = 1 averages the first revolution: the first window's raw samples (its time-domain indices are
    # the window's); its TSA is the record's Fourier resampling, which the noise makes differ a little
    # from the window's own (tests/test_records.py: equal where the record repeats)
    first = records[records["revolutions_averaged"] == 1].reset_index(drop=True)
    window0 = features[features["window_id"] == 0].reset_index(drop=True)
    assert (first[["run_id", "channel", "noise_level"]] == window0[["run_id", "channel", "noise_level"]]).all().all()
    pd.testing.assert_frame_equal(first[list(TIME_DOMAIN_UNITS)], window0[list(TIME_DOMAIN_UNITS)])


def test_windows_stored_as_plain_float32(tables):
    paths, _ = tables
    part = table_files(paths["windows"])[0]
    assert pq.read_schema(part).field("samples").type == pa.list_(pa.float32())
    meta = pq.read_metadata(part)
    column = [meta.row_group(0).column(i) for i in range(meta.num_columns)
              if meta.row_group(0).column(i).path_in_schema == "samples.list.element"][0]
    n_values = sum(len(w) for w in pq.read_table(part, columns=["samples"])["samples"].to_pylist())
    assert column.total_uncompressed_size < 4.1 * n_values  # 4 bytes a sample, no dictionary index


def test_dataset_readable_by_every_reader(tables):
    """pandas, polars and DuckDB read each table, a partitioned folder as a glob of its parts (the README's
    recipes), in gearlib's row order, with ``variant`` a plain string column (stored in the parts)."""
    paths, _ = tables
    for name in ("features", "windows", "records", "runs"):
        path = paths[name]
        glob = str(path) if path.is_file() else f"{path}/*/*.parquet"
        ours = read_table(path, columns=["run_id", "variant"])
        pandas = pd.read_parquet(path, columns=["run_id", "variant"], partitioning=None)
        pd.testing.assert_frame_equal(pandas, ours)
        polars = pl.read_parquet(glob, columns=["run_id", "variant"])
        assert polars.schema["variant"] == pl.String and polars["run_id"].to_list() == ours["run_id"].tolist()
        duck = duckdb.sql(f"SELECT run_id, variant FROM '{glob}'")
        assert duck.types[1] == "VARCHAR" and [r[0] for r in duck.fetchall()] == ours["run_id"].tolist()
    assert ours["variant"].dtype == pd.StringDtype(na_value=np.nan)
    lengths = duckdb.sql(f"SELECT DISTINCT len(samples) FROM '{paths['windows']}/*/*.parquet' ORDER BY 1").fetchall()
    assert lengths == [(800,), (1200,)]  # one revolution at 1500 and at 1000 rpm


def _reference(paths, config, row_keys):
    """The tables as the in-memory assembly made them: every run's rows concatenated, labelled, and
    sorted (stable) by variant, label, profile (constant, then the profile points in the configuration's
    order), torque, speed, specimen, noise level (cleanest first), channel and ``row_keys``."""
    ranks = {name: i for i, name in enumerate(["constant", *(p.name for p in profile_points(config))])}

    def key(column):
        return column.map(ranks) if column.name == "profile" else (
            column.map(noise_rank) if column.name == "noise_level" else column)

    table = with_labels(pd.concat([pd.read_parquet(p) for p in paths], ignore_index=True),
                        config["grid"]["crack_depth_mm"], fault_cases(config))
    return table.sort_values(["variant", "label", "profile", "input_torque_Nm", "speed_rpm", "specimen", "noise_level",
                              "channel", *row_keys], kind="mergesort", ignore_index=True, key=key)


def test_partitioned_tables_equal_the_in_memory_assembly(tmp_path, config):
    """Rows, order, values and dtypes of each partitioned table, read back, are those of the in-memory
    assembly, with runs given out of order, parts and row groups small enough that each partition spans
    several, and the realistic runs' files carrying columns the idealised ones lack (a variant with
    baselines): missing there, as NaN in the concatenation (an int column becoming float)."""
    inputs = _write_runs(tmp_path, config, grid_runs(config))
    for path in inputs[0]:
        df = pd.read_parquet(path)
        if df["variant"].iloc[0] == "realistic":
            df = df.assign(baseline_id="b-" + df["run_id"], delta_rms=df["rms"] * 0.5,
                           baseline_windows=np.int32(3))
            write_parquet(df, path, read_metadata(path), read_units(path))
    # a row group a run, a part every run or two, where the default sizes would make one part a variant
    paths = build_dataset(*inputs, tmp_path / "dataset", config, group_bytes=1, file_bytes=8_000)
    for name, files, row_keys in (("features", inputs[0], ["window_id"]), ("windows", inputs[1], ["window_id"]),
                                  ("records", inputs[2], ["revolutions_averaged"])):
        parts = table_files(paths[name])
        assert {p.parent.name for p in parts} == {"variant=idealised", "variant=realistic"}
        groups = [pq.ParquetFile(p).metadata.num_row_groups for p in parts]
        assert len(parts) >= 2 * 2 and (name != "features" or max(groups) >= 2)  # the others: a group fills a part
        pd.testing.assert_frame_equal(read_table(paths[name]), _reference(files, config, row_keys))
    features = read_table(paths["features"])
    assert features["baseline_windows"].dtype == np.float64 and features["baseline_id"].isna().sum() == 48
    assert read_metadata(table_files(paths["features"])[-1]) == read_metadata(paths["features"])
    assert read_units(table_files(paths["records"])[-1])["revolutions_averaged"] == "revolutions"


def test_a_bad_run_leaves_no_table_behind(tmp_path, config):
    """A NaN in one run's features fails the assembly before anything is published: no table folder (nor a
    temporary one) where there was none, the previous tables untouched where there were."""
    inputs = _write_runs(tmp_path, config, grid_runs(config))
    good = build_dataset(*inputs, tmp_path / "dataset", config)
    before = {name: table_sha256(path) for name, path in good.items()}
    bad = pd.read_parquet(inputs[0][5])
    bad.loc[3, "kurtosis"] = np.nan
    write_parquet(bad, inputs[0][5], read_metadata(inputs[0][5]), read_units(inputs[0][5]))
    for out, left in ((tmp_path / "fresh", set()), (tmp_path / "dataset", {"features", "windows", "records",
                                                                              "runs.parquet"})):
        with pytest.raises(ValueError, match=r"features of run .* contain NaN"):
            build_dataset(*inputs, out, config)
        assert {f.name for f in out.iterdir()} == left  # nor a temporary folder
    assert {name: table_sha256(path) for name, path in good.items()} == before


def test_table_sha256_of_a_folder_covers_names_and_contents(tables):
    paths, _ = tables
    folder = paths["features"]
    digest = table_sha256(folder)
    parts = table_files(folder)
    os.rename(parts[-1], parts[-1].with_name("part-00007.parquet"))
    assert table_sha256(folder) != digest
    os.rename(parts[-1].with_name("part-00007.parquet"), parts[-1])
    assert table_sha256(folder) == digest
    with pytest.raises(FileNotFoundError, match="neither a Parquet file"):
        table_files(folder.parent / "nothing")



def test_tooth_fault_runs_are_classes_after_the_pitch_crack(tmp_path, config):
    """A run of a tooth fault of the faults section: its own run id, fault and severity columns in its unit,
    crack depth 0 and a label after the pitch crack's; rows ordered by class, so the healthy and pitch-crack
    rows come first, as in a dataset without faults. A run of a fault the configuration does not list is refused."""
    runs = grid_runs(config)
    config["faults"] = {"tip_chip": {"depth_mm": [1.2, 0.6], "width_fraction": 0.5}}
    chip = {**_run(0.0, 0, 1000.0, "realistic"), "fault": "tip_chip", "severity": 1.2, "severity_unit": "mm",
            "case": "tip_chip_1.2mm", "fault_parameters": {"width_fraction": 0.5}}
    paths = build_dataset(*_write_runs(tmp_path, config, [chip, *runs]), tmp_path / "dataset", config)
    features, table = read_table(paths["features"]), read_table(paths["runs"])
    assert table["run_id"].tolist()[-1] == "realistic-tip_chip_1.2mm-T40.0-n1000.0-s0"
    assert table["fault"].tolist() == ["healthy", "healthy", "pitch_crack", "pitch_crack"] * 2 + ["tip_chip"]
    mine = features[features["fault"] == "tip_chip"]
    assert set(mine["crack_depth_mm"]) == {0.0} and set(mine["severity"]) == {1.2}
    assert set(mine["severity_unit"]) == {"mm"} and set(mine["label_name"]) == {"tip_chip_1.2mm"}
    # classes: healthy 0, crack 0.5 mm 1, chip 0.6 mm 2 (no run here), chip 1.2 mm 3
    assert set(mine["label"]) == {3}
    assert all(g["label"].is_monotonic_increasing for _, g in features.groupby("variant"))
    assert read_units(paths["features"])["severity"] == "see severity_unit"
    stray = {**chip, "severity": 1.8, "case": "tip_chip_1.8mm"}
    with pytest.raises(ParameterError, match=r"\('tip_chip', 1.8\)"):
        build_dataset(*_write_runs(tmp_path / "stray", config, [stray]), tmp_path / "stray_dataset", config)
