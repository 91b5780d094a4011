"""Time-varying mesh stiffness of the spur pair by the potential energy method.

Each tooth is a non-uniform cantilever on the gear body (see `gearlib.physics.geometry` for the tooth
frame and the profile parameter alpha). With a unit contact force at the flank point d (profile
parameter alpha_d, half-thickness h_d, centreline coordinate y_d), split into F_b = cos(alpha_d)
normal to the centreline and F_a = sin(alpha_d) along it, the compliances are

    1/k_b = int (cos(alpha_d) (y_d - y) - sin(alpha_d) h_d)^2 / (E I_x) dy
    1/k_s = int 1.2 cos^2(alpha_d) / (G A_x) dy
    1/k_a = int sin^2(alpha_d) / (E A_x) dy

from the root circle to the contact point (the paper's U_b and U_s, and the axial energy),
plus the fillet-foundation term of Sainsot, Velex and Duverger (2004)

    1/k_f = cos^2(alpha_d) / (E L) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2(alpha_d))]

with u_f the distance from the root circle to where the load line crosses the centreline,
S_f = 2 r_f theta_f (theta_f: the fillet foot, `gearlib.physics.geometry.ToothProfile`), h_f = r_f / r_int
for the bore radius r_int, and the Hertzian contact term of Yang and Lin (1987),
k_h = pi E L / (4 (1 - nu^2)). One tooth pair: k = 1 / (1/k_h + sum over both teeth).

A pitch-circle crack on the pinion (`gearlib.physics.crack`) changes I_x and A_x in the bending and
shear terms; as in the paper, the Hertz and axial terms keep the healthy section. A root crack
(`gearlib.physics.root_crack`) is the same reduced section started at the bottom of the flank.

The integrals use fixed Gauss-Legendre rules on each smooth piece of the tooth (straight part
below the base circle, involute below the crack, cracked interval, involute above), vectorised
over all contact positions at once. Only one pair's passage along the path of contact is
computed (about 177 positions at 3600 samples per revolution, healthy and cracked); the
revolution is assembled from it by integer indexing, which makes the healthy table exactly
periodic and leaves nothing for numba to speed up (a revolution takes milliseconds).

Angle convention of the revolution table: pinion angle 0 is the instant the cracked pinion
tooth (tooth 0) enters contact at the start of the path of contact; tooth k enters at
2 pi k / z1. Column ``pair_1_N_per_m`` is the pair that entered contact last (always in
contact), ``pair_2_N_per_m`` the preceding pair while it is still in contact (0 in single
contact).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from gearlib.physics.crack import G_READINGS, SectionCrack, pitch_crack, section_properties
from gearlib.physics.geometry import MeshGeometry, ToothProfile, mesh_geometry
from gearlib.physics.root_crack import RootCrack, check_root_crack
from gearlib.physics.tooth_faults import (Spall, TipChip, check_spall, check_tip_chip, faulty_pair_stiffness,
                                          parallel_slices_N_per_m)
from gearlib.core.parameters import GearPair, ParameterError, check_integer, check_range, load_config

# Sainsot, Velex and Duverger (2004), Table 1: X*(h_f, theta_f) = A/theta_f^2 + B h_f^2
# + C h_f/theta_f + D/theta_f + E h_f + F for X* = L*, M*, P*, Q* (rows); valid for
# 1.4 <= h_f <= 7 and 0.01 <= theta_f <= 0.12 rad.
SAINSOT_COEFFICIENTS = np.array([
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
])
SAINSOT_H_F_RANGE = (1.4, 7.0)
SAINSOT_THETA_F_RANGE_RAD = (0.01, 0.12)


@dataclass(frozen=True)
class StiffnessModel:
    """Settings of the stiffness model that are not gear geometry (config section ``stiffness``).

    Attributes
    ----------
    bore_radius_pinion_m, bore_radius_gear_m : float
        Bore (hub) radius r_int of each gear body, for Sainsot's h_f = r_f / r_int [m].
    quadrature_nodes : int
        Gauss-Legendre nodes on each smooth piece of the tooth [-].
    g_reading : str
        Placement of the crack's point g, ``"half_thickness"`` or ``"crack_tip"``
        (`gearlib.physics.crack`).
    """

    bore_radius_pinion_m: float
    bore_radius_gear_m: float
    quadrature_nodes: int
    g_reading: str

    def __post_init__(self) -> None:
        for name in ("bore_radius_pinion_m", "bore_radius_gear_m"):
            object.__setattr__(self, name, check_range(name, getattr(self, name), 0.0, 1.0, low_open=True, unit="m"))
        object.__setattr__(self, "quadrature_nodes", check_integer("quadrature_nodes", self.quadrature_nodes, 2, 200))
        if self.g_reading not in G_READINGS:
            raise ParameterError(f"g_reading = {self.g_reading!r} must be one of {G_READINGS}")

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> "StiffnessModel":
        """Build from the ``stiffness`` and ``crack`` sections of a configuration."""
        s = config["stiffness"]
        return cls(
            bore_radius_pinion_m=s["bore_radius_pinion_m"],
            bore_radius_gear_m=s["bore_radius_gear_m"],
            quadrature_nodes=s["quadrature_nodes"],
            g_reading=config["crack"]["g_reading"],
        )


def _default_model() -> StiffnessModel:
    return StiffnessModel.from_config(load_config())


def hertz_stiffness_N_per_m(gears: GearPair) -> float:
    """Hertzian contact stiffness k_h = pi E L / (4 (1 - nu^2)) [N/m] (Yang and Lin 1987)."""
    return math.pi * gears.youngs_modulus_Pa * gears.tooth_width_m / (4.0 * (1.0 - gears.poisson_ratio**2))


def sainsot_coefficients(h_f: float, theta_f_rad: float) -> np.ndarray:
    """Sainsot's L*, M*, P*, Q* [-] for h_f = r_f / r_int [-] and theta_f [rad].

    Raises
    ------
    ParameterError
        Outside the range the fit was made on.
    """
    check_range("h_f (root radius / bore radius, Sainsot's fit)", h_f, *SAINSOT_H_F_RANGE)
    check_range("theta_f (fillet-foot half angle, set by the tooth number; Sainsot's fit)", theta_f_rad,
                *SAINSOT_THETA_F_RANGE_RAD, unit="rad")
    terms = np.array([1.0 / theta_f_rad**2, h_f**2, h_f / theta_f_rad, 1.0 / theta_f_rad, h_f, 1.0])
    return SAINSOT_COEFFICIENTS @ terms


def beam_compliance_integrands(
    alpha_d, h_d, y_d, y, area_m2, inertia_m4, youngs_modulus_Pa, shear_modulus_Pa, axial_area_m2=None
):
    """Integrands (per unit length dy) of the bending, shear and axial compliance [1/N].

    Parameters
    ----------
    alpha_d, h_d, y_d : array_like
        Force angle alpha_d [rad], half-thickness h_d [m] and centreline coordinate y_d [m] of
        the contact point.
    y : array_like
        Centreline coordinate of the section [m].
    area_m2, inertia_m4 : array_like
        Section area A_x [m^2] and second moment I_x [m^4].
    youngs_modulus_Pa, shear_modulus_Pa : float
        E and G [Pa].
    axial_area_m2 : array_like, optional
        Area for the axial term [m^2] (default ``area_m2``); the paper lets a crack change only
        the bending and shear terms, so a cracked tooth passes its healthy area here.

    Returns
    -------
    (bending, shear, axial) : tuple of ndarray
        d(1/k)/dy for each term [1/(N m)]; integrated over y they give compliances [m/N].
    """
    arm = np.cos(alpha_d) * (y_d - y) - np.sin(alpha_d) * h_d
    bending = arm**2 / (youngs_modulus_Pa * inertia_m4)
    shear = 1.2 * np.cos(alpha_d) ** 2 / (shear_modulus_Pa * area_m2)
    axial_area_m2 = area_m2 if axial_area_m2 is None else axial_area_m2
    axial = np.sin(alpha_d) ** 2 / (youngs_modulus_Pa * axial_area_m2)
    return bending, shear, axial


def tooth_compliances(
    profile: ToothProfile,
    alpha_d_rad,
    gears: GearPair,
    bore_radius_m: float,
    crack: SectionCrack | None = None,
    quadrature_nodes: int = 16,
) -> dict[str, np.ndarray]:
    """Bending, shear, axial and fillet-foundation compliance of one tooth [m/N].

    Parameters
    ----------
    profile : ToothProfile
        The tooth.
    alpha_d_rad : array_like
        Profile parameter alpha of the contact point [rad] (one per contact position).
    gears : GearPair
        Material (E [Pa], nu [-]) and tooth width L [m].
    bore_radius_m : float
        Bore radius r_int of the gear body [m].
    crack : SectionCrack, optional
        A crack on this tooth (`gearlib.physics.crack.pitch_crack`,
        `gearlib.physics.root_crack.check_root_crack`).
    quadrature_nodes : int
        Gauss-Legendre nodes per smooth piece of the tooth.

    Returns
    -------
    dict
        ``bending``, ``shear``, ``axial``, ``fillet``: compliance 1/k [m/N], arrays shaped like
        ``alpha_d_rad``.
    """
    alpha_d = np.atleast_1d(np.asarray(alpha_d_rad, dtype=float))
    E, G, L = gears.youngs_modulus_Pa, gears.shear_modulus_Pa, gears.tooth_width_m
    x, w = np.polynomial.legendre.leggauss(quadrature_nodes)
    h_d, y_d = profile.h_m(alpha_d), profile.y_m(alpha_d)
    ad, hd, yd = alpha_d[:, None], h_d[:, None], y_d[:, None]
    total = {"bending": 0.0, "shear": 0.0, "axial": 0.0}

    def add(values, jac_weights):
        for key, v in zip(total, values):
            total[key] = total[key] + np.sum(v * jac_weights, axis=-1)

    if profile.root_inside_base:
        # straight part of constant half-thickness between the root and the base circle
        y0, y1 = profile.root_y_m, profile.base_y_m
        ys = 0.5 * (y1 - y0) * (x + 1.0) + y0
        area, inertia = section_properties(None, None, float(profile.h_m(profile.alpha_start_rad)), L)
        add(beam_compliance_integrands(ad, hd, yd, ys[None, :], area, inertia, E, G), 0.5 * (y1 - y0) * w)

    alpha_c = crack.alpha_c_rad if crack is not None else float(profile.alpha_at_radius(profile.pitch_radius_m))
    alpha_g = crack.alpha_g_rad if crack is not None else alpha_c
    # smooth pieces of the flank: below the crack, cracked interval, above it; each clipped at d
    for lo, hi in ((profile.alpha_start_rad, alpha_c), (alpha_c, alpha_g), (alpha_g, math.inf)):
        a_lo = np.minimum(lo, alpha_d)[:, None]
        a_hi = np.minimum(hi, alpha_d)[:, None]
        half = 0.5 * (a_hi - a_lo)
        a = half * (x + 1.0) + a_lo
        h = profile.h_m(a)
        area, inertia = section_properties(crack, a, h, L)
        integrands = beam_compliance_integrands(ad, hd, yd, profile.y_m(a), area, inertia, E, G, 2.0 * h * L)
        add(integrands, half * profile.dy_dalpha_m(a) * w)

    lmpq = sainsot_coefficients(profile.root_radius_m / bore_radius_m, profile.root_half_angle_rad)
    s_f = 2.0 * profile.root_radius_m * profile.root_half_angle_rad
    u_f = y_d - h_d * np.tan(alpha_d) - profile.root_radius_m
    ratio = u_f / s_f
    fillet = np.cos(alpha_d) ** 2 / (E * L) * (
        lmpq[0] * ratio**2 + lmpq[1] * ratio + lmpq[2] * (1.0 + lmpq[3] * np.tan(alpha_d) ** 2)
    )
    return {**{k: np.asarray(v) for k, v in total.items()}, "fillet": fillet}


def single_pair_stiffness(
    gears: GearPair,
    path_m,
    crack: SectionCrack | None = None,
    model: StiffnessModel | None = None,
    geometry: MeshGeometry | None = None,
) -> dict[str, np.ndarray]:
    """Stiffness of one tooth pair along the path of contact.

    Parameters
    ----------
    gears : GearPair
        Geometry, material and tooth width.
    path_m : array_like
        Contact positions s along the line of action, measured from T1 (pinion base tangent
        point) [m]; the path of contact is [s_A, s_E] (`gearlib.physics.geometry.MeshGeometry`).
    crack : SectionCrack, optional
        A crack (pitch or root, across the whole width) on the pinion tooth of this pair.
    model : StiffnessModel, optional
        Bore radii, quadrature and g reading (default: from the configuration).
    geometry : MeshGeometry, optional
        Precomputed `mesh_geometry(gears)`.

    Returns
    -------
    dict
        ``pair_N_per_m``: the pair's stiffness k [N/m]; ``hertz``, and for ``pinion_*`` and
        ``gear_*`` each of ``bending``, ``shear``, ``axial``, ``fillet``: compliances [m/N].
    """
    model = model or _default_model()
    geo = geometry or mesh_geometry(gears)
    s = np.atleast_1d(np.asarray(path_m, dtype=float))
    n = model.quadrature_nodes
    p = tooth_compliances(geo.pinion, geo.pinion_alpha(s), gears, model.bore_radius_pinion_m, crack, n)
    g = tooth_compliances(geo.gear, geo.gear_alpha(s), gears, model.bore_radius_gear_m, None, n)
    hertz = 1.0 / hertz_stiffness_N_per_m(gears)
    compliance = hertz + sum(p.values()) + sum(g.values())
    out = {"pair_N_per_m": 1.0 / compliance, "hertz": np.full_like(s, hertz)}
    out.update({f"pinion_{k}": v for k, v in p.items()})
    out.update({f"gear_{k}": v for k, v in g.items()})
    return out


def mean_mesh_stiffness_N_per_m(gears: GearPair, model: StiffnessModel | None = None, nodes: int = 64) -> float:
    """Healthy mesh stiffness averaged over one mesh period [N/m].

    Each pair contributes its stiffness while it travels the path of contact, and pairs follow
    one another every base pitch, so the time average is (1/p_b) int_{s_A}^{s_E} k(s) ds; it is
    evaluated with a Gauss-Legendre rule, independent of the table's sampling.
    """
    geo = mesh_geometry(gears)
    x, w = np.polynomial.legendre.leggauss(nodes)
    half = 0.5 * (geo.path_end_m - geo.path_start_m)
    s = half * (x + 1.0) + geo.path_start_m
    k = single_pair_stiffness(gears, s, model=model, geometry=geo)["pair_N_per_m"]
    return float(half * np.sum(w * k) / geo.base_pitch_m)


def calibrate_tooth_width(gears: GearPair, target_N_per_m: float, model: StiffnessModel | None = None) -> float:
    """Tooth width L [m] at which the healthy mean mesh stiffness equals the target.

    Parameters
    ----------
    gears : GearPair
        Everything but the width is kept.
    target_N_per_m : float
        Mean mesh stiffness k_m0 to reach [N/m].
    model : StiffnessModel, optional
        Stiffness-model settings (default: from the configuration).

    Returns
    -------
    float
        The width L [m], found by Brent's method on [0.1 mm, 1 m].
    """
    target = check_range("target_N_per_m", target_N_per_m, 0.0, None, low_open=True, unit="N/m")
    model = model or _default_model()

    def excess(width_m: float) -> float:
        return mean_mesh_stiffness_N_per_m(replace(gears, tooth_width_m=width_m), model) / target - 1.0

    lo, hi = 1e-4, 1.0
    if excess(lo) > 0 or excess(hi) < 0:
        raise ParameterError(f"target_N_per_m = {target:g} N/m is not reached by widths in [{lo:g}, {hi:g}] m")
    return float(brentq(excess, lo, hi, xtol=1e-12, rtol=1e-12))


def mesh_stiffness_revolution(
    gears: GearPair,
    crack_depth_m: float = 0.0,
    crack_angle_rad: float = math.radians(45.0),
    positions_per_revolution: int = 3600,
    *,
    model: StiffnessModel | None = None,
    added_compliance=None,
    missing_tooth: bool = False,
    fault: TipChip | Spall | RootCrack | None = None,
) -> pd.DataFrame:
    """Mesh stiffness over one pinion revolution, with a pitch-circle crack on pinion tooth 0
    (or with tooth 0 missing, its tip chipped, its flank spalled or its root cracked).

    Parameters
    ----------
    gears : GearPair
        Geometry, material and tooth width L.
    crack_depth_m : float
        Crack depth q [m] (0: healthy).
    crack_angle_rad : float
        Crack angle alpha [rad], in (0, pi/2].
    positions_per_revolution : int
        Samples over [0, 2 pi), a multiple of z1.
    model : StiffnessModel, optional
        Bore radii, quadrature and g reading (default: from the configuration).
    added_compliance : callable, optional
        dC(s) [m/N] of the crack at path positions s [m] (the finite-element crack model,
        `gearlib.physics.fem.crack`): the cracked pair is then 1 / (1/k_healthy(s) + dC(s)) instead of the
        potential-energy crack. With ``fault=RootCrack(...)``, dC is the root crack's across the
        whole width (its slices then as below).
    missing_tooth : bool
        Pinion tooth 0 is missing (broken off at the root): its pair carries nothing, so the mesh
        stiffness is 0 wherever no other pair is in contact, for (2 - epsilon) of its mesh
        period, epsilon the contact ratio. Needs ``crack_depth_m = 0``.
    fault : TipChip, Spall or RootCrack, optional
        Tooth 0's tip chipped or its flank spalled (`gearlib.physics.tooth_faults`, the slice
        method): where the contact lies in the fault its pair keeps the rest of the width only.
        Or its root cracked (`gearlib.physics.root_crack`, with the model's g reading): the cracked
        width is the cracked tooth, the rest the healthy one, in parallel. Needs
        ``crack_depth_m = 0``.

    Returns
    -------
    DataFrame
        ``pinion_angle_rad`` [rad] (uniform, first sample 0 = tooth 0 enters contact),
        ``mesh_stiffness_N_per_m``, ``pair_1_N_per_m`` (the pair that entered last),
        ``pair_2_N_per_m`` (the preceding pair, 0 in single contact) [N/m], and
        ``cracked_tooth_in_contact`` (bool: tooth 0, cracked or missing, is in its contact
        interval). For q = 0 the table repeats exactly every ``positions_per_revolution / z1``
        samples.

    Raises
    ------
    ParameterError
        Before any computation, for non-physical geometry, a crack that would cut through the
        tooth, or a sample count that is not a positive multiple of z1.
    """
    model = model or _default_model()
    geo = mesh_geometry(gears)
    z1 = gears.teeth_pinion
    n_rev = positions_per_revolution
    if isinstance(n_rev, bool) or int(n_rev) != n_rev or n_rev < z1 or int(n_rev) % z1:
        raise ParameterError(
            f"positions_per_revolution = {n_rev!r} must be a positive multiple of teeth_pinion = {z1}"
            f" in [{z1}, inf)"
        )
    n_rev = int(n_rev)
    crack = pitch_crack(geo.pinion, crack_depth_m, crack_angle_rad, model.g_reading)
    crack = crack if crack.depth_m > 0.0 else None
    other = "a root crack" if isinstance(fault, RootCrack) else "a missing tooth, a chip or a spall"
    if (missing_tooth or fault is not None) and crack is not None:
        raise ParameterError(f"tooth 0 has one fault: with {other}, crack_depth_m must be "
                             f"0, got {crack_depth_m!r}")
    if missing_tooth and fault is not None:
        raise ParameterError(f"tooth 0 has one fault: a missing tooth carries no {'root crack' if isinstance(fault, RootCrack) else 'chip or spall'}")
    if isinstance(fault, TipChip):
        check_tip_chip(fault, geo, gears.tooth_width_m)
    elif isinstance(fault, RootCrack):
        root_crack = check_root_crack(fault, geo.pinion, gears.tooth_width_m, model.g_reading)
    elif fault is not None:
        check_spall(fault, geo, gears.tooth_width_m)

    per_mesh = n_rev // z1
    step_rad = 2.0 * math.pi / n_rev
    # pair contact lasts n * step < epsilon * 2 pi / z1; at most two pairs since epsilon < 2
    n_contact = math.ceil(geo.contact_angle_rad / step_rad)
    local = np.arange(n_contact)
    path = geo.path_position_m(step_rad * local)
    healthy = single_pair_stiffness(gears, path, None, model, geo)["pair_N_per_m"]
    if missing_tooth:
        cracked = np.zeros_like(healthy)
    elif isinstance(fault, RootCrack):
        if root_crack.depth_m == 0.0:
            whole = healthy
        elif added_compliance is not None:
            whole = 1.0 / (1.0 / healthy + added_compliance(path))
        else:
            whole = single_pair_stiffness(gears, path, root_crack, model, geo)["pair_N_per_m"]
        cracked = parallel_slices_N_per_m(whole, healthy, fault.width_m, gears.tooth_width_m)
    elif fault is not None:
        cracked = faulty_pair_stiffness(healthy, path, fault, geo, gears.tooth_width_m)
    elif crack is None:
        cracked = healthy
    elif added_compliance is not None:
        cracked = 1.0 / (1.0 / healthy + added_compliance(path))
    else:
        cracked = single_pair_stiffness(gears, path, crack, model, geo)["pair_N_per_m"]

    i = np.arange(n_rev)
    n_new = i % per_mesh  # samples since the newest pair entered contact
    tooth_new = i // per_mesh
    n_old = n_new + per_mesh
    old_in_contact = n_old < n_contact
    tooth_old = (tooth_new - 1) % z1
    pair_1 = np.where(tooth_new == 0, cracked[n_new], healthy[n_new])
    old_k = np.where(tooth_old == 0, cracked[np.minimum(n_old, n_contact - 1)], healthy[np.minimum(n_old, n_contact - 1)])
    pair_2 = np.where(old_in_contact, old_k, 0.0)
    mesh = pair_1 + pair_2
    # zero only where the missing tooth (or a fault across the whole width) would be the one pair in contact
    may_vanish = missing_tooth or (fault is not None and fault.width_m >= gears.tooth_width_m)
    if not np.all(np.isfinite(mesh)) or np.any(mesh < 0.0) or (not may_vanish and np.any(mesh == 0.0)):
        raise RuntimeError("mesh stiffness is not finite and positive; the geometry is outside the model's validity")
    return pd.DataFrame({
        "pinion_angle_rad": i * step_rad,
        "mesh_stiffness_N_per_m": mesh,
        "pair_1_N_per_m": pair_1,
        "pair_2_N_per_m": pair_2,
        "cracked_tooth_in_contact": (tooth_new == 0) | ((tooth_old == 0) & old_in_contact),
    })


# ISO 6336-1:2019, method B, eq. (40): coefficients C1..C9 of q' [mm um / N]
_ISO_Q_COEFFICIENTS = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)


def iso_6336_stiffness(gears: GearPair) -> dict[str, float]:
    """Single stiffness c' and mesh stiffness c_gamma_alpha of ISO 6336-1 (method B).

    An independent empirical reference for the potential-energy result, for unshifted solid
    spur gears of steel (x1 = x2 = 0, C_R = 1, C_M = 0.8, beta = 0), with the basic-rack
    factor C_B of the pair's dedendum and pressure angle.

    Returns
    -------
    dict
        ``c_th_N_per_m``: theoretical single stiffness c'_th L [N/m]; ``c_prime_N_per_m``:
        single stiffness c' L [N/m] (maximum stiffness of one pair); ``c_gamma_N_per_m``:
        mean mesh stiffness c_gamma_alpha L = c' (0.75 epsilon_alpha + 0.25) L [N/m].
    """
    c1, c2, c3 = _ISO_Q_COEFFICIENTS[:3]
    q_min = c1 + c2 / gears.teeth_pinion + c3 / gears.teeth_gear  # x1 = x2 = 0
    c_th = 1.0 / q_min  # N / (mm um)
    c_b = (1.0 + 0.5 * (1.2 - gears.dedendum_coefficient)) * (
        1.0 - 0.02 * (20.0 - math.degrees(gears.pressure_angle_rad))
    )
    c_prime = c_th * 0.8 * 1.0 * c_b
    eps = mesh_geometry(gears).contact_ratio
    per_width = 1e9 * gears.tooth_width_m  # N/(mm um) -> N/m for the face width L
    return {
        "c_th_N_per_m": c_th * per_width,
        "c_prime_N_per_m": c_prime * per_width,
        "c_gamma_N_per_m": c_prime * (0.75 * eps + 0.25) * per_width,
    }
