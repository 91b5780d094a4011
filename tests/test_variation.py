"""Tests of gearlib.dynamics.variation: seeds, specimen draws, the varied system and tooth errors."""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from gearlib.core.seeds import TORQUE_STREAM, run_seed
from gearlib.dynamics import variation
from gearlib.physics.faults import fault_cases, fault_stiffness_table
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.core.parameters import ParameterError, System, load_config
from gearlib.core.variants import variant_config

AMPLITUDES = dict(stiffness_scatter_rel=0.05, damping_scatter_rel=0.1, torque_scatter_rel=0.02)


def _config(seed=1, tooth_error_std_m=2e-7, **amplitudes):
    config = variant_config(load_config(), "idealised")
    config["seed"] = seed
    config["specimens"] = {**config["specimens"], **AMPLITUDES, **amplitudes}
    config["errors"] = {"model": "ideal", "tooth_error_std_m": tooth_error_std_m}
    return config


def _draw(specimen=0, q=0.3, seed=1, **kw):
    """A specimen and one run's torque factor at (q, 40 N·m, 1000 rpm)."""
    config = _config(seed, **kw)
    return variation.specimen_of(config, specimen), variation.torque_factor(config, q, 40.0, 1000.0, specimen)


def test_draws_are_reproducible_and_differ_between_specimens():
    (a, ta), (b, tb) = _draw(), _draw()
    np.testing.assert_array_equal(a.errors.pinion.flank_position_m, b.errors.pinion.flank_position_m)
    assert a.stiffness_factors == b.stiffness_factors and ta == tb
    for (other, t_other) in (_draw(specimen=1), _draw(seed=2)):
        assert not np.allclose(a.errors.pinion.flank_position_m, other.errors.pinion.flank_position_m)
        assert a.stiffness_factors != other.stiffness_factors and ta != t_other


def test_a_specimen_is_the_same_at_every_grid_point_but_each_run_draws_its_torque():
    (a, ta), (b, tb) = _draw(q=0.3), _draw(q=1.1)
    np.testing.assert_array_equal(a.errors.pinion.flank_position_m, b.errors.pinion.flank_position_m)
    assert a.stiffness_factors == b.stiffness_factors and a.damping_factors == b.damping_factors
    assert ta != tb
    config = _config()
    assert variation.torque_factor(config, 0.3, 40.0, 1000.0, 0) != variation.torque_factor(config, 0.3, 60.0, 1000.0, 0)


def test_variants_share_the_shaft_scatter_and_differ_in_errors_only():
    small, large = variation.specimen_of(_config(tooth_error_std_m=1e-8), 4), variation.specimen_of(_config(), 4)
    assert small.stiffness_factors == large.stiffness_factors and small.damping_factors == large.damping_factors
    np.testing.assert_allclose(large.errors.pinion.flank_position_m, 20 * small.errors.pinion.flank_position_m, rtol=1e-12)  # same normals


def test_zero_amplitudes_give_the_nominal_machine():
    v, t = _draw(tooth_error_std_m=0.0, stiffness_scatter_rel=0.0, damping_scatter_rel=0.0, torque_scatter_rel=0.0)
    assert v.errors.pinion.is_perfect() and v.errors.gear.is_perfect()
    assert set(v.stiffness_factors.values()) == {1.0} and set(v.damping_factors.values()) == {1.0}
    assert t == 1.0
    system = System.default()
    assert variation.varied_system(system, v) == system


def _std_within(samples, sigma, n_se=4.0):
    """The sample std of normal samples is within n_se standard errors (sigma / sqrt(2 n)) of sigma."""
    return abs(np.std(samples) - sigma) < n_se * sigma / math.sqrt(2 * len(samples))


def _mean_within(samples, sigma, n_se=4.0):
    return abs(np.mean(samples)) < n_se * sigma / math.sqrt(len(samples))


def test_draw_statistics_match_the_configured_amplitudes():
    config = _config()
    draws = [variation.specimen_of(config, s) for s in range(2000)]
    for d in draws[:50]:
        assert abs(d.errors.pinion.flank_position_m.mean()) < 1e-20  # zero mean over the teeth
        assert d.errors.gear.is_perfect()
    # removing the mean of 36 normals leaves a std of sigma sqrt(35/36)
    errors = np.concatenate([d.errors.pinion.flank_position_m for d in draws])
    assert _std_within(errors, 2e-7 * math.sqrt(35 / 36))
    log_k = np.log([f for d in draws for f in d.stiffness_factors.values()])
    log_c = np.log([f for d in draws for f in d.damping_factors.values()])
    log_t = np.log([variation.torque_factor(config, 0.3, 40.0, 1000.0, s) for s in range(2000)])
    assert _std_within(log_k, 0.05) and _mean_within(log_k, 0.05)
    assert _std_within(log_c, 0.10) and _mean_within(log_c, 0.10)
    assert _std_within(log_t, 0.02) and _mean_within(log_t, 0.02)


def test_draw_refuses_out_of_range_amplitudes_and_configs_without_a_variant():
    with pytest.raises(ParameterError, match="stiffness_scatter_rel"):
        _draw(stiffness_scatter_rel=0.9)
    with pytest.raises(ParameterError, match="tooth_error_std_m"):
        _draw(tooth_error_std_m=-1e-6)
    with pytest.raises(ParameterError, match="torque_scatter_rel"):
        _draw(torque_scatter_rel=0.5)
    with pytest.raises(ParameterError, match="specimen"):
        variation.specimen_of(_config(), -1)
    with pytest.raises(ParameterError, match="variant_config"):
        variation.specimen_of(load_config(), 0)


def test_varied_system_scales_shafts_and_bearings_only():
    system = System.from_config(load_config())
    v, _ = _draw()
    varied = variation.varied_system(system, v)
    factors = {**v.stiffness_factors, **v.damping_factors}
    assert len(factors) == 12  # six fields on each of the two shaft lines
    for shaft in ("pinion_shaft", "gear_shaft"):
        for f in dataclasses.fields(getattr(system, shaft)):
            nominal = getattr(getattr(system, shaft), f.name)
            assert getattr(getattr(varied, shaft), f.name) == nominal * factors[f"{shaft}.{f.name}"]
    assert varied.gears == system.gears and varied.mass_kg == system.mass_kg
    assert varied.mean_mesh_stiffness_N_per_m == system.mean_mesh_stiffness_N_per_m


def test_whole_revolutions():
    assert variation.whole_revolutions_s(0.1, 1000.0) == pytest.approx(0.12)  # 2 revolutions of 0.06 s
    assert variation.whole_revolutions_s(0.12, 1000.0) == pytest.approx(0.12)
    assert variation.whole_revolutions_s(0.1, 600.0) == pytest.approx(0.1)


def test_simulated_specimens_differ_physically_and_repeat_exactly():
    config = variant_config(load_config(), "idealised")
    table = stiffness_table_from_config(config, 0.5e-3)
    runs = [variation.simulate_specimen(config, table, 0.5, 40.0, 1500.0, s, 0.04) for s in (0, 1, 0)]
    (s0, m0), (s1, m1), (s0b, _) = runs
    pd.testing.assert_frame_equal(s0, s0b)  # same seed, same run: identical
    assert not np.allclose(s0["dte"], s1["dte"])
    z1, z2 = config["gear_pair"]["teeth_pinion"], config["gear_pair"]["teeth_gear"]
    factor = m0["variation"]["torque_factor"]
    assert m0["input_torque_Nm"] == pytest.approx(40.0 * factor)
    assert m0["load_torque_Nm"] == pytest.approx(40.0 * factor * z2 / z1)
    assert m0["run"]["variant"] == "idealised" and m0["run"]["specimen"] == 0
    assert m0["variation"]["errors"]["model"] == "ideal"
    assert m0["transient_s"] == pytest.approx(0.12)  # 0.1 s rounded up to 3 revolutions at 1500 rpm
    # The record starts at a whole revolution: pinion angle 0, the cracked tooth entering contact.
    revolutions = s0["time_s"].iloc[0] * 1500.0 / 60.0
    assert revolutions == pytest.approx(round(revolutions), abs=1e-9)


def test_batch_engine_is_bit_identical_to_one_by_one():
    """Runs of two grid points sharing a stiffness table: threaded batch against the plain loop."""
    config = variant_config(load_config(), "idealised")
    table = stiffness_table_from_config(config, 0.5e-3)
    runs = [(0.5, torque, 1500.0, s, 0.02) for torque in (20.0, 60.0) for s in (0, 1)]
    one_by_one = [variation.simulate_specimen(config, table, *run) for run in runs]
    batch = list(variation.simulate_runs(config, table, runs, threads=2))
    assert len(batch) == len(runs)
    for (s, m), (sb, mb) in zip(one_by_one, batch):
        pd.testing.assert_frame_equal(s, sb, check_exact=True)
        assert m == mb
    with pytest.raises(ParameterError, match="threads"):
        next(variation.simulate_runs(config, table, runs, threads=0))


def test_a_baseline_record_is_the_specimen_with_its_own_torque_draw():
    """The baseline of a specimen at an operating point: the same specimen (errors, scatter) as its
    q = 0 run, but a torque of its own, reproducible; it must be healthy."""
    config = variant_config(load_config(), "idealised")
    table = stiffness_table_from_config(config, 0.0)
    (s, m), (b, mb), (b2, _) = [variation.simulate_specimen(config, table, 0.0, 40.0, 1500.0, 1, 0.02, baseline=k)
                                for k in (False, True, True)]
    assert mb["run"]["baseline"] is True and "baseline" not in m["run"]
    assert {k: v for k, v in mb["variation"].items() if k != "torque_factor"} == \
        {k: v for k, v in m["variation"].items() if k != "torque_factor"}
    assert mb["variation"]["torque_factor"] != m["variation"]["torque_factor"]
    assert mb["variation"]["torque_factor"] == variation.torque_factor(config, 0.0, 40.0, 1500.0, 1, baseline=True)
    pd.testing.assert_frame_equal(b, b2)
    assert not np.allclose(b["dte"], s["dte"])
    with pytest.raises(ParameterError, match="baseline record is healthy"):
        variation.simulate_specimen(config, stiffness_table_from_config(config, 0.5e-3), 0.5, 40.0, 1500.0, 1, 0.02,
                                    baseline=True)


def test_a_tooth_fault_run_is_the_specimen_with_its_own_draws_and_its_fault_recorded():
    """A run with a fault of the faults section: the same specimen as its healthy run at that point, its own
    torque (and so noise) stream, its case and severity in the metadata; the pitch-crack run's torque is what
    it was before faults existed (no extra key). A crack depth beside the fault is refused."""
    config = variant_config(load_config(), "idealised")
    case = fault_cases(config)[0]
    table = fault_stiffness_table(config, case)
    (_, m0), (_, mf) = [variation.simulate_specimen(config, t, 0.0, 40.0, 1500.0, 1, 0.02, fault=f)
                        for t, f in ((stiffness_table_from_config(config, 0.0), None), (table, case))]
    assert m0["run"]["fault"] == "healthy" and "case" not in m0["run"]
    assert {k: mf["run"][k] for k in ("fault", "severity", "severity_unit", "case")} == \
        {"fault": case.fault, "severity": case.severity, "severity_unit": case.unit, "case": case.name}
    assert mf["variation"]["torque_factor"] != m0["variation"]["torque_factor"]
    assert mf["variation"]["torque_factor"] == variation.torque_factor(config, 0.0, 40.0, 1500.0, 1, case=case.name)
    rng = np.random.default_rng(run_seed(config["seed"], TORQUE_STREAM, 0.0, 40.0, 1500.0, 1))
    assert m0["variation"]["torque_factor"] == math.exp(config["specimens"]["torque_scatter_rel"] * rng.standard_normal())
    with pytest.raises(ParameterError, match="tooth 0 has one fault"):
        variation.simulate_specimen(config, table, 0.5, 40.0, 1500.0, 1, 0.02, fault=case)
