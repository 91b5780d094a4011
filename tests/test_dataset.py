"""Tests of gearlib.data.dataset: windows, sensor noise, per-run tables and the published dataset.

Synthetic signals stand in for simulations here (a mesh-frequency tone with a once-per-revolution
pulse), so these tests do not depend on the dynamics; tests/test_workflow.py runs the real thing.
"""

import json
import math
import os

# The Hugging Face loader must never reach the network here (read by `datasets` at import).
os.environ["HF_DATASETS_OFFLINE"] = "1"
os.environ["HF_HUB_OFFLINE"] = "1"

import duckdb
import frictionless
import numpy as np
import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from gearlib.data import dataset
from gearlib.signals.features import FEATURE_NAMES, compute_features
from gearlib.core.io import read_metadata, read_units, write_parquet
from gearlib.physics.gear_errors import draw_ideal, draw_iso1328
from gearlib.core.parameters import GearPair, ParameterError, load_config, variant_config
from gearlib.core.channels import channel_description, channel_unit
from gearlib.core.io import sha256
from gearlib.core.seeds import noise_rng

FS = 20000.0


def synthetic_signals(speed_rpm, duration_s, crack_pulse, channels=("acc_y2", "dte"), fs=FS):
    """A mesh tone (z1 = 36 per revolution) plus a pulse each revolution, sampled from t = 0."""
    t = np.arange(int(duration_s * fs)) / fs
    f_s = speed_rpm / 60.0
    phase = (t * f_s) % 1.0
    out = {"time_s": t}
    for i, c in enumerate(channels):
        out[c] = (1.0 + i) * (np.sin(2 * np.pi * 36 * f_s * t) + crack_pulse * np.exp(-((phase - 0.3) / 0.005) ** 2))
    return pd.DataFrame(out)


@pytest.fixture
def config():
    c = load_config()
    c["features"] = {"revolutions_per_window": 1, "windows_per_run": 3, "snr_db": [30.0, 10.0]}
    c["variant_sections"] = {name: {"errors": variant_config(c, name)["errors"]} for name in ("idealised", "realistic")}
    return c


def test_window_starts_whole_revolutions_integer_samples():
    starts, length = dataset.window_starts(10_000, FS, 1000.0, 1, 5)
    assert length == 1200  # 20 kHz * 60 / 1000 rpm
    np.testing.assert_array_equal(starts, [0, 1200, 2400, 3600, 4800])


def test_window_starts_fractional_revolution_does_not_drift():
    # 900 rpm at 20 kHz: 1333.33 samples per revolution.
    n_rev = FS * 60 / 900.0
    starts, length = dataset.window_starts(40_000, FS, 900.0, 2, 10)
    assert length == round(2 * n_rev)
    exact = np.arange(10) * 2 * n_rev
    assert np.max(np.abs(starts - exact)) <= 0.5
    assert np.all(np.diff(starts) >= length - 1)  # consecutive, at most one sample overlap from rounding


def test_window_starts_refuses_short_record():
    with pytest.raises(ParameterError, match="record holds"):
        dataset.window_starts(5000, FS, 1000.0, 1, 5)
    with pytest.raises(ParameterError, match="windows_per_run"):
        dataset.window_starts(5000, FS, 1000.0, 1, 0)


@pytest.mark.parametrize("speed", [600.0, 900.0, 1000.0, 1500.0, 2345.6])
def test_recorded_duration_holds_the_windows(speed):
    duration = dataset.recorded_duration_s(FS, speed, 2, 4)
    dataset.window_starts(int(duration * FS), FS, speed, 2, 4)


def test_noise_reaches_the_requested_snr():
    rng = np.random.default_rng(1)
    x = 3.0 + np.sin(np.linspace(0, 400 * np.pi, 200_000))  # variance 0.5, large mean
    for snr in (30.0, 10.0, 0.0):
        noise = rng.normal(0.0, dataset.noise_std(x, snr), x.size)
        measured = 10 * math.log10(np.var(x) / np.var(noise))
        # the sample variance of 2e5 normals has a relative std of 0.3 %, i.e. 0.014 dB
        assert measured == pytest.approx(snr, abs=0.1)


def test_noise_std_refuses_constant_signal():
    with pytest.raises(ParameterError, match="constant"):
        dataset.noise_std(np.ones(100), 20.0)


def test_noise_streams_are_deterministic_and_distinct():
    run = {"crack_depth_mm": 0.3, "input_torque_Nm": 40.0, "speed_rpm": 1000.0, "specimen": 1}
    draw = lambda r, ch, snr, seed=7: noise_rng(seed, r, ch, snr).normal(size=8)  # noqa: E731
    np.testing.assert_array_equal(draw(run, "acc_y2", 20.0), draw(run, "acc_y2", 20.0))
    others = [draw(run, "acc_y3", 20.0), draw(run, "acc_y2", 10.0), draw({**run, "specimen": 2}, "acc_y2", 20.0),
              draw({**run, "crack_depth_mm": 0.5}, "acc_y2", 20.0), draw(run, "acc_y2", 20.0, seed=8)]
    for other in others:
        assert not np.allclose(draw(run, "acc_y2", 20.0), other)


def test_labels_ascending_healthy_first():
    assert dataset.labels([0.5, 0.0, 1.1]) == {0.0: (0, "healthy"), 0.5: (1, "crack_0.5mm"), 1.1: (2, "crack_1.1mm")}


def _run(q, specimen=0, speed=1000.0, variant="idealised"):
    return {"variant": variant, "crack_depth_mm": q, "input_torque_Nm": 40.0, "speed_rpm": speed, "specimen": specimen,
            "fs_hz": FS}


def test_run_tables_rows_noise_and_recomputable_features(config):
    run = _run(0.5)
    duration = dataset.recorded_duration_s(FS, 1000.0, 1, 3)
    signals = synthetic_signals(1000.0, duration, crack_pulse=0.5)
    features, windows = dataset.run_tables(signals, run, config)
    assert len(features) == len(windows) == 3 * 2 * 2  # windows x channels x SNR levels
    assert set(features.columns) >= {"run_id", "window_id", "snr_db", "channel", *FEATURE_NAMES}
    assert np.isfinite(features[list(FEATURE_NAMES)].to_numpy()).all()
    # Noise: the stored window minus the clean one has the variance the SNR asks for.
    clean = signals["acc_y2"].to_numpy()[:3600]
    noisy = np.concatenate(list(windows.query("channel == 'acc_y2' and snr_db == 10.0")["samples"]))
    measured = 10 * math.log10(np.var(clean) / np.var(noisy - clean))
    assert measured == pytest.approx(10.0, abs=0.5)  # 3600 samples: 0.1 dB std
    assert windows["samples"].iloc[0].dtype == np.float32
    # Each feature row is exactly compute_features of the stored float32 window.
    row = windows.iloc[5]
    expected = compute_features(row["samples"].astype(float), FS, 1000.0, 36, 90)
    got = features.iloc[5]
    assert (got["run_id"], got["window_id"], got["channel"], got["snr_db"]) == \
        (row["run_id"], row["window_id"], row["channel"], row["snr_db"])
    for name in FEATURE_NAMES:
        assert got[name] == expected[name]


GEARS = GearPair.default()
ERRORS = {"idealised": draw_ideal(np.random.SeedSequence(1), GEARS, 1e-8).summary(GEARS),
          "realistic": draw_iso1328(np.random.SeedSequence(2), GEARS, 5).summary(GEARS)}


def _write_runs(tmp_path, config, runs):
    feature_paths, window_paths = [], []
    for i, run in enumerate(runs):
        duration = dataset.recorded_duration_s(FS, run["speed_rpm"], 1, 3)
        signals = synthetic_signals(run["speed_rpm"], duration, crack_pulse=run["crack_depth_mm"])
        sig = tmp_path / f"signals_{i}.parquet"
        meta = {"run": run, "variation": {"errors": ERRORS[run["variant"]], "static_error_rms_m": 1e-6,
                                          "stiffness_factors": {"a.k": 1.01},
                                          "damping_factors": {"a.c": 0.99}},
                "input_torque_Nm": 40.4, "load_torque_Nm": 101.0, "dt_s": 5e-7}
        write_parquet(signals, sig, meta, {c: channel_unit(c) for c in signals.columns})
        feature_paths.append(tmp_path / f"f_{i}.parquet")
        window_paths.append(tmp_path / f"w_{i}.parquet")
        dataset.write_run_tables(sig, feature_paths[-1], window_paths[-1], config)
    return feature_paths, window_paths


def _benchmark_of(features_path, folder):
    """Detection tables of a made-up benchmark of ``features_path``, through gearlib.ml.detection's
    own metrics and POD fit: fm4 of dte alarms on 1 healthy window in 20 and on every 0.5 mm one."""
    from gearlib.ml import detection

    depths = np.repeat([0.0, 0.5], 20)
    alarm = np.r_[np.arange(20) == 0, np.ones(20, bool)]
    detections = pd.DataFrame({
        "variant": "realistic", "folds": "group_by_run", "features": "standard",
        "detector": "fm4", "family": "threshold", "channel_set": "dte", "baseline": "global",
        "protocol": "healthy_only", "snr_db": 30.0, "crack_depth_mm": depths, "fold": np.arange(40) % 2,
        "score": alarm + np.linspace(0, 0.1, 40), "alarm_fa_0.01": alarm, "alarm_fa_0.05": alarm})
    provenance = {"dataset_sha256": sha256(features_path)}
    metrics = write_parquet(detection.detection_metrics(detections, [0.01, 0.05]),
                            folder / "detection_metrics.parquet", provenance)
    pods = write_parquet(detection.pod_table(detections, [0.01, 0.05]), folder / "pod.parquet", provenance)
    return metrics, pods


def _build(tmp_path, config, runs):
    """The tables, a benchmark of them and the card: every file of the published dataset."""
    f, w = _write_runs(tmp_path, config, runs)
    tables = dataset.build_dataset(f, w, tmp_path / "dataset", config)
    metrics, pods = _benchmark_of(tables["features"], tmp_path)
    return dataset.write_card(tmp_path / "dataset", config, metrics, pods, config["benchmark"])


@pytest.fixture
def built(tmp_path, config):
    config["grid"] = {"crack_depth_mm": [0.0, 0.5], "input_torque_Nm": [40.0], "speed_rpm": [1000.0, 1500.0]}
    runs = [_run(q, s, speed, v) for q in (0.5, 0.0) for speed in (1500.0, 1000.0)
            for v, s in (("realistic", 0), ("idealised", 1))]
    return _build(tmp_path, config, runs), config


def test_build_dataset_tables_units_and_labels(built):
    paths, config = built
    features = pd.read_parquet(paths["features"])
    assert len(features) == 8 * 3 * 2 * 2
    # sorted by variant, then crack depth
    assert features["variant"].tolist() == ["idealised"] * 48 + ["realistic"] * 48
    assert features["label"].tolist() == ([0] * 24 + [1] * 24) * 2
    assert set(features.loc[features["crack_depth_mm"] == 0.0, "label_name"]) == {"healthy"}
    units = read_units(paths["features"])
    assert units["crack_depth_mm"] == "mm" and units["snr_db"] == "dB"
    assert all(name in units for name in FEATURE_NAMES)
    meta = read_metadata(paths["features"])
    assert meta["channel_units"] == {"acc_y2": "m/s^2", "dte": "m"}
    assert meta["config"]["grid"] == config["grid"]
    windows = pd.read_parquet(paths["windows"])
    pd.testing.assert_frame_equal(windows[["run_id", "window_id", "channel", "snr_db"]],
                                  features[["run_id", "window_id", "channel", "snr_db"]])
    runs = pd.read_parquet(paths["runs"])
    assert len(runs) == 8 and runs["run_id"].is_unique
    assert runs["run_id"].iloc[0] == "idealised-q0.0-T40.0-n1000.0-s1"
    assert runs[["variant", "specimen"]].value_counts().to_dict() == {("idealised", 1): 4, ("realistic", 0): 4}
    realistic = runs[runs["variant"] == "realistic"].iloc[0]
    assert realistic["errors_model"] == "iso1328" and realistic["errors_grade"] == 5
    assert len(realistic["gear_flank_position_m"]) == 90 and 0 < realistic["gear_runout_m"] < 18e-6
    assert read_units(paths["runs"])["pinion_cumulative_pitch_m"] == "m"


def test_windows_stored_as_plain_float32(built):
    paths, _ = built
    assert pq.read_schema(paths["windows"]).field("samples").type == pa.list_(pa.float32())
    meta = pq.read_metadata(paths["windows"])
    column = [meta.row_group(0).column(i) for i in range(meta.num_columns)
              if meta.row_group(0).column(i).path_in_schema == "samples.list.element"][0]
    n_values = sum(len(w) for w in pd.read_parquet(paths["windows"])["samples"])
    assert column.total_uncompressed_size < 4.1 * n_values  # 4 bytes a sample, no dictionary index


def test_dataset_readable_by_every_reader(built):
    paths, _ = built
    for name in ("features", "windows", "runs"):
        path = str(paths[name])
        n = pq.read_metadata(path).num_rows
        assert len(pd.read_parquet(path)) == n
        assert pl.read_parquet(path).height == n
        assert duckdb.sql(f"SELECT count(*) FROM '{path}'").fetchall()[0][0] == n
    lengths = duckdb.sql(f"SELECT DISTINCT len(samples) FROM '{paths['windows']}' ORDER BY 1").fetchall()
    assert lengths == [(800,), (1200,)]  # one revolution at 1500 and at 1000 rpm


def test_datapackage_valid_with_hashes(built):
    paths, _ = built
    descriptor = json.loads(paths["datapackage"].read_text())
    report = frictionless.validate(str(paths["datapackage"]))
    assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])
    for resource in descriptor["resources"]:
        path = paths["datapackage"].parent / resource["path"]
        assert resource["hash"] == f"sha256:{sha256(path)}"
    assert {r["name"] for r in descriptor["resources"]} == {"features", "windows", "runs", "card", "croissant"}
    fields = {f["name"]: f for f in descriptor["resources"][0]["schema"]["fields"]}
    assert fields["speed_rpm"]["unit"] == "rpm" and fields["kurtosis"]["type"] == "number"


def test_datapackage_detects_a_changed_file(built):
    paths, _ = built
    with open(paths["runs"], "ab") as fh:
        fh.write(b"\0")
    report = frictionless.validate(str(paths["datapackage"]))
    assert not report.valid


def test_card_answers_the_usual_questions(built):
    paths, config = built
    card = paths["card"].read_text()
    for heading in ("## Columns", "## Channels", "## Gear, shaft and bearing parameters",
                    "## How the windows were cut", "## Labels", "## Recommended splits", "## Licence",
                    "## How to cite", "## How to rebuild"):
        assert heading in card
    assert "CC-BY-4.0" in card
    for key, value in config["pinion_shaft"].items():
        assert f"| `{key}` | {value} |" in card
    assert str(config["gear_pair"]["tooth_width_m"]) in card
    assert "float32" in card and "1000 rpm: 1200 samples" in card


def test_card_says_what_the_benchmark_found(built):
    paths, _ = built
    card = paths["card"].read_text()
    found = card[card.index("## What the benchmark found"):card.index("## Columns")]
    # the made-up benchmark: 1 false alarm in 20 healthy windows, every 0.5 mm window found
    assert "### Detection capability (target false-alarm rate 1%)" in found
    assert "| healthy_only | 30 | fm4 | dte | global | 0.975 | 0.050 | 1.000 |" in found
    assert "≤ smallest tested depth (every crack found)" in found
    assert "benchmark:" in card.split("Configuration:")[1]  # the benchmark settings are recorded


def test_card_refuses_the_benchmark_of_other_tables(built, tmp_path):
    paths, config = built
    metrics, pods = _benchmark_of(paths["runs"], tmp_path)  # recorded sha256: not the features'
    with pytest.raises(ValueError, match="rerun the benchmark"):
        dataset.write_card(paths["card"].parent, config, metrics, pods, config["benchmark"])


def test_build_dataset_is_byte_deterministic(tmp_path, config):
    config["grid"] = {"crack_depth_mm": [0.0, 0.5], "input_torque_Nm": [40.0], "speed_rpm": [1000.0]}
    runs = [_run(0.0), _run(0.5)]
    digests = []
    for name in ("a", "b"):
        d = tmp_path / name
        d.mkdir()
        paths = _build(d, config, runs)
        digests.append({k: sha256(p) for k, p in paths.items()})
    assert digests[0] == digests[1]


def test_croissant_validates_and_reads_the_records(built):
    import mlcroissant as mlc

    paths, _ = built
    ds = mlc.Dataset(jsonld=str(paths["croissant"]))  # raises on a validation error
    assert not ds.metadata.issues.errors
    meta = json.loads(paths["croissant"].read_text())
    for file in meta["distribution"]:
        assert file["sha256"] == sha256(paths["datapackage"].parent / file["contentUrl"])
    for name in ("features", "windows", "runs"):
        df = pd.read_parquet(paths[name])
        records = list(ds.records(name))
        assert len(records) == len(df)
        for i in (0, len(df) - 1):  # mlcroissant keeps the file's row order
            for column in df.columns:
                got, want = records[i][f"{name}/{column}"], df[column].iloc[i]
                if isinstance(got, bytes):
                    assert got.decode() == want
                else:
                    np.testing.assert_array_equal(got, want)
    fields = {f["name"]: f for f in meta["recordSet"][0]["field"]}
    assert fields["label"]["dataType"] == ["sc:Integer", "cr:Label"]
    assert fields["speed_rpm"]["description"].endswith("[rpm]")
    windows = {f["name"]: f for f in meta["recordSet"][1]["field"]}
    assert windows["samples"]["repeated"] is True and windows["samples"]["dataType"] == "sc:Float"


def _front_matter(card_path):
    text = card_path.read_text()
    assert text.startswith("---\n")
    return yaml.safe_load(text.split("---\n")[1])


def test_hugging_face_configs_load_every_table(built, tmp_path):
    import datasets

    paths, config = built
    folder = paths["card"].parent
    meta = _front_matter(paths["card"])
    assert meta["license"] == "cc-by-4.0" and meta["pretty_name"] == config["dataset"]["title"]
    assert [c["config_name"] for c in meta["configs"]] == ["features", "windows", "runs"]
    info = {i["config_name"]: datasets.Features._from_yaml_list(i["features"]) for i in meta["dataset_info"]}
    for cfg in meta["configs"]:
        name = cfg["config_name"]
        files = {f["split"]: str(folder / f["path"]) for f in cfg["data_files"]}
        table = pq.read_table(paths[name])
        loaded = datasets.load_dataset("parquet", data_files=files, split="train", cache_dir=str(tmp_path / "hf"))
        assert loaded.num_rows == table.num_rows
        assert loaded.column_names == table.column_names
        assert loaded.features == info[name]  # the card's dataset_info is what the loader finds
        assert loaded[0]["run_id"] == table.column("run_id")[0].as_py()
        # the folder itself, driven by the card's configs
        by_card = datasets.load_dataset(str(folder), name, split="train", cache_dir=str(tmp_path / "hf"))
        assert by_card.num_rows == table.num_rows and by_card.features == info[name]


def test_the_three_descriptions_list_the_same_fields(built):
    paths, _ = built
    package = json.loads(paths["datapackage"].read_text())
    croissant = json.loads(paths["croissant"].read_text())
    hf = {i["config_name"]: i["features"] for i in _front_matter(paths["card"])["dataset_info"]}
    for i, name in enumerate(("features", "windows", "runs")):
        stored = pq.read_schema(paths[name]).names
        frictionless_fields = package["resources"][i]["schema"]["fields"]
        croissant_fields = croissant["recordSet"][i]["field"]
        assert [f["name"] for f in frictionless_fields] == stored
        assert [f["name"] for f in croissant_fields] == stored
        assert [f["name"] for f in hf[name]] == stored
        for fr, cr in zip(frictionless_fields, croissant_fields):
            assert cr["description"] == fr["description"] + (f" [{fr['unit']}]" if "unit" in fr else "")


def _baseline_and_run(config, q=1.1, specimen=0):
    """Synthetic baseline record (healthy) and a run of the same specimen and operating point."""
    duration = dataset.recorded_duration_s(FS, 1000.0, 1, 3)
    base_run = {**_run(0.0, specimen), "baseline": True}
    record = dataset.baseline_record(synthetic_signals(1000.0, duration, crack_pulse=0.0), base_run, config)
    return record, _run(q, specimen), synthetic_signals(1000.0, duration, crack_pulse=q)


def test_baseline_record_and_features_relative_to_it(config):
    """The record holds every window's indicators and TSA; a run's delta_<f> is its own f minus the
    record's at the same phase of the hunting period (recomputed here from the stored values), and
    its baseline-relative rows name the record. The baseline's noise is its own draw."""
    record, run, signals = _baseline_and_run(config)
    assert len(record) == 3 * 2 * 2 and set(record["run_id"]) == {"idealised-baseline-T40.0-n1000.0-s0"}
    assert record["hunting_phase"].tolist() == [0, 1, 2] * 4  # 36/90 teeth: 5-revolution hunting period
    assert dataset.hunting_phase([0, 4, 5, 7], 1, 36, 90).tolist() == [0, 4, 0, 2]
    assert dataset.hunting_phase([1, 3], 2, 36, 90).tolist() == [2, 1]
    features, _ = dataset.run_tables(signals, run, config, baseline=record)
    plain, _ = dataset.run_tables(signals, run, config)
    assert set(features["baseline_id"]) == {"idealised-baseline-T40.0-n1000.0-s0"}
    pd.testing.assert_frame_equal(features[plain.columns], plain)  # the window's own features unchanged
    for _, row in features.iterrows():
        base = record[(record["snr_db"] == row["snr_db"]) & (record["channel"] == row["channel"])
                      & (record["hunting_phase"] == row["window_id"] % 5)]
        assert len(base) == 1
        for name in FEATURE_NAMES:
            assert row[f"delta_{name}"] == pytest.approx(row[name] - base[name].iloc[0], rel=1e-12, abs=1e-300)
    # the crack pulse is in the run, not in its healthy baseline: the change signals see it (at 30 dB)
    _, healthy_run, healthy_signals = _baseline_and_run(config, q=0.0)
    healthy, _ = dataset.run_tables(healthy_signals, healthy_run, config, baseline=record)
    # healthy: the two records' independent noise only, var(r_b) / V_r = 1 + 1/M with M = 1 baseline window
    # per phase (a 1024-sample variance ratio: 6 % standard error, 5 of them allowed)
    np.testing.assert_allclose(healthy["residual_bl_energy"], 2.0, atol=0.3 * 2.0)
    clean = features["snr_db"] == 30.0
    assert features.loc[clean, "residual_bl_energy"].min() > 4 * 2.0
    # its own noise: not the q = 0 run's draw with the same keys
    base_run = {**_run(0.0), "baseline": True}
    assert not np.allclose(noise_rng(1, base_run, "dte", 30.0).normal(size=8),
                           noise_rng(1, _run(0.0), "dte", 30.0).normal(size=8))


def test_baseline_of_another_specimen_or_point_is_refused(config):
    record, run, signals = _baseline_and_run(config)
    with pytest.raises(ParameterError, match="needs the baseline record idealised-baseline-T40.0-n1000.0-s1"):
        dataset.run_tables(signals, {**run, "specimen": 1}, config, baseline=record)
    with pytest.raises(ParameterError, match="not a baseline record"):
        dataset.baseline_record(signals, run, config)


def test_sensor_path_tables_tacho_windows_housing_channel_and_quantised_samples():
    """One real run of the realistic variant's sensor path (errors of the idealised one, to stay lean)."""
    from gearlib.signals.adc import lsb
    from gearlib.signals.condition_indicators import TACHO_MARGIN
    from gearlib.physics.stiffness_table import stiffness_table_from_config
    from gearlib.sensors.path import sensor_config
    from gearlib.dynamics.variation import simulate_specimen

    base = load_config()
    base["features"] = {"revolutions_per_window": 1, "windows_per_run": 3, "snr_db": [40.0]}
    plain = variant_config(base, "idealised")
    sensed = {**plain, "sensor": variant_config(base, "realistic")["sensor"]}
    table = stiffness_table_from_config(plain, 1.1e-3)
    speed = 1500.0
    per_rev = FS * 60 / speed  # 800 samples
    duration = dataset.recorded_duration_s(FS, speed, 1, 3, tachometer=True)
    assert duration * FS == pytest.approx(4 * per_rev + 2 * TACHO_MARGIN + 2)
    signals, meta = simulate_specimen(sensed, table, 1.1, 60.0, speed, 0, duration)
    assert list(signals.columns[-2:]) == ["acc_housing", "tacho"]
    assert (channel_unit("acc_housing"), channel_unit("tacho")) == ("m/s^2", "V")
    assert "housing" in channel_description("acc_housing") and "tacho" in channel_description("tacho")
    features, windows = dataset.run_tables(signals, meta["run"], sensed)
    assert "tacho" not in set(features["channel"]) and "acc_housing" in set(features["channel"])
    assert np.isfinite(features[list(FEATURE_NAMES)].to_numpy()).all()
    # windows from pulse to pulse with the interpolation's margin each side
    lengths = windows["samples"].map(len)
    assert set(lengths) <= {int(per_rev) + 2 * TACHO_MARGIN + k for k in (1, 2)}
    row = windows.query("channel == 'acc_y2'").iloc[1]
    pulses = row["tacho_pulses_s"]
    assert pulses.size == 4  # the window's two, the one before and the one after (the middle window)
    assert pulses[1] * FS == pytest.approx(TACHO_MARGIN, abs=1.0)
    assert (pulses[2] - pulses[1]) * speed / 60 == pytest.approx(1.0, abs=1e-4)
    # quantised after the noise: every stored value is a level of the 16-bit converter (float32)
    adc = sensor_config(sensed).adc
    step = lsb(adc.bits, adc.full_scale["acc_housing"])
    samples = windows.query("channel == 'acc_housing'")["samples"].iloc[0].astype(float)
    np.testing.assert_allclose(samples / step, np.round(samples / step), atol=1e-3)
    assert np.unique(np.round(windows.query("channel == 'dte'")["samples"].iloc[0] / 1e-12)).size > 100  # not quantised
    # the features are those of the stored window and its pulses, as a user would recompute them
    expected = compute_features(row["samples"].astype(float), FS, speed, 36, 90, pulse_times_s=pulses)
    got = features.query("channel == 'acc_y2'").iloc[1]
    for name in FEATURE_NAMES:
        assert got[name] == expected[name]
    # the idealised variant's sensor section (all off) is the same as none
    off_signals, off_meta = simulate_specimen(plain, table, 1.1, 60.0, speed, 0, duration)
    for c in off_signals.columns:
        np.testing.assert_array_equal(off_signals[c].to_numpy(), signals[c].to_numpy())
    no_section = {k: v for k, v in plain.items() if k != "sensor"}
    off = dataset.run_tables(off_signals, off_meta["run"], plain)
    pd.testing.assert_frame_equal(off[0], dataset.run_tables(off_signals, off_meta["run"], no_section)[0],
                                  check_exact=True)
    assert "tacho_pulses_s" not in off[1].columns
