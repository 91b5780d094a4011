"""The sensor section of a configuration: defaults, the variants' sections, refused values."""

import pytest

from gearlib.core.parameters import ParameterError, load_config
from gearlib.core.variants import variant_config
from gearlib.sensors.path import Adc, Resonance, SensorPath, sensor_config


def test_no_section_and_the_idealised_variant_are_everything_off():
    assert sensor_config(load_config()) == SensorPath()
    assert sensor_config(variant_config(load_config(), "idealised")) == SensorPath()


def test_realistic_variant_turns_the_whole_path_on():
    s = sensor_config(variant_config(load_config(), "realistic"))
    assert s.tachometer
    assert s.housing.bearings == (1, 3)
    assert s.housing.resonances[0] == Resonance(2650.0, 0.03, 10.0)
    assert isinstance(s.adc, Adc) and s.adc.bits == 16 and "acc_housing" in s.adc.full_scale
    assert s.adc.overrange == "clip"
    assert sensor_config({"sensor": {"adc": {"bits": 16, "range": {"acc_y1": 1.0}}}}).adc.overrange == "refuse"


@pytest.mark.parametrize("section, match", [
    ({"tachometer": 1}, "tachometer"),
    ({"camera": True}, "unknown keys"),
    ({"housing": {"bearings": [1], "resonances": []}}, "1 to 2 resonances"),
    ({"housing": {"bearings": [2], "resonances": [{"natural_frequency_hz": 1e3, "damping_ratio": 0.1,
                                                   "modal_mass_kg": 1.0}]}}, "bearings"),
    ({"housing": {"bearings": [1], "resonances": [{"natural_frequency_hz": 1e3, "damping_ratio": 1.0,
                                                   "modal_mass_kg": 1.0}]}}, r"resonances\[0\].damping_ratio"),
    ({"housing": {"bearings": [1], "resonances": [{"natural_frequency_hz": 1e3, "damping_ratio": 0.1}]}},
     "modal_mass_kg"),
    ({"adc": {"bits": 40, "range": {"acc_y1": 1.0}}}, "bits"),
    ({"adc": {"bits": 16, "range": {"acc_y1": -1.0}}}, r"range.acc_y1"),
    ({"adc": {"bits": 16, "range": {}}}, "at least one channel"),
    ({"adc": {"bits": 16, "range": {"acc_y1": 1.0}, "overrange": "wrap"}}, r"sensor.adc.overrange = 'wrap'"),
])
def test_bad_values_are_refused_naming_the_key(section, match):
    with pytest.raises(ParameterError, match=match):
        sensor_config({"sensor": section})
