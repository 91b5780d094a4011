"""Tests of gearlib.report.figures.common: a figure's PNG bytes are reproducible."""

from __future__ import annotations

from gearlib.report.figures.common import figure_png
from gearlib.report.figures.paper import stiffness_figure
from report_helpers import DEPTHS, Z1, synthetic_single_pair, synthetic_stiffness


def test_figure_png_is_reproducible():
    tables = {q: synthetic_stiffness(q) for q in DEPTHS}
    pairs = {q: synthetic_single_pair(q) for q in DEPTHS}
    a = figure_png(stiffness_figure(tables, pairs, Z1, 0.02))
    b = figure_png(stiffness_figure(tables, pairs, Z1, 0.02))
    assert a[:8] == b"\x89PNG\r\n\x1a\n"
    assert a == b
