"""The paper page (``reports/paper.html``): the source paper reproduced, its tables and prose.

Mesh stiffness and the readings of the crack point g, the crack model against finite elements,
time responses and spectra, the paper's Table 3 beside ours, natural frequencies and every
parameter used. :func:`paper_report` builds the page from the pipeline's tables;
:func:`write_paper_report` from its files.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.channels import channel_unit
from gearlib.core.io import read_metadata
from gearlib.physics.g_readings import cracked_pair_stiffness, g_reading_table
from gearlib.report.figures.paper import (fem_crack_figure, reading_figure, spectrum_figure,
                                          stiffness_figure, table3_figure, time_response_figure)
from gearlib.report.html import HtmlReport, format_cell
from gearlib.report.table3 import (PAPER_TABLE3, TABLE3_INDICES, table3_consistency, table3_side_by_side,
                                   table3_trends)
from gearlib.signals.order_tracking import nominal_pulse_times_s, order_spectrum, order_track
from gearlib.signals.sidebands import non_mesh_lines, sideband_table
from gearlib.signals.spectrum import amplitude_spectrum

#: Figure names of the page, in page order (also the PNG file names, ``<name>.png``).
PAPER_FIGURES = ("stiffness", "g_point_readings", "fem_crack", "time_response", "spectrum", "order_spectrum",
                 "table3_indices")

#: Table names of the page (``id`` of each ``<table>``).
PAPER_TABLES = ("g_point_readings", "fem_crack", "sidebands", "table3_consistency", "table3", "table3_trends",
                "natural_frequencies", "parameters")

#: Configuration sections the paper's runs depend on (listed in full in the paper report).
PAPER_PARAMETER_SECTIONS = ("gear_pair", "crack", "disks", "pinion_shaft", "gear_shaft", "stiffness",
                            "simulation", "paper")


def parameter_table(config: Mapping[str, Any], sections: Sequence[str]) -> pd.DataFrame:
    """Every parameter of ``sections`` of a configuration as rows (section, key, value), numbers
    to six significant digits."""
    rows = []
    for section in sections:
        for key, value in config.get(section, {}).items():
            if isinstance(value, (list, tuple)):
                value = ", ".join(format_cell(v, 6) for v in value)
            rows.append({"section": section, "parameter": key, "value": format_cell(value, 6)})
    return pd.DataFrame(rows, columns=["section", "parameter", "value"])


def paper_report(
    stiffness: Mapping[float, pd.DataFrame],
    signals: Mapping[float, pd.DataFrame],
    spectra: Mapping[float, pd.DataFrame],
    table3: pd.DataFrame,
    natural_frequencies_hz: Sequence[float],
    config: Mapping[str, Any],
    run_metadata: Mapping[str, Any],
    channel: str,
    readings: pd.DataFrame,
    fem_summary: pd.DataFrame,
    fem_curves: pd.DataFrame,
) -> HtmlReport:
    """The source paper reproduced.

    Parameters
    ----------
    stiffness : mapping of float to DataFrame
        Crack depth q [mm] -> mesh stiffness over a revolution
        (`gearlib.physics.mesh_stiffness.mesh_stiffness_revolution` columns).
    signals, spectra : mapping of float to DataFrame
        Crack depth q [mm] -> nominal time response and its amplitude spectrum.
    table3 : DataFrame
        Our Table 3 indices: ``channel``, ``crack_depth_mm`` and the five indices.
    natural_frequencies_hz : sequence of float
        From ``gearlib modes`` [Hz].
    config : mapping
        The configuration the runs used (its physics sections are listed in full).
    run_metadata : mapping
        Metadata of one nominal run (``speed_rpm``, ``input_torque_Nm``, ``load_torque_Nm``,
        ``fs_hz``, ``dt_s``, ``transient_s``, ``duration_s``).
    channel : str
        Channel shown in the time and spectrum figures.
    readings : DataFrame
        Mesh stiffness under each reading of the crack point g
        (`gearlib.physics.g_readings.g_reading_comparison`).
    fem_summary, fem_curves : DataFrame
        The crack model against finite elements (`gearlib.physics.fem.comparison.pem_fem_comparison`).
    """

    gp = config["gear_pair"]
    z1 = int(gp["teeth_pinion"])
    single_pair = {q: cracked_pair_stiffness(t, z1) for q, t in stiffness.items()}
    speed = float(run_metadata["speed_rpm"])
    f_s = speed / 60.0
    f_m = z1 * f_s
    rep = HtmlReport("gearlib: the source paper reproduced")
    rep.paragraph(
        "A spur pinion/gear pair with a crack at the pinion's pitch circle: mesh stiffness by the "
        "potential energy method, the 12-degree-of-freedom gear-rotor-bearing response, and the "
        "dimensionless indices of the paper's Table 3. Everything below is computed by the "
        "pipeline from the configuration listed at the end; the runs are nominal (no specimen "
        "variation, no sensor noise)."
    )
    rep.paragraph(
        f"Operating point: input torque T_p = {run_metadata['input_torque_Nm']:g} N·m, load torque "
        f"T_e = {run_metadata['load_torque_Nm']:g} N·m, pinion speed {speed:g} rpm, so the shaft "
        f"frequency is f_s = {f_s:.2f} Hz, the mesh frequency f_m = z1 f_s = {f_m:.1f} Hz and the "
        f"cracked tooth meets the gear every {1e3 / f_s:.1f} ms."
    )

    rep.heading("Mesh stiffness")
    width = float(gp["tooth_width_m"])
    healthy = stiffness[min(stiffness)]
    span = single_pair[min(single_pair)]["single_pair_N_per_m"] * 1e-6
    rep.paragraph(
        f"The paper does not give the tooth width; it is calibrated so that the healthy mean mesh "
        f"stiffness equals k_m0 = {gp['mean_mesh_stiffness_N_per_m']:.4g} N/m: L = "
        f"{width * 1e3:.3f} mm. The healthy mean over a revolution is "
        f"{healthy['mesh_stiffness_N_per_m'].mean():.4g} N/m and the healthy single-pair stiffness "
        f"spans {span.min():.0f}–{span.max():.0f} N/µm (the paper: about 140–210 N/µm)."
    )
    k0 = healthy["mesh_stiffness_N_per_m"].to_numpy()
    rows = []
    for q in sorted(stiffness):
        k = stiffness[q]["mesh_stiffness_N_per_m"].to_numpy()
        rows.append({"crack_depth_mm": q, "mean_N_per_m": k.mean(), "loss_N_per_m": (k0 - k).max()})
    rep.figure("stiffness", stiffness_figure(stiffness, single_pair, z1, width),
               "Single-pair stiffness of the cracked tooth's pair over its contact (a), the mesh "
               "stiffness while the cracked tooth is in mesh (b) and the stiffness lost to the "
               "crack over one pinion revolution (c), for each crack depth. The crack lowers the "
               "stiffness only while the cracked tooth carries load past the pitch point, once "
               "per revolution. Mean over the revolution and largest loss: "
               + "; ".join(f"q = {r['crack_depth_mm']:g} mm: mean {r['mean_N_per_m']:.4g} N/m, "
                           f"loss {r['loss_N_per_m']:.3g} N/m" for r in rows[1:]) + ".")
    used = config["crack"]["g_reading"]
    other = [r for r in readings["reading"].unique() if r != used]
    rep.paragraph(
        "The paper does not define the crack's point g, where the cracked section ends. The "
        f"library implements the reading {used!r}"
        + (" (g where the profile half-thickness h_x falls to the cracked-side limit h_c1, as in "
           "the root-crack literature)" if used == "half_thickness" else "")
        + f"; the alternative {', '.join(repr(r) for r in other)} puts g at the geometric crack "
        "tip, q cos(alpha) above the crack's start. The table and figure show how much the "
        "stiffness changes with each."
    )
    rep.table("g_point_readings", g_reading_table(readings, stiffness[min(stiffness)]),
              "Largest mesh stiffness loss against the healthy table at the same angle, for "
              "each reading of g.")
    rep.figure("g_point_readings", reading_figure(readings, stiffness[min(stiffness)]),
               "Mesh stiffness lost to the crack over the first three mesh periods (the cracked "
               "tooth's contact) under each reading of the crack point g, for each crack depth.")

    rep.heading("The crack model against finite elements")
    fe = fem_summary[fem_summary["model"] == "fem"].set_index("crack_depth_mm")
    pem = fem_summary[fem_summary["model"] == f"pem:{used}"].set_index("crack_depth_mm")
    deepest = fe.index.max()
    friction = config["fem"]["crack_face_friction"]  # a number or "stuck"
    rep.paragraph(
        "An independent check of the paper's crack model (gearlib.physics.fem): a plane-stress finite-element "
        "model of a pinion sector with the crack as a zero-width slit whose faces touch without "
        "passing through each other (friction coefficient "
        f"{friction if isinstance(friction, str) else f'{friction:g}'}), loaded by a unit force on the Hertzian width at "
        "each contact position. The crack's added compliance dC(s) = C(s, q) − C(s, 0) is compared "
        f"with the potential-energy model's. For q = {deepest:g} mm the potential-energy model lowers "
        f"the cracked pair's stiffness by at most {pem.loc[deepest, 'max_pair_drop_pct']:.2f} % at "
        f"s − s_pitch = {pem.loc[deepest, 'max_pair_drop_at_s_minus_pitch_mm']:.2f} mm, the finite "
        f"elements by {fe.loc[deepest, 'max_pair_drop_pct']:.2f} % at "
        f"{fe.loc[deepest, 'max_pair_drop_at_s_minus_pitch_mm']:.2f} mm. "
        + ("The paper's model puts the crack's largest effect farther up the tooth than the finite "
           "elements, which find it just above the crack mouth, where the thin flap between crack and "
           "flank carries the load and slides on the lower crack face: an effect a narrowed beam "
           "section cannot describe, and one that depends on the crack-face friction (README)."
           if pem.loc[deepest, "max_pair_drop_at_s_minus_pitch_mm"] > fe.loc[deepest, "max_pair_drop_at_s_minus_pitch_mm"]
           else "Both models find the largest effect at about the same place or the FE farther up."),
    )
    rep.table("fem_crack", fem_summary,
              "Largest drop of the cracked pair's stiffness and of the mesh stiffness over a revolution, "
              "and where (s − s_pitch along the path [mm]; pinion angle from the cracked tooth's entry [°]), "
              "by the potential-energy model under both readings of g and by finite elements.")
    rep.figure("fem_crack", fem_crack_figure(fem_curves),
               "Added compliance of the crack along the path of contact, s − s_pitch = 0 at the crack "
               "mouth (the pitch point): potential-energy model under both readings of g (dashed, "
               "dotted) and finite elements (solid, with its load positions).")

    rep.heading("Time responses and spectra")
    rep.figure("time_response",
               time_response_figure(signals, channel, speed, z1),
               f"Response {channel} for each crack depth over the whole record (dotted lines: "
               f"pinion revolutions, every {1e3 / f_s:.1f} ms), its difference from the healthy "
               "response (the part the crack adds, an impact each time the cracked tooth passes "
               "through the mesh), and a zoom where that difference is largest, with the healthy "
               "response dashed.")
    sidebands = sideband_table(spectra, speed, z1)
    deepest = sidebands[sidebands["crack_depth_mm"] == max(spectra)]
    zoom_h = int(deepest.loc[deepest["sideband_sum"].idxmax(), "harmonic"])
    rep.figure("spectrum",
               spectrum_figure(spectra, channel, f_m, f_s, zoom_harmonic=zoom_h),
               f"Amplitude spectrum of {channel} (Hann window, whole record), logarithmic axes: "
               f"the mesh frequency f_m = {f_m:.1f} Hz and its harmonics (left); zoom on "
               f"{zoom_h}·f_m, the harmonic with the largest sidebands for the deepest crack, with "
               f"the sidebands ± k f_s, f_s = {f_s:.2f} Hz (right). The healthy pair repeats "
               "every mesh period, so its sidebands stay at round-off level; a crack raises them.")
    fs = float(run_metadata["fs_hz"])
    orders = {}
    for q, df in signals.items():
        x = df[channel].to_numpy()
        record = order_track(x, fs, nominal_pulse_times_s(x.size, fs, speed))
        o, a = order_spectrum(record)
        orders[q] = pd.DataFrame({"order": o, "amplitude": a})
    rep.figure("order_spectrum",
               spectrum_figure(orders, channel, z1, 1.0, zoom_harmonic=zoom_h, orders=True),
               f"Order spectrum of {channel} beside the frequency spectrum above: the record resampled "
               f"at equal pinion angles (computed order tracking, gearlib.signals.order_tracking; these runs "
               f"have no tacho, so the angle is the nominal one, a pulse every {60e3 / speed:.1f} ms from "
               f"the first sample), over the {record.revolutions} whole revolutions between the pulses "
               f"inside the record, Hann window, the same amplitude scaling. At constant speed it is the "
               f"frequency spectrum read in orders (order k at k f_s): the mesh orders h z1 = h {z1} and the "
               f"sidebands ± k; under a varying speed (a tacho run) it keeps the lines that the frequency "
               f"spectrum smears.")
    strays = non_mesh_lines(spectra[min(spectra)], f_m, float(run_metadata["fs_hz"]))
    if len(strays):
        folded = strays[strays["folded_harmonic"] > 0]
        rep.paragraph(
            f"The healthy spectrum holds {len(strays)} strong lines that are not mesh harmonics "
            f"(above 1 % of its largest line), up to {strays['amplitude'].max():.3g} "
            f"{channel_unit(channel)} against {sidebands['mesh_line'].iloc[0]:.3g} at f_m. "
            f"{len(folded)} of them sit where a mesh harmonic above the Nyquist frequency "
            f"fs/2 = {float(run_metadata['fs_hz']) / 2:g} Hz folds to at "
            f"fs = {float(run_metadata['fs_hz']):g} Hz, |h·f_m − k·fs| ("
            + ", ".join(f"{r.frequency_Hz:.0f} Hz from h = {r.folded_harmonic}"
                        for r in folded.head(6).itertuples())
            + "): response above fs/2 that the output sampling did not remove (aliasing). They "
            "are not caused by the crack: they are there at q = 0.",
            note=True,
        )
    rep.table("sidebands", sidebands,
              f"Mesh line, sum of the six sidebands each side and sideband energy ratio SER at "
              f"each mesh harmonic, channel {channel} (amplitudes in its unit).")

    rep.heading("Table 3: dimensionless indices")
    check = table3_consistency()
    paper = PAPER_TABLE3.reset_index(drop=True)
    bad_product = check.loc[check["difference"].abs() > 5e-4]
    sentences = [
        f"for q = {r['crack_depth_mm']:g} mm the paper's peak × waveform factor is "
        f"{paper.loc[i, 'peak_factor']:.3f} × {paper.loc[i, 'waveform_factor']:.3f} = "
        f"{r['peak × waveform']:.3f}, but its impulse factor is {r['published impulse']:.3f};"
        for i, r in bad_product.iterrows()
    ]
    violated = check.loc[check["margin ≥ impulse ≥ peak"] == "violated"]
    sentences += [
        f"for q = {r['crack_depth_mm']:g} mm the margin factor {paper.loc[i, 'margin_factor']:.3f} "
        f"is not ≥ impulse {paper.loc[i, 'impulse_factor']:.3f} ≥ peak "
        f"{paper.loc[i, 'peak_factor']:.3f}: the smallest of the three is "
        f"{r['smallest of margin, impulse, peak']};"
        for i, r in violated.iterrows()
    ]
    rep.paragraph(
        "With the standard definitions (kurtosis = mean((x − mean)^4)/std^4, peak = max|x|/rms, "
        "waveform = rms/mean|x|, impulse = max|x|/mean|x|, margin = max|x|/mean(√|x|)^2), every "
        "signal satisfies impulse = peak × waveform and margin ≥ impulse ≥ peak. The paper's "
        "Table 3 breaks both: " + " ".join(sentences) + " so no single signal can reproduce it "
        "number for number. What a reproduction can show is its trends (kurtosis, margin, peak "
        "and impulse rise with crack depth, waveform stays flat). The paper does not say which "
        "signal it used, and a waveform factor near 1.01 needs a signal with a large mean (a "
        "mesh force or transmission error), so the indices are computed for every channel.",
        note=True,
    )
    rep.table("table3_consistency", check,
              "The identities of the standard definitions, checked on the paper's Table 3.")
    ours = table3.reset_index() if "channel" not in table3.columns else table3
    rep.table("table3", table3_side_by_side(ours),
              "Table 3 side by side: the paper's values, then ours for each channel.")
    trends = table3_trends(ours.set_index(["channel", "crack_depth_mm"])).reset_index()
    showing = list(trends.loc[trends["paper_trends"], "channel"])
    closest = trends.loc[trends["paper_rms_log_ratio"].idxmin(), "channel"]
    ours_change = {n: trends[f"{n}_change"].abs().max() for n in TABLE3_INDICES}
    paper_change = PAPER_TABLE3.iloc[-1] / PAPER_TABLE3.iloc[0] - 1.0
    rising = [n for n in TABLE3_INDICES if n != "waveform_factor"]
    weaker = all(ours_change[n] < abs(paper_change[n]) for n in rising)
    rep.paragraph(
        f"Channels showing all of the paper's trends: {', '.join(showing) or 'none'}. Closest to "
        f"the paper's numbers (smallest RMS of ln(ours / paper)): {closest}. From q = 0 to "
        f"{max(signals):g} mm the largest change of each rising index over our channels is "
        + ", ".join(f"{n} {100 * ours_change[n]:.2g} %" for n in rising)
        + f"; the paper's, from 0 to {PAPER_TABLE3.index[-1]:g} mm, are "
        + ", ".join(f"{100 * paper_change[n]:.2g} %" for n in rising) + "."
        + (" Our trends are much weaker: a pitch-circle crack shortens only the sections above "
           "the pitch circle, where the bending arm is short, so the stiffness loss and the "
           "response it excites are small." if weaker else "")
    )
    rep.table("table3_trends", trends,
              "Per channel: whether each index rises with crack depth, the waveform factor's "
              "spread, the relative change of each index from the smallest to the largest depth, "
              "and the RMS log ratio to the paper's values (gearlib.report.table3.table3_trends).")
    rep.figure("table3_indices",
               table3_figure(ours, PAPER_TABLE3.reset_index(), TABLE3_INDICES),
               "Each Table 3 index against crack depth relative to its healthy value, for every "
               "channel (ours) and the paper (black dashed).")

    rep.heading("Natural frequencies")
    freqs = pd.DataFrame({"mode": np.arange(1, len(natural_frequencies_hz) + 1),
                          "natural_frequency_Hz": np.asarray(natural_frequencies_hz, float)})
    nyquist = float(run_metadata["fs_hz"]) / 2.0
    above = freqs["natural_frequency_Hz"] > nyquist
    rep.paragraph(
        f"Natural frequencies above the Nyquist frequency of the recorded signals "
        f"(fs/2 = {nyquist:g} Hz): {int(above.sum())} of {len(freqs)}"
        + (f" (the highest: {freqs['natural_frequency_Hz'].max():.0f} Hz)" if above.any() else "")
        + "; the mesh harmonics h·f_m reach them from h = "
        + (f"{math.ceil(freqs.loc[above, 'natural_frequency_Hz'].min() / f_m)}" if above.any()
           else "—")
        + "."
    )
    rep.table("natural_frequencies", freqs,
              "Natural frequencies of the system linearised at the mean mesh stiffness k_m0 "
              "(gearlib modes; the rigid-body rotation is the 0 Hz mode).")

    rep.heading("Parameters")
    run = {k: run_metadata[k] for k in ("input_torque_Nm", "load_torque_Nm", "speed_rpm", "fs_hz",
                                        "dt_s", "transient_s", "duration_s") if k in run_metadata}
    params = pd.concat(
        [parameter_table({"run": run}, ["run"]),
         parameter_table(config, [s for s in PAPER_PARAMETER_SECTIONS if s in config])],
        ignore_index=True,
    )
    rep.table("parameters", params,
              "Every parameter used: the settings of the nominal runs (RK4 step dt_s, sampling, "
              "transient) and every physics section of the configuration (SI units, the unit is "
              "in each key's name).")
    return rep


# --------------------------------------------------------------------------- from files

def _depth_mm(path: str | Path) -> float:
    """Crack depth q [mm] recorded in a stiffness or signal file's metadata."""
    meta = read_metadata(path)
    if "crack_depth_m" not in meta:
        raise ValueError(f"{path}: no crack_depth_m in the file's gearlib metadata")
    return round(float(meta["crack_depth_m"]) * 1e3, 9)


def write_paper_report(
    html_path: str | Path,
    config: Mapping[str, Any],
    stiffness_paths: Sequence[str | Path],
    signal_paths: Sequence[str | Path],
    table3_path: str | Path,
    modes_path: str | Path,
    readings_path: str | Path,
    channel: str,
    figure_dir: str | Path | None = None,
    *,
    fem_summary_path: str | Path,
    fem_curves_path: str | Path,
) -> Path:
    """Build ``reports/paper.html`` from the pipeline's files (see :func:`paper_report`).

    Crack depths are read from each file's metadata; spectra are computed here with
    `gearlib.signals.spectrum.amplitude_spectrum` (Hann window) over each whole record.
    """
    stiffness = {_depth_mm(p): pd.read_parquet(p) for p in stiffness_paths}
    signals = {_depth_mm(p): pd.read_parquet(p) for p in signal_paths}
    if set(stiffness) != set(signals) or 0.0 not in signals:
        raise ValueError(f"the stiffness tables (q = {sorted(stiffness)} mm) and the runs "
                         f"(q = {sorted(signals)} mm) must cover the same depths, 0 included")
    meta = read_metadata(signal_paths[0])
    spectra = {}
    for q, df in signals.items():
        f, a = amplitude_spectrum(df[channel].to_numpy(), meta["fs_hz"])
        spectra[q] = pd.DataFrame({"frequency_Hz": f, "amplitude": a})
    modes = json.loads(Path(modes_path).read_text())
    rep = paper_report(stiffness, signals, spectra, pd.read_parquet(table3_path),
                       modes["natural_frequencies_hz"], config, meta, channel,
                       pd.read_parquet(readings_path), pd.read_parquet(fem_summary_path),
                       pd.read_parquet(fem_curves_path))
    return rep.write(html_path, figure_dir)
