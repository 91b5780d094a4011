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
by the healthy and cracked runs), ``clip=True`` holds the samples at the rails, as a converter
does, and the caller counts them (:func:`overrange`), so the clipping is published, not hidden.
"""

from __future__ import annotations

import numpy as np

from gearlib.core.parameters import ParameterError, check_integer, check_range


def lsb(bits: int, full_scale: float) -> float:
    """Quantisation step 2 R / 2^b [unit of the channel] of a ``bits``-bit converter of span +-``full_scale``."""
    b = check_integer("bits", bits, 2, 32)
    r = check_range("full_scale", full_scale, 0.0, low_open=True, unit="(unit of the channel)")
    return 2.0 * r / 2.0**b


def overrange(x, bits: int, full_scale: float) -> np.ndarray:
    """Where the samples ``x`` lie beyond the levels of a ``bits``-bit converter of span +-``full_scale``
    (boolean, one per sample): those :func:`quantise` refuses or clips."""
    step = lsb(bits, full_scale)
    codes = np.round(np.asarray(x, dtype=float) / step)
    return (codes < -(2.0 ** (bits - 1))) | (codes > 2.0 ** (bits - 1) - 1)


def quantise(x, bits: int, full_scale: float, name: str = "signal", clip: bool = False) -> np.ndarray:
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
    clip : bool
        Hold a sample beyond the span at the nearest level (module doc: when), instead of refusing it.

    Returns
    -------
    ndarray
        k LSB with k the nearest integer to x / LSB, in [-2^(b-1), 2^(b-1) - 1] (float64).

    Raises
    ------
    ParameterError
        If any sample lies outside the converter's span and ``clip`` is false (module doc: why).
    """
    step = lsb(bits, full_scale)
    arr = np.asarray(x, dtype=float)
    codes = np.round(arr / step)
    low, high = -(2.0 ** (bits - 1)), 2.0 ** (bits - 1) - 1
    clipped = int(np.count_nonzero((codes < low) | (codes > high)))
    if clipped and not clip:
        raise ParameterError(
            f"{name}: {clipped} of {arr.size} samples (peak {np.max(np.abs(arr)):.6g}) lie outside the ADC "
            f"range +-{full_scale:g}; allowed: |x| <= {full_scale:g} (raise sensor.adc.range.{name}, or "
            "set sensor.adc.overrange: clip)")
    return np.clip(codes, low, high) * step
