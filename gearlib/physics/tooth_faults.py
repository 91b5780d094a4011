"""Tooth faults other than the pitch crack, as changes of the faulty pinion tooth's pair stiffness.

Chipped tip and spall, by the slice method: the tooth is cut
into slices across the face width, each a tooth of its own acting in parallel with the others.
In the potential energy method every term of a slice's stiffness is proportional to its width
(Hertz k_h = pi E w / (4 (1 - nu^2)); bending, shear, axial and fillet-foundation compliances
1 / (E w) ...), so a healthy slice of width w carries k w / L of the whole tooth's k. A chip removes
the tip above the radius r_c = r_a - h_chip over a width w_chip: the chipped slices lose contact
as soon as the contact point on the pinion flank passes r_c, the rest of the width keeps its
contact, and below r_c every slice is whole. The removed material lies above every contact
point the chipped slices still carry, and the cantilever integrals run from the root to the
contact point, so the chip leaves their stiffness below r_c unchanged. What the slice method
neglects: the shear coupling between slices (a chipped slice is held by its neighbours), and so
the load spreading across the face near the chip's edge; it is exact for a chip through the
whole width.

A spall (a pit) removes a patch of the flank over a width w_spall, from the radius r_s up the
profile for an arc length l: between the rolls t_s = sqrt(r_s^2/r_b1^2 - 1) and
t_e = sqrt(t_s^2 + 2 l / r_b1) (the involute's arc length from the base circle is r_b t^2 / 2), so
while the contact point's roll s / r_b1 lies between them the spalled slices carry nothing
(Liang, Zhang, Liu and Zuo 2016: the Hertz, bending, shear and axial terms lose the spalled
width where the contact line crosses the pit). The pit is taken deeper than the Hertzian
approach (a few micrometres at these loads), so the mating flank never touches its floor; the
section the pit removes from the tooth, tens of micrometres against a tooth millimetres thick,
is neglected, and so is the edge profile of the pit.

A missing tooth is :func:`gearlib.physics.mesh_stiffness.mesh_stiffness_revolution` with
``missing_tooth=True``. A root crack over part of the width (`gearlib.physics.root_crack`) uses
the same slices (`parallel_slices_N_per_m`), its cracked slices carrying the cracked tooth's
stiffness instead of none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearlib.core.parameters import check_range
from gearlib.physics.geometry import MeshGeometry


@dataclass(frozen=True)
class TipChip:
    """A chipped tip on pinion tooth 0.

    Attributes
    ----------
    depth_m : float
        h_chip: radial depth of the removed tip, from the tip circle down [m].
    width_m : float
        w_chip: face width the chip covers, from one end face [m].
    """

    depth_m: float
    width_m: float


def _lowest_contact_radius_m(geo: MeshGeometry) -> float:
    """r_A = sqrt(r_b1^2 + s_A^2): radius of the lowest contact point of the pinion flank [m]."""
    return math.hypot(geo.pinion.base_radius_m, geo.path_start_m)


def _roll(radius_m: float, base_radius_m: float) -> float:
    """Roll angle t = sqrt(r^2 / r_b^2 - 1) [rad] of the involute point at radius r."""
    return math.sqrt((radius_m / base_radius_m) ** 2 - 1.0)


def check_tip_chip(chip: TipChip, geo: MeshGeometry, tooth_width_m: float) -> TipChip:
    """``chip`` if it lies on the pinion's active flank and within the face width, else ParameterError.

    The chip must reach below the tip (h_chip > 0) and stop above the lowest contact point of
    the pinion flank, r_A = sqrt(r_b1^2 + s_A^2): deeper, the chipped slices never touch, which
    is a missing part of the tooth, not a chip.
    """
    pinion = geo.pinion
    lowest = _lowest_contact_radius_m(geo)
    check_range("chip depth_m", chip.depth_m, 0.0, pinion.tip_radius_m - lowest, low_open=True, high_open=True,
                unit="m", reason="from the tip circle down to the lowest contact point of the pinion flank")
    check_range("chip width_m", chip.width_m, 0.0, tooth_width_m, low_open=True, unit="m",
                reason="the face width L")
    return chip


def chip_contact_limit_m(chip: TipChip, geo: MeshGeometry) -> float:
    """Path coordinate s_c [m] beyond which the chipped slices are out of contact: the pinion's
    contact radius sqrt(r_b1^2 + s^2) reaches r_c = r_a - h_chip there."""
    r_c = geo.pinion.tip_radius_m - chip.depth_m
    return math.sqrt(r_c ** 2 - geo.pinion.base_radius_m ** 2)


@dataclass(frozen=True)
class Spall:
    """A spall on the loaded flank of pinion tooth 0.

    Attributes
    ----------
    start_radius_m : float
        r_s: radius of the pit's lower edge on the flank [m].
    length_m : float
        l: the pit's extent up the profile, as arc length of the involute [m].
    width_m : float
        w_spall: face width the pit covers [m].
    """

    start_radius_m: float
    length_m: float
    width_m: float


def spall_path_m(spall: Spall, geo: MeshGeometry) -> tuple[float, float]:
    """Path coordinates (s_1, s_2) [m] between which the contact point lies inside the pit:
    r_b1 t_s and r_b1 t_e (module docstring)."""
    rb = geo.pinion.base_radius_m
    t_s = _roll(spall.start_radius_m, rb)
    t_e = math.sqrt(t_s ** 2 + 2.0 * spall.length_m / rb)
    return rb * t_s, rb * t_e


def check_spall(spall: Spall, geo: MeshGeometry, tooth_width_m: float) -> Spall:
    """``spall`` if it lies on the pinion's active flank, between its lowest contact point and
    the tip, and within the face width; else ParameterError."""
    pinion = geo.pinion
    lowest = _lowest_contact_radius_m(geo)
    check_range("spall start_radius_m", spall.start_radius_m, lowest, pinion.tip_radius_m, high_open=True, unit="m",
                reason="the pinion's active flank, from its lowest contact point to the tip circle")
    rb = pinion.base_radius_m
    t_s, t_a = _roll(spall.start_radius_m, rb), _roll(pinion.tip_radius_m, rb)
    check_range("spall length_m", spall.length_m, 0.0, rb * (t_a ** 2 - t_s ** 2) / 2.0, low_open=True, unit="m",
                reason="up the profile from start_radius_m to the tip")
    check_range("spall width_m", spall.width_m, 0.0, tooth_width_m, low_open=True, unit="m", reason="the face width L")
    return spall


def faulty_pair_stiffness(healthy_N_per_m: np.ndarray, path_m: np.ndarray, fault: TipChip | Spall,
                          geo: MeshGeometry, tooth_width_m: float) -> np.ndarray:
    """The faulty pair's stiffness [N/m] along the path of contact with ``fault`` on the pinion tooth:
    the healthy pair's less the fault's width where the contact point lies in the fault.

    Parameters
    ----------
    healthy_N_per_m : ndarray
        The healthy pair's stiffness at the path coordinates ``path_m`` [m].
    fault : TipChip or Spall
        Checked by :func:`check_tip_chip` or :func:`check_spall`.
    tooth_width_m : float
        Face width L [m].
    """
    s = np.asarray(path_m)
    if isinstance(fault, TipChip):
        inside = s > chip_contact_limit_m(fault, geo)
    else:
        low, high = spall_path_m(fault, geo)
        inside = (s >= low) & (s <= high)
    return np.where(inside, parallel_slices_N_per_m(0.0, healthy_N_per_m, fault.width_m, tooth_width_m),
                    healthy_N_per_m)


def parallel_slices_N_per_m(faulty_N_per_m, healthy_N_per_m, fault_width_m: float, tooth_width_m: float):
    """Stiffness [N/m] of a pair whose tooth is faulty over the width w and whole over L - w.

    The slice method: the slices act in parallel and every potential-energy term is
    proportional to the width, so the pair is k_faulty w / L + k_healthy (1 - w / L), with
    k_faulty and k_healthy the pairs of a tooth faulty and whole across the face width L [N/m].
    """
    return faulty_N_per_m * (fault_width_m / tooth_width_m) + healthy_N_per_m * (1.0 - fault_width_m / tooth_width_m)
