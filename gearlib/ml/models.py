"""The benchmark's models: tasks and their targets, the pipelines, their fitting, the detectors' estimators.

Three tasks on the healthy and pitch-crack rows of the labelled dataset (``data/dataset/``):

``detection``
    Healthy against faulty; binary classification.
``severity``
    One class per crack depth (class label = depth in µm); multiclass classification.
``regression``
    Crack depth q [mm]; regression scored by MAE [mm] and R².

and two of the fault-type benchmark (:mod:`gearlib.ml.fault_types`, :data:`FAULT_TASKS`), on rows of
every fault:

``fault_type``
    The fault (class label = its index in :data:`gearlib.physics.faults.FAULT_CLASSES`, 0 healthy);
    multiclass classification.
``fault_severity``
    The severity in its fault's unit, on the rows of one fault and the healthy ones; regression.

Targets are derived from ``crack_depth_mm`` and the fault columns (:func:`gearlib.ml.inputs.fault_columns`),
not from the dataset's ``label`` column, so every task shares one unambiguous definition of
healthy: fault ``healthy``, which is crack depth 0 in a table of the pitch crack only.

Models are scikit-learn pipelines with everything fitted inside them: on the feature table the
first step, :class:`TrainingBaseline`, re-normalises NA4 and NB4 by baseline variances of the
healthy training rows; then come the scaler, PCA and the estimator. So every fitted quantity is
fitted on the training rows of a fold only, inner folds included. Hyperparameters are chosen by
``GridSearchCV`` on the training rows with a group-by-run inner splitter (nested
cross-validation). The outer protocols are in :mod:`gearlib.ml.protocols`.

The detection benchmark's estimators are here too: the one-class models of
:class:`gearlib.ml.detectors.HealthyDetector` (:func:`one_class_model`) and MiniRocket with its
ridge classifier (:func:`minirocket_features`, :func:`ridge_detector`).
"""

from __future__ import annotations

import json
from typing import Sequence

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.covariance import EllipticEnvelope, EmpiricalCovariance
from sklearn.decomposition import PCA
from sklearn.dummy import DummyClassifier, DummyRegressor
from sklearn.ensemble import (
    HistGradientBoostingClassifier,
    HistGradientBoostingRegressor,
    IsolationForest,
    RandomForestClassifier,
    RandomForestRegressor,
)
from sklearn.linear_model import LogisticRegression, Ridge, RidgeClassifierCV
from sklearn.model_selection import GridSearchCV
from sklearn.neighbors import KNeighborsClassifier, KNeighborsRegressor
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC, SVR, OneClassSVM

from gearlib.core.parameters import ParameterError
from gearlib.ml.inputs import CONDITION_COLUMNS, PITCH_CRACK_FAULTS, fault_columns
from gearlib.ml.protocols import depth_class_um, inner_cv
from gearlib.physics.faults import FAULT_CLASSES, HEALTHY

TASKS = ("detection", "severity", "regression")
"""Tasks of the crack-depth benchmark (its experiments)."""
FAULT_TASKS = ("fault_type", "fault_severity")
"""Tasks of the fault-type benchmark (:mod:`gearlib.ml.fault_types`)."""
REGRESSION_TASKS = ("regression", "fault_severity")
"""The tasks with a continuous target (the others are classifications)."""

MODELS = ("dummy", "linear", "knn", "svm_rbf", "random_forest", "hist_gb", "spectrum_linear")
"""Model names. ``linear`` is logistic regression for classification and ridge for regression;
``spectrum_linear`` is log order spectrum -> scaler -> PCA -> logistic / ridge on raw windows."""

SPECTRUM_MODELS = ("spectrum_linear",)
ONE_CLASS = ("mahalanobis", "isolation_forest", "one_class_svm", "elliptic_envelope")
"""Multivariate detectors fitted on healthy windows only."""
RIDGE_ALPHAS = np.logspace(-3, 3, 10)
"""Ridge penalties searched by ``minirocket``'s classifier (the MiniRocket paper's grid)."""
_SEARCH_SCORING = {"detection": "balanced_accuracy", "severity": "balanced_accuracy",
                   "regression": "neg_mean_absolute_error", "fault_type": "balanced_accuracy",
                   "fault_severity": "neg_mean_absolute_error"}


# ---------------------------------------------------------------------------------------------
# NA4 / NB4 baselines fitted on training rows
# ---------------------------------------------------------------------------------------------

#: Indicators normalised by a baseline variance, and the per-window variance each is rescaled with.
BASELINE_INDICATORS = {"na4": "residual_variance", "nb4": "envelope_variance"}


class TrainingBaseline(TransformerMixin, BaseEstimator):
    """Re-normalise NA4 and NB4 by baseline variances fitted on the training rows only.

    The dataset's NA4 of a window is self-normalised, m4 / v_own^2 (v_own its residual
    variance, stored as ``residual_variance``). Zakrajsek's NA4 divides by the mean residual
    variance V of healthy reference records instead; the fitted version is NA4 (v_own / V)^2
    (:func:`gearlib.signals.condition_indicators.rescale_to_baseline`, vectorised here), likewise NB4
    with ``envelope_variance``. V is the mean over the *healthy training* rows (target 0 in
    every task) of the same channel at the same operating condition (speed, torque); for a
    condition with no healthy training rows (a held-out speed or load), the mean over all
    healthy training rows of the channel. The condition columns (the last ones of X) are then
    dropped. Without NA4/NB4 columns the step only drops them.

    Parameters
    ----------
    columns : tuple of str
        Names of X's columns (``<channel>__<feature>``, then
        :data:`gearlib.ml.inputs.CONDITION_COLUMNS`).
    """

    def __init__(self, columns: tuple[str, ...] = ()):
        self.columns = columns

    def fit(self, X, y):
        X = np.asarray(X, dtype=float)
        cols = list(self.columns)
        if X.shape[1] != len(cols) or cols[-len(CONDITION_COLUMNS):] != list(CONDITION_COLUMNS):
            raise ParameterError("TrainingBaseline: columns must name X's columns, conditions last")
        healthy = np.asarray(y) == 0
        if not healthy.any():
            raise ParameterError("no healthy training rows to fit the NA4/NB4 baseline variance on")
        cond = X[:, -len(CONDITION_COLUMNS):]
        self.pairs_ = [(cols.index(c), cols.index(c.rsplit("__", 1)[0] + "__" + var))
                       for c in cols for ind, var in BASELINE_INDICATORS.items()
                       if c.endswith("__" + ind) and c.rsplit("__", 1)[0] + "__" + var in cols]
        self.fallback_ = np.array([X[healthy, v].mean() for _, v in self.pairs_])
        conditions = np.unique(cond[healthy], axis=0)
        self.conditions_ = conditions
        self.baselines_ = np.array([[X[healthy & np.all(cond == c, axis=1), v].mean() for _, v in self.pairs_]
                                    for c in conditions]).reshape(len(conditions), len(self.pairs_))
        if np.any(self.fallback_ <= 0) or np.any(self.baselines_ <= 0):
            raise ParameterError("NA4/NB4 baseline variance is not positive")
        return self

    def transform(self, X):
        X = np.array(X, dtype=float)
        cond = X[:, -len(CONDITION_COLUMNS):]
        base = np.tile(self.fallback_, (len(X), 1))
        for c, b in zip(self.conditions_, self.baselines_):
            base[np.all(cond == c, axis=1)] = b
        for k, (value, var) in enumerate(self.pairs_):
            X[:, value] = X[:, value] * (X[:, var] / base[:, k]) ** 2
        return X[:, :-len(CONDITION_COLUMNS)]


# ---------------------------------------------------------------------------------------------
# Tasks and models
# ---------------------------------------------------------------------------------------------

def task_target(meta: pd.DataFrame, task: str) -> np.ndarray:
    """Target of ``task`` for each row: 0/1 (detection: any fault), depth in µm (severity), depth in
    mm (regression), the fault's index in :data:`gearlib.physics.faults.FAULT_CLASSES` (fault_type), the
    severity in its fault's unit (fault_severity).

    The crack-depth tasks ``severity`` and ``regression`` are refused on rows of other faults (whose
    crack depth is 0 without their being healthy), ``fault_severity`` on rows of more than one fault
    besides healthy (severities in different units).
    """
    faults = fault_columns(meta)
    fault = faults["fault"].to_numpy()
    if task == "detection":
        return (fault != HEALTHY).astype(np.int64)
    if task in ("severity", "regression"):
        other = sorted(set(fault) - set(PITCH_CRACK_FAULTS))
        if other:
            raise ParameterError(f"benchmark task {task!r} is the pitch crack's depth; the rows hold faults {other}")
        depth_mm = meta["crack_depth_mm"].to_numpy(float)
        return depth_class_um(depth_mm) if task == "severity" else depth_mm
    if task == "fault_type":
        return faults["fault"].map(FAULT_CLASSES.index).to_numpy(np.int64)
    if task == "fault_severity":
        kinds = sorted(set(fault) - {HEALTHY})
        if len(kinds) > 1:
            raise ParameterError(f"benchmark task 'fault_severity' regresses one fault at a time; the rows hold "
                                 f"{kinds}")
        return faults["severity"].to_numpy(float)
    raise ParameterError(f"benchmark task must be one of {(*TASKS, *FAULT_TASKS)}, got {task!r}")


def class_name(task: str, label: int) -> str:
    """Readable name of a class label: ``healthy``/``cracked``, the crack depth or the fault."""
    if task == "detection":
        return "cracked" if label else "healthy"
    if task == "fault_type":
        return FAULT_CLASSES[label]
    return f"{label / 1000:g} mm"


def build_model(name: str, task: str, seed: int, columns: Sequence[str] | None = None) -> Pipeline:
    """An unfitted pipeline for model ``name`` on ``task``.

    With ``columns`` (a feature table whose last columns are
    :data:`gearlib.ml.inputs.CONDITION_COLUMNS`), the first step is :class:`TrainingBaseline`;
    scaling, if any, comes next.
    """
    classify = task not in REGRESSION_TASKS
    scaled = [("scale", StandardScaler())]
    # healthy is one depth of six: balanced class weights, so the majority class does not win by default
    weight = {"class_weight": "balanced"}
    # newton-cg converges in ~10 iterations on these collinear feature tables, where lbfgs
    # needs hundreds to thousands: 3-4x faster fits, the same optimum
    if name == "dummy":
        steps = [("model", DummyClassifier(strategy="most_frequent") if classify else DummyRegressor(strategy="mean"))]
    elif name == "linear":
        steps = scaled + [("model", LogisticRegression(solver="newton-cg", max_iter=1000, **weight)
                                     if classify else Ridge())]
    elif name == "knn":
        steps = scaled + [("model", KNeighborsClassifier() if classify else KNeighborsRegressor())]
    elif name == "svm_rbf":
        steps = scaled + [("model", SVC(kernel="rbf", **weight) if classify else SVR(kernel="rbf"))]
    elif name == "random_forest":
        cls = RandomForestClassifier if classify else RandomForestRegressor
        # sqrt features per split for both tasks: the regressor's default (all features) was
        # about 10x slower on a synthetic table of the default dataset's size.
        steps = [("model", cls(n_estimators=100, max_features="sqrt", random_state=seed, n_jobs=1,
                               **(weight if classify else {})))]
    elif name == "hist_gb":
        cls = HistGradientBoostingClassifier if classify else HistGradientBoostingRegressor
        steps = [("model", cls(random_state=seed, early_stopping=False, **(weight if classify else {})))]
    elif name == "spectrum_linear":
        steps = scaled + [("pca", PCA(random_state=seed)),
                          ("model", LogisticRegression(solver="newton-cg", max_iter=1000, **weight)
                                     if classify else Ridge())]
    else:
        raise ParameterError(f"benchmark model must be one of {MODELS}, got {name!r}")
    if columns is not None:
        steps = [("baseline", TrainingBaseline(tuple(columns)))] + steps
    return Pipeline(steps)


def param_grid(cfg, name: str, task: str) -> dict[str, list]:
    """Hyperparameter grid of a model (pipeline parameter names) from the config
    (a :class:`gearlib.ml.config.BenchmarkConfig`: its ``grids``)."""
    kind = "regression" if task in REGRESSION_TASKS else "classification"
    return {k: list(v) for k, v in (cfg.grids.get(kind, {}).get(name) or {}).items()}


def fit_model(pipeline: Pipeline, grid: dict, X: np.ndarray, y: np.ndarray, groups: np.ndarray,
              task: str, cfg) -> tuple[Pipeline, dict]:
    """Fit ``pipeline``, choosing hyperparameters by group-aware CV on (X, y) when ``grid`` has a choice.

    ``cfg`` is the :class:`gearlib.ml.config.BenchmarkConfig` (its ``inner_folds`` and ``seed``).
    Returns the fitted pipeline and the chosen parameters.
    """
    if not grid or all(len(v) == 1 for v in grid.values()):
        params = {k: v[0] for k, v in grid.items()}
        return pipeline.set_params(**params).fit(X, y), params
    n_groups = np.unique(groups).size
    search = GridSearchCV(pipeline, grid, scoring=_SEARCH_SCORING[task], refit=True, error_score="raise",
                          cv=inner_cv(min(cfg.inner_folds, n_groups), cfg.seed, regression=task in REGRESSION_TASKS),
                          n_jobs=1)
    search.fit(X, y, groups=groups)
    return search.best_estimator_, search.best_params_


def jsonable_params(params: dict) -> str:
    """Chosen hyperparameters as sorted JSON (numpy scalars as Python numbers)."""
    return json.dumps({k: (v.item() if hasattr(v, "item") else v) for k, v in params.items()}, sort_keys=True)


def decision_score(fitted: Pipeline, X: np.ndarray) -> np.ndarray:
    """Score of the cracked class (larger = more likely cracked): the decision function, else the
    predicted probability of class 1."""
    if hasattr(fitted, "decision_function"):
        return fitted.decision_function(X)
    return fitted.predict_proba(X)[:, list(fitted.classes_).index(1)]


# ---------------------------------------------------------------------------------------------
# Estimators of the detection benchmark
# ---------------------------------------------------------------------------------------------

def one_class_model(kind: str, seed: int):
    """The unfitted scikit-learn model of one-class detector ``kind`` (one of :data:`ONE_CLASS`)."""
    if kind == "mahalanobis":
        return EmpiricalCovariance()
    if kind == "isolation_forest":
        return IsolationForest(n_estimators=100, random_state=seed)
    if kind == "one_class_svm":
        return OneClassSVM(kernel="rbf", gamma="scale", nu=0.05)
    if kind == "elliptic_envelope":
        return EllipticEnvelope(random_state=seed)
    raise ParameterError(f"one-class detector must be one of {ONE_CLASS}, got {kind!r}")


def minirocket_features(windows: np.ndarray, train: np.ndarray, n_kernels: int, seed: int) -> np.ndarray:
    """MiniRocket features of every window, with the transform fitted on the ``train`` rows.

    Parameters
    ----------
    windows : ndarray, shape (n_windows, n_channels, n_samples)
        Raw windows [unit of each channel], all of one length.
    train : ndarray of int
        Rows whose windows set the convolution biases (no labels are used).
    n_kernels : int
        Number of features (MiniRocket rounds it down to a multiple of 84).
    seed : int

    Returns
    -------
    ndarray, shape (n_windows, ~n_kernels)
        Proportions of positive values [1] of each convolution.
    """
    from aeon.transformations.collection.convolution_based import MiniRocket

    rocket = MiniRocket(n_kernels=n_kernels, random_state=seed).fit(windows[train])
    return rocket.transform(windows).astype(float)


def ridge_detector() -> Pipeline:
    """The classifier on MiniRocket features: standardised, ridge with balanced class weights.

    The penalty is chosen among :data:`RIDGE_ALPHAS` by ``RidgeClassifierCV``'s efficient
    leave-one-window-out error (one decomposition for every penalty), as in the MiniRocket
    paper. Windows of one run then sit on both sides of that choice, which favours a weak
    penalty (0.001 on the default dataset; fixed penalties 1 to 1e7 leave its ROC AUC at or below
    chance there too): the test runs and the thresholds never enter it. Group folds instead cost a
    ridge fit per penalty and fold, 30 times as many (measured: over 4 minutes per outer fold
    on the default dataset, against seconds).
    """
    return Pipeline([("scale", StandardScaler()),
                     ("model", RidgeClassifierCV(alphas=RIDGE_ALPHAS, class_weight="balanced"))])
