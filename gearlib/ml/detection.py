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
supervised (``linear``, ``random_forest``, ``spectrum_linear``, ... of :mod:`gearlib.ml.models`)
    Classifiers trained on healthy and cracked training runs (class weights balanced, tuned on
    group-aware inner folds as in the classifier benchmark); score = their decision function.
``minirocket``
    A raw-signal model from time-series classification: MiniRocket (Dempster et al. 2021, from
    ``aeon``) on every channel of the raw windows, resampled to the same number of samples per
    pinion revolution at every speed (:func:`gearlib.ml.inputs.resampled_long_table`), then
    standardised features and a ridge classifier (``RidgeClassifierCV``, balanced class weights;
    :func:`gearlib.ml.models.ridge_detector`); score = its decision function. Its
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
:class:`gearlib.ml.models.TrainingBaseline`). ``condition``: each feature minus the mean of the healthy
training windows of the same torque and speed, divided by the pooled within-condition standard
deviation, as a monitoring system that learned each operating condition would
(:class:`gearlib.ml.detectors.ConditionBaseline`).

Outputs: per window and detector the score and the alarm at each alpha (:func:`run_job`,
:func:`evaluate_detection`); per detector and noise level the balanced accuracy, false-alarm rate,
detection rate, ROC AUC and recall per crack depth (:func:`detection_metrics`) and the hit/miss POD
of :mod:`gearlib.ml.pod` (:func:`pod_table`). The detectors and their thresholds are in
:mod:`gearlib.ml.detectors`, the settings in :class:`gearlib.ml.config.DetectionConfig`, the text
the summary, the dataset card and the HTML page show in :mod:`gearlib.ml.findings`.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product
from typing import Sequence, TextIO

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.metrics import roc_auc_score

from gearlib.core.noise_levels import clean_first, noise_sort_key
from gearlib.core.parameters import ParameterError
from gearlib.core.progress import progress
from gearlib.ml import pod
from gearlib.ml.config import PROTOCOL, SUPERVISED, WINDOW_MODELS, BenchmarkConfig, DetectionConfig
from gearlib.ml.detectors import HealthyDetector, calibrated_scores, inner_groups
from gearlib.ml.inputs import WideTable
from gearlib.ml.models import (
    SPECTRUM_MODELS,
    build_model,
    decision_score,
    fit_model,
    minirocket_features,
    param_grid,
    ridge_detector,
    task_target,
)
from gearlib.ml.protocols import outer_splits
from gearlib.signals.features import BASELINE_FEATURE_NAMES

DETECTOR_KEYS = ["variant", "folds", "features", "detector", "family", "channel_set", "baseline", "protocol",
                 "noise_level"]
"""Columns that name one detector at one noise level in every output table."""


def alarm_column(alpha: float) -> str:
    """Name of the alarm column at target false-alarm rate ``alpha``: ``alarm_fa_0.01``."""
    return f"alarm_fa_{alpha:g}"


# ---------------------------------------------------------------------------------------------
# The detection benchmark
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Job:
    family: str          # threshold | one of ONE_CLASS | one of SUPERVISED
    channel_set: str
    baseline: str
    noise_level: str
    folds: str = "group_by_run"       # one of FOLDS
    feature_set: str = "standard"     # one of FEATURE_SETS
    variant: str = ""                 # the dataset variant of the table

    def label(self) -> str:
        return (f"{self.variant + ': ' if self.variant else ''}{self.family} {self.channel_set} {self.baseline} "
                f"{self.noise_level}, {self.feature_set} features, {self.folds} folds")


def jobs(cfg: DetectionConfig, levels: Sequence[str], channels: Sequence[str],
         feature_sets: Sequence[str] | None = None, variant: str = "") -> list[_Job]:
    """Every (family, channel set, baseline, noise level, folds, feature set) the config asks for.

    ``feature_sets`` (default the config's) limits them to those the table holds. The raw-signal
    and spectrum models see no indicator table, so they run with the ``standard`` set only; the
    ``specimen_baseline`` set runs with the normalisations of ``baselines_with_specimen``.
    """
    out = []
    sets = [c for cs in cfg.one_class_channel_sets for c in (channels if cs == "each" else [cs])]
    for folds, fset, lv in product(cfg.folds, feature_sets or cfg.feature_sets, clean_first(levels)):
        baselines = cfg.baselines_with_specimen if fset == "specimen_baseline" else cfg.baselines
        out.extend(_Job("threshold", "each", b, lv, folds, fset, variant) for b in baselines)
        for kind, b in product(cfg.one_class, baselines):
            out.extend(_Job(kind, cs, b, lv, folds, fset, variant) for cs in sets)
        out.extend(_Job(m, "all", "global", lv, folds, fset, variant) for m in cfg.supervised
                   if fset == "standard" or m not in (*SPECTRUM_MODELS, *WINDOW_MODELS))
    return out


def table_feature_sets(cfg: DetectionConfig, features: WideTable, variant: str = "") -> list[str]:
    """The configured feature sets that ``features`` holds: ``specimen_baseline`` only where it has
    baseline-relative columns (a variant built with ``baseline.enabled``)."""
    has_baseline = any(c.rsplit("__", 1)[-1] in BASELINE_FEATURE_NAMES for c in features.X.columns)
    feature_sets = [f for f in cfg.feature_sets if f == "standard" or has_baseline]
    if not feature_sets:
        raise ParameterError("detection: benchmark.detection.feature_sets lists only specimen_baseline, and the "
                             f"table{' of variant ' + variant if variant else ''} has no baseline-relative features")
    return feature_sets


def _feature_columns(columns: Sequence[str], channel_set: str, indicators: Sequence[str]) -> list[str]:
    return [c for c in columns if "__" in c and c.rsplit("__", 1)[1] in indicators
            and (channel_set == "all" or c.split("__", 1)[0] == channel_set)]


def _standard_only(X: pd.DataFrame) -> pd.DataFrame:
    """``X`` without its baseline-relative feature columns (the ``standard`` feature set)."""
    return X[[c for c in X.columns if "__" not in c or c.rsplit("__", 1)[1] not in BASELINE_FEATURE_NAMES]]


def run_job(job: _Job, cfg: DetectionConfig, bench: BenchmarkConfig, meta: pd.DataFrame, X: pd.DataFrame,
            splits: list, seed: int) -> pd.DataFrame:
    """Scores and alarms of one job's detectors on every outer fold, one row per test window."""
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
                      protocol=PROTOCOL[job.family], noise_level=job.noise_level)


def detection_metrics(detections: pd.DataFrame, alphas: Sequence[float], severity: str = "crack_depth_mm",
                      unit: str = "mm") -> pd.DataFrame:
    """Per detector, noise level and target false-alarm rate: pooled test metrics.

    Columns: :data:`DETECTOR_KEYS`, ``fa_target``, ``false_alarm_rate`` (healthy test windows
    alarmed), ``detection_rate`` (cracked test windows alarmed), ``balanced_accuracy`` (their
    mean complement, (1 - FAR + DR) / 2), ``roc_auc`` (mean over folds of the fold's ROC AUC:
    scores of different folds come from different fits), and ``recall_<q>mm`` per crack depth.

    ``severity`` names the column that is 0 on healthy windows and the fault's size on the others,
    ``unit`` its unit in the recall columns' names (``recall_<s><unit>``): the crack depth [mm] by
    default, ``severity`` for the windows of one fault type and the healthy ones
    (:mod:`gearlib.ml.fault_types`).
    """
    out = []
    for key, g in detections.groupby(DETECTOR_KEYS, sort=False):
        cracked = g[severity].to_numpy() > 0
        # arrays, not Series: the same AUC, without scikit-learn's dataframe checks (most of its time here)
        aucs = [roc_auc_score(f[severity].to_numpy() > 0, f["score"].to_numpy()) for _, f in g.groupby("fold")
                if 0 < (f[severity] > 0).sum() < len(f)]
        for a in alphas:
            alarm = g[alarm_column(a)].to_numpy()
            far, dr = float(alarm[~cracked].mean()), float(alarm[cracked].mean())
            row = dict(zip(DETECTOR_KEYS, key), fa_target=a, false_alarm_rate=far, detection_rate=dr,
                       balanced_accuracy=(1.0 - far + dr) / 2.0, roc_auc=float(np.mean(aucs)) if aucs else np.nan)
            for q, r in g.assign(alarm=alarm).groupby(severity)["alarm"].mean().items():
                if q > 0:
                    row[f"recall_{q:g}{unit}"] = float(r)
            out.append(row)
    return pd.DataFrame(out)


def pod_table(detections: pd.DataFrame, alphas: Sequence[float], link: str = "logit",
              scale: str = "log", severity: str = "crack_depth_mm", suffix: str = "_mm") -> pd.DataFrame:
    """Hit/miss POD fit per detector, noise level and target false-alarm rate (:func:`gearlib.ml.pod.fit_pod`).

    Each cracked test window is one inspection (each is tested once, in its outer fold). Columns:
    :data:`DETECTOR_KEYS`, ``fa_target``, ``status``, ``a90_mm``, ``a90_95_mm``,
    ``bracket_low_mm``/``bracket_high_mm`` (separated data), ``b0``, ``b1``.

    ``severity`` names the size the POD is fitted against (0 on healthy windows, which are left
    out), ``suffix`` the ending of the columns in its unit: the crack depth [mm] by default.
    """
    out = []
    cracked = detections[detections[severity] > 0]
    for key, g in cracked.groupby(DETECTOR_KEYS, sort=False):
        for a in alphas:
            f = pod.fit_pod(g[severity].to_numpy(), g[alarm_column(a)].to_numpy(), link, scale)
            out.append({**dict(zip(DETECTOR_KEYS, key)), "fa_target": a, "status": f.status,
                        f"a90{suffix}": f.a90, f"a90_95{suffix}": f.a90_95, f"bracket_low{suffix}": f.bracket[0],
                        f"bracket_high{suffix}": f.bracket[1], "b0": f.b0, "b1": f.b1, "link": link, "scale": scale})
    return pd.DataFrame(out)


BEST_KEYS = ["variant", "folds", "features", "protocol", "noise_level"]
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
                      ascending=[*[True for _ in keys], False, False, True, True, True], key=noise_sort_key)
    return m.groupby(keys, sort=False).head(1).reset_index(drop=True)


def evaluate_detection(cfg: DetectionConfig, bench: BenchmarkConfig, features: WideTable,
                       spectra: WideTable | None = None, n_jobs: int = 1, log: TextIO | None = None,
                       windows: WideTable | None = None, variant: str = "") -> pd.DataFrame:
    """Every detector job on the outer folds of ``cfg.folds``: one row per (detector, test window).

    Parameters
    ----------
    cfg : DetectionConfig
    bench : gearlib.ml.config.BenchmarkConfig
        Folds, seed and the supervised models' grids.
    features : gearlib.ml.inputs.WideTable
        Made ``with_conditions``.
    spectra : gearlib.ml.inputs.WideTable, optional
        Order spectra of the raw windows, for ``spectrum_linear`` (at every noise level).
    windows : gearlib.ml.inputs.WideTable, optional
        The raw windows resampled to one length (:func:`gearlib.ml.inputs.resampled_long_table`), for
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
    levels = features.levels()
    todo = jobs(cfg, levels, features.channels, table_feature_sets(cfg, features, variant), variant)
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
        return (*blocks[job.noise_level], splits[job.folds])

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


def recall_columns(metrics: pd.DataFrame) -> list[str]:
    """The ``recall_<q>mm`` columns, by depth."""
    cols = [c for c in metrics.columns if c.startswith("recall_")]
    return sorted(cols, key=lambda c: float(c[len("recall_"):-2]))
