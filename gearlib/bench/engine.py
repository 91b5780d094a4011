"""The RK4 engine against scipy's ``solve_ivp`` on the same model (CLI ``gearlib bench``).

All three integrators run in one process on the default system (healthy mesh stiffness table,
T_p = 40 N·m, 1000 rpm) over the same time span from the same static equilibrium, and
``solve_ivp`` calls the same jitted right-hand side as the engine, so the time ratio measures
the integrators, not Python overhead in the model. Speeds and ratios use the CPU time of this
process (one core: the engine is single-threaded), which a shared machine disturbs far less
than wall time; wall-time figures are reported beside them. Accuracy is measured against a
DOP853 reference at rtol = 1e-12 (the largest error of any state component over the span,
relative to that component's range); each scipy method runs at the loosest tolerance (of
1e-6, 3e-7, ... 1e-10) whose error is no larger than the engine's at its default step. Times are the
best of several repeats (the machine may be shared). Compile time is measured in a fresh
process with an empty numba cache.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

from gearlib.core.parameters import System, load_config
from gearlib.dynamics import _kernels
from gearlib.dynamics.model import DOF_NAMES, N_DOF, build_model
from gearlib.dynamics.simulate import integrate, simulate
from gearlib.dynamics.step import step_for_output
from gearlib.physics.stiffness_table import stiffness_table_from_config

_RTOLS = (1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10)
_STATE_CHANNELS = tuple(f"disp_{d}" for d in DOF_NAMES) + tuple(f"vel_{d}" for d in DOF_NAMES)
_COMPILE_SCRIPT = """
import time, numpy as np
from gearlib.core.parameters import System, load_config
from gearlib.dynamics.model import build_model
from gearlib.dynamics.simulate import integrate
model = build_model(System.from_config(load_config()), np.full(36, 2.747e8), 40.0, 1000.0)
t0 = time.perf_counter()
integrate(model, model.static_state(), 1e-7, 10, 0, 2, ("acc_y1", "dte", "mesh_force"))
print(time.perf_counter() - t0)
"""


def _best_time(fn, repeats: int) -> tuple[float, float, object]:
    """Best CPU time [s] and best wall time [s] of ``repeats`` calls, and the last result."""
    cpu, wall, result = np.inf, np.inf, None
    for _ in range(repeats):
        c0, w0 = time.process_time(), time.perf_counter()
        result = fn()
        cpu = min(cpu, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - w0)
    return cpu, wall, result


def _compile_seconds() -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        env.pop("NUMBA_DISABLE_JIT", None)
        run = subprocess.run([sys.executable, "-c", _COMPILE_SCRIPT], env=env, check=True,
                             capture_output=True, text=True)
    return float(run.stdout.strip().splitlines()[-1])


def _relative_error(y: np.ndarray, ref: np.ndarray) -> float:
    """Largest error of any state component over the span, relative to that component's range."""
    scale = np.abs(ref).max(axis=1, keepdims=True)
    return float((np.abs(y - ref) / scale).max())


def run_benchmark(span_s: float = 0.01, fs_hz: float = 20000.0, repeats: int = 5) -> dict:
    """Run the benchmark and return its measured figures.

    Parameters
    ----------
    span_s : float
        Integrated time span [s].
    fs_hz : float
        Output sampling rate [Hz] (sets the output instants of every method).
    repeats : int
        Repeats of the engine runs (scipy runs: max(1, repeats // 2)); the best time counts.

    Returns
    -------
    dict
        ``rk4_steps_per_s`` (engine steps per CPU second, one core), ``speedup_vs_rk45`` and
        ``speedup_vs_dop853`` (scipy CPU time / engine CPU time, same span), ``compile_s``
        (numba compile of the engine in a fresh process), ``peak_rss_mb`` (peak resident memory
        of this process), and the figures behind them: step, steps, times, tolerances, errors,
        and ``simulate_1s_s`` (wall time of a 1 s :func:`gearlib.dynamics.simulate.simulate` at the
        default step, after compilation).
    """
    config = load_config()
    system = System.from_config(config)
    stiffness = stiffness_table_from_config(config, 0.0)["mesh_stiffness_N_per_m"].to_numpy()
    torque, speed = 40.0, 1000.0
    model = build_model(system, stiffness, torque, speed)
    x0 = model.static_state()
    dt, decim = step_for_output(model, fs_hz, None, config["simulation"]["step_safety"])
    n_out = round(span_s * fs_hz)
    t_out = np.arange(n_out) / fs_hz

    integrate(model, x0, dt, decim, 0, 2, _STATE_CHANNELS)  # load the compiled kernels
    rk4_cpu, rk4_wall, (rk4_out, _) = _best_time(
        lambda: integrate(model, x0, dt, decim, 0, n_out, _STATE_CHANNELS), repeats)

    p = model.kernel_args()

    def rhs(t, y):
        dy = np.empty(2 * N_DOF)
        _kernels.rhs(t, y, dy, p)
        return dy

    def scipy_run(method, rtol):
        return solve_ivp(rhs, (0.0, t_out[-1]), x0, method=method, rtol=rtol, atol=1e-15, t_eval=t_out)

    ref = scipy_run("DOP853", 1e-12).y
    rk4_err = _relative_error(rk4_out.T, ref)
    steps = n_out * decim
    result = {
        "span_s": span_s,
        "dt_s": dt,
        "rk4_steps": steps,
        "rk4_cpu_s": rk4_cpu,
        "rk4_wall_s": rk4_wall,
        "rk4_steps_per_s": steps / rk4_cpu,
        "rk4_steps_per_wall_s": steps / rk4_wall,
        "rk4_rel_error": rk4_err,
    }
    for method in ("RK45", "DOP853"):
        for rtol in _RTOLS:
            sol = scipy_run(method, rtol)
            err = _relative_error(sol.y, ref)
            if err <= rk4_err:
                break
        cpu, wall, sol = _best_time(lambda: scipy_run(method, rtol), max(1, repeats // 2))  # ~0.5 s a run
        key = method.lower()
        result.update({
            f"{key}_rtol": rtol,
            f"{key}_rel_error": err,
            f"{key}_cpu_s": cpu,
            f"{key}_wall_s": wall,
            f"{key}_nfev": int(sol.nfev),
            f"speedup_vs_{key}": cpu / rk4_cpu,
            f"speedup_vs_{key}_wall": wall / rk4_wall,
        })
    _, sim_wall, _ = _best_time(lambda: simulate(system, stiffness, torque, speed, 1.0, fs_hz, 0.0,
                                                 step_safety=config["simulation"]["step_safety"]), 3)
    result["simulate_1s_s"] = sim_wall
    result["compile_s"] = _compile_seconds()
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return result


def format_benchmark(result: dict) -> str:
    """Human-readable summary of :func:`run_benchmark`'s figures."""
    r = result
    lines = [
        f"RK4 engine vs scipy solve_ivp: default system, {r['span_s']:g} s span, same jitted RHS, "
        "best CPU (wall) times",
        f"  RK4     dt = {r['dt_s']:.4g} s, {r['rk4_steps']} steps: {r['rk4_cpu_s'] * 1e3:.2f} ms "
        f"({r['rk4_wall_s'] * 1e3:.2f} ms) = {r['rk4_steps_per_s'] / 1e6:.2f} M steps/s "
        f"({r['rk4_steps_per_wall_s'] / 1e6:.2f}); rel. error {r['rk4_rel_error']:.2g}",
    ]
    for method in ("RK45", "DOP853"):
        k = method.lower()
        lines.append(
            f"  {method:<7} rtol = {r[f'{k}_rtol']:.0e}: {r[f'{k}_cpu_s']:.3f} s ({r[f'{k}_wall_s']:.3f} s), "
            f"{r[f'{k}_nfev']} RHS calls, rel. error {r[f'{k}_rel_error']:.2g} -> RK4 is "
            f"{r[f'speedup_vs_{k}']:.0f}x ({r[f'speedup_vs_{k}_wall']:.0f}x) faster")
    lines += [
        f"  1 s simulation at the default step: {r['simulate_1s_s']:.3f} s wall",
        f"  numba compile (fresh cache): {r['compile_s']:.2f} s; peak RSS {r['peak_rss_mb']:.0f} MB",
    ]
    return "\n".join(lines)
