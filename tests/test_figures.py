"""Tests of gearlib.report.figures on small synthetic tables shaped like the pipeline's outputs.

The builders here (``synthetic_*``) are reused by tests/test_report.py.
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from gearlib.report import figures

Z1 = 36
SPEED_RPM = 1000.0
DEPTHS = (0.0, 0.7, 1.1)


def _single_pair_curve(q_mm: float, n: int) -> np.ndarray:
    """A healthy-looking single-pair curve (140 -> 210 -> 140 N/µm), lowered past the pitch point."""
    s = np.arange(n) / (n - 1)
    return 1.4e8 + 0.7e8 * 4 * s * (1 - s) - (s > 0.5) * q_mm * 1.5e7


def synthetic_stiffness(q_mm: float, n: int = 3600, contact: int = 176) -> pd.DataFrame:
    """A revolution table with the layout of gearlib.physics.mesh_stiffness: tooth 0 (cracked) enters
    at angle 0 as ``pair_1`` and stays ``pair_2`` until it leaves after ``contact`` samples."""
    per_mesh = n // Z1
    healthy, cracked = _single_pair_curve(0.0, contact), _single_pair_curve(q_mm, contact)
    i = np.arange(n)
    new, old = i % per_mesh, i % per_mesh + per_mesh
    tooth_new = i // per_mesh
    pair_1 = np.where(tooth_new == 0, cracked[new], healthy[new])
    old_c = np.minimum(old, contact - 1)
    pair_2 = np.where(old < contact, np.where(tooth_new == 1, cracked[old_c], healthy[old_c]), 0.0)
    return pd.DataFrame({"pinion_angle_rad": i * 2 * np.pi / n,
                         "mesh_stiffness_N_per_m": pair_1 + pair_2,
                         "pair_1_N_per_m": pair_1, "pair_2_N_per_m": pair_2,
                         "cracked_tooth_in_contact": (tooth_new == 0) | ((tooth_new == 1) & (old < contact))})


def synthetic_single_pair(q_mm: float, contact: int = 176) -> pd.DataFrame:
    return pd.DataFrame({"pinion_angle_rad": np.arange(contact) * 2 * np.pi / 3600,
                         "single_pair_N_per_m": _single_pair_curve(q_mm, contact)})


def synthetic_signal(q_mm: float, fs_hz: float = 20000.0, duration_s: float = 0.24) -> pd.DataFrame:
    """Mesh harmonics 600..2400 Hz plus an impact per pinion revolution whose size grows with q."""
    t = 0.1 + np.arange(int(duration_s * fs_hz)) / fs_hz
    f_s = SPEED_RPM / 60.0
    x = sum(np.sin(2 * np.pi * h * Z1 * f_s * t) / h for h in range(1, 5))
    phase = (t * f_s) % 1.0
    x = x + q_mm * 5.0 * np.exp(-phase / 0.004) * np.sin(2 * np.pi * 3000 * t)
    return pd.DataFrame({"time_s": t, "acc_y2": x, "mesh_force": 100 + x})


def synthetic_spectrum(signal: pd.DataFrame, channel: str = "acc_y2") -> pd.DataFrame:
    x = signal[channel].to_numpy()
    fs = 1.0 / (signal["time_s"].iloc[1] - signal["time_s"].iloc[0])
    amp = 2 * np.abs(np.fft.rfft(x)) / len(x)
    return pd.DataFrame({"frequency_Hz": np.fft.rfftfreq(len(x), 1 / fs), "amplitude": amp})


def synthetic_table3() -> pd.DataFrame:
    """gearlib.report.table3.table3 of the synthetic signals, index as columns (as data/paper/table3.parquet)."""
    from gearlib.report.table3 import table3

    return table3({q * 1e-3: synthetic_signal(q) for q in DEPTHS}).reset_index()


def synthetic_features(seed: int = 0) -> pd.DataFrame:
    """A tiny feature table: 2 torques × 2 speeds × 3 depths × 2 runs × 3 windows × 2 channels × 2 SNRs."""
    rng = np.random.default_rng(seed)
    rows = []
    run = 0
    for torque in (20.0, 40.0):
        for speed in (600.0, 1000.0):
            for q in DEPTHS:
                for rep in range(2):
                    run += 1
                    for w in range(3):
                        for channel in ("acc_y1", "acc_y2"):
                            for snr in (10.0, 40.0):
                                rows.append({
                                    "run_id": f"r{run}", "window_id": w, "crack_depth_mm": q,
                                    "input_torque_Nm": torque, "speed_rpm": speed, "specimen": rep,
                                    "snr_db": snr, "channel": channel, "label": DEPTHS.index(q),
                                    "label_name": "healthy" if q == 0 else f"crack_{q:g}mm",
                                    "kurtosis": 3 + q + 0.1 * rng.standard_normal(),
                                    "rms": 2 + 0.1 * rng.standard_normal(),
                                    "fm4": 3 + 2 * q + 0.1 * rng.standard_normal(),
                                })
    return pd.DataFrame(rows)


def synthetic_scores(seed: int = 0) -> pd.DataFrame:
    """Rows shaped like gearlib.ml.classifiers' scores table (random_window scores 0.2 above group_by_run)."""
    rng = np.random.default_rng(seed)
    rows = []
    protocols = ("group_by_run", "random_window", "leave_one_speed_out", "train_clean_test_noisy")
    for task in ("detection", "severity", "regression"):
        for model in ("dummy", "random_forest"):
            for protocol in protocols:
                for fold in range(3):
                    for train_snr in (10.0, 40.0):
                        for snr in (10.0, 40.0):
                            noisy = protocol == "train_clean_test_noisy"
                            if (train_snr != 40.0) if noisy else (train_snr != snr):
                                continue
                            good = model != "dummy"
                            row = {"task": task, "model": model, "protocol": protocol,
                                   "channel_set": "all", "train_snr_db": train_snr, "snr_db": snr,
                                   "fold": fold}
                            if task == "regression":
                                row.update(accuracy=np.nan, balanced_accuracy=np.nan, f1_macro=np.nan,
                                           mae_mm=0.1 + 0.3 * (not good) + 0.01 * rng.random(),
                                           r2=0.9 * good + 0.01 * rng.random())
                            else:
                                acc = 0.5 + good * (0.2 + 0.2 * (protocol == "random_window"))
                                row.update(accuracy=acc, balanced_accuracy=acc + 0.01 * rng.random(),
                                           f1_macro=acc, mae_mm=np.nan, r2=np.nan)
                            rows.append(row)
    return pd.DataFrame(rows)


@functools.lru_cache(maxsize=1)
def synthetic_detection(seed: int = 0) -> dict[str, pd.DataFrame]:
    """Tables shaped like gearlib.ml.detection's: a threshold and a supervised detector, two noise
    levels, scores rising with depth (less at 10 dB); thresholds at healthy quantiles."""
    from gearlib.ml import detection

    rng = np.random.default_rng(seed)
    depths = np.repeat([0.0, 0.3, 0.7, 1.1], 60)
    parts = []
    for (name, family, channel, protocol), snr in itertools.product(
            [("fm4", "threshold", "dte", "healthy_only"), ("linear", "linear", "all", "group_by_run")],
            (40.0, 10.0)):
        score = depths * (6.0 if snr == 40.0 else 2.0) + rng.normal(0.0, 1.0, depths.size)
        part = pd.DataFrame({"run_id": [f"r{i // 5}" for i in range(depths.size)], "window_id": 0,
                             "crack_depth_mm": depths, "fold": np.arange(depths.size) % 3, "score": score,
                             "detector": name, "family": family, "channel_set": channel,
                             "baseline": "global", "protocol": protocol, "snr_db": snr, "variant": "realistic",
                             "folds": "group_by_run", "features": "standard"})
        for a in (0.01, 0.05):
            part[detection.alarm_column(a)] = score > np.quantile(score[depths == 0], 1 - a)
        parts.append(part)
    detections = pd.concat(parts, ignore_index=True)
    metrics = detection.detection_metrics(detections, (0.01, 0.05))
    pods = detection.pod_table(detections, (0.01, 0.05))
    curves = detection.pod_curves(detections, pods, detection.best_detectors(metrics, 0.01))
    return {"detections": detections, "metrics": metrics, "pods": pods, "curves": curves}


def synthetic_confusion() -> pd.DataFrame:
    """Rows shaped like gearlib.ml.classifiers' confusion table."""
    rows = []
    for task, labels in (("detection", ["healthy", "cracked"]), ("severity", ["0", "0.7", "1.1"])):
        for model in ("dummy", "random_forest"):
            for fold in range(2):
                for i, t in enumerate(labels):
                    for j, p in enumerate(labels):
                        rows.append({"task": task, "model": model, "protocol": "group_by_run",
                                     "channel_set": "all", "train_snr_db": 40.0, "snr_db": 40.0,
                                     "fold": fold, "true_class": t, "predicted_class": p,
                                     "count": 10 if i == j else 2})
    return pd.DataFrame(rows)


def _axis_labels(fig: Figure) -> list[str]:
    return [a.get_xlabel() for a in fig.axes if a.get_visible()] + \
           [a.get_ylabel() for a in fig.axes if a.get_visible()]


def test_stiffness_figure_has_three_curves_per_panel_and_units():
    tables = {q: synthetic_stiffness(q) for q in DEPTHS}
    pairs = {q: synthetic_single_pair(q) for q in DEPTHS}
    fig = figures.stiffness_figure(tables, pairs, Z1, 0.0123)
    assert "L = 12.300 mm" in fig.get_suptitle()
    for a in fig.axes:
        curves = [l for l in a.get_lines() if l.get_label().startswith("q = ")]
        assert len(curves) == 3
        assert "[N/µm]" in a.get_ylabel() and "[°]" in a.get_xlabel()
    # panel (c): the loss against healthy, zero for q = 0 and 1.1 * 1.5e7 N/m = 16.5 N/µm at
    # most for q = 1.1 mm, and only over the cracked tooth's contact (first 176 samples)
    loss = [l.get_ydata() for l in fig.axes[2].get_lines() if l.get_label().startswith("q = ")]
    np.testing.assert_array_equal(loss[0], 0.0)
    assert loss[2].max() == pytest.approx(16.5)
    np.testing.assert_array_equal(loss[2][176:], 0.0)


def test_time_response_zoom_is_centred_on_the_deepest_impact():
    signals = {q: synthetic_signal(q) for q in DEPTHS}
    fig = figures.time_response_figure(signals, "acc_y2", SPEED_RPM, Z1, zoom_mesh_periods=4)
    t_ms = fig.axes[-1].get_lines()[0].get_xdata()
    # the impact starts at a revolution (a multiple of 60 ms) and decays within a few ms
    centre = 0.5 * (t_ms[0] + t_ms[-1])
    assert min(abs(centre - k * 60.0) for k in range(2, 6)) < 3.0
    assert t_ms[-1] - t_ms[0] == pytest.approx(4 * 60.0 / Z1, abs=0.1)
    # the middle column is the difference from healthy: zero for q = 0, the impact for q > 0
    diff_healthy, diff_deep = fig.axes[2].get_lines()[0], fig.axes[-2].get_lines()[0]
    np.testing.assert_array_equal(diff_healthy.get_ydata(), 0.0)
    expected = signals[1.1]["acc_y2"] - signals[0.0]["acc_y2"]
    np.testing.assert_allclose(diff_deep.get_ydata(), expected)
    assert all("[m/s^2]" in a.get_ylabel() for a in fig.axes)
    assert [a.get_xlabel() for a in fig.axes[-4:]] == ["time t [s]", "time t [ms]"] * 2


def test_time_response_needs_one_time_grid():
    signals = {q: synthetic_signal(q) for q in DEPTHS}
    signals[0.7] = synthetic_signal(0.7, fs_hz=10000.0)
    with pytest.raises(ValueError, match="q = 0.7 mm is not on the healthy run's time grid"):
        figures.time_response_figure(signals, "acc_y2", SPEED_RPM, Z1)


def test_spectrum_figure_marks_harmonics_and_sidebands():
    spectra = {q: synthetic_spectrum(synthetic_signal(q)) for q in DEPTHS}
    fig = figures.spectrum_figure(spectra, "acc_y2", 600.0, SPEED_RPM / 60, harmonics=3, sidebands=2)
    overview, zoom = fig.axes[0], fig.axes[1]
    marks = sorted(l.get_xdata()[0] for l in overview.get_lines()[1:])
    assert marks == pytest.approx([600.0, 1200.0, 1800.0])
    side = sorted(l.get_xdata()[0] for l in zoom.get_lines()[1:])
    assert side == pytest.approx([600 + k * SPEED_RPM / 60 for k in range(-2, 3)])
    assert zoom.get_yscale() == "log"
    f = zoom.get_lines()[0].get_xdata()
    assert f.min() >= 600 - 3 * SPEED_RPM / 60 and f.max() <= 600 + 3 * SPEED_RPM / 60


def test_table3_figure_draws_every_channel_and_the_paper():
    from gearlib.report.table3 import PAPER_TABLE3, TABLE3_INDICES

    fig = figures.table3_figure(synthetic_table3(), PAPER_TABLE3.reset_index(), TABLE3_INDICES)
    assert len(fig.axes) == 10
    lines = {l.get_label(): l for l in fig.axes[0].get_lines() if not l.get_label().startswith("_")}
    assert list(lines) == ["acc_y2", "mesh_force", "paper"]
    # relative to healthy: the paper's kurtosis goes 2.867 -> 3.116
    np.testing.assert_allclose(lines["paper"].get_ydata(), [1.0, 3.065 / 2.867, 3.116 / 2.867])


def test_window_counts_count_windows_not_rows():
    df = synthetic_features()
    counts = figures.window_counts(df)
    # 2 runs × 3 windows per (condition, depth); channels and SNR levels are not counted again
    assert counts.shape == (4, 3)
    assert (counts.to_numpy() == 6).all()
    assert list(counts.columns) == ["0 healthy", "1 crack_0.7mm", "2 crack_1.1mm"]


def test_dataset_figures_have_labels_with_units():
    df = synthetic_features()
    view = df[(df["channel"] == "acc_y2") & (df["snr_db"] == 40.0)]
    fig = figures.feature_distribution_figure(view, ["kurtosis", "rms", "fm4"],
                                              {"kurtosis": "1", "rms": "[x]", "fm4": "1"}, "m/s^2")
    assert [a.get_ylabel() for a in fig.axes if a.get_visible()] == \
        ["kurtosis [-]", "rms [m/s^2]", "fm4 [-]"]
    trend = figures.feature_trend_figure(view, ["kurtosis", "fm4"])
    assert len(trend.axes) == 4
    first = trend.axes[0].get_lines()[0]
    # divided by the healthy median: the q = 0 point is exactly 1
    assert first.get_xdata()[0] == 0.0 and first.get_ydata()[0] == pytest.approx(1.0)
    assert figures.counts_figure(df).axes[0].get_ylabel() == "windows [-]"


def test_benchmark_figures():
    scores = synthetic_scores()
    metrics = {"detection": "balanced_accuracy", "severity": "balanced_accuracy",
               "regression": "mae_mm"}
    clean = scores[(scores["snr_db"] == 40.0) & (scores["train_snr_db"] == 40.0)]
    fig = figures.scores_figure(clean, metrics)
    assert [a.get_ylabel() for a in fig.axes] == ["balanced accuracy [-]", "balanced accuracy [-]",
                                                  "mean absolute error [mm] (log)"]
    assert fig.axes[2].get_yscale() == "log"
    same = scores[(scores["protocol"] == "group_by_run")]
    cross = scores[scores["protocol"] == "train_clean_test_noisy"]
    noise = figures.noise_figure(same, cross, metrics)
    assert all(a.get_xlabel() == "signal-to-noise ratio [dB]" for a in noise.axes)
    styles = sorted(l.get_linestyle() for l in noise.axes[0].get_lines())
    assert styles == ["-", "-", "--", "--"]
    # a model scored at one level only draws no curve; nothing at several levels: a notice
    one_level = same[(same["model"] == "dummy") | (same["snr_db"] == 40.0)]
    noise = figures.noise_figure(one_level, cross.iloc[:0], metrics)
    assert {l.get_linestyle() for l in noise.axes[0].get_lines()} == {"-"}
    assert len(noise.axes[0].get_lines()) == 1
    empty = figures.noise_figure(same[same["snr_db"] == 40.0], cross.iloc[:0], metrics)
    assert "no scores at more than one noise level" in empty.axes[0].texts[0].get_text()
    leak = figures.leakage_figure(clean, metrics, ["random_window", "group_by_run"])
    # bars: 2 models × 2 protocols per task panel
    assert len(leak.axes[0].patches) == 4
    # a task scored without the random-window split gets no panel
    partial = clean[~((clean["task"] == "severity") & (clean["protocol"] == "random_window"))]
    leak = figures.leakage_figure(partial, metrics, ["random_window", "group_by_run"])
    assert [a.get_title() for a in leak.axes] == ["task: detection", "task: regression"]
    from gearlib.report.pages import confusion_tables

    fig = figures.confusion_figure(confusion_tables(synthetic_confusion(), "group_by_run"))
    images = [a for a in fig.axes if a.get_images()]
    assert len(images) == 4
    # rows normalised: each row of the detection matrix sums to 1; 10 of 12 on the diagonal
    frac = images[0].get_images()[0].get_array()
    np.testing.assert_allclose(frac.sum(axis=1), 1.0)
    np.testing.assert_allclose(np.diag(frac), 10 / 12)


def test_detection_figures():
    d = synthetic_detection()
    at = d["metrics"][d["metrics"]["fa_target"] == 0.01]
    fig = figures.pod_figure(at, d["pods"], d["curves"])
    assert [a.get_title() for a in fig.axes] == ["realistic: SNR 40 dB, target false-alarm rate 1%",
                                                 "realistic: SNR 10 dB, target false-alarm rate 1%"]
    # one row of panels per variant
    two = pd.concat([at, at.assign(variant="idealised")])
    pods2 = pd.concat([d["pods"], d["pods"].assign(variant="idealised")])
    assert len(figures.pod_figure(two, pods2, d["curves"]).axes) == 4
    assert fig.axes[0].get_xlabel() == "crack depth q [mm]"
    fitted = d["pods"][(d["pods"]["snr_db"] == 40.0) & (d["pods"]["fa_target"] == 0.01)]
    # per detector: hit fractions, and for a fitted curve the curve (+ the band if chosen)
    assert len(fig.axes[0].get_lines()) >= 1 + len(fitted)
    roc = figures.roc_figure(d["detections"], at, (0.01, 0.05))
    # two detectors + the chance diagonal per panel, and one line per target rate
    assert len(roc.axes[0].get_lines()) == 2 + 1 + 2
    assert roc.axes[0].get_ylabel() == "detection rate [-]"


def test_figure_png_is_reproducible():
    tables = {q: synthetic_stiffness(q) for q in DEPTHS}
    pairs = {q: synthetic_single_pair(q) for q in DEPTHS}
    a = figures.figure_png(figures.stiffness_figure(tables, pairs, Z1, 0.02))
    b = figures.figure_png(figures.stiffness_figure(tables, pairs, Z1, 0.02))
    assert a[:8] == b"\x89PNG\r\n\x1a\n"
    assert a == b
