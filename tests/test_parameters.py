"""Configuration loading, its check against the schemas, and parameter validation."""

import math
import tomllib
from dataclasses import replace
from pathlib import Path

import pytest
import yaml
from jsonschema import Draft202012Validator

from gearlib.core import parameters
from gearlib.core.parameters import (
    GearPair,
    Interval,
    ParameterError,
    System,
    check_range,
    load_config,
    load_torque_Nm,
    validate_config,
)
from gearlib.core.variants import variant_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMAS = ROOT / "workflow" / "schemas"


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


# A variant states every key of its own sections (config/config.yaml holds none of them).
ROUGH = """purpose: rougher teeth
errors:
  model: ideal
  tooth_error_std_m: 2.0e-6
sensor: {tachometer: false, housing: null, adc: null}
baseline: {enabled: false}
"""


def test_variant_config_lays_the_variant_sections_over_the_config(tmp_path):
    config = load_config()
    (tmp_path / "rough.yaml").write_text(ROUGH + "gear_pair:\n  backlash_m: 2.0e-6\n")
    merged = variant_config(config, "rough", tmp_path)
    assert merged["variant"] == "rough" and merged["errors"] == {"model": "ideal", "tooth_error_std_m": 2e-6}
    assert merged["gear_pair"]["backlash_m"] == 2e-6 and merged["gear_pair"]["teeth_pinion"] == 36
    assert "errors" not in config and config["gear_pair"]["backlash_m"] == 1e-6  # the input is left alone
    # the repository's variants, by default
    assert {variant_config(config, name)["errors"]["model"] for name in config["variants"]} <= {"ideal", "iso1328"}
    with pytest.raises(ParameterError, match=r"variant = 'smooth' is not one of the variants \['rough'\]"):
        variant_config(config, "smooth", tmp_path)
    (tmp_path / "named.yaml").write_text("variant: other\n")
    with pytest.raises(ParameterError, match="no 'variant' key"):
        variant_config(config, "named", tmp_path)


def test_a_variant_extends_another_with_only_what_differs(tmp_path):
    config = load_config()
    (tmp_path / "rough.yaml").write_text(ROUGH + "gear_pair:\n  backlash_m: 2.0e-6\n")
    (tmp_path / "rougher.yaml").write_text("extends: rough\nerrors: {tooth_error_std_m: 3.0e-6}\n")
    (tmp_path / "roughest.yaml").write_text("extends: rougher\ngear_pair: {teeth_pinion: 37}\n")
    rough, roughest = variant_config(config, "rough", tmp_path), variant_config(config, "roughest", tmp_path)
    assert roughest["variant"] == "roughest" and "extends" not in roughest
    assert roughest["errors"] == {"model": "ideal", "tooth_error_std_m": 3e-6}  # mappings merge down the chain
    assert roughest["gear_pair"]["backlash_m"] == 2e-6 and roughest["gear_pair"]["teeth_pinion"] == 37
    assert {k: v for k, v in roughest.items() if k not in ("variant", "errors", "gear_pair")} == \
        {k: v for k, v in rough.items() if k not in ("variant", "errors", "gear_pair")}
    (tmp_path / "orphan.yaml").write_text("extends: smooth\n")
    with pytest.raises(ParameterError, match=r"variant 'orphan': extends = 'smooth' is not one of the variants"):
        variant_config(config, "orphan", tmp_path)
    (tmp_path / "a.yaml").write_text("extends: b\n")
    (tmp_path / "b.yaml").write_text("extends: a\n")
    with pytest.raises(ParameterError, match="variant 'a' extends itself: a -> b -> a"):
        variant_config(config, "a", tmp_path)
    # the shipped crack-model variants are their base's gears with another crack model
    for name in ("idealised_fem_mu0", "idealised_fem_stuck", "realistic_fem_mu0", "realistic_fem_stuck"):
        merged, base = variant_config(config, name), variant_config(config, name.split("_")[0])
        differ = {k for k in set(merged) | set(base) if merged.get(k) != base.get(k)}
        assert {"variant", "purpose", "stiffness"} <= differ <= {"variant", "purpose", "stiffness", "fem"}, name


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


# ---- The configuration against the schemas (workflow/schemas): what the workflow refuses, the library refuses


@pytest.mark.parametrize(
    ("overlay", "message"),
    [
        ("simulation:\n  fs_hz: 0.0\n", "simulation.fs_hz = 0.0 is outside the allowed range [1000, 1e+06]"),
        ("grid:\n  speed_rpm: [10.0]\n", "grid.speed_rpm[0] = 10.0 is outside the allowed range [60, 30000]"),
        ("gear_pair:\n  poisson_ratio: 0.5\n", "gear_pair.poisson_ratio = 0.5 is outside the allowed range [0, 0.5)"),
        ("noise:\n  snr_db: [.inf]\n", "noise.snr_db[0] = inf is outside the allowed range [-20, 100]"),
        ("noise:\n  floor:\n    accelerometer_density_ug_per_rthz: [0.0]\n",
         "noise.floor.accelerometer_density_ug_per_rthz[0] = 0.0 is outside the allowed range (0, 10000]"),
        ("noise:\n  model: pink\n", "noise.model: 'pink' is not one of ['snr', 'floor']"),
        ("specimens:\n  count: 2.5\n", "specimens.count: 2.5 is not of type 'integer'"),
        ("dataset:\n  license: MIT\n", "dataset.license: 'MIT' is not one of ['CC-BY-4.0']"),
        ("grid:\n  input_torque_Nm: []\n", "grid.input_torque_Nm: [] should be non-empty"),
        ("simulation:\n  fs: 1.0\n", "simulation: Additional properties are not allowed ('fs' was unexpected)"),
        ("benchmark:\n  grids:\n    regression:\n      deep_magic: {}\n",
         "benchmark.grids.regression: the key 'deep_magic' is not one of ['dummy', 'linear', 'knn', 'svm_rbf', "
         "'random_forest', 'hist_gb', 'spectrum_linear']"),
        # a list replaces the default's whole: each experiment states every key
        ("benchmark:\n  experiments:\n    - {name: x, tasks: [detection], models: [linear], protocols: [group_by_run]}\n",
         "benchmark.experiments[0].channel_sets and benchmark.experiments[0].noise_levels are missing"),
        ("benchmark:\n  faults:\n    protocols: [leave_one_window_out]\n",
         "benchmark.faults.protocols[0]: 'leave_one_window_out' is not one of ['group_by_run', 'random_window', "
         "'leave_one_speed_out', 'leave_one_load_out', 'train_clean_test_noisy', 'leave_one_specimen_out']"),
    ],
)
def test_load_config_refuses_what_the_schema_refuses_naming_the_key_and_bound(tmp_path, overlay, message):
    user = tmp_path / "bad.yaml"
    user.write_text(overlay)
    with pytest.raises(ParameterError) as err:
        load_config(user)
    assert str(err.value) == message


def test_a_schema_range_error_carries_its_parts_under_the_key_path():
    config = load_config()
    config["stiffness"]["quadrature_nodes"] = 1
    with pytest.raises(ParameterError) as err:
        validate_config(config)
    e = err.value
    assert (e.name, e.value, e.allowed) == ("stiffness.quadrature_nodes", 1.0, Interval(2, 200))
    del config["crack"]
    with pytest.raises(ParameterError, match="^crack is missing$"):
        validate_config(config)


def test_every_shipped_config_and_variant_is_valid():
    for overlay in [None, *sorted((ROOT / "config").glob("*.yaml"))]:
        config = load_config(overlay)
        for name in config["variants"]:
            validate_config(variant_config(config, name), variant=True)


def test_a_variant_states_every_key_of_its_own_sections(tmp_path):
    """Nothing fills a variant's own sections: a variant that omits one is refused, named."""
    config = load_config()
    (tmp_path / "bare.yaml").write_text(ROUGH.replace("sensor: {tachometer: false, housing: null, adc: null}\n", ""))
    (tmp_path / "half.yaml").write_text(ROUGH.replace("  model: ideal\n", ""))
    (tmp_path / "quiet.yaml").write_text(ROUGH.replace("housing: null, ", ""))
    (tmp_path / "loud.yaml").write_text(ROUGH + "simulation:\n  fs_hz: 10.0\n")
    for name, message in [("bare", "variant 'bare': sensor is missing"),
                          ("half", "variant 'half': errors.model is missing"),
                          ("quiet", "variant 'quiet': sensor.housing is missing"),
                          ("loud", "variant 'loud': simulation.fs_hz = 10.0 is outside the allowed range [1000, 1e+06]")]:
        with pytest.raises(ParameterError) as err:
            variant_config(config, name, tmp_path)
        assert str(err.value) == message


def _walk(schema, value, path="", root=None):
    """Every (key path, value) of ``value`` that the schema's ``properties`` declare (through its
    ``$ref`` to ``$defs``), and each schema node."""
    root = schema if root is None else root
    if "$ref" in schema:
        schema = {**root["$defs"][schema["$ref"].rsplit("/", 1)[1]], **schema}
    yield path, schema, value
    for key, sub in (schema.get("properties") or {}).items():
        if isinstance(value, dict):
            yield from _walk(sub, value.get(key, KeyError), f"{path}.{key}" if path else key, root)


def test_the_schemas_hold_no_defaults_and_the_default_config_holds_every_key():
    """config/config.yaml is the one place of defaults: the schemas fill nothing, and every key the config
    schema declares (outside the lists) is in config.yaml."""
    def defaults(node, path=""):
        if isinstance(node, dict):
            return [path] * ("default" in node) + [d for k, v in node.items() for d in defaults(v, f"{path}/{k}")]
        return [d for i, v in enumerate(node) for d in defaults(v, f"{path}/{i}")] if isinstance(node, list) else []

    for name in ("config.schema.yaml", "variant.schema.yaml"):
        schema = yaml.safe_load((SCHEMAS / name).read_text())
        Draft202012Validator.check_schema(schema)
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert defaults(schema) == [], f"{name}: default at {defaults(schema)}"
    schema = yaml.safe_load((SCHEMAS / "config.schema.yaml").read_text())
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    declared = [(path, value) for path, _, value in _walk(schema, config) if path]
    # benchmark.averaging, benchmark.faults.detection and benchmark.speed_shift.detection hold only the
    # benchmark.detection keys they replace
    replacing = ("benchmark.averaging.", "benchmark.faults.detection.", "benchmark.speed_shift.detection.")
    assert [path for path, value in declared if value is KeyError and not path.startswith(replacing)] == []
    assert len(declared) > 100


def test_the_schemas_are_packaged_where_the_library_looks_for_them():
    """A wheel holds the schemas beside the default config (pyproject's force-include); an editable
    checkout reads workflow/schemas, the one copy, which the Snakefile also checks with."""
    include = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["hatch"]["build"]["targets"]["wheel"][
        "force-include"]
    here = Path(parameters.__file__).parent.relative_to(ROOT)
    assert include["workflow/schemas"] == str(here / "schemas")
    assert include["config/config.yaml"] == str(here / "default_config.yaml")
    for filename in parameters.SCHEMAS.values():
        assert parameters._schema_path(filename) == SCHEMAS / filename
