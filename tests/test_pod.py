"""The hit/miss POD fit (gearlib.ml.pod) against hit/miss data drawn from a known curve, and against
an independent maximum-likelihood solver (scikit-learn's unpenalised logistic regression)."""

import numpy as np
import pytest
from scipy import stats
from sklearn.linear_model import LogisticRegression

from gearlib.ml import pod
from gearlib.core.parameters import ParameterError

DEPTHS_MM = np.array([0.3, 0.5, 0.7, 0.9, 1.1])
B0, B1 = 3.0, 6.0                                   # logit POD = B0 + B1 ln(a / 1 mm)
TRUE_A90 = float(np.exp((np.log(9.0) - B0) / B1))   # 0.875 mm: inside the tested depths


def draw(rng, per_depth, b0=B0, b1=B1, depths=DEPTHS_MM):
    a = np.repeat(depths, per_depth)
    return a, rng.random(a.size) < 1.0 / (1.0 + np.exp(-(b0 + b1 * np.log(a))))


def test_maximum_likelihood_matches_an_independent_solver():
    a, hits = draw(np.random.default_rng(0), 60)
    fit = pod.fit_pod(a, hits)
    ref = LogisticRegression(C=np.inf, tol=1e-10, max_iter=1000).fit(np.log(a)[:, None], hits)
    assert fit.b1 == pytest.approx(ref.coef_[0, 0], rel=1e-4)
    assert fit.b0 == pytest.approx(ref.intercept_[0], rel=1e-4, abs=1e-4)
    # a90 from the coefficients, and the curve passes 0.9 there
    assert fit.pod(fit.a90) == pytest.approx(0.9, abs=1e-9)


def test_a90_is_recovered_within_its_bound_on_a_large_sample():
    a, hits = draw(np.random.default_rng(1), 2000)
    fit = pod.fit_pod(a, hits)
    assert fit.status == "fitted"
    assert fit.a90 < fit.a90_95
    assert TRUE_A90 <= fit.a90_95
    # 10000 inspections: the estimate is within 2 % of the truth, the bound within 3 % above it
    assert fit.a90 == pytest.approx(TRUE_A90, rel=0.02)
    assert fit.a90_95 - fit.a90 < 0.03 * TRUE_A90


def test_upper_bound_is_where_the_profile_deviance_reaches_the_chi2_quantile():
    a, hits = draw(np.random.default_rng(2), 40)
    fit = pod.fit_pod(a, hits)
    # brute force over the slope at x90 = ln(a90/95): the profile deviance is chi2_1(0.90)
    x90 = np.log(fit.a90_95)
    slopes = np.exp(np.linspace(-2.0, 5.0, 40001))
    eta = np.log(9.0) + slopes[:, None] * (np.log(fit.depths)[None, :] - x90)
    loglik = (fit.hits * -np.logaddexp(0, -eta) + (fit.trials - fit.hits) * -np.logaddexp(0, eta)).sum(axis=1)
    assert 2 * (fit.loglik - loglik.max()) == pytest.approx(stats.chi2.ppf(0.90, 1), abs=1e-3)


def test_bound_covers_the_true_a90_in_most_draws():
    """The one-sided 95 % bound should lie above the true a90 in 95 % of repeated experiments.

    200 draws of 5 depths x 60 inspections, fixed seed. Tolerance: three binomial standard
    deviations, sqrt(0.95 x 0.05 / 200) = 0.0154, below the nominal 0.95; the likelihood-ratio
    bound is asymptotic, so a small under-coverage at this sample size is expected (1000 draws of
    40 inspections per depth gave 0.937 while this was written).
    """
    rng = np.random.default_rng(20261216)
    n = 200
    covered = 0
    for _ in range(n):
        fit = pod.fit_pod(*draw(rng, 60))
        assert fit.status in ("fitted", "below_grid", "beyond_grid")
        covered += fit.status == "beyond_grid" or not np.isfinite(fit.a90_95) or fit.a90_95 >= TRUE_A90
    coverage = covered / n
    assert coverage >= 0.95 - 3 * np.sqrt(0.95 * 0.05 / n)
    assert coverage < 1.0  # a bound that always covers (P = 0.95^200 ~ 4e-5 if honest) would be no bound


def test_probit_and_linear_scale_recover_their_own_curve():
    rng = np.random.default_rng(3)
    a = np.repeat(DEPTHS_MM, 3000)
    hits = rng.random(a.size) < stats.norm.cdf(-4.0 + 6.0 * a)   # probit, linear in depth
    fit = pod.fit_pod(a, hits, link="probit", scale="linear")
    assert fit.a90 == pytest.approx((stats.norm.ppf(0.9) + 4.0) / 6.0, rel=0.02)


def test_separated_all_hit_no_hit_and_beyond_the_grid_are_reported_not_extrapolated():
    a = np.repeat(DEPTHS_MM, 10)
    sep = pod.fit_pod(a, a >= 0.7)
    assert sep.status == "separated" and np.isnan(sep.a90)
    assert sep.bracket == (0.5, 0.7)
    # one miss in ten at the shallowest depth, none deeper: 0.9 reached at the shallowest
    first = pod.fit_pod(a, (a > DEPTHS_MM[0]) | (np.arange(a.size) % 10 > 0))
    assert first.status == "separated" and np.isnan(first.bracket[0]) and first.bracket[1] == DEPTHS_MM[0]
    assert pod.fit_pod(a, np.ones(a.size, bool)).status == "all_hit"
    assert pod.fit_pod(a, np.zeros(a.size, bool)).status == "no_hit"
    # POD rising but still far below 0.9 at the deepest crack
    far = pod.fit_pod(*draw(np.random.default_rng(4), 200, b0=-2.0, b1=1.0))
    assert far.status == "beyond_grid" and np.isnan(far.a90) and np.isnan(far.a90_95)
    with pytest.raises(ParameterError, match="not fitted"):
        sep.pod(0.5)


def test_bad_input_is_refused():
    with pytest.raises(ParameterError, match="> 0"):
        pod.fit_pod([0.0, 0.5], [0, 1])
    with pytest.raises(ParameterError, match="same, non-zero length"):
        pod.fit_pod([0.3, 0.5], [0])
    with pytest.raises(ParameterError, match="link must be one of"):
        pod.fit_pod([0.3, 0.5], [0, 1], link="cloglog")


def test_confidence_band_lies_right_of_the_curve():
    fit = pod.fit_pod(*draw(np.random.default_rng(5), 60))
    band = pod.confidence_band(fit, [0.5, 0.7, 0.9])
    assert (band["depth_95"] > band["depth"]).all()
    assert band["depth_95"].iloc[-1] == pytest.approx(fit.a90_95)
