"""The path from the machine to the recorded signals: which sensor models a dataset uses.

The ``sensor`` section of a configuration (of a dataset variant) switches three parts of the
measurement chain on; with all of them off the signals are today's idealised ones, bit for bit:

``tachometer`` (bool)
    A ``tacho`` channel, one pulse per pinion revolution from the pinion shaft's actual angle
    (:mod:`gearlib.sensors.tachometer`), and windows and time-synchronous averages driven by its pulse
    times instead of the nominal speed (:func:`gearlib.signals.condition_indicators.tacho_synchronous_average`).
``housing`` (mapping or null)
    ``{bearings: [stations], resonances: [{natural_frequency_hz, damping_ratio, modal_mass_kg},
    ...]}``: an ``acc_housing`` channel, the housing acceleration that the forces of the listed
    bearings (stations 1, 3, 4, 6) drive through one or two resonances (:mod:`gearlib.sensors.housing`).
``adc`` (mapping or null)
    ``{bits, range: {channel: full scale}}``: quantisation of the listed channels after the
    sensor noise, full scale +-range in the channel's unit (:mod:`gearlib.signals.adc`).

:func:`sensor_config` is the one reader of the section.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gearlib.core.parameters import ParameterError, check_integer, check_range

#: Largest number of housing resonances a path may have.
MAX_RESONANCES = 2
#: Bearing stations (disks) of the model: 1, 3 on the pinion shaft, 4, 6 on the gear shaft.
BEARING_STATIONS = (1, 3, 4, 6)


@dataclass(frozen=True)
class Resonance:
    """One housing mode seen by the accelerometer: a single-degree-of-freedom oscillator.

    Attributes
    ----------
    natural_frequency_hz : float
        Undamped natural frequency f_n [Hz] (omega_n = 2 pi f_n).
    damping_ratio : float
        Viscous damping ratio zeta [-], in (0, 1).
    modal_mass_kg : float
        Modal mass m [kg] at the force's and the sensor's point: the mode's receptance is
        1 / (m (omega_n^2 - omega^2 + 2 j zeta omega_n omega)).
    """

    natural_frequency_hz: float
    damping_ratio: float
    modal_mass_kg: float


@dataclass(frozen=True)
class HousingPath:
    """The housing transfer path (:mod:`gearlib.sensors.housing`).

    Attributes
    ----------
    bearings : tuple of int
        Stations (of :data:`BEARING_STATIONS`) whose bearing forces drive the housing modes.
    resonances : tuple of Resonance
        One or two housing modes.
    """

    bearings: tuple[int, ...]
    resonances: tuple[Resonance, ...]


OVERRANGE = ("refuse", "clip")
"""What the converter does with a sample beyond its span (:class:`Adc`)."""


@dataclass(frozen=True)
class Adc:
    """Analogue-to-digital conversion of the recorded channels.

    Attributes
    ----------
    bits : int
        Resolution b [bit]: 2^b levels over the full scale, LSB = 2 range / 2^b.
    full_scale : dict
        ``{channel: range}``: the converter's input span is [-range, range] in the channel's
        unit. Channels not listed are stored unquantised.
    overrange : str
        A sample beyond the span: ``refuse`` (an error, :mod:`gearlib.signals.adc`) or ``clip`` (held at
        the nearest rail, as a converter does, and counted in the tables' ``adc_clipped_samples``).
    """

    bits: int
    full_scale: dict[str, float]
    overrange: str = "refuse"


@dataclass(frozen=True)
class SensorPath:
    """The measurement chain of a dataset variant (module doc); the default is everything off.

    Attributes
    ----------
    tachometer : bool
        Record the ``tacho`` channel and drive windows and TSA by its pulses.
    housing : HousingPath or None
        The housing path (None: no ``acc_housing`` channel).
    adc : Adc or None
        Quantisation after the noise (None: none).
    """

    tachometer: bool = False
    housing: HousingPath | None = None
    adc: Adc | None = None


def _resonance(entry: Any, index: int) -> Resonance:
    where = f"sensor.housing.resonances[{index}]"
    if not isinstance(entry, dict) or set(entry) != {"natural_frequency_hz", "damping_ratio", "modal_mass_kg"}:
        raise ParameterError(f"{where} = {entry!r} must be a mapping of natural_frequency_hz, damping_ratio "
                             "and modal_mass_kg")
    return Resonance(
        check_range(f"{where}.natural_frequency_hz", entry["natural_frequency_hz"], 0.0, low_open=True, unit="Hz"),
        check_range(f"{where}.damping_ratio", entry["damping_ratio"], 0.0, 1.0, low_open=True, high_open=True),
        check_range(f"{where}.modal_mass_kg", entry["modal_mass_kg"], 0.0, 1e4, low_open=True, unit="kg"),
    )


def sensor_config(config: dict[str, Any]) -> SensorPath:
    """The :class:`SensorPath` of a configuration's ``sensor`` section (missing: everything off).

    Parameters
    ----------
    config : dict
        A configuration, with or without ``sensor``.

    Raises
    ------
    ParameterError
        A key outside its allowed range, named. (Whether the resonances lie below the Nyquist
        frequency and settle within the transient depends on the simulation:
        :func:`gearlib.sensors.housing.check_resonances`.)
    """
    section = config.get("sensor") or {}
    unknown = set(section) - {"tachometer", "housing", "adc"}
    if unknown:
        raise ParameterError(f"sensor has unknown keys {sorted(unknown)}; allowed: tachometer, housing, adc")
    tacho = section.get("tachometer", False)
    if not isinstance(tacho, bool):
        raise ParameterError(f"sensor.tachometer = {tacho!r} must be true or false")
    housing = section.get("housing")
    path = None
    if housing is not None:
        ok = isinstance(housing, dict) and set(housing) == {"bearings", "resonances"}
        entries, bearings = (housing["resonances"], housing["bearings"]) if ok else (None, None)
        if not isinstance(entries, list) or not 1 <= len(entries) <= MAX_RESONANCES:
            raise ParameterError(f"sensor.housing = {housing!r} must be null or {{bearings: [...], resonances: "
                                 f"[...]}} with 1 to {MAX_RESONANCES} resonances")
        if not isinstance(bearings, list) or not bearings or len(set(bearings)) != len(bearings) \
                or not set(bearings) <= set(BEARING_STATIONS):
            raise ParameterError(f"sensor.housing.bearings = {bearings!r} must list distinct stations of "
                                 f"{list(BEARING_STATIONS)}, at least one")
        path = HousingPath(tuple(sorted(bearings)), tuple(_resonance(e, i) for i, e in enumerate(entries)))
    adc = section.get("adc")
    converter = None
    if adc is not None:
        if not isinstance(adc, dict) or not {"bits", "range"} <= set(adc) <= {"bits", "range", "overrange"} \
                or not isinstance(adc["range"], dict) or not adc["range"]:
            raise ParameterError(f"sensor.adc = {adc!r} must be null or {{bits, range: {{channel: full scale}}, "
                                 "overrange (optional)}} with at least one channel")
        overrange = adc.get("overrange", "refuse")
        if overrange not in OVERRANGE:
            raise ParameterError(f"sensor.adc.overrange = {overrange!r} must be one of {list(OVERRANGE)}")
        converter = Adc(check_integer("sensor.adc.bits", adc["bits"], 2, 32),
                        {str(c): check_range(f"sensor.adc.range.{c}", v, 0.0, low_open=True,
                                             unit="(unit of the channel)")
                         for c, v in adc["range"].items()}, overrange)
    return SensorPath(tacho, path, converter)


def describe(sensor: SensorPath) -> str:
    """The sensor path in one paragraph of plain words (for the dataset card)."""
    if sensor == SensorPath():
        return ("none: the channels are the model's own responses, windows and TSA at the nominal speed, "
                "no quantisation")
    parts = []
    if sensor.tachometer:
        parts.append("a once-per-revolution tacho on the pinion shaft (station 1; pulse times in "
                     "`windows.tacho_pulses_s`) cuts the windows from pulse to pulse and drives the TSA "
                     "(gearlib.signals.condition_indicators.tacho_synchronous_average)")
    if sensor.housing:
        modes = "; ".join(f"f_n = {r.natural_frequency_hz:g} Hz, zeta = {r.damping_ratio:g}, m = {r.modal_mass_kg:g} kg"
                          for r in sensor.housing.resonances)
        stations = ", ".join(str(b) for b in sensor.housing.bearings)
        parts.append(f"`acc_housing`: the forces of the bearings at stations {stations} through the housing "
                     f"resonances {modes} (gearlib.sensors.housing)")
    if sensor.adc:
        ranges = ", ".join(f"`{c}` ±{v:g}" for c, v in sensor.adc.full_scale.items())
        parts.append(f"a {sensor.adc.bits}-bit converter quantises {ranges} (channel units) after the noise "
                     "(gearlib.signals.adc; other channels unquantised)"
                     + ("; a sample beyond the span is held at the rail, as a converter does, and counted in "
                        "`adc_clipped_samples`" if sensor.adc.overrange == "clip" else ""))
    return "; ".join(parts)
