"""The integration step of the RK4 engine: stability, alignment with the mesh tables, highest speed.

Stability
    Explicit RK4 is stable for a step dt only if lambda dt lies in its stability region for
    every eigenvalue lambda of the linearised system (about 2.785 / |lambda| on the negative
    real axis, 2.828 / |lambda| on the imaginary axis). The torsional damping of the paper
    puts an eigenvalue near -2e6 1/s, so dt must stay below about 1.4 us. :func:`stable_step_s`
    finds the largest stable step exactly, ray by ray, for the system linearised in contact at
    k_m0 and at the smallest and largest stiffness of the table; the default step is
    ``step_safety`` times that, shortened so that a whole number of steps spans one output
    sample 1 / fs (:func:`step_for_output`). A requested ``dt_s`` outside the stable range is refused.

The speed
    The eigenvalues do not depend on the speed (the model has no gyroscopic or centrifugal
    terms), so neither does the stability limit; the speed enters the step only through its
    alignment with the tables at constant speed (:func:`step_for_output`). What the speed does
    bound is the tables' resolution: the RK4 stages sample the tables at the start, middle and
    end of each step, so a step must not pass more than one table interval, or stiffness
    corners between its samples are skipped. :func:`max_speed_rpm` is that speed, 60 / (2 pi
    N_rad dt) with N_rad the tables' samples per radian (24 000 rpm for the default 3600 samples
    a revolution and dt = 0.69 us, a mesh frequency of 14.4 kHz);
    :func:`check_speed` refuses a constant speed or a speed profile above it.
"""

from __future__ import annotations

import math

import numpy as np

from gearlib.core.parameters import ParameterError, check_range
from gearlib.dynamics.model import Model


def _rk4_amplification(z):
    """|R(z)| of classic RK4, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: the growth of one step."""
    return np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)


def _rk4_ray_limit(direction: complex) -> float:
    """Largest r with |R(r d)| <= 1 along the ray of direction d (|d| = 1, Re d <= 0)."""
    # the stability region meets every ray of the closed left half-plane in one segment from 0
    # to between 2.5 and 2.9: scan finely to bracket its end, then refine
    from scipy.optimize import brentq

    grid = np.linspace(1e-3, 3.0, 3000)
    outside = _rk4_amplification(grid * direction) > 1.0 + 1e-13
    k = int(np.argmax(outside))
    return float(brentq(lambda r: _rk4_amplification(r * direction) - 1.0, grid[k - 1], grid[k], xtol=1e-12))


def stable_step_s(model: Model) -> float:
    """Largest RK4 step [s] stable for the model linearised in contact.

    The eigenvalues lambda of the state matrix at k_m0 and at the table's smallest and largest
    stiffness are each checked along their own ray: dt <= r(arg lambda) / |lambda|, with r the
    end of the RK4 stability region along that ray (2.785 on the negative real axis, 2.828 on
    the imaginary axis). The rigid-body pair (lambda = 0) imposes nothing; round-off positive
    real parts of undamped modes are clipped to zero.
    """
    ks = {model.mean_mesh_stiffness, float(model.stiffness_table.min()), float(model.stiffness_table.max())}
    lam = np.concatenate([model.eigenvalues(k) for k in ks])
    lam = lam[np.abs(lam) > 1e-9 * np.abs(lam).max()]
    lam = np.minimum(lam.real, 0.0) + 1j * np.abs(lam.imag)  # conjugates share their limit
    return float(min(_rk4_ray_limit(v / abs(v)) / abs(v) for v in lam))


def step_for_output(model: Model, fs_hz: float, dt_s: float | None, step_safety: float) -> tuple[float, int]:
    """The integration step [s] and the steps per output sample.

    Without ``dt_s``: ``step_safety`` times :func:`stable_step_s`, shortened to 1 / (fs d) with
    d a whole number of steps per sample. Of the d from the smallest that fits up to twice it,
    the first whose step also divides the stiffness table's interval at constant speed is taken
    (if any; with a speed that varies the smallest): the interpolated mesh stiffness has its corners at the table's points, and a corner inside a
    step costs RK4 its order there. With corners on step boundaries the error is the same in
    every mesh period, so the healthy response stays free of shaft-order lines; otherwise the
    corners fall at a different place in the steps of each mesh period, which leaves lines of
    the discretisation error at their beat frequency. With ``dt_s``: it must be stable and
    divide 1 / fs.

    Raises
    ------
    ParameterError
        ``dt_s`` outside (0, stable limit] or not dividing the output period.
    """
    limit = stable_step_s(model)
    if dt_s is None:
        smallest = max(1, math.ceil(1.0 / (fs_hz * step_safety * limit) - 1e-9))
        decim = smallest
        for d in range(smallest, 2 * smallest + 1) if model.speed_profile.is_constant else ():
            steps_per_point = fs_hz * d / model.table_rate
            if abs(steps_per_point - round(steps_per_point)) < 1e-9 * steps_per_point:
                decim = d
                break
        return 1.0 / (fs_hz * decim), decim
    check_range("dt_s", dt_s, 0.0, limit, low_open=True, unit="s (RK4 stability limit of this system)")
    ratio = 1.0 / (fs_hz * dt_s)
    decim = round(ratio)
    if decim < 1 or abs(ratio - decim) > 1e-9 * ratio:
        raise ParameterError(f"dt_s = {dt_s!r} s must divide the output period 1/fs_hz = {1 / fs_hz:g} s "
                             f"(1/(fs_hz dt_s) = {ratio:.9g} is not a whole number)")
    return 1.0 / (fs_hz * decim), decim


def table_period_steps(model: Model, dt: float) -> int:
    """Steps of ``dt`` in one period of the model's mesh tables, or 0 if that is not a whole number
    (to a relative 1e-9) or the speed or the load varies: where it is, the engine looks the mesh up at each
    step's phase in the period, so a steady-state response repeats exactly
    (:func:`gearlib.dynamics._kernels.rk4_run`)."""
    if not (model.speed_profile.is_constant and model.load.is_constant):
        return 0
    steps = model.stiffness_table.size / (model.table_rate * dt)
    whole = round(steps)
    return int(whole) if whole > 0 and abs(steps - whole) <= 1e-9 * steps else 0


def max_speed_rpm(model: Model, dt: float) -> float:
    """Highest pinion speed [rpm] at which a step of ``dt`` [s] passes at most one table interval (module docstring)."""
    return 60.0 / (2.0 * math.pi * model.samples_per_rad * dt)


def check_speed(model: Model, dt: float) -> None:
    """Refuse a speed profile whose highest speed exceeds :func:`max_speed_rpm` (`ParameterError`
    naming the profile's key, :attr:`gearlib.dynamics.speed_profile.SpeedProfile.peak_name`)."""
    profile = model.speed_profile
    check_range(profile.peak_name, profile.max_rpm, 0.0, max_speed_rpm(model, dt), unit="rpm",
                reason=f"above it a step of {dt:.4g} s passes more than one interval of the mesh tables")
