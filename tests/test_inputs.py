"""The benchmark's input tables: one row per window, values in the right cells, refusals; and the
synthetic long tables the benchmark's tests share."""

import itertools

import numpy as np
import pandas as pd
import pytest

from gearlib.core.noise_levels import snr_label
from gearlib.core.parameters import ParameterError
from gearlib.ml import inputs

FEATURES = ("kurtosis", "peak_factor", "rms", "fm4", "na4", "residual_variance")
POSITIVE = ("na4", "residual_variance")  # exp() of the synthetic value
CHANNELS = ("acc_y1", "acc_y2", "dte")
FS_HZ = 4000.0


def synthetic(depths=(0.0, 0.5, 1.1), torques=(20.0, 60.0), speeds=(1000.0, 1500.0), specimens=3,
              windows=3, snrs=(30.0, 10.0), effect=2.0, seed=0, raw=False, effect_channel=0, variant="realistic",
              faults=None, fingerprint=1.0):
    """A long features table (and raw windows) like data/dataset's, with a known structure.

    Each run gets a random offset per (channel, feature) of std ``fingerprint`` (1 by default: specimen
    scatter), each window a jitter of std 0.2, and the features of channel ``effect_channel`` (the
    first by default) shift by ``effect * q``; the draws do not depend on the effect. Raw windows carry a mesh-order (36) sine modulated at order 1 with depth q.

    ``faults`` (fault type -> (severities, unit, channel or None, effect per unit severity)) adds, after
    the pitch-crack runs (whose draws it leaves alone), the runs of tooth faults at every grid point:
    crack depth 0, the fault's features of ``channel`` shifted by ``effect * severity`` (None: no
    signature at all), and the table gets the dataset's ``fault``, ``severity`` and ``severity_unit``.
    """
    rng = np.random.default_rng(seed)
    rows, wrows = [], []
    cases = [("healthy" if q == 0 else "pitch_crack", q, "" if q == 0 else "mm", q, effect_channel, effect)
             for q in depths]
    cases += [(f, s, unit, 0.0, channel, size) for f, (values, unit, channel, size) in (faults or {}).items()
              for s in values]
    for (fault, s, unit, q, channel, size), T, n, r in itertools.product(cases, torques, speeds, range(specimens)):
        run = f"q{q}-T{T}-n{n}-r{r}" if fault in ("healthy", "pitch_crack") else f"{fault}_{s}{unit}-T{T}-n{n}-r{r}"
        offset = fingerprint * rng.normal(0.0, 1.0, (len(CHANNELS), len(FEATURES)))
        shift = (size * s * (np.arange(len(CHANNELS)) == channel)[:, None] if channel is not None
                 else np.zeros((len(CHANNELS), 1)))
        tags = {"fault": fault, "severity": float(s), "severity_unit": unit} if faults is not None else {}
        for w in range(windows):
            jitter = rng.normal(0.0, 0.2, (len(CHANNELS), len(FEATURES)))
            for snr in snrs:
                noise = rng.normal(0.0, 10 ** (-snr / 20), jitter.shape)
                values = offset + jitter + noise + shift
                for c, ch in enumerate(CHANNELS):
                    keys = dict(run_id=run, window_id=w, variant=variant, crack_depth_mm=q, input_torque_Nm=T,
                                speed_rpm=n, specimen=r, noise_level=snr_label(snr), channel=ch,
                                label=int(fault != "healthy"), **tags)
                    feats = {f: (np.exp(v) if f in POSITIVE else v) for f, v in zip(FEATURES, values[c])}
                    rows.append({**keys, **feats})
                    if raw:
                        t = np.arange(int(round(FS_HZ * 60.0 / n))) / FS_HZ
                        f_s = n / 60.0
                        x = np.sin(2 * np.pi * 36 * f_s * t) * (1 + 0.3 * q * np.cos(2 * np.pi * f_s * t))
                        x = x + rng.normal(0.0, 10 ** (-snr / 20), t.size)
                        wrows.append({**keys, "fs_hz": FS_HZ, "samples": x.astype(np.float32)})
    return pd.DataFrame(rows), (pd.DataFrame(wrows) if raw else None)


@pytest.fixture(scope="module")
def tables():
    long, windows = synthetic(raw=True)
    return long, windows, inputs.wide_table(long, FEATURES)


def test_wide_table_layout(tables):
    long, _, wide = tables
    n_windows = long.groupby(["noise_level", "run_id", "window_id"]).ngroups
    assert wide.X.shape == (n_windows, len(CHANNELS) * len(FEATURES))
    assert list(wide.X.columns[:2]) == ["acc_y1__kurtosis", "acc_y1__peak_factor"]
    assert wide.channels == CHANNELS
    # Values land in the right cell.
    row = wide.meta.iloc[5]
    src = long[(long.run_id == row.run_id) & (long.window_id == row.window_id) & (long.noise_level == row.noise_level)
               & (long.channel == "dte")]
    assert wide.X.loc[5, "dte__fm4"] == src["fm4"].item()
    meta, X = wide.block("SNR 10 dB", "acc_y2")
    assert list(X.columns) == [f"acc_y2__{f}" for f in FEATURES] and (meta["noise_level"] == "SNR 10 dB").all()
    with pytest.raises(ParameterError, match="no rows at noise level 10.0"):
        wide.block(10.0, "acc_y2")  # a number is not a label: refused, not an empty block
    with pytest.raises(ParameterError, match="lacks a channel"):
        inputs.wide_table(long.drop(index=3), FEATURES)
    one_run = long["run_id"] == long["run_id"].iloc[0]
    with pytest.raises(ParameterError, match="lacks a channel"):  # a whole channel of one run missing
        inputs.wide_table(long[~(one_run & (long["channel"] == "dte"))], FEATURES)
    with pytest.raises(ParameterError, match="channel set"):
        wide.block("SNR 10 dB", "acc_y9")
