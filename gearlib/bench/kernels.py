"""The angle-indexed RK4 kernel against the constant-speed one, side by side in one process (CLI ``gearlib bench --mesh-angle``).

Every variant integrates the default system (healthy mesh stiffness table, T_p = 40 N·m, 1000 rpm
at the start) from the same static equilibrium over the same span, as :func:`gearlib.dynamics.simulate.simulate`
runs it: on the anti-alias filter's grid (``OVERSAMPLE`` fs) with the triangular pre-average, the
default step and the default signal channels. The variants:

``nominal``
    the constant-speed kernel at the nominal angle (:func:`gearlib.dynamics._kernels.rk4_run`):
    the engine every run used before the angle-indexed mesh, and still the default;
``actual``
    the angle-indexed kernel (``rk4_run_angle``) at the pinion's actual angle, constant speed;
``ramp``, ``sinusoidal``
    the same with the speed rising 1000 -> 1500 rpm over the span, or fluctuating by 10 % at 50 Hz;
``random_load``
    the angle-indexed kernel at the nominal angle and constant speed with a random load torque
    (rms 10 % of T_e0, bandwidth 50 Hz, :mod:`gearlib.dynamics.load_torque`) held by a 20 Hz speed
    loop (:mod:`gearlib.dynamics.drive`): the load table's look-up and the loop's torque at every stage.

They run interleaved, ``repeats`` rounds of every variant in turn after a warm-up, and the best
CPU time of each counts, so a load that comes and goes on a shared machine slows rounds rather
than one variant. The ratio is the angle-indexed variant's CPU time per step over the nominal
kernel's.
"""

from __future__ import annotations

import os
import time

import numpy as np

from gearlib.core.channels import DEFAULT_CHANNELS
from gearlib.core.parameters import System, load_config
from gearlib.core.seeds import load_seed
from gearlib.dynamics import load_torque, speed_profile
from gearlib.dynamics.model import build_model
from gearlib.dynamics.simulate import OVERSAMPLE, integrate
from gearlib.dynamics.step import step_for_output
from gearlib.physics.stiffness_table import stiffness_table_from_config

VARIANTS = ("nominal", "actual", "ramp", "sinusoidal", "random_load")


def _models(system: System, stiffness: np.ndarray, span_s: float) -> dict:
    """The model of each variant (:data:`VARIANTS`)."""
    torque, speed = 40.0, 1000.0
    profiles = {
        "nominal": speed, "actual": speed,
        "ramp": speed_profile.ramp(speed, 1.5 * speed, 0.0, span_s),
        "sinusoidal": speed_profile.sinusoidal(speed, 0.1 * speed, 50.0),
    }
    models = {name: build_model(system, stiffness, torque, profile, mesh_angle="nominal" if name == "nominal" else "actual")
              for name, profile in profiles.items()}
    load = load_torque.random(0.1, 50.0, span_s + 1.0 / 50.0, load_seed(0, 0.0, torque, speed))
    models["random_load"] = build_model(system, stiffness, torque, speed, load=load, speed_loop_bandwidth_hz=20.0)
    return models


def run_kernel_benchmark(span_s: float = 0.05, fs_hz: float = 20000.0, repeats: int = 9) -> dict:
    """Steps per CPU second of each variant and their ratios to the nominal kernel (module docstring).

    Parameters
    ----------
    span_s : float
        Integrated time span of each run [s].
    fs_hz : float
        Output rate [Hz]; the kernels run at ``OVERSAMPLE`` times it.
    repeats : int
        Rounds of every variant; the best CPU time of each counts.

    Returns
    -------
    dict
        ``dt_s``, ``steps`` (per run), ``repeats``, ``cpus``; per variant ``<name>_cpu_s`` (best),
        ``<name>_steps_per_s``; per angle-indexed variant ``<name>_ratio``, its CPU time over the
        nominal kernel's; ``load_average_start`` and ``load_average_end`` (1 minute).
    """
    config = load_config()
    system = System.from_config(config)
    stiffness = stiffness_table_from_config(config, 0.0)["mesh_stiffness_N_per_m"].to_numpy()
    models = _models(system, stiffness, span_s)
    dt, decim = step_for_output(models["nominal"], fs_hz * OVERSAMPLE, None, config["simulation"]["step_safety"])
    n_out = round(span_s * fs_hz * OVERSAMPLE)
    starts = {name: model.static_state() for name, model in models.items()}
    result = {"dt_s": dt, "steps": n_out * decim, "repeats": repeats, "cpus": len(os.sched_getaffinity(0)),
              "load_average_start": os.getloadavg()[0]}
    for name, model in models.items():  # load the compiled kernels
        integrate(model, starts[name], dt, decim, 0, 2, DEFAULT_CHANNELS, average=True)
    best = dict.fromkeys(models, np.inf)
    for _ in range(repeats):
        for name, model in models.items():
            t0 = time.process_time()
            integrate(model, starts[name], dt, decim, 0, n_out, DEFAULT_CHANNELS, average=True)
            best[name] = min(best[name], time.process_time() - t0)
    for name in models:
        result[f"{name}_cpu_s"] = best[name]
        result[f"{name}_steps_per_s"] = result["steps"] / best[name]
        if name != "nominal":
            result[f"{name}_ratio"] = best[name] / best["nominal"]
    result["load_average_end"] = os.getloadavg()[0]
    return result


def format_kernel_benchmark(result: dict) -> str:
    """Human-readable summary of :func:`run_kernel_benchmark`."""
    r = result
    lines = [f"RK4 kernels side by side, default system from 1000 rpm, {r['steps']} steps of {r['dt_s']:.4g} s a run, "
             f"best CPU time of {r['repeats']} interleaved rounds ({r['cpus']} CPUs, load "
             f"{r['load_average_start']:.1f} -> {r['load_average_end']:.1f})"]
    for name in VARIANTS:
        ratio = "" if name == "nominal" else f": {r[f'{name}_ratio']:.3f} x the nominal kernel's time"
        lines.append(f"  {name:<11} {r[f'{name}_cpu_s'] * 1e3:7.2f} ms = {r[f'{name}_steps_per_s'] / 1e6:.2f} M steps/s"
                     + ratio)
    return "\n".join(lines)
