"""Crack detection as condition monitoring does it: alarms at a fixed false-alarm rate.

Every detector turns a window's features into an anomaly score (larger = more likely cracked)
and alarms when the score exceeds a threshold set for a target false-alarm rate alpha on healthy
*training* runs only. Detectors:

``threshold``
    One condition indicator of one channel (FM4, NA4, NB4, M6A, M8A, ER, kurtosis, SER, ...):
    the textbook alarm, indicator above its healthy (1 - alpha) quantile.
``mahalanobis``
    Squared Mahalanobis distance (Hotelling's T² statistic) of the standardised indicators of a
    channel set from the healthy mean, with the healthy covariance
    (``sklearn.covariance.EmpiricalCovariance``; its pseudo-inverse handles collinear indicators).
    The alarm limit is the empirical quantile, not the F-distribution limit, as the indicators
    are not Gaussian.
``isolation_forest``, ``one_class_svm``, ``elliptic_envelope``
    scikit-learn's one-class models on the same standardised indicators; score = minus their
    normality score.
supervised (``linear``, ``random_forest``, ``spectrum_linear``, ... of :mod:`gearlib.ml.benchmark`)
    Classifiers trained on healthy and cracked training runs (class weights balanced, tuned on
    group-aware inner folds as in the classifier benchmark); score = their decision function.
``minirocket``
    A raw-signal model from time-series classification: MiniRocket (Dempster et al. 2021, from
    ``aeon``) on every channel of the raw windows, resampled to the same number of samples per
    pinion revolution at every speed (:func:`gearlib.ml.benchmark.resampled_long_table`), then
    standardised features and a ridge classifier (``RidgeClassifierCV``, balanced class weights;
    :func:`ridge_detector`); score = its decision function. Its
    convolution biases (MiniRocket's only fitted parameters, set without labels) are fitted once
    per outer fold on that fold's training windows; the inner refits of the threshold
    calibration reuse them.

Protocols. The outer folds (``folds``, :func:`gearlib.ml.protocols.outer_splits`) are those of
``group_by_run`` or ``leave_one_specimen_out`` (one gear pair, its whole growth history, held out:
a new gearbox); each run is tested exactly once. Threshold and one-class detectors use
``healthy_only``: they see the *healthy* training runs of a fold and nothing else, and are tested
on the fold's held-out healthy and cracked runs. Supervised detectors use ``group_by_run``: they
see every training run (the column ``protocol`` names this training regime).

Feature sets (``features``). ``standard``: the window's own features. ``specimen_baseline``:
relative to the specimen's own healthy baseline record (a variant built with baselines,
:mod:`gearlib.signals.features`); the healthy-only detectors take the ``baseline_indicators`` in place
of the ``indicators``, the classifiers every feature of both sets. A row's baseline-relative
features come from its own specimen's baseline only, so a held-out specimen brings no
information into training.

Thresholds. A detector's threshold for alpha is the (1 - alpha) empirical quantile (``higher``
order statistic) of *out-of-fold* scores of the healthy training windows: the training runs are
split again into ``inner_folds`` run groups, each scored by the detector fitted without it, so a
fitted detector is never calibrated on windows it was fitted on. The detector is then refitted on
every training run of the fold; the test runs are never seen by either step.

Baselines (``baseline``). ``global``: the features as the dataset gives them (NA4 and NB4
re-normalised by the healthy training variance of their channel and operating condition,
:class:`gearlib.ml.benchmark.TrainingBaseline`). ``condition``: each feature minus the mean of the healthy
training windows of the same torque and speed, divided by the pooled within-condition standard
deviation, as a monitoring system that learned each operating condition would
(:class:`ConditionBaseline`).

Outputs: per window and detector the score and the alarm at each alpha (:func:`detect`); per
detector and noise level the balanced accuracy, false-alarm rate, detection rate, ROC AUC and
recall per crack depth (:func:`detection_metrics`) and the hit/miss POD of :mod:`gearlib.ml.pod`
(:func:`pod_table`).
"""

from __future__ import annotations

import importlib.util
import warnings
from dataclasses import dataclass
from itertools import product
from typing import Callable, Sequence

import numpy as np
import pandas as pd
from sklearn.base import clone
from sklearn.covariance import EllipticEnvelope, EmpiricalCovariance
from sklearn.ensemble import IsolationForest
from sklearn.metrics import roc_auc_score
from sklearn.model_selection import StratifiedGroupKFold
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import OneClassSVM

from gearlib.ml import pod
from gearlib.core.parameters import ParameterError

ONE_CLASS = ("mahalanobis", "isolation_forest", "one_class_svm", "elliptic_envelope")
"""Multivariate detectors fitted on healthy windows only."""
SUPERVISED = ("linear", "knn", "svm_rbf", "random_forest", "hist_gb", "spectrum_linear", "minirocket")
"""Supervised detectors (models of :mod:`gearlib.ml.benchmark`; ``spectrum_linear`` on the order spectra of
the raw windows, ``minirocket`` on the raw windows, the others on the feature table)."""
WINDOW_MODELS = ("minirocket",)
"""Supervised detectors on the raw windows."""
RIDGE_ALPHAS = np.logspace(-3, 3, 10)
"""Ridge penalties searched by ``minirocket``'s classifier (the MiniRocket paper's grid)."""
BASELINES = ("global", "condition")
PROTOCOL = {"threshold": "healthy_only", **{m: "healthy_only" for m in ONE_CLASS},
            **{m: "group_by_run" for m in SUPERVISED}}
"""Training protocol of each detector family."""
FOLDS = ("group_by_run", "leave_one_specimen_out")
"""Outer folds of the detection benchmark (:func:`gearlib.ml.protocols.outer_splits`)."""
FEATURE_SETS = ("standard", "specimen_baseline")
"""``standard``: the features of the window alone; ``specimen_baseline``: the healthy-only
detectors on the baseline-relative indicators (``baseline_indicators``, of
:data:`gearlib.signals.features.BASELINE_FEATURE_NAMES`) in place of ``indicators``, the classifiers on
the window's features and the baseline-relative ones."""
DETECTOR_KEYS = ["variant", "folds", "features", "detector", "family", "channel_set", "baseline", "protocol",
                 "snr_db"]
"""Columns that name one detector at one noise level in every output table."""


def alarm_column(alpha: float) -> str:
    """Name of the alarm column at target false-alarm rate ``alpha``: ``alarm_fa_0.01``."""
    return f"alarm_fa_{alpha:g}"


# ---------------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DetectionConfig:
    """The ``benchmark.detection`` section of the config (see ``config/config.yaml``)."""

    false_alarm_rates: tuple[float, ...] = (0.01, 0.05)
    indicators: tuple[str, ...] = ("fm4", "na4", "nb4", "m6a", "m8a", "er", "kurtosis", "ser")
    one_class: tuple[str, ...] = ONE_CLASS
    one_class_channel_sets: tuple[str, ...] = ("all", "dte")
    supervised: tuple[str, ...] = ("linear", "spectrum_linear")
    baselines: tuple[str, ...] = BASELINES
    pod_link: str = "logit"
    pod_scale: str = "log"
    reference: tuple[str, str] = ("fm4", "dte")
    minirocket_kernels: int = 10000
    folds: tuple[str, ...] = ("leave_one_specimen_out",)
    feature_sets: tuple[str, ...] = FEATURE_SETS
    baseline_indicators: tuple[str, ...] = ("na4_star", "nb4_star", "residual_bl_kurtosis", "difference_bl_kurtosis",
                                            "residual_bl_energy", "difference_bl_energy", "delta_fm4", "delta_ser")
    baselines_with_specimen: tuple[str, ...] = ("global",)

    @classmethod
    def from_dict(cls, section: dict | None, feature_names: Sequence[str]) -> "DetectionConfig":
        """Validate the section (``None``: every default) against the dataset's feature names."""
        section = dict(section or {})
        known = {f for f in cls.__dataclass_fields__}
        bad = sorted(set(section) - known)
        if bad:
            raise ParameterError(f"benchmark.detection: unknown keys {bad}; allowed {sorted(known)}")
        from gearlib.signals.features import BASELINE_FEATURE_NAMES

        cfg = cls(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in section.items()})
        for what, names, allowed in (("indicators", cfg.indicators, tuple(feature_names)),
                                     ("one_class", cfg.one_class, ONE_CLASS),
                                     ("supervised", cfg.supervised, SUPERVISED),
                                     ("baselines", cfg.baselines, BASELINES),
                                     ("folds", cfg.folds, FOLDS),
                                     ("feature_sets", cfg.feature_sets, FEATURE_SETS),
                                     ("baseline_indicators", cfg.baseline_indicators, BASELINE_FEATURE_NAMES),
                                     ("baselines_with_specimen", cfg.baselines_with_specimen, cfg.baselines)):
            wrong = [n for n in names if n not in allowed]
            if wrong:
                raise ParameterError(f"benchmark.detection.{what}: {wrong} not in the allowed {allowed}")
        if not cfg.indicators:
            raise ParameterError("benchmark.detection.indicators: at least one indicator is needed")
        if not cfg.folds or not cfg.feature_sets:
            raise ParameterError("benchmark.detection: folds and feature_sets need at least one value each")
        if not cfg.false_alarm_rates or any(not 0.0 < a < 0.5 for a in cfg.false_alarm_rates):
            raise ParameterError(f"benchmark.detection.false_alarm_rates must lie in (0, 0.5), "
                                 f"got {list(cfg.false_alarm_rates)}")
        if len(cfg.reference) != 2 or cfg.reference[0] not in cfg.indicators:
            raise ParameterError(f"benchmark.detection.reference must be [indicator, channel] with the indicator "
                                 f"in indicators, got {list(cfg.reference)}")
        if "minirocket" in cfg.supervised and importlib.util.find_spec("aeon") is None:
            raise ParameterError("benchmark.detection.supervised lists minirocket, which needs aeon: "
                                 'pip install -e ".[timeseries]"')
        if not 84 <= cfg.minirocket_kernels <= 100000:
            raise ParameterError(f"benchmark.detection.minirocket_kernels must lie in [84, 100000] (84 "
                                 f"kernels a dilation), got {cfg.minirocket_kernels}")
        if cfg.pod_link not in pod.LINKS or cfg.pod_scale not in pod.SCALES:
            raise ParameterError(f"benchmark.detection: pod_link must be one of {pod.LINKS}, pod_scale one "
                                 f"of {pod.SCALES}")
        return cfg


# ---------------------------------------------------------------------------------------------
# Detectors fitted on healthy windows
# ---------------------------------------------------------------------------------------------

class ConditionBaseline:
    """Features relative to the healthy baseline of their operating condition.

    ``fit`` takes healthy windows only: per condition (rows of ``cond``) the mean of each
    feature, and the within-condition standard deviation pooled over conditions. ``transform``
    gives (x - mean of the row's condition) / pooled std; a condition without healthy training
    windows falls back to the mean over all of them.
    """

    def fit(self, X: np.ndarray, cond: np.ndarray) -> "ConditionBaseline":
        keys, inverse = np.unique(cond, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        self.conditions_ = keys
        self.means_ = np.array([X[inverse == i].mean(axis=0) for i in range(len(keys))])
        resid = X - self.means_[inverse]
        dof = max(len(X) - len(keys), 1)
        self.scale_ = np.sqrt((resid ** 2).sum(axis=0) / dof)
        self.scale_[self.scale_ <= 0] = 1.0  # a constant feature stays 0
        self.fallback_ = X.mean(axis=0)
        return self

    def transform(self, X: np.ndarray, cond: np.ndarray) -> np.ndarray:
        mean = np.tile(self.fallback_, (len(X), 1))
        for c, m in zip(self.conditions_, self.means_):
            mean[np.all(cond == c, axis=1)] = m
        return (X - mean) / self.scale_


def _one_class_model(kind: str, seed: int):
    if kind == "mahalanobis":
        return EmpiricalCovariance()
    if kind == "isolation_forest":
        return IsolationForest(n_estimators=100, random_state=seed)
    if kind == "one_class_svm":
        return OneClassSVM(kernel="rbf", gamma="scale", nu=0.05)
    if kind == "elliptic_envelope":
        return EllipticEnvelope(random_state=seed)
    raise ParameterError(f"one-class detector must be one of {ONE_CLASS}, got {kind!r}")


class HealthyDetector:
    """A detector fitted on healthy windows only: scores of the selected features.

    Parameters
    ----------
    kind : str
        ``"threshold"`` (one score per selected feature: the feature itself) or one of
        :data:`ONE_CLASS` (one score from all selected features).
    columns : sequence of str
        Names of X's columns: ``<channel>__<feature>``, then the condition columns
        (:data:`gearlib.ml.benchmark.CONDITION_COLUMNS`), as :meth:`gearlib.ml.benchmark.WideTable.block` gives them.
    use : sequence of str
        The feature columns scored.
    baseline : str
        ``"global"`` or ``"condition"`` (see the module docstring).
    seed : int
    """

    def __init__(self, kind: str, columns: Sequence[str], use: Sequence[str], baseline: str, seed: int):
        from gearlib.ml.benchmark import CONDITION_COLUMNS

        self.kind, self.baseline, self.seed = kind, baseline, seed
        self.columns = tuple(columns)
        self.n_cond = len(CONDITION_COLUMNS)
        features = list(self.columns[:-self.n_cond])
        self.index = [features.index(u) for u in use]

    def _features(self, X: np.ndarray) -> np.ndarray:
        Xb = self.na4_.transform(X)
        if self.baseline == "condition":
            Xb = self.condition_.transform(Xb, X[:, -self.n_cond:])
        return Xb[:, self.index]

    def fit(self, X: np.ndarray) -> "HealthyDetector":
        from gearlib.ml.benchmark import TrainingBaseline

        X = np.asarray(X, dtype=float)
        self.na4_ = TrainingBaseline(self.columns).fit(X, np.zeros(len(X), dtype=int))
        if self.baseline == "condition":
            self.condition_ = ConditionBaseline().fit(self.na4_.transform(X), X[:, -self.n_cond:])
        if self.kind != "threshold":
            with warnings.catch_warnings():
                # MinCovDet warns when the healthy windows' covariance is near singular
                warnings.simplefilter("ignore", RuntimeWarning)
                warnings.simplefilter("ignore", UserWarning)
                self.model_ = Pipeline([("scale", StandardScaler()),
                                        ("model", _one_class_model(self.kind, self.seed))]).fit(self._features(X))
        return self

    def score(self, X: np.ndarray) -> np.ndarray:
        """Anomaly score of each row (larger = less like the healthy training windows); for
        ``threshold`` one column per selected feature."""
        F = self._features(np.asarray(X, dtype=float))
        if self.kind == "threshold":
            return F
        Z = self.model_[:-1].transform(F)
        model = self.model_[-1]
        if self.kind == "mahalanobis":
            return model.mahalanobis(Z)
        return -model.score_samples(Z)


# ---------------------------------------------------------------------------------------------
# Thresholds from out-of-fold healthy scores
# ---------------------------------------------------------------------------------------------

def threshold(healthy_scores: np.ndarray, alpha: float) -> np.ndarray:
    """Alarm threshold for false-alarm rate ``alpha``: the (1 - alpha) quantile of healthy scores.

    The ``higher`` order statistic, so at most a fraction alpha of these scores exceeds it; of
    each column for 2-D scores (rows = windows).
    """
    s = np.asarray(healthy_scores, dtype=float)
    if s.size == 0 or not np.all(np.isfinite(s)):
        raise ParameterError("threshold: the healthy calibration scores are empty or not finite")
    return np.quantile(s, 1.0 - alpha, method="higher", axis=0)


def inner_groups(runs: np.ndarray, strata: np.ndarray, n_splits: int, seed: int) -> list[tuple]:
    """Stratified group k-fold of the training rows by run (``StratifiedGroupKFold``)."""
    n = min(n_splits, np.unique(runs).size)
    if n < 2:
        raise ParameterError("threshold calibration needs at least 2 training runs")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # few runs per stratum: folds are as even as can be
        return list(StratifiedGroupKFold(n_splits=n, shuffle=True, random_state=seed)
                    .split(np.zeros(len(runs)), strata, runs))


def calibrated_scores(fit: Callable, score: Callable, X_train: np.ndarray, healthy: np.ndarray,
                      folds: list[tuple], X_test: np.ndarray, alphas: Sequence[float], fitted=None
                      ) -> tuple[np.ndarray, dict[float, np.ndarray]]:
    """Test scores of a detector fitted on the training rows, and its thresholds.

    Parameters
    ----------
    fit : callable
        ``fit(rows) -> fitted`` for positional training rows.
    score : callable
        ``score(fitted, X) -> scores``.
    X_train : ndarray
        Training rows (all of them; ``fit`` decides which it uses).
    healthy : ndarray of bool
        Healthy training rows: their out-of-fold scores set the thresholds.
    folds : list of (train, test)
        Inner folds of the training rows (positions).
    X_test : ndarray
    alphas : sequence of float
    fitted : optional
        The detector already fitted on every training row (else ``fit`` fits it).

    Returns
    -------
    scores : ndarray
        Scores of ``X_test`` by the detector fitted on every training row (2-D if ``score``
        gives one column per detector).
    thresholds : dict
        alpha -> threshold (one per column).
    """
    oof = None
    for inner_train, inner_test in folds:
        s = score(fit(inner_train), X_train[inner_test])
        if oof is None:
            oof = np.full((len(X_train), *s.shape[1:]), np.nan)
        oof[inner_test] = s
    calib = oof[healthy]
    if fitted is None:
        fitted = fit(np.arange(len(X_train)))
    return score(fitted, X_test), {a: threshold(calib, a) for a in alphas}


# ---------------------------------------------------------------------------------------------
# The detection benchmark
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Job:
    family: str          # threshold | one of ONE_CLASS | one of SUPERVISED
    channel_set: str
    baseline: str
    snr_db: float
    folds: str = "group_by_run"       # one of FOLDS
    feature_set: str = "standard"     # one of FEATURE_SETS
    variant: str = ""                 # the dataset variant of the table

    def label(self) -> str:
        return (f"{self.variant + ': ' if self.variant else ''}{self.family} {self.channel_set} {self.baseline} "
                f"{self.snr_db:g} dB, {self.feature_set} features, {self.folds} folds")


def jobs(cfg: DetectionConfig, levels: Sequence[float], channels: Sequence[str],
         feature_sets: Sequence[str] | None = None, variant: str = "") -> list[_Job]:
    """Every (family, channel set, baseline, noise level, folds, feature set) the config asks for.

    ``feature_sets`` (default the config's) limits them to those the table holds. The raw-signal
    and spectrum models see no indicator table, so they run with the ``standard`` set only; the
    ``specimen_baseline`` set runs with the normalisations of ``baselines_with_specimen``.
    """
    from gearlib.ml.benchmark import SPECTRUM_MODELS

    out = []
    sets = [c for cs in cfg.one_class_channel_sets for c in (channels if cs == "each" else [cs])]
    for folds, fset, lv in product(cfg.folds, feature_sets or cfg.feature_sets, sorted(levels, reverse=True)):
        baselines = cfg.baselines_with_specimen if fset == "specimen_baseline" else cfg.baselines
        out.extend(_Job("threshold", "each", b, lv, folds, fset, variant) for b in baselines)
        for kind, b in product(cfg.one_class, baselines):
            out.extend(_Job(kind, cs, b, lv, folds, fset, variant) for cs in sets)
        out.extend(_Job(m, "all", "global", lv, folds, fset, variant) for m in cfg.supervised
                   if fset == "standard" or m not in (*SPECTRUM_MODELS, *WINDOW_MODELS))
    return out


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
    from sklearn.linear_model import RidgeClassifierCV

    return Pipeline([("scale", StandardScaler()),
                     ("model", RidgeClassifierCV(alphas=RIDGE_ALPHAS, class_weight="balanced"))])


def _feature_columns(columns: Sequence[str], channel_set: str, indicators: Sequence[str]) -> list[str]:
    return [c for c in columns if "__" in c and c.rsplit("__", 1)[1] in indicators
            and (channel_set == "all" or c.split("__", 1)[0] == channel_set)]


def _standard_only(X: pd.DataFrame) -> pd.DataFrame:
    """``X`` without its baseline-relative feature columns (the ``standard`` feature set)."""
    from gearlib.signals.features import BASELINE_FEATURE_NAMES

    return X[[c for c in X.columns if "__" not in c or c.rsplit("__", 1)[1] not in BASELINE_FEATURE_NAMES]]


def run_job(job: _Job, cfg: DetectionConfig, bench, meta: pd.DataFrame, X: pd.DataFrame,
            splits: list, seed: int) -> pd.DataFrame:
    """Scores and alarms of one job's detectors on every outer fold, one row per test window."""
    from gearlib.ml.benchmark import build_model, decision_score, fit_model, param_grid, task_target

    if job.feature_set == "standard":
        X = _standard_only(X)
    columns = list(X.columns)
    Xn = X.to_numpy(float)
    y = task_target(meta, "detection")
    runs = meta["run_id"].to_numpy()
    cond = meta[["speed_rpm", "input_torque_Nm"]].to_numpy(float)
    cond_code = np.unique(cond, axis=0, return_inverse=True)[1].ravel()
    # the healthy-only detectors of the specimen_baseline set see the baseline-relative indicators in place
    # of the window's own (the thresholds on those would repeat the standard set's; the multivariate
    # ones keep their number of inputs); the classifiers see every feature of both
    indicators = cfg.baseline_indicators if job.feature_set == "specimen_baseline" else cfg.indicators
    use = _feature_columns(columns, job.channel_set if job.family != "threshold" else "all", indicators)
    if not use and job.family not in SUPERVISED:
        raise ParameterError(f"detection: no indicator columns for channel set {job.channel_set!r}")
    keep = ["run_id", "window_id", "crack_depth_mm", "speed_rpm", "input_torque_Nm",
            *(["specimen"] if "specimen" in meta.columns else [])]
    rows = []
    for split in splits:
        tr, te = split.train, split.test
        if job.family in WINDOW_MODELS:  # X: every channel's resampled window, channel by channel
            n_channels = len({c.split("__", 1)[0] for c in columns})
            F = minirocket_features(Xn.reshape(len(Xn), n_channels, -1), tr, cfg.minirocket_kernels, seed)
            sub_X, sub_y = F[tr], y[tr]

            def fit(rows, sub_X=sub_X, sub_y=sub_y):
                return ridge_detector().fit(sub_X[rows], sub_y[rows])

            s, thr = calibrated_scores(fit, decision_score, sub_X, sub_y == 0,
                                       inner_groups(runs[tr], y[tr], bench.inner_folds, seed), F[te],
                                       cfg.false_alarm_rates)
        elif job.family in SUPERVISED:  # every training run; inner folds stratified by class
            # the feature table carries the operating condition for the NA4/NB4 baseline step
            est = build_model(job.family, "detection", seed, columns if "speed_rpm" in columns else None)
            fitted, params = fit_model(est, param_grid(bench, job.family, "detection"), Xn[tr], y[tr], runs[tr],
                                       "detection", bench)
            sub_X, sub_y = Xn[tr], y[tr]

            def fit(rows, est=est, params=params, sub_X=sub_X, sub_y=sub_y):
                return clone(est).set_params(**params).fit(sub_X[rows], sub_y[rows])

            s, thr = calibrated_scores(fit, decision_score, sub_X, sub_y == 0,
                                       inner_groups(runs[tr], y[tr], bench.inner_folds, seed), Xn[te],
                                       cfg.false_alarm_rates, fitted)
        else:  # healthy only: the healthy training runs and nothing else
            h = tr[y[tr] == 0]
            sub_X = Xn[h]

            def fit(rows, sub_X=sub_X):
                return HealthyDetector(job.family, columns, use, job.baseline, seed).fit(sub_X[rows])

            s, thr = calibrated_scores(fit, lambda d, Z: d.score(Z), sub_X, np.ones(len(h), bool),
                                       inner_groups(runs[h], cond_code[h], bench.inner_folds, seed), Xn[te],
                                       cfg.false_alarm_rates)
        s = s.reshape(len(te), -1)
        names = ([(u.split("__", 1)[0], u.rsplit("__", 1)[1]) for u in use] if job.family == "threshold"
                 else [(job.channel_set, job.family)])
        for k, (channel, name) in enumerate(names):
            block = meta.loc[te, keep].assign(
                fold=split.fold, detector=name, channel_set=channel, score=s[:, k],
                **{alarm_column(a): s[:, k] > np.ravel(t)[k] for a, t in thr.items()},
                **{f"threshold_fa_{a:g}": float(np.ravel(t)[k]) for a, t in thr.items()})
            rows.append(block)
    out = pd.concat(rows, ignore_index=True)
    return out.assign(variant=job.variant, folds=job.folds, features=job.feature_set, family=job.family,
                      baseline=job.baseline,
                      protocol=PROTOCOL[job.family], snr_db=job.snr_db)


def detection_metrics(detections: pd.DataFrame, alphas: Sequence[float]) -> pd.DataFrame:
    """Per detector, noise level and target false-alarm rate: pooled test metrics.

    Columns: :data:`DETECTOR_KEYS`, ``fa_target``, ``false_alarm_rate`` (healthy test windows
    alarmed), ``detection_rate`` (cracked test windows alarmed), ``balanced_accuracy`` (their
    mean complement, (1 - FAR + DR) / 2), ``roc_auc`` (mean over folds of the fold's ROC AUC:
    scores of different folds come from different fits), and ``recall_<q>mm`` per crack depth.
    """
    out = []
    for key, g in detections.groupby(DETECTOR_KEYS, sort=False):
        cracked = g["crack_depth_mm"].to_numpy() > 0
        aucs = [roc_auc_score(f["crack_depth_mm"] > 0, f["score"]) for _, f in g.groupby("fold")
                if 0 < (f["crack_depth_mm"] > 0).sum() < len(f)]
        for a in alphas:
            alarm = g[alarm_column(a)].to_numpy()
            far, dr = float(alarm[~cracked].mean()), float(alarm[cracked].mean())
            row = dict(zip(DETECTOR_KEYS, key), fa_target=a, false_alarm_rate=far, detection_rate=dr,
                       balanced_accuracy=(1.0 - far + dr) / 2.0, roc_auc=float(np.mean(aucs)) if aucs else np.nan)
            for q, r in g.assign(alarm=alarm).groupby("crack_depth_mm")["alarm"].mean().items():
                if q > 0:
                    row[f"recall_{q:g}mm"] = float(r)
            out.append(row)
    return pd.DataFrame(out)


def pod_table(detections: pd.DataFrame, alphas: Sequence[float], link: str = "logit",
              scale: str = "log") -> pd.DataFrame:
    """Hit/miss POD fit per detector, noise level and target false-alarm rate (:func:`gearlib.ml.pod.fit_pod`).

    Each cracked test window is one inspection (each is tested once, in its outer fold). Columns:
    :data:`DETECTOR_KEYS`, ``fa_target``, ``status``, ``a90_mm``, ``a90_95_mm``,
    ``bracket_low_mm``/``bracket_high_mm`` (separated data), ``b0``, ``b1``.
    """
    out = []
    cracked = detections[detections["crack_depth_mm"] > 0]
    for key, g in cracked.groupby(DETECTOR_KEYS, sort=False):
        for a in alphas:
            f = pod.fit_pod(g["crack_depth_mm"].to_numpy(), g[alarm_column(a)].to_numpy(), link, scale)
            out.append({**dict(zip(DETECTOR_KEYS, key)), "fa_target": a, "status": f.status,
                        "a90_mm": f.a90, "a90_95_mm": f.a90_95, "bracket_low_mm": f.bracket[0],
                        "bracket_high_mm": f.bracket[1], "b0": f.b0, "b1": f.b1, "link": link, "scale": scale})
    return pd.DataFrame(out)


BEST_KEYS = ["variant", "folds", "features", "protocol", "snr_db"]
"""What :func:`best_detectors` picks one detector for."""


def best_detectors(metrics: pd.DataFrame, alpha: float, keys: Sequence[str] = BEST_KEYS) -> pd.DataFrame:
    """Per ``keys`` (variant, folds, feature set, protocol and noise level), the detector with the
    highest balanced accuracy at ``alpha``.

    Ties are broken by ROC AUC, then by name. Chosen on the same test folds it is scored on, so
    the best of many detectors is optimistic; a single pre-specified detector is not.
    """
    keys = list(keys)
    m = metrics[np.isclose(metrics["fa_target"], alpha)]
    m = m.sort_values([*keys, "balanced_accuracy", "roc_auc", "detector", "channel_set", "baseline"],
                      ascending=[*[k != "snr_db" for k in keys], False, False, True, True, True])
    return m.groupby(keys, sort=False).head(1).reset_index(drop=True)


def evaluate_detection(cfg: DetectionConfig, bench, features, spectra=None, n_jobs: int = 1,
                       log=None, windows=None, variant: str = "") -> pd.DataFrame:
    """Every detector job on the outer folds of ``cfg.folds``: one row per (detector, test window).

    Parameters
    ----------
    cfg : DetectionConfig
    bench : gearlib.ml.benchmark.BenchmarkConfig
        Folds, seed and the supervised models' grids.
    features : gearlib.ml.benchmark.WideTable
        Made ``with_conditions``.
    spectra : gearlib.ml.benchmark.WideTable, optional
        Order spectra of the raw windows, for ``spectrum_linear`` (at every noise level).
    windows : gearlib.ml.benchmark.WideTable, optional
        The raw windows resampled to one length (:func:`gearlib.ml.benchmark.resampled_long_table`), for
        :data:`WINDOW_MODELS` (at every noise level).
    n_jobs : int
        Parallel jobs; results do not depend on it.
    log : file, optional
        Receives a progress line per finished job.
    variant : str
        The dataset variant of these tables (the ``variant`` column of the result).

    The ``specimen_baseline`` feature set runs where ``features`` holds baseline-relative
    columns (a variant built with ``baseline.enabled``), else only ``standard``.
    """
    from joblib import Parallel, delayed

    from gearlib.signals.features import BASELINE_FEATURE_NAMES
    from gearlib.ml.benchmark import SPECTRUM_MODELS
    from gearlib.core.progress import progress
    from gearlib.ml.protocols import outer_splits

    levels = features.levels()
    has_baseline = any(c.rsplit("__", 1)[-1] in BASELINE_FEATURE_NAMES for c in features.X.columns)
    feature_sets = [f for f in cfg.feature_sets if f == "standard" or has_baseline]
    if not feature_sets:
        raise ParameterError("detection: benchmark.detection.feature_sets lists only specimen_baseline, and the "
                             f"table{' of variant ' + variant if variant else ''} has no baseline-relative features")
    todo = jobs(cfg, levels, features.channels, feature_sets, variant)
    inputs = {}
    for source, kind, models in ((features, "features", ()), (spectra, "spectra", SPECTRUM_MODELS),
                                 (windows, "windows", WINDOW_MODELS)):
        if models and not any(j.family in models for j in todo):
            continue
        if source is None or set(source.levels()) != set(levels):
            raise ParameterError(f"detection: {', '.join(models)} needs the {kind} at every noise level")
        blocks = {lv: source.block(lv, "all") for lv in levels}
        # Folds from the first level: every level holds the same rows in the same order.
        splits = {f: outer_splits(blocks[levels[0]][0], f, bench.outer_folds, bench.seed) for f in cfg.folds}
        inputs[kind] = (blocks, splits)

    def args(job):
        kind = ("spectra" if job.family in SPECTRUM_MODELS else "windows" if job.family in WINDOW_MODELS
                else "features")
        blocks, splits = inputs[kind]
        return (*blocks[job.snr_db], splits[job.folds])

    splits = inputs["features"][1]
    results = Parallel(n_jobs=n_jobs, return_as="generator")(
        delayed(run_job)(j, cfg, bench, *args(j), bench.seed) for j in todo)
    labels = [f"detection: {j.label()} ({len(splits[j.folds])} folds)" for j in todo]
    return pd.concat(list(progress(results, labels, log, "detection")), ignore_index=True)


def pod_curves(detections: pd.DataFrame, pods: pd.DataFrame, chosen: pd.DataFrame,
               probabilities: Sequence[float] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95)) -> pd.DataFrame:
    """Fitted POD curve and its lower 95 % confidence band for the ``chosen`` detectors.

    ``chosen`` has :data:`DETECTOR_KEYS` and ``fa_target``; detectors whose fit has no curve
    (separated, all hit, no hit) are left out. Columns: the keys, ``pod``, ``depth_mm`` (a_p),
    ``depth_95_mm`` (its one-sided 95 % upper bound, inf where the likelihood leaves it open).
    """
    keys = [*DETECTOR_KEYS, "fa_target"]
    rows = []
    sel = pods.merge(chosen[keys].drop_duplicates(), on=keys)
    sel = sel[sel["status"].isin(pod.FITTED)]
    wanted = sel[DETECTOR_KEYS].drop_duplicates()
    cracked = detections[detections["crack_depth_mm"] > 0].merge(wanted, on=DETECTOR_KEYS)
    groups = dict(list(cracked.groupby(DETECTOR_KEYS, sort=False)))
    for r in sel.itertuples(index=False):
        g = groups[tuple(getattr(r, k) for k in DETECTOR_KEYS)]
        fit = pod.fit_pod(g["crack_depth_mm"].to_numpy(), g[alarm_column(r.fa_target)].to_numpy(), r.link, r.scale)
        band = pod.confidence_band(fit, probabilities)
        rows.append(band.rename(columns={"depth": "depth_mm", "depth_95": "depth_95_mm"})
                    .assign(**{k: getattr(r, k) for k in keys}))
    cols = [*keys, "pod", "depth_mm", "depth_95_mm"]
    return pd.concat(rows, ignore_index=True)[cols] if rows else pd.DataFrame(columns=cols)


def a90_text(row) -> str:
    """a90 of a POD row as a table cell, never extrapolated (see :data:`gearlib.ml.pod.STATUSES`)."""
    depths = "tested depths"
    if row["status"] == "fitted":
        return f"{row['a90_mm']:.3f}"
    if row["status"] == "separated":
        if not np.isfinite(row["bracket_high_mm"]):
            return f"not reached inside the {depths} (hits and misses separate)"
        return f"in ({row['bracket_low_mm']:g}, {row['bracket_high_mm']:g}] mm (hits and misses separate)"
    if row["status"] == "all_hit":
        return "≤ smallest tested depth (every crack found)"
    if row["status"] == "below_grid":
        return "< smallest tested depth"
    if row["status"] == "beyond_grid":
        return f"not reached inside the {depths}"
    if row["status"] == "not_increasing":
        return "POD does not rise with depth"
    return "no crack found"


def a90_95_text(row) -> str:
    """a90/95 of a POD row as a table cell."""
    if row["status"] in ("fitted", "below_grid"):
        return f"{row['a90_95_mm']:.3f}" if np.isfinite(row["a90_95_mm"]) else "beyond the tested depths"
    return "—"


def capability_table(metrics: pd.DataFrame, pods: pd.DataFrame, rows: pd.DataFrame) -> pd.DataFrame:
    """Readable table of ``rows`` (metric rows) with their a90 and a90/95 cells."""
    keys = [*DETECTOR_KEYS, "fa_target"]
    m = rows.merge(pods, on=keys, how="left")
    out = m[["variant", "folds", "features", "protocol", "snr_db", "detector", "channel_set", "baseline",
             "balanced_accuracy", "false_alarm_rate", "detection_rate", "roc_auc"]].copy()
    out["snr_db"] = [f"{v:g}" for v in out["snr_db"]]
    out["a90 [mm]"] = [a90_text(r) for _, r in m.iterrows()]
    out["a90/95 [mm]"] = [a90_95_text(r) for _, r in m.iterrows()]
    return out


def _markdown(df: pd.DataFrame) -> list[str]:
    def cell(v):
        return f"{v:.3f}" if isinstance(v, (float, np.floating)) else str(v)
    lines = ["| " + " | ".join(map(str, df.columns)) + " |", "|" + "---|" * df.shape[1]]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in df.itertuples(index=False)]
    return lines + [""]


def recall_columns(metrics: pd.DataFrame) -> list[str]:
    """The ``recall_<q>mm`` columns, by depth."""
    cols = [c for c in metrics.columns if c.startswith("recall_")]
    return sorted(cols, key=lambda c: float(c[len("recall_"):-2]))


HEADLINE_KEYS = ["variant", "folds", "features", "snr_db"]
"""The headline table's rows: the best detector over both training protocols for each."""


def headline_table(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """a90 per variant: the best detector of each variant, folds, feature set and noise level at ``alpha``."""
    best = best_detectors(metrics, alpha, HEADLINE_KEYS)
    order = {v: i for i, v in enumerate(pd.unique(metrics["variant"]))}
    best = (best.assign(_order=best["variant"].map(order))
            .sort_values(["_order", "folds", "features", "snr_db"], ascending=[True, True, True, False])
            .drop(columns="_order"))
    t = capability_table(metrics, pods, best)
    return t[["variant", "folds", "features", "snr_db", "a90 [mm]", "a90/95 [mm]", "balanced_accuracy", "roc_auc",
              "detector", "channel_set", "baseline", "protocol"]]


def variants_sentence(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float) -> str:
    """What the variants' difference (realistic errors against idealised gears) does to detection:
    the best balanced accuracy and a90 of each variant, per feature set and noise level, on the
    ``leave_one_specimen_out`` folds if present (a new gearbox), as Markdown bullets."""
    best = best_detectors(metrics, alpha, HEADLINE_KEYS)
    variants = list(pd.unique(metrics["variant"]))
    if len(variants) < 2:
        return ""
    folds = "leave_one_specimen_out" if "leave_one_specimen_out" in set(best["folds"]) else best["folds"].iloc[0]
    best = best.merge(pods, on=[*DETECTOR_KEYS, "fa_target"], how="left")
    lines = [f"What the variants do to detection (best detector, {alpha:.0%} false alarms, {folds} folds; "
             f"balanced accuracy and a90 [mm], {' → '.join(variants)}):", ""]
    for fset in pd.unique(best["features"]):
        sel = best[(best["folds"] == folds) & (best["features"] == fset)]
        cells = []
        for lv in sorted(pd.unique(sel["snr_db"]), reverse=True):
            at = {r["variant"]: r for _, r in sel[sel["snr_db"] == lv].iterrows()}
            cells.append(f"{lv:g} dB " + " → ".join(
                f"{at[v]['balanced_accuracy']:.3f} (a90 {a90_text(at[v])})" if v in at else "— (no such features)"
                for v in variants))
        lines.append(f"- `{fset}` features: " + "; ".join(cells))
    return "\n".join(lines)


def detection_markdown(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float,
                       reference: tuple[str, str], level: int = 2) -> str:
    """The detection-capability section of ``summary.md`` (and of the dataset card).

    It leads with a90 per variant (:func:`headline_table`) and what the variants' difference
    does to detection, then per variant the best detector per protocol, the reference, the best
    of each family and the detection rate per crack depth.

    Parameters
    ----------
    metrics, pods : DataFrame
        :func:`detection_metrics` and :func:`pod_table`.
    alpha : float
        Target false-alarm rate of the headline tables.
    reference : (detector, channel)
        The pre-specified textbook detector reported beside the best.
    level : int
        Markdown level of the section's heading; its sub-headings are one level below.
    """
    h, sub, subsub = "#" * level, "#" * (level + 1), "#" * (level + 2)
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    lines = [f"{h} Detection capability (target false-alarm rate {alpha:.0%})", "",
             "Each detector alarms when its score exceeds a threshold set on out-of-fold scores of the "
             "healthy *training* runs for the target false-alarm rate; the test runs never set a threshold. "
             "Folds: `group_by_run` (no run on both sides) or `leave_one_specimen_out` (one gear pair, its "
             "whole crack growth history, held out: a new gearbox). Features: `standard` (each window "
             "alone) or `specimen_baseline` (with the window's change from its own specimen's healthy "
             "baseline record: NA4*, NB4*, residual and difference signals of TSA minus the baseline's TSA, "
             "each indicator's change). `healthy_only` detectors (indicator thresholds, Mahalanobis / "
             "Hotelling T², one-class models) see healthy training runs only; `group_by_run` detectors are "
             "classifiers trained on healthy and cracked runs. Balanced accuracy = (1 − false-alarm rate + "
             "detection rate) / 2 on the test runs; a90 is the crack depth found with probability 0.9 and "
             "a90/95 its one-sided 95 % likelihood-ratio upper bound (MIL-HDBK-1823A hit/miss, logit in ln "
             "depth), never extrapolated beyond the tested depths.", "",
             f"{sub} a90 per variant: the best detector", ""]
    lines += _markdown(headline_table(metrics, pods, alpha))
    lines += ["The best of many detectors is chosen on the same test folds it is scored on, so its "
              "figures are optimistic by the selection; the textbook reference below is fixed in advance.", ""]
    sentence = variants_sentence(metrics, pods, alpha)
    if sentence:
        lines += [sentence, ""]
    rec = recall_columns(metrics)
    for variant in pd.unique(metrics["variant"]):
        m = metrics[metrics["variant"] == variant]
        best = best_detectors(m, alpha)
        va = at[at["variant"] == variant]
        ref = va[(va["detector"] == reference[0]) & (va["channel_set"] == reference[1])
                 & (va["baseline"] == "global") & (va["features"] == "standard")]
        lines += [f"{sub} Variant `{variant}`", "", f"{subsub} Best detector per protocol and noise level", ""]
        lines += _markdown(capability_table(m, pods, best))
        if len(ref):
            lines += [f"{subsub} Reference: {reference[0]} of {reference[1]}, fixed in advance", ""]
            lines += _markdown(capability_table(m, pods, ref.sort_values(["folds", "snr_db"], ascending=[True, False])))
        per_family = (va.sort_values(["balanced_accuracy", "roc_auc"], ascending=False)
                      .groupby(["family", "snr_db"], sort=False).head(1)
                      .sort_values(["snr_db", "balanced_accuracy"], ascending=[False, False]))
        lines += [f"{subsub} Best of each detector family", ""]
        lines += _markdown(capability_table(m, pods, per_family))
        lines += [f"{subsub} Where detection fails: detection rate per crack depth of the best detectors", ""]
        lines += _markdown(best[["folds", "features", "protocol", "snr_db", "detector", "channel_set",
                                 "false_alarm_rate", *rec]]
                           .assign(snr_db=[f"{v:g}" for v in best["snr_db"]])
                           .rename(columns={c: c[len("recall_"):].replace("mm", " mm") for c in rec}))
        lines += [_gap_sentence(best, rec), ""]
    return "\n".join(lines)


def _gap_sentence(best: pd.DataFrame, rec: list[str]) -> str:
    """What keeps the best detector from perfect detection, from its own numbers."""
    if not len(best) or not rec:
        return ""
    per_level = (best.sort_values("balanced_accuracy", ascending=False).groupby("snr_db").head(1)
                 .sort_values("snr_db", ascending=False))
    top = per_level.iloc[0]
    weak = [c[len("recall_"):-2] for c in rec if top[c] < 0.5]
    parts = [f"At {top['snr_db']:g} dB the best detector ({top['detector']}, {top['channel_set']}, "
             f"{top['protocol']}, {top['features']} features, {top['folds']} folds) finds {top[rec[-1]]:.0%} of the {rec[-1][len('recall_'):-2]} mm windows but "
             f"{top[rec[0]]:.0%} of the {rec[0][len('recall_'):-2]} mm ones"]
    if weak:
        parts.append(f"cracks of {', '.join(weak)} mm are found in fewer than half of the windows: the gap to "
                     "perfect detection is the small cracks, whose signature stays inside the healthy scatter "
                     "(variation between runs and sensor noise) at this false-alarm rate")
    if len(per_level) > 1:
        low = per_level.iloc[-1]
        parts.append(f"at {low['snr_db']:g} dB the best balanced accuracy falls to {low['balanced_accuracy']:.3f} "
                     f"(from {top['balanced_accuracy']:.3f}): noise buries more of the signature")
    return "; ".join(parts) + "."
