"""The crack's effect by the potential-energy model and by finite elements, side by side."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.parameters import GearPair
from gearlib.physics.crack import pitch_crack
from gearlib.physics.fem.crack import added_compliance_interpolant
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution, single_pair_stiffness


def pem_fem_comparison(config: dict[str, Any], fe_tables: dict[float, pd.DataFrame]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The crack's effect by the potential-energy model (both g readings) and by FE, side by side.

    Parameters
    ----------
    config : dict
        A merged configuration.
    fe_tables : dict
        Crack depth q [m] -> its `crack_compliance` table.

    Returns
    -------
    (summary, curves) : tuple of DataFrame
        ``summary``: one row per depth and model (``pem:half_thickness``, ``pem:crack_tip``,
        ``fem``): the largest single-pair stiffness drop [%] and where (s - s_pitch [mm]), the
        largest mesh stiffness drop over a revolution [%] and where (pinion angle from the
        cracked tooth's entry [deg]). ``curves``: dC(s) [m/N] of each model at the FE positions
        s [m] (also as s - s_pitch [mm]).
    """
    gears = GearPair.from_config(config)
    geo = mesh_geometry(gears)
    angle = math.radians(config["crack"]["angle_deg"])
    n_rev = config["stiffness"]["positions_per_revolution"]
    base = StiffnessModel.from_config(config)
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
            crack = pitch_crack(geo.pinion, q, angle, reading)
            k_c = single_pair_stiffness(gears, s, crack, model, geo)["pair_N_per_m"]
            k_c_fine = single_pair_stiffness(gears, fine_s, crack, model, geo)["pair_N_per_m"]
            rev = mesh_stiffness_revolution(gears, q, angle, n_rev, model=model)
            models[f"pem:{reading}"] = (1 / k_c - 1 / k_h, k_c_fine, rev)
        dC = added_compliance_interpolant(table)
        rev = mesh_stiffness_revolution(gears, q, angle, n_rev, model=base, added_compliance=dC)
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
