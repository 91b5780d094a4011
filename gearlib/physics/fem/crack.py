"""The cracked pinion by finite elements: its sector body and its compliance along the path of contact.

`crack_compliance` gives C(s, q), C(s, 0) and the crack's added compliance dC(s, q) at load
positions s; `added_compliance_from_config` runs it from a configuration (the table the
workflow caches) and `added_compliance_interpolant` reads dC(s) back from such a table.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict
from typing import Any, Callable

import numpy as np
import pandas as pd

from gearlib.core.parameters import GearPair, ParameterError, check_range
from gearlib.physics.crack import pitch_crack
from gearlib.physics.fem.mesh import (chain_builder, form_radius_m, mesh_with_slit, mouth_curve, mouth_point,
                                      sector_outline)
from gearlib.physics.fem.settings import FEMError, FEMSettings
from gearlib.physics.fem.solve import ElasticBody, compliances, patch_load
from gearlib.physics.geometry import MeshGeometry, mesh_geometry
from gearlib.physics.root_crack import RootCrack, check_root_crack, root_crack_start_radius_m


def hertz_half_width_m(gears: GearPair, geometry: MeshGeometry, path_m, force_N: float) -> np.ndarray:
    """Half-width b of the Hertzian contact band of two steel cylinders [m].

    b = sqrt(4 F R / (pi L E*)), with R = rho_1 rho_2 / (rho_1 + rho_2) from the involute radii
    of curvature rho_1 = s and rho_2 = T1T2 - s, 1/E* = 2 (1 - nu^2) / E and F [N] the force.
    """
    s = np.asarray(path_m, dtype=float)
    r = s * (geometry.line_of_action_m - s) / geometry.line_of_action_m
    e_star = gears.youngs_modulus_Pa / (2.0 * (1.0 - gears.poisson_ratio**2))
    return np.sqrt(4.0 * force_N * r / (math.pi * gears.tooth_width_m * e_star))


def path_samples_m(geometry: MeshGeometry, settings: FEMSettings) -> np.ndarray:
    """Load positions s [m]: even over the path, denser within the window around the pitch point."""
    s = np.linspace(geometry.path_start_m, geometry.path_end_m, settings.path_samples)
    if settings.mouth_samples:
        lo = max(geometry.path_start_m, geometry.pitch_point_m - settings.mouth_window_m)
        hi = min(geometry.path_end_m, geometry.pitch_point_m + settings.mouth_window_m)
        s = np.union1d(s, np.linspace(lo, hi, settings.mouth_samples))
    return s


CRACK_LOCATIONS = ("pitch", "root")


def crack_line(gears: GearPair, crack_depth_m: float, crack_angle_rad: float,
               location: str = "pitch") -> tuple[float, np.ndarray, np.ndarray | None]:
    """The crack as a straight line from its mouth on the pinion tooth's loaded side, in the tooth frame.

    ``location="pitch"``: the pitch crack (`gearlib.physics.crack.pitch_crack`), mouth c on the
    flank at the pitch circle; ``"root"``: the root crack (`gearlib.physics.root_crack`), mouth at
    the radius where the potential-energy tooth's flank begins (r_b), on the fillet. Either way
    the tip is q sin(alpha) closer to the centreline and q cos(alpha) higher than the mouth.

    Returns
    -------
    (mouth_radius_m, mouth_xy, tip_xy)
        The mouth's radius [m], the mouth and the tip (None for q = 0) as (h, y) [m].

    Raises
    ------
    ParameterError
        For an unknown location or a crack the tooth cannot hold (the checks of
        `pitch_crack` and `check_root_crack`).
    """
    if location not in CRACK_LOCATIONS:
        raise ParameterError(f"crack location = {location!r} must be one of {CRACK_LOCATIONS}")
    profile = mesh_geometry(gears).pinion
    if location == "pitch":
        crack = pitch_crack(profile, crack_depth_m, crack_angle_rad)
        radius = profile.pitch_radius_m
    else:
        crack = check_root_crack(RootCrack(crack_depth_m, crack_angle_rad, gears.tooth_width_m), profile,
                                 gears.tooth_width_m)
        radius = root_crack_start_radius_m(profile)
    mouth = mouth_point(profile, gears, radius)
    tip_xy = None
    if crack.depth_m > 0.0:
        tip_xy = mouth + crack.depth_m * np.array([-math.sin(crack.angle_rad), math.cos(crack.angle_rad)])
    return radius, mouth, tip_xy


def pinion_body(gears: GearPair, crack_depth_m: float, crack_angle_rad: float, bore_radius_m: float,
                settings: FEMSettings, location: str = "pitch") -> ElasticBody:
    """Mesh and factorise the pinion sector with a crack of depth q (0: the healthy sector).

    ``location``: ``"pitch"`` or ``"root"`` (`crack_line`).

    Raises
    ------
    ParameterError
        For a crack the tooth cannot hold (`crack_line`) or a bore outside the root.
    FEMError
        If gmsh fails (stage "meshing") or K cannot be factorised ("solution").
    """
    profile = mesh_geometry(gears).pinion
    mouth_radius, _, tip_xy = crack_line(gears, crack_depth_m, crack_angle_rad, location)
    check_range("stiffness.bore_radius_pinion_m", bore_radius_m, 0.0, 0.9 * profile.root_radius_m,
                low_open=True, unit="m")
    chain = sector_outline(profile, gears, bore_radius_m, settings.teeth_each_side, mouth_radius_m=mouth_radius)
    phi_cut = (settings.teeth_each_side + 0.5) * 2.0 * math.pi / profile.teeth
    start = np.array([[bore_radius_m * math.sin(phi_cut)], [bore_radius_m * math.cos(phi_cut)]])
    build = chain_builder(chain, start, tip_xy, mouth_curve(profile, gears, mouth_radius))
    flank = [name for name in ("flank_below_c", "flank_above_c") if any(c[2] == name for c in chain)]
    refinements = [(name, settings.size_flank_m, 0.5e-3) for name in flank]
    if tip_xy is not None:
        refinements += [("crack", settings.size_crack_m, 0.3e-3), ("crack_tip", settings.size_crack_tip_m, 0.1e-3)]
    slit = mesh_with_slit(build, settings.size_far_m, refinements)
    slit.curves["loaded_flank"] = np.unique(np.concatenate([slit.curves[name] for name in flank]))
    slit.curves["fixed"] = np.union1d(slit.curves["bore"], slit.curves["cut"])
    return ElasticBody(slit, gears.youngs_modulus_Pa, gears.poisson_ratio, gears.tooth_width_m, ["fixed"])


def flank_loads(body: ElasticBody, gears: GearPair, path_m: np.ndarray, half_width_m: np.ndarray) -> np.ndarray:
    """Unit-force patch loads (free DOFs x positions) on the cracked tooth's loaded flank.

    The patch is centred on the contact point of path position s (involute arc length from the
    base circle l = s^2 / (2 r_b)), 2 b wide, clipped to the involute (form circle to tip), and
    pushes along the line of action into the tooth, (-cos alpha_d, -sin alpha_d).
    """
    geo = mesh_geometry(gears)
    prof = geo.pinion
    rb = prof.base_radius_m

    def arc(xy):
        return (np.sum(xy**2, axis=0) - rb**2) / (2.0 * rb)

    lo_lim = (form_radius_m(prof, gears) ** 2 - rb**2) / (2.0 * rb)
    hi_lim = (prof.tip_radius_m**2 - rb**2) / (2.0 * rb)
    loads = []
    for s, b in zip(path_m, half_width_m):
        centre = s**2 / (2.0 * rb)
        lo, hi = max(centre - b, lo_lim), min(centre + b, hi_lim)
        a_d = float(geo.pinion_alpha(s))
        loads.append(patch_load(body, "loaded_flank", arc, lo, hi, np.array([-math.cos(a_d), -math.sin(a_d)])))
    return np.stack(loads, axis=1)


def crack_compliance(gears: GearPair, crack_depth_m: float, crack_angle_rad: float, bore_radius_m: float,
                     torque_Nm: float, settings: FEMSettings, path_m: np.ndarray | None = None,
                     location: str = "pitch") -> pd.DataFrame:
    """Compliance of the pinion tooth along the path of contact, healthy and cracked, by FE.

    Parameters
    ----------
    gears : GearPair
        Geometry, material and the face width L (the plane-stress thickness).
    crack_depth_m, crack_angle_rad : float
        q [m] (> 0) and alpha [rad] of the crack (for the root crack its nu).
    bore_radius_m : float
        Bore radius r_int of the pinion, where the sector is fixed [m].
    torque_Nm : float
        Input torque T_p [N m]: sets the Hertzian width of the load patch (force T_p / r_b1).
    settings : FEMSettings
        Mesh and solver settings.
    path_m : ndarray, optional
        Load positions s [m]; by default `path_samples_m`.
    location : {"pitch", "root"}
        The pitch crack or the root crack (`crack_line`), across the whole face width.

    Returns
    -------
    DataFrame
        ``path_m`` (s [m]), ``patch_half_width_m`` (b [m]), ``healthy_compliance_m_per_N``
        (C(s, 0), faces tied), ``cracked_compliance_m_per_N`` (C(s, q)),
        ``added_compliance_m_per_N`` (dC = C(s, q) - C(s, 0)); ``attrs`` hold the mesh size,
        the crack-face pair count and the wall times [s].
    """
    t0 = time.perf_counter()
    body = pinion_body(gears, crack_depth_m, crack_angle_rad, bore_radius_m, settings, location)
    t_mesh = time.perf_counter() - t0
    geo = mesh_geometry(gears)
    s = path_samples_m(geo, settings) if path_m is None else np.asarray(path_m, dtype=float)
    b = hertz_half_width_m(gears, geo, s, torque_Nm / geo.pinion.base_radius_m)
    c = compliances(body, flank_loads(body, gears, s, b), settings.crack_face_friction, settings.contact_iterations)
    dc = c["cracked"] - c["tied"]
    if not np.all(np.isfinite(dc)):
        raise FEMError("solution: the added compliance is not finite")
    df = pd.DataFrame({
        "path_m": s,
        "patch_half_width_m": b,
        "healthy_compliance_m_per_N": c["tied"],
        "cracked_compliance_m_per_N": c["cracked"],
        "added_compliance_m_per_N": dc,
    })
    df.attrs.update({
        "nodes": int(body.mesh.p.shape[1]),
        "triangles": int(body.mesh.t.shape[1]),
        "dofs": int(body.basis.N),
        "crack_face_pairs": int(len(body.slit.crack_minus) * 2),
        "mesh_and_factorisation_s": t_mesh,
        "total_s": time.perf_counter() - t0,
    })
    return df


# ---- from a configuration: the cached table of dC along the path ------------------------------

ADDED_COMPLIANCE_UNITS = {
    "path_m": "m",
    "patch_half_width_m": "m",
    "healthy_compliance_m_per_N": "m/N",
    "cracked_compliance_m_per_N": "m/N",
    "added_compliance_m_per_N": "m/N",
}


def added_compliance_from_config(config: dict[str, Any], crack_depth_m: float,
                                 settings: FEMSettings | None = None) -> tuple[pd.DataFrame, dict[str, Any]]:
    """FE compliance of the pinion tooth along the path for crack depth q, from a configuration.

    Uses the gear pair, ``crack.angle_deg``, ``stiffness.bore_radius_pinion_m``, the torque
    ``operating_point.input_torque_Nm`` (Hertzian patch width) and the ``fem`` section (or
    ``settings``). q = 0 gives dC = 0 at the same positions without meshing.

    Returns
    -------
    (DataFrame, dict)
        The `crack_compliance` table and its metadata (every mesh and solver setting).
    """
    gears = GearPair.from_config(config)
    settings = settings or FEMSettings.from_config(config)
    angle = math.radians(check_range("crack.angle_deg", config["crack"]["angle_deg"], 0.0, 90.0,
                                     low_open=True, unit="deg"))
    q = check_range("crack_depth_m", crack_depth_m, 0.0, None, unit="m")
    bore = config["stiffness"]["bore_radius_pinion_m"]
    torque = config["operating_point"]["input_torque_Nm"]
    metadata = {
        "crack_depth_m": q,
        "crack_angle_deg": math.degrees(angle),
        "bore_radius_pinion_m": bore,
        "input_torque_Nm": torque,
        "fem_settings": asdict(settings),
        "model": "plane stress, P2 triangles (scikit-fem), gmsh mesh, slit crack with unilateral Coulomb contact",
        "gear_pair": asdict(gears),
    }
    if q == 0.0:
        geo = mesh_geometry(gears)
        s = path_samples_m(geo, settings)
        zeros = np.zeros_like(s)
        df = pd.DataFrame({"path_m": s, "patch_half_width_m": hertz_half_width_m(gears, geo, s, torque / geo.pinion.base_radius_m),
                           "healthy_compliance_m_per_N": np.full_like(s, np.nan),
                           "cracked_compliance_m_per_N": np.full_like(s, np.nan), "added_compliance_m_per_N": zeros})
        return df, metadata
    df = crack_compliance(gears, q, angle, bore, torque, settings)
    metadata.update({k: df.attrs[k] for k in ("nodes", "triangles", "dofs", "crack_face_pairs")})
    return df, metadata


def added_compliance_interpolant(table: pd.DataFrame) -> Callable[[np.ndarray], np.ndarray]:
    """dC(s) [m/N] by linear interpolation of a `crack_compliance` table in s [m].

    Raises
    ------
    ParameterError
        If asked outside the table's path range (more than 1 nm beyond its ends).
    """
    s = table["path_m"].to_numpy()
    dc = table["added_compliance_m_per_N"].to_numpy()

    def dC(path_m):
        path_m = np.asarray(path_m, dtype=float)
        if path_m.min() < s[0] - 1e-9 or path_m.max() > s[-1] + 1e-9:
            raise ParameterError(f"path positions [{path_m.min():.6g}, {path_m.max():.6g}] m lie outside the FE "
                                 f"table's [{s[0]:.6g}, {s[-1]:.6g}] m: recompute it for this gear pair")
        return np.interp(path_m, s, dc)

    return dC
