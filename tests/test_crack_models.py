"""Tests of gearlib.ml.crack_models: the same gears under several crack models, and the band of a90."""

import numpy as np
import pandas as pd
import pytest

from gearlib.core.parameters import ParameterError, load_config
from gearlib.core.variants import variant_config
from gearlib.ml import detection
from gearlib.ml.crack_models import (crack_model_band, crack_model_markdown, crack_model_transfer,
                                     cross_model_detections, transfer_pairs, variant_crack_models)

DEPTHS = np.repeat([0.0, 0.3, 0.5, 0.7, 1.1], 80)
MODELS = {"a": "pem", "b": "fem_mu0", "c": "fem_stuck"}


def _dataset_config():
    """As the workflow records it: each variant's sections where they differ from the configuration."""
    config = load_config()
    sections = {}
    for name in ("idealised", "idealised_fem_mu0", "idealised_fem_stuck", "realistic"):
        merged = variant_config(config, name)
        sections[name] = {k: v for k, v in merged.items() if k != "variant" and config.get(k) != v}
    return {**config, "variant_sections": sections}


def test_variants_differing_in_the_crack_model_only_form_one_family():
    models, families = variant_crack_models(_dataset_config())
    assert models == {"idealised": "pem", "idealised_fem_mu0": "fem_mu0", "idealised_fem_stuck": "fem_stuck",
                      "realistic": "pem"}
    assert families == {"idealised": "idealised", "idealised_fem_mu0": "idealised",
                        "idealised_fem_stuck": "idealised", "realistic": "realistic"}


def _tables(effects, seed=0):
    """One threshold detector per variant whose score rises with depth by ``effects[variant]`` per mm."""
    rng = np.random.default_rng(seed)
    parts = []
    for variant, effect in effects.items():
        score = DEPTHS * effect + rng.normal(0.0, 1.0, DEPTHS.size)
        part = pd.DataFrame({"run_id": [f"r{i // 5}" for i in range(DEPTHS.size)], "window_id": 0,
                             "crack_depth_mm": DEPTHS, "fold": np.arange(DEPTHS.size) % 3, "score": score,
                             "detector": "fm4", "family": "threshold", "channel_set": "dte", "baseline": "global",
                             "protocol": "healthy_only", "noise_level": "SNR 40 dB", "variant": variant,
                             "folds": "leave_one_specimen_out", "features": "standard"})
        part[detection.alarm_column(0.01)] = score > np.quantile(score[DEPTHS == 0], 0.99)
        parts.append(part)
    detections = pd.concat(parts, ignore_index=True)
    return detection.detection_metrics(detections, (0.01,)), detection.pod_table(detections, (0.01,))


def test_the_band_spans_the_models_and_a_verdict_of_one_model_shows_as_such():
    metrics, pods = _tables({"a": 12.0, "b": 6.0, "c": 2.0})
    band = crack_model_band(metrics, pods, 0.01, ("fm4", "dte"), MODELS, {v: "a" for v in MODELS}, 0.3)
    ref = band[band["choice"] == "reference"].set_index("crack_model")
    a90 = ref["a90_upper_mm"]
    # a stronger signature is found shallower; the band is their range
    assert a90["pem"] < a90["fem_mu0"] < a90["fem_stuck"]
    assert (ref["band_low_mm"] == a90.min()).all() and (ref["band_high_mm"] == a90.max()).all()
    reaching = {m for m in MODELS.values() if a90[m] <= 0.5}
    assert set(filter(None, ref["models_reaching"].iloc[0].split(", "))) == reaching
    assert reaching and reaching != set(MODELS.values())  # the case the section exists for
    text = crack_model_markdown(band, 0.01, ("fm4", "dte"))
    assert "## The crack model (target false-alarm rate 1%)" in text
    assert "| a | standard | SNR 40 dB | reference |" in text and f"only {', '.join(sorted(reaching))} |" in text


def test_no_band_without_two_crack_models_in_a_family():
    metrics, pods = _tables({"a": 12.0, "b": 6.0})
    band = crack_model_band(metrics, pods, 0.01, ("fm4", "dte"), {"a": "pem", "b": "pem"}, {"a": "a", "b": "a"}, 0.3)
    assert band.empty and crack_model_markdown(band, 0.01, ("fm4", "dte")) == ""
    # two families of one model each: no band either
    band = crack_model_band(metrics, pods, 0.01, ("fm4", "dte"), {"a": "pem", "b": "fem_mu0"}, {"a": "a", "b": "b"},
                            0.3)
    assert band.empty


def _transfer_tables(signatures):
    """Per variant a synthetic feature table whose crack shifts the features of channel
    ``signatures[variant]`` (the crack model's signature); healthy windows the same in every variant."""
    from gearlib.ml import inputs
    from test_inputs import FEATURES, synthetic

    out = {}
    for variant, (channel, effect) in signatures.items():
        long, _ = synthetic(depths=(0.0, 0.5, 1.1), snrs=(30.0,), effect=effect, effect_channel=channel,
                            variant=variant)
        out[variant] = {"features": inputs.wide_table(long, FEATURES, with_conditions=True), "spectra": None}
    return out


def test_a_detector_trained_under_one_crack_model_is_tested_on_the_others_runs():
    from test_config import bench_config, detection_config
    from gearlib.ml.protocols import outer_splits

    cfg = detection_config(one_class=[], indicators=["fm4"], folds=["leave_one_specimen_out"], baselines=["global"])
    bench = bench_config()
    # a: the crack raises acc_y1's features; b: the same signature, weaker; c: lowers them
    tables = _transfer_tables({"a": (0, 4.0), "b": (0, 2.0), "c": (0, -4.0)})
    cross = cross_model_detections(cfg, bench, tables, [("a", "a"), ("a", "b"), ("a", "c")])
    sup = cross[cross["family"] == "linear"]
    # trained and tested on one variant: exactly that variant's own evaluation
    meta, X = tables["a"]["features"].block("SNR 30 dB", "all")
    splits = outer_splits(meta, "leave_one_specimen_out", bench.outer_folds, bench.seed)
    job = [j for j in detection.jobs(cfg, ["SNR 30 dB"], tables["a"]["features"].channels, variant="a")
           if j.family == "linear"][0]
    own = detection.run_job(job, cfg, bench, meta, X, splits, bench.seed)
    diag = sup[sup["trained_on"] == "a"][sup["variant"] == "a"].drop(columns="trained_on").reset_index(drop=True)
    pd.testing.assert_frame_equal(diag, own, check_like=True)
    alarm = detection.alarm_column(0.01)
    by = {v: g.reset_index(drop=True) for v, g in sup.groupby("variant")}
    healthy = by["a"]["crack_depth_mm"].to_numpy() == 0
    # the healthy test windows are the same in every variant, and so are the fit and its thresholds
    for v in ("b", "c"):
        assert (by[v][alarm][healthy] == by["a"][alarm][healthy]).all()
        assert (by[v]["crack_depth_mm"] == by["a"]["crack_depth_mm"]).all()
    rate = {v: by[v][alarm][~healthy].mean() for v in by}
    # the signature it learned carries over to b (weaker, found less often), not to c's opposite one
    assert rate["a"] > 0.5 and rate["a"] > rate["b"] > 0.1 and rate["c"] < 0.01
    own = own.assign(variant="a")
    alphas = cfg.false_alarm_rates
    transfer = crack_model_transfer(cross[cross["variant"] != "a"], detection.detection_metrics(own, alphas),
                                    detection.pod_table(own, alphas, cfg.pod_link, cfg.pod_scale), cfg,
                                    {"a": "pem", "b": "fem_mu0", "c": "fem_stuck"}, {"a": "a", "b": "a", "c": "a"},
                                    0.5)
    at = transfer[np.isclose(transfer["fa_target"], 0.01)].set_index("test_crack_model")
    assert set(at["train_crack_model"]) == {"pem"} and set(at.index) == {"pem", "fem_mu0", "fem_stuck"}
    assert at.loc["pem", "detection_rate"] == pytest.approx(rate["a"])
    assert at.loc["fem_stuck", "a90_upper_mm"] == np.inf and at.loc["pem", "a90_upper_mm"] <= 1.1
    text = crack_model_markdown(pd.DataFrame({"folds": ["leave_one_specimen_out"], "crack_model": ["pem"],
                                              "family": ["a"], "features": ["standard"], "noise_level": ["SNR 30 dB"],
                                              "choice": ["best"], "a90": ["0.5"], "models_reaching": ["pem"]}),
                                0.01, ("fm4", "dte"), transfer=transfer)
    assert "Trained under one crack model, tested under another" in text
    assert "| a | standard | SNR 30 dB | linear | pem |" in text


def test_transfer_pairs_and_misaligned_tables():
    from test_config import bench_config, detection_config

    models = {"i": "pem", "i_mu0": "fem_mu0", "r": "pem", "r_mu0": "fem_mu0", "r_again": "pem"}
    families = {"i": "i", "i_mu0": "i", "r": "r", "r_mu0": "r", "r_again": "r"}
    assert transfer_pairs(models, families) == [("i", "i_mu0"), ("i_mu0", "i"), ("r", "r_mu0"), ("r_mu0", "r"),
                                                ("r_mu0", "r_again"), ("r_again", "r_mu0")]
    tables = _transfer_tables({"a": (0, 4.0)})
    from gearlib.ml import inputs
    from test_inputs import FEATURES, synthetic
    long, _ = synthetic(depths=(0.0, 1.1), snrs=(30.0,), variant="short")
    tables["short"] = {"features": inputs.wide_table(long, FEATURES, with_conditions=True)}
    cfg = detection_config(one_class=[], indicators=["fm4"], folds=["leave_one_specimen_out"], baselines=["global"])
    with pytest.raises(ParameterError, match="a -> short: the two variants' tables do not hold the same windows"):
        cross_model_detections(cfg, bench_config(), tables, [("a", "short")])
