"""Involute spur-gear geometry: radii, tooth profile, path of contact and contact ratio.

The tooth is described in its own frame: ``y`` along the tooth centreline from the gear centre,
``h`` the half-thickness measured from the centreline [m]. The involute flank is parameterised
by the angle ``alpha`` of the potential-energy literature (Tian 2004; Wu, Zuo and Parey 2008):
the flank point whose roll angle is ``t`` (``t = tan`` of the local pressure angle) has
``alpha = t - alpha_2``, where ``alpha_2`` is the half tooth angle on the base circle, and

    h(alpha) = r_b [(alpha + alpha_2) cos(alpha) - sin(alpha)]
    y(alpha) = r_b [(alpha + alpha_2) sin(alpha) + cos(alpha)]

The contact force of a flank point is normal to the involute; its angle to the normal of the
centreline is ``alpha`` itself (the paper's alpha_1 at the contact point).

Root circle versus base circle (both occur in the paper's pair):

* root inside the base circle (36-tooth pinion): below the base circle the tooth is taken as a
  straight, constant-thickness extension of the involute down to the root circle (the usual
  treatment of Ma et al. 2015 and Wan et al. 2014);
* root outside the base circle (90-tooth gear): the tooth starts at the root circle, on the
  involute.

The fillet itself is not part of the beam; its compliance is the Sainsot fillet-foundation term
(`gearlib.physics.mesh_stiffness`). Teeth are standard (no profile shift).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from gearlib.core.parameters import GearPair, ParameterError


def involute(angle_rad):
    """Involute function inv(a) = tan(a) - a [rad] of a pressure angle a [rad]."""
    return np.tan(angle_rad) - angle_rad


@dataclass(frozen=True)
class ToothProfile:
    """Involute tooth of one gear of the pair.

    Attributes
    ----------
    teeth : int
        Number of teeth z [-].
    pitch_radius_m, base_radius_m, tip_radius_m, root_radius_m : float
        Pitch r_p, base r_b, tip (addendum) r_a and root (dedendum) r_f radii [m].
    base_half_angle_rad : float
        alpha_2 = pi / (2 z) + inv(alpha_0): half tooth angle on the base circle [rad].
    alpha_start_rad : float
        Profile parameter alpha where the involute flank starts: -alpha_2 at the base circle
        (root inside base), or the root circle's value (root outside base) [rad].
    alpha_tip_rad : float
        Profile parameter alpha at the tip circle [rad].
    root_y_m : float
        Centreline coordinate y of the bottom of the beam (the root circle) [m].
    root_half_angle_rad : float
        theta_f: angle between the centreline and the point where the fillet meets the root
        circle (Sainsot et al. 2004), for a rack cutter whose tip round has the largest radius
        the clearance allows, rho = c m / (1 - sin alpha_0) [rad].
    """

    teeth: int
    pitch_radius_m: float
    base_radius_m: float
    tip_radius_m: float
    root_radius_m: float
    base_half_angle_rad: float
    alpha_start_rad: float
    alpha_tip_rad: float
    root_y_m: float
    root_half_angle_rad: float

    @property
    def root_inside_base(self) -> bool:
        """True if the root circle lies inside the base circle (straight part below the base)."""
        return self.root_radius_m < self.base_radius_m

    @property
    def base_y_m(self) -> float:
        """Centreline coordinate y where the involute flank starts [m]."""
        return float(self.y_m(self.alpha_start_rad))

    def h_m(self, alpha_rad):
        """Half-thickness h [m] of the involute flank at profile parameter alpha [rad]."""
        rb, a2 = self.base_radius_m, self.base_half_angle_rad
        return rb * ((alpha_rad + a2) * np.cos(alpha_rad) - np.sin(alpha_rad))

    def y_m(self, alpha_rad):
        """Centreline coordinate y [m] of the involute flank at profile parameter alpha [rad]."""
        rb, a2 = self.base_radius_m, self.base_half_angle_rad
        return rb * ((alpha_rad + a2) * np.sin(alpha_rad) + np.cos(alpha_rad))

    def dy_dalpha_m(self, alpha_rad):
        """Jacobian dy/dalpha = r_b (alpha + alpha_2) cos(alpha) [m/rad] of the flank."""
        return self.base_radius_m * (alpha_rad + self.base_half_angle_rad) * np.cos(alpha_rad)

    def alpha_at_radius(self, radius_m):
        """Profile parameter alpha [rad] of the flank point at radius r [m] (r >= r_b)."""
        t = np.sqrt((np.asarray(radius_m) / self.base_radius_m) ** 2 - 1.0)
        return t - self.base_half_angle_rad

    def alpha_at_roll(self, roll_rad):
        """Profile parameter alpha [rad] of the flank point with roll angle t [rad]."""
        return np.asarray(roll_rad) - self.base_half_angle_rad


def tooth_profile(teeth: int, gears: GearPair) -> ToothProfile:
    """Build the tooth of a gear with ``teeth`` teeth, module and coefficients of ``gears``.

    Parameters
    ----------
    teeth : int
        Number of teeth z [-].
    gears : GearPair
        Module m [m], pressure angle alpha_0 [rad], addendum and dedendum coefficients [-].

    Returns
    -------
    ToothProfile
    """
    m, a0 = gears.module_m, gears.pressure_angle_rad
    rp = 0.5 * m * teeth
    rb = rp * math.cos(a0)
    ra = rp + gears.addendum_coefficient * m
    rf = rp - gears.dedendum_coefficient * m
    a2 = math.pi / (2 * teeth) + float(involute(a0))
    if rf < rb:
        # straight extension of the base-circle half-thickness down to the root circle
        h_base = rb * math.sin(a2)
        alpha_start = -a2
        root_y = math.sqrt(rf**2 - h_base**2)
    else:
        alpha_start = math.sqrt((rf / rb) ** 2 - 1.0) - a2
        root_y = rf * math.cos(a2 - float(involute(math.acos(rb / rf))))
    # fillet foot: the end of the cutter's tip round, rolled from the rack onto the root circle
    dedendum = gears.dedendum_coefficient * m
    rho = (gears.dedendum_coefficient - gears.addendum_coefficient) * m / (1.0 - math.sin(a0))
    theta_f = (math.pi * m / 4 + (dedendum - rho) * math.tan(a0) + rho / math.cos(a0)) / rp
    alpha_tip = math.sqrt((ra / rb) ** 2 - 1.0) - a2
    return ToothProfile(
        teeth=int(teeth),
        pitch_radius_m=rp,
        base_radius_m=rb,
        tip_radius_m=ra,
        root_radius_m=rf,
        base_half_angle_rad=a2,
        alpha_start_rad=alpha_start,
        alpha_tip_rad=alpha_tip,
        root_y_m=root_y,
        root_half_angle_rad=theta_f,
    )


def undercut_limit_teeth(gears: GearPair) -> int:
    """Smallest tooth number cut by a rack without undercut, ceil(2 h_a* / sin^2 alpha_0) [-]."""
    return math.ceil(2.0 * gears.addendum_coefficient / math.sin(gears.pressure_angle_rad) ** 2 - 1e-12)


def _tip_half_thickness_m(teeth: int, gears: GearPair, addendum_coefficient: float) -> float:
    """Half-thickness of the tooth on its tip circle for a given addendum coefficient [m]."""
    rp = 0.5 * gears.module_m * teeth
    rb = rp * math.cos(gears.pressure_angle_rad)
    ra = rp + addendum_coefficient * gears.module_m
    half_angle = math.pi / (2 * teeth) + float(involute(gears.pressure_angle_rad)) - float(
        involute(math.acos(rb / ra))
    )
    return ra * math.sin(half_angle)


@dataclass(frozen=True)
class MeshGeometry:
    """Pinion, gear and their path of contact.

    Distances along the line of action are measured from T1, the point where the line of
    action touches the pinion's base circle.

    Attributes
    ----------
    pinion, gear : ToothProfile
        The two teeth.
    centre_distance_m : float
        a = r_p1 + r_p2 [m] (standard centre distance).
    line_of_action_m : float
        T1T2 = a sin(alpha_0) [m].
    path_start_m, path_end_m : float
        Start s_A (gear tip circle) and end s_E (pinion tip circle) of the path of contact [m].
    base_pitch_m : float
        p_b = 2 pi r_b1 / z1 [m].
    """

    pinion: ToothProfile
    gear: ToothProfile
    centre_distance_m: float
    line_of_action_m: float
    path_start_m: float
    path_end_m: float
    base_pitch_m: float

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio epsilon_alpha = (s_E - s_A) / p_b [-]."""
        return (self.path_end_m - self.path_start_m) / self.base_pitch_m

    @property
    def contact_angle_rad(self) -> float:
        """Pinion rotation during which one tooth pair is in contact, epsilon 2 pi / z1 [rad]."""
        return (self.path_end_m - self.path_start_m) / self.pinion.base_radius_m

    def pinion_alpha(self, s_m):
        """Pinion profile parameter alpha [rad] of the contact point at path coordinate s [m]."""
        return self.pinion.alpha_at_roll(np.asarray(s_m) / self.pinion.base_radius_m)

    def gear_alpha(self, s_m):
        """Gear profile parameter alpha [rad] of the contact point at path coordinate s [m]."""
        s2 = self.line_of_action_m - np.asarray(s_m)
        return self.gear.alpha_at_roll(s2 / self.gear.base_radius_m)

    @property
    def pitch_point_m(self) -> float:
        """Path coordinate of the pitch point, r_b1 tan(alpha_0) [m]."""
        return self.pinion.base_radius_m * math.tan(math.acos(self.pinion.base_radius_m / self.pinion.pitch_radius_m))

    def path_position_m(self, pinion_angle_rad):
        """Path coordinate s [m] of a pair's contact, a pinion rotation [rad] after it entered.

        The contact point travels the line of action at r_b1 per radian of pinion rotation,
        from s_A (entry, angle 0) to s_E (exit, angle `contact_angle_rad`).
        """
        return self.path_start_m + self.pinion.base_radius_m * np.asarray(pinion_angle_rad)

    @property
    def pitch_point_angle_rad(self) -> float:
        """Pinion rotation from a pair's entry to its contact at the pitch point [rad]."""
        return (self.pitch_point_m - self.path_start_m) / self.pinion.base_radius_m

    @property
    def single_contact_rad(self) -> tuple[float, float]:
        """Pinion rotation after a pair's entry during which it is alone in contact [rad].

        The pair shares the load with the preceding pair until (epsilon - 1) 2 pi / z1 and with
        the following pair from 2 pi / z1 on.
        """
        pitch_angle = 2.0 * math.pi / self.pinion.teeth
        return ((self.contact_ratio - 1.0) * pitch_angle, pitch_angle)


def mesh_geometry(gears: GearPair) -> MeshGeometry:
    """Validate the pair's geometry and return its teeth and path of contact.

    Raises
    ------
    ParameterError
        For non-physical geometry, naming the parameter and its allowed range: undercut
        (too few teeth for the pressure angle and addendum), a pointed tip (addendum too long
        for the tooth number), a dedendum not deeper than the addendum, interference, or a
        contact ratio outside [1, 2).
    """
    z_min = undercut_limit_teeth(gears)
    deg = math.degrees(gears.pressure_angle_rad)
    for name in ("teeth_pinion", "teeth_gear"):
        z = getattr(gears, name)
        if z < z_min:
            raise ParameterError(
                f"{name} = {z} undercuts the tooth (pressure angle {deg:g} deg, addendum "
                f"coefficient {gears.addendum_coefficient:g}): allowed range [{z_min}, inf)"
            )
        if _tip_half_thickness_m(z, gears, gears.addendum_coefficient) <= 0.0:
            # largest addendum that leaves a tip of positive thickness
            ha_max = brentq(lambda ha: _tip_half_thickness_m(z, gears, ha), 1e-6, z / 2.0)
            raise ParameterError(
                f"addendum_coefficient = {gears.addendum_coefficient:g} gives a pointed tooth on "
                f"the {z}-tooth gear ({name}): allowed range (0, {ha_max:.4g})"
            )
    if gears.dedendum_coefficient <= gears.addendum_coefficient:
        raise ParameterError(
            f"dedendum_coefficient = {gears.dedendum_coefficient:g} leaves no tip clearance: "
            f"allowed range ({gears.addendum_coefficient:g}, 2.5]"
        )
    pinion = tooth_profile(gears.teeth_pinion, gears)
    gear = tooth_profile(gears.teeth_gear, gears)
    a = pinion.pitch_radius_m + gear.pitch_radius_m
    loa = a * math.sin(gears.pressure_angle_rad)
    s_start = loa - math.sqrt(gear.tip_radius_m**2 - gear.base_radius_m**2)
    s_end = math.sqrt(pinion.tip_radius_m**2 - pinion.base_radius_m**2)
    if s_start <= 0.0 or s_end >= loa:
        raise ParameterError(
            "the tip circles reach beyond the interference points of the line of action "
            f"(path of contact [{s_start:.4g}, {s_end:.4g}] m must lie inside (0, {loa:.4g}) m): "
            "increase teeth_pinion / teeth_gear or reduce addendum_coefficient"
        )
    if (s_start / pinion.base_radius_m - pinion.base_half_angle_rad < pinion.alpha_start_rad
            or (loa - s_end) / gear.base_radius_m - gear.base_half_angle_rad < gear.alpha_start_rad):
        raise ParameterError(
            "the path of contact reaches below the involute flank of a tooth (contact in the "
            "fillet): increase dedendum_coefficient or reduce addendum_coefficient"
        )
    geo = MeshGeometry(
        pinion=pinion,
        gear=gear,
        centre_distance_m=a,
        line_of_action_m=loa,
        path_start_m=s_start,
        path_end_m=s_end,
        base_pitch_m=2.0 * math.pi * pinion.base_radius_m / gears.teeth_pinion,
    )
    eps = geo.contact_ratio
    if not 1.0 <= eps < 2.0:
        raise ParameterError(
            f"contact ratio = {eps:.4g} from these teeth, pressure angle and addendum is outside "
            "the allowed range [1, 2) (one or two tooth pairs in contact)"
        )
    return geo
