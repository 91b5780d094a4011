"""The load torque on the gear shaft (disk 6): constant, or a seeded band-limited Gaussian process.

The load is T_e(t) = T_e0 (1 + r(t)) [N·m], T_e0 = T_p z2 / z1 the mean that balances the input
torque, r(t) a relative fluctuation [1]:

constant
    r = 0 (the paper's runs, and the dataset's).
random
    r a stationary Gaussian process of zero mean, rms sigma_r (config ``rms_fraction``) and a
    flat one-sided power spectral density sigma_r² / B on (0, B], zero above (config
    ``bandwidth_hz`` B): its "bandwidth" is the edge of a flat band. The rms is a fraction of
    the mean load, so one setting fits every torque of a grid and the bound against unloading
    is a pure number.

A random r is synthesised in the frequency domain (:func:`random`): on a grid of
``SAMPLES_PER_BANDWIDTH`` B samples per second over a period T of at least the run, every
rfft bin k / T in (0, B] gets a complex Gaussian coefficient from the run's seed
(:func:`gearlib.core.seeds.load_seed`), the others zero, and ``numpy.fft.irfft`` makes the
samples. The process is periodic with period T (a stationary continuation); the engine
interpolates the samples linearly at each RK4 stage's time
(:func:`gearlib.dynamics._kernels.rk4_run_angle`), which at 32 samples per 1 / B lowers the
spectrum by at most sinc²(1 / 32) = 0.3 % at B and adds images 1e-5 below it.

Not unloading the mesh
    ``rms_fraction`` is limited to :data:`MAX_RMS_FRACTION`, at which the load falls to
    :data:`MIN_LOAD_FRACTION` of its mean at 4 rms, and every realised process is checked when it
    is made: one whose T_e(t) / T_e0 falls below :data:`MIN_LOAD_FRACTION` anywhere is refused
    (`ParameterError` naming ``rms_fraction``, its range and the seed). A load that fluctuates
    also needs the drive's speed loop (:mod:`gearlib.dynamics.drive`), and a bandwidth the
    output rate resolves; :func:`gearlib.dynamics.simulate.check_drive_and_load` checks both.

The speed it lets through
    The paper's train is light (J_eq = 1.29e-3 kg·m², no motor rotor), so a load of a few per
    cent turns the pinion radians off its nominal angle Phi(t) (README: the load's figures);
    ``mesh_angle = "actual"`` then reads the mesh where the pinion is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gearlib.core.parameters import ParameterError, check_range

KINDS = ("constant", "random")
SAMPLES_PER_BANDWIDTH = 32
"""Samples of a random load per 1 / B (module docstring)."""
MIN_LOAD_FRACTION = 0.1
"""Lowest T_e(t) / T_e0 a realised load may reach: below it the teeth come close to unloading."""
MAX_RMS_FRACTION = (1.0 - MIN_LOAD_FRACTION) / 4.0
"""Highest ``rms_fraction``: the load reaches :data:`MIN_LOAD_FRACTION` of its mean at 4 rms."""
_MAX_HZ = 1e5  # highest bandwidth before the output rate's own limit [Hz]


@dataclass(frozen=True, eq=False)
class LoadTorque:
    """A load torque T_e(t) = T_e0 (1 + r(t)), r sampled at ``rate_hz`` over one period from t = 0.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`, or ``sampled`` (:func:`sampled`).
    relative : ndarray, shape (N,)
        r(k / rate_hz) [1], k = 0 .. N - 1, repeated with period N / rate_hz (one 0 if constant).
    rate_hz : float
        Samples of r per second [1/s].
    bandwidth_hz : float
        B [Hz], the edge of r's flat spectrum (0 if constant).
    parameters : dict
        The load as configured (``kind`` and its keys, in their units): for metadata.
    prefix : str
        What goes before the keys' names in messages (``simulation.load_torque.``).
    """

    kind: str
    relative: np.ndarray
    rate_hz: float
    bandwidth_hz: float = 0.0
    parameters: dict[str, Any] = field(default_factory=dict)
    prefix: str = ""

    @property
    def is_constant(self) -> bool:
        """Whether T_e(t) = T_e0 throughout."""
        return self.kind == "constant"

    def fraction(self, time_s) -> np.ndarray:
        """r(t) [1] at ``time_s`` [s]: the periodic linear interpolation the engine applies."""
        n = self.relative.size
        return np.interp(np.asarray(time_s, dtype=float) * self.rate_hz, np.arange(n), self.relative, period=n)

    def torque_Nm(self, time_s, mean_Nm: float) -> np.ndarray:
        """T_e(t) = T_e0 (1 + r(t)) [N·m] at ``time_s`` [s] for the mean load ``mean_Nm`` T_e0 [N·m]."""
        return mean_Nm * (1.0 + self.fraction(time_s))

    def kernel_args(self, mean_Nm: float) -> tuple[np.ndarray, float] | None:
        """``load`` of :func:`gearlib.dynamics._kernels.rk4_run_angle`: (T_e0 r samples [N·m], rate [1/s]), None if constant."""
        if self.is_constant:
            return None
        return np.ascontiguousarray(mean_Nm * self.relative, dtype=np.float64), float(self.rate_hz)


def constant() -> LoadTorque:
    """T_e(t) = T_e0."""
    return LoadTorque("constant", np.zeros(1), 1.0, parameters={"kind": "constant"})


def sampled(rate_hz: float, relative, bandwidth_hz: float, kind: str = "sampled", prefix: str = "",
            parameters: dict[str, Any] | None = None) -> LoadTorque:
    """The periodic load of the samples ``relative`` r [1] at ``rate_hz`` [1/s], checked against unloading.

    ``bandwidth_hz`` [Hz] is the highest frequency the samples hold (checked against the output
    rate by :func:`gearlib.dynamics.simulate.check_drive_and_load`).

    Raises
    ------
    ParameterError
        Fewer than 2 finite samples, or r below :data:`MIN_LOAD_FRACTION` - 1 anywhere (the
        message names ``{prefix}rms_fraction`` and where).
    """
    r = np.ascontiguousarray(relative, dtype=np.float64)
    rate = check_range(f"{prefix}rate_hz", rate_hz, 0.0, None, low_open=True, unit="1/s")
    if r.ndim != 1 or r.size < 2 or not np.all(np.isfinite(r)):
        raise ParameterError(f"{prefix}relative must hold at least 2 finite samples [1]")
    low = int(np.argmin(r))
    if 1.0 + r[low] < MIN_LOAD_FRACTION:
        given = parameters or {}
        what = (f"{prefix}rms_fraction = {given['rms_fraction']!r} with this seed" if "rms_fraction" in given
                else f"{prefix}relative")
        raise ParameterError(
            f"{what}: the load torque falls to {1.0 + r[low]:.3g} of its mean at t = {low / rate:.6g} s; allowed "
            f"range of T_e(t) / T_e0 [{MIN_LOAD_FRACTION:g}, inf), lest the mesh unload (a smaller rms_fraction, "
            "or another seed)")
    return LoadTorque(kind, r, rate, bandwidth_hz=float(bandwidth_hz),
                      parameters=dict(parameters or {"kind": kind}), prefix=prefix)


def random(rms_fraction: float, bandwidth_hz: float, span_s: float, seed: np.random.SeedSequence,
           prefix: str = "") -> LoadTorque:
    """A seeded Gaussian r of rms ``rms_fraction`` and a flat spectrum to ``bandwidth_hz`` B, period >= ``span_s``.

    Parameters
    ----------
    rms_fraction : float
        sigma_r, the fluctuation's rms over the mean load [1], in [0, :data:`MAX_RMS_FRACTION`].
    bandwidth_hz : float
        B [Hz]: at least 1 / ``span_s`` (one frequency of the period below it).
    span_s : float
        Shortest period [s]: the run's transient and duration (the process repeats after it).
    seed : numpy.random.SeedSequence
        The run's load stream (:func:`gearlib.core.seeds.load_seed`).
    prefix : str
        Before the keys' names in messages.

    Returns
    -------
    LoadTorque
        Sampled at SAMPLES_PER_BANDWIDTH B per second, over ceil(span_s rate) samples.
    """
    sigma = check_range(f"{prefix}rms_fraction", rms_fraction, 0.0, MAX_RMS_FRACTION,
                        reason=f"above it the load reaches {MIN_LOAD_FRACTION:g} of its mean at 4 rms")
    span = check_range("span_s", span_s, 0.0, 1e4, low_open=True, unit="s")
    b = check_range(f"{prefix}bandwidth_hz", bandwidth_hz, 1.0 / span, _MAX_HZ, unit="Hz",
                    reason=f"a run of {span:g} s holds no lower frequency")
    rate = SAMPLES_PER_BANDWIDTH * b
    n = max(2, math.ceil(span * rate - 1e-9))
    bins = int(math.floor(b * n / rate + 1e-9))  # rfft bins k / T, T = n / rate, in (0, B]
    draw = np.random.default_rng(seed).standard_normal((bins, 2))
    coefficients = np.zeros(n // 2 + 1, dtype=complex)
    # irfft: each bin of |c|² adds 2 |c|² / n² to the mean square, E|c|² = 2 per unit draw
    coefficients[1:bins + 1] = (draw[:, 0] + 1j * draw[:, 1]) * (sigma * n / (2.0 * math.sqrt(bins)))
    r = np.fft.irfft(coefficients, n)
    return sampled(rate, r, b, kind="random", prefix=prefix,
                   parameters={"kind": "random", "rms_fraction": sigma, "bandwidth_hz": b})


def from_config(section: dict[str, Any], span_s: float, seed: np.random.SeedSequence,
                prefix: str = "simulation.load_torque.") -> LoadTorque:
    """The load of a configuration's ``simulation.load_torque`` section for a run of ``span_s`` [s] and its seed.

    Raises
    ------
    ParameterError
        An unknown kind, or a missing or out-of-range key of the kind (named with ``prefix``).
    """
    kind = section.get("kind", "constant")
    if kind not in KINDS:
        raise ParameterError(f"{prefix}kind = {kind!r}: allowed {', '.join(KINDS)}")
    if kind == "constant":
        return constant()
    missing = [k for k in ("rms_fraction", "bandwidth_hz") if section.get(k) is None]
    if missing:
        raise ParameterError(f"{prefix}{missing[0]} is required with {prefix}kind = {kind}")
    return random(section["rms_fraction"], section["bandwidth_hz"], span_s, seed, prefix)
