"""The fault-type benchmark (gearlib.ml.fault_types, gearlib.ml.fault_findings) and the crack benchmark of a
dataset with tooth faults: the latter is that of the same dataset without them, to the value."""

import functools
import json

import numpy as np
import pandas as pd
import pytest

from gearlib.core.io import read_units, write_parquet
from gearlib.core.parameters import ParameterError, load_config
from gearlib.ml import fault_findings, fault_types, inputs, persistence, stage
from gearlib.ml.config import TIME_COLUMNS, BenchmarkConfig, FaultConfig
from gearlib.ml.models import task_target
from gearlib.ml.protocols import outer_splits
from test_inputs import FEATURES, synthetic

# tip_chip: a strong signature on acc_y2 (3 per mm, against a run scatter of 1); spall: none at all;
# missing_tooth: one severity, strong on dte
FAULTS = {"tip_chip": ((0.6, 1.2), "mm", 1, 3.0), "spall": ((0.5, 1.0), "mm", None, 0.0),
          "missing_tooth": ((1.0,), "", 2, 3.0)}
DETECTION = {"indicators": ["fm4", "kurtosis"], "one_class": ["mahalanobis"], "supervised": ["linear"],
             "reference": ["fm4", "acc_y1"], "folds": ["leave_one_specimen_out"], "feature_sets": ["standard"]}


def bench(**kw):
    return BenchmarkConfig.from_dict({"seed": 0, "outer_folds": 3, "inner_folds": 2, "experiments": [
        {"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"]}], **kw})


def fault_config(**kw):
    return FaultConfig.from_dict({"models": ["dummy", "linear", "random_forest"],
                                  "protocols": ["leave_one_specimen_out"], **kw}, DETECTION, FEATURES)


# ---- the crack benchmark is untouched by the tooth faults -----------------------------------------------

def _records(long):
    """A record-level table from the first two windows (as N = 1 and 4 revolutions averaged)."""
    records = long[long["window_id"] < 2].rename(columns={"window_id": "revolutions_averaged"})
    return records.assign(revolutions_averaged=records["revolutions_averaged"].map({0: 1, 1: 4}))


def _write(folder, long, windows):
    folder.mkdir()
    long.to_parquet(folder / "features.parquet")
    windows.to_parquet(folder / "windows.parquet")
    write_parquet(_records(long), folder / "records.parquet", {"config": {"gear_pair": {"teeth_pinion": 36}}})
    return folder


SECTION = {
    "seed": 0, "outer_folds": 3, "inner_folds": 2, "spectrum_orders": 40,
    "grids": {"classification": {"spectrum_linear": {"pca__n_components": [4]}},
              "regression": {"spectrum_linear": {"pca__n_components": [4]}}},
    "experiments": [{"name": "m", "tasks": ["detection", "severity", "regression"],
                     "models": ["dummy", "linear", "spectrum_linear"],
                     "protocols": ["group_by_run", "random_window", "leave_one_load_out"]},
                    {"name": "n", "tasks": ["severity"], "models": ["linear"], "protocols": ["train_clean_test_noisy"],
                     "noise_levels": "all"}],
    "save_models": {"tasks": ["detection", "severity"], "models": ["linear", "spectrum_linear"]},
    # folds by run: stratified by (fault, severity), where the tooth faults could move a fold
    "detection": {**DETECTION, "folds": ["group_by_run"]},
    "averaging": {"supervised": []},
    "faults": {"models": ["dummy", "linear"], "protocols": ["leave_one_specimen_out", "train_clean_test_noisy"],
               "detection": {"folds": ["leave_one_specimen_out"]}},
}
EXISTING = ("scores", "confusion", "summary", "detections", "detection_metrics", "pod", "pod_curves",
            "averaging_detections", "averaging_metrics", "averaging_pod", "averaging_a90", "crack_models",
            "crack_model_transfer")


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    """The benchmark of a dataset with tooth faults and of the same dataset without their rows."""
    root = tmp_path_factory.mktemp("faults")
    long, windows = synthetic(depths=(0.0, 0.5, 1.1), specimens=2, raw=True, faults=FAULTS)
    pitch, pitch_windows = (t["fault"].isin(["healthy", "pitch_crack"]) for t in (long, windows))
    folders = {"faults": _write(root / "faults", long, windows),
               "without": _write(root / "without", long[pitch], windows[pitch_windows])}
    return {name: stage.write_benchmark(f / "features.parquet", f / "out", SECTION, windows_path=f / "windows.parquet",
                                        feature_names=FEATURES, records_path=f / "records.parquet")
            for name, f in folders.items()}


def test_the_crack_benchmark_of_a_dataset_with_tooth_faults_is_that_of_the_dataset_without_them(datasets):
    faults, without = datasets["faults"], datasets["without"]
    times = [*TIME_COLUMNS, *(f"total_{c}" for c in TIME_COLUMNS)]
    for name in EXISTING:
        a, b = (pd.read_parquet(p[name]).drop(columns=times, errors="ignore") for p in (faults, without))
        pd.testing.assert_frame_equal(a, b, obj=name)
    # the tables were not empty (the comparison can fail)
    assert len(pd.read_parquet(without["detections"])) > 1000 and len(pd.read_parquet(without["averaging_pod"]))
    # summary.md: the same text up to the fault-type section, which only the dataset with faults has
    text, other = faults["summary_md"].read_text(), without["summary_md"].read_text()
    head, section = text.split("\n## Fault types\n")
    sha, other_sha = ([line for line in t.splitlines() if line.startswith("Dataset sha256")][0] for t in (text, other))
    assert head == other.replace(other_sha, sha) and "## Fault types" not in other
    assert "### Detection per fault type" in section and "### Fault-type classification" in section
    # the saved models: the same description (but the dataset's checksum) and the same predictions
    pitch = pd.read_parquet(without["detections"].parent.parent / "features.parquet")
    X = inputs.wide_table(pitch, FEATURES, with_conditions=True).block("SNR 30 dB", "all")[1].to_numpy(float)
    for model in ("detection__linear", "severity__linear"):
        (m_a, info_a), (m_b, info_b) = (persistence.load_model(p["models"] / f"{model}.skops")
                                        for p in (faults, without))
        assert {**info_a, "dataset_sha256": ""} == {**info_b, "dataset_sha256": ""}
        np.testing.assert_array_equal(m_a.predict(X), m_b.predict(X))


def test_a_table_made_before_the_tooth_faults_reads_as_its_pitch_crack_rows():
    """Without the fault columns the benchmark's inputs get them from the crack depth: the same wide
    table, row for row, as the same rows with their own fault columns."""
    long, windows = synthetic(specimens=2, raw=True, faults=FAULTS)
    pitch = inputs.pitch_crack_rows(long)
    assert set(pitch["fault"]) == {"healthy", "pitch_crack"} and len(pitch) < len(long)
    old = pitch.drop(columns=list(inputs.FAULT_COLUMNS))
    assert inputs.pitch_crack_rows(old) is old and inputs.other_faults(old) == []
    assert inputs.other_faults(long) == list(FAULTS)
    for a, b in ((inputs.wide_table(pitch, FEATURES), inputs.wide_table(old, FEATURES)),
                 (inputs.wide_table(inputs.spectrum_long_table(inputs.pitch_crack_rows(windows), 8),
                                    [f"order_{k}" for k in range(1, 9)]),
                  inputs.wide_table(inputs.spectrum_long_table(inputs.pitch_crack_rows(windows).drop(
                      columns=list(inputs.FAULT_COLUMNS)), 8), [f"order_{k}" for k in range(1, 9)]))):
        pd.testing.assert_frame_equal(a.meta, b.meta)
        pd.testing.assert_frame_equal(a.X, b.X)


def test_the_fault_tables_are_written_with_their_columns_empty_without_tooth_faults(datasets):
    for name, columns in fault_types.COLUMNS.items():
        with_faults, empty = (pd.read_parquet(datasets[d][name]) for d in ("faults", "without"))
        assert list(with_faults.columns) == columns and len(with_faults), name
        assert list(empty.columns) == columns and not len(empty), name
    # units in the metadata: the severity's are each row's severity_unit
    assert read_units(datasets["faults"]["fault_pod"])["a90"] == "{severity_unit}"
    assert read_units(datasets["faults"]["fault_severity"])["mae"] == "{severity_unit}"
    scores = pd.read_parquet(datasets["faults"]["fault_scores"])
    # trained clean, tested at every level; the classifier variant only
    assert set(scores.loc[scores["protocol"] == "train_clean_test_noisy", "noise_level"]) == {"SNR 30 dB", "SNR 10 dB"}
    assert set(scores["variant"]) == {"realistic"}


# ---- the fault-type classifier ---------------------------------------------------------------------------

def test_the_fault_type_classifier_finds_a_strong_signature_and_not_an_absent_one():
    """tip_chip shifts acc_y2 far beyond the windows' scatter: recall near 1. spall changes nothing: its
    windows and the healthy ones are drawn alike, so a classifier calls either spall at the same rate
    (by balanced weights, about half): its recall is chance, not more."""
    long, _ = synthetic(specimens=3, windows=4, snrs=(30.0,), fingerprint=0.05,
                        faults={"tip_chip": ((0.6, 1.2), "mm", 1, 3.0), "spall": ((0.5,), "mm", None, 0.0)})
    table = inputs.wide_table(long, FEATURES, with_conditions=True)
    out = fault_types.classify_fault_types(bench(), fault_config(models=["linear", "random_forest"]), table, "v")
    confusion = out["fault_confusion"]
    # every test window once: the counts of a true class are its windows
    windows = long[long["channel"] == "acc_y1"].groupby("fault").size()
    for model, g in confusion.groupby("model"):
        assert g.groupby("true_class")["count"].sum().to_dict() == windows.to_dict()
        counts = g.groupby(["true_class", "predicted_class"])["count"].sum().unstack(fill_value=0)
        rate = counts.div(counts.sum(axis=1), axis=0)
        assert rate.loc["tip_chip", "tip_chip"] > 0.95 and rate.loc["healthy", "tip_chip"] < 0.05, model
        spall, healthy_as_spall = rate.loc["spall", "spall"], rate.loc["healthy", "spall"]
        assert abs(spall - healthy_as_spall) < 0.25 and abs(spall - 0.5) < 0.25, model
    recall = out["fault_recall"].set_index(["model", "fault"])["recall"]
    assert recall["linear", "tip_chip"] > 0.95 and recall["linear", "spall"] < 0.75
    scores = out["fault_scores"]
    assert (scores["n_test"] > 0).all() and set(scores["protocol"]) == {"leave_one_specimen_out"}


def test_the_folds_keep_every_fault_apart_and_the_pitch_crack_folds_unchanged():
    long, _ = synthetic(specimens=2, snrs=(30.0,), faults=FAULTS)
    with_faults = inputs.wide_table(long, FEATURES).block("SNR 30 dB", "all")[0]
    for split in outer_splits(with_faults, "group_by_run", 3, 0):
        # stratified by (fault, severity): every fault's runs in every test fold
        assert set(with_faults.loc[split.test, "fault"]) == {"healthy", "pitch_crack", *FAULTS}
    pitch = long[long["fault"].isin(["healthy", "pitch_crack"])]
    for table in (pitch, pitch.drop(columns=["fault", "severity", "severity_unit"])):
        meta = inputs.wide_table(table, FEATURES).block("SNR 30 dB", "all")[0]
        by_depth = meta.drop(columns=["fault", "severity"])   # strata from the crack depth, as before the faults
        reference = [s.test.tolist() for s in outer_splits(by_depth, "group_by_run", 3, 0)]
        assert [s.test.tolist() for s in outer_splits(meta, "group_by_run", 3, 0)] == reference


def test_the_crack_depth_tasks_refuse_other_faults():
    meta = inputs.wide_table(synthetic(specimens=2, snrs=(30.0,), faults=FAULTS)[0], FEATURES).meta
    for task in ("severity", "regression"):
        with pytest.raises(ParameterError, match=r"pitch crack's depth; the rows hold faults \['missing_tooth', 'spall', "
                                                 r"'tip_chip'\]"):
            task_target(meta, task)
    with pytest.raises(ParameterError, match="one fault at a time"):
        task_target(meta, "fault_severity")
    assert set(task_target(meta, "fault_type")) == {0, 1, 2, 3, 5}   # FAULT_CLASSES indices
    assert task_target(meta, "detection").sum() == (meta["fault"] != "healthy").sum()


# ---- severity regression, detection and POD per fault type ---------------------------------------------

def test_the_severity_regression_learns_a_signature_and_not_its_absence():
    long, _ = synthetic(specimens=3, snrs=(30.0,), faults={"tip_chip": ((0.6, 1.2, 1.8), "mm", 1, 3.0),
                                                            "spall": ((0.5, 1.0, 1.5), "mm", None, 0.0),
                                                            "missing_tooth": ((1.0,), "", 2, 3.0)})
    table = inputs.wide_table(long, FEATURES, with_conditions=True)
    scores = fault_types.regress_severity(bench(), fault_config(models=["dummy", "linear"]), table, "v")
    # the faults of two severities or more, the pitch crack's too; in each one's unit
    assert list(pd.unique(scores["fault"])) == ["pitch_crack", "tip_chip", "spall"]
    assert set(scores["severity_unit"]) == {"mm"} and set(scores["protocol"]) == {"leave_one_specimen_out"}
    mae = scores.groupby(["fault", "model"])["mae"].mean()
    r2 = scores.groupby(["fault", "model"])["r2"].mean()
    # the signature against a run scatter of 1 in each of 18 columns, two specimens to learn from
    assert mae["tip_chip", "linear"] < 0.5 * mae["tip_chip", "dummy"] and r2["tip_chip", "linear"] > 0.5
    assert mae["spall", "linear"] > 0.9 * mae["spall", "dummy"] and r2["spall", "linear"] < 0.1
    table = fault_findings.severity_table(scores)
    assert list(table.columns) == ["fault", "unit", "protocol", "model", "MAE", "R²"]


@functools.cache
def small_fault_benchmark():
    """The detections and every table of the fault-type benchmark (:func:`gearlib.ml.fault_types.fault_benchmark`)
    of a small table of :data:`FAULTS`, 3 specimens, one noise level (shared with tests/test_benchmark_page.py)."""
    long, _ = synthetic(specimens=3, snrs=(30.0,), faults=FAULTS)
    table = inputs.wide_table(long, FEATURES, with_conditions=True)
    cfg = fault_config(models=["dummy", "linear"], protocols=["leave_one_specimen_out", "leave_one_load_out"])
    detections = fault_types.detect_faults(bench(), cfg, table, "v")
    return detections, fault_types.fault_benchmark(bench(), cfg, [detections], table, "v")


@pytest.fixture(scope="module")
def fault_detection():
    detections, tables = small_fault_benchmark()
    return (detections, tables["fault_detection_metrics"], tables["fault_detection_recall"], tables["fault_pod"])


def test_detection_per_fault_type_against_the_healthy_windows(fault_detection):
    detections, metrics, recall, pods = fault_detection
    at = metrics[metrics["fa_target"] == 0.01].set_index(["detector", "channel_set", "baseline", "fault"])
    # one set of healthy test windows: the same false-alarm rate for every fault of a detector
    assert at.groupby(["detector", "channel_set", "baseline"])["false_alarm_rate"].nunique().max() == 1
    assert (at["n_healthy_runs"] == 12).all() and (at.xs("tip_chip", level="fault")["n_faulty_runs"] == 24).all()
    # the strong signature, seen where it is; the absent one nowhere
    chip = at.loc[("fm4", "acc_y2", "global", "tip_chip")]
    # a shift of 1.8 and 3.6 run scatters against a threshold near the largest of 24 healthy windows (+2):
    # about 0.6 and 0.95 found
    assert chip["detection_rate"] > 0.65 and chip["above_chance"] and chip["roc_auc"] > 0.9
    spall = at.xs("spall", level="fault")
    assert not spall["above_chance"].any() and spall["roc_auc"].median() < 0.65
    # 12 healthy and 24 spall runs: the luck of the runs' scatter gives the best of 15 detectors a detection
    # rate of 0.39 at a false-alarm rate of 0.03, which counting windows as independent would call a detection
    luck = spall.loc[("fm4", "dte", "global")]
    assert luck["detection_rate"] > 0.3 and luck["false_alarm_rate"] < 0.05 and not luck["above_chance"]
    windows_low = fault_types.wilson_interval(luck["detection_rate"], luck["n_faulty_windows"])[0]
    assert windows_low > fault_types.wilson_interval(luck["false_alarm_rate"], luck["n_healthy_windows"])[1]
    assert at.loc[("fm4", "acc_y2", "global", "pitch_crack"), "detection_rate"] < 0.2   # the crack is on acc_y1
    # balanced accuracy from the two rates
    np.testing.assert_allclose(at["balanced_accuracy"], (1 - at["false_alarm_rate"] + at["detection_rate"]) / 2)
    # the rates of each severity, from the windows themselves
    key = ("fm4", "acc_y2", "global", "tip_chip")
    rows = detections[(detections["detector"] == "fm4") & (detections["channel_set"] == "acc_y2")
                      & (detections["baseline"] == "global") & (detections["fault"] == "tip_chip")]
    expected = rows.groupby("severity")["alarm_fa_0.01"].mean()
    got = recall[(recall["fa_target"] == 0.01) & (recall["detector"] == key[0]) & (recall["channel_set"] == key[1])
                 & (recall["baseline"] == key[2]) & (recall["fault"] == key[3])].set_index("severity")["recall"]
    pd.testing.assert_series_equal(got.sort_index(), expected, check_names=False)
    assert expected[1.2] > expected[0.6]


def test_wilson_interval_against_its_closed_forms():
    # no success in n: [0, z^2 / (n + z^2)]; the interval is symmetric about 1/2 for p = 1/2
    low, high = fault_types.wilson_interval([0.0, 0.5], [10, 40])
    z2 = fault_types.Z95 ** 2
    np.testing.assert_allclose([low[0], high[0]], [0.0, z2 / (10 + z2)], atol=1e-12)
    assert high[1] - 0.5 == pytest.approx(0.5 - low[1])
    # Wilson (1927): 8 of 10, 95 %: [0.490, 0.943]
    np.testing.assert_allclose(fault_types.wilson_interval(0.8, 10), (0.4902, 0.9433), atol=1e-4)


def test_pod_per_fault_type_in_its_unit_and_none_for_one_severity(fault_detection):
    detections, metrics, recall, pods = fault_detection
    assert set(pods["choice"]) == {"best", "reference"} and set(pods["fa_target"]) == {0.01, 0.05}
    missing = pods[pods["fault"] == "missing_tooth"]
    assert (missing["status"] == fault_types.ONE_SEVERITY).all() and missing["a90"].isna().all()
    assert set(missing["severity_unit"]) == {""}
    chip = pods[(pods["fault"] == "tip_chip") & (pods["choice"] == "best")]
    assert set(chip["severity_unit"]) == {"mm"} and not (chip["status"] == fault_types.ONE_SEVERITY).any()
    verdicts = fault_findings.detection_verdicts(metrics, pods, 0.01).set_index("fault")
    assert verdicts.loc["missing_tooth", "a90"] == "one severity: no POD fit"
    assert verdicts.loc["tip_chip", "above chance"] == "yes" and verdicts.loc["spall", "above chance"] == "no"
    fitted = chip[chip["status"] == "fitted"]
    for _, row in fitted.iterrows():   # a fitted a90 lies inside the tested severities, and reads in mm
        assert 0.6 <= row["a90"] <= 1.2 and fault_findings.pod_text(row).endswith(" mm")


# ---- the configuration -----------------------------------------------------------------------------------

@pytest.mark.parametrize(("section", "message"), [
    ({"models": ["spectrum_linear"]}, r"benchmark.faults.models: \['spectrum_linear'\] not in the allowed \('dummy', "
                                      r"'linear', 'knn', 'svm_rbf', 'random_forest', 'hist_gb'\)"),
    ({"protocols": []}, r"benchmark.faults.protocols: at least one is needed"),
    ({"severity_protocols": ["by_magic"]}, r"benchmark.faults.severity_protocols: \['by_magic'\] not in the allowed"),
    ({"detection": {"supervised": ["spectrum_linear"]}}, r"benchmark.faults.detection.supervised: \['spectrum_linear'\] "
                                                         r"need the order spectra or raw windows"),
    ({"detection": {"one_class": ["magic"]}}, r"benchmark.faults.detection \(laid over benchmark.detection\): "
                                              r"benchmark.detection.one_class: \['magic'\] not in the allowed"),
    ({"grids": {"classification": {"linear": {"model__Cee": [1.0]}}}},
     r"benchmark faults.grids.classification.linear: unknown parameters \['model__Cee'\]"),
    ({"detection_noise_levels": "loudest"}, r"benchmark.faults.detection_noise_levels must be 'clean' or 'all'"),
    ({"classes": ["tip_chip"]}, r"benchmark.faults: unknown keys \['classes'\]; allowed \['detection', "
                                r"'detection_noise_levels', 'grids', 'models', 'protocols', 'severity_protocols'\]"),
])
def test_a_bad_faults_section_is_refused_naming_the_key(section, message):
    with pytest.raises(ParameterError, match=message):
        FaultConfig.from_dict(section, DETECTION, FEATURES)


def test_the_default_faults_section_lays_its_detection_over_the_benchmarks(tmp_path):
    cfg = FaultConfig.from_dict(None, load_config()["benchmark"]["detection"], load_config()["benchmark"]["detection"]
                                ["indicators"])
    assert cfg.models == ("dummy", "linear", "random_forest") and cfg.detection.supervised == ("linear",)
    assert cfg.detection.one_class == ("mahalanobis",)
    assert cfg.detection.indicators == tuple(load_config()["benchmark"]["detection"]["indicators"])
    bad = tmp_path / "bad.yaml"
    bad.write_text("benchmark:\n  faults:\n    models: [deep_magic]\n")
    with pytest.raises(ParameterError, match=r"benchmark.faults.models\[0\]: 'deep_magic' is not one of"):
        load_config(bad)
    assert json.loads(json.dumps(load_config()["benchmark"]["faults"]))  # plain data, as the dataset card writes it
