"""The crack point g read two ways: mesh stiffness under each reading, and the cracked tooth's pair.

The paper does not define where the cracked section ends (the point g); the library implements
more than one reading (`gearlib.physics.crack.G_READINGS`). :func:`g_reading_comparison` computes
the mesh stiffness under each, :func:`g_reading_table` the largest stiffness loss each gives, and
:func:`cracked_pair_stiffness` reads the cracked tooth's single-pair stiffness off a revolution
table (`gearlib.physics.mesh_stiffness.mesh_stiffness_revolution`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.parameters import GearPair
from gearlib.physics.crack import G_READINGS
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution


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
