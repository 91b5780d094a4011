"""The dataset page (``reports/dataset.html``): what the published dataset holds, its tables and
prose. :func:`dataset_report` builds the page from the feature table; :func:`write_dataset_report`
from ``data/dataset/features.parquet``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from gearlib.core.noise_levels import clean_first
from gearlib.core.channels import channel_unit
from gearlib.core.io import read_units
from gearlib.physics.faults import HEALTHY, PITCH_CRACK
from gearlib.report.figures.dataset import (counts_figure, feature_distribution_figure, feature_trend_figure,
                                            window_counts)
from gearlib.report.html import HtmlReport

#: Figure names of the page, in page order (also the PNG file names, ``<name>.png``).
DATASET_FIGURES = ("counts", "feature_distributions", "feature_trends")

#: Table names of the page (``id`` of each ``<table>``).
DATASET_TABLES = ("counts",)


def dataset_report(
    features: pd.DataFrame,
    units: Mapping[str, str],
    feature_names: Sequence[str],
    channel: str,
) -> HtmlReport:
    """What the published dataset holds.

    Parameters
    ----------
    features : DataFrame
        ``data/dataset/features.parquet``.
    units : mapping of str to str
        Unit of each feature column ("[x]": the channel's unit).
    feature_names : sequence of str
        Features shown in the distribution and trend figures.
    channel : str
        Channel shown in those figures (at the cleanest noise level).
    """
    for col in ("run_id", "window_id", "variant", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "noise_level",
                "channel", "label", *feature_names):
        if col not in features.columns:
            raise ValueError(f"the feature table has no column {col!r}")
    if channel not in set(features["channel"]):
        raise ValueError(f"channel {channel!r} is not in the feature table; it has "
                         f"{sorted(set(features['channel']))}")
    # each variant's own cleanest level: variants of different noise models have different levels
    by_variant = {v: clean_first(g) for v, g in features.groupby("variant", sort=False)["noise_level"]}
    clean = "; ".join(f"{v}: {lvs[0]}" for v, lvs in by_variant.items())
    # the crack-depth figures: the healthy and pitch-crack runs (the tooth faults: reports/faults.html)
    pitch = features["fault"].isin([HEALTHY, PITCH_CRACK]) if "fault" in features.columns else True
    view = features[pitch & (features["channel"] == channel)
                    & (features["noise_level"] == features["variant"].map({v: lvs[0] for v, lvs in by_variant.items()}))]
    rep = HtmlReport("gearlib: the labelled dataset")
    n_windows = len(features.drop_duplicates(["run_id", "window_id"]))
    rep.paragraph(
        f"{len(features)} rows: {n_windows} windows from {features['run_id'].nunique()} runs, each "
        f"for {features['channel'].nunique()} channels and {features['noise_level'].nunique()} noise "
        f"levels ({'; '.join(f'{v}: ' + ', '.join(lvs) for v, lvs in by_variant.items())}). "
        f"The distribution and trend figures show channel {channel} at the cleanest level, "
        f"{clean}, of the healthy and pitch-crack runs; the tooth faults' stiffness, spectra and indicators are "
        "on the fault page (faults.html), their detection and classification on the benchmark page."
    )
    rep.heading("Counts per label and condition")
    counts = window_counts(features)
    rep.table("counts", counts.rename_axis(columns=None).reset_index(),
              "Windows per operating condition (rows) and label.")
    rep.figure("counts", counts_figure(features),
               "Windows per operating condition and label (a window is counted once, not per "
               "channel or noise level).")
    rep.heading("Feature distributions by crack depth")

    rep.figure("feature_distributions",
               feature_distribution_figure(view, feature_names, units, channel_unit(channel)),
               f"Box plots (quartiles, whiskers at 1.5 IQR, outliers hidden) of each feature by "
               f"crack depth, all operating conditions pooled, channel {channel}, {clean}.")
    rep.heading("Feature trends per operating condition")
    rep.figure("feature_trends", feature_trend_figure(view, feature_names),
               "Median of each feature against crack depth, divided by its healthy median in the "
               "same condition; one panel per input torque (rows) and speed (columns).")
    return rep


def write_dataset_report(html_path: str | Path, features_path: str | Path, channel: str,
                         feature_names: Sequence[str], figure_dir: str | Path | None = None) -> Path:
    """Build ``reports/dataset.html`` from ``data/dataset/features.parquet``."""
    rep = dataset_report(pd.read_parquet(features_path), read_units(features_path), feature_names,
                         channel)
    return rep.write(html_path, figure_dir)
