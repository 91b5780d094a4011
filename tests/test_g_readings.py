"""Tests of gearlib.physics.g_readings: the cracked tooth's pair read off a revolution table, and the
mesh stiffness under each reading of the crack point g."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearlib.core.parameters import GearPair, load_config
from gearlib.physics.crack import pitch_crack
from gearlib.physics.g_readings import cracked_pair_stiffness, g_reading_comparison, g_reading_table
from gearlib.physics.geometry import mesh_geometry
from gearlib.physics.mesh_stiffness import StiffnessModel, mesh_stiffness_revolution, single_pair_stiffness
from report_helpers import synthetic_readings, synthetic_single_pair, synthetic_stiffness


def test_cracked_pair_stiffness_follows_the_cracked_tooth():
    table = synthetic_stiffness(1.1)
    pair = cracked_pair_stiffness(table, 36)
    np.testing.assert_allclose(pair["single_pair_N_per_m"], synthetic_single_pair(1.1)["single_pair_N_per_m"])
    np.testing.assert_allclose(pair["pinion_angle_rad"], synthetic_single_pair(1.1)["pinion_angle_rad"])


def test_g_reading_table_measures_loss_against_healthy():
    table = g_reading_table(synthetic_readings(), synthetic_stiffness(0.0))
    assert len(table) == 4
    row = table[(table["crack_depth_mm"] == 1.1) & (table["reading"] == "half_thickness")].iloc[0]
    # the synthetic crack lowers one pair by 1.1 * 1.5e7 N/m past the pitch point
    k0 = synthetic_stiffness(0.0)["mesh_stiffness_N_per_m"].iloc[:300].to_numpy()
    k1 = synthetic_stiffness(1.1)["mesh_stiffness_N_per_m"].iloc[:300].to_numpy()
    assert row["largest_loss_percent"] == pytest.approx(100 * np.max(1 - k1 / k0))
    assert row["largest_loss_percent"] > 0


def test_cracked_pair_stiffness_matches_the_single_pair_model():
    """On gearlib.physics.mesh_stiffness's real table, the extracted curve is the cracked pair's
    stiffness along the path of contact, computed independently by single_pair_stiffness."""
    config = load_config()
    gears, model = GearPair.from_config(config), StiffnessModel.from_config(config)
    table = mesh_stiffness_revolution(gears, 1.1e-3, math.radians(45.0), 3600, model=model)
    pair = cracked_pair_stiffness(table, gears.teeth_pinion)
    geo = mesh_geometry(gears)
    step = 2 * math.pi / 3600
    path = geo.path_start_m + geo.pinion.base_radius_m * pair["pinion_angle_rad"].to_numpy()
    crack = pitch_crack(geo.pinion, 1.1e-3, math.radians(45.0), model.g_reading)
    expected = single_pair_stiffness(gears, path, crack, model, geo)["pair_N_per_m"]
    np.testing.assert_allclose(pair["single_pair_N_per_m"], expected, rtol=1e-12)
    # the contact lasts epsilon mesh periods: about 1.76 x 10 degrees
    assert len(pair) * step == pytest.approx(geo.contact_angle_rad, abs=step)


def test_g_reading_comparison_differs_only_on_the_cracked_tooth():
    config = load_config()
    table = g_reading_comparison(config, [0.0, 1.1])
    assert set(table["reading"]) == {"half_thickness", "crack_tip"}
    assert set(table["crack_depth_mm"]) == {1.1}  # q = 0 is skipped
    a, b = (table[table["reading"] == r]["mesh_stiffness_N_per_m"].to_numpy()
            for r in ("half_thickness", "crack_tip"))
    assert len(a) == 300  # three mesh periods of a 3600-sample revolution
    differ = a != b
    assert differ.any()
    # only while the cracked tooth is in contact (first 1.76 mesh periods, 176 samples)
    assert not differ[180:].any()
