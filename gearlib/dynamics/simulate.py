"""Time response of the 12-DOF model: fixed-step RK4 with decimated output.

:func:`simulate` integrates the model of :mod:`gearlib.dynamics.model` from rest in static equilibrium
and returns the chosen channels, sampled at ``fs_hz`` after a discarded transient.
:func:`gearlib.dynamics.signal_file.write_simulation` does the same from the configuration and
writes a Parquet file (CLI ``gearlib simulate``).

Start
    From rest in static equilibrium at the mesh stiffness of angle 0 (the table's first value):
    the shafts wound up by T_p, the teeth deflected by T_p / (r_b1 k_m) beyond the half backlash.
    Only the stiffness variation is then a transient, which the heavily damped system sheds in
    tens of milliseconds (its slowest non-rigid eigenvalue is about -460 1/s).

Mesh angle, speed, load and drive
    ``mesh_angle`` reads the mesh tables at the pinion's nominal or actual angle,
    ``speed_rpm`` may be a speed profile and ``load`` a load torque that fluctuates, which the
    drive's speed loop (``speed_loop_bandwidth_hz``) holds to the profile
    (:mod:`gearlib.dynamics.model`, :mod:`gearlib.dynamics.speed_profile`,
    :mod:`gearlib.dynamics.load_torque`, :mod:`gearlib.dynamics.drive`). The nominal angle at
    constant speed and load with the ideal drive runs the constant-speed kernel
    (:func:`gearlib.dynamics._kernels.rk4_run`); anything else the angle-indexed one
    (``rk4_run_angle``). The step and the highest speed it allows are in
    :mod:`gearlib.dynamics.step`.

Output
    Column ``time_s`` is the time since the start [s] (the first row lies at the end of the
    transient), so the pinion's nominal angle is 2 pi n / 60 time_s (Phi(time_s) of a profile). The transient and the
    duration are rounded to whole output samples. ``dte`` is u, the argument of the backlash
    function: y2 - y5 + r_b1 theta2 - r_b2 theta5 plus the static error, if any. The drive's
    channels (:data:`gearlib.core.channels.DRIVE_CHANNELS`), when requested:
    ``speed_rpm_actual`` = n(t) + (60 / 2 pi) dtheta1/dt [rpm], the speed at station 1 (the
    tacho's) from the filtered dtheta1/dt, and ``load_torque_Nm``, the T_e(t) [N·m] applied on
    disk 6 at the output instants (band-limited to the filter's pass band by
    :func:`check_drive_and_load`, so it needs no filtering).

Anti-aliasing
    The system's modes reach 14.3 kHz (``gearlib modes``), above the Nyquist frequency of the
    usual 20 kHz output, and the mesh stiffness's corners excite them. Like a data-acquisition
    chain, :func:`simulate` filters before it samples, in two stages. First each channel is
    averaged, with triangular weights, over the RK4 steps within one interval of each instant
    of a grid ``OVERSAMPLE`` times finer than 1/fs (accelerations and the mesh force come from
    the right-hand side at every step); its gain, sinc² of f over that grid's rate, strongly
    attenuates what lies near multiples of the rate, where the stiffness table's corners still
    give the accelerations content. Then a linear-phase FIR filter runs on that grid (flat to
    0.35 fs including the correction of the first stage's sinc² droop, about -100 dB from
    0.45 fs on, unit gain at 0 Hz so means are kept) and every ``OVERSAMPLE``-th sample is
    kept. The filter's memory is integrated as part of the transient. ``anti_alias=False``
    returns instantaneous samples instead, which fold response above fs/2 into the band.
"""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd

from gearlib.core.channels import DEFAULT_CHANNELS, DRIVE_CHANNELS
from gearlib.core.parameters import ParameterError, System, check_range, load_torque_Nm
from gearlib.dynamics import _kernels, drive
from gearlib.dynamics.load_torque import LoadTorque
from gearlib.dynamics.model import DOF_NAMES, GROUNDS, Model, build_model
from gearlib.dynamics.speed_profile import as_profile
from gearlib.dynamics.step import check_speed, step_for_output, table_period_steps
from gearlib.sensors.housing import bearing_force_N, check_resonances, housing_acceleration
from gearlib.sensors.path import SensorPath
from gearlib.sensors.tachometer import TACHO_DOF, tacho_voltage

_KINDS = {"disp": _kernels.DISP, "vel": _kernels.VEL, "acc": _kernels.ACC}
ALL_CHANNELS = tuple(f"{k}_{d}" for k in _KINDS for d in DOF_NAMES) + ("dte", "mesh_force")
# what the housing path integrates: the bearing stations' displacement and velocity
_BEARING_CHANNELS = tuple(f"{k}_{d}" for k in ("disp", "vel") for d in GROUNDS)
_SPEED_SOURCE = "vel_theta1"  # what speed_rpm_actual is made of
_CHUNK_STEPS = 1 << 17  # steps per kernel call between progress-bar updates
OVERSAMPLE = 8  # internal samples per output sample ahead of the anti-alias filter
PASS_BAND, ANTI_ALIAS_CUTOFF, STOP_BAND = 0.35, 0.4, 0.45  # anti-alias filter edges, fractions of fs
_FIR_HALF = 32  # half length of the filter in output samples (513 taps at OVERSAMPLE = 8)
# Kaiser window for ~100 dB in the stop band: the accelerations carry mesh harmonics near the
# modes (up to 14.3 kHz) a thousand times stronger than the shaft-order lines a crack makes,
# and a mesh harmonic near fs folds onto exactly such a line (at 1000 rpm and fs = 20 kHz,
# 33 f_m = 19.8 kHz folds to 200 Hz = f_m - 24 f_s), so a Hamming window's 53 dB is not enough
_KAISER_BETA = 10.0


class SimulationDiverged(RuntimeError):
    """The state became non-finite during the integration."""


def _channel_codes(channels) -> tuple[np.ndarray, np.ndarray]:
    channels = tuple(channels)
    bad = [c for c in channels if c not in ALL_CHANNELS]
    if bad or not channels:
        raise ParameterError(
            f"channels = {list(channels)!r}: each must be one of disp_/vel_/acc_ + y1..y6 or "
            f"theta1..theta6, 'dte', 'mesh_force' or {' or '.join(map(repr, DRIVE_CHANNELS))} (unknown: {bad}); "
            "at least one"
        )
    kinds, dofs = [], []
    for c in channels:
        if c == "dte":
            kinds.append(_kernels.DTE), dofs.append(0)
        elif c == "mesh_force":
            kinds.append(_kernels.MESH_FORCE), dofs.append(0)
        else:
            kind, dof = c.split("_", 1)
            kinds.append(_KINDS[kind]), dofs.append(DOF_NAMES.index(dof))
    # unsigned indices spare the kernel numba's negative-index wraparound
    return np.array(kinds, dtype=np.int64), np.array(dofs, dtype=np.uint32)


def _kernel_channels(channels) -> tuple:
    """The engine's channels of a request: those not of the drive, and dtheta1/dt for ``speed_rpm_actual``
    (or when only drive channels are asked for)."""
    channels = tuple(channels)
    kernel = tuple(c for c in channels if c not in DRIVE_CHANNELS)
    if "speed_rpm_actual" in channels or (channels and not kernel):
        kernel += (_SPEED_SOURCE,)
    return kernel


def check_drive_and_load(load: LoadTorque | None, speed_loop_bandwidth_hz: float, fs_hz: float,
                         name: str = "speed_loop_bandwidth_hz") -> None:
    """Refuse a speed loop out of range, a load that fluctuates without it, or one faster than the record resolves.

    ``name`` is the speed loop's key in messages (``drive.speed_loop_bandwidth_hz`` from the
    configuration); the load's keys carry its ``prefix``.

    Raises
    ------
    ParameterError
        f_c outside [0, 50] Hz; a load that is not constant with f_c = 0 (its rigid-body rotation has
        no stiffness: the speed would drift); a load bandwidth above ``PASS_BAND`` fs_hz.
    """
    drive.check_bandwidth(speed_loop_bandwidth_hz, name)
    if load is None or load.is_constant:
        return
    if speed_loop_bandwidth_hz == 0.0:
        raise ParameterError(
            f"{name} = {speed_loop_bandwidth_hz!r} Hz with a load torque that fluctuates ({load.prefix}kind = "
            f"{load.kind}): allowed range (0, {drive.MAX_BANDWIDTH_HZ:g}] Hz, the drive's speed loop: the train's "
            "rigid-body rotation has no stiffness, and without the loop the speed would drift")
    check_range(f"{load.prefix}bandwidth_hz", load.bandwidth_hz, 0.0, PASS_BAND * fs_hz, unit="Hz",
                reason=f"the anti-alias filter's pass band at fs_hz = {fs_hz:g} Hz; a faster load is not "
                       "resolved by the record")


def check_operating_point(input_torque_Nm, speed_rpm, duration_s, fs_hz, transient_s, step_safety):
    """Refuse an operating point or sampling out of range (`ParameterError`), before any work.

    ``speed_rpm`` is a speed [rpm] or a :class:`gearlib.dynamics.speed_profile.SpeedProfile` (checked
    when it was made).
    """
    check_range("input_torque_Nm", input_torque_Nm, -1e5, 1e5, unit="N·m")
    as_profile(speed_rpm)
    check_range("duration_s", duration_s, 0.0, 1e4, low_open=True, unit="s")
    check_range("fs_hz", fs_hz, 0.0, 1e8, low_open=True, unit="Hz")
    check_range("transient_s", transient_s, 0.0, 1e4, unit="s")
    check_range("step_safety", step_safety, 0.0, 1.0, low_open=True)
    check_range("duration_s", duration_s, 1.0 / fs_hz, 1e4, unit="s",
                reason=f"a shorter record holds no sample at the output rate of {fs_hz:g} Hz")


def _check_tables(stiffness_N_per_m, static_error_m) -> None:
    k = np.asarray(stiffness_N_per_m, dtype=float)
    # zero is allowed (no pair in contact: a missing tooth), a table without any contact is not
    if k.ndim != 1 or k.size < 2 or not np.all(np.isfinite(k)) or not np.all(k >= 0) or not k.max() > 0:
        raise ParameterError("stiffness_N_per_m must be a 1-D table of at least 2 finite values "
                             "in the allowed range [0, inf) N/m, not all 0")
    if static_error_m is not None:
        e = np.asarray(static_error_m, dtype=float)
        if e.shape != k.shape or not np.all(np.isfinite(e)):
            raise ParameterError(f"static_error_m must hold {k.size} finite values [m] on the grid "
                                 "of stiffness_N_per_m")


def integrate(model: Model, x0: np.ndarray, dt: float, decim: int, skip: int, n_out: int,
              channels=DEFAULT_CHANNELS, progress: bool = False,
              average: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Run the RK4 engine: (skip + n_out) output periods of ``decim`` steps of ``dt`` from x0.

    No checks beyond the channel names: the caller chooses a stable step (:func:`simulate`
    does). Time is counted in the model's unit (s for SI models, 1/omega_n for the
    dimensionless form).

    Parameters
    ----------
    model : Model
    x0 : ndarray, shape (24,)
        Initial state (q, dq/dt) at time 0.
    dt : float
        Step.
    decim, skip, n_out : int
        Steps per output sample, output samples discarded, output samples kept.
    channels : sequence of str
        Output channels.
    progress : bool
        Show a tqdm progress bar (integration runs in chunks between its updates).
    average : bool
        Record each channel's mean over the ``decim`` steps centred on each output instant
        (integrate-and-dump) instead of its instantaneous value.

    Returns
    -------
    out : ndarray, shape (n_out, len(channels))
        Channel values at times (skip + k) decim dt.
    x : ndarray, shape (24,)
        State at the end.

    Raises
    ------
    SimulationDiverged
        The state became non-finite; the message gives the time and the component.
    """
    from tqdm.auto import tqdm

    kinds, dofs = _channel_codes(channels)
    out = np.zeros((n_out, kinds.size))
    x = np.array(x0, dtype=np.float64)
    p = model.kernel_args()
    table_steps = table_period_steps(model, dt)
    if model.uses_angle_kernel:
        motion, knots, sine = model.motion_args()
        load, loop = model.drive_args()

        def run(g, n):
            return _kernels.rk4_run_angle(x, g, n, decim, dt, skip, out, kinds, dofs, p, motion, knots, sine,
                                          average, table_steps, load, loop)
    else:
        def run(g, n):
            return _kernels.rk4_run(x, g, n, decim, dt, skip, out, kinds, dofs, p, average, table_steps)
    total = skip + n_out
    chunk = max(1, _CHUNK_STEPS // decim)
    with tqdm(total=total * decim, unit="step", unit_scale=True, disable=not progress,
              desc="RK4", leave=False) as bar:
        g = 0
        while g < total:
            n = min(chunk, total - g)
            status, period, index = run(g, n)
            if status:
                nd = len(DOF_NAMES)
                what = DOF_NAMES[index] if index < nd else f"d{DOF_NAMES[index - nd]}/dt"
                raise SimulationDiverged(
                    f"the state {what} became non-finite between t = {period * decim * dt:.9g} and "
                    f"{(period + 1) * decim * dt:.9g} (steps of {dt:.6g}); the step is too long for "
                    "this system or its parameters make it unstable"
                )
            g += n
            bar.update(n * decim)
    return out, x


def simulate(
    system: System,
    stiffness_N_per_m: np.ndarray,
    input_torque_Nm: float,
    speed_rpm: float,
    duration_s: float,
    fs_hz: float,
    transient_s: float,
    channels=DEFAULT_CHANNELS,
    dt_s: float | None = None,
    step_safety: float = 0.5,
    static_error_m: np.ndarray | None = None,
    progress: bool = False,
    anti_alias: bool = True,
    table_revolutions: int = 1,
    sensor: SensorPath | None = None,
    mesh_angle: str = "nominal",
    load: LoadTorque | None = None,
    speed_loop_bandwidth_hz: float = 0.0,
) -> pd.DataFrame:
    """Time response of the gear-rotor-bearing system, from rest in static equilibrium.

    Parameters
    ----------
    system : System
        Model parameters.
    stiffness_N_per_m : ndarray, shape (N,)
        Mesh stiffness k_m over ``table_revolutions`` pinion revolutions from angle 0, uniformly
        sampled [N/m].
    input_torque_Nm : float
        Input torque T_p [N·m]; the load torque is T_e = T_p z2 / z1.
    speed_rpm : float or SpeedProfile
        Pinion speed n [rpm], or its profile n(t) from time 0, the start of the transient
        (:mod:`gearlib.dynamics.speed_profile`).
    duration_s : float
        Recorded duration after the transient [s].
    fs_hz : float
        Output sampling rate [Hz].
    transient_s : float
        Discarded start [s].
    channels : sequence of str
        ``<kind>_<dof>`` (kind disp/vel/acc, dof y1..y6/theta1..theta6), ``dte`` (u, the
        relative displacement along the line of action including the static error [m]) and
        ``mesh_force`` (F_m [N]), and the drive's ``speed_rpm_actual`` [rpm] and
        ``load_torque_Nm`` [N·m] (module docstring).
    dt_s : float, optional
        Integration step [s]; must be RK4-stable and divide the internal sampling period
        1/(OVERSAMPLE fs) (1/fs without anti-aliasing). Default: derived (module doc).
    step_safety : float
        Fraction of the stability limit used for the derived step, in (0, 1].
    static_error_m : ndarray, shape (N,), optional
        Static transmission error added to u, on the grid of the stiffness [m].
    progress : bool
        Show a progress bar.
    anti_alias : bool
        Low-pass filter before sampling at fs (module doc); False gives instantaneous samples.
    table_revolutions : int
        Pinion revolutions the stiffness and static error tables span (their common period).
    sensor : gearlib.sensors.path.SensorPath, optional
        With a ``housing`` path: an ``acc_housing`` column [m/s^2], the housing acceleration
        the bearing forces drive (:mod:`gearlib.sensors.housing`; needs ``anti_alias``, as it runs on
        the internal grid ahead of the filter, and a transient in which the housing's modes
        settle). With ``tachometer``: a ``tacho`` column [V] from the pinion shaft's actual
        angle (:mod:`gearlib.sensors.tachometer`). Default: neither.
    mesh_angle : str
        Read the mesh tables at the pinion's ``"nominal"`` or ``"actual"`` angle
        (:mod:`gearlib.dynamics.model`).
    load : LoadTorque, optional
        The load torque's fluctuation about T_e0 (:mod:`gearlib.dynamics.load_torque`); default constant.
    speed_loop_bandwidth_hz : float
        Crossover f_c [Hz] of the drive's PI speed loop (:mod:`gearlib.dynamics.drive`), in [0, 50];
        0, the default, is the ideal feed-forward drive. A load that fluctuates needs f_c > 0.

    Returns
    -------
    DataFrame
        ``time_s`` [s] and one column per channel (SI units, :func:`gearlib.core.channels.channel_unit`), then the
        sensor channels, if any. The step
        used is in ``df.attrs["dt_s"]``, the filter's -6 dB frequency [Hz] in
        ``df.attrs["anti_alias_cutoff_hz"]``, the mesh angle and the speed profile's parameters in
        ``df.attrs["mesh_angle"]`` and ``df.attrs["speed_profile"]``, the load's and the speed
        loop's in ``df.attrs["load_torque"]`` and ``df.attrs["drive"]`` (f_c [Hz], K_p, K_i).

    Raises
    ------
    ParameterError
        Bad input, before any work; a speed above what the step allows
        (:func:`gearlib.dynamics.step.check_speed`) before the integration.
    SimulationDiverged
        The state became non-finite.
    """
    if not isinstance(system, System):
        raise ParameterError(f"system must be a gearlib.core.parameters.System, got {type(system).__name__}")
    check_operating_point(input_torque_Nm, speed_rpm, duration_s, fs_hz, transient_s, step_safety)
    _check_tables(stiffness_N_per_m, static_error_m)
    _channel_codes(_kernel_channels(channels))
    check_drive_and_load(load, speed_loop_bandwidth_hz, fs_hz)
    sensor = SensorPath() if sensor is None else sensor
    if sensor.housing:
        if not anti_alias:
            raise ParameterError("anti_alias = False: the housing path (sensor.housing) runs on the internal grid "
                                 "ahead of the anti-alias filter; allowed: True")
        check_resonances(sensor.housing.resonances, fs_hz, transient_s)
    model = build_model(system, stiffness_N_per_m, input_torque_Nm, speed_rpm, static_error_m,
                        table_revolutions=table_revolutions, mesh_angle=mesh_angle, load=load,
                        speed_loop_bandwidth_hz=speed_loop_bandwidth_hz)
    skip = round(transient_s * fs_hz)
    n_out = round(duration_s * fs_hz)
    channels = tuple(channels)
    kernel = _kernel_channels(channels)
    # the tacho reads the angle of its station, recorded as one more channel
    recorded = kernel + ((f"disp_{TACHO_DOF}",) if sensor.tachometer else ())
    if anti_alias:
        dt, decim = step_for_output(model, fs_hz * OVERSAMPLE, dt_s, step_safety)
        check_speed(model, dt)
        out = _filtered_run(model, dt, decim, skip, n_out, recorded, progress, sensor.housing)
    else:
        dt, decim = step_for_output(model, fs_hz, dt_s, step_safety)
        check_speed(model, dt)
        out, _ = integrate(model, model.static_state(), dt, decim, skip, n_out, recorded, progress)
    asked = [c for c in channels if c not in DRIVE_CHANNELS]
    df = pd.DataFrame(out[:, :len(asked)], columns=asked)
    time_s = (skip + np.arange(n_out)) / fs_hz
    drive_values = {
        "speed_rpm_actual": lambda: model.speed_profile.speed_rpm(time_s)
        + 60.0 / (2.0 * np.pi) * out[:, kernel.index(_SPEED_SOURCE, len(asked))],
        "load_torque_Nm": lambda: model.load.torque_Nm(time_s, load_torque_Nm(input_torque_Nm, system.gears)),
    }
    for i, c in enumerate(channels):  # in the requested order
        if c in DRIVE_CHANNELS:
            df.insert(i, c, drive_values[c]())
    if sensor.housing:
        df["acc_housing"] = out[:, -1]
    if sensor.tachometer:
        df["tacho"] = tacho_voltage(model.speed_profile.angle_rad(time_s) + out[:, len(kernel)])
    df.insert(0, "time_s", time_s)
    df.attrs["dt_s"] = dt
    df.attrs["mesh_angle"] = mesh_angle
    df.attrs["speed_profile"] = dict(model.speed_profile.parameters)
    df.attrs["load_torque"] = dict(model.load.parameters)
    df.attrs["drive"] = {"speed_loop_bandwidth_hz": float(speed_loop_bandwidth_hz),
                         "proportional_N_m_s_per_rad": model.drive_damping,
                         "integral_N_m_per_rad": model.drive_stiffness}
    df.attrs["anti_alias_cutoff_hz"] = ANTI_ALIAS_CUTOFF * fs_hz if anti_alias else None
    return df


@functools.cache
def anti_alias_filter() -> np.ndarray:
    """Taps of the linear-phase low-pass FIR filter applied at ``OVERSAMPLE`` fs.

    2 ``_FIR_HALF`` ``OVERSAMPLE`` + 1 taps, so its delay is a whole number of output samples
    (``scipy.signal.firwin2``, Kaiser window, beta = 10). Its gain is 1 / sinc²(f / (OVERSAMPLE
    fs)) up to ``PASS_BAND`` fs, undoing the droop of the triangular pre-average, falls through
    ``ANTI_ALIAS_CUTOFF`` fs to ``STOP_BAND`` fs and stays below about -100 dB beyond.
    Designed once per process (the array is read-only).
    """
    # scipy.signal is imported here, not with the module: it pulls in scipy.stats, about 40 %
    # of this module's import time, which users of channel_unit & co. need not pay
    from scipy.signal import firwin2

    numtaps = 2 * _FIR_HALF * OVERSAMPLE + 1
    # frequencies as fractions of the output rate fs; the filter runs at OVERSAMPLE fs
    # an ideal edge at the cutoff: the window spreads it over PASS_BAND .. STOP_BAND
    f_pass = np.linspace(0.0, ANTI_ALIAS_CUTOFF, 64)
    freq = np.concatenate([f_pass, [ANTI_ALIAS_CUTOFF, OVERSAMPLE / 2]])
    gain = np.concatenate([1.0 / np.sinc(f_pass / OVERSAMPLE) ** 2, [0.0, 0.0]])
    taps = firwin2(numtaps, freq, gain, fs=OVERSAMPLE, window=("kaiser", _KAISER_BETA))
    taps /= taps.sum()  # exactly unit gain at 0 Hz: means pass unchanged
    taps.flags.writeable = False
    return taps


def _filtered_run(model: Model, dt: float, decim: int, skip: int, n_out: int, channels,
                  progress: bool, housing=None) -> np.ndarray:
    """Integrate at OVERSAMPLE fs, low-pass filter and keep output samples skip .. skip + n_out.

    With a ``housing`` path (gearlib.sensors.path.HousingPath) a last column, the housing
    acceleration, is added: computed on the internal grid from t = 0 (the housing starts at
    rest with the machine) and then filtered like the others.
    """
    from scipy.signal import upfirdn

    r, pad = OVERSAMPLE, _FIR_HALF
    lead = skip if housing else min(skip, pad)  # filter memory available from the transient
    recorded = tuple(channels) + (_BEARING_CHANNELS if housing else ())
    raw, _ = integrate(model, model.static_state(), dt, decim, (skip - lead) * r,
                       (lead + n_out + pad) * r, recorded, progress, average=True)
    if housing:
        nc, nb = len(channels), len(GROUNDS)
        # the configured bearings' forces only (GROUNDS are y1, y3, y4, y6: station i is y<i>)
        on = np.array([int(g[1:]) in housing.bearings for g in GROUNDS], dtype=float)
        force = bearing_force_N(raw[:, nc:nc + nb], raw[:, nc + nb:], on * model.ground_stiffness,
                                on * model.ground_damping)
        raw = np.column_stack([raw[:, :nc], housing_acceleration(force, 1.0 / (dt * decim), housing.resonances)])
    # the filter reads pad output periods before the record: without enough transient it reads
    # the start state, which is static equilibrium; the housing's longer lead is dropped
    raw = np.pad(raw[max(lead - pad, 0) * r:], ((max(pad - lead, 0) * r, 0), (0, 0)), mode="edge")
    # raw row j is internal sample (skip - pad) r + j; the filter delays by pad r samples
    return upfirdn(anti_alias_filter(), raw, up=1, down=r, axis=0)[2 * pad:2 * pad + n_out]
