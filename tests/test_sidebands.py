"""Tests of gearlib.signals.sidebands on spectra of known lines: folded harmonics, mesh lines and their sidebands."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gearlib.signals.sidebands import non_mesh_lines, sideband_table


def test_non_mesh_lines_finds_a_folded_harmonic():
    fs, f_m = 20000.0, 600.0
    t = np.arange(4000) / fs  # 0.2 s: 5 Hz bins, every line on a bin
    # mesh harmonics 1 and 2, plus harmonic 33 (19.8 kHz) sampled at 20 kHz: it reads 200 Hz
    x = np.sin(2 * np.pi * f_m * t) + 0.5 * np.sin(2 * np.pi * 2 * f_m * t) \
        + 0.3 * np.sin(2 * np.pi * 33 * f_m * t)
    amp = 2 * np.abs(np.fft.rfft(x)) / len(x)
    spec = pd.DataFrame({"frequency_Hz": np.fft.rfftfreq(len(x), 1 / fs), "amplitude": amp})
    lines = non_mesh_lines(spec, f_m, fs)
    assert lines["frequency_Hz"].tolist() == [200.0]
    assert lines["folded_harmonic"].tolist() == [33]
    assert lines["amplitude"].iloc[0] == pytest.approx(0.3)


def test_sideband_table_reads_lines_and_sidebands_per_depth():
    fs, speed, z1 = 20000.0, 1000.0, 36
    f_s, f_m = speed / 60.0, z1 * speed / 60.0  # 16.67 Hz, 600 Hz
    t = np.arange(4800) / fs  # 0.24 s: four pinion revolutions, every line on a bin
    healthy = np.sin(2 * np.pi * f_m * t)
    cracked = healthy + 0.1 * np.sin(2 * np.pi * (f_m + f_s) * t) + 0.05 * np.sin(2 * np.pi * (f_m - 2 * f_s) * t)
    spectra = {q: pd.DataFrame({"frequency_Hz": np.fft.rfftfreq(t.size, 1 / fs),
                                "amplitude": 2 * np.abs(np.fft.rfft(x)) / t.size})
               for q, x in ((1.1, cracked), (0.0, healthy))}
    table = sideband_table(spectra, speed, z1, harmonics=1)
    assert list(table.columns) == ["crack_depth_mm", "harmonic", "frequency_Hz", "mesh_line", "sideband_sum", "ser"]
    assert table["crack_depth_mm"].tolist() == [0.0, 1.1]  # sorted by depth
    assert table["frequency_Hz"].tolist() == pytest.approx([600.0, 600.0])
    assert table["mesh_line"].tolist() == pytest.approx([1.0, 1.0])
    # two sidebands of 0.1 and 0.05 against a mesh line of 1: SER 0.15; none without the crack
    assert table["sideband_sum"].tolist() == pytest.approx([0.0, 0.15], abs=1e-12)
    assert table["ser"].tolist() == pytest.approx([0.0, 0.15], abs=1e-12)
