"""The drive's speed controller: a PI loop on the motor's speed (disk 1) and its tuning.

The motor (disk 1) follows the speed profile Omega(t) with the feed-forward torque T_p + J_eq
dOmega/dt (:mod:`gearlib.dynamics.model`) and, with a speed loop, a PI controller on its speed
error::

    T_drive = T_p + J_eq dOmega/dt + K_p (Omega - dphi_1/dt) + K_i int (Omega - dphi_1/dt) dt.

In the model's coordinates (phi_1 = Phi + theta_1, theta_1 = 0 at the start) the feedback is
-K_p dtheta_1/dt - K_i theta_1: a torsional damper K_p [N·m·s/rad] and a spring K_i [N·m/rad]
from theta_1 to the ground, which the model carries as such (its state matrix, eigenvalues,
stable step and static state see them). The current loop is taken as ideal (the torque is
applied at once).

Tuning
    The plant seen by the loop below the torsional modes is the train's rigid-body inertia
    referred to the pinion shaft, 1 / (J_eq s). The gains follow the symmetric optimum
    (C. Kessler, "Das symmetrische Optimum", Regelungstechnik 6, 1958; D. Schröder, *Elektrische
    Antriebe - Regelung von Antriebssystemen*, Springer) for a crossover angular frequency
    omega_c = 2 pi f_c and a = 4, the plant's small lag taken as zero::

        K_p = J_eq omega_c,    K_i = K_p omega_c / a = J_eq omega_c² / 4,

    whose open loop (K_p s + K_i) / (J_eq s²) has its zero at omega_c / 4 and about 76° of phase
    margin at omega_c. The closed loop's characteristic polynomial J_eq s² + K_p s + K_i has the
    double real pole s = -omega_c / 2 (critically damped: no overshoot of the speed after a load
    step). The speed error from a load torque dT_e on the gear line is

        d(dtheta_1/dt) = -rho s dT_e / (J_eq s² + K_p s + K_i),   rho = z1 / z2,

    whose largest gain, rho / K_p at omega = omega_c / 2, is the drive's speed stiffness.

Why the default is the ideal drive (f_c = 0, gains 0)
    The paper's model, and every run of the dataset, has the ideal feed-forward drive: with a
    constant, balanced load the rigid-body rotation is unloaded and needs no feedback, and a
    speed loop would change their bytes (it damps disk 1's vibration by K_p, 1e-3 of the
    shaft's torsional damping at 10 Hz). A load that fluctuates drives the rigid-body mode,
    which has no stiffness: it needs the loop, and is refused without it
    (:func:`gearlib.dynamics.simulate.check_drive_and_load`).
"""

from __future__ import annotations

import math

from gearlib.core.parameters import check_range

SYMMETRIC_OPTIMUM_A = 4.0
"""a of the symmetric optimum: K_i = K_p omega_c / a (a = 4: the closed loop's poles coincide)."""
MAX_BANDWIDTH_HZ = 50.0
"""Highest speed-loop crossover f_c [Hz]: its closed-loop poles, -pi f_c, stay a third or less of the
slowest torsional eigenvalue (-460 1/s, ``gearlib modes``), where the rigid-body plant 1 / (J_eq s) holds."""


def check_bandwidth(bandwidth_hz: float, name: str = "speed_loop_bandwidth_hz") -> float:
    """The speed loop's crossover f_c [Hz], checked: in [0, :data:`MAX_BANDWIDTH_HZ`] (0: the ideal drive)."""
    return check_range(name, bandwidth_hz, 0.0, MAX_BANDWIDTH_HZ, unit="Hz",
                       reason="above it the loop's poles approach the slowest torsional mode (-460 1/s), "
                              "where the tuning's rigid-body plant no longer holds")


def speed_loop_gains(bandwidth_hz: float, inertia_kg_m2: float) -> tuple[float, float]:
    """The PI gains (K_p [N·m·s/rad], K_i [N·m/rad]) of crossover ``bandwidth_hz`` f_c on inertia J_eq (module docstring).

    Parameters
    ----------
    bandwidth_hz : float
        Crossover frequency f_c [Hz] of the open speed loop; 0 gives the ideal drive (0, 0).
    inertia_kg_m2 : float
        The train's inertia J_eq referred to the motor's shaft [kg·m²].
    """
    omega_c = 2.0 * math.pi * check_bandwidth(bandwidth_hz)
    proportional = inertia_kg_m2 * omega_c
    return proportional, proportional * omega_c / SYMMETRIC_OPTIMUM_A

