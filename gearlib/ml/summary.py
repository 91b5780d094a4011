"""The classifier benchmark's summary: scores over folds, the hardest protocols, ``summary.md``.

:func:`summarize` is ``summary.parquet``; :func:`summary_markdown` renders
``gearlib/templates/summary.md.j2``: the detection findings (:mod:`gearlib.ml.findings`) first,
then the classifiers' main table, noise, channels, hardest protocol and the leak note.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gearlib.core.noise_levels import NOISE_COLUMNS, clean_first, cleanest
from gearlib.core.templates import render
from gearlib.ml.config import CLASSIFICATION_METRICS, PRIMARY_METRIC, REGRESSION_METRICS, TIME_COLUMNS

SUMMARY_KEYS = ["task", "model", "protocol", "channel_set", "train_noise_level", "noise_level"]


def summarize(scores: pd.DataFrame) -> pd.DataFrame:
    """Mean and standard deviation over folds of every metric, one row per configuration."""
    metrics = [*CLASSIFICATION_METRICS, *REGRESSION_METRICS]
    grouped = scores.groupby(SUMMARY_KEYS, sort=False)
    out = grouped[metrics].agg(["mean", "std"])
    out.columns = [f"{m}_{stat}" for m, stat in out.columns]
    out.insert(0, "n_folds", grouped.size())
    times = grouped[list(TIME_COLUMNS)].sum().add_prefix("total_")
    return pd.concat([out, times], axis=1).reset_index()


def _mean_std(mean: float, std: float) -> str:
    """A table cell ``mean ± std`` (3 decimals; empty where there is no score)."""
    if np.isnan(mean):
        return ""
    return f"{mean:.3f} ± {0.0 if np.isnan(std) else std:.3f}"


def hardest_protocols(summary: pd.DataFrame) -> pd.DataFrame:
    """Per task, the median primary score of the non-dummy models under each protocol.

    Clean level, all channels. The median, not the mean, so one model that extrapolates wildly
    (a ridge regression on an unseen speed) does not decide the ranking alone. Sorted from
    hardest to easiest: lowest balanced accuracy, or highest MAE, first.
    """
    clean = summary["noise_level"] == summary["train_noise_level"]
    rows = summary[(summary["channel_set"] == "all") & (summary["model"] != "dummy") & clean
                   & (summary["noise_level"] == cleanest(summary["noise_level"]))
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


def _table(df: pd.DataFrame, index: list[str], column: str) -> dict[str, list]:
    """The primary scores of ``df`` pivoted to ``index`` rows and ``column`` columns, as header and
    rows for the ``markdown_table`` filter."""
    cells = df.assign(cell=[_mean_std(m, s) for m, s in zip(df["_mean"], df["_std"])])
    wide = cells.pivot_table(index=index, columns=column, values="cell", aggfunc="first", sort=False)
    if column in NOISE_COLUMNS:
        wide = wide[clean_first(wide.columns)]
    header = [*index, *[f"{c:g}" if isinstance(c, float) else str(c) for c in wide.columns]]
    rows = []
    for idx, vals in wide.iterrows():
        idx = idx if isinstance(idx, tuple) else (idx,)
        rows.append([*map(str, idx), *("" if pd.isna(v) else v for v in vals)])
    return {"header": header, "rows": rows}


def _primary(df: pd.DataFrame) -> pd.DataFrame:
    """``df`` with its task's primary metric as ``_mean`` and ``_std``."""
    metric = df["task"].map(PRIMARY_METRIC)
    return df.assign(_mean=[r[f"{m}_mean"] for (_, r), m in zip(df.iterrows(), metric)],
                     _std=[r[f"{m}_std"] for (_, r), m in zip(df.iterrows(), metric)])


def summary_markdown(summary: pd.DataFrame, dataset_sha256: str, detection_section: str = "",
                     variant: str = "", averaging_section: str = "", crack_model_section: str = "",
                     fault_section: str = "", speed_shift_section: str = "") -> str:
    """The summary as Markdown: the detection capability (``detection_section``, from
    :func:`gearlib.ml.findings.detection_markdown`) and detection against the revolutions averaged
    (``averaging_section``, :func:`gearlib.ml.findings.averaging_markdown`) and the crack-model band
    (``crack_model_section``, :func:`gearlib.ml.crack_models.crack_model_markdown`) first, then the
    classifiers' main table (on dataset variant ``variant``), noise, channels, hardest protocol and
    the leak note, then the cross-speed protocol (``speed_shift_section``,
    :func:`gearlib.ml.speed_shift_findings.speed_shift_markdown`), and last the fault-type benchmark
    (``fault_section``, :func:`gearlib.ml.fault_findings.fault_markdown`; empty for a dataset of the pitch
    crack only)."""
    clean_level = cleanest(summary["noise_level"])
    same = summary["noise_level"] == summary["train_noise_level"]
    main = _primary(summary[same & (summary["noise_level"] == clean_level) & (summary["channel_set"] == "all")
                            & (summary["protocol"] != "train_clean_test_noisy")])
    hard = hardest_protocols(summary)
    noise = _primary(summary[(summary["channel_set"] == "all")
                             & summary["protocol"].isin(["group_by_run", "train_clean_test_noisy"])])
    swept = noise.groupby(["task", "model"])["noise_level"].transform("nunique") > 1
    noise = noise[swept]
    channels = _primary(summary[same & (summary["noise_level"] == clean_level) & (summary["channel_set"] != "all")
                                & (summary["protocol"] == "group_by_run")])
    hardest = {"header": ["task", "protocol", "metric", "median", "best", "worst", "models"],
               "rows": [[r.task, r.protocol, r.metric, f"{r.median_over_models:.3f}", f"{r.best_score:.3f}",
                         f"{r.worst_score:.3f}", r.n_models] for r in hard.itertuples()]}
    return render(
        "summary.md.j2", dataset_sha256=dataset_sha256, detection_section=detection_section, variant=variant,
        averaging_section=averaging_section, crack_model_section=crack_model_section, fault_section=fault_section,
        speed_shift_section=speed_shift_section,
        clean_level=clean_level,
        main=_table(main, ["task", "model"], "protocol") if len(main) else None,
        hardest=hardest if len(hard) else None,
        noise=_table(noise, ["task", "model", "protocol"], "noise_level") if len(noise) else None,
        channels=(_table(channels.assign(task_model=channels["task"] + " / " + channels["model"]),
                         ["channel_set"], "task_model") if len(channels) else None),
    )
