"""The crack's effect by the potential-energy model and by finite elements, side by side (pitch or root crack)."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.parameters import GearPair, ParameterError
from gearlib.physics.crack import pitch_crack
from gearlib.physics.fem.crack import CRACK_LOCATIONS, added_compliance_interpolant, crack_compliance
from gearlib.physics.fem.settings import FEMSettings
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution, single_pair_stiffness
from gearlib.physics.root_crack import RootCrack, check_root_crack

ROOT_CRACK_ANGLE_RAD = math.radians(70.0)  # nu of the README table: a crack running nearly across the tooth


def pem_fem_comparison(config: dict[str, Any], fe_tables: dict[float, pd.DataFrame], location: str = "pitch",
                       angle_rad: float | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The crack's effect by the potential-energy model (both g readings) and by FE, side by side.

    Parameters
    ----------
    config : dict
        A merged configuration.
    fe_tables : dict
        Crack depth q [m] -> its `crack_compliance` table.
    location : {"pitch", "root"}
        The pitch crack, or the root crack across the whole face width
        (`gearlib.physics.root_crack`, ``fault=RootCrack(q, nu, L)`` of the revolution).
    angle_rad : float, optional
        The crack's angle [rad] (default: the configuration's ``crack.angle_deg``); the FE
        tables must be computed at it.

    Returns
    -------
    (summary, curves) : tuple of DataFrame
        ``summary``: one row per depth and model (``pem:half_thickness``, ``pem:crack_tip``,
        ``fem``): the largest single-pair stiffness drop [%] and where (s - s_pitch [mm]), the
        largest mesh stiffness drop over a revolution [%] and where (pinion angle from the
        cracked tooth's entry [deg]). ``curves``: dC(s) [m/N] of each model at the FE positions
        s [m] (also as s - s_pitch [mm]).
    """
    if location not in CRACK_LOCATIONS:
        raise ParameterError(f"crack location = {location!r} must be one of {CRACK_LOCATIONS}")
    gears = GearPair.from_config(config)
    geo = mesh_geometry(gears)
    angle = math.radians(config["crack"]["angle_deg"]) if angle_rad is None else angle_rad
    n_rev = config["stiffness"]["positions_per_revolution"]
    base = StiffnessModel.from_config(config)
    width = gears.tooth_width_m

    def placed(q, reading):
        if location == "pitch":
            return pitch_crack(geo.pinion, q, angle, reading)
        return check_root_crack(RootCrack(q, angle, width), geo.pinion, width, reading)

    def revolution(q, model, dC=None):
        if location == "pitch":
            return mesh_stiffness_revolution(gears, q, angle, n_rev, model=model, added_compliance=dC)
        return mesh_stiffness_revolution(gears, 0.0, angle, n_rev, model=model, added_compliance=dC,
                                         fault=RootCrack(q, angle, width))

    healthy_rev = mesh_stiffness_revolution(gears, 0.0, angle, n_rev, model=base)["mesh_stiffness_N_per_m"].to_numpy()
    rows, curves = [], []
    fine_s = np.linspace(geo.path_start_m, geo.path_end_m, 2001)
    k_healthy_fine = single_pair_stiffness(gears, fine_s, None, base, geo)["pair_N_per_m"]
    for q, table in sorted(fe_tables.items()):
        s = table["path_m"].to_numpy()
        k_h = single_pair_stiffness(gears, s, None, base, geo)["pair_N_per_m"]
        models = {}
        for reading in ("half_thickness", "crack_tip"):
            model = replace(base, g_reading=reading)
            crack = placed(q, reading)
            k_c = single_pair_stiffness(gears, s, crack, model, geo)["pair_N_per_m"]
            k_c_fine = single_pair_stiffness(gears, fine_s, crack, model, geo)["pair_N_per_m"]
            rev = revolution(q, model)
            models[f"pem:{reading}"] = (1 / k_c - 1 / k_h, k_c_fine, rev)
        dC = added_compliance_interpolant(table)
        rev = revolution(q, base, dC)
        models["fem"] = (table["added_compliance_m_per_N"].to_numpy(), 1 / (1 / k_healthy_fine + dC(fine_s)), rev)
        for name, (dc, k_c_fine, rev) in models.items():
            pair_drop = 1.0 - k_c_fine / k_healthy_fine
            mesh_drop = 1.0 - rev["mesh_stiffness_N_per_m"].to_numpy() / healthy_rev
            i, j = int(np.argmax(pair_drop)), int(np.argmax(mesh_drop))
            rows.append({
                "crack_depth_mm": q * 1e3,
                "model": name,
                "max_pair_drop_pct": 100.0 * pair_drop[i],
                "max_pair_drop_at_s_minus_pitch_mm": (fine_s[i] - geo.pitch_point_m) * 1e3,
                "max_mesh_drop_pct": 100.0 * mesh_drop[j],
                "max_mesh_drop_at_deg": math.degrees(rev["pinion_angle_rad"].iloc[j]),
            })
            curves.append(pd.DataFrame({"crack_depth_mm": q * 1e3, "model": name, "path_m": s,
                                        "s_minus_pitch_mm": (s - geo.pitch_point_m) * 1e3,
                                        "added_compliance_m_per_N": dc}))
    return pd.DataFrame(rows), pd.concat(curves, ignore_index=True)


def root_crack_comparison(config: dict[str, Any], depths_m, angle_rad: float = ROOT_CRACK_ANGLE_RAD,
                          settings: FEMSettings | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The root crack by the potential-energy model and by FE, from a configuration (the README's table).

    Computes the FE table of each depth q [m] (`crack_compliance` with ``location="root"``, the
    configuration's bore and torque, its ``fem`` section or ``settings``) and compares
    (`pem_fem_comparison` with ``location="root"``) at the angle nu [rad] (default 70 deg, `ROOT_CRACK_ANGLE_RAD`).
    """
    gears = GearPair.from_config(config)
    settings = settings or FEMSettings.from_config(config)
    bore = config["stiffness"]["bore_radius_pinion_m"]
    torque = config["operating_point"]["input_torque_Nm"]
    tables = {q: crack_compliance(gears, q, angle_rad, bore, torque, settings, location="root") for q in depths_m}
    return pem_fem_comparison(config, tables, location="root", angle_rad=angle_rad)
