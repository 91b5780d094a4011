"""The dataset page (``reports/dataset.html``): what the published dataset holds, its tables and
prose. :func:`dataset_report` builds the page from the feature table; :func:`write_dataset_report`
from the features table ``data/dataset/features/``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from gearlib.core.noise_levels import clean_first
from gearlib.core.channels import channel_unit
from gearlib.core.io import read_metadata, read_table, read_units
from gearlib.data.runs import encoder_pulses_s, read_record
from gearlib.dynamics.profile_points import CONSTANT
from gearlib.physics.faults import HEALTHY, PITCH_CRACK
from gearlib.report.figures.dataset import (counts_figure, feature_distribution_figure, feature_trend_figure,
                                            profile_spectra_figure, window_counts)
from gearlib.report.html import HtmlReport
from gearlib.signals.order_tracking import order_spectrum, order_track
from gearlib.signals.spectrum import amplitude_spectrum
from gearlib.signals.tacho_pulses import pulse_times_s

#: Figure names of the page, in page order (also the PNG file names, ``<name>.png``).
DATASET_FIGURES = ("counts", "feature_distributions", "feature_trends")
#: The figure of a profile run's record, after them where the dataset has profile points.
PROFILE_FIGURE = "profile_spectra"

#: Table names of the page (``id`` of each ``<table>``).
DATASET_TABLES = ("counts",)


def dataset_report(
    features: pd.DataFrame,
    units: Mapping[str, str],
    feature_names: Sequence[str],
    channel: str,
    profile_record: tuple[pd.DataFrame, Mapping] | None = None,
) -> HtmlReport:
    """What the published dataset holds.

    Parameters
    ----------
    features : DataFrame
        ``data/dataset/features/``.
    units : mapping of str to str
        Unit of each feature column ("[x]": the channel's unit).
    feature_names : sequence of str
        Features shown in the distribution and trend figures.
    channel : str
        Channel shown in those figures (at the cleanest noise level).
    profile_record : (DataFrame, dict), optional
        The signals and metadata of one profile run (:func:`gearlib.data.runs.read_record`, the signals
        file's metadata): its record's spectrum in time beside its order spectrum (:func:`profile_section`).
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
    # and at the constant speeds: a profile row's speed_rpm is its n(0), no condition of the trend panels
    constant = features["profile"] == CONSTANT if "profile" in features.columns else True
    view = features[pitch & constant & (features["channel"] == channel)
                    & (features["noise_level"] == features["variant"].map({v: lvs[0] for v, lvs in by_variant.items()}))]
    rep = HtmlReport("gearlib: the labelled dataset")
    n_windows = len(features.drop_duplicates(["run_id", "window_id"]))
    rep.paragraph(
        f"{len(features)} rows: {n_windows} windows from {features['run_id'].nunique()} runs, each "
        f"for {features['channel'].nunique()} channels and {features['noise_level'].nunique()} noise "
        f"levels ({'; '.join(f'{v}: ' + ', '.join(lvs) for v, lvs in by_variant.items())}). "
        f"The distribution and trend figures show channel {channel} at the cleanest level, "
        f"{clean}, of the healthy and pitch-crack runs at the constant speeds; the tooth faults' stiffness, spectra and indicators are "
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
    if profile_record is not None:
        profile_section(rep, *profile_record, channel)
    return rep


def profile_section(rep: HtmlReport, signals: pd.DataFrame, meta: Mapping, channel: str) -> None:
    """The section of a profile run: ``channel``'s record (clean, as simulated) in time and order-tracked.

    The record is tracked from its tacho pulses where the run has a tachometer, else from the ideal encoder
    on the profile's nominal angle (:func:`gearlib.data.runs.encoder_pulses_s`), as its windows are cut.
    """
    run = meta["run"]
    fs, z1 = float(meta["fs_hz"]), int(meta["teeth_pinion"])
    time_s = signals["time_s"].to_numpy()
    pulses = (pulse_times_s(signals["tacho"].to_numpy(), fs) if "tacho" in signals.columns
              else encoder_pulses_s(time_s, run))
    x = signals[channel].to_numpy()
    f, a = amplitude_spectrum(x, fs)
    o, b = order_spectrum(order_track(x, fs, pulses))
    speed = signals["speed_rpm_actual"].to_numpy() if "speed_rpm_actual" in signals.columns else None
    revolutions = len(pulses) - 1
    low, high = (z1 * float(speed.min()) / 60.0, z1 * float(speed.max()) / 60.0) if speed is not None else (f[0], f[-1])
    what = (f"{run['variant']}, {run['profile']} ({run['profile_parameters']['kind']}), healthy, "
            f"T_p = {run['input_torque_Nm']:g} N·m, specimen {run['specimen']}")
    rep.heading("A record under a varying speed")
    rep.figure(PROFILE_FIGURE,
               profile_spectra_figure(pd.DataFrame({"frequency_Hz": f, "amplitude": a}),
                                      pd.DataFrame({"order": o, "amplitude": b}), channel_unit(channel), (low, high),
                                      z1, f"{channel}: {what}"),
               f"Amplitude spectrum of {channel} over the whole record of one profile run ({what}; "
               f"{len(x)} samples, {revolutions} revolutions, clean: no sensor noise), in time (left; shaded, the "
               f"mesh frequency z1 n / 60 between the lowest and highest actual speed) and order-tracked from "
               f"{'its tacho pulses' if 'tacho' in signals.columns else 'the ideal encoder on its nominal angle'} "
               "(right; computed order tracking, gearlib.signals.order_tracking): the mesh line smeared over the "
               f"speed range in time stands at order z1 = {z1} in the angle domain.")


def write_dataset_report(html_path: str | Path, features_path: str | Path, channel: str,
                         feature_names: Sequence[str], figure_dir: str | Path | None = None,
                         profile_signals_path: str | Path | None = None) -> Path:
    """Build ``reports/dataset.html`` from the features table ``data/dataset/features/`` (and a profile run's
    signals file)."""
    profile = (None if profile_signals_path is None
               else (read_record(profile_signals_path), read_metadata(profile_signals_path)))
    rep = dataset_report(read_table(features_path), read_units(features_path), feature_names,
                         channel, profile)
    return rep.write(html_path, figure_dir)
