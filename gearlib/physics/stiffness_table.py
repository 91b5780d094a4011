"""The stiffness table of a crack depth: one revolution of mesh stiffness from a configuration, and its Parquet file.

`stiffness_table_from_config` runs `gearlib.physics.mesh_stiffness.mesh_stiffness_revolution`
with every setting taken from a configuration; with ``stiffness.method: fem`` the cracked pair is
the healthy potential-energy pair plus the finite-element added compliance of
`gearlib.physics.fem.crack` (`stiffness_method`). `write_stiffness_table` writes the table
(CLI ``gearlib stiffness``).
"""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path
from typing import Any

import pandas as pd

from gearlib.core.io import write_parquet
from gearlib.core.parameters import GearPair, ParameterError, check_range, load_config
from gearlib.physics.crack import pitch_crack
from gearlib.physics.faults import FaultCase, check_one_fault, fault_stiffness_table
from gearlib.physics.fem.crack import added_compliance_from_config, added_compliance_interpolant
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import StiffnessModel, mean_mesh_stiffness_N_per_m, mesh_stiffness_revolution


STIFFNESS_UNITS = {
    "pinion_angle_rad": "rad",
    "mesh_stiffness_N_per_m": "N/m",
    "pair_1_N_per_m": "N/m",
    "pair_2_N_per_m": "N/m",
    "cracked_tooth_in_contact": "1",
}


STIFFNESS_METHODS = ("pem", "fem")


def stiffness_method(config: dict[str, Any]) -> str:
    """The configured crack model, ``stiffness.method`` (``"pem"`` or ``"fem"``)."""
    method = config["stiffness"]["method"]
    if method not in STIFFNESS_METHODS:
        raise ParameterError(f"stiffness.method = {method!r} must be one of {STIFFNESS_METHODS}")
    return method


def crack_model_name(config: dict[str, Any]) -> str:
    """The crack model of a configuration as one name: ``pem`` (the potential energy method), or
    the finite-element crack (``stiffness.method: fem``) with its crack-face friction,
    ``fem_mu<mu>`` or ``fem_stuck`` (`gearlib.physics.fem.settings`)."""
    if stiffness_method(config) == "pem":
        return "pem"
    mu = config["fem"]["crack_face_friction"]
    return "fem_stuck" if mu == "stuck" else f"fem_mu{float(mu):g}"


def crack_model_config(config: dict[str, Any], name: str) -> dict[str, Any]:
    """``config`` with the crack model ``name`` (:func:`crack_model_name`) set: ``stiffness.method``
    and, for a finite-element model, ``fem.crack_face_friction``."""
    if name == "pem":
        return {**config, "stiffness": {**config["stiffness"], "method": "pem"}}
    if name == "fem_stuck":
        friction: float | str = "stuck"
    elif name.startswith("fem_mu"):
        try:
            friction = float(name[len("fem_mu"):])
        except ValueError:
            friction = -1.0
        check_range("crack model friction", friction, 0.0, 100.0, reason=f"from the crack model name {name!r}")
    else:
        raise ParameterError(f"crack model {name!r} is not pem, fem_mu<mu> or fem_stuck")
    return {**config, "stiffness": {**config["stiffness"], "method": "fem"},
            "fem": {**config["fem"], "crack_face_friction": friction}}


def _from_config(config: dict[str, Any], crack_depth_m: float, added_compliance=None):
    gears = GearPair.from_config(config)
    model = StiffnessModel.from_config(config)
    angle = math.radians(check_range("crack.angle_deg", config["crack"]["angle_deg"], 0.0, 90.0, low_open=True, unit="deg"))
    df = mesh_stiffness_revolution(
        gears, crack_depth_m, angle, config["stiffness"]["positions_per_revolution"], model=model,
        added_compliance=added_compliance,
    )
    return df, gears, model, angle


def stiffness_table_from_config(config: dict[str, Any], crack_depth_m: float, added_compliance=None,
                                fault: FaultCase | None = None) -> pd.DataFrame:
    """`mesh_stiffness_revolution` with every setting taken from a configuration.

    Parameters
    ----------
    config : dict
        A merged configuration (`gearlib.core.parameters.load_config`).
    crack_depth_m : float
        Crack depth q [m].
    added_compliance : callable, optional
        The finite-element dC(s) [m/N] (``stiffness.method: fem``; `gearlib.physics.fem.crack`).
    fault : FaultCase, optional
        A tooth fault besides the pitch crack (``crack_depth_m`` must then be 0): the table is
        :func:`gearlib.physics.faults.fault_stiffness_table`.
    """
    check_one_fault(crack_depth_m, fault)
    if fault is not None:
        return fault_stiffness_table(config, fault)
    return _from_config(config, crack_depth_m, added_compliance)[0]


def write_stiffness_table(path: str | Path, crack_depth_m: float, config_path: str | Path | None = None,
                          method: str | None = None, *, fault: FaultCase | None = None) -> Path:
    """Write one revolution of mesh stiffness to a Parquet file (CLI ``gearlib stiffness``).

    The file's metadata holds the gear parameters used (``gear_pair``, SI, with
    ``tooth_width_m``), the crack model ``stiffness_method`` (``pem`` or ``fem``: the healthy
    pair plus the finite-element dC of `gearlib.physics.fem.crack`), the stiffness-model settings,
    ``crack_depth_m``, ``crack_angle_deg``,
    the contact ratio and the healthy mean mesh stiffness; `gearlib.core.io` adds the version.
    Bad input raises `ParameterError` before anything is written.

    Parameters
    ----------
    path : str or Path
        Output file.
    crack_depth_m : float
        Crack depth q [m].
    config_path : str or Path, optional
        YAML laid over the default configuration.
    method : {"pem", "fem"}, optional
        Crack model; default ``stiffness.method`` of the configuration.
    fault : FaultCase, optional
        A tooth fault besides the pitch crack (`gearlib.physics.faults`; ``crack_depth_m`` must be
        0): the table is :func:`gearlib.physics.faults.fault_stiffness_table`, and the metadata add
        ``fault``, ``severity``, ``severity_unit`` and ``fault_parameters``.

    Returns
    -------
    Path
    """
    config = load_config(config_path)
    check_one_fault(crack_depth_m, fault)  # before any finite-element work
    if method is not None:
        config["stiffness"]["method"] = method
    method = stiffness_method(config)
    added = None
    if method == "fem" and crack_depth_m > 0.0:
        pitch_crack(mesh_geometry(GearPair.from_config(config)).pinion, crack_depth_m,
                    math.radians(config["crack"]["angle_deg"]), config["crack"]["g_reading"])
        added = added_compliance_interpolant(added_compliance_from_config(config, crack_depth_m)[0])
    if fault is None:
        df, gears, model, angle = _from_config(config, crack_depth_m, added)
    else:
        df, gears, model = fault_stiffness_table(config, fault), GearPair.from_config(config), StiffnessModel.from_config(config)
        angle = math.radians(config["crack"]["angle_deg"])
    geo = mesh_geometry(gears)
    metadata = {
        "stiffness_method": method,
        "gear_pair": asdict(gears),
        "stiffness_model": asdict(model),
        "crack_depth_m": float(crack_depth_m),
        "crack_angle_deg": math.degrees(angle),
        "teeth_pinion": gears.teeth_pinion,
        "teeth_gear": gears.teeth_gear,
        "tooth_width_m": gears.tooth_width_m,
        "positions_per_revolution": int(len(df)),
        "contact_ratio": geo.contact_ratio,
        "healthy_mean_mesh_stiffness_N_per_m": mean_mesh_stiffness_N_per_m(gears, model),
    }
    if fault is not None:
        metadata.update(fault.to_dict())
    return write_parquet(df, path, metadata=metadata, units=STIFFNESS_UNITS)
