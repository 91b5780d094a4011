"""A once-per-revolution tachometer on the pinion shaft: the probe's voltage from the shaft's actual angle.

The sensor
    An optical (or eddy-current) probe looks at the pinion shaft at its drive end, station 1,
    where a mark of arc ``MARK_WIDTH_RAD`` (reflective tape or a keyway) passes once per
    revolution. The shaft's actual angle is its nominal rotation plus the torsional coordinate,
    phi(t) = Phi(t) + theta_1(t), Phi the drive's nominal angle (2 pi n t / 60 at constant speed;
    :mod:`gearlib.dynamics.speed_profile`). The probe sees the mark through a spot of Gaussian
    profile (angular standard deviation ``EDGE_SIGMA_RAD``), so its output voltage is

        v(phi) = V/2 [erf(psi / (sqrt(2) sigma)) - erf((psi - w) / (sqrt(2) sigma))]

    with psi the angle past the mark's leading edge (wrapped into [-pi, pi)), w the mark's arc
    and V = ``PULSE_HIGH_V``: a rectangular pulse with smooth, symmetric edges (10-90 % rise over
    2.56 sigma of angle). The leading edge crosses V/2 exactly when phi = 2 pi k, the instant
    the pulse stands for. The channel ``tacho`` [V] is v sampled at fs (the probe's voltage at
    each sample instant, from the anti-aliased theta_1).

Its pulse times are read from the sampled channel by :mod:`gearlib.signals.tacho_pulses`.
"""

from __future__ import annotations

import numpy as np

#: Torsional coordinate whose angle the probe reads: the pinion shaft's drive end (station 1).
TACHO_DOF = "theta1"
#: Output level while the mark faces the probe [V] (TTL-like).
PULSE_HIGH_V = 5.0
#: Arc of the shaft mark [rad]: 10 degrees.
MARK_WIDTH_RAD = np.deg2rad(10.0)
#: Angular standard deviation of the probe's spot [rad]: 0.5 degree (about 0.2 mm on a 50 mm
#: shaft), so an edge spans about 3 samples at 1500 rpm and fs = 20 kHz and is resolved.
EDGE_SIGMA_RAD = np.deg2rad(0.5)


def tacho_voltage(shaft_angle_rad) -> np.ndarray:
    """Probe output v(phi) [V] at the shaft's actual angles ``shaft_angle_rad`` [rad] (module doc)."""
    from scipy.special import erf

    phi = np.asarray(shaft_angle_rad, dtype=float)
    psi = np.mod(phi + np.pi, 2.0 * np.pi) - np.pi
    scale = np.sqrt(2.0) * EDGE_SIGMA_RAD
    return 0.5 * PULSE_HIGH_V * (erf(psi / scale) - erf((psi - MARK_WIDTH_RAD) / scale))

