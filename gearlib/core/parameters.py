"""Model parameters as frozen dataclasses, loaded from the one configuration file.

Every quantity is in SI units; the paper's symbol is given in each field's description.
``load_config`` reads ``config/config.yaml`` (or a user file laid over it) and checks it against
the workflow's JSON Schema (``workflow/schemas/config.schema.yaml``), so the library, the command
line and the workflow refuse the same values; `gearlib.core.variants.variant_config` lays a dataset variant over it
and checks that against the variant schema too. The schemas hold no defaults: ``config.yaml``
is the one place of them. The ``from_config`` constructors turn the relevant section into
validated parameters; the dataclasses hold no defaults of their own, so the configuration stays
their one source (``GearPair.default()`` and ``System.default()`` build the default machine).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import yaml
from jsonschema import Draft202012Validator
from jsonschema.exceptions import ValidationError, best_match


@dataclass(frozen=True)
class Interval:
    """An allowed range of values: its bounds (``None``: unbounded) and whether each is excluded."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def __contains__(self, value: float) -> bool:
        lo_ok = self.low is None or (value > self.low if self.low_open else value >= self.low)
        hi_ok = self.high is None or (value < self.high if self.high_open else value <= self.high)
        return math.isfinite(value) and lo_ok and hi_ok

    def format(self, scale: float = 1.0) -> str:
        """The interval as ``[lo, hi)``, its bounds divided by ``scale`` (1e-3: metres shown in mm)."""
        lo = "-inf" if self.low is None else f"{self.low / scale:g}"
        hi = "inf" if self.high is None else f"{self.high / scale:g}"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        return f"{left}{lo}, {hi}{right}"


class ParameterError(ValueError):
    """A bad parameter; the message names the parameter and its allowed range.

    An error raised by `check_range` also carries the parts of its message, so that a caller
    that took the value in other units (the command line, in mm) can say it again in those.

    Attributes
    ----------
    name : str or None
        The parameter's name in the library (None unless the error is a range check's).
    value : float or None
        The refused value, in ``unit``.
    allowed : Interval or None
        The allowed range, in ``unit``.
    unit : str
        Unit of ``value`` and ``allowed`` ('' for dimensionless).
    reason : str
        Why the range ends where it does ('' if evident).
    """

    def __init__(self, message: str, *, name: str | None = None, value: float | None = None,
                 allowed: Interval | None = None, unit: str = "", reason: str = "") -> None:
        super().__init__(message)
        self.name, self.value, self.allowed, self.unit, self.reason = name, value, allowed, unit, reason


def _default_config_path() -> Path:
    """The packaged default configuration (wheel install) or the repository's (editable install)."""
    packaged = Path(__file__).with_name("default_config.yaml")
    if packaged.is_file():
        return packaged
    return Path(__file__).resolve().parents[2] / "config" / "config.yaml"


def merge_config(base: dict, override: dict) -> dict:
    """Recursively lay ``override`` over ``base`` (mappings merge, everything else replaces)."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_config(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def load_config(path: str | Path | None = None) -> dict[str, Any]:
    """Load the configuration and check it against the schema.

    Parameters
    ----------
    path : str or Path, optional
        A YAML file whose keys override the defaults. Missing keys keep the default values of
        ``config/config.yaml``.

    Returns
    -------
    dict
        The merged configuration.

    Raises
    ------
    ParameterError
        If the file does not exist or holds no mapping, or if the merged configuration breaks
        the schema (:func:`validate_config`: the message names the key and its bound).
    """
    with open(_default_config_path()) as fh:
        config = yaml.safe_load(fh)
    if path is not None:
        path = Path(path)
        if not path.is_file():
            raise ParameterError(f"config file {str(path)!r} does not exist")
        with open(path) as fh:
            user = yaml.safe_load(fh) or {}
        if not isinstance(user, dict):
            raise ParameterError(f"config file {str(path)!r} must hold a mapping of sections")
        config = merge_config(config, user)
    validate_config(config)
    return config


SCHEMAS = {"config": "config.schema.yaml", "variant": "variant.schema.yaml"}
"""The JSON Schemas (Draft 2020-12) of a configuration and of a dataset variant's sections, by kind."""


def _schema_path(filename: str) -> Path:
    """A packaged schema (wheel install) or the repository's ``workflow/schemas`` (editable install)."""
    packaged = Path(__file__).with_name("schemas") / filename
    if packaged.is_file():
        return packaged
    return Path(__file__).resolve().parents[2] / "workflow" / "schemas" / filename


@functools.cache
def _validator(kind: str) -> Draft202012Validator:
    """The validator of schema ``kind`` (:data:`SCHEMAS`), read once per process."""
    with open(_schema_path(SCHEMAS[kind])) as fh:
        return Draft202012Validator(yaml.safe_load(fh))


def validate_config(config: dict[str, Any], variant: bool = False) -> None:
    """Check a configuration against the schema before any work (the schemas fill nothing).

    Parameters
    ----------
    config : dict
        A merged configuration (:func:`load_config`, or the workflow's ``config``).
    variant : bool
        Also check the sections of a dataset variant (``variant``, ``purpose``, ``errors``,
        ``sensor``, ``baseline``) against ``variant.schema.yaml`` (:func:`gearlib.core.variants.variant_config`).

    Raises
    ------
    ParameterError
        At the first break of the schema (the most relevant, :func:`jsonschema.exceptions.best_match`):
        the message names the key path (``simulation.fs_hz``, ``grid.speed_rpm[0]``) and the bound
        or the allowed values; a range error also carries its parts (``name`` is the key path).
    """
    for kind in ("config", "variant") if variant else ("config",):
        error = best_match(_validator(kind).iter_errors(config))
        if error is not None:
            raise _schema_error(error)


def _key_path(parts) -> str:
    """``simulation.fs_hz``, ``grid.speed_rpm[0]``: the path of a value in the configuration."""
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _schema_error(error: ValidationError) -> ParameterError:
    """The schema break ``error`` as a ParameterError that names the key path: a range as ``check_range``
    says it (with its parts), a missing key by its path, anything else in jsonschema's words."""
    path = _key_path(error.absolute_path)
    at, rule, schema, value = path or "the configuration", error.validator, error.schema, error.instance
    if rule in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        allowed = Interval(schema.get("minimum", schema.get("exclusiveMinimum")),
                           schema.get("maximum", schema.get("exclusiveMaximum")),
                           "exclusiveMinimum" in schema, "exclusiveMaximum" in schema)
        return ParameterError(f"{at} = {value!r} is outside the allowed range {allowed.format()}",
                              name=path, value=float(value), allowed=allowed)
    if rule == "required":
        missing = [f"{path}.{k}" if path else k for k in schema["required"] if k not in value]
        listed = missing[0] if len(missing) == 1 else f"{', '.join(missing[:-1])} and {missing[-1]}"
        return ParameterError(f"{listed} {'is' if len(missing) == 1 else 'are'} missing", name=missing[0])
    key = "the key " if "propertyNames" in error.absolute_schema_path else ""  # a key of the mapping at path is wrong
    return ParameterError(f"{at}: {key}{error.message}", name=path or None)


def check_range(
    name: str,
    value: float,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
    reason: str = "",
) -> float:
    """Return ``value`` as float if it lies in the interval, else raise ``ParameterError``.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : float
        Value to check; must be finite.
    low, high : float, optional
        Bounds of the allowed interval (``None`` for unbounded).
    low_open, high_open : bool
        Whether the bound itself is excluded.
    unit : str
        Unit printed with the bounds.
    reason : str
        Why the range ends where it does, appended to the message.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    allowed = Interval(low, high, low_open, high_open)
    if v not in allowed:
        u = f" {unit}" if unit else ""
        why = f": {reason}" if reason else ""
        raise ParameterError(f"{name} = {value!r}{u} is outside the allowed range {allowed.format()}{u}{why}",
                             name=name, value=v, allowed=allowed, unit=unit, reason=reason)
    return v


def check_integer(name: str, value, low: int, high: int | None = None) -> int:
    """Return ``value`` as int if it is a whole number in [low, high], else raise ``ParameterError``."""
    whole = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value) \
        and int(value) == value
    if not whole or value < low or (high is not None and value > high):
        hi = "inf" if high is None else str(high)
        raise ParameterError(f"{name} = {value!r} is outside the allowed range [{low}, {hi}] (integer)")
    return int(value)


@dataclass(frozen=True)
class GearPair:
    """Geometry and material of the spur pinion (1) and gear (2).

    Attributes
    ----------
    module_m : float
        Module m [m].
    teeth_pinion, teeth_gear : int
        Tooth numbers z1 (driving pinion) and z2 (driven gear) [-].
    pressure_angle_rad : float
        Pressure angle alpha_0 [rad].
    addendum_coefficient, dedendum_coefficient : float
        h_a* and h_f*: addendum and dedendum in modules [-].
    tooth_width_m : float
        Face width L [m].
    youngs_modulus_Pa : float
        Young's modulus E [Pa].
    poisson_ratio : float
        Poisson's ratio nu [-].
    """

    module_m: float
    teeth_pinion: int
    teeth_gear: int
    pressure_angle_rad: float
    addendum_coefficient: float
    dedendum_coefficient: float
    tooth_width_m: float
    youngs_modulus_Pa: float
    poisson_ratio: float

    def __post_init__(self) -> None:
        for name in ("teeth_pinion", "teeth_gear"):
            object.__setattr__(self, name, check_integer(name, getattr(self, name), 5))
        checks = {
            "module_m": dict(low=0.0, high=1.0, low_open=True, unit="m"),
            "pressure_angle_rad": dict(low=math.radians(10.0), high=math.radians(35.0), unit="rad"),
            "addendum_coefficient": dict(low=0.0, high=2.0, low_open=True),
            "dedendum_coefficient": dict(low=0.0, high=2.5, low_open=True),
            "tooth_width_m": dict(low=0.0, high=1.0, low_open=True, unit="m"),
            "youngs_modulus_Pa": dict(low=0.0, low_open=True, unit="Pa"),
            "poisson_ratio": dict(low=0.0, high=0.5, high_open=True),
        }
        for name, bounds in checks.items():
            object.__setattr__(self, name, check_range(name, getattr(self, name), **bounds))

    @property
    def shear_modulus_Pa(self) -> float:
        """Shear modulus G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus_Pa / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def ratio(self) -> float:
        """Gear ratio z2 / z1 [-]."""
        return self.teeth_gear / self.teeth_pinion

    @classmethod
    def default(cls) -> "GearPair":
        """The gear pair of the default configuration (``config/config.yaml``)."""
        return cls.from_config(load_config())

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> "GearPair":
        """Build from the ``gear_pair`` section of a configuration."""
        g = config["gear_pair"]
        return cls(
            module_m=g["module_m"],
            teeth_pinion=g["teeth_pinion"],
            teeth_gear=g["teeth_gear"],
            pressure_angle_rad=math.radians(g["pressure_angle_deg"]),
            addendum_coefficient=g["addendum_coefficient"],
            dedendum_coefficient=g["dedendum_coefficient"],
            tooth_width_m=g["tooth_width_m"],
            youngs_modulus_Pa=g["youngs_modulus_Pa"],
            poisson_ratio=g["poisson_ratio"],
        )


@dataclass(frozen=True)
class Shaft:
    """Stiffness and damping of one shaft line and its two bearings (paper's Table 1).

    Attributes
    ----------
    bending_stiffness_N_per_m : float
        Shaft bending stiffness k_sp (pinion) or k_sg (gear) [N/m].
    bending_damping_N_s_per_m : float
        Shaft bending damping c_sp or c_sg [N·s/m].
    torsional_stiffness_N_m_per_rad : float
        Shaft torsional stiffness k_tp or k_tg [N·m/rad].
    torsional_damping_N_m_s_per_rad : float
        Shaft torsional damping c_tp or c_tg [N·m·s/rad].
    bearing_stiffness_N_per_m : float
        Radial bearing stiffness k_bp or k_bg [N/m].
    bearing_damping_N_s_per_m : float
        Radial bearing damping c_bp or c_bg [N·s/m].
    """

    bending_stiffness_N_per_m: float
    bending_damping_N_s_per_m: float
    torsional_stiffness_N_m_per_rad: float
    torsional_damping_N_m_s_per_rad: float
    bearing_stiffness_N_per_m: float
    bearing_damping_N_s_per_m: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = check_range(f.name, getattr(self, f.name), 0.0, None, low_open="stiffness" in f.name)
            object.__setattr__(self, f.name, value)

    @classmethod
    def from_section(cls, section: dict[str, Any]) -> "Shaft":
        """Build from a ``pinion_shaft`` or ``gear_shaft`` section."""
        return cls(**{f.name: section[f.name] for f in fields(cls)})


@dataclass(frozen=True)
class System:
    """The 12-DOF gear-rotor-bearing system: disks, shafts, bearings and the mesh.

    Attributes
    ----------
    gears : GearPair
        Gear geometry and material.
    mass_kg : tuple of float
        Disk masses m_1..m_6 [kg] (2: pinion, 5: gear).
    inertia_kg_m2 : tuple of float
        Disk moments of inertia I_1..I_6 [kg·m²].
    pinion_shaft, gear_shaft : Shaft
        Shaft and bearing stiffness and damping of the pinion (disks 1-3) and gear (4-6) lines.
    backlash_m : float
        Total backlash b_n [m]; the backlash function has a dead zone of ±b_n/2.
    mean_mesh_stiffness_N_per_m : float
        Average mesh stiffness k_m0 [N/m] (the calibration target and the dimensionless scale).
    mesh_damping_N_s_per_m : float
        Mesh damping c_m [N·s/m].
    """

    gears: GearPair
    mass_kg: tuple[float, ...]
    inertia_kg_m2: tuple[float, ...]
    pinion_shaft: Shaft
    gear_shaft: Shaft
    backlash_m: float
    mean_mesh_stiffness_N_per_m: float
    mesh_damping_N_s_per_m: float

    def __post_init__(self) -> None:
        for name in ("mass_kg", "inertia_kg_m2"):
            values = tuple(float(v) for v in getattr(self, name))
            if len(values) != 6:
                raise ParameterError(f"{name} must list 6 values (disks 1..6), got {len(values)}")
            for i, v in enumerate(values, start=1):
                check_range(f"{name}[disk {i}]", v, 0.0, None, low_open=True)
            object.__setattr__(self, name, values)
        checks = {
            "backlash_m": dict(low=0.0, high=1e-3, unit="m"),
            "mean_mesh_stiffness_N_per_m": dict(low=0.0, low_open=True, unit="N/m"),
            "mesh_damping_N_s_per_m": dict(low=0.0, unit="N·s/m"),
        }
        for name, bounds in checks.items():
            object.__setattr__(self, name, check_range(name, getattr(self, name), **bounds))

    @classmethod
    def default(cls) -> "System":
        """The system of the default configuration (``config/config.yaml``)."""
        return cls.from_config(load_config())

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> "System":
        """Build from a whole configuration (``gear_pair``, ``disks`` and shaft sections)."""
        g = config["gear_pair"]
        return cls(
            gears=GearPair.from_config(config),
            mass_kg=tuple(config["disks"]["mass_kg"]),
            inertia_kg_m2=tuple(config["disks"]["inertia_kg_m2"]),
            pinion_shaft=Shaft.from_section(config["pinion_shaft"]),
            gear_shaft=Shaft.from_section(config["gear_shaft"]),
            backlash_m=g["backlash_m"],
            mean_mesh_stiffness_N_per_m=g["mean_mesh_stiffness_N_per_m"],
            mesh_damping_N_s_per_m=g["mesh_damping_N_s_per_m"],
        )


def load_torque_Nm(input_torque_Nm: float, gears: GearPair) -> float:
    """Load torque T_e = T_p z2 / z1 [N·m] that balances the input torque T_p [N·m]."""
    return input_torque_Nm * gears.ratio
