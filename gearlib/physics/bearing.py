"""Radial stiffness of a deep-groove ball bearing from its geometry (Hertzian contact).

Each ball touches the inner and outer race in an elliptical Hertz contact; the approach of the
two bodies under a ball load Q is delta = c Q^(2/3), solved exactly with complete elliptic
integrals (Johnson, *Contact Mechanics*, 1985, sec. 4.2). With zero internal clearance the
ball at angle psi from the load line is compressed by delta_r cos(psi), so

    F_r = K_n delta_r^(3/2) sum_{cos psi > 0} cos(psi)^(5/2),  K_n = (c_i + c_o)^(-3/2)

(Harris and Kotzalas, *Rolling Bearing Analysis*, 5th ed., ch. 7), and the radial stiffness at
the operating load is k_r = dF_r/d delta_r = 1.5 F_r / delta_r. The paper's Table 1 values
remain the model's defaults; this function estimates a bearing from its dimensions.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from gearlib.core.parameters import check_integer, check_range


def _ellipse_eccentricity_sq(curvature_ratio: float) -> float:
    """Squared eccentricity e^2 = 1 - b^2/a^2 of the contact ellipse for B/A = curvature_ratio."""

    def mismatch(m: float) -> float:
        k, e = ellipk(m), ellipe(m)
        return (e / (1.0 - m) - k) / (k - e) - curvature_ratio

    return brentq(mismatch, 1e-12, 1.0 - 1e-15, xtol=1e-15, rtol=1e-13)


def hertz_point_contact_approach_m(
    load_N: float, radius_x_m: float, radius_y_m: float, youngs_modulus_Pa: float, poisson_ratio: float
) -> float:
    """Mutual approach delta [m] of two bodies of one material in elliptical Hertz contact.

    Parameters
    ----------
    load_N : float
        Normal load Q [N].
    radius_x_m, radius_y_m : float
        Effective radii of relative curvature in the two principal planes,
        1/R = 1/R_body1 + 1/R_body2 in each plane (negative radius for a concave body) [m];
        R_y >= R_x.
    youngs_modulus_Pa, poisson_ratio : float
        E [Pa] and nu [-] of both bodies; contact modulus 1/E* = 2 (1 - nu^2) / E.
    """
    q = check_range("load_N", load_N, 0.0, None, low_open=True, unit="N")
    rx = check_range("radius_x_m", radius_x_m, 0.0, None, low_open=True, unit="m")
    ry = check_range("radius_y_m", radius_y_m, rx, None, unit="m")
    e_star = youngs_modulus_Pa / (2.0 * (1.0 - poisson_ratio**2))
    a_curv, b_curv = 0.5 / ry, 0.5 / rx  # A <= B: the major axis a lies along y
    m = _ellipse_eccentricity_sq(b_curv / a_curv) if ry > rx * (1.0 + 1e-12) else 0.0
    if m == 0.0:
        r = 1.0 / (1.0 / rx + 1.0 / ry) * 2.0  # circular contact: Hertz with R = R_x = R_y
        return (9.0 * q**2 / (16.0 * r * e_star**2)) ** (1.0 / 3.0)
    k, e = ellipk(m), ellipe(m)
    a = (3.0 * q * (k - e) / (2.0 * math.pi * a_curv * e_star * m)) ** (1.0 / 3.0)
    return a_curv * m * a**2 * k / (k - e)


def ball_load_sum(number_of_balls: int) -> float:
    """S = sum over loaded balls of cos(psi_j)^(5/2), ball 0 on the load line [-].

    The most loaded ball carries Q_max = F_r / S (Stribeck: Z / S is close to 4.37).
    """
    psi = 2.0 * np.pi * np.arange(number_of_balls) / number_of_balls
    c = np.cos(psi)
    return float(np.sum(np.where(c > 0.0, np.abs(c) ** 2.5, 0.0)))


def ball_bearing_radial_stiffness_N_per_m(
    radial_load_N: float,
    number_of_balls: int,
    ball_diameter_m: float,
    pitch_diameter_m: float,
    inner_conformity: float = 0.52,
    outer_conformity: float = 0.52,
    youngs_modulus_Pa: float = 2.06e11,
    poisson_ratio: float = 0.3,
) -> float:
    """Radial stiffness k_r [N/m] of a zero-clearance deep-groove ball bearing at a load.

    Parameters
    ----------
    radial_load_N : float
        Radial load F_r on the bearing [N] (the stiffness grows as F_r^(1/3)).
    number_of_balls : int
        Z [-], at least 3.
    ball_diameter_m, pitch_diameter_m : float
        Ball diameter D and pitch diameter d_m [m], D < d_m.
    inner_conformity, outer_conformity : float
        Groove radius over ball diameter f_i, f_o [-], in (0.5, 0.6].
    youngs_modulus_Pa, poisson_ratio : float
        E [Pa], nu [-] of balls and rings (steel by default).
    """
    f_r = check_range("radial_load_N", radial_load_N, 0.0, None, low_open=True, unit="N")
    z = check_integer("number_of_balls", number_of_balls, 3)
    d = check_range("ball_diameter_m", ball_diameter_m, 0.0, None, low_open=True, unit="m")
    dm = check_range("pitch_diameter_m", pitch_diameter_m, d, None, low_open=True, unit="m")
    fi = check_range("inner_conformity", inner_conformity, 0.5, 0.6, low_open=True)
    fo = check_range("outer_conformity", outer_conformity, 0.5, 0.6, low_open=True)
    contacts = (
        # inner race: convex in the rolling plane, concave groove across it
        (d * (dm - d) / (2.0 * dm), fi * d / (2.0 * fi - 1.0)),
        # outer race: concave in both planes
        (d * (dm + d) / (2.0 * dm), fo * d / (2.0 * fo - 1.0)),
    )
    # delta = c Q^(2/3) for each contact; evaluate c at a unit load
    c_total = sum(hertz_point_contact_approach_m(1.0, rx, ry, youngs_modulus_Pa, poisson_ratio) for rx, ry in contacts)
    k_n = c_total ** (-1.5)
    delta_r = (f_r / (k_n * ball_load_sum(int(z)))) ** (2.0 / 3.0)
    return 1.5 * f_r / delta_r
