"""Tests of gearlib.publish.card: the card reports the benchmark of its own tables, and the whole dataset.

The benchmark is made up (its detection tables computed by gearlib.ml.detection from invented
detections), on the tables of tests/test_assembly.py.
"""

import numpy as np
import pandas as pd
import pytest

from gearlib.core.io import table_sha256, write_parquet
from gearlib.data.assembly import build_dataset
from gearlib.ml import detection
from gearlib.publish.card import write_card
from test_assembly import _write_runs, grid_runs
from test_runs import _run, config  # noqa: F401 (config: a fixture)


def _benchmark_of(features_path, folder):
    """Detection tables of a made-up benchmark of ``features_path``, through gearlib.ml.detection's
    own metrics and POD fit: fm4 of dte alarms on 1 healthy window in 20 and on every 0.5 mm one."""
    depths = np.repeat([0.0, 0.5], 20)
    alarm = np.r_[np.arange(20) == 0, np.ones(20, bool)]
    detections = pd.DataFrame({
        "variant": "realistic", "folds": "group_by_run", "features": "standard",
        "detector": "fm4", "family": "threshold", "channel_set": "dte", "baseline": "global",
        "protocol": "healthy_only", "noise_level": "SNR 30 dB", "crack_depth_mm": depths, "fold": np.arange(40) % 2,
        "score": alarm + np.linspace(0, 0.1, 40), "alarm_fa_0.01": alarm, "alarm_fa_0.05": alarm})
    provenance = {"dataset_sha256": table_sha256(features_path)}
    metrics = write_parquet(detection.detection_metrics(detections, [0.01, 0.05]),
                            folder / "detection_metrics.parquet", provenance)
    pods = write_parquet(detection.pod_table(detections, [0.01, 0.05]), folder / "pod.parquet", provenance)
    return metrics, pods


def _build(tmp_path, config, runs):
    """The tables, a benchmark of them and the card: every file of the published dataset."""
    tables = build_dataset(*_write_runs(tmp_path, config, runs), tmp_path / "dataset", config)
    metrics, pods = _benchmark_of(tables["features"], tmp_path)
    return write_card(tmp_path / "dataset", config, metrics, pods, config["benchmark"])


@pytest.fixture
def built(tmp_path, config):
    return _build(tmp_path, config, grid_runs(config)), config


def test_card_says_what_the_benchmark_found(built):
    paths, _ = built
    card = paths["card"].read_text()
    found = card[card.index("## What the benchmark found"):card.index("## Columns")]
    # the made-up benchmark: 1 false alarm in 20 healthy windows, every 0.5 mm window found
    assert "### Detection capability (target false-alarm rate 1%)" in found
    assert "| healthy_only | SNR 30 dB | fm4 | dte | global | 0.975 | 0.050 | 1.000 |" in found
    assert "≤ smallest tested depth (every crack found)" in found
    assert "benchmark:" in card.split("Configuration:")[1]  # the benchmark settings are recorded


def test_card_refuses_the_benchmark_of_other_tables(built, tmp_path):
    paths, config = built
    metrics, pods = _benchmark_of(paths["runs"], tmp_path)  # recorded sha256: not the features'
    with pytest.raises(ValueError, match="rerun the benchmark"):
        write_card(paths["card"].parent, config, metrics, pods, config["benchmark"])


def test_build_dataset_is_byte_deterministic(tmp_path, config):
    config["grid"] = {"crack_depth_mm": [0.0, 0.5], "input_torque_Nm": [40.0], "speed_rpm": [1000.0]}
    runs = [_run(0.0), _run(0.5)]
    digests = []
    for name in ("a", "b"):
        d = tmp_path / name
        d.mkdir()
        paths = _build(d, config, runs)
        digests.append({k: table_sha256(p) for k, p in paths.items()})
    assert digests[0] == digests[1]

