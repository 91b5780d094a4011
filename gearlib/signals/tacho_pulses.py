"""Pulse times of a sampled once-per-revolution tacho channel (the probe: `gearlib.sensors.tachometer`).

:func:`pulse_times_s`: the instants where the sampled voltage rises through ``THRESHOLD_V``
= V/2, each between its two samples by linear interpolation (the edge is symmetric about that
level, so the interpolation's error is of third order in the sample spacing).
"""

from __future__ import annotations

import numpy as np

from gearlib.core.parameters import ParameterError, check_range
from gearlib.sensors.tachometer import PULSE_HIGH_V
from gearlib.signals.indices import as_signal

#: Trigger level of the pulse-time estimate [V]: half the pulse height, the edges' midpoint.
THRESHOLD_V = PULSE_HIGH_V / 2


def pulse_times_s(tacho_V, fs_hz: float, start_time_s: float = 0.0) -> np.ndarray:
    """Instants [s] where a sampled tacho signal rises through :data:`THRESHOLD_V`.

    Parameters
    ----------
    tacho_V : array_like
        The tacho channel [V], sampled uniformly.
    fs_hz : float
        Sampling rate [Hz].
    start_time_s : float
        Time of the first sample [s].

    Returns
    -------
    ndarray
        The rising crossings, linearly interpolated between the two samples that bracket each.

    Raises
    ------
    ParameterError
        If the signal holds no rising crossing.
    """
    v = as_signal(tacho_V, "tacho_V")
    fs = check_range("fs_hz", fs_hz, 0.0, low_open=True, unit="Hz")
    i = np.flatnonzero((v[:-1] < THRESHOLD_V) & (v[1:] >= THRESHOLD_V))
    if i.size == 0:
        raise ParameterError(f"the tacho signal never rises through {THRESHOLD_V:g} V: no pulse to time")
    frac = (THRESHOLD_V - v[i]) / (v[i + 1] - v[i])
    return start_time_s + (i + frac) / fs
