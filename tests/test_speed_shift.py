"""The cross-speed protocol (gearlib.ml.speed_shift, gearlib.ml.speed_shift_findings): a shift built into a
synthetic table shows where it was put and nowhere else; the benchmark's other outputs ignore the profile rows."""

import numpy as np
import pandas as pd
import pytest

from gearlib.core.io import read_metadata
from gearlib.core.parameters import ParameterError
from gearlib.ml import speed_shift, stage
from gearlib.ml.config import TIME_COLUMNS, BenchmarkConfig, SpeedShiftConfig
from gearlib.ml.speed_shift_findings import speed_shift_markdown
from gearlib.report.benchmark_page import speed_shift_section
from gearlib.report.html import HtmlReport
from test_fault_types import EXISTING, FAULTS, SECTION, _write
from test_inputs import FEATURES, synthetic

SHIFT = 6.0
"""The profile domain's offset of acc_y1's kurtosis, healthy and cracked alike: against a healthy scatter of
sqrt(0.3² + 0.2²) = 0.36 (run fingerprint, window jitter), every healthy window lies above the other domain's
threshold."""
GRID = dict(depths=(0.0, 0.5, 1.1), torques=(20.0, 40.0, 60.0), speeds=(1000.0, 1500.0), specimens=4, windows=3,
            snrs=(30.0,), fingerprint=0.3)
DETECTION = {"indicators": ["fm4", "kurtosis"], "one_class": ["mahalanobis"], "supervised": ["linear"],
             "reference": ["fm4", "acc_y1"], "folds": ["leave_one_specimen_out"], "feature_sets": ["standard"]}
GROUPS = {"order_tracked": ["fm4"], "time_domain": ["kurtosis"]}


def bench():
    return BenchmarkConfig.from_dict({"seed": 0, "outer_folds": 3, "inner_folds": 2, "experiments": [
        {"name": "x", "tasks": ["detection"], "models": ["linear"], "protocols": ["group_by_run"]}]})


def shift_config(**kw):
    return SpeedShiftConfig.from_dict({"feature_groups": GROUPS, "models": ["dummy", "linear"], **kw}, DETECTION,
                                      FEATURES)


def with_profile(long: pd.DataFrame, profiled: pd.DataFrame, shift: float = SHIFT) -> pd.DataFrame:
    """``long`` as the constant rows and ``profiled`` (other draws of the same grid) as a ramp's, its kurtosis
    moved by ``shift`` on every row."""
    ramp = profiled.assign(run_id="ramp-" + profiled["run_id"], profile="ramp")
    ramp["kurtosis"] = ramp["kurtosis"] + shift
    return pd.concat([long.assign(profile="constant"), ramp], ignore_index=True)


@pytest.fixture(scope="module")
def shifted():
    rows = with_profile(synthetic(seed=0, **GRID)[0], synthetic(seed=1, **GRID)[0])
    tables, status = speed_shift.speed_shift_benchmark(bench(), shift_config(tasks=["severity"]), rows, "realistic")
    assert status == speed_shift.OK
    return tables


def _detector(tables, group, train, test, alpha=0.05, detector=None):
    d = tables["speed_shift_detection"]
    name = detector or GROUPS[group][0]
    row = d[(d["feature_group"] == group) & (d["train_domain"] == train) & (d["test_domain"] == test)
            & (d["detector"] == name) & (d["channel_set"] == "acc_y1") & (d["baseline"] == "global")
            & np.isclose(d["fa_target"], alpha)]
    assert len(row) == 1
    return row.iloc[0]


def _classifier(tables, group, train, test, model="linear"):
    c = tables["speed_shift_classifiers"]
    rows = c[(c["feature_group"] == group) & (c["train_domain"] == train) & (c["test_domain"] == test)
             & (c["model"] == model)]
    assert len(rows) == 4  # one per held-out specimen
    return rows["balanced_accuracy"].mean()


def test_a_shifted_healthy_level_breaks_the_false_alarm_rate_and_the_balanced_accuracy(shifted):
    """Constant to profile, kurtosis moved by 6 healthy scatters: every healthy profile window alarms.

    Measured (alpha 0.05): in domain false-alarm rate 0.069, balanced accuracy 0.878; across 1.000 and 0.500
    (every window alarms: the detector says nothing); the severity classifier 0.894 in domain, 0.333 (chance,
    three classes) across."""
    inside = _detector(shifted, "time_domain", "constant", "constant")
    across = _detector(shifted, "time_domain", "constant", "profile")
    # in domain: the nominal rate within sampling error (24 healthy runs; 3 binomial standard errors)
    assert abs(inside["false_alarm_rate"] - 0.05) < 3 * np.sqrt(0.05 * 0.95 / 24)
    assert across["false_alarm_rate"] > 0.95 and across["n_healthy_windows"] == 72
    assert across["balanced_accuracy"] < inside["balanced_accuracy"] - 0.3
    assert _classifier(shifted, "time_domain", "constant", "profile") < (
        _classifier(shifted, "time_domain", "constant", "constant") - 0.2)


def test_the_reverse_direction_goes_silent(shifted):
    """Profile to constant: the threshold sits 6 scatters above the constant healthy level, and above the
    largest crack's effect (2 x 1.1 mm = 2.2): no alarm at all, balanced accuracy 0.5. Measured: in domain
    false-alarm rate 0.042, balanced accuracy 0.969; the severity classifier 0.903 in domain, 0.333 across."""
    inside = _detector(shifted, "time_domain", "profile", "profile")
    across = _detector(shifted, "time_domain", "profile", "constant")
    assert abs(inside["false_alarm_rate"] - 0.05) < 3 * np.sqrt(0.05 * 0.95 / 24)
    assert across["false_alarm_rate"] == 0.0 and across["detection_rate"] == 0.0
    assert across["balanced_accuracy"] == 0.5 < inside["balanced_accuracy"] - 0.3
    assert _classifier(shifted, "time_domain", "profile", "constant") < (
        _classifier(shifted, "time_domain", "profile", "profile") - 0.2)


def test_an_unshifted_feature_gives_the_in_domain_figures_within_sampling_error(shifted):
    """fm4 has the same distribution in both domains (other draws, no offset): the cross-domain false-alarm
    rate and balanced accuracy are the in-domain ones within sampling error (3 binomial standard errors,
    the run as the unit: 24 healthy, 48 cracked runs a domain). Measured (alpha 0.05), constant to profile:
    false-alarm rate 0.069 in domain, 0.042 across, balanced accuracy 0.899 and 0.948; profile to constant:
    0.056 and 0.056, 0.938 and 0.903; the severity classifier 0.847 and 0.903, 0.903 and 0.847."""
    for train, test in (("constant", "profile"), ("profile", "constant")):
        inside, across = (_detector(shifted, "order_tracked", train, t) for t in (train, test))
        far_se = np.sqrt(2 * 0.05 * 0.95 / 24)
        assert abs(across["false_alarm_rate"] - inside["false_alarm_rate"]) < 3 * far_se, (train, inside, across)
        dr = inside["detection_rate"]
        ba_se = 0.5 * np.sqrt(2 * 0.05 * 0.95 / 24 + 2 * dr * (1 - dr) / 48)
        assert abs(across["balanced_accuracy"] - inside["balanced_accuracy"]) < 3 * ba_se, (train, inside, across)
        # the classifier: three classes of 24 runs a domain each, recall p about 0.9
        clf_se = np.sqrt(2 * 3 * 0.9 * 0.1 / 24) / 3
        clf = [_classifier(shifted, "order_tracked", train, t) for t in (train, test)]
        assert abs(clf[1] - clf[0]) < 3 * clf_se and min(clf) > 0.7, (train, clf)


def test_the_headline_is_chosen_in_domain_and_reports_across(shifted):
    head = shifted["speed_shift_headline"]
    assert set(head["direction"]) == {"constant_to_profile", "profile_to_constant"}
    det = head[(head["kind"] == "detector") & (head["choice"] == "best")]
    assert len(det) == 4 and set(det["fa_target"]) == {0.01}
    # the best is the in-domain best: no detector of its group and direction beats it in domain
    d = shifted["speed_shift_detection"]
    for r in det.itertuples():
        train = speed_shift.DIRECTIONS[r.direction][0]
        inside = d[(d["feature_group"] == r.feature_group) & (d["train_domain"] == train)
                   & (d["test_domain"] == train) & np.isclose(d["fa_target"], 0.01)]
        assert r.in_domain_balanced_accuracy == inside["balanced_accuracy"].max()
    np.testing.assert_allclose(head["balanced_accuracy_drop"],
                               head["in_domain_balanced_accuracy"] - head["cross_balanced_accuracy"])
    text = speed_shift_markdown(shifted, speed_shift.OK, shift_config())
    assert text.startswith("## Cross-speed protocol") and "constant_to_profile, time_domain features" in text


def _page(tables) -> str:
    rep = HtmlReport("benchmark")
    speed_shift_section(rep, tables)
    return rep.render()


def test_without_profile_rows_the_tables_are_empty_with_their_status():
    long = synthetic(seed=0, **GRID)[0]
    for rows in (long, long.assign(profile="constant")):
        tables, status = speed_shift.speed_shift_benchmark(bench(), shift_config(), rows, "realistic")
        assert status == speed_shift.NO_PROFILE_ROWS
        for name, columns in speed_shift.COLUMNS.items():
            assert list(tables[name].columns) == columns and not len(tables[name])
        assert "no speed-profile rows" in speed_shift_markdown(tables, status, shift_config())
        assert "no speed-profile rows" in _page(tables) and 'id="table-speed_shift_headline"' not in _page(tables)


def test_the_benchmark_page_shows_the_headline(shifted):
    page = _page(shifted)
    assert all(f'id="table-{name}"' in page for name in ("speed_shift_headline", "speed_shift_detection"))
    assert "kurtosis of acc_y1 (threshold, global)" in page and "profile_to_constant" in page


@pytest.mark.parametrize("section, message", [
    ({"speed": 1}, r"unknown keys \['speed'\]"),
    ({"directions": ["constant_to_ramp"]}, r"speed_shift.directions: \['constant_to_ramp'\] not in the allowed"),
    ({"directions": []}, "speed_shift.directions: at least one"),
    ({"feature_groups": {"order_tracked": ["kurtosis"]}}, r"feature_groups.order_tracked: \['kurtosis'\] not in"),
    ({"feature_groups": {"spectral": ["fm4"]}}, r"feature_groups: \['spectral'\] not in"),
    ({"tasks": ["regression"]}, r"speed_shift.tasks: \['regression'\]"),
    ({"models": ["spectrum_linear"]}, r"speed_shift.models: \['spectrum_linear'\]"),
    ({"detection": {"false_alarm_rates": [0.6]}}, r"speed_shift.detection .*false_alarm_rates must lie in \(0, 0.5\)"),
    ({"detection": {"supervised": ["spectrum_linear"]}}, "need the order spectra or raw windows"),
    ({"detection": {"folds": ["group_by_run"]}}, r"folds must be \[leave_one_specimen_out\]"),
])
def test_a_bad_section_is_refused_naming_the_key(section, message):
    with pytest.raises(ParameterError, match=message):
        SpeedShiftConfig.from_dict({"feature_groups": GROUPS, **section}, DETECTION, FEATURES)


def test_a_feature_the_table_lacks_is_refused_before_any_fit():
    rows = with_profile(synthetic(seed=0, **GRID)[0], synthetic(seed=1, **GRID)[0])
    with pytest.raises(ParameterError, match=r"feature_groups.time_domain: the dataset has no features \['skewness'\]"):
        speed_shift.speed_shift_benchmark(bench(), shift_config(feature_groups={"time_domain": ["skewness"]}), rows,
                                          "realistic")


def test_a_domain_too_small_for_its_folds_is_refused_naming_what_to_add():
    """The tiny grid's case: a profile domain of one healthy run per specimen and two specimens leaves one healthy
    run to calibrate on once a specimen is out; refused (the threshold needs two), naming the grid key."""
    small = dict(GRID, specimens=2, torques=(20.0,), speeds=(1000.0,))
    rows = with_profile(synthetic(seed=0, **GRID)[0], synthetic(seed=1, **small)[0])
    with pytest.raises(ParameterError, match=r"the profile rows need, with any one specimen left out, two healthy runs"
                                             r".*\{0: 1, 1: 1\}.*grid.profile_torques_Nm"):
        speed_shift.speed_shift_benchmark(bench(), shift_config(tasks=["severity"]), rows, "realistic")


# ---- the benchmark's other outputs ignore the profile rows ------------------------------------------------

@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    """The benchmark of a dataset with speed-profile rows (and tooth faults) and of the same dataset without them."""
    root = tmp_path_factory.mktemp("profiles")
    long, windows = synthetic(depths=(0.0, 0.5, 1.1), specimens=2, raw=True, faults=FAULTS)
    other, other_windows = synthetic(depths=(0.0, 0.5, 1.1), specimens=2, raw=True, faults=FAULTS, seed=1)
    profiled = with_profile(long, other)
    profiled_windows = pd.concat([windows.assign(profile="constant"),
                                  other_windows.assign(run_id="ramp-" + other_windows["run_id"], profile="ramp")],
                                 ignore_index=True)
    folders = {"profiles": _write(root / "profiles", profiled, profiled_windows),
               "without": _write(root / "without", long, windows)}
    section = {**SECTION, "speed_shift": {"feature_groups": GROUPS, "models": ["dummy", "linear"]}}
    return {name: stage.write_benchmark(f / "features.parquet", f / "out", section, windows_path=f / "windows.parquet",
                                        feature_names=FEATURES, records_path=f / "records.parquet")
            for name, f in folders.items()}


def test_every_existing_output_of_a_dataset_with_profile_rows_is_that_of_the_dataset_without_them(datasets):
    profiles, without = datasets["profiles"], datasets["without"]
    times = [*TIME_COLUMNS, *(f"total_{c}" for c in TIME_COLUMNS)]
    names = [*EXISTING, "fault_scores", "fault_confusion", "fault_recall", "fault_severity", "fault_detection_metrics",
             "fault_detection_recall", "fault_pod"]
    for name in names:
        a, b = (pd.read_parquet(p[name]).drop(columns=times, errors="ignore") for p in (profiles, without))
        pd.testing.assert_frame_equal(a, b, obj=name)
    assert len(pd.read_parquet(without["detections"])) > 1000 and len(pd.read_parquet(without["fault_scores"]))
    # summary.md: the same text but the cross-speed section (and the dataset's checksum)
    text, other = profiles["summary_md"].read_text(), without["summary_md"].read_text()
    sha, other_sha = ([line for line in t.splitlines() if line.startswith("Dataset sha256")][0] for t in (text, other))
    head, rest = text.split("## Cross-speed protocol\n")
    other_head, other_rest = other.replace(other_sha, sha).split("## Cross-speed protocol\n")
    assert head == other_head and "no speed-profile rows" in other_rest and "no speed-profile rows" not in rest
    assert rest[rest.index("\n## Fault types\n"):] == other_rest[other_rest.index("\n## Fault types\n"):]
    # the protocol's tables: filled with both tasks for the dataset with profiles, empty with the status without
    shift = pd.read_parquet(profiles["speed_shift_classifiers"])
    assert set(shift["task"]) == {"severity", "fault_type"} and set(shift["test_domain"]) == {"constant", "profile"}
    assert read_metadata(profiles["speed_shift_headline"])["speed_shift_status"] == speed_shift.OK
    assert read_metadata(without["speed_shift_headline"])["speed_shift_status"] == speed_shift.NO_PROFILE_ROWS
    assert not len(pd.read_parquet(without["speed_shift_detection"]))
