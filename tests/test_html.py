"""Tests of gearlib.report.html: the page skeleton escapes its text and boxes each table, a page is
written atomically with its figures, and the same inputs give the same bytes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearlib import __version__
from gearlib.report.dataset_page import DATASET_FIGURES, dataset_report
from gearlib.report.html import HtmlReport, format_cell, plain_text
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


def test_page_skeleton_escapes_the_text_and_boxes_each_table():
    rep = HtmlReport("a <b> & 'c'")
    rep.heading("x < y")
    rep.paragraph("1 & 2", note=True)
    rep.table("t", pd.DataFrame({"v": [0.123456, np.inf], "s": ["<i>", None]}), "caption & more")
    rep.table("folded", pd.DataFrame({"v": [1]}), "folded one", collapsed=True)
    page = rep.render()
    assert page.startswith('<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
                           "<title>a &lt;b&gt; &amp; &#39;c&#39;</title><style>")
    assert "<h1>a &lt;b&gt; &amp; &#39;c&#39;</h1>\n<h2>x &lt; y</h2>\n" in page
    assert '<p class="note">1 &amp; 2</p>' in page
    assert page.endswith(f"\n<footer>gearlib {__version__}</footer></body></html>\n")
    # every table in a box that scrolls sideways, the folded one inside its <details>
    assert '<div class="table-scroll"><table id="table-t" class="dataframe"><caption>caption &amp; more</caption>' in page
    assert '<details><summary>folded one (1 rows)</summary><div class="table-scroll"><table id="table-folded"' in page
    assert page.count('<div class="table-scroll">') == 2
    assert ".table-scroll{overflow-x:auto" in page
    # cells: four significant digits, the text escaped, missing values as a dash
    assert "<td>0.1235</td>" in page and "<td>inf</td>" in page
    assert "<td>&lt;i&gt;</td>" in page and "<td>—</td>" in page


def test_format_cell():
    assert format_cell(3.14159265) == "3.142"
    assert format_cell(np.float32(2.5e-7), 6) == "2.5e-07"
    assert format_cell(float("nan")) == "nan"
    assert format_cell(7) == "7" and format_cell("x") == "x"


def test_plain_text_drops_markdown_marks_but_not_a_starred_name():
    md = "The *training* runs of `dte`:\n- NA4*, NB4* and T²\n- one more"
    assert plain_text(md) == "The training runs of dte: NA4*, NB4* and T² one more"
