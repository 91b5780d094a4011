"""The cross-speed protocol: train at constant speed and test under a varying speed, and the reverse.

A dataset with speed-profile operating points (rows whose ``profile`` is not ``constant``,
:data:`gearlib.ml.inputs.PROFILE_COLUMN`) has two domains: the constant-speed grid points and the
profile points (ramps, fluctuating speeds; every profile pooled). Users of test rigs meet the
shift between them (MCC5-THU's constant-speed and time-varying runs): a detector whose healthy
level moves with the speed's variation alarms on a healthy gear, a classifier trained at constant
speed misreads the other domain. ``benchmark.speed_shift`` (:class:`gearlib.ml.config.SpeedShiftConfig`)
sets what runs, on ``benchmark.classifier_variant`` at its cleanest noise level:

Folds (:func:`shift_splits`)
    Leave one specimen out (:func:`gearlib.ml.protocols.outer_splits`) over the rows of both domains:
    a fold trains on the *train domain's* rows of the other specimens and tests on the held-out
    specimen's rows of *both* domains, so the in-domain figure (the same domain, new gearbox) and
    the cross-domain one (the other domain, new gearbox) come from the same fit and the same test
    specimen; their difference is the domain shift alone. Specimen-disjoint as the benchmark's
    other protocols: the test specimen's runs, of either domain, are never in training.
Detectors (:func:`detect_shift`)
    The families of :mod:`gearlib.ml.detection` (indicator thresholds, one-class models, supervised
    detectors on the indicator table), their thresholds at each target false-alarm rate set on
    out-of-fold healthy windows of the *train* domain only. Per test domain: the detection rate,
    balanced accuracy, ROC AUC and the false-alarm rate met on the test domain's healthy windows
    (far from the target where the shift moves the healthy level).
Classifiers (:func:`classify_shift`)
    The crack-depth classes (task ``severity``, healthy and pitch-crack rows) and, where the dataset
    has tooth faults, the fault type (``fault_type``, every row): balanced accuracy per fold in each
    test domain.
Feature groups (``feature_groups``, :data:`gearlib.ml.config.FEATURE_GROUPS`)
    Each study runs on each group on its own: ``order_tracked`` (indicators of the time-synchronous
    average, resampled from the tacho pulses under a varying speed) against ``time_domain`` (the
    statistics of the raw window, which a varying speed smears).

:func:`speed_shift_benchmark` returns the tables :data:`COLUMNS` (``speed_shift_*.parquet``) and a status
(:data:`OK`, or :data:`NO_PROFILE_ROWS` with the tables empty); :func:`headline` picks the best
detector and classifier of each direction and feature group by their *in-domain* score (what a
user knows from the training domain) and puts their cross-domain figures beside it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Sequence, TextIO

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.metrics import balanced_accuracy_score

from gearlib.core.noise_levels import cleanest
from gearlib.core.parameters import ParameterError
from gearlib.core.progress import progress
from gearlib.ml.config import DIRECTIONS, BenchmarkConfig, SpeedShiftConfig
from gearlib.ml.detection import DETECTOR_KEYS, best_detectors, detection_metrics, jobs, run_job
from gearlib.ml.inputs import (CONSTANT, PROFILE_COLUMN, WideTable, constant_rows, other_faults,
                               pitch_crack_rows, wide_table)
from gearlib.ml.models import BASELINE_INDICATORS, build_model, fit_model, jsonable_params, param_grid, task_target
from gearlib.ml.protocols import Split, outer_splits

OK = "ok"
"""Status of a protocol that ran."""
NO_PROFILE_ROWS = "no_profile_rows"
"""Status of a dataset without speed-profile rows: the tables are empty."""
PROFILE = "profile"
"""The domain of the speed-profile rows (every profile pooled)."""
DOMAINS = (CONSTANT, PROFILE)
ALL_PROFILES = "all"
"""``test_profile`` of the profile domain's rows pooled over its profiles."""

_SHIFT = ["feature_group", "train_domain", "test_domain", "test_profile", "direction"]
COLUMNS: dict[str, list[str]] = {
    "speed_shift_detection": [*_SHIFT, *DETECTOR_KEYS, "fa_target", "false_alarm_rate", "detection_rate",
                              "balanced_accuracy", "roc_auc", "n_healthy_windows", "n_cracked_windows"],
    "speed_shift_classifiers": ["variant", *_SHIFT, "task", "model", "fold", "held_out", "n_train", "n_test",
                                "balanced_accuracy", "best_params"],
    "speed_shift_headline": ["variant", "feature_group", "direction", "kind", "task", "choice", "name", "fa_target",
                             "in_domain_balanced_accuracy", "cross_balanced_accuracy", "balanced_accuracy_drop",
                             "in_domain_false_alarm_rate", "cross_false_alarm_rate", "cross_detection_rate"],
}
"""The columns of each table of the protocol, in order. ``direction`` is the row's direction of
:data:`gearlib.ml.config.DIRECTIONS`, or ``in_domain`` where the test domain is the train domain."""
DESCRIPTIONS = {
    "feature_group": "the features the detector or classifier saw (gearlib.ml.config.FEATURE_GROUPS)",
    "train_domain": "constant: the constant-speed rows; profile: the speed-profile rows (every profile pooled)",
    "test_domain": "the domain of the test windows (the held-out specimen's)",
    "test_profile": "constant, all (the profile domain pooled) or the name of one speed profile",
    "direction": "constant_to_profile, profile_to_constant, or in_domain (test domain = train domain)",
    "false_alarm_rate": "healthy test windows alarmed at the threshold set for fa_target on the train domain",
    "balanced_accuracy": "detectors: (1 - false_alarm_rate + detection_rate) / 2; classifiers: sklearn's",
    "cross_balanced_accuracy": "the headline detector's or classifier's balanced accuracy on the other domain",
    "balanced_accuracy_drop": "in_domain_balanced_accuracy - cross_balanced_accuracy",
}
"""Descriptions of the columns whose meaning their name does not carry (the tables' metadata)."""
_COUNTS = ("fold", "n_train", "n_test", "n_healthy_windows", "n_cracked_windows")
_FLOATS = ("fa_target", "false_alarm_rate", "detection_rate", "balanced_accuracy", "roc_auc",
           "in_domain_balanced_accuracy", "cross_balanced_accuracy", "balanced_accuracy_drop",
           "in_domain_false_alarm_rate", "cross_false_alarm_rate", "cross_detection_rate")


def table(name: str, rows: pd.DataFrame | None = None) -> pd.DataFrame:
    """Table ``name`` of :data:`COLUMNS`: ``rows`` in its column order, or empty with its columns typed."""
    if rows is not None and len(rows):
        return rows[COLUMNS[name]].reset_index(drop=True)
    return pd.DataFrame({c: pd.Series(dtype="int64" if c in _COUNTS else "float64" if c in _FLOATS else "object")
                         for c in COLUMNS[name]})


def direction(train_domain: str, test_domain: str) -> str:
    """The direction of :data:`gearlib.ml.config.DIRECTIONS` from ``train_domain`` to ``test_domain``, or
    ``in_domain``."""
    if train_domain == test_domain:
        return "in_domain"
    return next(d for d, pair in DIRECTIONS.items() if pair == (train_domain, test_domain))


def run_profiles(table: pd.DataFrame) -> pd.Series:
    """Each run's profile (``run_id`` -> ``profile``; :data:`CONSTANT` for a table without the column)."""
    if PROFILE_COLUMN not in table.columns:
        return pd.Series(CONSTANT, index=pd.unique(table["run_id"]))
    return table.groupby("run_id", sort=False)[PROFILE_COLUMN].first()


def shift_splits(meta: pd.DataFrame, domain: np.ndarray, train_domain: str) -> list[Split]:
    """Leave-one-specimen-out folds of ``meta``'s rows that train on the ``train_domain`` rows only.

    ``domain`` is each row's domain (:data:`DOMAINS`). A fold's ``test`` holds every row of its held-out
    specimen, of both domains; folds whose training rows would be empty are left out.
    """
    out = []
    for split in outer_splits(meta, "leave_one_specimen_out"):
        train = split.train[domain[split.train] == train_domain]
        if len(train):
            out.append(Split(split.fold, train, split.test, split.held_out))
    return out


def group_columns(features: Sequence[str]) -> list[str]:
    """The table columns a feature group needs: its features and, for NA4 and NB4, the variances
    :class:`gearlib.ml.models.TrainingBaseline` re-normalises them with."""
    companions = [BASELINE_INDICATORS[f] for f in features if f in BASELINE_INDICATORS]
    return [*features, *(c for c in companions if c not in features)]


def _domain_tables(rows: pd.DataFrame, scfg: SpeedShiftConfig) -> dict[str, WideTable]:
    """Per feature group, the wide table (with conditions) of ``rows`` at the cleanest noise level."""
    level = cleanest(rows["noise_level"])
    rows = rows[(rows["noise_level"] == level).to_numpy()]
    out = {}
    for group, features in scfg.feature_groups.items():
        columns = group_columns(features)
        missing = [c for c in columns if c not in rows.columns]
        if missing:
            raise ParameterError(f"benchmark.speed_shift.feature_groups.{group}: the dataset has no features "
                                 f"{missing}")
        out[group] = wide_table(rows, columns, with_conditions=True)
    return out


def _domains(wide: WideTable, profiles: pd.Series) -> tuple[np.ndarray, np.ndarray]:
    """Each row's domain and profile name."""
    profile = wide.meta["run_id"].map(profiles).to_numpy(dtype=object)
    return np.where(profile == CONSTANT, CONSTANT, PROFILE), profile


def _test_views(domain: np.ndarray, profile: np.ndarray) -> list[tuple[str, str, np.ndarray]]:
    """(test domain, test profile, rows) of every test view: each domain whole and, where the profile
    domain holds two profiles or more, each profile on its own."""
    views = [(CONSTANT, CONSTANT, domain == CONSTANT), (PROFILE, ALL_PROFILES, domain == PROFILE)]
    names = list(pd.unique(profile[domain == PROFILE]))
    if len(names) > 1:
        views += [(PROFILE, str(p), profile == p) for p in names]
    return views


def detect_shift(cfg: BenchmarkConfig, scfg: SpeedShiftConfig, tables: dict[str, WideTable], profiles: pd.Series,
                 train_domains: Sequence[str], variant: str, n_jobs: int = 1,
                 log: TextIO | None = None) -> pd.DataFrame:
    """The detectors of ``scfg.detection`` on each feature group, trained on each of ``train_domains``:
    the ``speed_shift_detection`` rows (pooled metrics per detector and test view)."""
    todo, labels, tags = [], [], []
    for group, wide in tables.items():
        det = replace(scfg.detection, indicators=scfg.feature_groups[group])
        level = wide.levels()[0]
        meta, X = wide.block(level, "all")
        domain, _ = _domains(wide, profiles)
        for train_domain, job in ((t, j) for t in train_domains
                                  for j in jobs(det, [level], wide.channels, ["standard"], variant)):
            splits = shift_splits(meta, domain, train_domain)
            todo.append(delayed(run_job)(job, det, cfg, meta, X, splits, cfg.seed))
            labels.append(f"speed shift: {group}, trained on {train_domain}: {job.label()}")
            tags.append((group, train_domain))
    results = progress(Parallel(n_jobs=n_jobs, return_as="generator")(todo), labels, log, "speed shift detection")
    out = []
    for (group, train_domain), rows in zip(tags, results):
        profile = rows["run_id"].map(profiles).to_numpy(dtype=object)
        domain = np.where(profile == CONSTANT, CONSTANT, PROFILE)
        for test_domain, test_profile, view in _test_views(domain, profile):
            sub = rows[view]
            if not len(sub):
                continue
            counts = (sub.assign(cracked=sub["crack_depth_mm"] > 0).groupby(DETECTOR_KEYS, sort=False)["cracked"]
                      .agg(n_cracked_windows="sum", n="size").reset_index())
            counts["n_healthy_windows"] = counts.pop("n") - counts["n_cracked_windows"]
            metrics = detection_metrics(sub, scfg.detection.false_alarm_rates).merge(counts, on=DETECTOR_KEYS)
            out.append(metrics.assign(feature_group=group, train_domain=train_domain, test_domain=test_domain,
                                      test_profile=test_profile, direction=direction(train_domain, test_domain)))
    return table("speed_shift_detection", pd.concat(out, ignore_index=True) if out else None)


def _fit_fold(task: str, model: str, columns: list[str], X: np.ndarray, y: np.ndarray, runs: np.ndarray,
              split: Split, views: list, cfg: BenchmarkConfig, scfg: SpeedShiftConfig) -> list[dict]:
    """Fit one classifier on one fold's training rows and score it on each test view of its test rows."""
    fitted, params = fit_model(build_model(model, task, cfg.seed, columns), param_grid(scfg, model, task),
                               X[split.train], y[split.train], runs[split.train], task, cfg)
    rows = []
    for test_domain, test_profile, view in views:
        test = split.test[view[split.test]]
        if len(test):
            rows.append({"test_domain": test_domain, "test_profile": test_profile, "fold": split.fold,
                         "held_out": split.held_out, "n_train": len(split.train), "n_test": len(test),
                         "balanced_accuracy": float(balanced_accuracy_score(y[test], fitted.predict(X[test]))),
                         "best_params": jsonable_params(params)})
    return rows


def classify_shift(cfg: BenchmarkConfig, scfg: SpeedShiftConfig, tables: dict[str, dict[str, WideTable]],
                   profiles: pd.Series, train_domains: Sequence[str], variant: str, n_jobs: int = 1,
                   log: TextIO | None = None) -> pd.DataFrame:
    """The classifiers of ``scfg.models`` on each task's tables (task -> feature group -> table),
    trained on each of ``train_domains``: the ``speed_shift_classifiers`` rows (one per fold and test view)."""
    todo, labels, tags = [], [], []
    for task, groups in tables.items():
        for group, wide in groups.items():
            meta, X = wide.block(wide.levels()[0], "all")
            domain, profile = _domains(wide, profiles)
            views = _test_views(domain, profile)
            y, runs, Xn = task_target(meta, task), meta["run_id"].to_numpy(), X.to_numpy(float)
            for train_domain in train_domains:
                for split in shift_splits(meta, domain, train_domain):
                    for model in scfg.models:
                        todo.append(delayed(_fit_fold)(task, model, list(X.columns), Xn, y, runs, split, views, cfg,
                                                       scfg))
                        labels.append(f"speed shift: {task} / {model} / {group}, trained on {train_domain}, "
                                      f"fold {split.held_out}")
                        tags.append({"task": task, "model": model, "feature_group": group,
                                     "train_domain": train_domain})
    results = progress(Parallel(n_jobs=n_jobs, return_as="generator")(todo), labels, log, "speed shift classifiers")
    rows = [{**tag, **row, "variant": variant, "direction": direction(tag["train_domain"], row["test_domain"])}
            for tag, fold_rows in zip(tags, results) for row in fold_rows]
    return table("speed_shift_classifiers", pd.DataFrame(rows) if rows else None)


def _pooled(frame: pd.DataFrame, train_domain: str, test_domain: str) -> pd.DataFrame:
    """The rows of ``frame`` trained on ``train_domain`` and tested on the whole of ``test_domain``."""
    whole = frame["test_profile"].isin([CONSTANT, ALL_PROFILES])
    return frame[(frame["train_domain"] == train_domain) & (frame["test_domain"] == test_domain) & whole]


def headline(detection: pd.DataFrame, classifiers: pd.DataFrame, scfg: SpeedShiftConfig, variant: str
             ) -> pd.DataFrame:
    """Per feature group and direction: the best detector (at the smallest target false-alarm rate)
    and the reference, and the best classifier of each task, with their in-domain and cross-domain
    figures (the ``speed_shift_headline`` rows).

    The best is chosen by its in-domain balanced accuracy (ties: ROC AUC, then name,
    :func:`gearlib.ml.detection.best_detectors`; a classifier by its mean over folds): what the train
    domain shows, so the cross-domain figure is not chosen on the data it reports.
    """
    alpha = min(scfg.detection.false_alarm_rates)
    ref_name, ref_channel = scfg.detection.reference
    rows = []
    at = detection[np.isclose(detection["fa_target"], alpha)] if len(detection) else detection
    for d in scfg.directions:
        train, test = DIRECTIONS[d]
        for group in scfg.feature_groups:
            inside = _pooled(at[at["feature_group"] == group], train, train) if len(at) else at
            cross = _pooled(at[at["feature_group"] == group], train, test) if len(at) else at
            if len(inside) and len(cross):
                best = best_detectors(inside, alpha, ["feature_group"])
                ref = inside[(inside["detector"] == ref_name) & (inside["channel_set"] == ref_channel)
                             & (inside["family"] == "threshold") & (inside["baseline"] == "global")]
                for choice, chosen in (("best", best), ("reference", ref)):
                    for r in chosen.merge(cross, on=[*DETECTOR_KEYS, "fa_target"], suffixes=("", "_x")).itertuples():
                        rows.append({"variant": variant, "feature_group": group, "direction": d, "kind": "detector",
                                     "task": "detection", "choice": choice,
                                     "name": f"{r.detector} of {r.channel_set} ({r.family}, {r.baseline})",
                                     "fa_target": alpha, "in_domain_balanced_accuracy": r.balanced_accuracy,
                                     "cross_balanced_accuracy": r.balanced_accuracy_x,
                                     "in_domain_false_alarm_rate": r.false_alarm_rate,
                                     "cross_false_alarm_rate": r.false_alarm_rate_x,
                                     "cross_detection_rate": r.detection_rate_x})
            groups = classifiers[classifiers["feature_group"] == group] if len(classifiers) else classifiers
            for task in pd.unique(groups["task"]) if len(groups) else []:
                of_task = groups[groups["task"] == task]
                means = {side: _pooled(of_task, train, domain).groupby("model", sort=False)["balanced_accuracy"].mean()
                         for side, domain in (("in", train), ("cross", test))}
                both = [m for m in means["in"].index if m in means["cross"].index]
                if both:
                    model = max(both, key=lambda m: (means["in"][m], -scfg.models.index(m)))
                    rows.append({"variant": variant, "feature_group": group, "direction": d, "kind": "classifier",
                                 "task": task, "choice": "best", "name": model, "fa_target": np.nan,
                                 "in_domain_balanced_accuracy": means["in"][model],
                                 "cross_balanced_accuracy": means["cross"][model],
                                 "in_domain_false_alarm_rate": np.nan, "cross_false_alarm_rate": np.nan,
                                 "cross_detection_rate": np.nan})
    out = pd.DataFrame(rows)
    if len(out):
        out["balanced_accuracy_drop"] = out["in_domain_balanced_accuracy"] - out["cross_balanced_accuracy"]
    return table("speed_shift_headline", out if len(out) else None)


def speed_shift_benchmark(cfg: BenchmarkConfig, scfg: SpeedShiftConfig, rows: pd.DataFrame, variant: str,
                          n_jobs: int = 1, log: TextIO | None = None) -> tuple[dict[str, pd.DataFrame], str]:
    """The cross-speed protocol on one variant's rows (constant and profile): its tables
    (:data:`COLUMNS`) and status (:data:`OK`, or :data:`NO_PROFILE_ROWS` with the tables empty)."""
    profiles = run_profiles(rows)
    if len(constant_rows(rows)) == len(rows):
        return {name: table(name) for name in COLUMNS}, NO_PROFILE_ROWS
    train_domains = [dom for dom in DOMAINS if any(DIRECTIONS[d][0] == dom for d in scfg.directions)]
    crack = pitch_crack_rows(rows)
    for dom in DOMAINS:
        in_domain = crack[(crack["run_id"].map(profiles) == CONSTANT) == (dom == CONSTANT)]
        healthy = in_domain[in_domain["crack_depth_mm"] == 0]
        # each fold leaves a specimen out: a threshold is calibrated on the other specimens' healthy runs (>= 2)
        per_specimen = healthy.groupby("specimen")["run_id"].nunique()
        fewest = int((per_specimen.sum() - per_specimen).min()) if per_specimen.size > 1 else 0
        if fewest < 2 or (in_domain["crack_depth_mm"] > 0).sum() == 0:
            raise ParameterError(f"benchmark.speed_shift: the {dom} rows need, with any one specimen left out, two "
                                 f"healthy runs or more, and cracked runs (healthy runs per specimen "
                                 f"{per_specimen.to_dict()}, {int((in_domain['crack_depth_mm'] > 0).sum())} cracked "
                                 "rows): more specimens or profile operating points (grid.profile_torques_Nm)")
    crack_tables = _domain_tables(crack, scfg)
    detection = detect_shift(cfg, scfg, crack_tables, profiles, train_domains, variant, n_jobs, log)
    tasks = {"severity": crack_tables} if "severity" in scfg.tasks else {}
    if "fault_type" in scfg.tasks and other_faults(rows):
        tasks["fault_type"] = _domain_tables(rows, scfg)
    classifiers = classify_shift(cfg, scfg, tasks, profiles, train_domains, variant, n_jobs, log)
    return {"speed_shift_detection": detection, "speed_shift_classifiers": classifiers,
            "speed_shift_headline": headline(detection, classifiers, scfg, variant)}, OK
