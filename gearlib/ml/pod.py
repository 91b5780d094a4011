"""Probability of detection (POD) against crack depth: the hit/miss model of MIL-HDBK-1823A.

Each tested crack of depth a is a hit (the detector alarms) or a miss. The model is

    POD(a) = F(b0 + b1 x),   x = ln a  (``scale="log"``)  or  x = a  (``scale="linear"``),

with F the logistic (``link="logit"``) or standard normal (``link="probit"``) distribution
function, fitted by maximum likelihood to the hit counts at each depth. ``a_p`` is the depth
detected with probability p, x_p = (F^-1(p) - b0) / b1; ``a90`` is a_0.90.

Confidence bounds are likelihood-ratio (profile-likelihood) bounds, the method the handbook uses
for hit/miss data (its Wald bounds are for the â-versus-a model): the one-sided 95 % upper
bound on x_p is the largest x_p whose profile log likelihood lies within chi2_1(0.90) / 2 of the
maximum (a one-sided 95 % bound is the end of a two-sided 90 % interval). ``a90/95`` is that
bound for p = 0.9; the lower confidence band of the POD curve is the set of points
(a_p upper bound, p) over p.

The fit needs hits and misses that overlap in depth: hit/miss data that separate (every depth up
to some value all misses, every depth above all hits) have no maximum-likelihood estimate, and
the fit then reports the bracket in which a90 lies instead of a number. A90 beyond the largest
tested depth is reported as not reached, never extrapolated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize, special, stats

from gearlib.core.parameters import ParameterError

LINKS = ("logit", "probit")
SCALES = ("log", "linear")
#: chi2_1 quantile of a two-sided 90 % (one-sided 95 %) likelihood-ratio interval.
CHI2_ONE_SIDED_95 = float(stats.chi2.ppf(0.90, 1))
#: Outcomes of :func:`fit_pod` (``PodFit.status``).
STATUSES = {
    "fitted": "a90 inside the tested depths",
    "beyond_grid": "POD does not reach 0.9 inside the tested depths",
    "separated": "hits and misses do not overlap in depth (no maximum-likelihood fit): a90 lies "
                 "above the deepest depth found in fewer than 90 % of tries and at or below the next "
                 "depth, where 90 % or more are found",
    "not_increasing": "the fitted POD does not increase with depth",
    "below_grid": "a90 below the shallowest tested depth (not extrapolated); its bound may lie inside",
    "all_hit": "every crack detected: a90 at or below the shallowest tested depth",
    "no_hit": "no crack detected",
}

#: Statuses with a maximum-likelihood curve.
FITTED = ("fitted", "beyond_grid", "below_grid")


def _cdf(link: str):
    """log F(eta), log(1 - F(eta)), F^-1(p) of the link."""
    if link == "logit":
        return special.log_expit, lambda e: special.log_expit(-e), special.logit
    return stats.norm.logcdf, stats.norm.logsf, stats.norm.ppf


@dataclass(frozen=True)
class PodFit:
    """A fitted hit/miss POD curve (depths in the unit of the input, ``[a]``).

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    b0, b1 : float
        Intercept and slope of the linear predictor in x (NaN unless fitted).
    a90, a90_95 : float
        Depth [a] detected with probability 0.9, and its one-sided 95 % upper confidence bound;
        NaN when not estimable (see ``status``); ``a90_95`` is NaN also when the bound lies
        beyond the largest tested depth.
    bracket : tuple of float
        For ``separated``: (deepest depth with a hit fraction below 0.9, NaN if none; the next
        depth, whose fraction is 0.9 or more, NaN if none) [a]; for ``all_hit``: (NaN, shallowest depth);
        else NaNs.
    loglik : float
        Maximum log likelihood (NaN unless fitted).
    """

    status: str
    link: str
    scale: str
    b0: float
    b1: float
    a90: float
    a90_95: float
    bracket: tuple[float, float]
    loglik: float
    depths: np.ndarray
    trials: np.ndarray
    hits: np.ndarray

    def pod(self, a) -> np.ndarray:
        """Fitted POD at depths ``a`` [a]."""
        if self.status not in FITTED:
            raise ParameterError(f"POD curve not fitted ({self.status}: {STATUSES[self.status]})")
        return pod_curve(a, self.b0, self.b1, self.link, self.scale)

    def upper_depth(self, p: float) -> float:
        """One-sided 95 % upper confidence bound on a_p [a] (inf if the likelihood does not bound it)."""
        if self.status not in FITTED:
            raise ParameterError(f"POD curve not fitted ({self.status})")
        return _upper_bound(self, p)


def pod_curve(a, b0: float, b1: float, link: str = "logit", scale: str = "log") -> np.ndarray:
    """POD(a) = F(b0 + b1 x) at depths ``a`` [a] (x = ln a or a)."""
    log_f, _, _ = _cdf(link)
    return np.exp(log_f(b0 + b1 * _x(np.asarray(a, float), scale)))


def _x(a: np.ndarray, scale: str) -> np.ndarray:
    return np.log(a) if scale == "log" else a


def _from_x(x: float, scale: str) -> float:
    return float(np.exp(x)) if scale == "log" else float(x)


def _loglik(eta: np.ndarray, n: np.ndarray, k: np.ndarray, link: str) -> float:
    log_f, log_sf, _ = _cdf(link)
    return float(np.sum(k * log_f(eta) + (n - k) * log_sf(eta)))


def _score(eta: np.ndarray, n: np.ndarray, k: np.ndarray, link: str) -> np.ndarray:
    """d log L / d eta at each depth."""
    if link == "logit":
        return k - n * special.expit(eta)
    log_pdf = stats.norm.logpdf(eta)
    return k * np.exp(log_pdf - stats.norm.logcdf(eta)) - (n - k) * np.exp(log_pdf - stats.norm.logsf(eta))


def _aggregate(depths, hits) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = np.asarray(depths, dtype=float)
    h = np.asarray(hits)
    if a.shape != h.shape or a.ndim != 1 or a.size == 0:
        raise ParameterError("POD: depths and hits must be 1-D arrays of the same, non-zero length")
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise ParameterError("POD: every crack depth must be finite and > 0 (healthy rows are not hit/miss data)")
    if not np.isin(h, (0, 1, True, False)).all():
        raise ParameterError("POD: hits must be 0/1 or booleans")
    depths, inverse, trials = np.unique(a, return_inverse=True, return_counts=True)
    return depths, trials.astype(float), np.bincount(inverse, weights=h.astype(float), minlength=depths.size)


def fit_pod(depths, hits, link: str = "logit", scale: str = "log") -> PodFit:
    """Fit the hit/miss POD model by maximum likelihood.

    Parameters
    ----------
    depths : array_like
        Crack depth of each tested crack [a] (> 0).
    hits : array_like of bool
        Whether each was detected.
    link : {"logit", "probit"}
    scale : {"log", "linear"}
        x = ln a or x = a.

    Returns
    -------
    PodFit
    """
    if link not in LINKS or scale not in SCALES:
        raise ParameterError(f"POD: link must be one of {LINKS} and scale one of {SCALES}, got {link!r}, {scale!r}")
    a, n, k = _aggregate(depths, hits)
    nan = float("nan")

    def result(status, b0=nan, b1=nan, a90=nan, a90_95=nan, bracket=(nan, nan), loglik=nan):
        return PodFit(status, link, scale, b0, b1, a90, a90_95, bracket, loglik, a, n, k)

    if k.sum() == 0:
        return result("no_hit")
    if np.all(k == n):
        return result("all_hit", bracket=(nan, float(a.min())))
    deepest_miss = a[k < n].max()
    shallowest_hit = a[k > 0].min()
    if deepest_miss <= shallowest_hit:
        # the hit fractions step from 0 to 1 (through at most one mixed depth)
        below = a[k / n < 0.9]
        if below.size == 0:  # the one mixed depth is the shallowest and holds 0.9 already
            return result("separated", bracket=(nan, float(a.min())))
        low = below.max()
        above = a[a > low]
        return result("separated", bracket=(float(low), float(above.min()) if above.size else nan))
    x = _x(a, scale)
    x0, dx = x.mean(), x.std()   # centred, scaled predictor for a well-conditioned search
    z = (x - x0) / dx
    _, _, ppf = _cdf(link)
    start = np.array([ppf(np.clip(k.sum() / n.sum(), 0.01, 0.99)), 0.0])
    design = np.column_stack([np.ones_like(z), z])
    opt = optimize.minimize(lambda c: -_loglik(design @ c, n, k, link), start, method="BFGS",
                            jac=lambda c: -design.T @ _score(design @ c, n, k, link))
    if not opt.success and not np.isfinite(opt.fun):
        raise ParameterError(f"POD: the maximum-likelihood fit failed ({opt.message})")
    c0, c1 = opt.x
    b1 = c1 / dx
    b0 = c0 - b1 * x0
    loglik = -float(opt.fun)
    if b1 <= 0:
        return result("not_increasing", b0, b1, loglik=loglik)
    x90 = (ppf(0.9) - b0) / b1
    if x90 > x.max():
        return result("beyond_grid", b0, b1, loglik=loglik)
    upper = _upper_bound(result("fitted", b0, b1, loglik=loglik), 0.9)
    upper = upper if upper <= a.max() else nan
    if x90 < x.min():
        return result("below_grid", b0, b1, a90_95=upper, loglik=loglik)
    return result("fitted", b0, b1, _from_x(x90, scale), upper, loglik=loglik)


def _profile_deviance(fit: PodFit, p: float, xp: float) -> float:
    """2 (max log L - max log L with x_p fixed), maximising over the slope b1.

    With x_p fixed the linear predictor is F^-1(p) + b1 (x - x_p), linear in b1, and the
    logit and probit log likelihoods are concave in it: one bracketed Brent search finds the
    maximum.
    """
    x = _x(fit.depths, fit.scale)
    _, _, ppf = _cdf(fit.link)
    zp = ppf(p)

    def neg(b1):
        return -_loglik(zp + b1 * (x - xp), fit.trials, fit.hits, fit.link)

    best = optimize.minimize_scalar(neg, bracket=(0.5 * fit.b1, fit.b1))
    return 2.0 * (fit.loglik + best.fun)


def _upper_bound(fit: PodFit, p: float) -> float:
    """Likelihood-ratio one-sided 95 % upper bound on a_p [a]; inf if the likelihood leaves it open."""
    _, _, ppf = _cdf(fit.link)
    x = _x(fit.depths, fit.scale)
    xp = (ppf(p) - fit.b0) / fit.b1
    span = max(np.ptp(x), 1e-12)

    def g(v):
        return _profile_deviance(fit, p, v) - CHI2_ONE_SIDED_95

    hi, step = xp, 0.05 * span
    for _ in range(40):
        if g(hi + step) > 0:
            return _from_x(optimize.brentq(g, hi, hi + step, xtol=1e-8 * span), fit.scale)
        hi, step = hi + step, step * 2.0
        if hi > x.max() + 20.0 * span:
            break
    return float("inf")


def confidence_band(fit: PodFit, probabilities) -> pd.DataFrame:
    """Lower 95 % confidence band of the POD curve: one-sided upper bound on a_p for each p.

    Returns a table with ``pod`` (p), ``depth`` (fitted a_p [a]) and ``depth_95`` (its upper
    bound [a], inf where unbounded).
    """
    _, _, ppf = _cdf(fit.link)
    rows = []
    for p in probabilities:
        xp = (ppf(p) - fit.b0) / fit.b1
        rows.append({"pod": float(p), "depth": _from_x(xp, fit.scale), "depth_95": fit.upper_depth(p)})
    return pd.DataFrame(rows)
