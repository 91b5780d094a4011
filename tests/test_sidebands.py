"""Tests of gearlib.signals.sidebands on spectra of known lines."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gearlib.signals.sidebands import non_mesh_lines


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
