"""Benchmarks of the workflow's jobs: start-up against work, and the batch engine (CLI ``gearlib bench --pipeline``, ``--batch``)."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from gearlib.core.io import write_parquet
from gearlib.core.parameters import load_config
from gearlib.core.variants import variant_config
from gearlib.dynamics import _kernels
from gearlib.dynamics.variation import simulate_runs, simulate_specimen
from gearlib.physics.stiffness_table import stiffness_table_from_config
from gearlib.data.jobs import job_runs

# A job of the workflow in a fresh interpreter, timing its phases: the wall time since the parent
# spawned it and this process's CPU time (all threads) at each mark. Stage "runs" is the workflow's
# job (gearlib.data.jobs.write_runs: every run of a crack depth, signals then features); "simulate"
# and "features" are the two jobs per grid point the workflow ran before.
_JOB_SCRIPT = r"""
import json, resource, sys, time
spawned = float(sys.argv[2])
marks = []
def mark(name):
    r = resource.getrusage(resource.RUSAGE_SELF)
    marks.append((name, time.time() - spawned, r.ru_utime + r.ru_stime))
mark("interpreter")
import snakemake.script  # what Snakemake's preamble imports in every script job
mark("snakemake_preamble")
job = json.load(open(sys.argv[1]))
config, stage = job["config"], job["stage"]
import numpy as np
import pandas as pd
import gearlib.core.io
if stage != "features":
    import scipy.signal  # the anti-alias filter's, imported at the first run
    import gearlib.dynamics.simulate, gearlib.dynamics.variation
if stage != "simulate":
    import gearlib.signals.features  # the condition indicators', imported at the first run
    import gearlib.data.runs
if stage == "runs":
    import gearlib.data.jobs
mark("imports")
if stage != "features":
    from gearlib.dynamics.model import build_model
    from gearlib.core.parameters import System
    from gearlib.dynamics.simulate import integrate
    model = build_model(System.from_config(config), np.full(36, 2.747e8), 40.0, 1000.0)
    integrate(model, model.static_state(), 1e-7, 10, 0, 2, ("acc_y1",), average=True)
mark("kernel_load")  # numba loads the RK4 kernel from its cache (none in a features job)
q = job["crack_depth_mm"]
if stage == "features":
    for path in job["signals"]:
        gearlib.core.io.read_metadata(path), pd.read_parquet(path)
else:
    table = pd.read_parquet(job["stiffness"])
mark("read")
runs = [tuple(run[1:4]) for run in job["runs"]]
if stage == "runs":
    for _ in gearlib.data.jobs.write_runs(config, config, table, q, runs, job["signals"], job["features"],
                                          job["windows"], job["records"], job["threads"]):
        pass
elif stage == "simulate":
    from gearlib.core.channels import channel_unit
    for run, path in zip(job["runs"], job["signals"]):
        signals, metadata = gearlib.dynamics.variation.simulate_specimen(config, table, *run)
        gearlib.core.io.write_parquet(signals, path, metadata=metadata,
                                      units={c: channel_unit(c) for c in signals.columns})
else:
    for paths in zip(job["signals"], job["features"], job["windows"], job["records"]):
        gearlib.data.runs.write_run_tables(*paths, config)
mark("work")
print(json.dumps(marks))
"""

STARTUP_PHASES = ("interpreter", "snakemake_preamble", "imports", "kernel_load")
"""The phases of a job before its first piece of work: what more work per job amortises."""


def _job_runs(config: dict, crack_depth_mm: float, points) -> list[tuple]:
    """The workflow's runs (:func:`gearlib.data.jobs.job_runs`) at ``points`` of one crack depth."""
    return job_runs(config, crack_depth_mm,
                    [(T, n, r) for T, n in points for r in range(config["specimens"]["count"])])


def _first_variant(config: dict) -> dict:
    """The configuration of the first dataset variant it lists (the workflow's first simulate jobs)."""
    return variant_config(config, config["variants"][0])


def _grid_points(config: dict) -> list[tuple[float, float]]:
    """(input torque, speed) of every operating point of the grid, in the workflow's order."""
    g = config["grid"]
    return [(float(T), float(n)) for T in sorted(g["input_torque_Nm"]) for n in sorted(g["speed_rpm"])]


def _time_job(job: dict, folder: str) -> dict:
    """Run one job in a fresh interpreter; its phases' wall and CPU times [s]."""
    import json

    path = os.path.join(folder, f"{job['stage']}.json")
    with open(path, "w") as fh:
        json.dump(job, fh)
    spawned = time.time()
    run = subprocess.run([sys.executable, "-c", _JOB_SCRIPT, path, repr(spawned)], check=True,
                         capture_output=True, text=True)
    wall = time.time() - spawned
    marks = json.loads(run.stdout.strip().splitlines()[-1])
    phases, w0, c0 = {}, 0.0, 0.0
    for name, w, c in marks:
        phases[name] = {"wall_s": w - w0, "cpu_s": c - c0}
        w0, c0 = w, c
    startup_wall = sum(phases[p]["wall_s"] for p in STARTUP_PHASES)
    startup_cpu = sum(phases[p]["cpu_s"] for p in STARTUP_PHASES)
    cpu = marks[-1][2]
    return {
        "stage": job["stage"], "runs": len(job["runs"]), "threads": job["threads"], "phases": phases,
        "wall_s": wall, "cpu_s": cpu, "startup_wall_s": startup_wall, "startup_cpu_s": startup_cpu,
        "startup_fraction_wall": startup_wall / wall, "startup_fraction_cpu": startup_cpu / cpu,
    }


def run_pipeline_benchmark(config_path=None, threads: int = 2) -> dict:
    """Where the time of the workflow's per-run jobs goes, two job layouts side by side in one run.

    Each job runs in a fresh interpreter as Snakemake starts it, on the runs of the grid's
    deepest crack depth. ``crack_depth``: the workflow's one job for every operating point and
    specimen of that crack depth (signals on ``threads`` threads, then features and windows).
    ``grid_point``: the layout before, a simulate job and a features job for the specimens of
    one operating point (the middle one of the grid's order), single-threaded.

    Returns
    -------
    dict
        Per layout, a list of its jobs, each with its stage, runs, threads, the wall and CPU
        time [s] of each phase (``interpreter``, ``snakemake_preamble``, ``imports``,
        ``kernel_load``: the start-up, :data:`STARTUP_PHASES`; then ``read`` and ``work``, the
        work with its writing), the job's wall and CPU time and the start-up's share of both
        (``startup_fraction_wall``, ``startup_fraction_cpu``); per layout also ``runs_per_cpu_s``
        and ``runs_per_wall_s`` over its jobs. CPU times are robust to a shared machine; wall
        times are not (``load_average`` gives the machine's 1-minute load when it ended).
    """
    config = _first_variant(load_config(config_path))
    q = max(float(v) for v in config["grid"]["crack_depth_mm"])
    points = _grid_points(config)
    middle = points[len(points) // 2 : len(points) // 2 + 1]
    layouts = {"grid_point": (middle, ["simulate", "features"], 1), "crack_depth": (points, ["runs"], threads)}
    result = {"crack_depth_mm": q, "cpus": len(os.sched_getaffinity(0))}
    with tempfile.TemporaryDirectory() as folder:
        stiffness = os.path.join(folder, "stiffness.parquet")
        write_parquet(stiffness_table_from_config(config, q * 1e-3), stiffness)
        for layout, (where, stages, n_threads) in layouts.items():
            runs = _job_runs(config, q, where)
            files = {kind: [os.path.join(folder, f"{layout}_{i}_{kind}.parquet") for i in range(len(runs))]
                     for kind in ("signals", "features", "windows", "records")}
            jobs = [_time_job({"stage": stage, "config": config, "crack_depth_mm": q, "stiffness": stiffness,
                               "runs": runs, "threads": n_threads, **files}, folder) for stage in stages]
            result[layout] = {
                "jobs": jobs,
                "runs_per_cpu_s": len(runs) / sum(j["cpu_s"] for j in jobs),
                "runs_per_wall_s": len(runs) / sum(j["wall_s"] for j in jobs),
            }
    result["load_average"] = os.getloadavg()[0]
    return result


def format_pipeline_benchmark(result: dict) -> str:
    """Human-readable summary of :func:`run_pipeline_benchmark`."""
    lines = [f"Workflow jobs at crack depth {result['crack_depth_mm']:g} mm, each in a fresh interpreter "
             f"({result['cpus']} CPUs, load {result['load_average']:.1f}): start-up (interpreter, Snakemake "
             "preamble, imports, numba cache) against the whole job"]
    for layout in ("grid_point", "crack_depth"):
        for r in result[layout]["jobs"]:
            lines.append(
                f"  {layout:<11} {r['stage']:<8} {r['runs']:>3} runs, {r['threads']} thread(s): wall {r['wall_s']:6.2f} s, "
                f"start-up {r['startup_wall_s']:5.2f} s = {100 * r['startup_fraction_wall']:3.0f} %; CPU "
                f"{r['cpu_s']:6.2f} s, start-up {r['startup_cpu_s']:5.2f} s = {100 * r['startup_fraction_cpu']:3.0f} %")
        lines.append(f"  {layout:<11} {result[layout]['runs_per_cpu_s']:.2f} runs per CPU second, "
                     f"{result[layout]['runs_per_wall_s']:.2f} per wall second")
    return "\n".join(lines)


def run_batch_benchmark(config_path=None, runs: int = 8, threads: int = 2, repeats: int = 3) -> dict:
    """Runs per second of the batch engine against the same runs one by one, in one process.

    ``runs`` workflow runs of the grid's deepest crack depth (its operating points in order,
    every specimen) are simulated by :func:`gearlib.dynamics.variation.simulate_runs` on ``threads``
    threads and one after the other with :func:`gearlib.dynamics.variation.simulate_specimen`,
    alternately, ``repeats`` times each after a warm-up (the best wall time of each counts).
    Both give bit-identical results (tests/test_variation.py).

    On a machine shared with other work the speed-up measures the cores this process could get,
    not the engine, so two load-independent figures come with it: ``gil_free_share``, the share
    of a run's CPU time spent where the GIL is released (the RK4 kernel and scipy's
    ``upfirdn``), measured in the same process, and ``amdahl_bound``, the speed-up it allows on
    ``threads`` free cores, 1 / ((1 - f) + f / threads).

    Returns
    -------
    dict
        ``runs``, ``threads``, ``cpus``, ``one_by_one_wall_s`` and ``batch_wall_s`` (best),
        ``one_by_one_runs_per_s``, ``batch_runs_per_s``, ``speedup`` (their ratio),
        ``gil_free_share``, ``amdahl_bound`` and ``load_average`` (1 minute, at the end).
    """
    config = _first_variant(load_config(config_path))
    q = max(float(v) for v in config["grid"]["crack_depth_mm"])
    batch = _job_runs(config, q, _grid_points(config))[:runs]
    table = stiffness_table_from_config(config, q * 1e-3)
    simulate_specimen(config, table, *batch[0])  # load the kernels
    serial_wall = batch_wall = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for run in batch:
            simulate_specimen(config, table, *run)
        serial_wall = min(serial_wall, time.perf_counter() - t0)
        t0 = time.perf_counter()
        for _ in simulate_runs(config, table, batch, threads=threads):
            pass
        batch_wall = min(batch_wall, time.perf_counter() - t0)
    share = _gil_free_share(config, table, batch)
    return {
        "crack_depth_mm": q, "runs": len(batch), "threads": threads, "cpus": len(os.sched_getaffinity(0)),
        "one_by_one_wall_s": serial_wall, "batch_wall_s": batch_wall,
        "one_by_one_runs_per_s": len(batch) / serial_wall, "batch_runs_per_s": len(batch) / batch_wall,
        "speedup": serial_wall / batch_wall, "gil_free_share": share,
        "amdahl_bound": 1.0 / ((1.0 - share) + share / threads), "load_average": os.getloadavg()[0],
    }


def _gil_free_share(config: dict, table, runs) -> float:
    """Share of the CPU time of ``runs``, one by one, spent in the RK4 kernel and ``upfirdn``.

    Both are timed through wrappers put in place of the module attributes that
    :func:`gearlib.dynamics.simulate.integrate` and the anti-alias filter call, for this measurement only.
    """
    import scipy.signal

    spent = [0.0]

    def timed(fn):
        def wrapper(*args, **kwargs):
            t0 = time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[0] += time.process_time() - t0
        return wrapper

    kernel, upfirdn = _kernels.rk4_run, scipy.signal.upfirdn
    _kernels.rk4_run, scipy.signal.upfirdn = timed(kernel), timed(upfirdn)
    try:
        t0 = time.process_time()
        for run in runs:
            simulate_specimen(config, table, *run)
        total = time.process_time() - t0
    finally:
        _kernels.rk4_run, scipy.signal.upfirdn = kernel, upfirdn
    return spent[0] / total


def format_batch_benchmark(result: dict) -> str:
    """Human-readable summary of :func:`run_batch_benchmark`."""
    r = result
    return (f"Batch engine, {r['runs']} runs at crack depth {r['crack_depth_mm']:g} mm, {r['threads']} threads on "
            f"{r['cpus']} CPUs: {r['batch_runs_per_s']:.2f} runs/s against {r['one_by_one_runs_per_s']:.2f} one by one "
            f"({r['batch_wall_s']:.2f} s vs {r['one_by_one_wall_s']:.2f} s): {r['speedup']:.2f}x at load "
            f"{r['load_average']:.1f}; {100 * r['gil_free_share']:.0f} % of a run's CPU time is GIL-free, which "
            f"bounds the speed-up on {r['threads']} free cores at {r['amdahl_bound']:.2f}x")
