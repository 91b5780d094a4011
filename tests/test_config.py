"""The benchmark's settings: the benchmark and detection sections refuse what they cannot run."""

import importlib.util
from pathlib import Path

import pytest

from gearlib.core.parameters import ParameterError
from gearlib.ml import models
from gearlib.ml.config import BenchmarkConfig, DetectionConfig
from gearlib.ml.protocols import PROTOCOLS
from test_inputs import FEATURES


def config(experiments, **kw):
    base = {"seed": 0, "outer_folds": 3, "inner_folds": 2, "spectrum_orders": 40,
            "grids": {"classification": {"linear": {"model__C": [0.1, 10.0]},
                                         "random_forest": {"model__n_estimators": [10]},
                                         "spectrum_linear": {"pca__n_components": [3, 6]}},
                      "regression": {"linear": {"model__alpha": [0.1, 10.0]},
                                     "random_forest": {"model__n_estimators": [10]},
                                     "spectrum_linear": {"pca__n_components": [3, 6]}}},
            "experiments": experiments}
    return BenchmarkConfig.from_dict({**base, **kw})


def test_bad_config():
    with pytest.raises(ParameterError, match="models"):
        config([{"name": "x", "tasks": ["detection"], "models": ["deep_magic"], "protocols": ["group_by_run"]}])
    with pytest.raises(ParameterError, match="noise_levels"):
        config([{"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"],
                 "noise_levels": "some"}])
    with pytest.raises(ParameterError, match="unknown keys"):
        BenchmarkConfig.from_dict({"folds": 3})
    with pytest.raises(ParameterError, match="unknown parameters"):
        config([{"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"]}],
               grids={"classification": {"linear": {"model__Cee": [1.0]}}})
    with pytest.raises(ParameterError, match="lacks keys"):
        BenchmarkConfig.from_dict({"experiments": [{"name": "x", "tasks": ["detection"]}]})
    with pytest.raises(ParameterError, match="at least one"):
        BenchmarkConfig.from_dict({})


def test_default_config_is_valid():
    from gearlib.core.parameters import load_config

    cfg = BenchmarkConfig.from_dict(load_config()["benchmark"])
    protocols = {p for e in cfg.experiments for p in e.protocols}
    # leave_one_specimen_out runs in the detection benchmark (its outer folds)
    assert protocols | set(cfg.detection["folds"]) == set(PROTOCOLS)
    # the lean default leaves hist_gb to the full benchmark, which runs every model
    full = BenchmarkConfig.from_dict(load_config(Path(__file__).parents[1] / "config" / "benchmark-full.yaml")["benchmark"])
    assert {m for e in full.experiments for m in e.models} == set(models.MODELS)
    assert {m for e in cfg.experiments for m in e.models} == set(models.MODELS) - {"hist_gb"}


def detection_config(**kw):
    base = {"indicators": ["fm4", "kurtosis", "na4"], "one_class": ["mahalanobis", "one_class_svm"],
            "supervised": ["linear"], "baselines": ["global", "condition"], "reference": ["fm4", "dte"],
            "folds": ["group_by_run"], "feature_sets": ["standard"]}
    return DetectionConfig.from_dict({**base, **kw}, FEATURES)


def bench_config():
    return BenchmarkConfig.from_dict({"seed": 0, "outer_folds": 3, "inner_folds": 2, "experiments": [
        {"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"]}]})


def test_bad_detection_config_names_the_key():
    with pytest.raises(ParameterError, match="indicators"):
        DetectionConfig.from_dict({"indicators": ["fm5"]}, FEATURES)
    with pytest.raises(ParameterError, match="false_alarm_rates"):
        DetectionConfig.from_dict({"indicators": ["fm4"], "false_alarm_rates": [0.0]}, FEATURES)
    with pytest.raises(ParameterError, match="unknown keys"):
        DetectionConfig.from_dict({"indicators": ["fm4"], "thresholds": 3}, FEATURES)


def test_minirocket_without_aeon_is_refused_before_any_work(monkeypatch):
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: None)
    with pytest.raises(ParameterError, match=r"minirocket, which needs aeon"):
        detection_config(supervised=["minirocket"])
