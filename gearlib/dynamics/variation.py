"""Physical differences between the runs: specimens (manufactured gear pairs) and their loads.

Two gearboxes built to one drawing never vibrate alike: their teeth carry different errors,
their bearings and shafts scatter around the nominal stiffness and damping, and the load is never
exactly the nominal torque. A **specimen** is one manufactured gear pair: its errors and its
shaft/bearing scatter are drawn once, from the configuration's ``seed`` and the specimen index
only, so the same specimen runs at every crack depth, torque and speed (the crack grid is a
growth history on each specimen) and in every dataset variant (only the variant's ``errors``
section changes what its errors are). The torque scatter is drawn per run.

What a specimen draws (amplitudes in the ``specimens`` section and the variant's ``errors``):

* **Gear errors** (``errors`` of the variant, :mod:`gearlib.physics.gear_errors`): model ``ideal``, a
  profile offset ``e_j`` [m] per pinion tooth, independent normal with standard deviation
  ``tooth_error_std_m``, made zero-mean over the teeth (a common offset is a rigid rotation with
  no dynamic effect), and a perfect gear; model ``iso1328``, the pitch, profile slope and form
  deviations of every tooth of both gears and the runout of both, at an ISO 1328-1 flank
  tolerance class. While several pairs are in contact, the pairs act as parallel springs, so the
  displacement excitation along the line of action is the stiffness-weighted mean
  ``e = sum_p k_p e_p / sum_p k_p`` of the pairs in contact (``static_error_m`` of
  :func:`gearlib.dynamics.simulate.simulate`), over the period of the tooth pairings.
* **Shaft and bearing scatter**: every stiffness of both shaft lines (bending, torsional,
  bearing) is multiplied by ``exp(s_k z)`` and every damping by ``exp(s_c z)`` with z standard
  normal, ``s_k = stiffness_scatter_rel`` and ``s_c = damping_scatter_rel`` (log-normal, median
  1, always positive). The mesh stiffness and the disks are left nominal.

And each run: the **input torque** ``T_p exp(s_T z)`` with ``s_T = torque_scatter_rel``; the load
torque stays balanced, T_e = T_p z2 / z1, with the drawn T_p.

How large? Tooth errors excite exactly what a crack excites: a pattern that repeats once per
pinion revolution. In this model the pitch-circle crack is a small change (SEED_NOTES): at
40 N·m and 1000 rpm the rms change of the pinion acceleration ``acc_y2`` from the healthy
response is about 0.19, 0.51, 1.0, 1.7 and 2.8 m/s² for q = 0.3, 0.5, 0.7, 0.9, 1.1 mm, on a
response of 527 m/s² rms, while tooth errors change it by about 270 m/s² per µm of
``tooth_error_std_m`` (linear), and the shaft/bearing scatter of the defaults by about 28 m/s²
(which moves resonances but adds no once-per-revolution pattern). (Measured by simulating the
healthy and cracked tables with and without one draw, 0.3 s after a 0.12 s transient.) The
idealised variant's ``tooth_error_std_m`` = 10 nm is therefore far below real errors: chosen
so that run-to-run differences at shaft orders are of the order of the deepest crack's
signature. Real gears (the realistic variant, ISO 1328-1 class 5, :mod:`gearlib.physics.gear_errors`)
hide every crack of this model between specimens: over one hunting period at 40 N·m and
1000 rpm, two healthy specimens' ``acc_y2`` differ by 229 m/s² rms (224 m/s² of it off the mesh
orders), while q = 0.3..1.1 mm on one specimen at equal torque changes it by 0.15..2.1 m/s²
(idealised: 35 and 0.12..1.6 m/s²). Against its own healthy record a specimen's errors cancel,
but the torque drawn per run (2 %) changes the mesh-order response by more than the crack:
3.4..22 m/s² rms between a specimen's healthy and cracked runs, in both variants.

Every specimen, specimen 0 included, is a random draw: none is the nominal machine, so the
specimens are exchangeable and any of them can serve as a test fold.

Seeds: a specimen's draws come from a :class:`numpy.random.SeedSequence` of ``seed``, the tag
:data:`SPECIMEN_STREAM`, the specimen index and the part drawn (:func:`specimen_seed`); a run's
from ``seed``, a stream tag, the grid point's values (in µm, mN·m and mrpm, not its position in
the grid, so adding a grid value leaves the other runs' draws unchanged) and the specimen index
(:func:`run_seed`). No seed depends on the variant: the variants of one specimen share its
scatter, their runs' torques and their sensor noise draws.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearlib.core.parameters import GearPair, ParameterError, Shaft, System, check_range
from gearlib.core.channels import DEFAULT_CHANNELS, DRIVE_CHANNELS
from gearlib.core.seeds import (BASELINE_KEY, ERRORS_PART, LOAD_STREAM, SHAFT_PART, TORQUE_STREAM, case_key, profile_key,
                                run_seed, specimen_seed)
from gearlib.dynamics.profile_points import ProfilePoint, transient_end_s
from gearlib.dynamics.record import simulate_record
from gearlib.dynamics.signal_file import signal_metadata
from gearlib.dynamics.simulate import simulate
from gearlib.physics.faults import HEALTHY, FaultCase, run_fault
from gearlib.physics.gear_errors import PairErrors, draw_errors, mesh_excitation
from gearlib.sensors.path import sensor_config


@dataclass(frozen=True)
class Specimen:
    """One manufactured gear pair: its gear errors and shaft/bearing scatter.

    Attributes
    ----------
    index : int
        The specimen index.
    errors : gearlib.physics.gear_errors.PairErrors
        The errors of both gears' teeth (pinion tooth 0 carries the crack).
    stiffness_factors : dict
        Multiplier of each stiffness field of ``pinion_shaft`` and ``gear_shaft`` [-], keyed
        ``"<shaft>.<field>"``.
    damping_factors : dict
        Multiplier of each damping field, keyed the same way [-].
    """

    index: int
    errors: PairErrors
    stiffness_factors: dict[str, float]
    damping_factors: dict[str, float]

    def summary(self, gears: GearPair) -> dict[str, Any]:
        """JSON-ready description (for file metadata and the dataset's run table)."""
        return {
            "specimen": self.index,
            "errors": self.errors.summary(gears),
            "stiffness_factors": dict(self.stiffness_factors),
            "damping_factors": dict(self.damping_factors),
        }


_SHAFTS = ("pinion_shaft", "gear_shaft")


def draw_shaft_factors(seed_sequence: np.random.SeedSequence, stiffness_scatter_rel: float,
                       damping_scatter_rel: float) -> tuple[dict[str, float], dict[str, float]]:
    """Draw the stiffness and damping factors [-] of both shaft lines (log-normal, median 1).

    Parameters
    ----------
    seed_sequence : numpy.random.SeedSequence
        From :func:`specimen_seed` with :data:`SHAFT_PART`.
    stiffness_scatter_rel, damping_scatter_rel : float
        Log-normal sigma of the stiffness and damping factors [-].

    Returns
    -------
    stiffness, damping : dict
        Keyed ``"<shaft>.<field>"``.
    """
    for name, value in (("stiffness_scatter_rel", stiffness_scatter_rel),
                        ("damping_scatter_rel", damping_scatter_rel)):
        check_range(name, value, 0.0, 0.5)
    rng = np.random.default_rng(seed_sequence)
    stiffness, damping = {}, {}
    # Draw in a fixed field order so a given seed always maps to the same factors.
    for shaft in _SHAFTS:
        for field in dataclasses.fields(Shaft):
            key = f"{shaft}.{field.name}"
            if "stiffness" in field.name:
                stiffness[key] = float(math.exp(stiffness_scatter_rel * rng.standard_normal()))
            else:
                damping[key] = float(math.exp(damping_scatter_rel * rng.standard_normal()))
    return stiffness, damping


def specimen_of(config: dict[str, Any], specimen: int) -> Specimen:
    """Specimen ``specimen`` of a variant's configuration (``seed``, ``specimens``, ``errors``).

    Parameters
    ----------
    config : dict
        A variant's configuration (:func:`gearlib.core.variants.variant_config`).
    specimen : int
        Specimen index.

    Returns
    -------
    Specimen

    Raises
    ------
    ParameterError
        If the configuration has no ``errors`` section (a configuration without a variant laid
        over it) or names an unknown errors model.
    """
    s = config["specimens"]
    errors = config.get("errors")
    if errors is None:
        raise ParameterError("the configuration has no errors section: lay a variant over it "
                             "(gearlib.core.variants.variant_config)")
    stiffness, damping = draw_shaft_factors(specimen_seed(config["seed"], specimen, SHAFT_PART),
                                            s["stiffness_scatter_rel"], s["damping_scatter_rel"])
    drawn = draw_errors(specimen_seed(config["seed"], specimen, ERRORS_PART), errors, GearPair.from_config(config))
    return Specimen(int(specimen), drawn, stiffness, damping)


def torque_factor(config: dict[str, Any], crack_depth_mm: float, input_torque_Nm: float, speed_rpm: float,
                  specimen: int, baseline: bool = False, case: str | None = None, profile: str | None = None) -> float:
    """Multiplier [-] of the nominal input torque of one run: ``exp(s_T z)``, z standard normal
    (a ``baseline`` run draws its own, :data:`BASELINE_KEY`; a run of fault ``case``, a
    :class:`gearlib.physics.faults.FaultCase` name, its own, :func:`gearlib.core.seeds.case_key`; a run at
    the profile point named ``profile`` its own, :func:`gearlib.core.seeds.profile_key`)."""
    s_T = check_range("torque_scatter_rel", config["specimens"]["torque_scatter_rel"], 0.0, 0.2)
    rng = np.random.default_rng(run_seed(config["seed"], TORQUE_STREAM, crack_depth_mm, input_torque_Nm,
                                         speed_rpm, specimen, *((BASELINE_KEY,) if baseline else ()),
                                         *case_key(case), *profile_key(profile)))
    return float(math.exp(s_T * rng.standard_normal()))


def varied_system(system: System, specimen: Specimen) -> System:
    """The nominal ``system`` with the specimen's shaft and bearing factors applied."""
    factors = {**specimen.stiffness_factors, **specimen.damping_factors}
    shafts = {}
    for shaft in _SHAFTS:
        nominal = getattr(system, shaft)
        shafts[shaft] = dataclasses.replace(
            nominal,
            **{f.name: getattr(nominal, f.name) * factors[f"{shaft}.{f.name}"] for f in dataclasses.fields(Shaft)},
        )
    return dataclasses.replace(system, **shafts)


def whole_revolutions_s(duration_s: float, speed_rpm: float) -> float:
    """``duration_s`` [s] rounded up to whole pinion revolutions at ``speed_rpm`` [rpm]."""
    period = 60.0 / speed_rpm
    return math.ceil(duration_s / period - 1e-9) * period


def simulate_specimen(
    config: dict[str, Any],
    stiffness_table,
    crack_depth_mm: float,
    input_torque_Nm: float,
    speed_rpm: float,
    specimen: int,
    duration_s: float,
    baseline: bool = False,
    integrate_s: float | None = None,
    profile: ProfilePoint | None = None,
    fault: FaultCase | None = None,
):
    """Simulate one run: a specimen at a grid point, with its drawn torque.

    Parameters
    ----------
    config : dict
        A variant's configuration (:func:`gearlib.core.variants.variant_config`): the physics
        sections, ``seed``, ``specimens``, ``errors`` and ``variant``.
    stiffness_table : pandas.DataFrame
        Mesh stiffness over one pinion revolution for this crack depth.
    crack_depth_mm, input_torque_Nm, speed_rpm : float
        The grid point: crack depth q [mm], nominal input torque T_p [N·m], speed [rpm].
    specimen : int
        Specimen index.
    duration_s : float
        Recorded duration after the transient [s].
    baseline : bool
        A baseline record (healthy, ``crack_depth_mm`` 0) of the specimen at this operating point:
        its own torque draw, and ``baseline: true`` in the run's metadata.
    integrate_s : float, optional
        Integrate at least this [s] and repeat the response's period up to ``duration_s`` where
        that is exact (:func:`gearlib.dynamics.record.simulate_record`, to
        ``simulation.periodic_rtol``): the signals then hold the integrated part, and the
        metadata's ``record`` says how :func:`gearlib.dynamics.record.full_record` extends it.
        Default: integrate ``duration_s`` in full.
    profile : ProfilePoint, optional
        The run's profile point of ``grid.profiles`` (:mod:`gearlib.dynamics.profile_points`): the drive
        follows its n(t) from n(0) = ``speed_rpm`` (which must be the point's), the transient ends at
        the first whole revolution of the nominal angle after ``simulation.transient_s``
        (:func:`gearlib.dynamics.profile_points.transient_end_s`), the record is integrated in full
        (``integrate_s`` is not used), and the run has torque and noise draws of its own
        (:func:`gearlib.core.seeds.profile_key`).
    fault : FaultCase, optional
        The run's tooth fault of the ``faults`` section (``crack_depth_mm`` must then be 0, and
        ``stiffness_table`` is the case's, :func:`gearlib.physics.faults.fault_stiffness_table`): its
        own torque and noise draws (:func:`gearlib.core.seeds.case_key`).

    Returns
    -------
    signals : pandas.DataFrame
        :func:`gearlib.dynamics.simulate.simulate` output.
    metadata : dict
        The signal-file metadata keys of the contract, the run (variant, grid point, specimen,
        its ``fault``, ``severity`` and ``severity_unit``, :func:`gearlib.physics.faults.run_fault`;
        for a fault case also its ``case`` name and ``fault_parameters``; at a profile point its
        ``profile`` name and ``profile_parameters``) and the drawn variation
        (the specimen's draws and the run's torque factor).

    Notes
    -----
    The configured transient is rounded up to whole pinion revolutions, so that the record
    starts at pinion angle 0 (tooth 0, the cracked tooth, entering contact).

    Raises
    ------
    ParameterError
        A ``simulation.speed_profile`` other than constant (a profile is a point of ``grid.profiles``), a
        bad profile point, a ``speed_rpm`` that is not its n(0), a ``simulation.load_torque`` other than
        constant, or the drive's speed loop on (before any work).
    gearlib.dynamics.simulate.SimulationDiverged
        If the integration blows up.
    """
    sim = config["simulation"]
    if sim["speed_profile"]["kind"] != "constant":
        raise ParameterError(f"simulation.speed_profile.kind = {sim['speed_profile']['kind']!r}: a dataset run's speed "
                             "is a point of grid.speed_rpm or a profile point of grid.profiles; allowed: constant")
    if sim["load_torque"]["kind"] != "constant":
        raise ParameterError(f"simulation.load_torque.kind = {sim['load_torque']['kind']!r}: a dataset run's load is "
                             "constant or that of its profile point (grid.profiles.<name>.load_torque); allowed: constant")
    speed = profile.speed_profile() if profile is not None else speed_rpm
    if profile is not None and profile.speed_rpm != speed_rpm:
        raise ParameterError(f"speed_rpm = {speed_rpm!r} rpm: a run at profile point {profile.name!r} starts at its "
                             f"{profile.prefix}speed_rpm = {profile.speed_rpm!r} rpm")
    faulted = run_fault(crack_depth_mm, fault)
    if baseline and faulted["fault"] != HEALTHY:
        raise ParameterError(f"a baseline record is healthy: it has crack_depth_mm = {crack_depth_mm!r} and fault "
                             f"{faulted['fault']}")
    drawn = specimen_of(config, specimen)
    case = {"case": fault.name, "fault_parameters": dict(fault.parameters)} if fault is not None else {}
    at_point = {"profile": profile.name, "profile_parameters": dict(profile.parameters)} if profile is not None else {}
    factor = torque_factor(config, crack_depth_mm, input_torque_Nm, speed_rpm, specimen, baseline, case.get("case"),
                           at_point.get("profile"))
    system = varied_system(System.from_config(config), drawn)
    excitation = mesh_excitation(drawn.errors, stiffness_table, system.gears)
    torque = input_torque_Nm * factor
    transient = (whole_revolutions_s(sim["transient_s"], speed_rpm) if profile is None
                 else transient_end_s(speed, sim["transient_s"]))
    # a profile run records the speed and load channels too, and its point's load (from its own stream)
    load = None if profile is None else profile.load(
        transient + duration_s, run_seed(config["seed"], LOAD_STREAM, crack_depth_mm, input_torque_Nm, speed_rpm,
                                         specimen, *((BASELINE_KEY,) if baseline else ()), *case_key(case.get("case")),
                                         *profile_key(profile.name)))
    channels = DEFAULT_CHANNELS + (DRIVE_CHANNELS if profile is not None else ())

    def integrated(length_s: float):
        return simulate(system, excitation.stiffness_N_per_m, input_torque_Nm=torque, speed_rpm=speed,
                        duration_s=length_s, fs_hz=sim["fs_hz"], transient_s=transient, channels=channels,
                        step_safety=sim["step_safety"], static_error_m=excitation.static_error_m,
                        table_revolutions=excitation.revolutions, sensor=sensor_config(config),
                        mesh_angle=sim["mesh_angle"], load=load,
                        speed_loop_bandwidth_hz=config["drive"]["speed_loop_bandwidth_hz"])

    if profile is not None:  # the period's repeat holds at constant speed only
        signals = integrated(duration_s)
        record = {"record": {"method": "full", "record_samples": len(signals), "period_samples": 0,
                             "periodic_rtol": sim["periodic_rtol"], "reason": f"the speed profile {profile.name}"}}
    elif integrate_s is None:
        signals, record = integrated(duration_s), {}
    else:
        signals, record = simulate_record(integrated, excitation.revolutions, speed_rpm, sim["fs_hz"], duration_s,
                                          integrate_s, sim["periodic_rtol"])
        record = {"record": record}
    metadata = {
        **signal_metadata(signals, system, config, crack_depth_mm * 1e-3, torque, speed_rpm, sim["fs_hz"],
                          transient, duration_s),
        "run": {"variant": config["variant"], "crack_depth_mm": crack_depth_mm, **faulted, **case,
                "input_torque_Nm": input_torque_Nm, "speed_rpm": speed_rpm, **at_point, "specimen": int(specimen),
                "fs_hz": sim["fs_hz"], **({"baseline": True} if baseline else {})},
        "variation": {**drawn.summary(system.gears), "torque_factor": factor,
                      "static_error_rms_m": float(np.std(excitation.static_error_m))},
        **record,
    }
    return signals, metadata


def simulate_runs(config: dict[str, Any], stiffness_table, runs, threads: int = 1, fault: FaultCase | None = None):
    """Simulate several runs sharing one stiffness table, ``threads`` at a time.

    The batch engine of the workflow: each run is exactly :func:`simulate_specimen` (so the
    results are bit-identical to running them one by one), and the runs integrate in parallel
    threads, as the RK4 kernel releases the GIL.

    Parameters
    ----------
    config : dict
        As for :func:`simulate_specimen`.
    stiffness_table : pandas.DataFrame
        Mesh stiffness over one pinion revolution, shared by every run (one crack depth).
    runs : iterable of tuple
        ``(crack_depth_mm, input_torque_Nm, speed_rpm, specimen, duration_s)`` of each run, and
        optionally ``baseline``, ``integrate_s`` and ``profile`` (:func:`simulate_specimen`).
    threads : int
        Runs integrated at once (1: one after the other, in this thread).
    fault : FaultCase, optional
        The tooth fault every run carries (``stiffness_table`` is its table; :func:`simulate_specimen`).

    Yields
    ------
    (signals, metadata)
        Of each run, in the order of ``runs``.

    Raises
    ------
    gearlib.dynamics.simulate.SimulationDiverged
        If a run blows up (when its result is reached).
    """
    threads = int(check_range("threads", threads, 1, 1024))
    runs = list(runs)
    if threads == 1:
        for run in runs:
            yield simulate_specimen(config, stiffness_table, *run, fault=fault)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(threads) as pool:
        yield from pool.map(lambda run: simulate_specimen(config, stiffness_table, *run, fault=fault), runs)
