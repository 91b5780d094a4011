"""The classifier benchmark: the plan of (task, model, protocol, channel set, noise level), its folds, its scores.

Every unit of the plan is fitted on the training rows of each outer fold of its protocol
(:func:`gearlib.ml.protocols.outer_splits`), with its hyperparameters chosen on inner folds by
run (:func:`gearlib.ml.models.fit_model`), and scored on the fold's test rows at each test noise
level: accuracy, balanced accuracy, macro F1 and ROC AUC for classification, MAE and R² for the
regression, and the confusion matrix.

Deterministic: the same dataset, config and seed give the same scores, confusion matrices and
``summary.md``, whatever ``n_jobs`` (every splitter and model has a fixed ``random_state``). Not
byte-identical: the fit and predict times (:data:`gearlib.ml.config.TIME_COLUMNS`, also summed in
``summary.parquet``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from itertools import product
from typing import Sequence, TextIO

import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.metrics import (
    accuracy_score,
    balanced_accuracy_score,
    confusion_matrix,
    f1_score,
    mean_absolute_error,
    r2_score,
    roc_auc_score,
)

from gearlib.core.noise_levels import clean_first, cleanest, noise_rank
from gearlib.core.parameters import ParameterError
from gearlib.core.progress import progress
from gearlib.ml.config import BenchmarkConfig, Experiment
from gearlib.ml.inputs import WideTable
from gearlib.ml.models import (
    FAULT_TASKS,
    MODELS,
    REGRESSION_TASKS,
    SPECTRUM_MODELS,
    TASKS,
    build_model,
    class_name,
    decision_score,
    fit_model,
    jsonable_params,
    param_grid,
    task_target,
)
from gearlib.ml.protocols import PROTOCOLS, outer_splits


@dataclass(frozen=True)
class _Unit:
    task: str
    model: str
    protocol: str
    channel_set: str
    train_noise_level: str
    test_noise_levels: tuple[str, ...]


def plan(cfg: BenchmarkConfig, levels: Sequence[str], channels: Sequence[str]) -> list[_Unit]:
    """Every (task, model, protocol, channel set, train level) the config asks for, without repeats."""
    clean = cleanest(levels)
    merged: dict[tuple, set] = {}
    for exp in cfg.experiments:
        sets = []
        for cs in exp.channel_sets:
            sets.extend(channels if cs == "each" else [cs])
        train_levels = clean_first(levels) if exp.noise_levels == "all" else [clean]
        for task, model, protocol, cs in product(exp.tasks, exp.models, exp.protocols, sets):
            if protocol == "train_clean_test_noisy":
                merged.setdefault((task, model, protocol, cs, clean), set()).update(levels)
            else:
                for lv in train_levels:
                    merged.setdefault((task, model, protocol, cs, lv), set()).add(lv)
    return [_Unit(*k, tuple(clean_first(v))) for k, v in sorted(merged.items(), key=lambda kv: _unit_order(kv[0]))]


def _unit_order(key: tuple) -> tuple:
    task, model, protocol, cs, lv = key
    return ((*TASKS, *FAULT_TASKS).index(task), MODELS.index(model), PROTOCOLS.index(protocol), cs, noise_rank(lv))


def _scores(task: str, y_true: np.ndarray, y_pred: np.ndarray, score: np.ndarray | None = None) -> dict[str, float]:
    nan = float("nan")
    if task in REGRESSION_TASKS:  # mae_mm: the crack depth's; fault_severity's in its fault's unit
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
    for noise_level, (X_test, y_test) in tests.items():
        t0 = time.perf_counter()
        y_pred = fitted.predict(X_test)
        predict_time = time.perf_counter() - t0
        score = decision_score(fitted, X_test) if unit.task == "detection" else None
        score_rows.append({
            "task": unit.task, "model": unit.model, "protocol": unit.protocol, "channel_set": unit.channel_set,
            "train_noise_level": unit.train_noise_level, "noise_level": noise_level, "fold": fold.fold, "held_out": fold.held_out,
            "n_train": int(len(y_train)), "n_test": int(len(y_test)), **_scores(unit.task, y_test, y_pred, score),
            "best_params": jsonable_params(params), "fit_time_s": fit_time, "predict_time_s": predict_time,
        })
        if unit.task not in REGRESSION_TASKS:
            cm = confusion_matrix(y_test, y_pred, labels=classes)
            for (i, true), (j, pred) in product(enumerate(classes), enumerate(classes)):
                confusion_rows.append({
                    "task": unit.task, "model": unit.model, "protocol": unit.protocol,
                    "channel_set": unit.channel_set, "train_noise_level": unit.train_noise_level, "noise_level": noise_level,
                    "fold": fold.fold, "true_class": class_name(unit.task, true),
                    "predicted_class": class_name(unit.task, pred), "count": int(cm[i, j]),
                })
    return score_rows, confusion_rows


def _experiments(cfg: BenchmarkConfig, unit: "_Unit", clean: str) -> str:
    """Names of the experiments that ask for ``unit`` (for the progress lines)."""
    def wants(e: Experiment) -> bool:
        sets = unit.channel_set in e.channel_sets or (unit.channel_set != "all" and "each" in e.channel_sets)
        level = (unit.train_noise_level == clean or e.noise_levels == "all"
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
        Condition indicators per window (see :func:`gearlib.ml.inputs.wide_table`).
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
        for lv in (unit.train_noise_level, *unit.test_noise_levels):
            if lv not in source.levels():
                raise ParameterError(f"benchmark: model {unit.model} input has no rows at noise_level {lv!r}")
        meta_train, X_train_all = source.block(unit.train_noise_level, unit.channel_set)
        protocol = "group_by_run" if unit.protocol == "train_clean_test_noisy" else unit.protocol
        key = (id(source), protocol)
        if key not in splits_cache:
            # Folds from the first level: every level holds the same rows in the same order.
            splits_cache[key] = outer_splits(source.block(source.levels()[0], "all")[0], protocol,
                                             cfg.outer_folds, cfg.seed)
        y_all = task_target(meta_train, unit.task)
        classes = np.unique(task_target(features.meta, unit.task)) if unit.task not in REGRESSION_TASKS else None
        X_train_np = X_train_all.to_numpy(float)
        columns = list(X_train_all.columns) if source.with_conditions else None
        runs = meta_train["run_id"].to_numpy()
        test_blocks = {}
        for lv in unit.test_noise_levels:
            meta_t, X_t = source.block(lv, unit.channel_set)
            test_blocks[lv] = (X_t.to_numpy(float), task_target(meta_t, unit.task))
        for fold in splits_cache[key]:
            tests = {lv: (Xt[fold.test], yt[fold.test]) for lv, (Xt, yt) in test_blocks.items()}
            jobs.append(delayed(_run_fold)(unit, fold, X_train_np[fold.train], y_all[fold.train],
                                           runs[fold.train], tests, classes, cfg, columns))
            labels.append(f"experiment {_experiments(cfg, unit, cleanest(levels))}: {unit.task} / {unit.model} / {unit.protocol} / "
                          f"channels {unit.channel_set} / {unit.train_noise_level} / fold {fold.fold + 1} of "
                          f"{len(splits_cache[key])}")
    results = list(progress(Parallel(n_jobs=n_jobs, return_as="generator")(jobs), labels, log, "classifiers"))
    scores = pd.DataFrame([row for s, _ in results for row in s])
    confusion = pd.DataFrame([row for _, c in results for row in c],
                             columns=["task", "model", "protocol", "channel_set", "train_noise_level", "noise_level", "fold",
                                      "true_class", "predicted_class", "count"])
    return scores, confusion
