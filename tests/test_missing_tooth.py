"""A missing pinion tooth: the mesh stiffness with intervals of no contact, and the RK4 engine
through the loss of contact and the impact that follows, against a second solver."""

import dataclasses
import math

import numpy as np
import pytest

from gearlib.core.parameters import GearPair, ParameterError, System, load_config
from gearlib.dynamics.model import DOF_NAMES, base_radii_m, build_model
from gearlib.dynamics.simulate import integrate, simulate
from gearlib.dynamics.step import step_for_output
from gearlib.physics.gear_errors import draw_errors, mesh_excitation
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution
from test_simulate import dop853_reference

CONFIG = load_config()
SYSTEM = System.from_config(CONFIG)
GEARS = GearPair.from_config(CONFIG)
N_REV = 3600
FS = 20000.0
STATE = tuple(f"{kind}_{dof}" for kind in ("disp", "vel") for dof in DOF_NAMES)


def _table(missing: bool):
    return mesh_stiffness_revolution(GEARS, 0.0, positions_per_revolution=N_REV,
                                     model=StiffnessModel.from_config(CONFIG), missing_tooth=missing)


def _contact_ratio() -> float:
    """epsilon = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a sin alpha_0) / (pi m cos alpha_0),
    standard teeth (addendum m) of the default pair: 1.766."""
    m, z1, z2, alpha = 1.5e-3, 36, 90, math.radians(20.0)
    ra1, ra2 = m * (z1 / 2 + 1), m * (z2 / 2 + 1)
    rb1, rb2 = (m * z * math.cos(alpha) / 2 for z in (z1, z2))
    a = m * (z1 + z2) / 2
    return (math.sqrt(ra1 ** 2 - rb1 ** 2) + math.sqrt(ra2 ** 2 - rb2 ** 2) - a * math.sin(alpha)) / (
        math.pi * m * math.cos(alpha))


def test_missing_tooth_leaves_no_contact_for_two_minus_epsilon_pitches():
    healthy, missing = _table(False), _table(True)
    k = missing["mesh_stiffness_N_per_m"].to_numpy()
    per_pitch = N_REV // 36
    zero = np.flatnonzero(k == 0.0)
    # one interval per revolution, inside tooth 0's mesh period, (2 - epsilon) pitches long
    assert zero.size and np.all(np.diff(zero) == 1) and zero.max() < per_pitch
    assert zero.size / per_pitch == pytest.approx(2.0 - _contact_ratio(), abs=1.0 / per_pitch)
    # outside tooth 0's contact the table is the healthy one; inside, the healthy one less tooth 0's pair
    gone = missing["cracked_tooth_in_contact"].to_numpy()
    np.testing.assert_array_equal(k[~gone], healthy["mesh_stiffness_N_per_m"].to_numpy()[~gone])
    assert np.all(k[gone] < healthy["mesh_stiffness_N_per_m"].to_numpy()[gone])
    with pytest.raises(ParameterError, match="tooth 0 has one fault: with a missing tooth"):
        mesh_stiffness_revolution(GEARS, 0.5e-3, positions_per_revolution=N_REV, missing_tooth=True)


def test_rk4_through_the_lost_contact_and_the_impact_agrees_with_dop853():
    """1000 rpm, 40 N m, from static equilibrium with tooth 0 entering: contact is lost at 0.77 of
    a pitch (1.28 ms), the next tooth strikes at 1.0 (1.67 ms), the teeth rattle in the backlash.

    Measured at the default step, each state's error relative to its range: 3e-11 until contact
    is lost. Losing contact cuts the mesh damping force, and each later crossing of the backlash
    switches it: jumps in the equations, which a fixed-step method passes with first-order error,
    1.4e-4 after the loss and 1.7e-3 after the strike, halved with the step. Over 4 ms of
    rattling the difference is 4e-3 (its timing moves the later impacts).
    """
    k = _table(True)["mesh_stiffness_N_per_m"].to_numpy()
    model = build_model(SYSTEM, k, 40.0, 1000.0)
    x0 = model.static_state()
    dt, decim = step_for_output(model, FS, None, CONFIG["simulation"]["step_safety"])
    n_out = 80
    t_out = np.arange(n_out) / FS
    ref = dop853_reference(model, x0, t_out)
    scale = np.abs(ref.y).max(axis=1)

    def error(out, upto):
        return (np.abs(out[:upto, :24].T - ref.y[:, :upto]).max(axis=1) / scale).max()

    runs = {d: integrate(model, x0, 1.0 / (FS * d), d, 0, n_out, STATE + ("mesh_force",))[0]
            for d in (decim, 2 * decim)}
    out = runs[decim]
    assert np.isfinite(out).all()
    loss, strike = 25, 36  # samples: the last before contact is lost, the first after the strike
    assert error(out, loss) < 1e-9  # smooth until contact is lost
    assert error(out, strike) < 5e-3 and error(out, n_out) < 1e-2
    # first order past the jumps: halving the step halves the error through the strike
    assert error(out, strike) / error(runs[2 * decim], strike) == pytest.approx(2.0, rel=0.15)
    # no force while no pair is in contact, then a strike far above the static load
    force = out[:, 24]
    gap = (t_out > 1.30e-3) & (t_out < 1.65e-3)
    assert gap.sum() >= 6 and np.all(force[gap] == 0.0)
    static = 40.0 / base_radii_m(SYSTEM.gears)[0]
    assert force[t_out > 1.65e-3].max() > 5.0 * static


@pytest.mark.parametrize("speed_rpm", [600.0, 1500.0])
def test_missing_tooth_runs_settle_without_blowing_up(speed_rpm):
    """Ten revolutions from the default transient: finite, a strike every revolution, the mean mesh
    force still the load's (the input torque is carried on average)."""
    k = _table(True)["mesh_stiffness_N_per_m"].to_numpy()
    rev_s = 60.0 / speed_rpm
    out = simulate(SYSTEM, k, 40.0, speed_rpm, 10 * rev_s, FS, CONFIG["simulation"]["transient_s"],
                   channels=("mesh_force", "dte"))
    force = out["mesh_force"].to_numpy()
    assert np.isfinite(out.to_numpy()).all()
    static = 40.0 / base_radii_m(SYSTEM.gears)[0]
    per_rev = force.reshape(10, -1)
    assert np.all(per_rev.max(axis=1) > 2.0 * static)
    assert force.mean() == pytest.approx(static, rel=0.05)


def test_static_error_of_real_gears_joins_the_contacts_across_the_gap():
    """ISO 1328 errors (without runout, which adds its cosine everywhere): where a pair is in contact the
    static error is the healthy table's, sample for sample (the same deviations, weighted by the same pairs'
    stiffness); in the gap it is finite and runs linearly from the last contact to the next, so no rate spike
    enters the mesh damping where contact resumes."""
    drawn = draw_errors(np.random.SeedSequence(5), {"model": "iso1328", "grade": 6, "tolerance_sigmas": 2.0}, GEARS)
    errors = dataclasses.replace(drawn, pinion=dataclasses.replace(drawn.pinion, eccentricity_m=0.0),
                                 gear=dataclasses.replace(drawn.gear, eccentricity_m=0.0))
    healthy, missing = (mesh_excitation(errors, _table(m), GEARS) for m in (False, True))
    e0, e = healthy.static_error_m, missing.static_error_m
    k0, k = healthy.stiffness_N_per_m, missing.stiffness_N_per_m
    gap = k == 0.0
    assert gap.any() and np.isfinite(e).all()
    # with a single pair left in contact it carries the whole weight: the old pair's deviation alone
    both = (k > 0) & (k == k0)
    assert np.array_equal(e[both], e0[both])
    starts = np.flatnonzero(gap & ~np.roll(gap, 1))
    first = np.arange(starts[0], starts[0] + np.argmin(gap[starts[0]:]))  # the first gap, whole
    before, after = first[0] - 1, first[-1] + 1
    line = e[before] + (e[after] - e[before]) * (first - before) / (after - before)
    np.testing.assert_allclose(e[first], line, rtol=0, atol=1e-18)
