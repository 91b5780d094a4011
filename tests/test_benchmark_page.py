"""Tests of gearlib.report.benchmark_page: the benchmark page holds every figure and table, picks the
best detectors and the reference, and measures the leak of the random-window split."""

from __future__ import annotations

import html

import pandas as pd
import pytest

from gearlib.core.io import write_parquet
from gearlib.ml import findings
from gearlib.ml import fault_types
from gearlib.report.benchmark_page import (BENCHMARK_FIGURES, BENCHMARK_TABLES, FAULT_FIGURES, FAULT_INPUTS,
                                           FAULT_TABLES, benchmark_report, write_benchmark_report)
from gearlib.report.html import plain_text
from report_helpers import check_page, synthetic_confusion, synthetic_detection, synthetic_scores, write_tiny_inputs


def test_benchmark_report_holds_every_figure_and_table():
    rep = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"], "mean": [0.5]}),
                                  synthetic_confusion(), synthetic_detection())
    check_page(rep.render(), BENCHMARK_FIGURES, BENCHMARK_TABLES)
    best = rep.tables["detection_best"]
    # the best detector of each level (over both protocols) and the reference, fm4 of dte, at each level
    metrics = synthetic_detection()["metrics"]
    top = metrics[metrics["fa_target"] == 0.01].groupby("noise_level")["balanced_accuracy"].max()
    assert {("fm4", "SNR 40 dB"), ("fm4", "SNR 10 dB")} <= set(zip(best["detector"], best["noise_level"])) and len(best) <= 4
    for level, value in top.items():
        assert best.loc[best["noise_level"] == level, "balanced_accuracy"].max() == value
    headline = rep.tables["detection_headline"]
    assert headline[["variant", "noise_level"]].values.tolist() == [["realistic", "SNR 40 dB"], ["realistic", "SNR 10 dB"]]
    leak = rep.tables["leakage"]
    rf = leak[(leak["task"] == "detection") & (leak["model"] == "random_forest")].iloc[0]
    # synthetic scores: random_window 0.9, group_by_run 0.7 (+ < 0.01 jitter)
    assert rf["leaky − honest"] == pytest.approx(0.2, abs=0.011)


def test_benchmark_page_leaves_out_wall_times():
    summary = pd.DataFrame({"task": ["detection"], "balanced_accuracy_mean": [0.5],
                            "total_fit_time_s": [1.234], "total_predict_time_s": [0.01]})
    rep = benchmark_report(synthetic_scores(), summary, synthetic_confusion(), synthetic_detection())
    assert list(rep.tables["summary"].columns) == ["task", "balanced_accuracy_mean"]


def test_benchmark_report_per_channel_table():
    scores = synthetic_scores()
    one = scores[(scores["protocol"] == "group_by_run") & (scores["task"] == "detection")]
    per_channel = pd.concat([one.assign(channel_set="acc_y1", balanced_accuracy=0.6),
                             one.assign(channel_set="dte", balanced_accuracy=0.8)])
    rep = benchmark_report(pd.concat([scores, per_channel], ignore_index=True),
                                  pd.DataFrame({"task": ["x"]}), synthetic_confusion(), synthetic_detection())
    table = rep.tables["channels"].set_index("model")
    assert list(table.columns) == ["task", "metric", "acc_y1", "dte"]
    assert table.loc["random_forest", "dte"] == "0.800 ± 0.000"
    # without single-channel rows there is no per-channel table
    assert "channels" not in benchmark_report(scores, pd.DataFrame({"task": ["x"]}),
                                                     synthetic_confusion(), synthetic_detection()).tables


def test_benchmark_report_from_files(tmp_path):
    p = write_tiny_inputs(tmp_path)
    out = write_benchmark_report(tmp_path / "benchmark.html", p["scores"], p["summary"],
                                        p["confusion"], p["detection"])
    check_page(out.read_text(encoding="utf-8"), BENCHMARK_FIGURES, BENCHMARK_TABLES)


def test_benchmark_page_leads_with_the_pod_figure_then_the_a90_table():
    rep = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"]}), synthetic_confusion(),
                           synthetic_detection())
    page = rep.render()
    at = {name: page.index(f'id="{name}"') for name in
          [f"fig-{n}" for n in rep.figures] + [f"table-{n}" for n in rep.tables]}
    assert sorted(at, key=at.get)[:2] == ["fig-pod", "table-detection_headline"]
    # nothing but the section heading before the figure
    body = page[page.index("</h1>") + len("</h1>"):at["fig-pod"]]
    assert body.strip() == '<h2>Detection capability</h2>\n<figure'


def test_the_page_and_summary_md_say_how_detectors_are_scored_in_the_same_words():
    page = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"], "mean": [0.5]}),
                            synthetic_confusion(), synthetic_detection()).render()
    summary = findings.detection_markdown(synthetic_detection()["metrics"], synthetic_detection()["pods"], 0.01,
                                          ("fm4", "dte"))
    for markdown in (findings.method_paragraph(), findings.selection_sentence()):
        assert markdown in summary
        assert html.escape(plain_text(markdown)) in page


def test_benchmark_page_shows_the_crack_model_band_when_there_is_one():
    from test_crack_models import MODELS, _tables

    from gearlib.ml.crack_models import crack_model_band

    metrics, pods = _tables({"a": 12.0, "b": 6.0, "c": 2.0})
    band = crack_model_band(metrics, pods, 0.01, ("fm4", "dte"), MODELS, {v: "a" for v in MODELS}, 0.3)
    detection = {**synthetic_detection(), "crack_models": band}
    rep = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"], "mean": [0.5]}), synthetic_confusion(),
                           detection)
    assert "The crack model" in rep.render() and len(rep.tables["crack_models"]) == len(band)
    none = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"], "mean": [0.5]}), synthetic_confusion(),
                            {**synthetic_detection(), "crack_models": band.iloc[:0]})
    assert "crack_models" not in none.tables


def test_benchmark_page_shows_the_fault_types_last_and_says_when_there_are_none(tmp_path):
    from test_fault_types import small_fault_benchmark

    tables = small_fault_benchmark()[1]
    faults = {name: tables[name] for name in FAULT_INPUTS}
    rep = benchmark_report(synthetic_scores(), pd.DataFrame({"task": ["x"]}), synthetic_confusion(),
                           synthetic_detection(), faults=faults)
    page = rep.render()
    check_page(page, BENCHMARK_FIGURES + FAULT_FIGURES, BENCHMARK_TABLES + FAULT_TABLES + ("fault_severity",))
    assert page.index("<h2>Fault types</h2>") > page.index('id="table-leakage"')
    verdicts = rep.tables["fault_detection"].set_index(["fault"])
    assert verdicts.loc["missing_tooth", "a90"] == "one severity: no POD fit"
    assert set(rep.tables["fault_classifiers"]["protocol"]) == {"leave_one_specimen_out", "leave_one_load_out"}
    # without tooth faults (the tables the benchmark writes then): the same figure (the workflow declares
    # it), saying so, and no fault tables
    p = write_tiny_inputs(tmp_path)
    empty = {name: write_parquet(fault_types.table(name), tmp_path / f"{name}.parquet") for name in FAULT_INPUTS}
    out = write_benchmark_report(tmp_path / "benchmark.html", p["scores"], p["summary"], p["confusion"], p["detection"],
                                 figure_dir=tmp_path / "figures", fault_paths=empty)
    page = out.read_text(encoding="utf-8")
    check_page(page, BENCHMARK_FIGURES + FAULT_FIGURES, BENCHMARK_TABLES)
    assert not any(f'id="table-{name}"' in page for name in (*FAULT_TABLES, "fault_severity"))
    assert "no tooth faults besides the pitch crack" in page
    assert (tmp_path / "figures" / "fault_confusion.png").is_file()
