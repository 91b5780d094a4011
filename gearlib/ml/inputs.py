"""The benchmark's input tables: the dataset's long tables pivoted to one row per window.

Inputs are wide tables, one row per (noise level, run, window): the condition indicators of a
channel set (one channel, or all channels) as columns named ``<channel>__<feature>``, or, for the
spectrum model, the log amplitude spectrum of each channel's raw window at integer shaft orders
(``<channel>__order_<k>``, :func:`gearlib.signals.spectrum.order_spectrum`). Windows hold whole
pinion revolutions (a tacho window a few samples more), so shaft order k falls on an exact FFT bin
(or the bin nearest it) whatever the speed: the same column means the same physical line (mesh
order z1, its sidebands z1 ± k) in every row.

Every row carries its fault (:data:`FAULT_COLUMNS`): a table of the pitch crack only, made before
the dataset had tooth faults, gets them from its crack depth (:func:`fault_columns`), and
:func:`pitch_crack_rows` selects the healthy and pitch-crack rows the crack-depth benchmark runs on.
Every row carries its speed profile too (:data:`PROFILE_COLUMN`): ``constant`` at the constant-speed
grid points, else the name of a speed-profile point; :func:`constant_rows` selects the former (all
rows of a table made before the profiles), what the benchmark runs on but the cross-speed protocol
(:mod:`gearlib.ml.speed_shift`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pandas as pd
from scipy.signal import resample

from gearlib.core.noise_levels import clean_first
from gearlib.core.parameters import ParameterError
from gearlib.physics.faults import HEALTHY, PITCH_CRACK, run_fault
from gearlib.signals.spectrum import order_spectrum

KEYS = ("noise_level", "run_id", "window_id")
META_COLUMNS = ("run_id", "window_id", "noise_level", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "specimen")
FAULT_COLUMNS = ("fault", "severity", "severity_unit")
"""A row's fault type (:data:`gearlib.physics.faults.FAULT_CLASSES`), its severity in its unit
(0 healthy; the crack depth q [mm] of the pitch crack) and that unit."""
PITCH_CRACK_FAULTS = (HEALTHY, PITCH_CRACK)
"""The faults of the crack-depth benchmark (and of every table made before the tooth faults)."""
PROFILE_COLUMN = "profile"
"""The column naming a row's speed profile: :data:`CONSTANT` or a profile point's name."""
CONSTANT = "constant"
"""The profile of the constant-speed grid points (and of every row of a table without :data:`PROFILE_COLUMN`)."""
#: Operating-condition columns appended to the feature matrix for the baseline step, which drops them.
CONDITION_COLUMNS = ("speed_rpm", "input_torque_Nm")


@dataclass(frozen=True)
class WideTable:
    """Rows = (noise_level, run_id, window_id) sorted; ``X`` columns ``<channel>__<name>``.

    Every noise level holds the same (run, window) keys in the same order, so positional fold
    indices computed at one level apply to every level.
    """

    meta: pd.DataFrame
    X: pd.DataFrame
    channels: tuple[str, ...]
    with_conditions: bool = False

    def levels(self) -> list[str]:
        """Noise levels (labels), the cleanest first."""
        return clean_first(self.meta["noise_level"])

    def of_faults(self, faults) -> "WideTable":
        """The rows of runs of ``faults`` (a fault is a run's, so every level keeps the same rows)."""
        return self._rows(self.meta["fault"].isin(list(faults)).to_numpy())

    def at_levels(self, levels) -> "WideTable":
        """The rows of noise levels ``levels``."""
        return self._rows(self.meta["noise_level"].isin(list(levels)).to_numpy())

    def _rows(self, rows: np.ndarray) -> "WideTable":
        return WideTable(self.meta.loc[rows].reset_index(drop=True), self.X.loc[rows].reset_index(drop=True),
                         self.channels, self.with_conditions)

    def block(self, noise_level: str, channel_set: str) -> tuple[pd.DataFrame, pd.DataFrame]:
        """Meta and feature columns of one noise level and channel set (``"all"`` or a channel).

        A table made ``with_conditions`` gets :data:`CONDITION_COLUMNS` appended (for
        :class:`gearlib.ml.models.TrainingBaseline`).
        """
        rows = self.meta["noise_level"].to_numpy() == noise_level
        if not rows.any():
            raise ParameterError(f"benchmark input has no rows at noise level {noise_level!r}; it has {self.levels()}")
        if channel_set == "all":
            cols = list(self.X.columns)
        elif channel_set in self.channels:
            cols = [c for c in self.X.columns if c.split("__", 1)[0] == channel_set]
        else:
            raise ParameterError(f"benchmark channel set {channel_set!r} is not 'all' or one of {self.channels}")
        meta = self.meta.loc[rows].reset_index(drop=True)
        X = self.X.loc[rows, cols].reset_index(drop=True)
        if self.with_conditions:
            X = pd.concat([X, meta[list(CONDITION_COLUMNS)]], axis=1)
        return meta, X


def fault_columns(table: pd.DataFrame) -> pd.DataFrame:
    """:data:`FAULT_COLUMNS` of every row of ``table``: its own, or for a table without them (of the
    pitch crack only) from ``crack_depth_mm`` [mm]: healthy at 0 (severity 0, no unit), else the pitch
    crack of severity q [mm]."""
    if "fault" in table.columns:
        return table[list(FAULT_COLUMNS)]
    depth = table["crack_depth_mm"].astype(float)
    of_depth = {q: run_fault(q) for q in pd.unique(depth)}  # the rule a run's metadata carries
    return pd.DataFrame({c: depth.map(lambda q: of_depth[q][c]) for c in FAULT_COLUMNS}, index=table.index)


def pitch_crack_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The healthy and pitch-crack rows of a dataset table (all of a table without a ``fault``
    column), in their order: what the crack-depth benchmark runs on."""
    if "fault" not in table.columns:
        return table
    return table[table["fault"].isin(PITCH_CRACK_FAULTS).to_numpy()]


def constant_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The constant-speed rows of a dataset table (all of a table without a ``profile`` column), in
    their order: what every benchmark but the cross-speed protocol runs on."""
    if PROFILE_COLUMN not in table.columns:
        return table
    return table[(table[PROFILE_COLUMN] == CONSTANT).to_numpy()]


def other_faults(table: pd.DataFrame) -> list[str]:
    """The faults of ``table`` besides healthy and the pitch crack, in order of appearance."""
    return [f for f in pd.unique(fault_columns(table)["fault"]) if f not in PITCH_CRACK_FAULTS]


def wide_table(long: pd.DataFrame, value_columns: Sequence[str], with_conditions: bool = False) -> WideTable:
    """Pivot a long table (one row per window, channel, noise level) to one row per window.

    Parameters
    ----------
    long : DataFrame
        Columns :data:`META_COLUMNS`, ``channel`` and ``value_columns``, every window with the
        same channels (one dataset variant: variants may differ in their sensor channels), and
        :data:`FAULT_COLUMNS` where the table has them.
    value_columns : sequence of str
        Per-channel values to spread into ``<channel>__<value>`` columns.
    with_conditions : bool
        Append the operating condition to every block (see :meth:`WideTable.block`).

    Returns
    -------
    WideTable
        ``meta`` holds :data:`META_COLUMNS` and :data:`FAULT_COLUMNS` (:func:`fault_columns`).
    """
    missing = [c for c in (*META_COLUMNS, "channel", *value_columns) if c not in long.columns]
    if missing:
        raise ParameterError(f"benchmark input lacks columns {missing}")
    channels = tuple(pd.unique(long["channel"]))
    indexed = long.set_index([*KEYS, "channel"])
    if indexed.index.has_duplicates:
        raise ParameterError("benchmark input has duplicate (noise_level, run_id, window_id, channel) rows")
    wide = indexed[list(value_columns)].unstack("channel")
    wide = wide.reindex(columns=pd.MultiIndex.from_product([list(value_columns), list(channels)]))
    if wide.isna().to_numpy().any():
        raise ParameterError("benchmark input: some window lacks a channel or holds NaN values")
    wide.columns = [f"{ch}__{name}" for name, ch in wide.columns]
    wide = wide[[f"{ch}__{name}" for ch in channels for name in value_columns]].sort_index()
    carried = [c for c in (*META_COLUMNS, *FAULT_COLUMNS) if c not in KEYS and c in long.columns]
    meta = long.groupby(list(KEYS), sort=True)[carried].first().loc[wide.index].reset_index()
    if "fault" not in meta.columns:
        meta = pd.concat([meta, fault_columns(meta)], axis=1)
    keys_per_level = [g[["run_id", "window_id"]].to_numpy().tolist() for _, g in meta.groupby("noise_level", sort=True)]
    if any(k != keys_per_level[0] for k in keys_per_level[1:]):
        raise ParameterError("benchmark input: noise levels do not all hold the same (run, window) rows")
    return WideTable(meta=meta, X=wide.reset_index(drop=True), channels=channels, with_conditions=with_conditions)


def spectrum_long_table(windows: pd.DataFrame, n_orders: int) -> pd.DataFrame:
    """Order spectra of every raw window, as a long table for :func:`wide_table`.

    ``windows`` has :data:`META_COLUMNS`, ``channel``, ``fs_hz`` and ``samples`` (one array per
    row); each spectrum is :func:`gearlib.signals.spectrum.order_spectrum`.
    """
    names = [f"order_{k}" for k in range(1, n_orders + 1)]
    spectra = np.vstack([
        order_spectrum(np.asarray(s), fs, v, n_orders)
        for s, fs, v in zip(windows["samples"], windows["fs_hz"], windows["speed_rpm"])
    ])
    out = windows[_carried(windows)].reset_index(drop=True)
    return pd.concat([out, pd.DataFrame(spectra, columns=names)], axis=1)


def resampled_long_table(windows: pd.DataFrame, n_samples: int | None = None) -> tuple[pd.DataFrame, list[str]]:
    """Every raw window resampled to ``n_samples``, as a long table for :func:`wide_table`.

    Windows hold a whole number of pinion revolutions, the same at every speed, so one length
    is one number of samples per revolution: the windows in the angle domain. The resampling is
    Fourier (``scipy.signal.resample``), exact for a window of whole revolutions of a
    band-limited signal; shortening a window drops its orders above the new Nyquist order.

    Parameters
    ----------
    windows : DataFrame
        :data:`META_COLUMNS`, ``channel`` and ``samples`` (one array per row).
    n_samples : int, optional
        Samples of every window; default the shortest window's length (nothing is upsampled
        then; the fastest speed keeps every sample).

    Returns
    -------
    long : DataFrame
        :data:`META_COLUMNS`, ``channel`` and ``s_0 .. s_<n_samples - 1>``.
    names : list of str
        The sample columns.
    """
    lengths = windows["samples"].map(len)
    n = int(lengths.min()) if n_samples is None else int(n_samples)
    names = [f"s_{k}" for k in range(n)]
    samples = np.vstack([np.asarray(s, dtype=float) if len(s) == n else resample(np.asarray(s, dtype=float), n)
                         for s in windows["samples"]])
    out = windows[_carried(windows)].reset_index(drop=True)
    return pd.concat([out, pd.DataFrame(samples, columns=names)], axis=1), names


def _carried(windows: pd.DataFrame) -> list[str]:
    """The columns of a raw-window table its long tables keep: :data:`META_COLUMNS`, ``channel`` and
    :data:`FAULT_COLUMNS` where it has them."""
    return [*META_COLUMNS, "channel", *(c for c in FAULT_COLUMNS if c in windows.columns)]
