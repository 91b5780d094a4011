"""The fault-classifier benchmark: tasks, models, nested cross-validation, scores and saved models.

Three tasks on the labelled dataset (``data/dataset/``):

``detection``
    Healthy (crack depth 0) against cracked; binary classification.
``severity``
    One class per crack depth (class label = depth in µm); multiclass classification.
``regression``
    Crack depth q [mm]; regression scored by MAE [mm] and R².

Targets are derived from ``crack_depth_mm`` (not from the dataset's ``label`` column), so all
three tasks share one unambiguous definition: healthy means q = 0.

Inputs are wide tables, one row per (noise level, run, window): the condition indicators of a
channel set (one channel, or all channels) as columns named ``<channel>__<feature>``, or, for the
spectrum model, the log amplitude spectrum of each channel's raw window at integer shaft orders
(``<channel>__order_<k>``). Windows hold whole pinion revolutions, so shaft order k falls on an
exact FFT bin whatever the speed: the same column means the same physical line (mesh order z1,
its sidebands z1 ± k) in every row.

Models are scikit-learn pipelines with everything fitted inside them: on the feature table the
first step, :class:`TrainingBaseline`, re-normalises NA4 and NB4 by baseline variances of the
healthy training rows; then come the scaler, PCA and the estimator. So every fitted quantity is
fitted on the training rows of a fold only, inner folds included. Hyperparameters are chosen by
``GridSearchCV`` on the training rows with a group-by-run inner splitter (nested
cross-validation). The outer protocols are in :mod:`gearlib.ml.protocols`.

Deterministic: the same dataset, config and seed give the same scores, confusion matrices and
``summary.md``, whatever ``n_jobs`` (every splitter and model has a fixed ``random_state``). Not
byte-identical: the fit and predict times (:data:`TIME_COLUMNS`, also summed in
``summary.parquet``) and the ``.skops`` files, which skops names by object id and stamps with the
time; the saved models' predictions are reproducible.

Saved models use skops (``skops.io``), not pickle: a ``.skops`` file is a zip of JSON that
describes the object tree and numpy arrays; :func:`load_model` refuses any type outside
scikit-learn, numpy and this module, so a file from an unknown source cannot run code on load.
Each model file has a JSON sidecar with its feature list, dataset sha256, chosen hyperparameters
and versions.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path
from typing import Any, Sequence, TextIO

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.decomposition import PCA
from sklearn.dummy import DummyClassifier, DummyRegressor
from sklearn.ensemble import (
    HistGradientBoostingClassifier,
    HistGradientBoostingRegressor,
    RandomForestClassifier,
    RandomForestRegressor,
)
from sklearn.linear_model import LogisticRegression, Ridge
from sklearn.metrics import (
    accuracy_score,
    balanced_accuracy_score,
    confusion_matrix,
    f1_score,
    mean_absolute_error,
    r2_score,
    roc_auc_score,
)
from sklearn.model_selection import GridSearchCV
from sklearn.neighbors import KNeighborsClassifier, KNeighborsRegressor
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC, SVR

from gearlib import __version__
from gearlib.core.io import atomic_path, sha256, write_parquet
from gearlib.core.progress import progress
from gearlib.core.parameters import ParameterError
from gearlib.ml.protocols import PROTOCOLS, depth_class_um, inner_cv, outer_splits

TASKS = ("detection", "severity", "regression")
"""Benchmark tasks."""

MODELS = ("dummy", "linear", "knn", "svm_rbf", "random_forest", "hist_gb", "spectrum_linear")
"""Model names. ``linear`` is logistic regression for classification and ridge for regression;
``spectrum_linear`` is log order spectrum -> scaler -> PCA -> logistic / ridge on raw windows."""

SPECTRUM_MODELS = ("spectrum_linear",)
KEYS = ("snr_db", "run_id", "window_id")
META_COLUMNS = ("run_id", "window_id", "snr_db", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "specimen")
TIME_COLUMNS = ("fit_time_s", "predict_time_s")
"""The only non-deterministic columns of the scores table."""
CLASSIFICATION_METRICS = ("accuracy", "balanced_accuracy", "f1_macro", "roc_auc")
"""``roc_auc`` is scored for detection only (of the decision function, or the cracked-class
probability), NaN for severity."""
REGRESSION_METRICS = ("mae_mm", "r2")
PRIMARY_METRIC = {"detection": "balanced_accuracy", "severity": "balanced_accuracy", "regression": "mae_mm"}
_SEARCH_SCORING = {"detection": "balanced_accuracy", "severity": "balanced_accuracy",
                   "regression": "neg_mean_absolute_error"}
_TRUSTED_PREFIXES = ("sklearn.", "numpy.", "builtins.", "gearlib.ml.benchmark.")


# ---------------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Experiment:
    """One block of the benchmark: every combination of its lists is evaluated.

    ``noise_levels`` is ``"clean"`` (train and test at the highest ``snr_db``) or ``"all"`` (train
    and test at each level in turn); the ``train_clean_test_noisy`` protocol always trains at the
    clean level and tests at every level. ``channel_sets`` entries are ``"all"`` (every channel),
    ``"each"`` (every channel on its own) or a channel name.
    """

    name: str
    tasks: tuple[str, ...]
    models: tuple[str, ...]
    protocols: tuple[str, ...]
    channel_sets: tuple[str, ...] = ("all",)
    noise_levels: str = "clean"


@dataclass(frozen=True)
class BenchmarkConfig:
    """The ``benchmark`` section of the config (see ``config/config.yaml`` for each key)."""

    seed: int = 0
    outer_folds: int = 5
    inner_folds: int = 3
    spectrum_orders: int = 80
    grids: dict = field(default_factory=dict)
    experiments: tuple[Experiment, ...] = ()
    save_models: dict = field(default_factory=dict)
    detection: dict = field(default_factory=dict)
    """The ``detection`` subsection, validated by :class:`gearlib.ml.detection.DetectionConfig`."""
    classifier_variant: str = ""
    """The dataset variant the classifier experiments and saved models use (:func:`classifier_variant_of`)."""

    @classmethod
    def from_dict(cls, section: dict) -> "BenchmarkConfig":
        """Validate the ``benchmark`` config section and build the config."""
        section = dict(section)
        experiments = []
        for raw in section.pop("experiments", []):
            raw = dict(raw)
            missing = [k for k in ("name", "tasks", "models", "protocols") if k not in raw]
            if missing:
                raise ParameterError(f"benchmark experiment {raw.get('name', '?')!r} lacks keys {missing}")
            exp = Experiment(
                name=str(raw.pop("name")),
                tasks=tuple(raw.pop("tasks")),
                models=tuple(raw.pop("models")),
                protocols=tuple(raw.pop("protocols")),
                channel_sets=tuple(raw.pop("channel_sets", ("all",))),
                noise_levels=str(raw.pop("noise_levels", "clean")),
            )
            if raw:
                raise ParameterError(f"benchmark experiment {exp.name!r}: unknown keys {sorted(raw)}")
            _check_names(f"experiment {exp.name!r} tasks", exp.tasks, TASKS)
            _check_names(f"experiment {exp.name!r} models", exp.models, MODELS)
            _check_names(f"experiment {exp.name!r} protocols", exp.protocols, PROTOCOLS)
            if exp.noise_levels not in ("clean", "all"):
                raise ParameterError(f"benchmark experiment {exp.name!r}: noise_levels must be 'clean' or 'all', "
                                     f"got {exp.noise_levels!r}")
            experiments.append(exp)
        cfg = cls(
            seed=int(section.pop("seed", 0)),
            outer_folds=int(section.pop("outer_folds", 5)),
            inner_folds=int(section.pop("inner_folds", 3)),
            spectrum_orders=int(section.pop("spectrum_orders", 80)),
            grids=dict(section.pop("grids", {})),
            experiments=tuple(experiments),
            save_models=dict(section.pop("save_models", {})),
            detection=dict(section.pop("detection", None) or {}),
            classifier_variant=str(section.pop("classifier_variant", "")),
        )
        if section:
            raise ParameterError(f"benchmark: unknown keys {sorted(section)}")
        if not cfg.experiments:
            raise ParameterError("benchmark experiments: at least one experiment is needed")
        if cfg.outer_folds < 2 or cfg.inner_folds < 2:
            raise ParameterError("benchmark outer_folds and inner_folds must be >= 2")
        if cfg.spectrum_orders < 1:
            raise ParameterError(f"benchmark spectrum_orders must be >= 1, got {cfg.spectrum_orders}")
        for kind in cfg.grids:
            if kind not in ("classification", "regression"):
                raise ParameterError(f"benchmark grids: keys must be 'classification' or 'regression', got {kind!r}")
            _check_names(f"grids.{kind}", tuple(cfg.grids[kind]), MODELS)
            task = "regression" if kind == "regression" else "detection"
            for model, grid in cfg.grids[kind].items():
                known = build_model(model, task, 0).get_params()
                bad = [k for k in (grid or {}) if k not in known]
                if bad:
                    raise ParameterError(f"benchmark grids.{kind}.{model}: unknown parameters {bad}; the "
                                         f"pipeline has {sorted(k for k in known if '__' in k)}")
        _check_names("save_models tasks", tuple(cfg.save_models.get("tasks", ())), TASKS)
        _check_names("save_models models", tuple(cfg.save_models.get("models", ())), MODELS)
        return cfg


def classifier_variant_of(cfg: BenchmarkConfig, variants: Sequence[str]) -> str:
    """The variant the classifier experiments run on: ``benchmark.classifier_variant``, or the
    only variant of a dataset built with one."""
    variants = list(variants)
    if len(variants) == 1:
        return variants[0]
    if cfg.classifier_variant not in variants:
        raise ParameterError(f"benchmark.classifier_variant = {cfg.classifier_variant!r} must be one of the "
                             f"dataset's variants {variants}")
    return cfg.classifier_variant


def _check_names(what: str, names: Sequence[str], allowed: Sequence[str]) -> None:
    bad = [n for n in names if n not in allowed]
    if bad:
        raise ParameterError(f"benchmark {what}: {bad} not in the allowed {tuple(allowed)}")


# ---------------------------------------------------------------------------------------------
# Inputs
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class WideTable:
    """Rows = (snr_db, run_id, window_id) sorted; ``X`` columns ``<channel>__<name>``.

    Every noise level holds the same (run, window) keys in the same order, so positional fold
    indices computed at one level apply to every level.
    """

    meta: pd.DataFrame
    X: pd.DataFrame
    channels: tuple[str, ...]
    with_conditions: bool = False

    def levels(self) -> np.ndarray:
        """Noise levels [dB], ascending."""
        return np.unique(self.meta["snr_db"].to_numpy())

    def block(self, snr_db: float, channel_set: str) -> tuple[pd.DataFrame, pd.DataFrame]:
        """Meta and feature columns of one noise level and channel set (``"all"`` or a channel).

        A table made ``with_conditions`` gets :data:`CONDITION_COLUMNS` appended (for
        :class:`TrainingBaseline`).
        """
        rows = self.meta["snr_db"].to_numpy() == snr_db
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


def wide_table(long: pd.DataFrame, value_columns: Sequence[str], with_conditions: bool = False) -> WideTable:
    """Pivot a long table (one row per window, channel, noise level) to one row per window.

    Parameters
    ----------
    long : DataFrame
        Columns :data:`META_COLUMNS`, ``channel`` and ``value_columns``, every window with the
        same channels (one dataset variant: variants may differ in their sensor channels).
    value_columns : sequence of str
        Per-channel values to spread into ``<channel>__<value>`` columns.
    with_conditions : bool
        Append the operating condition to every block (see :meth:`WideTable.block`).

    Returns
    -------
    WideTable
    """
    missing = [c for c in (*META_COLUMNS, "channel", *value_columns) if c not in long.columns]
    if missing:
        raise ParameterError(f"benchmark input lacks columns {missing}")
    channels = tuple(pd.unique(long["channel"]))
    indexed = long.set_index([*KEYS, "channel"])
    if indexed.index.has_duplicates:
        raise ParameterError("benchmark input has duplicate (snr_db, run_id, window_id, channel) rows")
    wide = indexed[list(value_columns)].unstack("channel")
    wide = wide.reindex(columns=pd.MultiIndex.from_product([list(value_columns), list(channels)]))
    if wide.isna().to_numpy().any():
        raise ParameterError("benchmark input: some window lacks a channel or holds NaN values")
    wide.columns = [f"{ch}__{name}" for name, ch in wide.columns]
    wide = wide[[f"{ch}__{name}" for ch in channels for name in value_columns]].sort_index()
    meta = (long.groupby(list(KEYS), sort=True)[[c for c in META_COLUMNS if c not in KEYS]].first()
            .loc[wide.index].reset_index())
    keys_per_level = [g[["run_id", "window_id"]].to_numpy().tolist() for _, g in meta.groupby("snr_db", sort=True)]
    if any(k != keys_per_level[0] for k in keys_per_level[1:]):
        raise ParameterError("benchmark input: noise levels do not all hold the same (run, window) rows")
    return WideTable(meta=meta, X=wide.reset_index(drop=True), channels=channels, with_conditions=with_conditions)


def order_spectrum(x: np.ndarray, fs_hz: float, speed_rpm: float, n_orders: int) -> np.ndarray:
    """Log10 amplitude spectrum of a window at pinion shaft orders 1..n_orders.

    Parameters
    ----------
    x : ndarray
        One window of one channel [unit of the channel], a whole number of pinion revolutions.
    fs_hz : float
        Sampling rate [Hz].
    speed_rpm : float
        Pinion speed [rpm]; order k is the line at k * speed_rpm / 60 [Hz].
    n_orders : int
        Number of orders kept.

    Returns
    -------
    ndarray
        ``log10`` of the amplitude [unit of the channel] at the FFT bin nearest each order
        (:func:`gearlib.signals.spectrum.amplitude_spectrum` with a rectangular window, exact for whole
        revolutions), floored at 1e-12 times the window's largest line so a zero line stays
        finite.
    """
    from gearlib.signals.spectrum import amplitude_spectrum, line_amplitudes, shaft_frequency_hz

    freqs, amplitude = amplitude_spectrum(np.asarray(x, dtype=float), fs_hz, window="boxcar")
    lines = line_amplitudes(freqs, amplitude, np.arange(1, n_orders + 1) * shaft_frequency_hz(speed_rpm))
    return np.log10(np.maximum(lines, 1e-12 * max(amplitude.max(), np.finfo(float).tiny)))


def spectrum_long_table(windows: pd.DataFrame, n_orders: int) -> pd.DataFrame:
    """Order spectra of every raw window, as a long table for :func:`wide_table`.

    ``windows`` has :data:`META_COLUMNS`, ``channel``, ``fs_hz`` and ``samples`` (one array per
    row).
    """
    names = [f"order_{k}" for k in range(1, n_orders + 1)]
    spectra = np.vstack([
        order_spectrum(np.asarray(s), fs, v, n_orders)
        for s, fs, v in zip(windows["samples"], windows["fs_hz"], windows["speed_rpm"])
    ])
    out = windows[[*META_COLUMNS, "channel"]].reset_index(drop=True)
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
    from scipy.signal import resample

    lengths = windows["samples"].map(len)
    n = int(lengths.min()) if n_samples is None else int(n_samples)
    names = [f"s_{k}" for k in range(n)]
    samples = np.vstack([np.asarray(s, dtype=float) if len(s) == n else resample(np.asarray(s, dtype=float), n)
                         for s in windows["samples"]])
    out = windows[[*META_COLUMNS, "channel"]].reset_index(drop=True)
    return pd.concat([out, pd.DataFrame(samples, columns=names)], axis=1), names


# ---------------------------------------------------------------------------------------------
# NA4 / NB4 baselines fitted on training rows
# ---------------------------------------------------------------------------------------------

#: Indicators normalised by a baseline variance, and the per-window variance each is rescaled with.
BASELINE_INDICATORS = {"na4": "residual_variance", "nb4": "envelope_variance"}
#: Operating-condition columns appended to the feature matrix for the baseline step, which drops them.
CONDITION_COLUMNS = ("speed_rpm", "input_torque_Nm")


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
        Names of X's columns (``<channel>__<feature>``, then :data:`CONDITION_COLUMNS`).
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
    """Target of ``task`` for each row: 0/1 (detection), depth in µm (severity), depth in mm."""
    depth_mm = meta["crack_depth_mm"].to_numpy(float)
    if task == "detection":
        return (depth_mm > 0).astype(np.int64)
    if task == "severity":
        return depth_class_um(depth_mm)
    if task == "regression":
        return depth_mm
    raise ParameterError(f"benchmark task must be one of {TASKS}, got {task!r}")


def class_name(task: str, label: int) -> str:
    """Readable name of a class label: ``healthy``/``cracked`` or the crack depth."""
    if task == "detection":
        return "cracked" if label else "healthy"
    return f"{label / 1000:g} mm"


def build_model(name: str, task: str, seed: int, columns: Sequence[str] | None = None) -> Pipeline:
    """An unfitted pipeline for model ``name`` on ``task``.

    With ``columns`` (a feature table whose last columns are :data:`CONDITION_COLUMNS`), the first
    step is :class:`TrainingBaseline`; scaling, if any, comes next.
    """
    classify = task != "regression"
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


def param_grid(cfg: BenchmarkConfig, name: str, task: str) -> dict[str, list]:
    """Hyperparameter grid of a model (pipeline parameter names) from the config."""
    kind = "regression" if task == "regression" else "classification"
    return {k: list(v) for k, v in (cfg.grids.get(kind, {}).get(name) or {}).items()}


def fit_model(pipeline: Pipeline, grid: dict, X: np.ndarray, y: np.ndarray, groups: np.ndarray,
              task: str, cfg: BenchmarkConfig) -> tuple[Pipeline, dict]:
    """Fit ``pipeline``, choosing hyperparameters by group-aware CV on (X, y) when ``grid`` has a choice.

    Returns the fitted pipeline and the chosen parameters.
    """
    if not grid or all(len(v) == 1 for v in grid.values()):
        params = {k: v[0] for k, v in grid.items()}
        return pipeline.set_params(**params).fit(X, y), params
    n_groups = np.unique(groups).size
    search = GridSearchCV(pipeline, grid, scoring=_SEARCH_SCORING[task], refit=True, error_score="raise",
                          cv=inner_cv(min(cfg.inner_folds, n_groups), cfg.seed, regression=task == "regression"),
                          n_jobs=1)
    search.fit(X, y, groups=groups)
    return search.best_estimator_, search.best_params_


def _jsonable_params(params: dict) -> str:
    return json.dumps({k: (v.item() if hasattr(v, "item") else v) for k, v in params.items()}, sort_keys=True)


# ---------------------------------------------------------------------------------------------
# Evaluation
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Unit:
    task: str
    model: str
    protocol: str
    channel_set: str
    train_snr_db: float
    test_snr_db: tuple[float, ...]


def plan(cfg: BenchmarkConfig, levels: Sequence[float], channels: Sequence[str]) -> list[_Unit]:
    """Every (task, model, protocol, channel set, train level) the config asks for, without repeats."""
    clean = max(levels)
    merged: dict[tuple, set] = {}
    for exp in cfg.experiments:
        sets = []
        for cs in exp.channel_sets:
            sets.extend(channels if cs == "each" else [cs])
        train_levels = list(levels) if exp.noise_levels == "all" else [clean]
        for task, model, protocol, cs in product(exp.tasks, exp.models, exp.protocols, sets):
            if protocol == "train_clean_test_noisy":
                merged.setdefault((task, model, protocol, cs, clean), set()).update(levels)
            else:
                for lv in train_levels:
                    merged.setdefault((task, model, protocol, cs, lv), set()).add(lv)
    return [_Unit(*k, tuple(sorted(v))) for k, v in sorted(merged.items(), key=lambda kv: _unit_order(kv[0]))]


def _unit_order(key: tuple) -> tuple:
    task, model, protocol, cs, lv = key
    return (TASKS.index(task), MODELS.index(model), PROTOCOLS.index(protocol), cs, -lv)


def decision_score(fitted: Pipeline, X: np.ndarray) -> np.ndarray:
    """Score of the cracked class (larger = more likely cracked): the decision function, else the
    predicted probability of class 1."""
    if hasattr(fitted, "decision_function"):
        return fitted.decision_function(X)
    return fitted.predict_proba(X)[:, list(fitted.classes_).index(1)]


def _scores(task: str, y_true: np.ndarray, y_pred: np.ndarray, score: np.ndarray | None = None) -> dict[str, float]:
    nan = float("nan")
    if task == "regression":
        return {"accuracy": nan, "balanced_accuracy": nan, "f1_macro": nan, "roc_auc": nan,
                "mae_mm": float(mean_absolute_error(y_true, y_pred)), "r2": float(r2_score(y_true, y_pred))}
    both = score is not None and np.unique(y_true).size == 2
    return {"accuracy": float(accuracy_score(y_true, y_pred)),
            "balanced_accuracy": float(balanced_accuracy_score(y_true, y_pred)),
            "f1_macro": float(f1_score(y_true, y_pred, average="macro", zero_division=0)),
            "roc_auc": float(roc_auc_score(y_true, score)) if both else nan,
            "mae_mm": nan, "r2": nan}


def _run_fold(unit: _Unit, fold, X_train, y_train, g_train, tests, classes, cfg, columns) -> tuple[list, list]:
    """Fit one unit on one outer fold and score it at each test noise level."""
    pipeline = build_model(unit.model, unit.task, cfg.seed, columns)
    t0 = time.perf_counter()
    fitted, params = fit_model(pipeline, param_grid(cfg, unit.model, unit.task), X_train, y_train, g_train,
                               unit.task, cfg)
    fit_time = time.perf_counter() - t0
    score_rows, confusion_rows = [], []
    for snr_db, (X_test, y_test) in tests.items():
        t0 = time.perf_counter()
        y_pred = fitted.predict(X_test)
        predict_time = time.perf_counter() - t0
        score = decision_score(fitted, X_test) if unit.task == "detection" else None
        score_rows.append({
            "task": unit.task, "model": unit.model, "protocol": unit.protocol, "channel_set": unit.channel_set,
            "train_snr_db": unit.train_snr_db, "snr_db": snr_db, "fold": fold.fold, "held_out": fold.held_out,
            "n_train": int(len(y_train)), "n_test": int(len(y_test)), **_scores(unit.task, y_test, y_pred, score),
            "best_params": _jsonable_params(params), "fit_time_s": fit_time, "predict_time_s": predict_time,
        })
        if unit.task != "regression":
            cm = confusion_matrix(y_test, y_pred, labels=classes)
            for (i, true), (j, pred) in product(enumerate(classes), enumerate(classes)):
                confusion_rows.append({
                    "task": unit.task, "model": unit.model, "protocol": unit.protocol,
                    "channel_set": unit.channel_set, "train_snr_db": unit.train_snr_db, "snr_db": snr_db,
                    "fold": fold.fold, "true_class": class_name(unit.task, true),
                    "predicted_class": class_name(unit.task, pred), "count": int(cm[i, j]),
                })
    return score_rows, confusion_rows


def _experiments(cfg: BenchmarkConfig, unit: "_Unit", clean: float) -> str:
    """Names of the experiments that ask for ``unit`` (for the progress lines)."""
    def wants(e: Experiment) -> bool:
        sets = unit.channel_set in e.channel_sets or (unit.channel_set != "all" and "each" in e.channel_sets)
        level = (unit.train_snr_db == clean or e.noise_levels == "all"
                 or unit.protocol == "train_clean_test_noisy")
        return unit.task in e.tasks and unit.model in e.models and unit.protocol in e.protocols and sets and level
    return ",".join(e.name for e in cfg.experiments if wants(e))


def evaluate(cfg: BenchmarkConfig, features: WideTable, spectra: WideTable | None = None,
             n_jobs: int = 1, log: TextIO | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run every unit of the plan on its outer folds.

    Parameters
    ----------
    cfg : BenchmarkConfig
    features : WideTable
        Condition indicators per window (see :func:`wide_table`).
    spectra : WideTable, optional
        Order spectra per window, needed only if the plan has a spectrum model.
    n_jobs : int
        Parallel jobs over (unit, fold) pairs; results do not depend on it.
    log : file, optional
        Receives a progress line per finished (unit, fold): experiment, task, model, protocol,
        channel set, fold and how many remain.

    Returns
    -------
    scores, confusion : DataFrame
        One row per (task, model, protocol, fold, test noise level, channel set), and one per
        (..., true class, predicted class) for classification.
    """
    levels = features.levels()
    units = plan(cfg, levels, features.channels)
    splits_cache: dict[tuple, list] = {}
    jobs, labels = [], []
    for unit in units:
        source = spectra if unit.model in SPECTRUM_MODELS else features
        if source is None:
            raise ParameterError(f"benchmark model {unit.model} needs the raw-window spectra")
        for lv in (unit.train_snr_db, *unit.test_snr_db):
            if lv not in source.levels():
                raise ParameterError(f"benchmark: model {unit.model} input has no rows at snr_db={lv:g}")
        meta_train, X_train_all = source.block(unit.train_snr_db, unit.channel_set)
        protocol = "group_by_run" if unit.protocol == "train_clean_test_noisy" else unit.protocol
        key = (id(source), protocol)
        if key not in splits_cache:
            # Folds from the first level: every level holds the same rows in the same order.
            splits_cache[key] = outer_splits(source.block(source.levels()[0], "all")[0], protocol,
                                             cfg.outer_folds, cfg.seed)
        y_all = task_target(meta_train, unit.task)
        classes = np.unique(task_target(features.meta, unit.task)) if unit.task != "regression" else None
        X_train_np = X_train_all.to_numpy(float)
        columns = list(X_train_all.columns) if source.with_conditions else None
        runs = meta_train["run_id"].to_numpy()
        test_blocks = {}
        for lv in unit.test_snr_db:
            meta_t, X_t = source.block(lv, unit.channel_set)
            test_blocks[lv] = (X_t.to_numpy(float), task_target(meta_t, unit.task))
        for fold in splits_cache[key]:
            tests = {lv: (Xt[fold.test], yt[fold.test]) for lv, (Xt, yt) in test_blocks.items()}
            jobs.append(delayed(_run_fold)(unit, fold, X_train_np[fold.train], y_all[fold.train],
                                           runs[fold.train], tests, classes, cfg, columns))
            labels.append(f"experiment {_experiments(cfg, unit, max(levels))}: {unit.task} / {unit.model} / {unit.protocol} / "
                          f"channels {unit.channel_set} / {unit.train_snr_db:g} dB / fold {fold.fold + 1} of "
                          f"{len(splits_cache[key])}")
    results = list(progress(Parallel(n_jobs=n_jobs, return_as="generator")(jobs), labels, log, "classifiers"))
    scores = pd.DataFrame([row for s, _ in results for row in s])
    confusion = pd.DataFrame([row for _, c in results for row in c],
                             columns=["task", "model", "protocol", "channel_set", "train_snr_db", "snr_db", "fold",
                                      "true_class", "predicted_class", "count"])
    return scores, confusion


# ---------------------------------------------------------------------------------------------
# Summary
# ---------------------------------------------------------------------------------------------

SUMMARY_KEYS = ["task", "model", "protocol", "channel_set", "train_snr_db", "snr_db"]


def summarize(scores: pd.DataFrame) -> pd.DataFrame:
    """Mean and standard deviation over folds of every metric, one row per configuration."""
    metrics = [*CLASSIFICATION_METRICS, *REGRESSION_METRICS]
    grouped = scores.groupby(SUMMARY_KEYS, sort=False)
    out = grouped[metrics].agg(["mean", "std"])
    out.columns = [f"{m}_{stat}" for m, stat in out.columns]
    out.insert(0, "n_folds", grouped.size())
    times = grouped[list(TIME_COLUMNS)].sum().add_prefix("total_")
    return pd.concat([out, times], axis=1).reset_index()


def _fmt(mean: float, std: float) -> str:
    if np.isnan(mean):
        return ""
    return f"{mean:.3f} ± {0.0 if np.isnan(std) else std:.3f}"


def hardest_protocols(summary: pd.DataFrame) -> pd.DataFrame:
    """Per task, the median primary score of the non-dummy models under each protocol.

    Clean level, all channels. The median, not the mean, so one model that extrapolates wildly
    (a ridge regression on an unseen speed) does not decide the ranking alone. Sorted from
    hardest to easiest: lowest balanced accuracy, or highest MAE, first.
    """
    clean = summary["snr_db"] == summary["train_snr_db"]
    rows = summary[(summary["channel_set"] == "all") & (summary["model"] != "dummy") & clean
                   & (summary["snr_db"] == summary["snr_db"].max())
                   & (summary["protocol"] != "train_clean_test_noisy")]
    out = []
    for task, g in rows.groupby("task", sort=False):
        metric = PRIMARY_METRIC[task]
        per = g.groupby("protocol")[f"{metric}_mean"].agg(["median", "min", "max", "size"])
        per = per.sort_values("median", ascending=(metric != "mae_mm"))
        out.extend({"task": task, "protocol": p, "metric": metric, "median_over_models": r["median"],
                    "best_score": r["min"] if metric == "mae_mm" else r["max"],
                    "worst_score": r["max"] if metric == "mae_mm" else r["min"], "n_models": int(r["size"])}
                   for p, r in per.iterrows())
    return pd.DataFrame(out)


def summary_markdown(summary: pd.DataFrame, dataset_sha256: str, detection_section: str = "",
                     variant: str = "") -> str:
    """The summary as Markdown: the detection capability (``detection_section``, from
    :func:`gearlib.ml.detection.detection_markdown`) first, then the classifiers' main table (on
    dataset variant ``variant``), noise, channels, hardest protocol and the leak note."""
    lines = ["# Fault-detection and classifier benchmark", "",
             f"Dataset sha256 (features.parquet): `{dataset_sha256}`.", "", detection_section,
             f"## Classifiers{f' (variant `{variant}`)' if variant else ''}", "",
             "Scores are mean ± standard deviation over outer folds; detection and severity report "
             "balanced accuracy (each classifier at its own decision threshold, not at a fixed "
             "false-alarm rate), regression the MAE of the crack depth [mm]"
             + (f", on the `{variant}` variant only (`benchmark.classifier_variant`: the classifier "
                "experiments are most of the benchmark's cost; the detection section above covers every "
                "variant)" if variant else "") + ".", ""]
    clean_level = summary["snr_db"].max()
    same = summary["snr_db"] == summary["train_snr_db"]

    def table(df: pd.DataFrame, index: list[str], column: str) -> list[str]:
        cells = df.assign(cell=[_fmt(m, s) for m, s in zip(df["_mean"], df["_std"])])
        wide = cells.pivot_table(index=index, columns=column, values="cell", aggfunc="first", sort=False)
        header = [*index, *[f"{c:g}" if isinstance(c, float) else str(c) for c in wide.columns]]
        rows = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for idx, vals in wide.iterrows():
            idx = idx if isinstance(idx, tuple) else (idx,)
            rows.append("| " + " | ".join([*map(str, idx), *("" if pd.isna(v) else v for v in vals)]) + " |")
        return rows + [""]

    def primary(df: pd.DataFrame) -> pd.DataFrame:
        metric = df["task"].map(PRIMARY_METRIC)
        return df.assign(_mean=[r[f"{m}_mean"] for (_, r), m in zip(df.iterrows(), metric)],
                         _std=[r[f"{m}_std"] for (_, r), m in zip(df.iterrows(), metric)])

    main = primary(summary[same & (summary["snr_db"] == clean_level) & (summary["channel_set"] == "all")
                           & (summary["protocol"] != "train_clean_test_noisy")])
    if len(main):
        lines += ["### Models × protocols (all channels, clean level "
                  f"{clean_level:g} dB)", ""] + table(main, ["task", "model"], "protocol")
    hard = hardest_protocols(summary)
    if len(hard):
        lines += ["### Hardest protocol per task (hardest first)", "",
                  "Median, best and worst mean score of the non-dummy models under each protocol.", "",
                  "| task | protocol | metric | median | best | worst | models |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {r.task} | {r.protocol} | {r.metric} | {r.median_over_models:.3f} | {r.best_score:.3f} "
                  f"| {r.worst_score:.3f} | {r.n_models} |" for r in hard.itertuples()]
        lines += [""]
    noise = primary(summary[(summary["channel_set"] == "all")
                            & summary["protocol"].isin(["group_by_run", "train_clean_test_noisy"])])
    swept = noise.groupby(["task", "model"])["snr_db"].transform("nunique") > 1
    noise = noise[swept]
    if len(noise):
        lines += ["### Noise robustness (folds by run; columns = test SNR [dB]; `group_by_run` trains at "
                  "the test level, `train_clean_test_noisy` at the cleanest)", ""]
        lines += table(noise, ["task", "model", "protocol"], "snr_db")
    channels = primary(summary[same & (summary["snr_db"] == clean_level) & (summary["channel_set"] != "all")
                               & (summary["protocol"] == "group_by_run")])
    if len(channels):
        lines += ["### Per channel (group by run, clean level)", ""]
        lines += table(channels.assign(task_model=channels["task"] + " / " + channels["model"]),
                       ["channel_set"], "task_model")
    lines += ["### Why a random window split leaks", "",
              "Windows cut from one run share that run's physical realisation: its specimen's gear "
              "errors, load ripple and parameter scatter, and its operating point. With windows "
              "of one run on both sides of a split, a model can match a test window to its sibling "
              "training windows and read off their label, scoring the run's identity rather than the "
              "fault. `random_window` is computed only to show this: its excess over `group_by_run` "
              "is the leak.", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Saved models
# ---------------------------------------------------------------------------------------------

def save_model(pipeline: Pipeline, path: str | Path, info: dict[str, Any]) -> Path:
    """Save a fitted pipeline with skops and its description as a JSON sidecar.

    Parameters
    ----------
    pipeline : Pipeline
        Fitted model.
    path : str or Path
        Destination ``.skops`` file; the sidecar is the same path with ``.json``.
    info : dict
        Feature list, dataset sha256, task, hyperparameters... written to the sidecar together
        with the gearlib, scikit-learn and skops versions.
    """
    import sklearn
    import skops
    import skops.io as sio

    path = Path(path)
    with atomic_path(path) as tmp:
        sio.dump(pipeline, tmp)
    meta = {**info, "gearlib_version": __version__, "sklearn_version": sklearn.__version__,
            "skops_version": skops.__version__, "format": "skops.io", "file": path.name}
    with atomic_path(path.with_suffix(".json")) as tmp:
        tmp.write_text(json.dumps(meta, indent=2, sort_keys=True) + "\n")
    return path


def load_model(path: str | Path) -> tuple[Pipeline, dict]:
    """Load a model saved by :func:`save_model`, trusting only scikit-learn, numpy and gearlib.ml.benchmark types.

    Raises
    ------
    ParameterError
        If the file holds any other type (it is then not loaded at all).
    """
    import skops.io as sio

    path = Path(path)
    untrusted = sio.get_untrusted_types(file=path)
    refused = [t for t in untrusted if not t.startswith(_TRUSTED_PREFIXES)]
    if refused:
        raise ParameterError(f"model file {path} holds types outside scikit-learn, numpy and gearlib.ml.benchmark: {refused}")
    model = sio.load(path, trusted=untrusted)
    info = json.loads(path.with_suffix(".json").read_text())
    return model, info


def train_final_models(cfg: BenchmarkConfig, features: WideTable, spectra: WideTable | None,
                       out_dir: str | Path, dataset_sha256: str, windows_sha256: str | None = None,
                       n_jobs: int = 1) -> list[Path]:
    """Fit each configured (task, model) on every run at the clean level, all channels, and save it."""
    tasks = cfg.save_models.get("tasks", ())
    models = cfg.save_models.get("models", ())
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)

    def one(task: str, model: str) -> Path:
        source = spectra if model in SPECTRUM_MODELS else features
        if source is None:
            raise ParameterError(f"benchmark model {model} needs the raw-window spectra")
        clean = source.levels().max()
        meta, X = source.block(clean, "all")
        columns = list(X.columns) if source.with_conditions else None
        fitted, params = fit_model(build_model(model, task, cfg.seed, columns), param_grid(cfg, model, task),
                                   X.to_numpy(float), task_target(meta, task), meta["run_id"].to_numpy(),
                                   task, cfg)
        info = {"task": task, "model": model, "feature_names": list(X.columns), "snr_db": float(clean),
                "n_train": len(meta), "best_params": json.loads(_jsonable_params(params)),
                "dataset_sha256": dataset_sha256, "seed": cfg.seed,
                "target": {"detection": "0 healthy, 1 cracked", "severity": "crack depth [µm]",
                           "regression": "crack depth [mm]"}[task]}
        if model in SPECTRUM_MODELS:
            info["windows_sha256"] = windows_sha256
        return save_model(fitted, out_dir / f"{task}__{model}.skops", info)

    return Parallel(n_jobs=n_jobs)(delayed(one)(t, m) for t, m in product(tasks, models))


MODELS_README = """\
# Trained benchmark models

One file pair per (task, model): `<task>__<model>.skops` and `<task>__<model>.json`.

- `.skops`: the fitted scikit-learn Pipeline in the skops format (`skops.io`): a zip archive of
  JSON describing the object tree plus numpy arrays, no pickle. Load it with
  `gearlib.ml.benchmark.load_model(path)`, which lists the file's types with `skops.io.get_untrusted_types`
  and refuses any outside scikit-learn, numpy and `gearlib.ml.benchmark` (the NA4/NB4 baseline step
  `TrainingBaseline`) before loading, so a file from an unknown source cannot run code. With
  skops alone: check `skops.io.get_untrusted_types(file=path)`, then
  `skops.io.load(path, trusted=[...])`.
- `.json`: `feature_names` (the input columns, in order), `task`, `target` (its meaning and unit),
  `best_params` (chosen by group-by-run cross-validation), `snr_db` of the training rows,
  `dataset_sha256` (sha256 of `data/dataset/features.parquet`; spectrum models also
  `windows_sha256`), `seed`, and the gearlib, scikit-learn and skops versions.
- Inputs: feature models take `<channel>__<feature>` columns for every channel, then
  `speed_rpm` and `input_torque_Nm` (used by the baseline step to pick the NA4/NB4 baseline
  of that operating condition, then dropped); spectrum models take `<channel>__order_<k>`, the
  log10 amplitude at pinion shaft order k of the raw window (`gearlib.ml.benchmark.order_spectrum`).

Each model is fitted on every run of the dataset at the cleanest noise level with all channels;
its scores are the cross-validated ones in `../scores.parquet`, never measured on its own
training data.
"""


def write_benchmark(features_path: str | Path, out_dir: str | Path, benchmark_config: dict,
                    windows_path: str | Path | None = None, feature_names: Sequence[str] | None = None,
                    n_jobs: int = 1, log: TextIO | None = None) -> dict[str, Path]:
    """Run the whole benchmark and write its outputs under ``out_dir``.

    The detection benchmark runs on every dataset variant (the ``variant`` column), each with
    the baseline-relative features where the variant has them; the classifier experiments and
    the saved models on ``benchmark.classifier_variant`` only (their cost is most of the stage).

    Parameters
    ----------
    features_path : str or Path
        ``data/dataset/features.parquet``.
    out_dir : str or Path
        Receives ``scores.parquet``, ``confusion.parquet``, ``summary.parquet``, ``summary.md``,
        ``models/`` and the detection tables of :mod:`gearlib.ml.detection`: ``detections.parquet``
        (score and alarms per detector and test window), ``detection_metrics.parquet``,
        ``pod.parquet`` and ``pod_curves.parquet``.
    benchmark_config : dict
        The ``benchmark`` section of the config.
    windows_path : str or Path, optional
        ``data/dataset/windows.parquet``; needed if a spectrum model is configured.
    feature_names : sequence of str, optional
        Default :data:`gearlib.signals.features.FEATURE_NAMES`.
    n_jobs : int
        Parallel jobs; the results do not depend on it.
    log : file, optional
        Receives one line per stage with its wall time.

    Returns
    -------
    dict
        Output name -> path.
    """
    from gearlib.ml import detection
    from gearlib.signals.features import BASELINE_FEATURE_NAMES

    cfg = BenchmarkConfig.from_dict(benchmark_config)
    if feature_names is None:
        from gearlib.signals.features import FEATURE_NAMES as feature_names
    det_cfg = detection.DetectionConfig.from_dict(cfg.detection, feature_names)

    def note(msg: str, since: float) -> float:
        if log is not None:
            print(f"{msg} ({time.perf_counter() - since:.1f} s)", file=log, flush=True)
        return time.perf_counter()

    t = time.perf_counter()
    dataset_sha = sha256(features_path)
    long = pd.read_parquet(features_path)
    variants = [str(v) for v in pd.unique(long["variant"])]
    classifier_variant = classifier_variant_of(cfg, variants)
    windows_sha, detections, inputs = None, [], {}
    for variant in variants:
        sub = long[long["variant"] == variant]
        # the baseline-relative columns of a variant built with baselines (null in one without)
        extra = [n for n in BASELINE_FEATURE_NAMES if n in sub.columns and sub[n].notna().all()]
        features = wide_table(sub, list(feature_names), with_conditions=True)
        det_features = wide_table(sub, [*feature_names, *extra], with_conditions=True) if extra else features
        t = note(f"{variant}: features {len(features.meta)} rows x {features.X.shape[1]} columns "
                 f"({det_features.X.shape[1]} with the baseline-relative ones)", t)
        levels = features.levels()
        classifiers = variant == classifier_variant
        spectrum_levels = set(map(float, levels)) if set(det_cfg.supervised) & set(SPECTRUM_MODELS) else set()
        if classifiers:
            spectrum_levels |= {lv for u in plan(cfg, levels, features.channels) if u.model in SPECTRUM_MODELS
                                for lv in (u.train_snr_db, *u.test_snr_db)}
            if set(cfg.save_models.get("models", ())) & set(SPECTRUM_MODELS):
                spectrum_levels.add(float(levels.max()))
        spectrum_levels = sorted(spectrum_levels)
        raw_levels = sorted(map(float, levels)) if set(det_cfg.supervised) & set(detection.WINDOW_MODELS) else []
        spectra, raw = None, None
        if spectrum_levels or raw_levels:
            if windows_path is None:
                raise ParameterError("benchmark: a spectrum or raw-window model is configured but no windows file "
                                     "was given")
            windows_sha = windows_sha or sha256(windows_path)
            windows = pd.read_parquet(windows_path, filters=[("variant", "==", variant),
                                                             ("snr_db", "in", sorted({*spectrum_levels, *raw_levels}))])
            if spectrum_levels:
                spectra = wide_table(spectrum_long_table(windows[windows["snr_db"].isin(spectrum_levels)],
                                                         cfg.spectrum_orders),
                                     [f"order_{k}" for k in range(1, cfg.spectrum_orders + 1)])
                t = note(f"{variant}: spectra {len(spectra.meta)} rows x {spectra.X.shape[1]} columns", t)
            if raw_levels:
                raw = wide_table(*resampled_long_table(windows))
                t = note(f"{variant}: resampled windows {len(raw.meta)} rows x {raw.X.shape[1]} columns", t)
            del windows
        detections.append(detection.evaluate_detection(det_cfg, cfg, det_features, spectra, n_jobs=n_jobs, log=log,
                                                       windows=raw, variant=variant))
        t = note(f"{variant}: detection", t)
        if classifiers:
            inputs = {"features": features, "spectra": spectra}
    detections = pd.concat(detections, ignore_index=True)
    features, spectra = inputs["features"], inputs["spectra"]
    alphas = det_cfg.false_alarm_rates
    det_metrics = detection.detection_metrics(detections, alphas)
    pods = detection.pod_table(detections, alphas, det_cfg.pod_link, det_cfg.pod_scale)
    chosen = pd.concat([detection.best_detectors(det_metrics, a) for a in alphas])
    reference = det_metrics[(det_metrics["detector"] == det_cfg.reference[0])
                            & (det_metrics["channel_set"] == det_cfg.reference[1])]
    curves = detection.pod_curves(detections, pods, pd.concat([chosen, reference]))
    t = note(f"detection: {detections.groupby(detection.DETECTOR_KEYS).ngroups} detectors x levels", t)
    scores, confusion = evaluate(cfg, features, spectra, n_jobs=n_jobs, log=log)
    scores.insert(0, "variant", classifier_variant)
    confusion.insert(0, "variant", classifier_variant)
    t = note(f"evaluate ({classifier_variant}): {len(scores)} score rows", t)
    summary = summarize(scores)
    out_dir = Path(out_dir)
    provenance = {"dataset_sha256": dataset_sha, "windows_sha256": windows_sha, "benchmark_config": benchmark_config}
    depth_units = {"crack_depth_mm": "mm", "snr_db": "dB", "speed_rpm": "rpm", "input_torque_Nm": "N m"}
    paths = {
        "detections": write_parquet(detections, out_dir / "detections.parquet", provenance, units=depth_units),
        "detection_metrics": write_parquet(det_metrics, out_dir / "detection_metrics.parquet", provenance,
                                           units={"snr_db": "dB"}),
        "pod": write_parquet(pods, out_dir / "pod.parquet", provenance,
                             units={"snr_db": "dB", "a90_mm": "mm", "a90_95_mm": "mm", "bracket_low_mm": "mm",
                                    "bracket_high_mm": "mm"}),
        "pod_curves": write_parquet(curves, out_dir / "pod_curves.parquet", provenance,
                                    units={"snr_db": "dB", "depth_mm": "mm", "depth_95_mm": "mm"}),
        "scores": write_parquet(scores, out_dir / "scores.parquet", provenance,
                                units={"mae_mm": "mm", "fit_time_s": "s", "predict_time_s": "s",
                                       "snr_db": "dB", "train_snr_db": "dB"}),
        "confusion": write_parquet(confusion, out_dir / "confusion.parquet", provenance,
                                   units={"snr_db": "dB", "train_snr_db": "dB"}),
        "summary": write_parquet(summary, out_dir / "summary.parquet", provenance,
                                 units={"mae_mm_mean": "mm", "mae_mm_std": "mm", "snr_db": "dB",
                                        "train_snr_db": "dB", "total_fit_time_s": "s",
                                        "total_predict_time_s": "s"}),
    }
    with atomic_path(out_dir / "summary.md") as tmp:
        tmp.write_text(summary_markdown(summary, dataset_sha, detection.detection_markdown(
            det_metrics, pods, min(alphas), det_cfg.reference), classifier_variant))
    paths["summary_md"] = out_dir / "summary.md"
    saved = train_final_models(cfg, features, spectra, out_dir / "models", dataset_sha, windows_sha, n_jobs=n_jobs)
    (out_dir / "models" / "README.md").write_text(MODELS_README)
    note(f"models: {len(saved)} saved", t)
    paths["models"] = out_dir / "models"
    return paths
