"""The benchmark: closed-form baselines, a label-shuffling control, determinism, saved models."""

import itertools
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearlib.ml import benchmark as ml
from gearlib.core.parameters import ParameterError
from gearlib.ml.protocols import outer_splits

FEATURES = ("kurtosis", "peak_factor", "rms", "fm4", "na4", "residual_variance")
POSITIVE = ("na4", "residual_variance")  # exp() of the synthetic value
CHANNELS = ("acc_y1", "acc_y2", "dte")
FS_HZ = 4000.0


def synthetic(depths=(0.0, 0.5, 1.1), torques=(20.0, 60.0), speeds=(1000.0, 1500.0), specimens=3,
              windows=3, snrs=(30.0, 10.0), effect=2.0, seed=0, raw=False):
    """A long features table (and raw windows) like data/dataset's, with a known structure.

    Each run gets a random offset per (channel, feature) of std 1 (its "fingerprint": specimen
    scatter), each window a jitter of std 0.2, and the first channel's features shift by
    ``effect * q``. Raw windows carry a mesh-order (36) sine modulated at order 1 with depth q.
    """
    rng = np.random.default_rng(seed)
    rows, wrows = [], []
    for q, T, n, r in itertools.product(depths, torques, speeds, range(specimens)):
        run = f"q{q}-T{T}-n{n}-r{r}"
        fingerprint = rng.normal(0.0, 1.0, (len(CHANNELS), len(FEATURES)))
        shift = effect * q * (np.arange(len(CHANNELS)) == 0)[:, None]
        for w in range(windows):
            jitter = rng.normal(0.0, 0.2, (len(CHANNELS), len(FEATURES)))
            for snr in snrs:
                noise = rng.normal(0.0, 10 ** (-snr / 20), jitter.shape)
                values = fingerprint + jitter + noise + shift
                for c, ch in enumerate(CHANNELS):
                    keys = dict(run_id=run, window_id=w, variant="realistic", crack_depth_mm=q, input_torque_Nm=T,
                                speed_rpm=n, specimen=r, snr_db=snr, channel=ch, label=int(q > 0))
                    feats = {f: (np.exp(v) if f in POSITIVE else v) for f, v in zip(FEATURES, values[c])}
                    rows.append({**keys, **feats})
                    if raw:
                        t = np.arange(int(round(FS_HZ * 60.0 / n))) / FS_HZ
                        f_s = n / 60.0
                        x = np.sin(2 * np.pi * 36 * f_s * t) * (1 + 0.3 * q * np.cos(2 * np.pi * f_s * t))
                        x = x + rng.normal(0.0, 10 ** (-snr / 20), t.size)
                        wrows.append({**keys, "fs_hz": FS_HZ, "samples": x.astype(np.float32)})
    return pd.DataFrame(rows), (pd.DataFrame(wrows) if raw else None)


def config(experiments, **kw):
    base = {"seed": 0, "outer_folds": 3, "inner_folds": 2, "spectrum_orders": 40,
            "grids": {"classification": {"linear": {"model__C": [0.1, 10.0]},
                                         "random_forest": {"model__n_estimators": [10]},
                                         "spectrum_linear": {"pca__n_components": [3, 6]}},
                      "regression": {"linear": {"model__alpha": [0.1, 10.0]},
                                     "random_forest": {"model__n_estimators": [10]},
                                     "spectrum_linear": {"pca__n_components": [3, 6]}}},
            "experiments": experiments}
    return ml.BenchmarkConfig.from_dict({**base, **kw})


@pytest.fixture(scope="module")
def tables():
    long, windows = synthetic(raw=True)
    return long, windows, ml.wide_table(long, FEATURES)


def test_wide_table_layout(tables):
    long, _, wide = tables
    n_windows = long.groupby(["snr_db", "run_id", "window_id"]).ngroups
    assert wide.X.shape == (n_windows, len(CHANNELS) * len(FEATURES))
    assert list(wide.X.columns[:2]) == ["acc_y1__kurtosis", "acc_y1__peak_factor"]
    assert wide.channels == CHANNELS
    # Values land in the right cell.
    row = wide.meta.iloc[5]
    src = long[(long.run_id == row.run_id) & (long.window_id == row.window_id) & (long.snr_db == row.snr_db)
               & (long.channel == "dte")]
    assert wide.X.loc[5, "dte__fm4"] == src["fm4"].item()
    meta, X = wide.block(10.0, "acc_y2")
    assert list(X.columns) == [f"acc_y2__{f}" for f in FEATURES] and (meta["snr_db"] == 10.0).all()
    with pytest.raises(ParameterError, match="lacks a channel"):
        ml.wide_table(long.drop(index=3), FEATURES)
    one_run = long["run_id"] == long["run_id"].iloc[0]
    with pytest.raises(ParameterError, match="lacks a channel"):  # a whole channel of one run missing
        ml.wide_table(long[~(one_run & (long["channel"] == "dte"))], FEATURES)
    with pytest.raises(ParameterError, match="channel set"):
        wide.block(10.0, "acc_y9")


def test_order_spectrum_reads_a_known_line():
    """A sine of amplitude 0.7 at shaft order 36 over two whole revolutions reads 0.7 at order 36."""
    n_rpm, fs = 1200.0, 8000.0
    t = np.arange(int(2 * fs * 60 / n_rpm)) / fs
    x = 0.7 * np.sin(2 * np.pi * 36 * n_rpm / 60 * t) + 0.2 * np.cos(2 * np.pi * 5 * n_rpm / 60 * t)
    spec = ml.order_spectrum(x, fs, n_rpm, 40)
    assert spec[35] == pytest.approx(np.log10(0.7), abs=1e-9)
    assert spec[4] == pytest.approx(np.log10(0.2), abs=1e-9)
    others = np.delete(spec, [4, 35])
    assert np.all(others < np.log10(0.7) - 9)  # floor, not leakage: whole revolutions
    with pytest.raises(ParameterError):
        ml.order_spectrum(x, fs, n_rpm, 1000)


def _dummy_expected(meta, task, splits):
    """Closed-form dummy scores per fold: the training majority class / the training mean."""
    y = ml.task_target(meta, task)
    out = []
    for s in splits:
        if task == "regression":
            out.append(np.mean(np.abs(y[s.test] - y[s.train].mean())))
        else:
            classes, counts = np.unique(y[s.train], return_counts=True)
            out.append(np.mean(y[s.test] == classes[np.argmax(counts)]))
    return np.array(out)


@pytest.mark.parametrize("protocol", ["group_by_run", "leave_one_speed_out"])
def test_dummy_matches_closed_form(tables, protocol):
    _, _, wide = tables
    cfg = config([{"name": "d", "tasks": list(ml.TASKS), "models": ["dummy"], "protocols": [protocol]}])
    scores, confusion = ml.evaluate(cfg, wide)
    meta, _ = wide.block(30.0, "all")
    splits = outer_splits(meta, protocol, cfg.outer_folds, cfg.seed)
    for task in ml.TASKS:
        got = scores[scores.task == task].sort_values("fold")
        metric = "mae_mm" if task == "regression" else "accuracy"
        np.testing.assert_allclose(got[metric].to_numpy(), _dummy_expected(meta, task, splits), rtol=1e-12)
    # A constant prediction: balanced accuracy is 1 / number of classes seen in the test fold.
    det = scores[scores.task == "detection"]
    assert np.allclose(det["balanced_accuracy"], 0.5)
    # Confusion counts add up to the test size of each fold.
    per_fold = confusion.groupby(["task", "fold"])["count"].sum()
    sizes = scores[scores.task != "regression"].set_index(["task", "fold"])["n_test"]
    assert per_fold.sort_index().tolist() == sizes.sort_index().tolist()


def test_label_shuffling_control_scores_at_chance(tables):
    """Crack depths shuffled between runs: honest splits score chance, the leaky split does not.

    Each synthetic run has a strong fingerprint, so a model that sees windows of a test run in
    training (random_window) recognises the run and its (shuffled) label; group_by_run cannot.
    Mean over 4 shuffles of 36 runs: the balanced accuracy of a chance classifier then has a
    standard deviation of about 0.04, so 0.5 +- 0.15 is a wide margin, and the leaky protocol
    must clear 0.8.
    """
    long, _, _ = tables
    long = long[long.snr_db == 30.0]
    # 1-NN: the nearest window of a test window is a sibling from its run whenever one is in training.
    cfg = config([{"name": "c", "tasks": ["detection"], "models": ["linear", "knn"],
                   "protocols": ["group_by_run", "random_window"]}], outer_folds=4,
                 grids={"classification": {"knn": {"model__n_neighbors": [1]}}})
    honest, leaky = [], []
    for k in range(4):
        rng = np.random.default_rng(100 + k)
        runs = long["run_id"].unique()
        depth = long.groupby("run_id")["crack_depth_mm"].first()
        shuffled = dict(zip(runs, rng.permutation(depth.loc[runs].to_numpy())))
        wide = ml.wide_table(long.assign(crack_depth_mm=long["run_id"].map(shuffled)), FEATURES)
        scores = ml.evaluate(cfg, wide)[0]
        mean = scores.groupby(["protocol", "model"])["balanced_accuracy"].mean()
        honest.append(mean["group_by_run"].to_numpy())
        leaky.append(mean.loc[("random_window", "knn")])
    assert np.all(np.abs(np.mean(honest, axis=0) - 0.5) < 0.15)
    assert np.mean(leaky) > 0.8


def test_real_signal_is_learned(tables):
    """With the depth in the features, group_by_run scores far above the dummy (the control can fail)."""
    wide = ml.wide_table(synthetic(effect=6.0, snrs=(30.0,))[0], FEATURES)
    cfg = config([{"name": "s", "tasks": ["detection", "regression"],
                   "models": ["dummy", "linear", "random_forest"], "protocols": ["group_by_run"]}])
    mean = ml.evaluate(cfg, wide)[0].groupby(["task", "model"])[["balanced_accuracy", "mae_mm"]].mean()
    # Chance is 0.5; the shift of 3 run-to-run standard deviations makes both models clear 0.8.
    assert mean.loc[("detection", "linear"), "balanced_accuracy"] > 0.8
    assert mean.loc[("detection", "random_forest"), "balanced_accuracy"] > 0.8
    assert mean.loc[("regression", "linear"), "mae_mm"] < 0.5 * mean.loc[("regression", "dummy"), "mae_mm"]


def test_plan_noise_and_channels(tables):
    _, _, wide = tables
    cfg = config([
        {"name": "n", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run",
                                                                                  "train_clean_test_noisy"],
         "noise_levels": "all"},
        {"name": "c", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"],
         "channel_sets": ["each", "all"]},
    ])
    units = ml.plan(cfg, wide.levels(), wide.channels)
    keys = [(u.protocol, u.channel_set, u.train_snr_db, u.test_snr_db) for u in units]
    assert len(keys) == len(set(keys))  # group_by_run / all / clean is asked twice, runs once
    assert ("train_clean_test_noisy", "all", 30.0, (10.0, 30.0)) in keys
    assert ("group_by_run", "all", 10.0, (10.0,)) in keys
    assert {k[1] for k in keys} == {"all", *CHANNELS}
    scores = ml.evaluate(cfg, wide)[0]
    cross = scores[scores.protocol == "train_clean_test_noisy"]
    assert set(cross["train_snr_db"]) == {30.0} and set(cross["snr_db"]) == {10.0, 30.0}
    # Same folds, same clean training data: the clean test rows equal group_by_run's.
    same = scores[(scores.protocol == "group_by_run") & (scores.channel_set == "all") & (scores.snr_db == 30.0)]
    cols = ["fold", "balanced_accuracy", "f1_macro"]
    assert np.array_equal(cross[cross.snr_db == 30.0][cols].to_numpy(), same[cols].to_numpy())


def test_deterministic_whatever_n_jobs(tables):
    _, _, wide = tables
    grids = {kind: {"random_forest": {"model__n_estimators": [10], "model__min_samples_leaf": [1, 3]},
                    "hist_gb": {"model__max_iter": [10]}} for kind in ("classification", "regression")}
    cfg = config([{"name": "m", "tasks": ["severity", "regression"],
                   "models": ["random_forest", "hist_gb"], "protocols": ["group_by_run"]}], grids=grids)
    a, ca = ml.evaluate(cfg, wide, n_jobs=1)
    b, cb = ml.evaluate(cfg, wide, n_jobs=2)
    pd.testing.assert_frame_equal(a.drop(columns=list(ml.TIME_COLUMNS)), b.drop(columns=list(ml.TIME_COLUMNS)))
    pd.testing.assert_frame_equal(ca, cb)


def test_bad_config():
    with pytest.raises(ParameterError, match="models"):
        config([{"name": "x", "tasks": ["detection"], "models": ["deep_magic"], "protocols": ["group_by_run"]}])
    with pytest.raises(ParameterError, match="noise_levels"):
        config([{"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"],
                 "noise_levels": "some"}])
    with pytest.raises(ParameterError, match="unknown keys"):
        ml.BenchmarkConfig.from_dict({"folds": 3})
    with pytest.raises(ParameterError, match="unknown parameters"):
        config([{"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"]}],
               grids={"classification": {"linear": {"model__Cee": [1.0]}}})
    with pytest.raises(ParameterError, match="lacks keys"):
        ml.BenchmarkConfig.from_dict({"experiments": [{"name": "x", "tasks": ["detection"]}]})
    with pytest.raises(ParameterError, match="at least one"):
        ml.BenchmarkConfig.from_dict({})


def test_default_config_is_valid():
    from gearlib.core.parameters import load_config

    cfg = ml.BenchmarkConfig.from_dict(load_config()["benchmark"])
    protocols = {p for e in cfg.experiments for p in e.protocols}
    # leave_one_specimen_out runs in the detection benchmark (its outer folds)
    assert protocols | set(cfg.detection["folds"]) == set(ml.PROTOCOLS)
    # the lean default leaves hist_gb to the full benchmark, which runs every model
    full = ml.BenchmarkConfig.from_dict(load_config(Path(__file__).parents[1] / "config" / "benchmark-full.yaml")["benchmark"])
    assert {m for e in full.experiments for m in e.models} == set(ml.MODELS)
    assert {m for e in cfg.experiments for m in e.models} == set(ml.MODELS) - {"hist_gb"}


def test_saved_model_roundtrip_and_refusal(tables, tmp_path):
    _, _, wide = tables
    meta, X = wide.block(30.0, "all")
    y = ml.task_target(meta, "detection")
    model = ml.build_model("linear", "detection", 0).fit(X.to_numpy(), y)
    path = ml.save_model(model, tmp_path / "m.skops", {"feature_names": list(X.columns), "dataset_sha256": "ab"})
    loaded, info = ml.load_model(path)
    assert np.array_equal(loaded.predict(X.to_numpy()), model.predict(X.to_numpy()))
    assert info["feature_names"] == list(X.columns) and info["format"] == "skops.io"

    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import FunctionTransformer

    # A function from outside scikit-learn/numpy (here this test module's) is refused.
    evil = make_pipeline(FunctionTransformer(_not_trusted), model).fit(X.to_numpy(), y)
    ml.save_model(evil, tmp_path / "e.skops", {})
    with pytest.raises(ParameterError, match="outside scikit-learn"):
        ml.load_model(tmp_path / "e.skops")


def _not_trusted(x):
    return x


def test_write_benchmark_end_to_end(tmp_path):
    """Two variants: ``a`` without baselines, ``b`` with a baseline-relative column (na4_star, here
    the synthetic fm4's change, an indicator like any other); classifiers on ``b`` only."""
    one, windows = synthetic(specimens=2, raw=True)
    long = pd.concat([one.assign(variant="a"), one.assign(variant="b", na4_star=one["fm4"])], ignore_index=True)
    windows = pd.concat([windows.assign(variant=v) for v in ("a", "b")], ignore_index=True)
    features_path, windows_path = tmp_path / "features.parquet", tmp_path / "windows.parquet"
    long.to_parquet(features_path)
    windows.to_parquet(windows_path)
    section = yaml.safe_load(yaml.safe_dump({
        "seed": 0, "outer_folds": 3, "inner_folds": 2, "spectrum_orders": 40,
        "grids": {"classification": {"spectrum_linear": {"pca__n_components": [4]}},
                  "regression": {"spectrum_linear": {"pca__n_components": [4]}}},
        "experiments": [{"name": "m", "tasks": ["detection", "severity", "regression"],
                         "models": ["dummy", "linear", "spectrum_linear"],
                         "protocols": ["group_by_run", "random_window", "leave_one_load_out"]},
                        {"name": "n", "tasks": ["detection"], "models": ["linear"],
                         "protocols": ["train_clean_test_noisy"], "noise_levels": "all"},
                        {"name": "c", "tasks": ["detection"], "models": ["linear"],
                         "protocols": ["group_by_run"], "channel_sets": ["each"]}],
        "save_models": {"tasks": ["severity"], "models": ["linear", "spectrum_linear"]},
        "detection": {"indicators": ["fm4", "kurtosis"], "one_class": ["mahalanobis"],
                      "supervised": ["linear", "spectrum_linear"],
                      "reference": ["fm4", "acc_y1"], "baseline_indicators": ["na4_star"],
                      "folds": ["group_by_run", "leave_one_specimen_out"]},
        "classifier_variant": "b",
    }))
    out = tmp_path / "benchmark"
    paths = ml.write_benchmark(features_path, out, section, windows_path=windows_path, feature_names=FEATURES)
    scores = pd.read_parquet(paths["scores"])
    assert set(scores["variant"]) == {"b"}
    expected = {"task", "model", "protocol", "fold", "snr_db", "channel_set", "accuracy", "balanced_accuracy",
                "f1_macro", "mae_mm", "r2", "fit_time_s", "predict_time_s"}
    assert expected <= set(scores.columns)
    cls = scores[scores.task != "regression"]
    assert cls[["accuracy", "balanced_accuracy", "f1_macro"]].notna().all().all()
    assert scores.loc[scores.task == "regression", ["mae_mm", "r2"]].notna().all().all()
    # The order spectrum carries the depth (sidebands at orders 35 and 37): far above the dummy.
    main = scores[(scores.protocol == "group_by_run") & (scores.channel_set == "all") & (scores.task == "detection")]
    bacc = main.groupby("model")["balanced_accuracy"].mean()
    assert bacc["spectrum_linear"] > 0.9 and bacc["dummy"] == 0.5
    summary = pd.read_parquet(paths["summary"])
    assert (summary["n_folds"] > 0).all()
    text = paths["summary_md"].read_text()
    assert "Hardest protocol" in text and "random window split leaks" in text
    # the summary leads with the detection capability; the fault is in acc_y1 (test_ml.synthetic)
    assert text.index("## Detection capability") < text.index("## Classifiers")
    assert "### Reference: fm4 of acc_y1" in text
    det = pd.read_parquet(paths["detection_metrics"])
    # every variant, both folds; the baseline-relative set only where the variant has its columns
    assert set(det.groupby(["variant", "folds", "features"]).groups) == {
        ("a", "group_by_run", "standard"), ("a", "leave_one_specimen_out", "standard"),
        ("b", "group_by_run", "standard"), ("b", "leave_one_specimen_out", "standard"),
        ("b", "group_by_run", "specimen_baseline"), ("b", "leave_one_specimen_out", "specimen_baseline")}
    assert set(det.loc[det.features == "specimen_baseline", "detector"]) >= {"na4_star", "mahalanobis", "linear"}
    # identical tables in both variants: identical detection figures (nothing leaks between them)
    key = ["folds", "features", "detector", "channel_set", "baseline", "snr_db", "fa_target"]
    both = det[det.features == "standard"].pivot_table(index=key, columns="variant", values="balanced_accuracy")
    np.testing.assert_array_equal(both["a"], both["b"])
    assert text.index("### a90 per variant") < text.index("What the variants do to detection") \
        < text.index("### Variant `a`") < text.index("### Variant `b`")
    assert "- `specimen_baseline` features: 30 dB — (no such features) → " in text
    det = det[(det.variant == "a") & (det.folds == "group_by_run")]
    at = det[det.fa_target == 0.05]
    # closed form for the best single indicator (acc_y1, shift 2q, run scatter 1): about 0.71
    assert at["balanced_accuracy"].max() > 0.6
    thresholds = at[at.family == "threshold"].sort_values("balanced_accuracy")
    assert thresholds.iloc[-1]["channel_set"] == "acc_y1"
    # the raw windows' sidebands carry the depth: the spectrum detector at every noise level
    spectrum = at[at.family == "spectrum_linear"]
    assert len(spectrum) == 2 and spectrum["roc_auc"].min() > 0.9
    assert scores.loc[scores.task == "detection", "roc_auc"].notna().all()
    info = json.loads((out / "models" / "severity__spectrum_linear.json").read_text())
    assert info["dataset_sha256"] == ml.sha256(features_path)
    assert info["feature_names"][0] == "acc_y1__order_1"
    model, _ = ml.load_model(out / "models" / "severity__linear.skops")
    assert list(model.classes_) == [0, 500, 1100]


def test_training_baseline_rescales_na4_with_training_healthy_variance(tables):
    """NA4 re-normalised by the mean residual variance of healthy *training* rows per condition."""
    from gearlib.signals.condition_indicators import rescale_to_baseline

    long, _, _ = tables
    wide = ml.wide_table(long, FEATURES, with_conditions=True)
    meta, X = wide.block(30.0, "all")
    assert list(X.columns[-2:]) == list(ml.CONDITION_COLUMNS)
    y = ml.task_target(meta, "severity")
    train = (meta["speed_rpm"] == 1000.0).to_numpy()  # 1500 rpm plays the held-out speed
    step = ml.TrainingBaseline(tuple(X.columns)).fit(X[train].to_numpy(), y[train])
    out = step.transform(X.to_numpy())
    assert out.shape == (len(X), X.shape[1] - 2)
    healthy_train = long[(long.snr_db == 30.0) & (long.speed_rpm == 1000.0) & (long.crack_depth_mm == 0.0)]
    for i in (0, 7, len(X) - 1):
        row = meta.iloc[i]
        if row.speed_rpm == 1000.0:
            ref = healthy_train[(healthy_train.input_torque_Nm == row.input_torque_Nm)]
        else:  # unseen condition: every healthy training row of the channel
            ref = healthy_train
        for ch in CHANNELS:
            v = ref.loc[ref.channel == ch, "residual_variance"].mean()
            expected = rescale_to_baseline(X.loc[i, f"{ch}__na4"], X.loc[i, f"{ch}__residual_variance"], v)
            assert out[i, list(X.columns).index(f"{ch}__na4")] == pytest.approx(expected, rel=1e-12)
    untouched = [k for k, c in enumerate(X.columns[:-2]) if not c.endswith("__na4")]
    np.testing.assert_array_equal(out[:, untouched], X.to_numpy()[:, untouched])
    with pytest.raises(ParameterError, match="no healthy"):
        ml.TrainingBaseline(tuple(X.columns)).fit(X.to_numpy()[y > 0], y[y > 0])


def test_model_with_baseline_step_saves_and_loads(tables, tmp_path):
    long, _, _ = tables
    meta, X = ml.wide_table(long, FEATURES, with_conditions=True).block(10.0, "acc_y1")
    y = ml.task_target(meta, "regression")
    model = ml.build_model("random_forest", "regression", 0, X.columns).fit(X.to_numpy(), y)
    assert list(model.named_steps) == ["baseline", "model"]
    loaded, _ = ml.load_model(ml.save_model(model, tmp_path / "r.skops", {}))
    np.testing.assert_array_equal(loaded.predict(X.to_numpy()), model.predict(X.to_numpy()))


def test_hardest_protocol_ranking():
    """Lowest balanced accuracy / highest MAE first; the dummy and noisy transfer rows ignored."""
    rows = []
    for task, metric, values in (("detection", "balanced_accuracy", {"group_by_run": [0.7, 0.9, 0.8],
                                                                     "leave_one_speed_out": [0.6, 0.95, 0.5]}),
                                 ("regression", "mae_mm", {"group_by_run": [0.2, 0.3, 0.25],
                                                           "leave_one_load_out": [0.1, 9.0, 0.22]})):
        for protocol, scores in values.items():
            for model, v in zip(["linear", "knn", "dummy"], scores):
                rows.append({"task": task, "model": model, "protocol": protocol, "channel_set": "all",
                             "train_snr_db": 30.0, "snr_db": 30.0, f"{metric}_mean": v})
    hard = ml.hardest_protocols(pd.DataFrame(rows))
    det = hard[hard.task == "detection"]
    assert det["protocol"].tolist() == ["leave_one_speed_out", "group_by_run"]
    assert det["median_over_models"].tolist() == pytest.approx([0.775, 0.8])
    reg = hard[hard.task == "regression"]
    assert reg["protocol"].tolist() == ["leave_one_load_out", "group_by_run"]
    assert (hard["n_models"] == 2).all()


def test_spectrum_model_needs_windows(tmp_path):
    long, _ = synthetic(specimens=2, snrs=(30.0,))
    long.to_parquet(tmp_path / "f.parquet")
    section = {"outer_folds": 3, "experiments": [{"name": "s", "tasks": ["detection"], "models": ["spectrum_linear"],
                                                  "protocols": ["group_by_run"]}],
               "detection": {"indicators": ["fm4"]}}
    with pytest.raises(ParameterError, match="windows"):
        ml.write_benchmark(tmp_path / "f.parquet", tmp_path / "out", section, feature_names=FEATURES)
    assert not (tmp_path / "out").exists()


