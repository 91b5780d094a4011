"""The crack model as a stated uncertainty: detection of the same gears under each crack model.

The pitch crack's stiffness loss is a model, not a measurement: the potential energy method
(``pem``) and the finite-element crack with frictionless (``fem_mu0``) or stuck (``fem_stuck``)
faces put it in different places and sizes (README: the crack checked by finite elements). A
dataset built with variants that differ only in their crack model (their ``stiffness`` and
``fem`` sections) holds the same gears, specimens, sensor noise and healthy runs under each; the
a90 of one detector across them is the band that model uncertainty leaves on the figure, and a
verdict (a90 at or below a depth) that holds under one model only is shown as such.

The healthy-only detectors see healthy runs only, which are the same under every model of a
family, so each model's own evaluation is also their evaluation across models. The supervised
detectors learn the crack's signature from cracked training runs: :func:`cross_model_detections`
trains them on one model's runs and tests them on another's (the same folds, the held-out
specimen's runs of the other model), and :func:`crack_model_transfer` sets a90 of every (train
model, test model) pair beside the diagonal, each model's own evaluation. A detector that learned
one model's signature and misses another's has learned the assumption, not the crack.
"""

from __future__ import annotations

import json
from dataclasses import replace
from typing import Any, Mapping, Sequence, TextIO

import numpy as np
import pandas as pd
from joblib import Parallel, delayed

from gearlib.core.noise_levels import noise_sort_key
from gearlib.core.parameters import ParameterError
from gearlib.core.progress import progress
from gearlib.core.templates import render
from gearlib.ml.averaging import a90_upper_mm
from gearlib.ml.config import SUPERVISED, WINDOW_MODELS, BenchmarkConfig, DetectionConfig
from gearlib.ml.detection import (DETECTOR_KEYS, best_detectors, detection_metrics, jobs, pod_table, run_job,
                                  table_feature_sets)
from gearlib.ml.findings import HEADLINE_KEYS, a90_text
from gearlib.ml.inputs import WideTable
from gearlib.ml.models import SPECTRUM_MODELS
from gearlib.ml.protocols import outer_splits
from gearlib.physics.stiffness_table import crack_model_name

#: The sections that make a crack model; variants equal in every other section form one family.
CRACK_MODEL_SECTIONS = ("stiffness", "fem")


def variant_crack_models(dataset_config: dict[str, Any]) -> tuple[dict[str, str], dict[str, str]]:
    """Each variant's crack model (:func:`gearlib.physics.stiffness_table.crack_model_name`) and
    family: the name of the first variant whose sections, the crack model's and ``purpose`` aside,
    are the same.

    ``dataset_config`` is the dataset's recorded configuration (``variant_sections``: what each
    variant sets; the rest is the configuration's).
    """
    models, families, seen = {}, {}, {}
    for name, sections in dataset_config["variant_sections"].items():
        models[name] = crack_model_name({**dataset_config, **sections})
        key = json.dumps({k: v for k, v in sections.items() if k not in (*CRACK_MODEL_SECTIONS, "purpose")},
                         sort_keys=True)
        families[name] = seen.setdefault(key, name)
    return models, families


def crack_model_band(metrics: pd.DataFrame, pods: pd.DataFrame, alpha: float, reference: tuple[str, str],
                     models: dict[str, str], families: dict[str, str], smallest_depth_mm: float,
                     target_mm: float = 0.5) -> pd.DataFrame:
    """a90 of the reference and of the best detector under each crack model of each family.

    One row per family (with two crack models or more), folds, feature set, noise level, choice
    (``reference``: ``reference`` = (detector, channel), global baseline, standard features; ``best``: the best of
    each variant's detectors, chosen on its own test folds) and crack model: ``a90_upper_mm``
    (the depth at or below which a90 lies, inf where it is not reached), its text, and
    ``band_low_mm``/``band_high_mm`` over the family's models, ``models_reaching`` the models
    under which a90 <= ``target_mm``. ``smallest_depth_mm``: the shallowest tested crack [mm], the
    bound of an a90 below the tested depths.
    """
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    keys = [*DETECTOR_KEYS, "fa_target"]
    ref = at[(at["detector"] == reference[0]) & (at["channel_set"] == reference[1]) & (at["baseline"] == "global")
             & (at["features"] == "standard")]
    best = best_detectors(at, alpha, HEADLINE_KEYS)
    rows = pd.concat([ref.assign(choice="reference"), best.assign(choice="best")], ignore_index=True)
    rows = rows.merge(pods, on=keys, how="left")
    rows["smallest_depth_mm"] = smallest_depth_mm
    rows["crack_model"] = rows["variant"].map(models)
    rows["family"] = rows["variant"].map(families)
    rows = rows[rows["family"].map(lambda f: len({m for v, m in models.items() if families[v] == f}) > 1)]
    if not len(rows):
        return pd.DataFrame()
    rows["a90_upper_mm"] = [a90_upper_mm(r) for _, r in rows.iterrows()]
    rows["a90"] = [a90_text(r) for _, r in rows.iterrows()]
    group = ["family", "folds", "features", "noise_level", "choice"]
    band = rows.groupby(group)["a90_upper_mm"].agg(band_low_mm="min", band_high_mm="max")
    reaching = rows[rows["a90_upper_mm"] <= target_mm + 1e-12].groupby(group)["crack_model"].agg(
        lambda m: ", ".join(sorted(m)))
    out = rows.join(band, on=group).join(reaching.rename("models_reaching"), on=group)
    out["models_reaching"] = out["models_reaching"].fillna("")
    cols = [*group, "crack_model", "variant", "detector", "channel_set", "a90_upper_mm", "a90", "band_low_mm",
            "band_high_mm", "models_reaching", "balanced_accuracy"]
    return out[cols].sort_values(group + ["crack_model"], key=noise_sort_key, ignore_index=True)


def transfer_pairs(models: Mapping[str, str], families: Mapping[str, str]) -> list[tuple[str, str]]:
    """(train variant, test variant) of every two variants of one family with different crack models."""
    return [(a, b) for a in models for b in models
            if a != b and families[a] == families[b] and models[a] != models[b]]


_ALIGNED = ("crack_depth_mm", "input_torque_Nm", "speed_rpm", "specimen", "window_id", "noise_level")


def _train_here_test_there(train: tuple[pd.DataFrame, pd.DataFrame], test: tuple[pd.DataFrame, pd.DataFrame],
                           where: str) -> tuple[pd.DataFrame, pd.DataFrame, int]:
    """The training variant's block with the test variant's beneath it, and the offset of the latter;
    refused unless both hold the same windows (grid point, specimen, window) in the same order."""
    (meta_a, X_a), (meta_b, X_b) = train, test
    if (list(X_a.columns) != list(X_b.columns) or len(meta_a) != len(meta_b)
            or not meta_a[list(_ALIGNED)].equals(meta_b[list(_ALIGNED)])):
        raise ParameterError(f"crack-model transfer {where}: the two variants' tables do not hold the same windows "
                             "and columns (variants of one family share the grid, specimens and sensors)")
    return (pd.concat([meta_a, meta_b], ignore_index=True), pd.concat([X_a, X_b], ignore_index=True), len(meta_a))


def cross_model_detections(cfg: DetectionConfig, bench: BenchmarkConfig, tables: Mapping[str, Mapping[str, WideTable]],
                           pairs: Sequence[tuple[str, str]], n_jobs: int = 1,
                           log: TextIO | None = None) -> pd.DataFrame:
    """The supervised detectors trained on one variant and tested on another: one row per test window.

    For each (train, test) pair of ``pairs`` and each supervised detector of ``cfg`` on the
    indicator or spectrum tables (not the raw-window models), the outer folds of the training
    variant: fitted, tuned and calibrated (thresholds from out-of-fold healthy scores) on its
    training runs exactly as :func:`gearlib.ml.detection.run_job` does on one variant, then scored on
    the test variant's runs of the held-out specimens. Columns: those of ``run_job``, ``variant``
    the test variant, ``trained_on`` the training one.

    ``tables``: per variant, ``features`` (made ``with_conditions``, the baseline-relative columns
    included where it has them) and, for the spectrum models, ``spectra``.
    """
    todo = []
    for train, test in pairs:
        features = tables[test]["features"]
        for job in jobs(cfg, features.levels(), features.channels, table_feature_sets(cfg, features, test), test):
            if job.family in SUPERVISED and job.family not in WINDOW_MODELS:
                todo.append((train, job))

    def args(train, job):
        kind = "spectra" if job.family in SPECTRUM_MODELS else "features"
        if tables[train].get(kind) is None or tables[job.variant].get(kind) is None:
            raise ParameterError(f"crack-model transfer: {job.family} needs the {kind} of {train} and {job.variant}")
        blocks = [tables[v][kind].block(job.noise_level, "all") for v in (train, job.variant)]
        meta, X, offset = _train_here_test_there(*blocks, f"{train} -> {job.variant}")
        splits = [replace(s, test=s.test + offset) for s in
                  outer_splits(blocks[0][0], job.folds, bench.outer_folds, bench.seed)]
        return meta, X, splits

    results = Parallel(n_jobs=n_jobs, return_as="generator")(
        delayed(_run_transfer)(train, job, cfg, bench, *args(train, job)) for train, job in todo)
    labels = [f"crack-model transfer: trained on {train}, {job.label()}" for train, job in todo]
    parts = list(progress(results, labels, log, "transfer"))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=[*DETECTOR_KEYS, "trained_on"])


def _run_transfer(train, job, cfg, bench, meta, X, splits) -> pd.DataFrame:
    return run_job(job, cfg, bench, meta, X, splits, bench.seed).assign(trained_on=train)


def crack_model_transfer(cross: pd.DataFrame, metrics: pd.DataFrame, pods: pd.DataFrame, cfg: DetectionConfig,
                         models: Mapping[str, str], families: Mapping[str, str],
                         smallest_depth_mm: float) -> pd.DataFrame:
    """a90 and balanced accuracy of each supervised detector per (train model, test model) of a family.

    ``cross``: :func:`cross_model_detections`; ``metrics`` and ``pods``: every variant's own evaluation
    (:func:`gearlib.ml.detection.detection_metrics`, :func:`gearlib.ml.detection.pod_table`), whose rows
    of the same detectors are the diagonal (trained and tested under one model). One row per family,
    folds, feature set, detector, noise level, false-alarm rate and pair: ``train_crack_model``,
    ``test_crack_model``, the POD fit's ``a90_upper_mm`` and text ``a90``, ``balanced_accuracy``,
    ``detection_rate`` and ``roc_auc``.
    """
    if not len(cross):
        return pd.DataFrame({"family": pd.Series(dtype=str)})
    alphas, keys = cfg.false_alarm_rates, [*DETECTOR_KEYS, "fa_target"]
    own = metrics[metrics["variant"].isin({*cross["variant"], *cross["trained_on"]})
                  & metrics["family"].isin(set(cross["family"]))].merge(pods, on=keys)
    parts = [own.assign(trained_on=own["variant"])]
    for trained_on, g in cross.groupby("trained_on", sort=False):
        parts.append(detection_metrics(g, alphas).merge(pod_table(g, alphas, cfg.pod_link, cfg.pod_scale), on=keys)
                     .assign(trained_on=trained_on))
    out = pd.concat(parts, ignore_index=True).assign(smallest_depth_mm=smallest_depth_mm)
    out["family"] = out["variant"].map(families)
    out["train_crack_model"] = out["trained_on"].map(models)
    out["test_crack_model"] = out["variant"].map(models)
    out["a90_upper_mm"] = [a90_upper_mm(r) for _, r in out.iterrows()]
    out["a90"] = [a90_text(r) for _, r in out.iterrows()]
    cols = ["family", "folds", "features", "detector", "channel_set", "noise_level", "fa_target", "train_crack_model",
            "test_crack_model", "trained_on", "variant", "a90_upper_mm", "a90", "balanced_accuracy", "detection_rate",
            "roc_auc"]
    return out[cols].sort_values(cols[:9], key=noise_sort_key, ignore_index=True)


def transfer_rows(transfer: pd.DataFrame, alpha: float, folds: str, order: Sequence[str]) -> list[list[str]]:
    """The summary's rows of the crack-model transfer at ``alpha`` and ``folds``: per family, feature
    set, noise level, detector and training model, a90 [mm] under each test model (``order``)."""
    if not len(transfer):
        return []
    sel = transfer[np.isclose(transfer["fa_target"], alpha) & (transfer["folds"] == folds)]
    index = ["family", "features", "noise_level", "detector", "train_crack_model"]
    rank = {m: k for k, m in enumerate(order)}
    sel = sel.assign(model_rank=sel["train_crack_model"].map(rank)).sort_values(
        [*index[:4], "model_rank"], key=noise_sort_key, kind="stable")
    wide = sel.pivot_table(index=index, columns="test_crack_model", values="a90", aggfunc="first", sort=False)
    return [[*key, *[r.get(m, "—") for m in order]] for key, r in wide.iterrows()]


def crack_model_markdown(band: pd.DataFrame, alpha: float, reference: tuple[str, str], target_mm: float = 0.5,
                         level: int = 2, transfer: pd.DataFrame | None = None) -> str:
    """The summary's section on the crack model (``templates/crack_models.md.j2``), with the
    supervised detectors' transfer across models (:func:`crack_model_transfer`) where given;
    empty without a band."""
    if not len(band):
        return ""
    folds = "leave_one_specimen_out" if "leave_one_specimen_out" in set(band["folds"]) else band["folds"].iloc[0]
    sel = band[band["folds"] == folds]
    order = sorted(pd.unique(sel["crack_model"]), key=lambda m: (m != "pem", m))  # the seed's model first
    wide = sel.pivot_table(index=["family", "features", "noise_level", "choice"], columns="crack_model", values="a90",
                           aggfunc="first", sort=False)
    first = sel.groupby(["family", "features", "noise_level", "choice"], sort=False).first()
    rows = []
    for key, r in wide.iterrows():
        reaching = first.loc[key, "models_reaching"]
        verdict = ("every model" if reaching and len(reaching.split(", ")) == len(order) else
                   f"only {reaching}" if reaching else "no model")
        rows.append([*key, *[r.get(m, "—") for m in order], verdict])
    moved = transfer_rows(transfer if transfer is not None else pd.DataFrame(), alpha, folds, order)
    return render("crack_models.md.j2", h="#" * level, rate=f"{alpha:.0%}", folds=folds, reference=reference,
                  models=", ".join(f"`{m}`" for m in order),
                  table={"header": ["family", "features", "noise level", "detector", *[f"a90 [mm], {m}" for m in order],
                                    f"a90 ≤ {target_mm:g} mm under"], "rows": rows},
                  transfer={"header": ["family", "features", "noise level", "detector", "trained on",
                                       *[f"a90 [mm], tested on {m}" for m in order]], "rows": moved})
