"""Analogue-to-digital conversion: quantisation of a recorded channel after the sensor noise.

A b-bit converter with input span [-R, R] (R, ``range`` in the channel's unit) has
2^b levels a step LSB = 2 R / 2^b apart. :func:`quantise` rounds each sample to the nearest
level (a mid-tread quantiser: 0 is a level); for a signal that moves over many levels, as
noise of a standard deviation well above an LSB makes it, the error is uniform over
+-LSB/2 and white, of rms LSB / sqrt(12).

By default clipping is an error, not a count: a clipped sample is a hard nonlinearity that puts
harmonics and impulses into the window, which the condition indicators (kurtosis, FM4, NA4)
read as damage, and a simulated dataset can choose its range. Where a fault's impacts go beyond
any range that still resolves the healthy signal (a missing tooth's strike against a range set
by the healthy and cracked runs), :func:`clipped_quantise` holds the samples at the rails, as a
converter does, and says which it held, so the caller can publish the clipping, not hide it.
"""

from __future__ import annotations

import numpy as np

from gearlib.core.parameters import ParameterError, check_integer, check_range


def lsb(bits: int, full_scale: float) -> float:
    """Quantisation step 2 R / 2^b [unit of the channel] of a ``bits``-bit converter of span +-``full_scale``."""
    b = check_integer("bits", bits, 2, 32)
    r = check_range("full_scale", full_scale, 0.0, low_open=True, unit="(unit of the channel)")
    return 2.0 * r / 2.0**b


def _codes(x, bits: int, full_scale: float):
    """``x`` [unit of the channel] as the nearest integers k of x / LSB, the step LSB, and where k lies
    beyond the converter's levels [-2^(b-1), 2^(b-1) - 1]."""
    step = lsb(bits, full_scale)
    codes = np.round(np.asarray(x, dtype=float) / step)
    return codes, step, (codes < -(2.0 ** (bits - 1))) | (codes > 2.0 ** (bits - 1) - 1)


def quantise(x, bits: int, full_scale: float, name: str = "signal") -> np.ndarray:
    """``x`` rounded to the levels of a ``bits``-bit converter of span [-full_scale, full_scale].

    Parameters
    ----------
    x : array_like
        Samples [unit of the channel].
    bits : int
        Resolution b [bit], 2..32.
    full_scale : float
        Range R of the input span [unit of the channel], > 0.
    name : str
        The channel, for the error message.

    Returns
    -------
    ndarray
        k LSB with k the nearest integer to x / LSB, in [-2^(b-1), 2^(b-1) - 1] (float64).

    Raises
    ------
    ParameterError
        If any sample lies outside the converter's span (module doc: why; :func:`clipped_quantise` clips).
    """
    codes, step, outside = _codes(x, bits, full_scale)
    clipped = int(np.count_nonzero(outside))
    if clipped:
        arr = np.asarray(x, dtype=float)
        raise ParameterError(
            f"{name}: {clipped} of {arr.size} samples (peak {np.max(np.abs(arr)):.6g}) lie outside the ADC "
            f"range +-{full_scale:g}; allowed: |x| <= {full_scale:g} (raise sensor.adc.range.{name}, or "
            "set sensor.adc.overrange: clip)")
    return codes * step


def clipped_quantise(x, bits: int, full_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`quantise` with a sample beyond the span held at the nearest level (module doc: when), as a
    converter does.

    Returns
    -------
    values : ndarray
        The quantised samples (float64).
    clipped : ndarray of bool
        Where a sample was held at a rail.
    """
    codes, step, outside = _codes(x, bits, full_scale)
    return np.clip(codes, -(2.0 ** (bits - 1)), 2.0 ** (bits - 1) - 1) * step, outside
