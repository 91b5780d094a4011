"""Tests of gearlib.report.dataset_page: the dataset page holds every figure and table and refuses
a feature table without the channel or a column it shows."""

from __future__ import annotations

import pytest

from gearlib.report.dataset_page import DATASET_FIGURES, DATASET_TABLES, dataset_report, write_dataset_report
from report_helpers import check_page, synthetic_features, write_tiny_inputs


def test_dataset_report_holds_every_figure_and_table():
    features = synthetic_features()
    rep = dataset_report(features, {"kurtosis": "1", "rms": "m/s²", "fm4": "1"},
                                ["kurtosis", "rms", "fm4"], "acc_y2")
    page = rep.render()
    check_page(page, DATASET_FIGURES, DATASET_TABLES)
    assert "288 rows: 72 windows from 24 runs" in page


def test_dataset_report_rejects_missing_channel_and_column():
    features = synthetic_features()
    with pytest.raises(ValueError, match="channel 'acc_y9' is not in the feature table"):
        dataset_report(features, {}, ["kurtosis"], "acc_y9")
    with pytest.raises(ValueError, match="no column 'na4'"):
        dataset_report(features, {}, ["na4"], "acc_y2")


def test_dataset_report_from_files(tmp_path):
    p = write_tiny_inputs(tmp_path)
    out = write_dataset_report(tmp_path / "dataset.html", p["features"], "acc_y2",
                                      ["kurtosis", "rms", "fm4"])
    page = out.read_text(encoding="utf-8")
    check_page(page, DATASET_FIGURES, DATASET_TABLES)
