"""Tests of gearlib.report.pages: each report rendered from tiny inputs holds every figure and table,
opens offline, and states the paper's Table 3 inconsistencies with their numbers."""

from __future__ import annotations

import base64
import functools
import html
import re

import numpy as np
import pandas as pd
import pytest

from gearlib.report import pages as report
from gearlib.core.parameters import load_config
from test_figures import (DEPTHS, SPEED_RPM, synthetic_confusion, synthetic_detection, synthetic_features,
                          synthetic_scores, synthetic_signal, synthetic_single_pair,
                          synthetic_spectrum, synthetic_stiffness, synthetic_table3)

RUN_METADATA = {"input_torque_Nm": 40.0, "load_torque_Nm": 100.0, "speed_rpm": SPEED_RPM,
                "fs_hz": 20000.0, "dt_s": 5e-7, "transient_s": 0.1, "duration_s": 0.24}


def synthetic_readings() -> pd.DataFrame:
    parts = []
    for q in (0.7, 1.1):
        for reading, factor in (("half_thickness", 1.0), ("crack_tip", 1.01)):
            t = synthetic_stiffness(q).iloc[:300]
            parts.append(pd.DataFrame({"reading": reading, "crack_depth_mm": q,
                                       "pinion_angle_rad": t["pinion_angle_rad"],
                                       "mesh_stiffness_N_per_m": t["mesh_stiffness_N_per_m"] * factor}))
    return pd.concat(parts, ignore_index=True)


def synthetic_fem() -> tuple[pd.DataFrame, pd.DataFrame]:
    """A `gearlib.physics.fem.pem_fem_comparison` summary and curves of made-up numbers (layout only)."""
    models = ("pem:half_thickness", "pem:crack_tip", "fem")
    summary = pd.DataFrame([{"crack_depth_mm": q, "model": m, "max_pair_drop_pct": q * (i + 1),
                             "max_pair_drop_at_s_minus_pitch_mm": 3.7 if m != "fem" else 0.24,
                             "max_mesh_drop_pct": q * i, "max_mesh_drop_at_deg": 17.6}
                            for q in (0.7, 1.1) for i, m in enumerate(models)])
    s = np.linspace(-4.0, 3.7, 12)
    curves = pd.concat([pd.DataFrame({"crack_depth_mm": q, "model": m, "path_m": 9.2e-3 + s * 1e-3,
                                      "s_minus_pitch_mm": s, "added_compliance_m_per_N": q * 1e-10 * (s > 0)})
                        for q in (0.7, 1.1) for m in models], ignore_index=True)
    return summary, curves


@functools.lru_cache(maxsize=1)
def _paper() -> report.HtmlReport:
    signals = {q: synthetic_signal(q) for q in DEPTHS}
    return report.paper_report(
        stiffness={q: synthetic_stiffness(q) for q in DEPTHS},
        signals=signals,
        spectra={q: synthetic_spectrum(s) for q, s in signals.items()},
        table3=synthetic_table3(),
        natural_frequencies_hz=[0.0, 812.5, 1500.25],
        config=load_config(),
        run_metadata=RUN_METADATA,
        channel="acc_y2",
        readings=synthetic_readings(),
        fem_summary=synthetic_fem()[0],
        fem_curves=synthetic_fem()[1],
    )


def _check_page(page: str, figure_names, table_names) -> None:
    for name in figure_names:
        assert f'id="fig-{name}"' in page, name
    for name in table_names:
        assert f'id="table-{name}"' in page, name
    # self-contained: no reference to anything outside the file
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", page)
    assert "<script" not in page and "<link" not in page
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(images) == len(figure_names)
    for data in images:
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"


def test_paper_report_holds_every_figure_and_table():
    rep = _paper()
    page = rep.render()
    _check_page(page, report.PAPER_FIGURES, report.PAPER_TABLES)
    assert list(rep.figures) == list(report.PAPER_FIGURES)
    width_mm = load_config()["gear_pair"]["tooth_width_m"] * 1e3
    assert f"L = {width_mm:.3f} mm" in page
    assert "812.5" in page  # a natural frequency
    # every parameter of the configuration is listed
    params = rep.tables["parameters"]
    assert {"teeth_pinion", "tooth_width_m", "bearing_damping_N_s_per_m", "dt_s"} <= set(params["parameter"])
    width = params.set_index("parameter").loc["tooth_width_m", "value"]
    assert width == f"{load_config()['gear_pair']['tooth_width_m']:.6g}"


def test_paper_report_states_table3_inconsistencies_with_numbers():
    page = html.unescape(_paper().render())
    assert "1.399 × 1.014 = 1.419, but its impulse factor is 1.389" in page
    assert "the smallest of the three is margin_factor" in page
    assert "Channels showing all of the paper's trends:" in page
    side = _paper().tables["table3"]
    assert list(side["source"].unique()) == ["paper", "acc_y2", "mesh_force"]


def test_table3_consistency_on_the_published_values():
    check = report.table3_consistency()
    # independent arithmetic on the printed values: 1.399 * 1.014 = 1.418586
    assert check.loc[0, "peak × waveform"] == pytest.approx(1.418586)
    assert (check["margin ≥ impulse ≥ peak"] == "violated").all()
    assert (check["smallest of margin, impulse, peak"] == "margin_factor").all()
    # a table that obeys the identities passes
    ok = pd.DataFrame({"crack_depth_mm": [0.0], "kurtosis": [3.0], "margin_factor": [2.0],
                       "peak_factor": [1.5], "waveform_factor": [1.2],
                       "impulse_factor": [1.8]}).set_index("crack_depth_mm")
    good = report.table3_consistency(ok)
    assert good.loc[0, "difference"] == pytest.approx(0.0)
    assert good.loc[0, "margin ≥ impulse ≥ peak"] == "holds"


def test_cracked_pair_stiffness_follows_the_cracked_tooth():
    table = synthetic_stiffness(1.1)
    pair = report.cracked_pair_stiffness(table, 36)
    np.testing.assert_allclose(pair["single_pair_N_per_m"], synthetic_single_pair(1.1)["single_pair_N_per_m"])
    np.testing.assert_allclose(pair["pinion_angle_rad"], synthetic_single_pair(1.1)["pinion_angle_rad"])


def test_g_reading_table_measures_loss_against_healthy():
    table = report.g_reading_table(synthetic_readings(), synthetic_stiffness(0.0))
    assert len(table) == 4
    row = table[(table["crack_depth_mm"] == 1.1) & (table["reading"] == "half_thickness")].iloc[0]
    # the synthetic crack lowers one pair by 1.1 * 1.5e7 N/m past the pitch point
    k0 = synthetic_stiffness(0.0)["mesh_stiffness_N_per_m"].iloc[:300].to_numpy()
    k1 = synthetic_stiffness(1.1)["mesh_stiffness_N_per_m"].iloc[:300].to_numpy()
    assert row["largest_loss_percent"] == pytest.approx(100 * np.max(1 - k1 / k0))
    assert row["largest_loss_percent"] > 0


def test_dataset_report_holds_every_figure_and_table():
    features = synthetic_features()
    rep = report.dataset_report(features, {"kurtosis": "1", "rms": "m/s²", "fm4": "1"},
                                ["kurtosis", "rms", "fm4"], "acc_y2")
    page = rep.render()
    _check_page(page, report.DATASET_FIGURES, report.DATASET_TABLES)
    assert "288 rows: 72 windows from 24 runs" in page


def test_dataset_report_rejects_missing_channel_and_column():
    features = synthetic_features()
    with pytest.raises(ValueError, match="channel 'acc_y9' is not in the feature table"):
        report.dataset_report(features, {}, ["kurtosis"], "acc_y9")
    with pytest.raises(ValueError, match="no column 'na4'"):
        report.dataset_report(features, {}, ["na4"], "acc_y2")


def test_benchmark_report_holds_every_figure_and_table():
    rep = report.benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"], "mean": [0.5]}),
                                  synthetic_confusion(), synthetic_detection())
    _check_page(rep.render(), report.BENCHMARK_FIGURES, report.BENCHMARK_TABLES)
    best = rep.tables["detection_best"]
    # the best detector of each level (over both protocols) and the reference, fm4 of dte, at each level
    metrics = synthetic_detection()["metrics"]
    top = metrics[metrics["fa_target"] == 0.01].groupby("snr_db")["balanced_accuracy"].max()
    assert {("fm4", "40"), ("fm4", "10")} <= set(zip(best["detector"], best["snr_db"])) and len(best) <= 4
    for level, value in top.items():
        assert best.loc[best["snr_db"] == f"{level:g}", "balanced_accuracy"].max() == value
    headline = rep.tables["detection_headline"]
    assert headline[["variant", "snr_db"]].values.tolist() == [["realistic", "40"], ["realistic", "10"]]
    leak = rep.tables["leakage"]
    rf = leak[(leak["task"] == "detection") & (leak["model"] == "random_forest")].iloc[0]
    # synthetic scores: random_window 0.9, group_by_run 0.7 (+ < 0.01 jitter)
    assert rf["leaky − honest"] == pytest.approx(0.2, abs=0.011)


def test_write_saves_page_and_figures(tmp_path):
    rep = report.dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2")
    out = rep.write(tmp_path / "r" / "dataset.html", figure_dir=tmp_path / "figs")
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    for name in report.DATASET_FIGURES:
        assert (tmp_path / "figs" / f"{name}.png").read_bytes() == rep.figures[name]
    assert not list(tmp_path.rglob("*.tmp"))


def test_same_inputs_same_bytes():
    a = report.dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2").render()
    b = report.dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2").render()
    assert a == b


def test_cracked_pair_stiffness_matches_the_single_pair_model():
    """On gearlib.physics.mesh_stiffness's real table, the extracted curve is the cracked pair's
    stiffness along the path of contact, computed independently by single_pair_stiffness."""
    import math

    from gearlib.physics.crack import pitch_crack
    from gearlib.physics.geometry import mesh_geometry
    from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution, single_pair_stiffness
    from gearlib.core.parameters import GearPair

    config = load_config()
    gears, model = GearPair.from_config(config), StiffnessModel.from_config(config)
    table = mesh_stiffness_revolution(gears, 1.1e-3, math.radians(45.0), 3600, model=model)
    pair = report.cracked_pair_stiffness(table, gears.teeth_pinion)
    geo = mesh_geometry(gears)
    step = 2 * math.pi / 3600
    path = geo.path_start_m + geo.pinion.base_radius_m * pair["pinion_angle_rad"].to_numpy()
    crack = pitch_crack(geo.pinion, 1.1e-3, math.radians(45.0), model.g_reading)
    expected = single_pair_stiffness(gears, path, crack, model, geo)["pair_N_per_m"]
    np.testing.assert_allclose(pair["single_pair_N_per_m"], expected, rtol=1e-12)
    # the contact lasts epsilon mesh periods: about 1.76 x 10 degrees
    assert len(pair) * step == pytest.approx(geo.contact_angle_rad, abs=step)


def test_g_reading_comparison_differs_only_on_the_cracked_tooth():
    config = load_config()
    table = report.g_reading_comparison(config, [0.0, 1.1])
    assert set(table["reading"]) == {"half_thickness", "crack_tip"}
    assert set(table["crack_depth_mm"]) == {1.1}  # q = 0 is skipped
    a, b = (table[table["reading"] == r]["mesh_stiffness_N_per_m"].to_numpy()
            for r in ("half_thickness", "crack_tip"))
    assert len(a) == 300  # three mesh periods of a 3600-sample revolution
    differ = a != b
    assert differ.any()
    # only while the cracked tooth is in contact (first 1.76 mesh periods, 176 samples)
    assert not differ[180:].any()


def _write_tiny_inputs(tmp_path):
    from gearlib.core.io import write_parquet

    paths = {"stiffness": [], "signals": []}
    for q in DEPTHS:
        paths["stiffness"].append(write_parquet(synthetic_stiffness(q), tmp_path / f"k{q}.parquet",
                                                metadata={"crack_depth_m": q * 1e-3}))
        paths["signals"].append(write_parquet(synthetic_signal(q), tmp_path / f"s{q}.parquet",
                                              metadata={"crack_depth_m": q * 1e-3, **RUN_METADATA}))
    paths["table3"] = write_parquet(synthetic_table3(), tmp_path / "table3.parquet")
    paths["readings"] = write_parquet(synthetic_readings(), tmp_path / "readings.parquet")
    paths["fem_summary"] = write_parquet(synthetic_fem()[0], tmp_path / "fem_summary.parquet")
    paths["fem_curves"] = write_parquet(synthetic_fem()[1], tmp_path / "fem_curves.parquet")
    paths["modes"] = tmp_path / "modes.json"
    paths["modes"].write_text('{"natural_frequencies_hz": [0.0, 812.5]}')
    paths["features"] = write_parquet(synthetic_features(), tmp_path / "features.parquet",
                                      units={"kurtosis": "1", "rms": "[x]", "fm4": "1"})
    paths["scores"] = write_parquet(synthetic_scores(), tmp_path / "scores.parquet")
    paths["summary"] = write_parquet(pd.DataFrame({"task": ["x"], "mean": [0.5]}),
                                     tmp_path / "summary.parquet")
    paths["confusion"] = write_parquet(synthetic_confusion(), tmp_path / "confusion.parquet")
    paths["detection"] = {k: write_parquet(v, tmp_path / f"{k}.parquet") for k, v in synthetic_detection().items()}
    return paths


def test_reports_from_files(tmp_path):
    p = _write_tiny_inputs(tmp_path)
    out = report.write_paper_report(tmp_path / "paper.html", load_config(), p["stiffness"],
                                    p["signals"], p["table3"], p["modes"], p["readings"], "acc_y2",
                                    figure_dir=tmp_path / "fig_paper", fem_summary_path=p["fem_summary"],
                                    fem_curves_path=p["fem_curves"])
    _check_page(out.read_text(encoding="utf-8"), report.PAPER_FIGURES, report.PAPER_TABLES)
    assert sorted(f.stem for f in (tmp_path / "fig_paper").glob("*.png")) == sorted(report.PAPER_FIGURES)
    out = report.write_dataset_report(tmp_path / "dataset.html", p["features"], "acc_y2",
                                      ["kurtosis", "rms", "fm4"])
    page = out.read_text(encoding="utf-8")
    _check_page(page, report.DATASET_FIGURES, report.DATASET_TABLES)
    out = report.write_benchmark_report(tmp_path / "benchmark.html", p["scores"], p["summary"],
                                        p["confusion"], p["detection"])
    _check_page(out.read_text(encoding="utf-8"), report.BENCHMARK_FIGURES, report.BENCHMARK_TABLES)


def test_paper_report_from_files_needs_the_healthy_run(tmp_path):
    p = _write_tiny_inputs(tmp_path)
    with pytest.raises(ValueError, match="must cover the same depths, 0 included"):
        report.write_paper_report(tmp_path / "paper.html", load_config(), p["stiffness"][1:],
                                  p["signals"][1:], p["table3"], p["modes"], p["readings"], "acc_y2",
                                  fem_summary_path=p["fem_summary"], fem_curves_path=p["fem_curves"])
    assert not (tmp_path / "paper.html").exists()


def test_non_mesh_lines_finds_a_folded_harmonic():
    fs, f_m = 20000.0, 600.0
    t = np.arange(4000) / fs  # 0.2 s: 5 Hz bins, every line on a bin
    # mesh harmonics 1 and 2, plus harmonic 33 (19.8 kHz) sampled at 20 kHz: it reads 200 Hz
    x = np.sin(2 * np.pi * f_m * t) + 0.5 * np.sin(2 * np.pi * 2 * f_m * t) \
        + 0.3 * np.sin(2 * np.pi * 33 * f_m * t)
    amp = 2 * np.abs(np.fft.rfft(x)) / len(x)
    spec = pd.DataFrame({"frequency_Hz": np.fft.rfftfreq(len(x), 1 / fs), "amplitude": amp})
    lines = report.non_mesh_lines(spec, f_m, fs)
    assert lines["frequency_Hz"].tolist() == [200.0]
    assert lines["folded_harmonic"].tolist() == [33]
    assert lines["amplitude"].iloc[0] == pytest.approx(0.3)


def test_benchmark_page_leaves_out_wall_times():
    summary = pd.DataFrame({"task": ["detection"], "balanced_accuracy_mean": [0.5],
                            "total_fit_time_s": [1.234], "total_predict_time_s": [0.01]})
    rep = report.benchmark_report(synthetic_scores(), summary, synthetic_confusion(), synthetic_detection())
    assert list(rep.tables["summary"].columns) == ["task", "balanced_accuracy_mean"]


def test_benchmark_report_per_channel_table():
    scores = synthetic_scores()
    one = scores[(scores["protocol"] == "group_by_run") & (scores["task"] == "detection")]
    per_channel = pd.concat([one.assign(channel_set="acc_y1", balanced_accuracy=0.6),
                             one.assign(channel_set="dte", balanced_accuracy=0.8)])
    rep = report.benchmark_report(pd.concat([scores, per_channel], ignore_index=True),
                                  pd.DataFrame({"task": ["x"]}), synthetic_confusion(), synthetic_detection())
    table = rep.tables["channels"].set_index("model")
    assert list(table.columns) == ["task", "metric", "acc_y1", "dte"]
    assert table.loc["random_forest", "dte"] == "0.800 ± 0.000"
    # without single-channel rows there is no per-channel table
    assert "channels" not in report.benchmark_report(scores, pd.DataFrame({"task": ["x"]}),
                                                     synthetic_confusion(), synthetic_detection()).tables
