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
              windows=3, snrs=(30.0, 10.0), effect=2.0, seed=0, raw=False, effect_channel=0, variant="realistic"):
    """A long features table (and raw windows) like data/dataset's, with a known structure.

    Each run gets a random offset per (channel, feature) of std 1 (its "fingerprint": specimen
    scatter), each window a jitter of std 0.2, and the features of channel ``effect_channel`` (the
    first by default) shift by ``effect * q``; the draws do not depend on the effect. Raw windows carry a mesh-order (36) sine modulated at order 1 with depth q.
    """
    rng = np.random.default_rng(seed)
    rows, wrows = [], []
    for q, T, n, r in itertools.product(depths, torques, speeds, range(specimens)):
        run = f"q{q}-T{T}-n{n}-r{r}"
        fingerprint = rng.normal(0.0, 1.0, (len(CHANNELS), len(FEATURES)))
        shift = effect * q * (np.arange(len(CHANNELS)) == effect_channel)[:, None]
        for w in range(windows):
            jitter = rng.normal(0.0, 0.2, (len(CHANNELS), len(FEATURES)))
            for snr in snrs:
                noise = rng.normal(0.0, 10 ** (-snr / 20), jitter.shape)
                values = fingerprint + jitter + noise + shift
                for c, ch in enumerate(CHANNELS):
                    keys = dict(run_id=run, window_id=w, variant=variant, crack_depth_mm=q, input_torque_Nm=T,
                                speed_rpm=n, specimen=r, noise_level=snr_label(snr), channel=ch, label=int(q > 0))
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
