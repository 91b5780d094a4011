"""The tachometer probe's voltage: a mark of the stated arc, its edge midpoint at shaft angle 0."""

import numpy as np
import pytest

from gearlib.sensors import tachometer as tc


def test_pulse_shape_is_a_mark_of_the_stated_width_with_its_edge_midpoint_at_angle_zero():
    assert tc.tacho_voltage(0.0) == pytest.approx(tc.PULSE_HIGH_V / 2, abs=1e-12)
    assert tc.tacho_voltage(2 * np.pi * 3) == pytest.approx(tc.PULSE_HIGH_V / 2, abs=1e-9)
    assert tc.tacho_voltage(tc.MARK_WIDTH_RAD / 2) == pytest.approx(tc.PULSE_HIGH_V, abs=1e-9)
    assert tc.tacho_voltage(np.pi) == pytest.approx(0.0, abs=1e-12)
    # the duty cycle is the mark's arc over a revolution
    phi = np.linspace(0, 2 * np.pi, 200_001)[:-1]
    assert tc.tacho_voltage(phi).mean() == pytest.approx(tc.PULSE_HIGH_V * tc.MARK_WIDTH_RAD / (2 * np.pi), rel=1e-6)
