"""ADC quantisation against the uniform-error closed form, its refusal to clip, and clipping where asked."""

import numpy as np
import pytest

from gearlib.signals.adc import clipped_quantise, lsb, quantise
from gearlib.core.parameters import ParameterError


def test_quantisation_error_is_uniform_with_rms_lsb_over_sqrt_12():
    bits, full_scale = 12, 10.0
    step = lsb(bits, full_scale)
    assert step == pytest.approx(20.0 / 4096)
    x = np.random.default_rng(3).normal(0.0, 30 * step, 400_000)  # moves over many levels
    q = quantise(x, bits, full_scale)
    err = q - x
    assert np.max(np.abs(err)) <= step / 2 * (1 + 1e-12)
    # 400 000 samples: the rms of a uniform error is estimated to about 0.1 %
    assert np.sqrt(np.mean(err**2)) == pytest.approx(step / np.sqrt(12), rel=0.01)
    assert abs(np.mean(err)) < 0.01 * step
    np.testing.assert_array_equal(q / step, np.round(q / step))  # every value is a level


def test_levels_span_the_range_and_clipping_is_refused():
    bits, full_scale = 8, 1.0
    step = lsb(bits, full_scale)
    inside = np.array([-1.0, 1.0 - step, 0.0, 0.3])
    np.testing.assert_allclose(quantise(inside, bits, full_scale), [-1.0, 1.0 - step, 0.0, round(0.3 / step) * step])
    with pytest.raises(ParameterError, match=r"acc_y2: 1 of 3 samples .* outside the ADC range"):
        quantise(np.array([0.0, 0.5, 1.2]), bits, full_scale, "acc_y2")


def test_bad_resolution_or_range_is_refused():
    with pytest.raises(ParameterError, match="bits"):
        quantise(np.zeros(3), 1, 1.0)
    with pytest.raises(ParameterError, match="full_scale"):
        quantise(np.zeros(3), 16, 0.0)


def test_clipping_where_asked_holds_the_rails_and_marks_those_samples():
    bits, full_scale = 8, 1.0
    step = lsb(bits, full_scale)
    x = np.array([-3.0, -1.0, 0.3, 1.0 - step, 1.0, 2.5])
    q, clipped = clipped_quantise(x, bits, full_scale)
    np.testing.assert_array_equal(clipped, [True, False, False, False, True, True])
    np.testing.assert_allclose(q, [-1.0, -1.0, round(0.3 / step) * step, 1.0 - step, 1.0 - step, 1.0 - step])
    inside = ~clipped
    np.testing.assert_array_equal(q[inside], quantise(x[inside], bits, full_scale))  # the rest as without clipping
