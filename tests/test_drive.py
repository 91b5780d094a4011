"""The drive's speed loop: its gains and the closed loop's poles against the tuning rule written out, and
the engine's load and loop paths compiled against plain Python."""

import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest

from gearlib.core.parameters import System, load_config
from gearlib.dynamics import load_torque
from gearlib.dynamics.model import base_radii_m, build_model
from gearlib.dynamics.simulate import integrate
from gearlib.physics.stiffness_table import stiffness_table_from_config

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
TORQUE = 40.0
RB1, RB2 = base_radii_m(SYSTEM.gears)
RHO = RB1 / RB2
J_EQ = sum(SYSTEM.inertia_kg_m2[:3]) + RHO**2 * sum(SYSTEM.inertia_kg_m2[3:])  # sum rho_i² J_i [kg·m²]
F_LOOP = 10.0  # speed-loop crossover [Hz]


@lru_cache
def k_table():
    return stiffness_table_from_config(CONFIG, 1.1e-3)["mesh_stiffness_N_per_m"].to_numpy()


def test_speed_loop_gains_and_poles_are_the_tunings_closed_form():
    """K_p = J_eq w_c, K_i = J_eq w_c² / 4 with J_eq = sum rho_i² J_i = 1.29216e-3 kg·m²; the model's two
    slowest eigenvalues are the closed loop's double pole -w_c / 2 = -31.416 1/s (measured -31.243 and
    -31.593: a double root splits by the square root of the torsional modes' perturbation; mean -31.418)."""
    model = build_model(SYSTEM, k_table(), TORQUE, 1000.0, speed_loop_bandwidth_hz=F_LOOP)
    wc = 2 * np.pi * F_LOOP
    assert J_EQ == pytest.approx(1.29216e-3, rel=1e-5)
    assert model.equivalent_inertia_kg_m2 == pytest.approx(J_EQ, rel=1e-12)
    assert model.drive_damping == pytest.approx(J_EQ * wc, rel=1e-12)
    assert model.drive_stiffness == pytest.approx(J_EQ * wc**2 / 4, rel=1e-12)
    lam = model.eigenvalues()
    slow = lam[np.argsort(np.abs(lam))[:2]]
    assert np.abs(slow.imag).max() < 1e-6 * wc
    assert slow.real.mean() == pytest.approx(-wc / 2, rel=1e-3)
    assert np.abs(slow.real + wc / 2).max() < 0.02 * wc / 2
    assert np.sort(np.abs(lam))[2] > 400.0  # the rest as without the loop (slowest -460 1/s)


def _short_loaded_runs(k):
    """A random load under the speed loop at both mesh angles, 30 samples of 25 steps each: outputs and final states."""
    load = load_torque.random(0.2, 2000.0, 0.002, np.random.SeedSequence(5))
    out = []
    for angle in ("nominal", "actual"):
        model = build_model(SYSTEM, k, TORQUE, 1000.0, mesh_angle=angle, load=load, speed_loop_bandwidth_hz=50.0)
        o, x = integrate(model, model.static_state(2.5e8), 5e-7, 25, 2, 30, ("acc_y1", "acc_theta1", "vel_theta1",
                                                                             "mesh_force"))
        out.append(np.concatenate([o.ravel(), x]))
    return np.concatenate(out)


def test_jitted_and_pure_python_kernels_with_load_and_loop_agree(tmp_path):
    """The load's look-up and the loop's torque, compiled (their arguments pruned by type) and as plain Python."""
    script = ("import sys, numpy as np\n"
              "sys.path.insert(0, sys.argv[3])\n"
              "from test_drive import _short_loaded_runs\n"
              "np.save(sys.argv[2], _short_loaded_runs(np.load(sys.argv[1])))\n")
    np.save(tmp_path / "k.npy", k_table())
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "k.npy"), str(tmp_path / "py.npy"),
                    os.path.dirname(__file__)], env={**os.environ, "NUMBA_DISABLE_JIT": "1"}, check=True)
    python, jitted = np.load(tmp_path / "py.npy"), _short_loaded_runs(k_table())
    np.testing.assert_allclose(jitted, python, rtol=1e-10, atol=1e-10 * np.abs(jitted).max())
