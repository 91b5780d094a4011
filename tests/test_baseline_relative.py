"""A cracked specimen minus its own baseline: the manufacturing errors cancel, the crack remains.

The issue's check, on simulated runs (noise-free, dte channel, 1500 rpm, 40 N·m, specimen 0, the
five windows of one hunting period): the difference signal d_b of TSA - TSA_base of each window
(against the baseline window at the same phase of the hunting period) is compared between the
realistic variant (ISO 1328 class-5 errors of both gears) and the idealised one (10 nm pinion
offsets), whose runs have the same specimen scatter and torque draws. The reference is the
idealised model's crack signature; what the realistic subtraction cannot remove is the cross
term of crack and errors (the cracked pair's lower stiffness changes its share of the errors'
excitation, e = sum k_j e_j / sum k_j, by up to the stiffness drop, 3.6 % at q = 1.1 mm), so the
tolerance is a quarter of the signature's rms, while the errors themselves are over ten times it.
"""

import numpy as np
import pytest

from gearlib.signals import condition_indicators as ci
from gearlib.dynamics import variation
from gearlib.signals.windows import hunting_phase, recorded_duration_s, window_starts
from gearlib.signals.features import baseline_window
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.core.parameters import load_config
from gearlib.core.variants import variant_config

SPEED, TORQUE, SPECIMEN = 1500.0, 40.0, 0


@pytest.fixture(scope="module")
def tsas():
    """TSA of each window of dte: {(variant, q, baseline): [5 one-revolution TSAs]}."""
    out = {}
    for name in ("idealised", "realistic"):
        config = variant_config(load_config(), name)
        fs = config["simulation"]["fs_hz"]
        gears = config["gear_pair"]
        for q, baseline in ((1.1, False), (0.0, True), (0.0, False)):
            table = stiffness_table_from_config(config, q * 1e-3)
            signals, _ = variation.simulate_specimen(config, table, q, TORQUE, SPEED, SPECIMEN,
                                                     recorded_duration_s(fs, SPEED, 1, 5), baseline=baseline)
            starts, length = window_starts(len(signals), fs, SPEED, 1, 5)
            x = signals["dte"].to_numpy()
            out[(name, q, baseline)] = [baseline_window(x[a:a + length], fs, SPEED, gears["teeth_pinion"],
                                                        gears["teeth_gear"])["tsa"] for a in starts]
    assert hunting_phase(np.arange(5), 1, gears["teeth_pinion"], gears["teeth_gear"]).tolist() == [0, 1, 2, 3, 4]
    return out


def _d_b(tsas, name, q):
    """d_b of each window of the monitored run at depth q against the baseline window of its phase."""
    return [ci.baseline_residual_difference(a, b, 36)[1] for a, b in zip(tsas[(name, q, False)],
                                                                          tsas[(name, 0.0, True)])]


def test_cracked_minus_its_baseline_recovers_the_idealised_crack_signature(tsas):
    ideal, real = _d_b(tsas, "idealised", 1.1), _d_b(tsas, "realistic", 1.1)
    own_errors = [np.std(ci.difference_signal(a, 36)) for a in tsas[("realistic", 1.1, False)]]
    for r, i, e in zip(real, ideal, own_errors):
        assert e > 10 * np.std(i)  # the realistic record's own difference signal: the errors dominate
        assert np.std(r - i) < 0.25 * np.std(i)  # subtracted: the idealised signature, up to the cross term
        assert np.corrcoef(r, i)[0, 1] > 0.95


def test_a_healthy_run_minus_its_baseline_is_the_torque_difference_only(tsas):
    """Same specimen, its own torque draw: the errors' response does not scale with the torque (a
    displacement excitation), the mesh harmonics that do are removed, so nothing of the errors is
    left: d_b at round-off against the crack's."""
    crack = np.std(_d_b(tsas, "realistic", 1.1)[0])
    for d in _d_b(tsas, "realistic", 0.0):
        assert np.std(d) < 1e-3 * crack
