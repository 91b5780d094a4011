"""Tests of gearlib.dynamics.record: a record of many revolutions as its steady-state period repeated.

The reference is the same record integrated in full by the same engine: the repeat must equal it
on every channel, for a specimen whose response repeats every revolution (idealised: errors on
the pinion only) and one that repeats over the hunting period (realistic: errors on both gears,
tacho and housing channels), at a speed where table positions fall on the RK4 steps' times.
"""

import numpy as np
import pandas as pd
import pytest

from gearlib.core.parameters import ParameterError, load_config
from gearlib.core.variants import variant_config
from gearlib.dynamics.record import full_record, period_samples, simulate_record
from gearlib.dynamics.variation import simulate_specimen
from gearlib.physics.stiffness_table import stiffness_table_from_config

#: The tolerance the repeat is held to here: a millionth of each channel's standard deviation
#: (rounding gives about 1e-14; a transient or a wrong period gives 1e-6 and far more).
RTOL = 1e-6


@pytest.mark.parametrize("variant, speed", [("idealised", 1000.0), ("realistic", 1000.0), ("realistic", 1500.0)])
def test_repeated_period_equals_the_record_integrated_in_full(variant, speed):
    config = variant_config(load_config(), variant)
    table = stiffness_table_from_config(config, 0.7e-3)
    revolution = 60.0 / speed
    record_s, windows_s = 16 * revolution, 3 * revolution
    full, full_meta = simulate_specimen(config, table, 0.7, 40.0, speed, 1, record_s)
    part, meta = simulate_specimen(config, table, 0.7, 40.0, speed, 1, record_s, integrate_s=windows_s)
    record = meta["record"]
    assert record["method"] == "periodic"
    assert record["period_samples"] == round((1 if variant == "idealised" else 5) * revolution * 20000.0)
    assert len(part) < len(full) and max(record["periodicity_error"].values()) < 1e-9
    assert "record" not in full_meta
    rebuilt = full_record(part, record, 20000.0)
    assert list(rebuilt.columns) == list(full.columns) and len(rebuilt) == len(full)
    np.testing.assert_array_equal(rebuilt["time_s"].to_numpy(), full["time_s"].to_numpy())
    for column in full.columns.drop("time_s"):
        x, y = full[column].to_numpy(), rebuilt[column].to_numpy()
        assert np.max(np.abs(y - x)) <= RTOL * np.std(x), column


def test_a_record_that_does_not_repeat_is_integrated_in_full_and_says_why():
    calls = []

    def drifting(duration_s):  # a response whose period is not the excitation's
        calls.append(duration_s)
        t = np.arange(round(duration_s * 1000.0)) / 1000.0
        return pd.DataFrame({"time_s": t, "x": np.sin(2 * np.pi * 1.3 * t)})

    signals, record = simulate_record(drifting, 1, 60.0, 1000.0, 10.0, 2.0, 1e-9)
    assert record["method"] == "full" and "not periodic to periodic_rtol = 1e-09: x repeats to" in record["reason"]
    assert len(signals) == 10000 and calls == [2.0, 10.0]
    assert full_record(signals, record, 1000.0) is not signals and len(full_record(signals, record, 1000.0)) == 10000
    # a period of a fractional number of samples is not repeated, nor checked
    calls.clear()
    assert period_samples(1, 700.0, 1000.0) == 0
    signals, record = simulate_record(drifting, 1, 700.0, 1000.0, 10.0, 2.0, 1e-9)
    assert record["method"] == "full" and "not a whole number of samples" in record["reason"] and calls == [10.0]


def test_a_transient_too_short_for_the_record_fails_the_check():
    config = variant_config(load_config(), "idealised")
    config["simulation"]["transient_s"] = 0.0
    table = stiffness_table_from_config(config, 0.0)
    _, meta = simulate_specimen(config, table, 0.0, 40.0, 1500.0, 0, 12 * 0.04, integrate_s=0.04)
    assert meta["record"]["method"] == "full" and "not periodic" in meta["record"]["reason"]


def test_bad_tolerance_is_refused_before_any_work():
    with pytest.raises(ParameterError, match="simulation.periodic_rtol"):
        simulate_record(lambda d: pytest.fail("integrated"), 1, 60.0, 1000.0, 10.0, 2.0, 0.0)
