"""Seeds and random streams: every random draw of gearlib comes from one of these.

A specimen's draws come from a :class:`numpy.random.SeedSequence` of the configuration's
``seed``, the tag :data:`SPECIMEN_STREAM`, the specimen index and the part drawn
(:func:`specimen_seed`); a run's from ``seed``, a stream tag, the grid point's values (in µm,
mN·m and mrpm, not its position in the grid, so adding a grid value leaves the other runs' draws
unchanged) and the specimen index (:func:`run_seed`); a run with a tooth fault of the ``faults`` section
adds its case (:func:`case_key`), a run at a profile point of ``grid.profiles`` its profile
(:func:`profile_key`). No seed depends on the dataset variant.
"""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from gearlib.core.parameters import ParameterError, check_integer

NOISE_STREAM = 2
"""Spawn-key tag of the sensor noise draws (:func:`noise_rng`)."""
SPECIMEN_STREAM = 3
"""Spawn-key tag of a specimen's draws (:func:`specimen_seed`)."""
TORQUE_STREAM = 4
"""Spawn-key tag of a run's torque draw."""
LOAD_STREAM = 5
"""Spawn-key tag of a run's load-torque process (:func:`load_seed`)."""
BASELINE_KEY = 1
"""Extra seed-key element of a baseline run's draws (torque, sensor noise): a baseline record is
a run of its own, recorded before the monitored history, not a copy of the q = 0 run."""
CASE_KEY = 2
"""Extra seed-key element of a run with a tooth fault of the ``faults`` section (:func:`case_key`), before
the case's own: its crack depth is 0, and its draws must not repeat those of the healthy run."""
PROFILE_KEY = 3
"""Extra seed-key element of a run at a profile point of ``grid.profiles`` (:func:`profile_key`), before the
point's own: its ``speed_rpm`` is the profile's n(0), which may be a constant point's speed."""
SHAFT_PART, ERRORS_PART = 0, 1
"""The parts of a specimen drawn from separate streams: shaft/bearing scatter, gear errors (so a
variant's error model, however many numbers it draws, leaves the scatter unchanged)."""


def grid_key(crack_depth_mm: float, input_torque_Nm: float, speed_rpm: float) -> tuple[int, int, int]:
    """Integer identity of a grid point: crack depth [µm], input torque [mN·m], speed [mrpm]."""
    return (round(crack_depth_mm * 1000), round(input_torque_Nm * 1000), round(speed_rpm * 1000))


def case_key(case: str | None) -> tuple[int, ...]:
    """Extra seed-key elements of a run's fault case (a :class:`gearlib.physics.faults.FaultCase` name,
    ``tip_chip_0.6mm``): none for the healthy and pitch-crack runs, whose draws stay those of their grid point."""
    return () if case is None else (CASE_KEY, zlib.crc32(case.encode()))


def profile_key(profile: str | None) -> tuple[int, ...]:
    """Extra seed-key elements of a run's profile point (its ``grid.profiles`` name, ``ramp``): none for a
    constant-speed run (``None``), whose draws stay those of its grid point."""
    return () if profile is None else (PROFILE_KEY, zlib.crc32(profile.encode()))


def run_seed(
    seed: int,
    stream: int,
    crack_depth_mm: float,
    input_torque_Nm: float,
    speed_rpm: float,
    specimen: int,
    *extra: int,
) -> np.random.SeedSequence:
    """Seed sequence of one run's random stream.

    Parameters
    ----------
    seed : int
        Root seed of the configuration (``seed``).
    stream : int
        :data:`TORQUE_STREAM`, :data:`NOISE_STREAM` or :data:`LOAD_STREAM`.
    crack_depth_mm, input_torque_Nm, speed_rpm : float
        Grid point: crack depth q [mm], input torque T_p [N·m], pinion speed [rpm].
    specimen : int
        Specimen index (0, 1, ...).
    *extra : int
        Further non-negative integers that separate sub-streams (channel, noise level).

    Returns
    -------
    numpy.random.SeedSequence
    """
    key = (stream, *grid_key(crack_depth_mm, input_torque_Nm, speed_rpm), int(specimen), *extra)
    if min(key) < 0:
        raise ParameterError(f"seed key {key} must be non-negative (negative grid value or specimen)")
    return np.random.SeedSequence(int(seed), spawn_key=key)


def load_seed(seed: int, crack_depth_mm: float, input_torque_Nm: float, speed_rpm: float,
              specimen: int = 0) -> np.random.SeedSequence:
    """Seed sequence of one run's random load torque (:mod:`gearlib.dynamics.load_torque`).

    :func:`run_seed` of :data:`LOAD_STREAM` at the grid point, with |T_p| in the key and its sign
    as an extra element (the command line simulates back-side contact, T_p < 0, too).
    """
    return run_seed(seed, LOAD_STREAM, crack_depth_mm, abs(input_torque_Nm), speed_rpm, specimen,
                    int(input_torque_Nm < 0))


def specimen_seed(seed: int, specimen: int, part: int) -> np.random.SeedSequence:
    """Seed sequence of one part (:data:`SHAFT_PART`, :data:`ERRORS_PART`) of a specimen's draws.

    It depends on the root ``seed`` and the specimen index only: not on the grid point, the run
    or the variant.
    """
    specimen = check_integer("specimen", specimen, 0)
    return np.random.SeedSequence(int(seed), spawn_key=(SPECIMEN_STREAM, specimen, int(part)))


def noise_rng(seed: int, run: dict[str, Any], channel: str, level_value: float) -> np.random.Generator:
    """The random generator of one run's, channel's and noise level's sensor noise (a baseline
    record's own, :data:`BASELINE_KEY`; a fault case's own, :func:`case_key` of ``run["case"]``; a
    profile point's own, :func:`profile_key` of ``run["profile"]``)."""
    return np.random.default_rng(run_seed(
        seed, NOISE_STREAM, run["crack_depth_mm"], run["input_torque_Nm"], run["speed_rpm"],
        run["specimen"], zlib.crc32(channel.encode()), zlib.crc32(repr(float(level_value)).encode()),
        *((BASELINE_KEY,) if run.get("baseline") else ()), *case_key(run.get("case")),
        *profile_key(run.get("profile")),
    ))
