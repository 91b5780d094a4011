"""Speed profiles as operating points of the dataset grid (``grid.profiles``): what a profile run records.

A **profile point** is an operating point whose speed follows a profile n(t)
(:mod:`gearlib.dynamics.speed_profile`) in place of one of ``grid.speed_rpm``: a named mapping of
``grid.profiles`` (``kind`` ramp or sinusoidal, ``speed_rpm`` = n(0) and the kind's keys), run at
each torque of ``grid.profile_torques_Nm``, every crack depth, fault case and specimen. Its runs
carry the point's name (``profile``) in their ids, files and tables; their random draws come from
streams of their own (:func:`gearlib.core.seeds.profile_key`).

Timing of a profile run (time t from the start of the integration, as in the profile):

* The transient ends at the first instant t_0 >= ``simulation.transient_s`` at which the nominal
  angle Phi(t_0) is a whole number of revolutions (:func:`transient_end_s`), so the record starts at
  pinion angle 0 as a constant-speed run's does; at constant speed that is the transient rounded up
  to whole revolutions (:func:`gearlib.dynamics.variation.whole_revolutions_s`). A ramp may start
  inside the transient: Phi is inverted wherever the ramp lies.
* The record holds ``features.record_revolutions`` whole nominal revolutions after t_0, one more
  and the tacho margins (:func:`gearlib.signals.windows.profile_record_s`): its windows run from
  pulse to pulse, the tacho's or the ideal encoder's (:func:`revolution_times_s`), skipping the pulse
  at the record's first sample, as a constant-speed run's tacho windows do.
* It is integrated in full: the repeat of the period (:mod:`gearlib.dynamics.record`) holds at
  constant speed only.

A point may carry a load torque of its own (``load_torque``, :mod:`gearlib.dynamics.load_torque`): a
random one is drawn for each run from the run's load stream and needs the drive's speed loop
(``drive.speed_loop_bandwidth_hz`` > 0), which then holds every run of the grid to its speed. Its
runs record the speed and load channels (:data:`gearlib.core.channels.DRIVE_CHANNELS`), as every
profile run does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gearlib.core.parameters import ParameterError
from gearlib.dynamics import drive, load_torque
from gearlib.dynamics.speed_profile import SpeedProfile, from_config

#: The ``profile`` of a constant-speed run (a point of ``grid.speed_rpm``).
CONSTANT = "constant"
#: The kinds a profile point may have (a table's CSV file is no tracked input of the workflow yet).
POINT_KINDS = ("ramp", "sinusoidal")
_CHECK_SPAN_S = 60.0  # span [s] a point's load section is checked on before any run (a minute's record)


@dataclass(frozen=True)
class ProfilePoint:
    """One named profile point of ``grid.profiles``.

    Attributes
    ----------
    name : str
        The point's name (``ramp``): its runs' ``profile``.
    parameters : dict
        Its mapping as configured: ``kind``, ``speed_rpm`` = n(0) [rpm] and the kind's keys in their
        units (:func:`gearlib.dynamics.speed_profile.from_config`).
    """

    name: str
    parameters: dict[str, Any] = field(default_factory=dict)

    @property
    def prefix(self) -> str:
        """The point's key path in messages: ``grid.profiles.<name>.``."""
        return f"grid.profiles.{self.name}."

    @property
    def speed_rpm(self) -> float:
        """n(0) [rpm]: the runs' ``speed_rpm``."""
        return float(self.parameters["speed_rpm"])

    def speed_profile(self) -> SpeedProfile:
        """The point's n(t), checked (ParameterError names ``grid.profiles.<name>.<key>``, its range and unit)."""
        kind = self.parameters.get("kind")
        if kind not in POINT_KINDS:
            raise ParameterError(f"{self.prefix}kind = {kind!r}: allowed {', '.join(POINT_KINDS)} (a constant speed "
                                 "is a value of grid.speed_rpm)")
        if self.parameters.get("speed_rpm") is None:
            raise ParameterError(f"{self.prefix}speed_rpm is required: n(0) [rpm]")
        return from_config(self.parameters, self.speed_rpm, prefix=self.prefix)

    def load(self, span_s: float, seed: np.random.SeedSequence) -> load_torque.LoadTorque:
        """The point's load fluctuation for a run of ``span_s`` [s] (transient and record) from the run's load
        stream ``seed`` (:func:`gearlib.core.seeds.load_seed`); constant without a ``load_torque`` section."""
        return load_torque.from_config(self.parameters.get("load_torque") or {}, span_s, seed,
                                       prefix=f"{self.prefix}load_torque.")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``{"name", "parameters"}`` (workflow params, run metadata)."""
        return {"name": self.name, "parameters": dict(self.parameters)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "ProfilePoint":
        """The point of :meth:`to_dict`."""
        return cls(str(data["name"]), dict(data["parameters"]))


def profile_points(config: dict[str, Any]) -> tuple[ProfilePoint, ...]:
    """The profile points of ``grid.profiles`` that run, each checked before any work.

    None if ``grid.profiles`` is absent or empty or ``grid.profile_torques_Nm`` is empty (the switch a
    configuration laid over the defaults turns them off with, as mappings merge); a point set to
    ``null`` is dropped (how such a file removes one).

    Raises
    ------
    ParameterError
        A point's bad kind or value (:meth:`ProfilePoint.speed_profile`), or the name ``constant``.
    """
    grid = config["grid"]
    points = tuple(ProfilePoint(str(name), dict(section))
                   for name, section in (grid.get("profiles") or {}).items() if section is not None)
    for point in points:
        if point.name == CONSTANT:
            raise ParameterError(f"grid.profiles.{CONSTANT}: the name is that of the constant-speed points; "
                                 "choose another")
        point.speed_profile()
        # the keys and ranges of the load now, on a span of the longest record; each run's realised process
        # is checked when it is drawn (its lowest value, gearlib.dynamics.load_torque.random)
        if not point.load(_CHECK_SPAN_S, np.random.SeedSequence(0)).is_constant \
                and config["drive"]["speed_loop_bandwidth_hz"] == 0.0:
            raise ParameterError(f"drive.speed_loop_bandwidth_hz = 0.0 Hz with a load torque that fluctuates "
                                 f"({point.prefix}load_torque.kind = random): allowed range (0, {drive.MAX_BANDWIDTH_HZ:g}] Hz; the "
                                 "ideal drive has no feedback, so the speed would drift")
    return points if grid.get("profile_torques_Nm") else ()


def transient_end_s(profile: SpeedProfile, transient_s: float) -> float:
    """The first t [s] >= ``transient_s`` at which Phi(t) is a whole number of pinion revolutions."""
    turns = float(profile.angle_rad(np.array([transient_s]))[0]) / (2.0 * math.pi)
    return float(profile.time_at_angle_s(2.0 * math.pi * math.ceil(turns - 1e-9))[0])


def revolution_times_s(profile: SpeedProfile, start_s: float, stop_s: float) -> np.ndarray:
    """The instants t [s] in [``start_s``, ``stop_s``] at which Phi(t) passes 2 pi k: the pulses of an
    ideal once-per-revolution encoder on the pinion's nominal angle (what the exact revolution
    boundaries of a constant speed are)."""
    first, last = profile.angle_rad(np.array([start_s, stop_s])) / (2.0 * math.pi)
    turns = np.arange(math.ceil(first - 1e-9), math.floor(last + 1e-9) + 1)
    return profile.time_at_angle_s(2.0 * math.pi * turns)

