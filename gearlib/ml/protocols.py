"""Evaluation protocols of the fault-classifier benchmark: how rows are split into train and test.

Every row of a benchmark table is one window of one run (at one noise level). Windows cut from
the same run share that run's physical realisation (its specimen's gear errors and shaft and
bearing scatter, its load, its operating point), so a split that puts windows of one run on
both sides lets a model recognise the *run* rather than the *fault*: its test score then
measures memory, not generalisation. Protocols, all built on scikit-learn splitters:

``group_by_run``
    Stratified group k-fold with the run as the group (``StratifiedGroupKFold``, strata = the
    row's class, its fault and severity: :func:`fault_class`): no run is on both sides and every
    fold sees every crack depth (and every fault's severity) where possible.
``random_window``
    Stratified k-fold over windows, ignoring runs. Leaks by construction; computed only to show
    how much the leak inflates scores.
``leave_one_speed_out``, ``leave_one_load_out``
    ``LeaveOneGroupOut`` with the speed [rpm] or the input torque [N·m] as the group: train on the
    other operating conditions, test on the held-out one.
``leave_one_specimen_out``
    ``LeaveOneGroupOut`` with the specimen (one manufactured gear pair, its whole growth history
    at every crack depth and operating point) as the group: the analogue of a new gearbox. No
    window of the test specimen is in training, and so no feature computed against its
    baseline record (its own healthy record, used only by its own runs) is either.
``train_clean_test_noisy``
    The ``group_by_run`` folds, with the model trained on the cleanest noise level only and tested
    at every noise level (the row selection is done by :mod:`gearlib.ml.classifiers`).

Inner (hyperparameter) splits use :func:`inner_cv`, a shuffled stratified group k-fold by run, so
nested cross-validation never leaks across runs either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from sklearn.model_selection import LeaveOneGroupOut, StratifiedGroupKFold, StratifiedKFold

from gearlib.core.parameters import ParameterError
from gearlib.ml.inputs import fault_columns
from gearlib.physics.faults import FAULT_CLASSES

PROTOCOLS = (
    "group_by_run",
    "random_window",
    "leave_one_speed_out",
    "leave_one_load_out",
    "train_clean_test_noisy",
    "leave_one_specimen_out",
)
"""Names of the outer evaluation protocols."""

#: Column held out by each leave-one-condition-out protocol.
HELD_OUT_COLUMN = {"leave_one_speed_out": "speed_rpm", "leave_one_load_out": "input_torque_Nm",
                   "leave_one_specimen_out": "specimen"}

_REQUIRED = ("run_id", "crack_depth_mm", "speed_rpm", "input_torque_Nm")


@dataclass(frozen=True)
class Split:
    """One outer fold: positional row indices and a description of what was held out."""

    fold: int
    train: np.ndarray
    test: np.ndarray
    held_out: str


def depth_class_um(crack_depth_mm) -> np.ndarray:
    """Crack depth [mm] as an integer class label [µm]: the severity classes and the strata."""
    return np.rint(np.asarray(crack_depth_mm, dtype=float) * 1000.0).astype(np.int64)


def fault_class(meta: pd.DataFrame) -> np.ndarray:
    """The (fault, severity) class of each row as an integer, in the order of the dataset's
    ``label``: healthy, the pitch crack's depths ascending, then the other faults in the order of
    :data:`gearlib.physics.faults.FAULT_CLASSES`, each severity ascending (:func:`gearlib.ml.inputs.fault_columns`
    of a table without a ``fault`` column: the crack depths' order, as :func:`depth_class_um`'s)."""
    faults = fault_columns(meta)
    unknown = sorted(set(faults["fault"]) - set(FAULT_CLASSES))
    if unknown:
        raise ParameterError(f"benchmark table: faults {unknown} are not in the allowed {FAULT_CLASSES}")
    rank = faults["fault"].map(FAULT_CLASSES.index).to_numpy(np.int64)
    pairs = np.column_stack([rank, depth_class_um(faults["severity"])])
    return np.unique(pairs, axis=0, return_inverse=True)[1].ravel()


def outer_splits(meta: pd.DataFrame, protocol: str, n_splits: int = 5, seed: int = 0) -> list[Split]:
    """Outer train/test splits of ``meta``'s rows under ``protocol``.

    Parameters
    ----------
    meta : DataFrame
        One row per sample, with columns ``run_id``, ``crack_depth_mm`` [mm], ``speed_rpm`` [rpm]
        and ``input_torque_Nm`` [N·m] (and ``specimen`` for ``leave_one_specimen_out``), and the
        fault columns where the table has them (strata: :func:`fault_class`).
    protocol : str
        One of :data:`PROTOCOLS`.
    n_splits : int
        Number of folds for the k-fold protocols (ignored by leave-one-out ones).
    seed : int
        Seed of the fold shuffling.

    Returns
    -------
    list of Split
        Folds in a fixed order; indices are positions in ``meta``.
    """
    if protocol not in PROTOCOLS:
        raise ParameterError(f"benchmark protocol must be one of {PROTOCOLS}, got {protocol!r}")
    missing = [c for c in (*_REQUIRED, *([HELD_OUT_COLUMN[protocol]] if protocol in HELD_OUT_COLUMN else []))
               if c not in meta.columns]
    if missing:
        raise ParameterError(f"benchmark table lacks columns {missing}")
    strata = fault_class(meta)
    X = np.zeros((len(meta), 1))
    if protocol in HELD_OUT_COLUMN:
        column = HELD_OUT_COLUMN[protocol]
        groups = meta[column].to_numpy()
        if np.unique(groups).size < 2:
            raise ParameterError(f"protocol {protocol} needs at least 2 values of {column}")
        out = []
        for fold, (train, test) in enumerate(LeaveOneGroupOut().split(X, strata, groups)):
            out.append(Split(fold, train, test, f"{column}={groups[test[0]]:g}"))
        return out
    runs = meta["run_id"].to_numpy()
    n_runs = np.unique(runs).size
    if n_splits < 2 or n_splits > n_runs:
        raise ParameterError(f"benchmark outer_folds must be in [2, {n_runs}] (the number of runs), got {n_splits}")
    if protocol == "random_window":
        splitter = StratifiedKFold(n_splits=n_splits, shuffle=True, random_state=seed)
        pairs = splitter.split(X, strata)
    else:
        splitter = StratifiedGroupKFold(n_splits=n_splits, shuffle=True, random_state=seed)
        pairs = splitter.split(X, strata, runs)
    return [Split(fold, train, test, "") for fold, (train, test) in enumerate(pairs)]


class DepthStratifiedGroupKFold(StratifiedGroupKFold):
    """``StratifiedGroupKFold`` for a crack-depth regression target [mm]: strata = depth in µm."""

    def split(self, X, y=None, groups=None):
        return super().split(X, depth_class_um(y), groups)


def inner_cv(n_splits: int, seed: int, regression: bool = False) -> StratifiedGroupKFold:
    """Group-aware inner splitter for hyperparameter search: stratified group k-fold by run.

    Strata are the class labels, or for the depth regression (``regression=True``) the depth
    itself, so every inner training fold holds every class, healthy runs included (which the
    NA4/NB4 baseline step needs), as far as the runs allow. Pass the training rows' ``run_id``
    as ``groups`` to ``GridSearchCV.fit``.
    """
    if n_splits < 2:
        raise ParameterError(f"benchmark inner_folds must be >= 2, got {n_splits}")
    cls = DepthStratifiedGroupKFold if regression else StratifiedGroupKFold
    return cls(n_splits=n_splits, shuffle=True, random_state=seed)
