"""Tests of gearlib.report.figures.paper on small synthetic tables shaped like the pipeline's outputs."""

from __future__ import annotations

import numpy as np
import pytest
import pandas as pd

from gearlib.report.figures import paper as figures
from gearlib.report.table3 import PAPER_TABLE3, TABLE3_INDICES
from gearlib.signals.order_tracking import nominal_pulse_times_s, order_spectrum, order_track
from report_helpers import (DEPTHS, SPEED_RPM, Z1, synthetic_signal, synthetic_single_pair, synthetic_spectrum,
                            synthetic_stiffness, synthetic_table3)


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
    fig = figures.table3_figure(synthetic_table3(), PAPER_TABLE3.reset_index(), TABLE3_INDICES)
    assert len(fig.axes) == 10
    lines = {l.get_label(): l for l in fig.axes[0].get_lines() if not l.get_label().startswith("_")}
    assert list(lines) == ["acc_y2", "mesh_force", "paper"]
    # relative to healthy: the paper's kurtosis goes 2.867 -> 3.116
    np.testing.assert_allclose(lines["paper"].get_ydata(), [1.0, 3.065 / 2.867, 3.116 / 2.867])


def test_order_spectrum_figure_reads_the_synthetic_lines_at_their_orders():
    """The synthetic signal's mesh harmonics sin(2 pi h 600 t) / h at 1000 rpm, tracked from the nominal
    pulses: the order panel marks the mesh orders 36, 72, 108 and its curve reads 1 / h there (Hann
    window, two whole revolutions, as the frequency spectrum reads them; measured 2.1e-6 relative, the
    interpolation's)."""
    signal = synthetic_signal(0.0)
    x = signal["acc_y2"].to_numpy()
    record = order_track(x, 20000.0, nominal_pulse_times_s(x.size, 20000.0, SPEED_RPM))
    o, a = order_spectrum(record)
    fig = figures.spectrum_figure({0.0: pd.DataFrame({"order": o, "amplitude": a})}, "acc_y2", Z1, 1.0,
                                  harmonics=3, sidebands=2, orders=True)
    overview = fig.axes[0]
    marks = sorted(l.get_xdata()[0] for l in overview.get_lines()[1:])
    assert marks == pytest.approx([36.0, 72.0, 108.0])
    assert overview.get_xlabel() == "order [cycles per pinion revolution]"
    curve = overview.get_lines()[0]
    for h in (1, 2, 3):
        at = np.argmin(np.abs(curve.get_xdata() - h * Z1))
        assert curve.get_ydata()[at] == pytest.approx(1.0 / h, rel=2e-5)
