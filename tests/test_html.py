"""Tests of gearlib.report.html: a page is written atomically with its figures, and the same inputs
give the same bytes."""

from __future__ import annotations

from gearlib.report.dataset_page import DATASET_FIGURES, dataset_report
from report_helpers import synthetic_features


def test_write_saves_page_and_figures(tmp_path):
    rep = dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2")
    out = rep.write(tmp_path / "r" / "dataset.html", figure_dir=tmp_path / "figs")
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    for name in DATASET_FIGURES:
        assert (tmp_path / "figs" / f"{name}.png").read_bytes() == rep.figures[name]
    assert not list(tmp_path.rglob("*.tmp"))


def test_same_inputs_same_bytes():
    a = dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2").render()
    b = dataset_report(synthetic_features(), {}, ["kurtosis"], "acc_y2").render()
    assert a == b
