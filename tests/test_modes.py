"""Natural modes of the linearised system, against closed forms."""

import json
import math

import numpy as np
import pytest

from gearlib.cli import main
from gearlib.dynamics.model import DOF_NAMES, base_radii_m, build_model
from gearlib.dynamics.modes import modes_report, natural_modes
from gearlib.core.parameters import System, load_config

SYSTEM = System.from_config(load_config())


def test_twelve_mass_normalised_modes_with_one_rigid_rotation():
    freqs, phi = natural_modes(SYSTEM)
    assert freqs.shape == (12,) and phi.shape == (12, 12)
    assert freqs[0] == 0.0 and (freqs[1:] > 100.0).all() and (np.diff(freqs) >= 0).all()
    model = build_model(SYSTEM, np.full(2, SYSTEM.mean_mesh_stiffness_N_per_m), 0.0, 1.0)
    m, k = model.mass_matrix(), model.stiffness_matrix()
    np.testing.assert_allclose(phi.T @ m @ phi, np.eye(12), atol=1e-10)
    omega2 = (2 * np.pi * freqs) ** 2
    np.testing.assert_allclose(k @ phi, m @ phi * omega2, atol=1e-6 * np.abs(k).max() * np.abs(phi).max())


def test_rigid_mode_turns_both_shafts_without_stretching_the_mesh():
    _, phi = natural_modes(SYSTEM)
    rb1, rb2 = base_radii_m(SYSTEM.gears)
    rigid = phi[:, 0]
    th = {name: rigid[DOF_NAMES.index(name)] for name in DOF_NAMES}
    assert max(abs(th[f"y{i}"]) for i in range(1, 7)) < 1e-9 * abs(th["theta1"])
    assert th["theta1"] == pytest.approx(th["theta2"]) == pytest.approx(th["theta3"])
    assert th["theta4"] == pytest.approx(th["theta6"]) == pytest.approx(th["theta5"])
    assert rb1 * th["theta2"] == pytest.approx(rb2 * th["theta5"])  # u = 0: no mesh deflection


def test_antisymmetric_station_modes_match_their_closed_forms():
    """Stations 1 and 3 moving against each other leave the pinion at rest, so
    omega^2 = (k_sp + k_bp) / m_1 in bending and k_tp / I_1 in torsion (same on the gear shaft)."""
    freqs, _ = natural_modes(SYSTEM)
    ps = SYSTEM.pinion_shaft
    m1, i1 = SYSTEM.mass_kg[0], SYSTEM.inertia_kg_m2[0]
    bending = math.sqrt((ps.bending_stiffness_N_per_m + ps.bearing_stiffness_N_per_m) / m1) / (2 * math.pi)
    torsion = math.sqrt(ps.torsional_stiffness_N_m_per_rad / i1) / (2 * math.pi)
    for f in (bending, torsion):
        # pinion and gear shafts have equal station data: a degenerate pair
        assert np.sum(np.isclose(freqs, f, rtol=1e-9)) == 2


def test_decoupled_mesh_leaves_the_shafts_alone():
    """k_m -> 0: each shaft is a free torsional chain I_1 - k_tp - I_2 - k_tp - I_1, whose mode
    with stations 1 and 3 in phase has omega^2 = k_tp (1/I_1 + 2/I_2); each shaft turns freely."""
    cfg = load_config()
    cfg["gear_pair"]["mean_mesh_stiffness_N_per_m"] = 1e-3
    freqs, _ = natural_modes(System.from_config(cfg))
    ps = SYSTEM.pinion_shaft
    i1, i2 = SYSTEM.inertia_kg_m2[0], SYSTEM.inertia_kg_m2[1]
    kt = ps.torsional_stiffness_N_m_per_rad
    # free chain I1 - kt - I2 - kt - I1: symmetric mode omega^2 = kt (1/I1 + 2/I2)
    sym = math.sqrt(kt * (1 / i1 + 2 / i2)) / (2 * math.pi)
    assert np.isclose(freqs, sym, rtol=1e-6).any()
    assert np.sum(freqs < 1e-3) == 2  # two free shaft rotations once the mesh is gone


def test_modes_report_json_and_cli(capsys):
    data = json.loads(modes_report(as_json=True))
    assert len(data["natural_frequencies_hz"]) == 12 and data["natural_frequencies_hz"][0] == 0.0
    assert data["dofs"] == list(DOF_NAMES) and len(data["mode_shapes"]) == 12
    np.testing.assert_allclose(np.sum(data["kinetic_energy_fraction"], axis=1), 1.0, atol=1e-5)
    assert main(["modes", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["natural_frequencies_hz"] == data["natural_frequencies_hz"]
    assert main(["modes"]) == 0
    assert "rigid-body rotation" in capsys.readouterr().out
