"""Records of many revolutions: integrated once over the response's period and repeated, where that is exact.

At constant speed the excitation (mesh stiffness, static transmission error) repeats every
``table_revolutions`` pinion revolutions (the hunting period lcm(z1, z2) / z1 with errors on both
gears, one revolution with errors on the pinion only), and the damped system settles onto a
response of that period once the transient has died away. A record of hundreds of revolutions
is then one period repeated. :func:`simulate_record` integrates the published windows' span
(at least one period and one revolution more), checks that the last revolution repeats the
one a period before it on every channel to ``periodic_rtol`` of the channel's standard
deviation, and records how to extend it (:func:`full_record`). A run that fails the check, or
whose period is not a whole number of output samples, is integrated over the whole record, and
its metadata says why. The engine looks the mesh up at each step's phase in the period
(:func:`gearlib.dynamics.step.table_period_steps`), so the repeat is exact to rounding.

Sensor noise is added to the whole extended record afterwards (:mod:`gearlib.signals.noise`):
every sample gets a fresh draw.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
import pandas as pd

from gearlib.core.parameters import check_range

#: Revolutions compared by the periodicity check: the last one against the one a period before.
CHECK_REVOLUTIONS = 1


def period_samples(table_revolutions: int, speed_rpm: float, fs_hz: float) -> int:
    """Output samples in ``table_revolutions`` pinion revolutions, or 0 if not a whole number (to 1e-9)."""
    samples = table_revolutions * 60.0 * fs_hz / speed_rpm
    whole = round(samples)
    return int(whole) if abs(samples - whole) <= 1e-9 * samples else 0


def periodicity_error(signals: pd.DataFrame, period: int, check: int) -> dict[str, float]:
    """Per channel, max |x[n] - x[n - period]| over the last ``check`` samples, over the channel's
    standard deviation (0 for a constant channel that repeats) [1]."""
    out = {}
    for column in signals.columns.drop("time_s"):
        x = signals[column].to_numpy()
        diff = float(np.max(np.abs(x[-check:] - x[-check - period:-period])))
        scale = float(np.std(x))
        out[column] = diff / scale if scale > 0.0 else (0.0 if diff == 0.0 else math.inf)
    return out


def simulate_record(simulate: Callable[[float], pd.DataFrame], table_revolutions: int, speed_rpm: float,
                    fs_hz: float, record_s: float, integrate_s: float,
                    periodic_rtol: float) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Integrate a record of ``record_s`` [s], by repeating its period where that is exact.

    Parameters
    ----------
    simulate : callable
        ``simulate(duration_s)``: the run's signals over ``duration_s`` [s] after its transient
        (:func:`gearlib.dynamics.simulate.simulate` with everything else fixed).
    table_revolutions : int
        Pinion revolutions of the excitation's period.
    speed_rpm, fs_hz : float
        Pinion speed [rpm] and sampling rate [Hz].
    record_s : float
        The record's length after the transient [s].
    integrate_s : float
        What must be integrated in any case [s] (the published windows' span): the signals file
        holds at least this.
    periodic_rtol : float
        Largest periodicity error (:func:`periodicity_error`) accepted for the repeat [1].

    Returns
    -------
    signals : DataFrame
        The integrated samples (a prefix of the record when repeated, the whole record otherwise).
    record : dict
        ``method`` (``periodic`` or ``full``), ``record_samples``, ``period_samples``,
        ``periodic_rtol``, ``periodicity_error`` per channel (when checked) and, for ``full``, the
        ``reason``: what :func:`full_record` needs.
    """
    rtol = check_range("simulation.periodic_rtol", periodic_rtol, 0.0, 1.0, low_open=True)
    n_record = round(record_s * fs_hz)
    period = period_samples(table_revolutions, speed_rpm, fs_hz)
    check = round(CHECK_REVOLUTIONS * 60.0 * fs_hz / speed_rpm)
    needed = max(round(integrate_s * fs_hz), period + check)
    base = {"record_samples": int(n_record), "period_samples": int(period), "periodic_rtol": rtol}
    if period == 0:
        reason = (f"the period ({table_revolutions} revolution(s) at {speed_rpm:g} rpm) is not a whole number of "
                  f"samples at {fs_hz:g} Hz")
    elif needed >= n_record:
        reason = "the record is not longer than its period and the check"
    else:
        signals = simulate(needed / fs_hz)
        error = periodicity_error(signals, period, check)
        if max(error.values()) <= rtol:
            return signals, {"method": "periodic", **base, "periodicity_error": error}
        worst = max(error, key=error.get)
        reason = (f"not periodic to periodic_rtol = {rtol:g}: {worst} repeats to {error[worst]:.3g} of its "
                  "standard deviation (a transient too short, or a response of another period)")
    return simulate(n_record / fs_hz), {"method": "full", **base, "reason": reason}


def full_record(signals: pd.DataFrame, record: dict[str, Any], fs_hz: float) -> pd.DataFrame:
    """The whole record from a signals file's samples and its ``record`` metadata (:func:`simulate_record`).

    A ``periodic`` record repeats its last integrated period up to ``record_samples``; ``time_s``
    runs on at 1 / ``fs_hz``. A ``full`` record is returned as it is.
    """
    n_record, have = int(record["record_samples"]), len(signals)
    if record["method"] == "full" or have >= n_record:
        return signals.iloc[:n_record].reset_index(drop=True)
    period = int(record["period_samples"])
    start = have - period
    index = np.arange(n_record)
    index = np.where(index < have, index, start + (index - start) % period)
    out = signals.iloc[index].reset_index(drop=True)
    out["time_s"] = (round(signals["time_s"].iloc[0] * fs_hz) + np.arange(n_record)) / fs_hz
    return out
