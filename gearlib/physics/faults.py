"""The tooth faults of a configuration: each fault type, its severities and its stiffness table.

The ``faults`` section of the configuration lists, for each fault type besides the pitch crack,
its severities (in the unit its key names) and its other parameters; every fault sits on pinion
tooth 0. :func:`fault_cases` turns the section into :class:`FaultCase` rows and checks every one
against the pair's geometry before anything is computed (a bad value is refused naming its key
and its range in the key's unit); :func:`fault_stiffness_table` is the mesh stiffness over one
pinion revolution of a case. The types (:data:`FAULT_TYPES`):

``tip_chip``
    :class:`gearlib.physics.tooth_faults.TipChip`: severity ``depth_mm``, the radial depth h_chip of
    the removed tip; ``width_fraction`` w_chip / L of the face it covers.
``spall``
    :class:`gearlib.physics.tooth_faults.Spall`: severity ``length_mm``, the pit's extent l up the
    profile; ``start_radius_mm`` r_s of its lower edge, ``width_fraction`` w_spall / L.
``root_crack``
    :class:`gearlib.physics.root_crack.RootCrack`: severity ``depth_mm``, the crack depth q from
    the root; ``angle_deg`` nu to the tooth centreline, ``width_fraction`` w / L.
``missing_tooth``
    Tooth 0 broken off at the root: one severity, the whole tooth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.parameters import GearPair, Interval, ParameterError
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution
from gearlib.physics.root_crack import RootCrack, check_root_crack
from gearlib.physics.tooth_faults import (Spall, TipChip, check_spall, check_tip_chip, chip_contact_limit_m,
                                         spall_path_m)

#: Each fault type's severity key and its unit (None: a fault of one severity).
FAULT_TYPES: dict[str, tuple[str | None, str]] = {
    "tip_chip": ("depth_mm", "mm"),
    "spall": ("length_mm", "mm"),
    "root_crack": ("depth_mm", "mm"),
    "missing_tooth": (None, ""),
}

HEALTHY = "healthy"
"""The ``fault`` of a run without any (crack depth 0, no case of the ``faults`` section)."""
PITCH_CRACK = "pitch_crack"
"""The ``fault`` of a run with the pitch-circle crack of ``grid.crack_depth_mm`` (severity: its depth q [mm])."""
FAULT_CLASSES: tuple[str, ...] = (HEALTHY, PITCH_CRACK, *FAULT_TYPES)
"""Every ``fault`` a run can carry, in the order of the dataset's classes (``label``)."""


def run_fault(crack_depth_mm: float, case: "FaultCase | None" = None) -> dict[str, Any]:
    """The ``fault``, ``severity`` and ``severity_unit`` of a run: its ``case``, else the pitch crack of
    depth ``crack_depth_mm`` [mm] (severity q in mm), healthy at q = 0 (severity 0)."""
    check_one_fault(crack_depth_mm * 1e-3, case)
    if case is not None:
        return {"fault": case.fault, "severity": float(case.severity), "severity_unit": case.unit}
    if crack_depth_mm == 0.0:
        return {"fault": HEALTHY, "severity": 0.0, "severity_unit": ""}
    return {"fault": PITCH_CRACK, "severity": float(crack_depth_mm), "severity_unit": "mm"}


@dataclass(frozen=True)
class FaultCase:
    """One fault at one severity.

    Attributes
    ----------
    fault : str
        The fault type, a key of :data:`FAULT_TYPES`.
    severity : float
        Its severity in ``unit`` (1 for a fault of one severity).
    unit : str
        The severity's unit (``"mm"``, or ``""`` for a fault of one severity).
    parameters : tuple of (str, float)
        The fault's other settings as the configuration gives them (``width_fraction``, ...).
    """

    fault: str
    severity: float
    unit: str
    parameters: tuple[tuple[str, float], ...] = ()

    @property
    def name(self) -> str:
        """File-name label: ``tip_chip_1.2mm``, ``missing_tooth``."""
        return f"{self.fault}_{self.severity!r}{self.unit}" if self.unit else self.fault

    def parameter(self, key: str) -> float:
        return dict(self.parameters)[key]

    @property
    def label(self) -> str:
        """Readable label: ``tip chip 1.2 mm``, ``missing tooth``."""
        kind = self.fault.replace("_", " ")
        return f"{kind} {self.severity:g} {self.unit}" if self.unit else kind

    @classmethod
    def from_metadata(cls, meta: dict[str, Any]) -> "FaultCase":
        """The case a stiffness or signal file records (``fault``, ``severity``, ``severity_unit``,
        ``fault_parameters``: :func:`gearlib.physics.stiffness_table.write_stiffness_table`)."""
        return cls(meta["fault"], float(meta["severity"]), meta["severity_unit"],
                   tuple(sorted((k, float(v)) for k, v in meta["fault_parameters"].items())))

    def to_dict(self) -> dict[str, Any]:
        """The case as the workflow passes it to a job (:meth:`from_metadata` reads it back)."""
        return {"fault": self.fault, "severity": self.severity, "severity_unit": self.unit,
                "fault_parameters": dict(self.parameters)}


def _fault_object(case: FaultCase, gears: GearPair) -> TipChip | Spall | RootCrack | None:
    """The tooth_faults object of a case (None for a missing tooth), in SI units."""
    width = case.parameter("width_fraction") * gears.tooth_width_m if case.fault != "missing_tooth" else 0.0
    if case.fault == "tip_chip":
        return TipChip(depth_m=case.severity * 1e-3, width_m=width)
    if case.fault == "spall":
        return Spall(start_radius_m=case.parameter("start_radius_mm") * 1e-3, length_m=case.severity * 1e-3,
                     width_m=width)
    if case.fault == "root_crack":
        return RootCrack(depth_m=case.severity * 1e-3, angle_rad=math.radians(case.parameter("angle_deg")),
                         width_m=width)
    return None


def _check_case(case: FaultCase, gears: GearPair, g_reading: str) -> None:
    """The geometric limits of a case, refused as ``faults.<type>.<key>`` with the range in its unit."""
    geo = mesh_geometry(gears)
    obj = _fault_object(case, gears)
    key = f"faults.{case.fault}"
    try:
        if isinstance(obj, TipChip):
            check_tip_chip(obj, geo, gears.tooth_width_m)
        elif isinstance(obj, Spall):
            check_spall(obj, geo, gears.tooth_width_m)
        elif isinstance(obj, RootCrack):
            check_root_crack(obj, geo.pinion, gears.tooth_width_m, g_reading)
    except ParameterError as err:
        if err.name not in _CONFIG_KEYS or err.allowed is None or None in (err.allowed.low, err.allowed.high):
            raise ParameterError(f"{key}: {err}") from None
        # the library names SI quantities; the configuration's keys are in mm and fractions of L
        name = _CONFIG_KEYS[err.name]
        scale, unit = {"width_fraction": (gears.tooth_width_m, "of the face width L"),
                       "angle_deg": (math.pi / 180.0, "deg")}.get(name, (1e-3, "mm"))
        a = err.allowed
        allowed = Interval(a.low / scale, a.high / scale, a.low_open, a.high_open)
        reason = err.reason.replace("start_radius_m ", "start_radius_mm ")
        raise ParameterError(f"{key}.{name} = {err.value / scale:.6g} is outside the allowed range "
                             f"{allowed.format()} {unit}: {reason}", name=f"{key}.{name}",
                             value=err.value / scale, allowed=allowed, unit=unit, reason=reason) from None


#: The configuration's key of each quantity the tooth_faults checks name.
_CONFIG_KEYS = {"chip depth_m": "depth_mm", "chip width_m": "width_fraction", "spall start_radius_m": "start_radius_mm",
                "spall length_m": "length_mm", "spall width_m": "width_fraction", "root crack depth_m": "depth_mm",
                "root crack angle_rad": "angle_deg", "root crack width_m": "width_fraction"}


def fault_cases(config: dict[str, Any]) -> list[FaultCase]:
    """Every fault and severity of the configuration's ``faults`` section, checked.

    Parameters
    ----------
    config : dict
        A merged configuration (its ``gear_pair`` sets the geometry the limits come from).

    Returns
    -------
    list of FaultCase
        In the section's order of types, each type's severities ascending.

    Raises
    ------
    ParameterError
        For an unknown fault type or a severity or parameter outside the fault's limits on this
        pair (naming ``faults.<type>.<key>`` and the range in its unit), before anything is computed.
    """
    gears = GearPair.from_config(config)
    cases = []
    for fault, settings in (config.get("faults") or {}).items():
        if fault not in FAULT_TYPES:
            raise ParameterError(f"faults.{fault} is not a fault type; the types are {list(FAULT_TYPES)}")
        key, unit = FAULT_TYPES[fault]
        settings = dict(settings or {})
        severities = settings.pop(key) if key else [1.0]
        params = tuple(sorted((k, float(v)) for k, v in settings.items()))
        for severity in sorted(float(s) for s in severities):
            case = FaultCase(fault, severity, unit, params)
            _check_case(case, gears, config["crack"]["g_reading"])
            cases.append(case)
    return cases


def check_one_fault(crack_depth_m: float, case: FaultCase | None) -> None:
    """Tooth 0 carries one fault: with a ``case``, the pitch crack's depth q [m] must be 0."""
    if case is not None and crack_depth_m != 0.0:
        raise ParameterError(f"tooth 0 has one fault: with a {case.fault}, crack_depth_m must be 0, got {crack_depth_m!r}")


def fault_stiffness_table(config: dict[str, Any], case: FaultCase) -> pd.DataFrame:
    """The mesh stiffness over one pinion revolution with ``case`` on pinion tooth 0
    (:func:`gearlib.physics.mesh_stiffness.mesh_stiffness_revolution`, every setting from ``config``)."""
    gears = GearPair.from_config(config)
    _check_case(case, gears, config["crack"]["g_reading"])
    return mesh_stiffness_revolution(
        gears, 0.0, math.radians(config["crack"]["angle_deg"]), config["stiffness"]["positions_per_revolution"],
        model=StiffnessModel.from_config(config), missing_tooth=case.fault == "missing_tooth",
        fault=_fault_object(case, gears))


def fault_check(config: dict[str, Any], case: FaultCase, table: pd.DataFrame, healthy: pd.DataFrame) -> dict[str, Any]:
    """Where the closed forms put a case's effect on the mesh, against where its table has it.

    The closed forms, from the involute and the path of contact (angle 0: tooth 0 enters contact,
    the path coordinate s = s_A + r_b1 theta): a chip's slices leave contact where the contact
    radius sqrt(r_b1^2 + s^2) reaches r_a - h_chip, until tooth 0 leaves contact at
    theta_E = (s_E - s_A) / r_b1; a root crack's reduced section lies below every load point, so
    its tooth is softer from entry to exit; a spall's width is out of contact from its lower edge to the
    involute arc length l above it (:func:`gearlib.physics.tooth_faults.spall_path_m`); a missing
    tooth leaves no pair in contact for (2 - epsilon) 2 pi / z1, epsilon the contact ratio.
    Measured on the table: the angles where its mesh stiffness falls below the healthy one's (a
    missing tooth: where it is zero).

    Returns
    -------
    dict
        ``quantity`` (what is compared), ``predicted_deg`` and ``measured_deg`` (the start and end of
        the interval [°], or its length for a missing tooth), ``difference_steps`` (the largest
        difference in table steps) and ``step_deg``.
    """
    gears = GearPair.from_config(config)
    geo = mesh_geometry(gears)
    step = float(table["pinion_angle_rad"].iloc[1])
    k, k0 = table["mesh_stiffness_N_per_m"].to_numpy(), healthy["mesh_stiffness_N_per_m"].to_numpy()
    rb, s_a = geo.pinion.base_radius_m, geo.path_start_m
    if case.fault == "missing_tooth":
        quantity = "length of no contact"
        predicted = [(2.0 - geo.contact_ratio) * 2.0 * math.pi / gears.teeth_pinion]
        measured = [float((k == 0.0).sum()) * step]
    else:
        obj = _fault_object(case, gears)
        if isinstance(obj, TipChip):
            quantity = "chipped slices out of contact, from / to"
            s_low, s_high = chip_contact_limit_m(obj, geo), geo.path_end_m
        elif isinstance(obj, RootCrack):
            # the reduced section lies below every load point: softer over the tooth's whole contact
            quantity = "cracked tooth softer, from / to"
            s_low, s_high = s_a, geo.path_end_m
        else:
            quantity = "spalled width out of contact, from / to"
            s_low, s_high = spall_path_m(obj, geo)
        predicted = [(s_low - s_a) / rb, (s_high - s_a) / rb]
        lower = np.flatnonzero(k < k0 * (1.0 - 1e-9))
        measured = [float(lower[0]) * step, float(lower[-1]) * step] if lower.size else [math.nan, math.nan]
    diff = max(abs(p - m) for p, m in zip(predicted, measured)) / step
    return {"fault": case.fault, "severity": case.severity, "quantity": quantity,
            "predicted_deg": [math.degrees(p) for p in predicted], "measured_deg": [math.degrees(m) for m in measured],
            "difference_steps": diff, "step_deg": math.degrees(step)}
