"""reports/faults.html: each tooth fault besides the pitch crack, at its severities, against the healthy pair.

Per fault type of the configuration (`gearlib.physics.faults`): the mesh stiffness over a
revolution against the healthy one, with the closed-form check of where the fault acts beside it
(:func:`gearlib.physics.faults.fault_check`); the amplitude spectrum of the report's channel at the
largest severity against the healthy run; and the condition indicators of every severity relative
to healthy, the ones that react most named. The runs are nominal (no specimen variation, no
sensor noise) at the paper's operating point, beside the paper report's healthy run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from gearlib.core.io import read_metadata
from gearlib.physics.faults import FaultCase, fault_check
from gearlib.report.figures.faults import fault_stiffness_figure
from gearlib.report.figures.paper import spectrum_figure
from gearlib.report.html import HtmlReport
from gearlib.signals.features import compute_features
from gearlib.signals.spectrum import amplitude_spectrum

#: What each fault's model is, in a sentence (README: Faults besides the pitch crack).
FAULT_MODELS = {
    "tip_chip": ("the tip above r_a − h_chip removed over a part of the face width (the slice method: the "
                 "chipped slices leave contact where the contact radius reaches r_a − h_chip, the rest of the "
                 "width keeps its contact)"),
    "spall": ("a pit over a part of the face width from start_radius_mm up the profile (the slice method: the "
              "spalled slices carry nothing while the contact is in the pit)"),
    "root_crack": ("a crack from the base circle into the tooth at angle nu to the centreline (the potential energy "
                   "method with the reduced section of Wu, Zuo and Parey 2008 between the crack's start and point g; "
                   "over a part of the width, slices)"),
    "missing_tooth": ("tooth 0 broken off at the root: its pair carries nothing, so the mesh has no pair in "
                      "contact for 2 − ε of a pitch, and the gears separate and strike through the backlash"),
}


#: Below this an indicator of the noise-free healthy run is round-off (the units of each indicator).
ROUND_OFF = 1e-9


def indicator_table(signals: Mapping[float, pd.DataFrame], meta: Mapping[str, Any], channels: Sequence[str],
                    features: Sequence[str]) -> pd.DataFrame:
    """``features`` of each record (severity -> signal; 0 healthy) and channel, and their change
    relative to healthy: one row per channel and severity."""
    rows = []
    for channel in channels:
        values = {s: compute_features(df[channel].to_numpy(), meta["fs_hz"], meta["speed_rpm"], meta["teeth_pinion"],
                                      meta["teeth_gear"]) for s, df in signals.items()}
        for s in sorted(values):
            row = {"channel": channel, "severity": s}
            for f in features:
                row[f] = values[s][f]
                row[f"{f}_change"] = values[s][f] / values[0.0][f] - 1.0
            rows.append(row)
    return pd.DataFrame(rows)


def faults_report(cases: Sequence[FaultCase], stiffness: Mapping[str, pd.DataFrame], signals: Mapping[str, pd.DataFrame],
                  healthy_stiffness: pd.DataFrame, healthy_signals: pd.DataFrame, config: Mapping[str, Any],
                  meta: Mapping[str, Any], channel: str, features: Sequence[str],
                  fem_checks: Mapping[str, pd.DataFrame] | None = None) -> HtmlReport:
    """The fault page.

    Parameters
    ----------
    cases : sequence of FaultCase
        Every fault and severity (`gearlib.physics.faults.fault_cases`).
    stiffness, signals : mapping of str to DataFrame
        ``FaultCase.name`` -> its stiffness table and its nominal run.
    healthy_stiffness, healthy_signals : DataFrame
        The healthy pair's table and run at the same operating point.
    config : mapping
        The configuration the tables were computed with (``gear_pair``, ``crack``, ``stiffness``).
    meta : mapping
        A run's metadata (``fs_hz``, ``speed_rpm``, ``teeth_pinion``, ``teeth_gear``, ``input_torque_Nm``).
    channel : str
        The spectra's channel.
    features : sequence of str
        The indicators tabulated.
    fem_checks : mapping of str to DataFrame, optional
        Fault type -> its potential-energy model against the finite-element one across the whole
        width (``root_crack``: `gearlib.physics.fem.comparison.root_crack_comparison`'s summary).
    """
    z1 = int(meta["teeth_pinion"])
    f_s = float(meta["speed_rpm"]) / 60.0
    rep = HtmlReport("gearlib: tooth faults besides the pitch crack")
    rep.paragraph(
        f"Each fault of the configuration's faults section on pinion tooth 0, at each of its severities, run "
        f"nominally (no specimen variation, no sensor noise) at T_p = {meta['input_torque_Nm']:g} N·m and "
        f"{meta['speed_rpm']:g} rpm, beside the healthy run of the paper report. Every severity grid is an "
        "assumption stated in the configuration.")
    checks = []
    for fault in dict.fromkeys(c.fault for c in cases):
        mine = sorted((c for c in cases if c.fault == fault), key=lambda c: c.severity)
        label = {0.0: "healthy", **{c.severity: c.label for c in mine}}.get
        kind = fault.replace("_", " ")
        rep.heading(kind.capitalize())
        rep.paragraph(f"The model: {FAULT_MODELS[fault]}.")
        tables = {0.0: healthy_stiffness, **{c.severity: stiffness[c.name] for c in mine}}
        found = [fault_check(config, c, stiffness[c.name], healthy_stiffness) for c in mine]
        checks += found
        marks = {c.severity: f["predicted_deg"] for c, f in zip(mine, found) if fault != "missing_tooth"}
        if fem_checks and fault in fem_checks:
            rep.paragraph("Its independent check: the same tooth by plane finite elements (crack faces frictionless), "
                          "the crack across the whole width; the largest drop of the cracked pair's stiffness and of "
                          "the mesh stiffness, and where, by the potential energy method under both readings of "
                          "point g and by FE.")
            rep.table(f"fem_{fault}", fem_checks[fault], "Potential energy method against finite elements.")
        rep.figure(f"stiffness_{fault}", fault_stiffness_figure(tables, label, z1, marks,
                                                                f"{kind.capitalize()}: mesh stiffness against healthy"),
                   "Mesh stiffness with the fault on tooth 0 at each severity against the healthy pair; dashed: "
                   "where the closed form puts the fault's start and end.")
        worst = mine[-1]
        spectra = {}
        for s, df in ((0.0, healthy_signals), (worst.severity, signals[worst.name])):
            f, a = amplitude_spectrum(df[channel].to_numpy(), meta["fs_hz"])
            spectra[s] = pd.DataFrame({"frequency_Hz": f, "amplitude": a})
        rep.figure(f"spectrum_{fault}", spectrum_figure(spectra, channel, z1 * f_s, f_s, label=label),
                   f"Amplitude spectrum of {channel}, healthy and {worst.label}: mesh harmonics and the "
                   "shaft-order sidebands the fault adds.")
        runs = {0.0: healthy_signals, **{c.severity: signals[c.name] for c in mine}}
        table = indicator_table(runs, meta, [channel, "dte"], features)
        at = table[table["severity"] == worst.severity]
        healthy = table[table["severity"] == 0.0]
        # a noise-free run of perfect gears leaves some indicators (SER) at round-off when healthy: their
        # ratio to it measures the round-off, not the fault
        floor = [f for f in features if healthy[f].abs().max() < ROUND_OFF]
        change = at[[f"{f}_change" for f in features if f not in floor]].abs().max()
        top = change.sort_values(ascending=False).index[:3]
        rep.paragraph(f"At {worst.label} the indicators that react most (largest change against healthy over "
                      f"{channel} and dte): " + ", ".join(f"{t[:-len('_change')]} {change[t]:.3g}" for t in top)
                      + " (the size of the relative change; 1 = doubled)"
                      + (f"; {', '.join(floor)} of the healthy run at round-off (below {ROUND_OFF:g}: no sensor "
                         "noise, perfect gears), so its change is no measure" if floor else "") + ".")
        rep.table(f"indicators_{fault}", table, f"Condition indicators of {channel} and dte at each severity (0: "
                  "healthy) and their change relative to healthy.")
    rep.heading("The checks")
    rep.paragraph("Where the closed forms of the involute and the path of contact put each fault (chip: where the "
                  "contact radius reaches r_a − h_chip; spall: the involute arc length l above its lower edge; "
                  "missing tooth: (2 − ε) 2π/z1 without contact), against where the stiffness table has it, in "
                  "table steps.")
    rep.table("checks", pd.DataFrame(checks), "Closed-form against table, per fault and severity.")
    return rep


def write_faults_report(html_path: str | Path, stiffness_paths: Sequence[str | Path], signal_paths: Sequence[str | Path],
                        healthy_stiffness_path: str | Path, healthy_signal_path: str | Path, channel: str,
                        features: Sequence[str], figure_dir: str | Path | None = None,
                        fem_paths: Mapping[str, str | Path] | None = None) -> Path:
    """Build ``reports/faults.html`` from the fault jobs' files (see :func:`faults_report`); the
    cases come from each file's metadata, ``fem_paths`` maps a fault type to its FE check."""
    cases = [FaultCase.from_metadata(read_metadata(p)) for p in stiffness_paths]
    stiffness = {c.name: pd.read_parquet(p) for c, p in zip(cases, stiffness_paths)}
    signals = {FaultCase.from_metadata(read_metadata(p)).name: pd.read_parquet(p) for p in signal_paths}
    meta = read_metadata(healthy_signal_path)
    rep = faults_report(cases, stiffness, signals, pd.read_parquet(healthy_stiffness_path),
                        pd.read_parquet(healthy_signal_path), meta["config"], meta, channel, features,
                        {k: pd.read_parquet(v) for k, v in (fem_paths or {}).items()})
    return rep.write(html_path, figure_dir)
