"""The crack at the pinion's pitch circle: effective section A_x and I_x along the tooth.

The crack starts at point c, where the pinion flank crosses its pitch circle, and runs into the
tooth over a depth q at an angle alpha to the tooth centreline's normal, towards the tip.
Its tip lies q sin(alpha) closer to the centreline than c and q cos(alpha) higher:
h_c1 = h_c - q sin(alpha), with h_c the half-thickness at c.

Between c and a point g the section that carries load is the one between the uncracked flank
(at h_x) and the crack (at h_c1): width h_c1 + h_x instead of 2 h_x,

    A_x = (h_c1 + h_x) L,   I_x = (h_c1 + h_x)^3 L / 12   for phi_c <= x <= phi_g,

and the healthy section elsewhere. The paper does not define g. Two readings are offered:

``"half_thickness"`` (default)
    g is where the flank half-thickness h_x falls to h_c1 (the root-crack treatment of Wu, Zuo
    and Parey 2008 and Chen and Shao 2011, carried to the pitch circle). If g lies above the
    tip (phi_g beyond the tooth), every section from c to the contact point is cracked; the
    case phi_g > phi_d (contact below g) then follows from stopping the integral at the
    contact point d.
``"crack_tip"``
    g is at the height of the geometric crack tip, q cos(alpha) above c.

The profile positions ("phi" in the paper) are expressed by the involute parameter alpha of
`gearlib.physics.geometry`; both cases phi_g <= phi_d and phi_g > phi_d reduce to clipping the cracked
interval [alpha_c, alpha_g] at the contact point's alpha_d.

The same reduced section serves a crack that starts elsewhere on the flank (`place_crack`: any
start alpha_c; the root crack of `gearlib.physics.root_crack` starts where the flank of the
potential-energy tooth begins). `SectionCrack` is the placed crack; `PitchCrack` is its name
where it is the pitch crack.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from gearlib.physics.geometry import ToothProfile
from gearlib.core.parameters import ParameterError, check_range

G_READINGS = ("half_thickness", "crack_tip")


@dataclass(frozen=True)
class SectionCrack:
    """A crack from point c of one tooth's loaded flank, as the reduced section it leaves.

    Attributes
    ----------
    depth_m : float
        Crack depth q [m].
    angle_rad : float
        Crack angle alpha to the normal of the tooth centreline [rad].
    h_c_m : float
        Half-thickness h_c of the tooth at the crack's start c [m].
    alpha_c_rad, alpha_g_rad : float
        Profile parameters (see `gearlib.physics.geometry`) of c and of g, the end of the cracked
        interval (alpha_g may exceed the tip's: then the crack shadows the rest of the tooth)
        [rad].
    g_reading : str
        How g was placed: ``"half_thickness"`` or ``"crack_tip"``.
    """

    depth_m: float
    angle_rad: float
    h_c_m: float
    alpha_c_rad: float
    alpha_g_rad: float
    g_reading: str

    @property
    def h_c1_m(self) -> float:
        """h_c1 = h_c - q sin(alpha): distance of the crack tip from the centreline [m]."""
        return self.h_c_m - self.depth_m * math.sin(self.angle_rad)

    def section_width_m(self, alpha_rad, h_x_m):
        """Width of the load-carrying section at profile parameter alpha [rad] [m].

        ``h_c1 + h_x`` inside the cracked interval [alpha_c, alpha_g], ``2 h_x`` elsewhere.
        Never wider than the healthy section: with the crack-tip reading the cracked interval
        can reach heights where the flank is already thinner than h_c1.
        """
        alpha_rad = np.asarray(alpha_rad)
        h_x_m = np.asarray(h_x_m)
        cracked = (alpha_rad >= self.alpha_c_rad) & (alpha_rad <= self.alpha_g_rad)
        return np.where(cracked, np.minimum(self.h_c1_m + h_x_m, 2.0 * h_x_m), 2.0 * h_x_m)


PitchCrack = SectionCrack  # the crack starting at the pitch circle (`pitch_crack`)


def max_crack_depth_m(profile: ToothProfile, angle_rad: float, alpha_c_rad: float | None = None) -> float:
    """Deepest crack the model allows: its tip stays on the cracked side of the centreline
    (h_c1 > 0) and below the tip circle [m].

    ``alpha_c_rad`` is the profile parameter of the crack's start c [rad] (default: the pitch
    circle's).
    """
    alpha_c = float(profile.alpha_at_radius(profile.pitch_radius_m)) if alpha_c_rad is None else float(alpha_c_rad)
    h_c = float(profile.h_m(alpha_c))
    to_centreline = h_c / math.sin(angle_rad)
    cos_a = math.cos(angle_rad)
    height_left = float(profile.y_m(profile.alpha_tip_rad) - profile.y_m(alpha_c))
    to_tip = height_left / cos_a if cos_a > 1e-12 else math.inf
    return min(to_centreline, to_tip)


def pitch_crack(
    profile: ToothProfile,
    depth_m: float,
    angle_rad: float = math.radians(45.0),
    g_reading: str = "half_thickness",
) -> SectionCrack:
    """Validate a pitch-circle crack on ``profile`` and place its points c and g.

    Parameters
    ----------
    profile : ToothProfile
        The cracked tooth (the pinion's).
    depth_m : float
        Crack depth q [m], in [0, q_max) (see `max_crack_depth_m`).
    angle_rad : float
        Crack angle alpha [rad], in (0, pi/2].
    g_reading : {"half_thickness", "crack_tip"}
        Placement of point g (module docstring).

    Raises
    ------
    ParameterError
        If the angle is out of range, the reading unknown, or the crack would cut through the
        tooth (depth at or beyond q_max).
    """
    alpha_c = float(profile.alpha_at_radius(profile.pitch_radius_m))
    return place_crack(profile, alpha_c, depth_m, angle_rad, g_reading)


def place_crack(
    profile: ToothProfile,
    alpha_c_rad: float,
    depth_m: float,
    angle_rad: float,
    g_reading: str = "half_thickness",
    names: tuple[str, str] = ("crack_depth_m", "crack_angle_rad"),
) -> SectionCrack:
    """Validate a crack starting at the flank point of profile parameter alpha_c and place its g.

    Parameters
    ----------
    profile : ToothProfile
        The cracked tooth.
    alpha_c_rad : float
        Profile parameter alpha of the crack's start c [rad] (on the flank, at or above
        ``profile.alpha_start_rad``).
    depth_m, angle_rad, g_reading
        q [m] in [0, q_max), the angle [rad] in (0, pi/2] and the reading of g, as in
        `pitch_crack`.
    names : (str, str)
        Names of the depth and the angle in error messages.

    Raises
    ------
    ParameterError
        As `pitch_crack`, naming the parameter by ``names``.
    """
    depth_name, angle_name = names
    angle = check_range(angle_name, angle_rad, 0.0, math.pi / 2, low_open=True, unit="rad")
    if g_reading not in G_READINGS:
        raise ParameterError(f"g_reading = {g_reading!r} must be one of {G_READINGS}")
    alpha_c = float(alpha_c_rad)
    q_max = max_crack_depth_m(profile, angle, alpha_c)
    q = check_range(depth_name, depth_m, 0.0, q_max, high_open=True, unit="m",
                    reason="deeper cracks cut through the tooth")
    h_c = float(profile.h_m(alpha_c))
    h_c1 = h_c - q * math.sin(angle)
    if q == 0.0:
        alpha_g = alpha_c
    elif g_reading == "half_thickness":
        if float(profile.h_m(profile.alpha_tip_rad)) >= h_c1:
            alpha_g = math.inf  # the flank never thins to h_c1: cracked up to the tip
        else:
            alpha_g = brentq(lambda a: float(profile.h_m(a)) - h_c1, alpha_c, profile.alpha_tip_rad, xtol=1e-15)
    else:
        y_tip = float(profile.y_m(alpha_c)) + q * math.cos(angle)
        alpha_g = brentq(lambda a: float(profile.y_m(a)) - y_tip, alpha_c, profile.alpha_tip_rad, xtol=1e-15)
    return SectionCrack(depth_m=q, angle_rad=angle, h_c_m=h_c, alpha_c_rad=alpha_c, alpha_g_rad=alpha_g,
                        g_reading=g_reading)


def section_properties(crack: SectionCrack | None, alpha_rad, h_x_m, width_m: float):
    """Effective area A_x [m^2] and second moment I_x [m^4] of the tooth section.

    Parameters
    ----------
    crack : SectionCrack or None
        The crack (None: healthy section 2 h_x).
    alpha_rad : array_like
        Profile parameter of the section [rad].
    h_x_m : array_like
        Half-thickness h_x of the flank at the section [m].
    width_m : float
        Tooth (face) width L [m].

    Returns
    -------
    (A_x, I_x) : tuple of ndarray
    """
    w = 2.0 * np.asarray(h_x_m) if crack is None else crack.section_width_m(alpha_rad, h_x_m)
    return w * width_m, w**3 * width_m / 12.0
