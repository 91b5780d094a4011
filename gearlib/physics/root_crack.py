"""The root (fillet) crack of a pinion tooth in the potential energy method.

The model is the root-crack treatment of Wu, Zuo and Parey (2008), also used by Chaari, Fakhfakh
and Haddar (2009) and Mohammed, Rantatalo and Aidanpaa (2013): a straight crack of depth q starts
at the loaded side of the tooth's root and runs into the tooth at the angle nu to the centreline
(nu = pi/2: normal to the centreline), its tip q sin(nu) closer to the centreline and q cos(nu)
higher than its start. The sections it shadows carry load only between the crack line and the
uncracked flank: the cracked side's half-thickness h_x is replaced by the distance of the crack
tip from the centreline, h_q = h_c - q sin(nu), so that

    A_x = (h_q + h_x) L,   I_x = (h_q + h_x)^3 L / 12

from the crack's start up to the point g where the effective section recovers (default: where the
flank half-thickness falls back to h_q, Wu et al.'s reading; g at the crack tip's height is the
other reading, as for the pitch crack). These are the pitch crack's reduced sections
(`gearlib.physics.crack.place_crack`) with the start moved down the tooth; nu plays the part of
the pitch crack's alpha, with the same sines and cosines.

Where the crack starts (a choice: the papers start it "at the root" of a tooth whose beam begins at
the base circle): at c, the bottom of the potential-energy tooth's involute flank,
``profile.alpha_start_rad``. On the pinion, whose root circle lies inside its base circle, that is
the base circle, the top of the straight part of constant half-thickness h_c = r_b sin(alpha_2)
that stands for the tooth below it (`gearlib.physics.geometry`); the straight part, below the
crack, keeps its healthy section. On the real tooth (the finite-element check,
`gearlib.physics.fem`) the crack's mouth is the point of the trochoidal fillet at the same radius
r_b, 0.25 mm above the root circle for the default pinion and a little wider than the beam
(1.62 against 1.48 mm from the centreline): the beam omits the fillet's material.

What the model keeps healthy: the Hertzian term; the axial term (as for the pitch crack, the crack
changes the bending and shear terms only); and the fillet-foundation term of Sainsot, Velex and
Duverger (2004), whose fit describes the gear body below the root circle, which the crack, above
the root circle, does not reach (the finite-element body carries the crack in its full geometry,
body included, so the comparison shows what this neglects). Cracks reaching the centreline
(h_q <= 0, the second case of Chen and Shao 2011) are refused.

A crack across part of the face width, w < L, by the slice method of `gearlib.physics.tooth_faults`:
the cracked slices are the cracked tooth, the rest the healthy one, in parallel,
k = k_cracked w / L + k_healthy (1 - w / L).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gearlib.core.parameters import check_range
from gearlib.physics.crack import SectionCrack, max_crack_depth_m, place_crack
from gearlib.physics.geometry import ToothProfile


@dataclass(frozen=True)
class RootCrack:
    """A root crack on pinion tooth 0.

    Attributes
    ----------
    depth_m : float
        q: crack depth, from its start at the root to its tip [m].
    angle_rad : float
        nu: angle between the crack and the tooth centreline [rad] (pi/2: normal to it).
    width_m : float
        w: face width the crack covers [m], in (0, L].
    """

    depth_m: float
    angle_rad: float
    width_m: float


def root_crack_start_rad(profile: ToothProfile) -> float:
    """Profile parameter alpha_c [rad] of the root crack's start c: where the flank of the
    potential-energy tooth begins (the base circle when the root circle lies inside it)."""
    return float(profile.alpha_start_rad)


def root_crack_start_radius_m(profile: ToothProfile) -> float:
    """Radius [m] of the root crack's start c (r_b for the default pinion)."""
    alpha_c = root_crack_start_rad(profile)
    return math.hypot(float(profile.h_m(alpha_c)), float(profile.y_m(alpha_c)))


def max_root_crack_depth_m(profile: ToothProfile, angle_rad: float) -> float:
    """Deepest root crack at angle nu [rad] the model allows: its tip short of the centreline,
    h_c / sin(nu) (and below the tip circle) [m]."""
    return max_crack_depth_m(profile, angle_rad, root_crack_start_rad(profile))


def check_root_crack(crack: RootCrack, profile: ToothProfile, tooth_width_m: float,
                     g_reading: str = "half_thickness") -> SectionCrack:
    """The reduced section of ``crack`` on ``profile`` if the crack fits the tooth, else ParameterError.

    Parameters
    ----------
    crack : RootCrack
        Its angle must lie in (0, pi/2] rad, its depth in [0, q_max) (`max_root_crack_depth_m`:
        deeper, the tip passes the centreline and the crack cuts through the tooth), its width
        in (0, L].
    profile : ToothProfile
        The cracked tooth (the pinion's).
    tooth_width_m : float
        Face width L [m].
    g_reading : {"half_thickness", "crack_tip"}
        Where the effective section recovers (`gearlib.physics.crack`).

    Returns
    -------
    SectionCrack
        The crack as the whole-width reduced section of the potential energy method.
    """
    check_range("root crack width_m", crack.width_m, 0.0, tooth_width_m, low_open=True, unit="m",
                reason="the face width L")
    return place_crack(profile, root_crack_start_rad(profile), crack.depth_m, crack.angle_rad, g_reading,
                       names=("root crack depth_m", "root crack angle_rad"))
