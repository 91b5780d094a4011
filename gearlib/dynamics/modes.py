"""Natural frequencies and mode shapes of the 12-DOF system linearised at k_m0.

The undamped system in contact, M q'' + K q = 0 with K = K_shafts+bearings + k_m0 w w^T, is
solved as the generalised symmetric eigenproblem K phi = omega^2 M phi
(:func:`scipy.linalg.eigh`). The free torsional chain gives one rigid-body rotation
(omega = 0: both shafts turn together, r_b1 theta_pinion = r_b2 theta_gear); its eigenvalue
comes out at round-off level and is reported as exactly 0 Hz.
"""

from __future__ import annotations

import json

import numpy as np
import scipy.linalg

from gearlib.dynamics.model import DOF_NAMES, build_model
from gearlib.core.parameters import System, load_config

# eigenvalues below this fraction of the largest are the rigid-body mode's round-off
_RIGID_TOL = 1e-10


def natural_modes(system: System) -> tuple[np.ndarray, np.ndarray]:
    """Undamped natural frequencies and mode shapes at the mean mesh stiffness k_m0.

    Parameters
    ----------
    system : System
        Model parameters.

    Returns
    -------
    frequencies_hz : ndarray, shape (12,)
        Natural frequencies f = omega / (2 pi) [Hz], ascending; the rigid-body rotation is 0.
    mode_shapes : ndarray, shape (12, 12)
        Column j is the mass-normalised mode shape of frequency j (phi^T M phi = 1), in the
        coordinate order of ``gearlib.dynamics.model.DOF_NAMES`` [m or rad per sqrt(kg) or sqrt(kg·m²)].
        Signs are fixed so that the largest component is positive.
    """
    k0 = system.mean_mesh_stiffness_N_per_m
    model = build_model(system, np.full(2, k0), 0.0, 1.0)
    omega2, phi = scipy.linalg.eigh(model.stiffness_matrix(k0), model.mass_matrix())
    omega2 = np.where(np.abs(omega2) < _RIGID_TOL * omega2.max(), 0.0, omega2)
    big = np.argmax(np.abs(phi), axis=0)
    phi = phi * np.sign(phi[big, np.arange(phi.shape[1])])
    return np.sqrt(omega2) / (2.0 * np.pi), phi


def modes_report(config_path=None, as_json: bool = False) -> str:
    """Natural frequencies and mode shapes of the configured system (CLI ``gearlib modes``).

    Parameters
    ----------
    config_path : str or Path, optional
        YAML laid over the defaults.
    as_json : bool
        Return JSON: ``natural_frequencies_hz``, ``dofs``, ``mode_shapes`` (one list per mode,
        normalised to a largest component of 1 [m or rad]), ``kinetic_energy_fraction`` (one
        list per mode: m_i phi_i^2 of the mass-normalised shape, summing to 1),
        ``mean_mesh_stiffness_N_per_m``.

    Returns
    -------
    str
    """
    system = System.from_config(load_config(config_path))
    freqs, phi = natural_modes(system)
    shapes = phi / np.abs(phi).max(axis=0)
    # kinetic-energy share of each coordinate, m_i phi_i^2: unit-free, sums to 1 per mode
    mass = np.array(system.mass_kg + system.inertia_kg_m2)
    energy = mass[:, None] * phi**2
    if as_json:
        return json.dumps({
            "natural_frequencies_hz": [float(f) for f in freqs],
            "dofs": list(DOF_NAMES),
            "mode_shapes": [[round(float(v), 6) for v in shapes[:, j]] for j in range(freqs.size)],
            "kinetic_energy_fraction": [[round(float(v), 6) for v in energy[:, j]] for j in range(freqs.size)],
            "mean_mesh_stiffness_N_per_m": system.mean_mesh_stiffness_N_per_m,
        }, indent=2)
    lines = [f"Natural modes at k_m0 = {system.mean_mesh_stiffness_N_per_m:.4g} N/m (undamped)",
             f"{'mode':>4}  {'f [Hz]':>10}  coordinates holding >= 10 % of the kinetic energy"]
    for j, f in enumerate(freqs):
        order = np.argsort(-energy[:, j])
        dominant = [f"{DOF_NAMES[i]} {100 * energy[i, j]:.0f} %" for i in order if energy[i, j] >= 0.1]
        label = "  (rigid-body rotation)" if f == 0.0 else ""
        lines.append(f"{j + 1:>4}  {f:>10.1f}  {', '.join(dominant)}{label}")
    return "\n".join(lines)
