"""Shaft stiffness from Timoshenko beam theory, for a solid or hollow circular shaft.

The paper quotes k_t = G J / l for torsion and a bending stiffness "E I / l + G A l / (4 k_xz)"
with shear correction; that expression mixes units (N·m and N), so the bending stiffness here
is the Timoshenko load-deflection relation instead: the deflection under a transverse point
load is the Euler-Bernoulli bending part plus the shear part F l_s / (kappa G A), kappa being
the shear coefficient of the section (Cowper 1966), and the stiffness is the inverse
compliance. The defaults of the model (config sections ``pinion_shaft`` / ``gear_shaft``)
remain the paper's Table 1 values; these functions derive stiffness from a geometry.
"""

from __future__ import annotations

import math

from gearlib.core.parameters import ParameterError, check_range

# Euler-Bernoulli deflection coefficient c_b (delta = F l^3 / (c_b E I)) and the fraction of
# the length that carries the shear force for each supported case (delta_s = F l c_s / (kappa G A)).
_SUPPORTS = {
    "simply_supported_midspan": (48.0, 0.25),
    "cantilever": (3.0, 1.0),
}


def _section(diameter_m: float, bore_diameter_m: float) -> tuple[float, float, float]:
    """Area A [m^2], second moment I [m^4] and polar moment J [m^4] of a circular tube."""
    d = check_range("diameter_m", diameter_m, 0.0, None, low_open=True, unit="m")
    di = check_range("bore_diameter_m", bore_diameter_m, 0.0, d, high_open=True, unit="m")
    area = math.pi * (d**2 - di**2) / 4.0
    inertia = math.pi * (d**4 - di**4) / 64.0
    return area, inertia, 2.0 * inertia


def shear_coefficient(poisson_ratio: float, diameter_m: float = 1.0, bore_diameter_m: float = 0.0) -> float:
    """Timoshenko shear coefficient kappa [-] of a circular (tube) section, Cowper (1966).

    Solid: kappa = 6 (1 + nu) / (7 + 6 nu); tube with m = d_i / d:
    kappa = 6 (1 + nu)(1 + m^2)^2 / ((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2).
    """
    nu = check_range("poisson_ratio", poisson_ratio, 0.0, 0.5, high_open=True)
    _section(diameter_m, bore_diameter_m)
    m2 = (bore_diameter_m / diameter_m) ** 2
    return 6.0 * (1.0 + nu) * (1.0 + m2) ** 2 / ((7.0 + 6.0 * nu) * (1.0 + m2) ** 2 + (20.0 + 12.0 * nu) * m2)


def torsional_stiffness_N_m_per_rad(
    shear_modulus_Pa: float, diameter_m: float, length_m: float, bore_diameter_m: float = 0.0
) -> float:
    """Torsional stiffness k_t = G J / l [N·m/rad] of a circular shaft.

    Parameters
    ----------
    shear_modulus_Pa : float
        G [Pa].
    diameter_m, bore_diameter_m : float
        Outer and inner diameter [m].
    length_m : float
        Shaft length l between the twisted sections [m].
    """
    g = check_range("shear_modulus_Pa", shear_modulus_Pa, 0.0, None, low_open=True, unit="Pa")
    length = check_range("length_m", length_m, 0.0, None, low_open=True, unit="m")
    _, _, polar = _section(diameter_m, bore_diameter_m)
    return g * polar / length


def bending_stiffness_N_per_m(
    youngs_modulus_Pa: float,
    poisson_ratio: float,
    diameter_m: float,
    length_m: float,
    bore_diameter_m: float = 0.0,
    support: str = "simply_supported_midspan",
) -> float:
    """Transverse (bending plus shear) stiffness of a Timoshenko shaft under a point load [N/m].

    Parameters
    ----------
    youngs_modulus_Pa : float
        E [Pa]; the shear modulus is G = E / (2 (1 + nu)).
    poisson_ratio : float
        nu [-], also sets the shear coefficient kappa.
    diameter_m, bore_diameter_m : float
        Outer and inner diameter [m].
    length_m : float
        Span l [m].
    support : {"simply_supported_midspan", "cantilever"}
        Load at midspan between two simple supports (delta = F l^3/(48 E I) + F l/(4 kappa G A)),
        or at the free end of a cantilever (delta = F l^3/(3 E I) + F l/(kappa G A)).
    """
    if support not in _SUPPORTS:
        raise ParameterError(f"support = {support!r} must be one of {tuple(_SUPPORTS)}")
    e = check_range("youngs_modulus_Pa", youngs_modulus_Pa, 0.0, None, low_open=True, unit="Pa")
    length = check_range("length_m", length_m, 0.0, None, low_open=True, unit="m")
    area, inertia, _ = _section(diameter_m, bore_diameter_m)
    kappa = shear_coefficient(poisson_ratio, diameter_m, bore_diameter_m)
    g = e / (2.0 * (1.0 + poisson_ratio))
    c_bend, c_shear = _SUPPORTS[support]
    compliance = length**3 / (c_bend * e * inertia) + c_shear * length / (kappa * g * area)
    return 1.0 / compliance
