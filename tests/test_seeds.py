"""Seeds: a grid point is its values, keys are non-negative."""

import pytest

from gearlib.core import seeds
from gearlib.core.parameters import ParameterError


def test_grid_key_uses_values_not_positions():
    assert seeds.grid_key(0.3, 40.0, 1000.0) == (300, 40000, 1000000)
    # 0.1 + 0.2 is not 0.3 in floating point, but it is the same grid point
    assert seeds.grid_key(0.1 + 0.2, 40.0, 1000.0) == seeds.grid_key(0.3, 40.0, 1000.0)


def test_run_seed_refuses_negative_keys():
    with pytest.raises(ParameterError, match="non-negative"):
        seeds.run_seed(1, seeds.TORQUE_STREAM, 0.3, 40.0, 1000.0, -1)
