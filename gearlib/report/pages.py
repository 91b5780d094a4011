"""Self-contained HTML reports: the paper reproduced, the dataset and the benchmark.

A report is one HTML file with its figures embedded as base64 PNG and its tables as HTML, and
no reference to anything outside the file (no CDN, no stylesheet, no script), so it opens
offline. The builders take the pipeline's tables (DataFrames, the columns of the project's
contracts) and return an :class:`HtmlReport`; ``write`` saves it atomically, optionally with
each figure as a PNG beside it (for Snakemake's own report).
"""

from __future__ import annotations

import base64
import html
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearlib import __version__
from gearlib.core.channels import channel_unit
from gearlib.report import figures
from gearlib.core.io import atomic_path, read_metadata, read_units
from gearlib.report.table3 import PAPER_TABLE3, TABLE3_INDICES, table3_trends

#: Figure names of each report, in page order (also the PNG file names, ``<name>.png``).
PAPER_FIGURES = ("stiffness", "g_point_readings", "fem_crack", "time_response", "spectrum", "table3_indices")
DATASET_FIGURES = ("counts", "feature_distributions", "feature_trends")
BENCHMARK_FIGURES = ("pod", "roc", "scores", "noise_robustness", "confusion", "leakage")

#: Table names of each report (``id`` of each ``<table>`` in the page).
PAPER_TABLES = ("g_point_readings", "fem_crack", "sidebands", "table3_consistency", "table3", "table3_trends",
                "natural_frequencies", "parameters")
DATASET_TABLES = ("counts",)
BENCHMARK_TABLES = ("detection_headline", "detection_best", "detection_rate_vs_depth", "detectors", "summary_primary", "summary",
                    "leakage")

#: Configuration sections the paper's runs depend on (listed in full in the paper report).
PAPER_PARAMETER_SECTIONS = ("gear_pair", "crack", "disks", "pinion_shaft", "gear_shaft", "stiffness",
                            "simulation", "paper")

_CSS = """
body{font-family:sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #bbb;margin-top:2em}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.92em;color:#444;margin-top:.4em}
table{border-collapse:collapse;font-size:.85em;margin:1em 0}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f2f2f2}
caption{caption-side:top;text-align:left;font-weight:bold;padding:.3em 0}
.note{background:#fff8e1;border-left:4px solid #f0b400;padding:.5em 1em}
footer{margin-top:3em;font-size:.8em;color:#777}
"""


def _fmt(value: Any, digits: int = 4) -> str:
    """A table cell: floats to ``digits`` significant digits, anything else as ``str``."""
    if isinstance(value, (float, np.floating)):
        return f"{value:.{digits}g}" if math.isfinite(value) else str(value)
    return str(value)


@dataclass
class HtmlReport:
    """An HTML page assembled from headings, paragraphs, figures and tables.

    Attributes
    ----------
    title : str
        Page title.
    figures : dict of str to bytes
        PNG bytes of each figure by name, in insertion order.
    tables : dict of str to DataFrame
        Each table by name.
    """

    title: str
    parts: list[str] = field(default_factory=list)
    figures: dict[str, bytes] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)

    def heading(self, text: str, level: int = 2) -> None:
        """Add a section heading."""
        self.parts.append(f"<h{level}>{html.escape(text)}</h{level}>")

    def paragraph(self, text: str, note: bool = False) -> None:
        """Add a paragraph of plain text (escaped); ``note`` highlights it."""
        cls = ' class="note"' if note else ""
        self.parts.append(f"<p{cls}>{html.escape(text)}</p>")

    def figure(self, name: str, fig: Figure, caption: str) -> None:
        """Embed ``fig`` as a base64 PNG under ``id="fig-<name>"``."""
        if name in self.figures:
            raise ValueError(f"figure {name!r} is already in the report")
        png = figures.figure_png(fig)
        self.figures[name] = png
        data = base64.b64encode(png).decode("ascii")
        self.parts.append(
            f'<figure id="fig-{name}"><img alt="{html.escape(name)}" '
            f'src="data:image/png;base64,{data}"><figcaption><b>{html.escape(name)}.</b> '
            f"{html.escape(caption)}</figcaption></figure>"
        )

    def table(self, name: str, df: pd.DataFrame, caption: str, index: bool = False,
              collapsed: bool = False) -> None:
        """Add ``df`` as an HTML table under ``id="table-<name>"`` (folded if ``collapsed``)."""
        if name in self.tables:
            raise ValueError(f"table {name!r} is already in the report")
        self.tables[name] = df
        body = df.to_html(index=index, border=0, float_format=_fmt,
                          na_rep="—", escape=True)
        body = body.replace("<table", f'<table id="table-{name}"', 1)
        body = body.replace(">", f"><caption>{html.escape(caption)}</caption>", 1)
        if collapsed:
            body = (f"<details><summary>{html.escape(caption)} ({len(df)} rows)</summary>{body}"
                    "</details>")
        self.parts.append(body)

    def render(self) -> str:
        """The whole page as one string."""
        return (
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{html.escape(self.title)}</h1>\n" + "\n".join(self.parts)
            + f"\n<footer>gearlib {html.escape(__version__)}</footer></body></html>\n"
        )

    def write(self, path: str | Path, figure_dir: str | Path | None = None) -> Path:
        """Write the page atomically; with ``figure_dir``, also each figure as ``<name>.png``."""
        path = Path(path)
        if figure_dir is not None:
            for name, png in self.figures.items():
                target = Path(figure_dir) / f"{name}.png"
                with atomic_path(target) as tmp:
                    tmp.write_bytes(png)
        with atomic_path(path) as tmp:
            tmp.write_text(self.render(), encoding="utf-8")
        return path


# --------------------------------------------------------------------------- paper

def table3_consistency(paper: pd.DataFrame = PAPER_TABLE3) -> pd.DataFrame:
    """Check the identities every signal satisfies on the paper's Table 3.

    For any signal, impulse factor = peak factor × waveform factor, and margin factor >=
    impulse factor >= peak factor (standard definitions, `gearlib.signals.indices`).

    Parameters
    ----------
    paper : DataFrame
        Index ``crack_depth_mm``, columns the Table 3 indices (`gearlib.report.table3.PAPER_TABLE3`).

    Returns
    -------
    DataFrame
        Per crack depth: peak × waveform, the published impulse factor, their difference,
        whether the ordering holds, and which of the three factors is the smallest.
    """
    out = pd.DataFrame({"crack_depth_mm": paper.index.to_numpy()})
    p = paper.reset_index(drop=True)
    out["peak × waveform"] = p["peak_factor"] * p["waveform_factor"]
    out["published impulse"] = p["impulse_factor"]
    out["difference"] = out["peak × waveform"] - out["published impulse"]
    out["margin ≥ impulse ≥ peak"] = (
        (p["margin_factor"] >= p["impulse_factor"]) & (p["impulse_factor"] >= p["peak_factor"])
    ).map({True: "holds", False: "violated"})
    out["smallest of margin, impulse, peak"] = (
        p[["margin_factor", "impulse_factor", "peak_factor"]].idxmin(axis=1))
    return out


def table3_side_by_side(ours: pd.DataFrame) -> pd.DataFrame:
    """The paper's Table 3 rows, then ours for each channel.

    Parameters
    ----------
    ours : DataFrame
        `gearlib.report.table3.table3` output with its index as columns (``channel``,
        ``crack_depth_mm``, the indices).

    Returns
    -------
    DataFrame
        Columns ``source`` ("paper" or the channel), ``crack_depth_mm`` and the indices.
    """
    p = PAPER_TABLE3.reset_index().assign(source="paper")
    o = ours.rename(columns={"channel": "source"})
    cols = ["source", "crack_depth_mm", *TABLE3_INDICES]
    return pd.concat([p[cols], o[cols]], ignore_index=True)


def parameter_table(config: Mapping[str, Any], sections: Sequence[str]) -> pd.DataFrame:
    """Every parameter of ``sections`` of a configuration as rows (section, key, value), numbers
    to six significant digits."""
    rows = []
    for section in sections:
        for key, value in config.get(section, {}).items():
            if isinstance(value, (list, tuple)):
                value = ", ".join(_fmt(v, 6) for v in value)
            rows.append({"section": section, "parameter": key, "value": _fmt(value, 6)})
    return pd.DataFrame(rows, columns=["section", "parameter", "value"])


def cracked_pair_stiffness(table: pd.DataFrame, teeth_pinion: int) -> pd.DataFrame:
    """The cracked tooth's single-pair stiffness over its contact, from a revolution table.

    By the convention of `gearlib.physics.mesh_stiffness.mesh_stiffness_revolution`, tooth 0 (the
    cracked one) enters contact at angle 0: during the first mesh period it is the newest pair
    (``pair_1_N_per_m``), afterwards the preceding pair (``pair_2_N_per_m``) until it leaves,
    where ``cracked_tooth_in_contact`` first turns false.

    Returns
    -------
    DataFrame
        ``pinion_angle_rad`` [rad] and ``single_pair_N_per_m`` [N/m].
    """
    in_contact = table["cracked_tooth_in_contact"].to_numpy(bool)
    n_contact = int(np.argmin(in_contact)) if not in_contact.all() else len(in_contact)
    per_mesh = len(table) // teeth_pinion
    i = np.arange(n_contact)
    k = np.where(i < per_mesh, table["pair_1_N_per_m"].to_numpy()[:n_contact],
                 table["pair_2_N_per_m"].to_numpy()[:n_contact])
    return pd.DataFrame({"pinion_angle_rad": table["pinion_angle_rad"].to_numpy()[:n_contact],
                         "single_pair_N_per_m": k})


def g_reading_comparison(config: Mapping[str, Any], crack_depths_mm: Sequence[float]) -> pd.DataFrame:
    """Mesh stiffness under each reading of the crack point g (`gearlib.physics.crack.G_READINGS`).

    Parameters
    ----------
    config : mapping
        Configuration with the ``gear_pair``, ``crack`` and ``stiffness`` sections.
    crack_depths_mm : sequence of float
        Crack depths q [mm]; 0 is skipped (both readings coincide without a crack).

    Returns
    -------
    DataFrame
        ``reading``, ``crack_depth_mm``, ``pinion_angle_rad``, ``mesh_stiffness_N_per_m``, over
        the first three mesh periods (the cracked tooth's contact and its neighbours).
    """
    from dataclasses import replace

    from gearlib.physics.crack import G_READINGS
    from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution
    from gearlib.core.parameters import GearPair

    gears = GearPair.from_config(config)
    base = StiffnessModel.from_config(config)
    angle = math.radians(config["crack"]["angle_deg"])
    n_rev = config["stiffness"]["positions_per_revolution"]
    keep = 3 * n_rev // gears.teeth_pinion
    parts = []
    for q in crack_depths_mm:
        if q == 0:
            continue
        for reading in G_READINGS:
            t = mesh_stiffness_revolution(gears, q * 1e-3, angle, n_rev,
                                          model=replace(base, g_reading=reading))
            parts.append(t.iloc[:keep][["pinion_angle_rad", "mesh_stiffness_N_per_m"]]
                         .assign(reading=reading, crack_depth_mm=float(q)))
    cols = ["reading", "crack_depth_mm", "pinion_angle_rad", "mesh_stiffness_N_per_m"]
    return pd.concat(parts, ignore_index=True)[cols]


def g_reading_table(readings: pd.DataFrame, healthy: pd.DataFrame) -> pd.DataFrame:
    """Per crack depth and reading: the largest stiffness loss to the crack [N/m and %].

    ``healthy`` is the q = 0 revolution table; losses are relative to it at the same angle.
    """
    k0 = healthy.set_index("pinion_angle_rad")["mesh_stiffness_N_per_m"]
    rows = []
    for (q, reading), grp in readings.groupby(["crack_depth_mm", "reading"], sort=True):
        ref = k0.reindex(grp["pinion_angle_rad"]).to_numpy()
        loss = 1.0 - grp["mesh_stiffness_N_per_m"].to_numpy() / ref
        rows.append({"crack_depth_mm": q, "reading": reading,
                     "largest_loss_N_per_m": float(np.nanmax(ref - grp["mesh_stiffness_N_per_m"].to_numpy())),
                     "largest_loss_percent": 100.0 * np.nanmax(loss)})
    return pd.DataFrame(rows)


def sideband_table(spectra: Mapping[float, pd.DataFrame], speed_rpm: float, teeth_pinion: int,
                   harmonics: int = 4) -> pd.DataFrame:
    """Mesh lines and their shaft-order sidebands, per crack depth and mesh harmonic.

    Read off each spectrum with `gearlib.signals.spectrum` (six sidebands each side, SER of Hanna et
    al.): the line amplitude at h f_m, the sum of the sideband amplitudes h f_m ± k f_s and the
    sideband energy ratio, all in the spectrum's unit except SER [-].
    """
    from gearlib.signals.spectrum import (line_amplitudes, mesh_frequency_hz, sideband_amplitudes,
                                  sideband_energy_ratio)

    rows = []
    f_m = mesh_frequency_hz(speed_rpm, teeth_pinion)
    for q in sorted(spectra):
        f = spectra[q]["frequency_Hz"].to_numpy()
        a = spectra[q]["amplitude"].to_numpy()
        for h in range(1, harmonics + 1):
            _, side = sideband_amplitudes(f, a, speed_rpm, teeth_pinion, h)
            rows.append({"crack_depth_mm": q, "harmonic": h, "frequency_Hz": h * f_m,
                         "mesh_line": float(line_amplitudes(f, a, h * f_m)[0]),
                         "sideband_sum": float(side.sum()),
                         "ser": sideband_energy_ratio(f, a, speed_rpm, teeth_pinion, h)})
    return pd.DataFrame(rows)


def non_mesh_lines(spectrum: pd.DataFrame, mesh_frequency_hz: float, fs_hz: float,
                   rel: float = 0.01) -> pd.DataFrame:
    """Strong spectral lines that are not mesh harmonics, and the harmonic each would fold from.

    A line counts if it is a local maximum above ``rel`` times the largest line and lies more
    than two bins from every h f_m. A mesh harmonic h f_m above the Nyquist frequency fs/2
    appears, if the signal was sampled without an anti-alias filter, at |h f_m - k fs|; the
    smallest such h within two bins is reported (0 if none).

    Returns
    -------
    DataFrame
        ``frequency_Hz``, ``amplitude`` and ``folded_harmonic``.
    """
    from scipy.signal import find_peaks

    f = spectrum["frequency_Hz"].to_numpy()
    a = spectrum["amplitude"].to_numpy()
    df = f[1] - f[0]
    peaks, _ = find_peaks(a, height=rel * a[1:].max())
    rows = []
    for i in peaks:
        h_near = round(f[i] / mesh_frequency_hz)
        if h_near >= 1 and abs(f[i] - h_near * mesh_frequency_hz) <= 2 * df:
            continue
        folded = 0
        for h in range(1, 4 * int(fs_hz / mesh_frequency_hz) + 1):
            f_h = h * mesh_frequency_hz
            if f_h > fs_hz / 2 and abs(abs(f_h - round(f_h / fs_hz) * fs_hz) - f[i]) <= 2 * df:
                folded = h
                break
        rows.append({"frequency_Hz": f[i], "amplitude": a[i], "folded_harmonic": folded})
    return pd.DataFrame(rows, columns=["frequency_Hz", "amplitude", "folded_harmonic"])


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
        Mesh stiffness under each reading of the crack point g (:func:`g_reading_comparison`).
    fem_summary, fem_curves : DataFrame
        The crack model against finite elements (`gearlib.physics.fem.pem_fem_comparison`).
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
    rep.figure("stiffness", figures.stiffness_figure(stiffness, single_pair, z1, width),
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
    rep.figure("g_point_readings", figures.reading_figure(readings, stiffness[min(stiffness)]),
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
    rep.figure("fem_crack", figures.fem_crack_figure(fem_curves),
               "Added compliance of the crack along the path of contact, s − s_pitch = 0 at the crack "
               "mouth (the pitch point): potential-energy model under both readings of g (dashed, "
               "dotted) and finite elements (solid, with its load positions).")

    rep.heading("Time responses and spectra")
    rep.figure("time_response",
               figures.time_response_figure(signals, channel, speed, z1),
               f"Response {channel} for each crack depth over the whole record (dotted lines: "
               f"pinion revolutions, every {1e3 / f_s:.1f} ms), its difference from the healthy "
               "response (the part the crack adds, an impact each time the cracked tooth passes "
               "through the mesh), and a zoom where that difference is largest, with the healthy "
               "response dashed.")
    sidebands = sideband_table(spectra, speed, z1)
    deepest = sidebands[sidebands["crack_depth_mm"] == max(spectra)]
    zoom_h = int(deepest.loc[deepest["sideband_sum"].idxmax(), "harmonic"])
    rep.figure("spectrum",
               figures.spectrum_figure(spectra, channel, f_m, f_s, zoom_harmonic=zoom_h),
               f"Amplitude spectrum of {channel} (Hann window, whole record), logarithmic axes: "
               f"the mesh frequency f_m = {f_m:.1f} Hz and its harmonics (left); zoom on "
               f"{zoom_h}·f_m, the harmonic with the largest sidebands for the deepest crack, with "
               f"the sidebands ± k f_s, f_s = {f_s:.2f} Hz (right). The healthy pair repeats "
               "every mesh period, so its sidebands stay at round-off level; a crack raises them.")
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
               figures.table3_figure(ours, PAPER_TABLE3.reset_index(), TABLE3_INDICES),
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


# --------------------------------------------------------------------------- dataset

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
    for col in ("run_id", "window_id", "crack_depth_mm", "input_torque_Nm", "speed_rpm", "snr_db",
                "channel", "label", *feature_names):
        if col not in features.columns:
            raise ValueError(f"the feature table has no column {col!r}")
    if channel not in set(features["channel"]):
        raise ValueError(f"channel {channel!r} is not in the feature table; it has "
                         f"{sorted(set(features['channel']))}")
    clean_snr = float(features["snr_db"].max())
    view = features[(features["channel"] == channel) & (features["snr_db"] == clean_snr)]
    rep = HtmlReport("gearlib: the labelled dataset")
    n_windows = len(features.drop_duplicates(["run_id", "window_id"]))
    rep.paragraph(
        f"{len(features)} rows: {n_windows} windows from {features['run_id'].nunique()} runs, each "
        f"for {features['channel'].nunique()} channels and {features['snr_db'].nunique()} noise "
        f"levels (SNR {', '.join(f'{v:g}' for v in sorted(features['snr_db'].unique()))} dB). "
        f"The distribution and trend figures show channel {channel} at the cleanest level, "
        f"{clean_snr:g} dB."
    )
    rep.heading("Counts per label and condition")
    counts = figures.window_counts(features)
    rep.table("counts", counts.rename_axis(columns=None).reset_index(),
              "Windows per operating condition (rows) and label.")
    rep.figure("counts", figures.counts_figure(features),
               "Windows per operating condition and label (a window is counted once, not per "
               "channel or noise level).")
    rep.heading("Feature distributions by crack depth")

    rep.figure("feature_distributions",
               figures.feature_distribution_figure(view, feature_names, units, channel_unit(channel)),
               f"Box plots (quartiles, whiskers at 1.5 IQR, outliers hidden) of each feature by "
               f"crack depth, all operating conditions pooled, channel {channel}, {clean_snr:g} dB.")
    rep.heading("Feature trends per operating condition")
    rep.figure("feature_trends", figures.feature_trend_figure(view, feature_names),
               "Median of each feature against crack depth, divided by its healthy median in the "
               "same condition; one panel per input torque (rows) and speed (columns).")
    return rep


# --------------------------------------------------------------------------- benchmark

def _clean_rows(scores: pd.DataFrame, channel_set: str | None = "all") -> pd.DataFrame:
    """Rows trained and tested at the cleanest noise level on ``channel_set``
    (``None``: every single-channel set, not ``"all"``)."""
    clean = scores["snr_db"].max()
    sets = scores["channel_set"] != "all" if channel_set is None else scores["channel_set"] == channel_set
    keep = sets & (scores["snr_db"] == clean) & (scores["train_snr_db"] == clean)
    return scores[keep]


def primary_summary(scores: pd.DataFrame, metrics: Mapping[str, str],
                    column: str = "protocol") -> pd.DataFrame:
    """"mean ± std" over folds of each task's metric, rows (task, model), one column per value
    of ``column`` (in order of appearance)."""
    rows = []
    for task, metric in metrics.items():
        sub = scores[scores["task"] == task]
        g = sub.groupby(["model", column], sort=False)[metric].agg(["mean", "std"])
        for (model, key), r in g.iterrows():
            std = 0.0 if pd.isna(r["std"]) else r["std"]
            rows.append({"task": task, "metric": metric, "model": model, column: key,
                         "cell": f"{r['mean']:.3f} ± {std:.3f}"})
    if not rows:
        return pd.DataFrame(columns=["task", "metric", "model"])
    long = pd.DataFrame(rows)
    wide = long.pivot_table(index=["task", "metric", "model"], columns=column, values="cell",
                            aggfunc="first", sort=False)
    return wide.reindex(columns=list(pd.unique(long[column]))).rename_axis(columns=None).reset_index()


def confusion_tables(confusion: pd.DataFrame, protocol: str,
                     channel_set: str = "all") -> dict[str, pd.DataFrame]:
    """Square count tables (true × predicted) per task and model, summed over folds.

    ``confusion`` is ``confusion.parquet`` (long form: ``task``, ``model``, ``protocol``,
    ``channel_set``, ``train_snr_db``, ``snr_db``, ``fold``, ``true_class``, ``predicted_class``,
    ``count``); rows of ``protocol`` and ``channel_set`` at the cleanest level are used, and
    classes keep the order in which the table lists them.
    """
    sub = _clean_rows(confusion[confusion["protocol"] == protocol], channel_set)
    out = {}
    for (task, model), grp in sub.groupby(["task", "model"], sort=False):
        labels = list(pd.unique(pd.concat([grp["true_class"], grp["predicted_class"]])))
        m = grp.pivot_table(index="true_class", columns="predicted_class", values="count",
                            aggfunc="sum", fill_value=0)
        out[f"{task}: {model}"] = m.reindex(index=labels, columns=labels, fill_value=0)
    return out


def leakage_table(scores: pd.DataFrame, metrics: Mapping[str, str], leaky_protocol: str,
                  main_protocol: str) -> pd.DataFrame:
    """Mean score per task and model under the leaky and the honest split, and their gap
    (NaN for a model scored under only one; tasks scored under only one are left out)."""
    rows = []
    for task, metric in metrics.items():
        sub = scores[scores["task"] == task]
        mean = sub.groupby(["model", "protocol"])[metric].mean().unstack("protocol")
        if not {leaky_protocol, main_protocol} <= set(mean.columns):
            continue
        for model in mean.index:
            leaky = mean.loc[model, leaky_protocol]
            honest = mean.loc[model, main_protocol]
            rows.append({"task": task, "model": model, "metric": metric, leaky_protocol: leaky,
                         main_protocol: honest, "leaky − honest": leaky - honest})
    return pd.DataFrame(rows)


def detection_section(rep: HtmlReport, detections: pd.DataFrame, metrics: pd.DataFrame, pods: pd.DataFrame,
                      curves: pd.DataFrame, reference: tuple[str, str] = ("fm4", "dte")) -> None:
    """The detection-capability part of the benchmark page (tables of `gearlib.ml.detection`): a90
    per variant first, then per variant the POD and ROC curves and the tables."""
    from gearlib.ml import detection, findings

    alphas = sorted(pd.unique(metrics["fa_target"]))
    alpha = alphas[0]
    rep.heading("Detection capability")
    rep.paragraph(
        "Every detector alarms when its score exceeds a threshold set for a target false-alarm rate on "
        "out-of-fold scores of the healthy training runs only; the test runs never set a threshold. Folds "
        "by run (group_by_run) or by specimen (leave_one_specimen_out: one gear pair, its whole crack growth "
        "history, held out, as a new gearbox). The standard features describe each window alone; the "
        "specimen_baseline set adds its change from the specimen's own healthy baseline record (NA4*, NB4*, "
        "residual and difference signals of TSA minus the baseline's TSA, each indicator's change). "
        "healthy_only detectors (condition-indicator thresholds, Mahalanobis / Hotelling T², one-class "
        "models) see healthy training runs only; group_by_run detectors are classifiers trained on healthy "
        "and cracked runs. a90 is the crack depth detected with probability 0.9 (MIL-HDBK-1823A hit/miss "
        "model fitted by maximum likelihood), a90/95 its one-sided 95 % likelihood-ratio upper bound; "
        "neither is extrapolated beyond the tested depths. The best detector is chosen on the same test "
        "folds it is scored on (optimistic by the selection); the reference, "
        f"{reference[0]} of {reference[1]}, is fixed in advance.")
    rep.table("detection_headline", findings.headline_table(metrics, pods, alpha),
              f"a90 per variant: the best detector of each variant, folds, feature set and noise level at a "
              f"target false-alarm rate of {alpha:.0%} (a90 and a90/95 [mm], balanced accuracy, ROC AUC).")
    sentence = findings.variants_sentence(metrics, pods, alpha)
    if sentence:
        rep.paragraph(sentence.replace("\n- ", " ").replace("\n", " ").replace("`", ""))
    rec = detection.recall_columns(metrics)
    at = metrics[np.isclose(metrics["fa_target"], alpha)]
    best = pd.concat([detection.best_detectors(metrics[metrics["variant"] == v], alpha, findings.HEADLINE_KEYS)
                      for v in pd.unique(metrics["variant"])])
    ref = at[(at["detector"] == reference[0]) & (at["channel_set"] == reference[1]) & (at["baseline"] == "global")
             & (at["features"] == "standard") & (at["folds"] == at["folds"].iloc[0])]
    chosen = pd.concat([best, ref]).drop_duplicates(subset=detection.DETECTOR_KEYS)
    rep.table("detection_best", findings.capability_table(metrics, pods, chosen),
              f"Per variant, the best detector per folds, feature set and noise level, and the reference, at a "
              f"target false-alarm rate of {alpha:.0%}: balanced accuracy, realised false-alarm and detection "
              "rates on the test runs, ROC AUC, a90 and a90/95 [mm].")
    rep.figure("pod", figures.pod_figure(chosen, pods, curves),
               f"Probability of detection against crack depth at a target false-alarm rate of {alpha:.0%}, one row "
               "per variant: fraction of test windows detected at each depth (points), the fitted hit/miss POD "
               "curve (logit in ln depth, solid), its lower 95 % confidence band (dotted: the upper bound on the "
               "depth a_p for each POD p), a90 (dashed) and a90/95 (triangle).")
    rep.figure("roc", figures.roc_figure(detections, chosen, alphas),
               "ROC curves of the same detectors, one row per variant, test windows of every fold pooled; dashed "
               "lines at the target false-alarm rates.")
    rates = metrics.merge(chosen[detection.DETECTOR_KEYS], on=detection.DETECTOR_KEYS)
    rep.table("detection_rate_vs_depth",
              rates[["variant", "folds", "features", "protocol", "snr_db", "detector", "channel_set", "baseline",
                     "fa_target", "false_alarm_rate", *rec]].rename(columns={c: c[len("recall_"):] for c in rec}),
              "Detection rate per crack depth [mm] of the same detectors at each target false-alarm rate, "
              "with the realised false-alarm rate on the healthy test runs.")
    rep.table("detectors", findings.capability_table(metrics, pods, metrics),
              "Every detector at every target false-alarm rate and noise level (realised rates on the "
              "test runs; a90 and a90/95 [mm])", collapsed=True)


def benchmark_report(
    scores: pd.DataFrame,
    summary: pd.DataFrame,
    confusion: pd.DataFrame,
    detection: Mapping[str, pd.DataFrame],
    main_protocol: str = "group_by_run",
    leaky_protocol: str = "random_window",
    noisy_protocol: str = "train_clean_test_noisy",
) -> HtmlReport:
    """The detection and classifier benchmark.

    Parameters
    ----------
    scores, summary, confusion : DataFrame
        ``data/benchmark/scores.parquet``, ``summary.parquet`` and ``confusion.parquet``
        (columns of `gearlib.ml.classifiers` and `gearlib.ml.summary`).
    detection : mapping of str to DataFrame
        ``detections``, ``metrics``, ``pods`` and ``curves``: ``detections.parquet``,
        ``detection_metrics.parquet``, ``pod.parquet`` and ``pod_curves.parquet``
        (`gearlib.ml.detection`).
    main_protocol : str
        The honest protocol (runs kept together), used for the noise and confusion figures.
    leaky_protocol : str
        The random-window split it is compared with.
    noisy_protocol : str
        Trained at the cleanest level, tested at every level.
    """
    from gearlib.ml.config import PRIMARY_METRIC, TIME_COLUMNS

    metrics = {t: PRIMARY_METRIC[t] for t in PRIMARY_METRIC if t in set(scores["task"])}
    clean = _clean_rows(scores)
    rep = HtmlReport("gearlib: the fault-detection and classifier benchmark")
    detection_section(rep, detection["detections"], detection["metrics"], detection["pods"], detection["curves"])
    rep.heading("Classifiers")
    rep.paragraph(
        f"{len(scores)} score rows: tasks {', '.join(metrics)}; models "
        f"{', '.join(pd.unique(scores['model']))}; protocols "
        f"{', '.join(pd.unique(scores['protocol']))}. Unless a figure varies them, figures show "
        f"all channels together, trained and tested at the cleanest noise level "
        f"({scores['snr_db'].max():g} dB). Classification is scored by balanced accuracy, the "
        "crack-depth regression by its mean absolute error."
    )
    rep.heading("Summary")
    rep.table("summary_primary", primary_summary(clean, metrics),
              "Primary score (balanced accuracy; MAE [mm] for the regression), mean ± standard "
              "deviation over folds, all channels, cleanest noise level.")
    # wall times are the only scores that change from run to run; leave them out of the page
    timing = [f"total_{c}" for c in TIME_COLUMNS]
    rep.table("summary", summary.drop(columns=timing, errors="ignore"),
              "Every score of summary.parquet: mean and standard deviation over folds, one row "
              "per task, model, protocol, channel set and noise level", collapsed=True)
    channels = _clean_rows(scores, channel_set=None)
    if len(channels):
        rep.table("channels", primary_summary(channels, metrics, column="channel_set"),
                  "Primary score per channel set (one sensor at a time), protocols pooled, "
                  "cleanest noise level: which sensor location carries the fault.")
    rep.heading("Scores per protocol and model")
    rep.figure("scores", figures.scores_figure(clean[clean["protocol"] != noisy_protocol], metrics),
               "Mean score over folds per protocol and model (error bars: standard deviation "
               "over folds), all channels, cleanest noise level.")
    rep.heading("Noise robustness")
    allch = scores[scores["channel_set"] == "all"]
    same = allch[(allch["protocol"] == main_protocol) & (allch["snr_db"] == allch["train_snr_db"])]
    cross = allch[allch["protocol"] == noisy_protocol]
    rep.figure("noise_robustness", figures.noise_figure(same, cross, metrics),
               f"Score against the sensor signal-to-noise ratio, mean over the folds of "
               f"{main_protocol}: trained and tested at each level (solid), trained at the "
               f"cleanest level and tested at each ({noisy_protocol}, dashed).")
    rep.heading("Confusion matrices")
    rep.figure("confusion", figures.confusion_figure(confusion_tables(confusion, main_protocol)),
               f"Confusion matrices of protocol {main_protocol} (all channels, cleanest level), "
               "counts summed over folds, each row normalised to its true class.")
    rep.heading("Leakage: random-window split against group split")
    rep.paragraph(
        "Windows cut from one run share that run's physical realisation (its tooth profile "
        "errors, load ripple, parameter scatter) and its operating point. A random split of "
        "windows puts windows of the same run in training and test, so a model can score by "
        "recognising the run rather than the crack; keeping each run on one side "
        f"({main_protocol}) removes that shortcut. The gap between the two is the leak."
    )
    rep.figure("leakage", figures.leakage_figure(clean, metrics, [leaky_protocol, main_protocol]),
               f"The same models under {leaky_protocol} (windows split at random) and "
               f"{main_protocol} (runs kept together); mean and standard deviation over folds.")
    rep.table("leakage", leakage_table(clean, metrics, leaky_protocol, main_protocol),
              "Mean score per task and model under each split, and the difference.")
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
    from gearlib.signals.spectrum import amplitude_spectrum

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


def write_dataset_report(html_path: str | Path, features_path: str | Path, channel: str,
                         feature_names: Sequence[str], figure_dir: str | Path | None = None) -> Path:
    """Build ``reports/dataset.html`` from ``data/dataset/features.parquet``."""
    rep = dataset_report(pd.read_parquet(features_path), read_units(features_path), feature_names,
                         channel)
    return rep.write(html_path, figure_dir)


def write_benchmark_report(html_path: str | Path, scores_path: str | Path, summary_path: str | Path,
                           confusion_path: str | Path, detection_paths: Mapping[str, str | Path],
                           figure_dir: str | Path | None = None) -> Path:
    """Build ``reports/benchmark.html`` from the benchmark's Parquet outputs.

    ``detection_paths`` maps ``detections``, ``metrics``, ``pods`` and ``curves`` to the detection
    tables (see :func:`benchmark_report`).
    """
    rep = benchmark_report(pd.read_parquet(scores_path), pd.read_parquet(summary_path),
                           pd.read_parquet(confusion_path),
                           {k: pd.read_parquet(v) for k, v in detection_paths.items()})
    return rep.write(html_path, figure_dir)
