"""Spectrum tables: the mesh lines and their shaft-order sidebands per crack depth, and the strong
lines that are not mesh harmonics (with the harmonic each would fold from by aliasing).

Both read one-sided amplitude spectra (columns ``frequency_Hz`` and ``amplitude``, e.g. from
`gearlib.signals.spectrum.amplitude_spectrum`) with the line and sideband readers of
`gearlib.signals.spectrum`.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd
from scipy.signal import find_peaks

from gearlib.signals.spectrum import (line_amplitudes, mesh_frequency_hz, sideband_amplitudes,
                                      sideband_energy_ratio)


def sideband_table(spectra: Mapping[float, pd.DataFrame], speed_rpm: float, teeth_pinion: int,
                   harmonics: int = 4) -> pd.DataFrame:
    """Mesh lines and their shaft-order sidebands, per crack depth and mesh harmonic.

    Read off each spectrum with `gearlib.signals.spectrum` (six sidebands each side, SER of Hanna et
    al.): the line amplitude at h f_m, the sum of the sideband amplitudes h f_m ± k f_s and the
    sideband energy ratio, all in the spectrum's unit except SER [-].
    """
    rows = []
    f_m = mesh_frequency_hz(speed_rpm, teeth_pinion)
    for q in sorted(spectra):
        f = spectra[q]["frequency_Hz"].to_numpy()
        a = spectra[q]["amplitude"].to_numpy()
        for h in range(1, harmonics + 1):
            _, side = sideband_amplitudes(f, a, speed_rpm, teeth_pinion, h)
            rows.append({"crack_depth_mm": q, "harmonic": h, "frequency_Hz": h * f_m,
                         "mesh_line": float(line_amplitudes(f, a, h * f_m)[0]),
                         "sideband_sum": float(side.sum()),
                         "ser": sideband_energy_ratio(f, a, speed_rpm, teeth_pinion, h)})
    return pd.DataFrame(rows)


def non_mesh_lines(spectrum: pd.DataFrame, mesh_frequency_hz: float, fs_hz: float,
                   rel: float = 0.01) -> pd.DataFrame:
    """Strong spectral lines that are not mesh harmonics, and the harmonic each would fold from.

    A line counts if it is a local maximum above ``rel`` times the largest line and lies more
    than two bins from every h f_m. A mesh harmonic h f_m above the Nyquist frequency fs/2
    appears, if the signal was sampled without an anti-alias filter, at |h f_m - k fs|; the
    smallest such h within two bins is reported (0 if none).

    Returns
    -------
    DataFrame
        ``frequency_Hz``, ``amplitude`` and ``folded_harmonic``.
    """
    f = spectrum["frequency_Hz"].to_numpy()
    a = spectrum["amplitude"].to_numpy()
    df = f[1] - f[0]
    peaks, _ = find_peaks(a, height=rel * a[1:].max())
    rows = []
    for i in peaks:
        h_near = round(f[i] / mesh_frequency_hz)
        if h_near >= 1 and abs(f[i] - h_near * mesh_frequency_hz) <= 2 * df:
            continue
        folded = 0
        for h in range(1, 4 * int(fs_hz / mesh_frequency_hz) + 1):
            f_h = h * mesh_frequency_hz
            if f_h > fs_hz / 2 and abs(abs(f_h - round(f_h / fs_hz) * fs_hz) - f[i]) <= 2 * df:
                folded = h
                break
        rows.append({"frequency_Hz": f[i], "amplitude": a[i], "folded_harmonic": folded})
    return pd.DataFrame(rows, columns=["frequency_Hz", "amplitude", "folded_harmonic"])
