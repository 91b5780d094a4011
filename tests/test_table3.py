"""The paper's Table 3 on simulated responses: q = 0, 0.7, 1.1 mm at 40 N·m and 1000 rpm; and the
identities of the standard definitions checked on its published values."""

import numpy as np
import pandas as pd
import pytest

from gearlib.signals.features import compute_features
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.core.parameters import System, load_config
from gearlib.dynamics.simulate import simulate
from gearlib.report.table3 import PAPER_TABLE3, TABLE3_INDICES, table3, table3_consistency, table3_trends

DEPTHS_M = (0.0, 0.7e-3, 1.1e-3)
TORQUE_NM, SPEED_RPM = 40.0, 1000.0  # the paper's operating point (Table 1)
# where accelerometers go: the bearing stations of the pinion (1, 3) and gear (4, 6) shafts
BEARING_CHANNELS = ["acc_y1", "acc_y3", "acc_y4", "acc_y6"]


@pytest.fixture(scope="module")
def config():
    return load_config()


@pytest.fixture(scope="module")
def signals(config):
    """One short simulation per depth: the configured 6 revolutions after the transient."""
    system = System.from_config(config)
    sim = config["simulation"]
    out = {}
    for q in DEPTHS_M:
        k = stiffness_table_from_config(config, q)["mesh_stiffness_N_per_m"].to_numpy()
        out[q] = simulate(system, k, TORQUE_NM, SPEED_RPM, sim["duration_s"], sim["fs_hz"], sim["transient_s"])
    return out


@pytest.fixture(scope="module")
def table(signals):
    return table3(signals)


def test_paper_table_breaks_the_index_identities():
    """SEED_NOTES: impulse = peak x waveform and margin >= impulse >= peak fail in Table 3."""
    p = PAPER_TABLE3
    mismatch = (p["peak_factor"] * p["waveform_factor"] / p["impulse_factor"] - 1).abs()
    assert (mismatch > 0.01).all()  # 1.399 x 1.014 = 1.419 versus 1.389
    assert (p["margin_factor"] < p["peak_factor"]).all()


def test_our_table_obeys_the_identities(table):
    np.testing.assert_allclose(table["impulse_factor"], table["peak_factor"] * table["waveform_factor"], rtol=1e-12)
    assert (table["margin_factor"] >= table["impulse_factor"]).all()
    assert (table["impulse_factor"] >= table["peak_factor"]).all()
    assert set(table.index.get_level_values("crack_depth_mm")) == {0.0, 0.7, 1.1}
    paper = table.xs(0.7, level="crack_depth_mm")["kurtosis_paper"]
    assert (paper == PAPER_TABLE3.loc[0.7, "kurtosis"]).all()


def test_paper_trends_on_a_bearing_accelerometer(table):
    """Kurtosis, margin, peak and impulse factors rise with q, waveform nearly flat (Table 3)."""
    trends = table3_trends(table)
    assert set(trends.index) >= set(BEARING_CHANNELS)
    assert trends.loc[BEARING_CHANNELS, "paper_trends"].any(), trends.T.to_string()
    for name in TABLE3_INDICES:
        assert f"{name}_change" in trends


def test_sidebands_rise_with_crack_depth_on_every_channel(signals, config):
    """The paper's other signature: sidebands at f_m +- k f_s, absent when healthy, grow with q."""
    z1, z2 = config["gear_pair"]["teeth_pinion"], config["gear_pair"]["teeth_gear"]
    fs = config["simulation"]["fs_hz"]
    for channel in signals[0.0].columns[1:]:
        ser = [compute_features(signals[q][channel].to_numpy(), fs, SPEED_RPM, z1, z2)["ser"] for q in DEPTHS_M]
        assert ser[0] < 1e-3 * ser[2], channel
        assert ser[0] < ser[1] < ser[2], channel


def test_table3_consistency_on_the_published_values():
    check = table3_consistency()
    # independent arithmetic on the printed values: 1.399 * 1.014 = 1.418586
    assert check.loc[0, "peak × waveform"] == pytest.approx(1.418586)
    assert (check["margin ≥ impulse ≥ peak"] == "violated").all()
    assert (check["smallest of margin, impulse, peak"] == "margin_factor").all()
    # a table that obeys the identities passes
    ok = pd.DataFrame({"crack_depth_mm": [0.0], "kurtosis": [3.0], "margin_factor": [2.0],
                       "peak_factor": [1.5], "waveform_factor": [1.2],
                       "impulse_factor": [1.8]}).set_index("crack_depth_mm")
    good = table3_consistency(ok)
    assert good.loc[0, "difference"] == pytest.approx(0.0)
    assert good.loc[0, "margin ≥ impulse ≥ peak"] == "holds"
