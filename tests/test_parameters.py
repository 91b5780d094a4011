"""Configuration loading and parameter validation."""

import math
from dataclasses import replace

import pytest

from gearlib.core.parameters import (
    GearPair,
    ParameterError,
    System,
    check_range,
    load_config,
    load_torque_Nm,
    variant_config,
)


def test_defaults_are_the_papers_tables():
    system = System.from_config(load_config())
    assert system.gears.teeth_pinion == 36 and system.gears.teeth_gear == 90
    assert system.gears.module_m == pytest.approx(1.5e-3)
    assert system.mass_kg == (0.41, 0.2, 0.41, 0.41, 1.6, 0.41)
    assert system.inertia_kg_m2[1] == pytest.approx(9.0e-5)
    assert system.inertia_kg_m2[4] == pytest.approx(3.70e-3)
    assert system.pinion_shaft.bearing_damping_N_s_per_m == 144.0
    assert system.gear_shaft.bearing_damping_N_s_per_m == 408.0
    assert system.mean_mesh_stiffness_N_per_m == pytest.approx(2.747e8)
    assert system.backlash_m == pytest.approx(1e-6)
    # Every number is a float after loading (YAML reads "2.06e11" as a string; the config
    # must be written so that it does not).
    assert isinstance(system.gears.youngs_modulus_Pa, float)


def test_load_torque_balances_the_ratio():
    # Table 1: 40 N·m at the pinion, 100 N·m at the gear.
    assert load_torque_Nm(40.0, GearPair.default()) == pytest.approx(100.0)


def test_user_file_overrides_one_key(tmp_path):
    user = tmp_path / "c.yaml"
    user.write_text("gear_pair:\n  teeth_pinion: 40\n")
    config = load_config(user)
    assert config["gear_pair"]["teeth_pinion"] == 40
    assert config["gear_pair"]["teeth_gear"] == 90


def test_variant_config_lays_the_variant_sections_over_the_config(tmp_path):
    config = load_config()
    (tmp_path / "rough.yaml").write_text("errors:\n  tooth_error_std_m: 2.0e-6\ngear_pair:\n  backlash_m: 2.0e-6\n")
    merged = variant_config(config, "rough", tmp_path)
    assert merged["variant"] == "rough" and merged["errors"] == {"tooth_error_std_m": 2e-6}
    assert merged["gear_pair"]["backlash_m"] == 2e-6 and merged["gear_pair"]["teeth_pinion"] == 36
    assert "errors" not in config and config["gear_pair"]["backlash_m"] == 1e-6  # the input is left alone
    # the repository's variants, by default
    assert {variant_config(config, name)["errors"]["model"] for name in config["variants"]} <= {"ideal", "iso1328"}
    with pytest.raises(ParameterError, match=r"variant = 'smooth' is not one of the variants \['rough'\]"):
        variant_config(config, "smooth", tmp_path)
    (tmp_path / "named.yaml").write_text("variant: other\n")
    with pytest.raises(ParameterError, match="no 'variant' key"):
        variant_config(config, "named", tmp_path)


def test_missing_config_file_is_a_clear_error(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        load_config(tmp_path / "nope.yaml")


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(module_m=0.0), "module_m"),
        (dict(module_m=-1e-3), "module_m"),
        (dict(teeth_pinion=3), "teeth_pinion"),
        (dict(teeth_gear=36.5), "teeth_gear"),
        (dict(pressure_angle_rad=math.radians(50)), "pressure_angle_rad"),
        (dict(poisson_ratio=0.5), "poisson_ratio"),
        (dict(tooth_width_m=float("nan")), "tooth_width_m"),
    ],
)
def test_bad_gear_parameters_name_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        replace(GearPair.default(), **kwargs)


def test_bad_system_parameters_name_the_parameter():
    with pytest.raises(ParameterError, match=r"mass_kg\[disk 2\]"):
        replace(System.default(), mass_kg=(0.41, 0.0, 0.41, 0.41, 1.6, 0.41))
    with pytest.raises(ParameterError, match="6 values"):
        replace(System.default(), inertia_kg_m2=(1.0, 1.0))
    with pytest.raises(ParameterError, match="bearing_stiffness_N_per_m"):
        replace(System.default().pinion_shaft, bearing_stiffness_N_per_m=0.0)


def test_check_range_message_shows_interval_and_unit():
    with pytest.raises(ParameterError, match=r"speed = -5 rpm is outside the allowed range \(0, inf\) rpm"):
        check_range("speed", -5, 0.0, None, low_open=True, unit="rpm")
    assert check_range("x", "2.5", 0, 3) == 2.5


def test_a_range_error_carries_its_parts_for_a_caller_in_other_units():
    with pytest.raises(ParameterError) as err:
        check_range("depth_m", 0.003, 0.0, 0.0015, high_open=True, unit="m", reason="too deep")
    e = err.value
    assert str(e) == "depth_m = 0.003 m is outside the allowed range [0, 0.0015) m: too deep"
    assert (e.name, e.value, e.unit, e.reason) == ("depth_m", 0.003, "m", "too deep")
    assert e.allowed.format(1e-3) == "[0, 1.5)" and e.allowed.format() == "[0, 0.0015)"
