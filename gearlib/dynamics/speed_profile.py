"""The drive's speed profiles: the pinion's nominal speed n(t) [rpm] and angle Phi(t) [rad].

Time t runs from the start of the integration (the discarded transient included), and n_0 =
n(0) is the run's ``speed_rpm`` for every kind:

constant
    n(t) = n_0.
ramp
    n_0 until t_0, then linearly to n_1 over T_r, then n_1: a run-up for n_1 > n_0, a
    coast-down for n_1 < n_0 (config ``start_s``, ``end_rpm``, ``ramp_s``).
sinusoidal
    n(t) = n_0 + dn sin(2 pi f t) (config ``amplitude_rpm``, ``frequency_hz``), a speed
    fluctuation about n_0.
table
    (t_k, n_k) read from a CSV file with columns ``time_s`` and ``speed_rpm`` (config ``file``),
    linear between the rows and held after the last; its first row is at t = 0 with n_0.

The nominal angle is the profile's integral, Phi(t) = int_0^t Omega dt' with Omega = 2 pi n / 60
[rad/s], in closed form: Omega t at constant speed, piecewise quadratic for the piecewise-linear
kinds, Omega_0 t + dOmega / om (1 - cos om t) for the sinusoid (om = 2 pi f). The engine evaluates
the same closed forms (:func:`gearlib.dynamics._kernels.profile_at`); how the drive makes the
machine follow the profile is in :mod:`gearlib.dynamics.model`.

Every value is checked when a profile is made (:class:`gearlib.core.parameters.ParameterError`
naming the key, its allowed range and unit): no negative speed anywhere, times increasing. The
highest speed the integration step allows depends on the model and the step and is checked by
:func:`gearlib.dynamics.simulate.simulate` before it integrates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq

from gearlib.core.parameters import ParameterError, check_range
from gearlib.dynamics import _kernels

KINDS = ("constant", "ramp", "sinusoidal", "table")
#: Highest speed of any profile before the model's own limit [rpm] (as for a constant speed_rpm).
MAX_RPM = 1e5
_MAX_S = 1e4  # longest time a profile may describe [s] (the longest simulation, duration_s)


@dataclass(frozen=True, eq=False)
class SpeedProfile:
    """A speed profile n(t) of the pinion: piecewise linear (``knot_*``) or sinusoidal.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    knot_time_s, knot_speed_rpm : ndarray
        The piecewise-linear speed's knots t_k [s] (t_0 = 0, increasing) and n_k [rpm], the speed
        held after the last; one knot for a constant speed (the sinusoid's: n_0 only).
    amplitude_rpm, frequency_hz : float
        dn [rpm] and f [Hz] of the sinusoid (0 for the other kinds).
    parameters : dict
        The profile as configured (``kind`` and its keys, in their units): for metadata.
    peak_name : str
        What the highest speed is, in the keys' names (``speed_rpm``, ``end_rpm``, ``speed_rpm +
        amplitude_rpm``, ...): named when that speed is refused.
    """

    kind: str
    knot_time_s: np.ndarray
    knot_speed_rpm: np.ndarray
    amplitude_rpm: float = 0.0
    frequency_hz: float = 0.0
    parameters: dict[str, Any] = field(default_factory=dict)
    peak_name: str = "speed_rpm"

    @property
    def start_rpm(self) -> float:
        """n_0 = n(0) [rpm]."""
        return float(self.knot_speed_rpm[0])

    @property
    def is_constant(self) -> bool:
        """Whether n(t) = n_0 throughout (no inertial torques, periodic mesh)."""
        return self.kind == "constant"

    @property
    def max_rpm(self) -> float:
        """Highest speed of the profile [rpm]."""
        return float(self.knot_speed_rpm.max()) + self.amplitude_rpm

    def kernel_args(self) -> tuple[float, tuple | None, tuple | None]:
        """``(w0, knots, sine)`` of :func:`gearlib.dynamics._kernels.profile_at`, in rad and s.

        w0 is Omega_0 [rad/s]; ``knots`` = (t_k [s], Phi(t_k) [rad], Omega_k [rad/s], the segment's
        dOmega/dt [rad/s²]) for a ramp or a table, ``sine`` = (Omega_0, dOmega [rad/s], om [rad/s])
        for a sinusoid, the unused ones None.
        """
        w0 = rad_per_s(self.start_rpm)
        if self.kind == "sinusoidal":
            return w0, None, np.array([w0, rad_per_s(self.amplitude_rpm), 2.0 * math.pi * self.frequency_hz])
        if self.is_constant:
            return w0, None, None
        t = np.ascontiguousarray(self.knot_time_s, dtype=np.float64)
        w = rad_per_s(np.asarray(self.knot_speed_rpm, dtype=np.float64))
        a = np.append(np.diff(w) / np.diff(t), 0.0)  # the last segment holds its speed
        phi = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        return w0, (t, phi, w, a), None

    def states(self, time_s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Phi [rad], Omega [rad/s] and dOmega/dt [rad/s²] at the times ``time_s`` [s] (the engine's closed forms)."""
        return _kernels.profile_states(np.ascontiguousarray(time_s, dtype=np.float64), *self.kernel_args())

    def angle_rad(self, time_s) -> np.ndarray:
        """Nominal angle Phi(t) [rad] at ``time_s`` [s]."""
        return self.states(time_s)[0]

    def speed_rpm(self, time_s) -> np.ndarray:
        """Nominal speed n(t) [rpm] at ``time_s`` [s]."""
        return self.states(time_s)[1] * 60.0 / (2.0 * math.pi)

    def time_at_angle_s(self, angle_rad) -> np.ndarray:
        """The first times t [s] at which Phi(t) reaches each of ``angle_rad`` [rad] (>= 0): Phi inverted.

        Phi never decreases (no negative speed), so each root is bracketed and found by
        :func:`scipy.optimize.brentq` to 1e-12 s.

        Raises
        ------
        ParameterError
            An angle the profile does not reach within the longest time it may describe (a speed
            that falls to 0 for good).
        """
        angles = np.atleast_1d(np.asarray(angle_rad, dtype=float))
        last = float(self.angle_rad(np.array([_MAX_S]))[0])
        if angles.size and float(angles.max()) > last:
            raise ParameterError(f"the {self.kind} speed profile {self.parameters} turns the pinion "
                                 f"{last / (2 * math.pi):.6g} revolutions in {_MAX_S:g} s, fewer than the "
                                 f"{float(angles.max()) / (2 * math.pi):.6g} a run needs (its speed falls to 0)")

        def short_of(t, target):
            return float(self.angle_rad(np.array([t]))[0]) - target

        return np.array([0.0 if a <= 0.0 else brentq(short_of, 0.0, _MAX_S, args=(a,), xtol=1e-12)
                         for a in angles])


def rad_per_s(speed_rpm):
    """Omega = 2 pi n / 60 [rad/s] of a speed n [rpm] (in the order of operations the engine always used)."""
    return 2.0 * math.pi * speed_rpm / 60.0


def _start_rpm(speed_rpm: float) -> float:
    """The run's ``speed_rpm`` = n(0) [rpm], checked: in (0, :data:`MAX_RPM`]."""
    return check_range("speed_rpm", speed_rpm, 0.0, MAX_RPM, low_open=True, unit="rpm")


def constant(speed_rpm: float) -> SpeedProfile:
    """n(t) = ``speed_rpm`` [rpm], in (0, :data:`MAX_RPM`]."""
    return SpeedProfile("constant", np.zeros(1), np.array([_start_rpm(speed_rpm)]), parameters={"kind": "constant"})


def as_profile(speed_rpm) -> SpeedProfile:
    """``speed_rpm`` if it is a :class:`SpeedProfile`, else the :func:`constant` profile of that speed [rpm]."""
    return speed_rpm if isinstance(speed_rpm, SpeedProfile) else constant(speed_rpm)


def ramp(start_rpm: float, end_rpm: float, start_s: float, ramp_s: float, prefix: str = "") -> SpeedProfile:
    """``start_rpm`` until ``start_s``, linearly to ``end_rpm`` [rpm] over ``ramp_s`` [s], then ``end_rpm``.

    ``prefix`` goes before the keys in messages (e.g. ``simulation.speed_profile.``).
    """
    n0 = _start_rpm(start_rpm)
    n1 = check_range(f"{prefix}end_rpm", end_rpm, 0.0, MAX_RPM, unit="rpm", reason="a speed is not negative")
    t0 = check_range(f"{prefix}start_s", start_s, 0.0, _MAX_S, unit="s")
    tr = check_range(f"{prefix}ramp_s", ramp_s, 0.0, _MAX_S, low_open=True, unit="s")
    times = np.array([0.0, t0, t0 + tr]) if t0 > 0.0 else np.array([0.0, tr])
    speeds = np.array([n0, n0, n1]) if t0 > 0.0 else np.array([n0, n1])
    return SpeedProfile("ramp", times, speeds, parameters={"kind": "ramp", "end_rpm": n1, "start_s": t0, "ramp_s": tr},
                        peak_name=f"{prefix}end_rpm" if n1 > n0 else "speed_rpm")


def sinusoidal(mean_rpm: float, amplitude_rpm: float, frequency_hz: float, prefix: str = "") -> SpeedProfile:
    """n(t) = ``mean_rpm`` + ``amplitude_rpm`` sin(2 pi ``frequency_hz`` t) [rpm]; the amplitude at most the mean."""
    n0 = _start_rpm(mean_rpm)
    dn = check_range(f"{prefix}amplitude_rpm", amplitude_rpm, 0.0, n0, unit="rpm",
                     reason=f"a larger one makes the speed negative (speed_rpm = {n0:g} rpm)")
    f = check_range(f"{prefix}frequency_hz", frequency_hz, 0.0, 1e4, low_open=True, unit="Hz")
    return SpeedProfile("sinusoidal", np.zeros(1), np.array([n0]), amplitude_rpm=dn, frequency_hz=f,
                        parameters={"kind": "sinusoidal", "amplitude_rpm": dn, "frequency_hz": f},
                        peak_name=f"speed_rpm + {prefix}amplitude_rpm")


def table(time_s, speed_rpm, name: str = "speed profile table") -> SpeedProfile:
    """A piecewise-linear n(t) through the rows (t_k [s], n_k [rpm]); t_0 = 0, times increasing, speeds >= 0."""
    t = np.asarray(time_s, dtype=float)
    n = np.asarray(speed_rpm, dtype=float)
    if t.ndim != 1 or t.shape != n.shape or t.size < 2:
        raise ParameterError(f"{name}: time_s and speed_rpm must be two columns of at least 2 rows")
    if not (np.all(np.isfinite(t)) and t[0] == 0.0 and np.all(np.diff(t) > 0.0) and t[-1] <= _MAX_S):
        raise ParameterError(f"{name}: time_s must start at 0 s and increase (finite, at most {_MAX_S:g} s), "
                             f"got {t[0]:g} .. {t[-1]:g} s")
    bad = np.flatnonzero(~((n >= 0.0) & (n <= MAX_RPM)))
    if bad.size:
        raise ParameterError(f"{name}: speed_rpm = {float(n[bad[0]])!r} rpm at time_s = {t[bad[0]]:g} s (row {bad[0]}) is "
                             f"outside the allowed range [0, {MAX_RPM:g}] rpm")
    if n[0] <= 0.0:
        raise ParameterError(f"{name}: speed_rpm at time_s = 0 is {float(n[0])!r} rpm: allowed range (0, {MAX_RPM:g}] rpm "
                             "(the run's start speed)")
    return SpeedProfile("table", t, n, parameters={"kind": "table"}, peak_name=f"{name}: the highest speed_rpm")


def read_table(path, name: str) -> SpeedProfile:
    """The :func:`table` profile of a CSV file with columns ``time_s`` [s] and ``speed_rpm`` [rpm]."""
    import pandas as pd

    if not Path(path).is_file():
        raise ParameterError(f"{name} = {str(path)!r}: no such file (a CSV with columns time_s, speed_rpm)")
    df = pd.read_csv(path)
    missing = {"time_s", "speed_rpm"} - set(df.columns)
    if missing:
        raise ParameterError(f"{name} = {str(path)!r} lacks the columns {sorted(missing)} (time_s [s], speed_rpm [rpm])")
    profile = table(df["time_s"].to_numpy(), df["speed_rpm"].to_numpy(), name=f"{name} = {str(path)!r}")
    return replace(profile, parameters={"kind": "table", "file": str(path)})


def from_config(section: dict[str, Any], speed_rpm: float, prefix: str = "simulation.speed_profile.") -> SpeedProfile:
    """The profile of a configuration's ``simulation.speed_profile`` section for a run at ``speed_rpm`` = n_0 [rpm].

    Raises
    ------
    ParameterError
        An unknown kind, a missing or out-of-range key of the kind (named with ``prefix``), or
        a table whose first speed is not ``speed_rpm``.
    """
    kind = section.get("kind", "constant")
    if kind not in KINDS:
        raise ParameterError(f"{prefix}kind = {kind!r}: allowed {', '.join(KINDS)}")

    def need(key):
        value = section.get(key)
        if value is None:
            raise ParameterError(f"{prefix}{key} is required with {prefix}kind = {kind}")
        return value

    if kind == "constant":
        return constant(speed_rpm)
    if kind == "ramp":
        return ramp(speed_rpm, need("end_rpm"), need("start_s"), need("ramp_s"), prefix)
    if kind == "sinusoidal":
        return sinusoidal(speed_rpm, need("amplitude_rpm"), need("frequency_hz"), prefix)
    n0 = _start_rpm(speed_rpm)
    profile = read_table(need("file"), f"{prefix}file")
    if profile.start_rpm != n0:
        raise ParameterError(f"{prefix}file starts at {profile.start_rpm:g} rpm, the run at speed_rpm = {n0:g} rpm: "
                             "speed_rpm is the profile's speed at t = 0")
    return profile
