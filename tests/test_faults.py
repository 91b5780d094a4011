"""The configuration's tooth faults (gearlib.physics.faults), their files and their page.

References: the closed forms of the involute and the path of contact (where a chip's slices
leave contact, a spall's extent as involute arc length, the (2 - epsilon) pitch without contact
of a missing tooth), each against the stiffness table's own samples; the pair's geometric limits
for the refusals.
"""

import copy

import numpy as np
import pandas as pd
import pytest

from gearlib.core.io import read_metadata
from gearlib.core.parameters import ParameterError, load_config, validate_config
from gearlib.dynamics.signal_file import write_simulation
from gearlib.physics.faults import FAULT_TYPES, FaultCase, fault_cases, fault_check, fault_stiffness_table
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.stiffness_table import stiffness_table_from_config, write_stiffness_table
from gearlib.core.parameters import GearPair


@pytest.fixture(scope="module")
def config():
    return load_config()


def test_every_configured_fault_acts_where_its_closed_form_says(config):
    healthy = stiffness_table_from_config(config, 0.0)
    cases = fault_cases(config)
    assert {c.fault for c in cases} == set(FAULT_TYPES)
    for case in cases:
        table = fault_stiffness_table(config, case)
        check = fault_check(config, case, table, healthy)
        # within one table step of the closed form (the table is sampled every 0.1 deg)
        assert check["difference_steps"] <= 1.0, (case.name, check)
        k, k0 = table["mesh_stiffness_N_per_m"].to_numpy(), healthy["mesh_stiffness_N_per_m"].to_numpy()
        assert np.all(k <= k0 + 1e-6) and np.any(k < k0)  # a fault only softens the mesh
        # outside tooth 0's contact the mesh is the healthy one
        out = ~table["cracked_tooth_in_contact"].to_numpy()
        np.testing.assert_allclose(k[out], k0[out], rtol=1e-12)
    by = {c.name: c for c in cases}
    geo = mesh_geometry(GearPair.from_config(config))
    missing = fault_check(config, by["missing_tooth"], fault_stiffness_table(config, by["missing_tooth"]), healthy)
    assert missing["predicted_deg"][0] == pytest.approx((2.0 - geo.contact_ratio) * 360.0 / 36)
    # a deeper chip leaves contact earlier
    chips = [fault_check(config, c, fault_stiffness_table(config, c), healthy)["predicted_deg"][0]
             for c in cases if c.fault == "tip_chip"]
    assert chips == sorted(chips, reverse=True)


@pytest.mark.parametrize("faults, message", [
    ({"tip_chip": {"depth_mm": [0.6, 3.0], "width_fraction": 0.5}},
     "faults.tip_chip.depth_mm = 3 is outside the allowed range (0, 2.60896) mm"),
    ({"spall": {"length_mm": [3.0], "start_radius_mm": 26.5, "width_fraction": 0.5}},
     "faults.spall.length_mm = 3 is outside the allowed range (0, 2.16777] mm: up the profile from start_radius_mm"),
    ({"spall": {"length_mm": [0.5], "start_radius_mm": 25.0, "width_fraction": 0.5}},
     "faults.spall.start_radius_mm = 25 is outside the allowed range [25.891, 28.5) mm"),
    ({"root_crack": {"depth_mm": [1.6], "angle_deg": 70.0, "width_fraction": 1.0}},
     "faults.root_crack.depth_mm = 1.6 is outside the allowed range [0, 1.57961) mm: deeper cracks cut through"),
    ({"crown_wear": {}}, "faults.crown_wear is not a fault type"),
])
def test_faults_outside_the_tooth_are_refused_naming_the_key_and_range(config, faults, message):
    bad = {**config, "faults": faults}
    with pytest.raises(ParameterError) as err:
        fault_cases(bad)
    assert message in str(err.value)


def test_the_schema_refuses_a_fault_wider_than_the_face(config):
    bad = copy.deepcopy(config)
    bad["faults"]["tip_chip"]["width_fraction"] = 1.5
    with pytest.raises(ParameterError, match=r"faults.tip_chip.width_fraction = 1.5 is outside the allowed range"):
        validate_config(bad)


def test_files_record_the_fault_and_a_missing_tooth_run_stays_finite(config, tmp_path):
    case = {c.name: c for c in fault_cases(config)}["missing_tooth"]
    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulation: {transient_s: 0.02}\n")
    k = write_stiffness_table(tmp_path / "k.parquet", 0.0, cfg, fault=case)
    s = write_simulation(tmp_path / "s.parquet", 0.0, 40.0, 1000.0, 0.06, config_path=cfg, progress=False, fault=case)
    for path in (k, s):
        assert FaultCase.from_metadata(read_metadata(path)) == case
    assert (pd.read_parquet(k)["mesh_stiffness_N_per_m"] == 0.0).any()
    assert np.isfinite(pd.read_parquet(s).to_numpy(float)).all()
    with pytest.raises(ParameterError, match="crack_depth_m must be 0"):
        write_stiffness_table(tmp_path / "x.parquet", 0.5e-3, cfg, fault=case)
    with pytest.raises(ParameterError, match="crack_depth_m must be 0"):
        write_simulation(tmp_path / "y.parquet", 0.5e-3, 40.0, 1000.0, 0.06, config_path=cfg, progress=False, fault=case)
    assert not (tmp_path / "x.parquet").exists() and not (tmp_path / "y.parquet").exists()


def test_a_crack_beside_a_fault_is_refused_before_the_finite_elements(config, tmp_path, monkeypatch):
    from gearlib.physics import stiffness_table

    def no_fem(*args, **kwargs):
        raise AssertionError("the finite-element crack was computed before the refusal")

    monkeypatch.setattr(stiffness_table, "added_compliance_from_config", no_fem)
    case = fault_cases(config)[0]
    with pytest.raises(ParameterError, match="crack_depth_m must be 0"):
        write_stiffness_table(tmp_path / "x.parquet", 0.5e-3, None, method="fem", fault=case)
    assert not (tmp_path / "x.parquet").exists()


def test_the_fault_page_holds_each_faults_figures_checks_and_indicators(config, tmp_path):
    from gearlib.report.faults_page import faults_report

    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulation: {transient_s: 0.02}\n")
    cases = [c for c in fault_cases(config) if c.severity == max(d.severity for d in fault_cases(config)
                                                                   if d.fault == c.fault)]
    stiffness, signals = {}, {}
    for c in cases:
        stiffness[c.name] = fault_stiffness_table(config, c)
        signals[c.name] = pd.read_parquet(write_simulation(tmp_path / f"{c.name}.parquet", 0.0, 40.0, 1000.0, 0.06,
                                                           config_path=cfg, progress=False, fault=c))
    h = write_simulation(tmp_path / "h.parquet", 0.0, 40.0, 1000.0, 0.06, config_path=cfg, progress=False)
    meta = read_metadata(h)
    rep = faults_report(cases, stiffness, signals, stiffness_table_from_config(config, 0.0), pd.read_parquet(h),
                        config, meta, "acc_y2", ["rms", "kurtosis", "fm4"])
    for c in cases:
        assert f"stiffness_{c.fault}" in rep.figures and f"spectrum_{c.fault}" in rep.figures
        ind = rep.tables[f"indicators_{c.fault}"]
        assert set(ind["severity"]) == {0.0, c.severity}
        assert (ind.loc[ind["severity"] == 0.0, "rms_change"] == 0.0).all()
    assert (rep.tables["checks"]["difference_steps"] <= 1.0).all()
    # a missing tooth strikes: its acceleration's kurtosis rises above the healthy run's
    mt = rep.tables["indicators_missing_tooth"].query("channel == 'acc_y2'").set_index("severity")
    assert mt.loc[1.0, "kurtosis"] > mt.loc[0.0, "kurtosis"]


def test_every_fault_type_has_its_figures_captions():
    """Snakemake's report needs a caption file for every figure of the fault page (rule report_faults)."""
    from pathlib import Path

    captions = Path(__file__).resolve().parents[1] / "workflow" / "report"
    for kind in FAULT_TYPES:
        for what in ("stiffness", "spectrum"):
            assert (captions / f"faults_{what}_{kind}.rst").is_file(), (what, kind)
