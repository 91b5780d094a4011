"""The signal file of one simulation: its metadata and the driver that writes it.

`signal_metadata` holds the metadata keys of a signal file (operating point, sampling, step,
the full configuration); `write_simulation` simulates one operating point from the
configuration and writes it to Parquet (CLI ``gearlib simulate``).
"""

from __future__ import annotations

import pandas as pd

from gearlib.core.channels import DEFAULT_CHANNELS, DRIVE_CHANNELS, channel_unit
from gearlib.core.io import write_parquet
from gearlib.core.parameters import System, load_config, load_torque_Nm
from gearlib.core.seeds import load_seed
from gearlib.dynamics import load_torque, speed_profile
from gearlib.dynamics.simulate import check_drive_and_load, check_operating_point, simulate
from gearlib.physics.faults import FaultCase
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.sensors.path import sensor_config


def write_simulation(
    path,
    crack_depth_m: float,
    input_torque_Nm: float,
    speed_rpm: float,
    duration_s: float,
    fs_hz: float | None = None,
    config_path=None,
    progress: bool = True,
    *,
    fault: FaultCase | None = None,
):
    """Simulate one operating point from the configuration and write it to Parquet.

    Parameters
    ----------
    path : str or Path
        Output file (written atomically).
    crack_depth_m : float
        Crack depth q [m] (mesh stiffness from :func:`gearlib.physics.stiffness_table.stiffness_table_from_config`).
    input_torque_Nm, speed_rpm, duration_s : float
        T_p [N·m], pinion speed [rpm] (at t = 0 under the configuration's ``simulation.speed_profile``,
        :func:`gearlib.dynamics.speed_profile.from_config`), recorded duration after the transient [s].
    fs_hz : float, optional
        Output sampling rate [Hz]; default ``simulation.fs_hz`` of the configuration.
    config_path : str or Path, optional
        YAML laid over the defaults.
    progress : bool
        Show a progress bar.
    fault : FaultCase, optional
        A tooth fault besides the pitch crack (`gearlib.physics.faults`; ``crack_depth_m`` must
        then be 0): the mesh stiffness is :func:`gearlib.physics.faults.fault_stiffness_table`
        (through :func:`gearlib.physics.stiffness_table.stiffness_table_from_config`).

    Returns
    -------
    Path
        The written file. Its metadata hold the operating point, the step, the gear teeth, the
        full merged configuration, the fault (with one) and the gearlib version. With a random
        ``simulation.load_torque`` (seeded by :func:`gearlib.core.seeds.load_seed` of the run, specimen 0)
        or the drive's speed loop on, the drive's channels ``speed_rpm_actual`` and
        ``load_torque_Nm`` follow the default ones (a constant-load run with the ideal drive keeps its columns).
    """
    config = load_config(config_path)
    system = System.from_config(config)
    sim = config["simulation"]
    fs = float(sim["fs_hz"] if fs_hz is None else fs_hz)
    transient = float(sim["transient_s"])
    safety = float(sim["step_safety"])
    # the operating point and the speed profile are checked before the stiffness table is computed
    check_operating_point(input_torque_Nm, speed_rpm, duration_s, fs, transient, safety)
    profile = speed_profile.from_config(sim["speed_profile"], speed_rpm)
    loop_hz = config["drive"]["speed_loop_bandwidth_hz"]
    load = load_torque.from_config(sim["load_torque"], transient + duration_s,
                                   load_seed(config["seed"], crack_depth_m * 1e3, input_torque_Nm, speed_rpm))
    check_drive_and_load(load, loop_hz, fs, name="drive.speed_loop_bandwidth_hz")
    channels = DEFAULT_CHANNELS + (DRIVE_CHANNELS if not load.is_constant or loop_hz else ())
    table = stiffness_table_from_config(config, crack_depth_m, fault=fault)
    df = simulate(system, table["mesh_stiffness_N_per_m"].to_numpy(), input_torque_Nm, profile,
                  duration_s, fs, transient, channels=channels, step_safety=safety, progress=progress,
                  sensor=sensor_config(config), mesh_angle=sim["mesh_angle"], load=load,
                  speed_loop_bandwidth_hz=loop_hz)
    metadata = signal_metadata(df, system, config, crack_depth_m, input_torque_Nm, speed_rpm, fs, transient,
                               duration_s)
    if fault is not None:
        metadata.update(fault.to_dict())
    units = {c: channel_unit(c) for c in df.columns}
    return write_parquet(df, path, metadata=metadata, units=units)


def signal_metadata(df: pd.DataFrame, system: System, config: dict, crack_depth_m: float,
                    input_torque_Nm: float, speed_rpm: float, fs_hz: float, transient_s: float,
                    duration_s: float) -> dict:
    """The metadata of a signal file: operating point, sampling, step and the full configuration.

    Parameters
    ----------
    df : DataFrame
        :func:`gearlib.dynamics.simulate.simulate` output (its ``attrs`` give the step and the anti-alias frequency).
    system : System
        The parameters simulated (the gear teeth and the ratio come from it).
    config : dict
        The merged configuration, recorded whole.
    crack_depth_m, input_torque_Nm, speed_rpm, fs_hz, transient_s, duration_s : float
        q [m], T_p [N·m], pinion speed [rpm] (at t = 0 of a speed profile), sampling rate [Hz],
        discarded start [s] and recorded duration [s] of the run.
    """
    return {
        "crack_depth_m": float(crack_depth_m),
        "input_torque_Nm": float(input_torque_Nm),
        "load_torque_Nm": load_torque_Nm(float(input_torque_Nm), system.gears),
        "speed_rpm": float(speed_rpm),
        "fs_hz": float(fs_hz),
        "teeth_pinion": system.gears.teeth_pinion,
        "teeth_gear": system.gears.teeth_gear,
        "transient_s": float(transient_s),
        "duration_s": float(duration_s),
        "dt_s": df.attrs["dt_s"],
        "anti_alias_cutoff_hz": df.attrs["anti_alias_cutoff_hz"],
        "mesh_angle": df.attrs["mesh_angle"],
        "speed_profile": df.attrs["speed_profile"],
        "channels": list(df.columns[1:]),
        "stiffness_method": config["stiffness"]["method"],
        "config": config,
    }
