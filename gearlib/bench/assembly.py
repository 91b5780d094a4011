"""Peak memory of the dataset assembly against the number of runs (CLI ``gearlib bench --assembly``).

Synthetic per-run features, windows and records files (:func:`write_synthetic_runs`: the shapes of the
configuration's, random values) are assembled by :func:`gearlib.data.assembly.build_dataset` in a fresh
interpreter, for N and k·N runs; the interpreter reports its peak resident set size
(``VmHWM`` of ``/proc/self/status``: ``ru_maxrss`` would report a larger parent's, which Linux carries
over fork and exec), before and after the assembly. For comparison a fresh interpreter is measured holding
every run's windows at once (one :func:`pandas.concat`, what an in-memory assembly holds at least).
A streaming assembly's peak does not grow with the runs; the concatenation's grows with their windows.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from gearlib.core.channels import DEFAULT_CHANNELS, channel_unit
from gearlib.core.io import write_parquet
from gearlib.core.noise_levels import snr_label
from gearlib.core.parameters import GearPair, check_range, load_config
from gearlib.data.runs import run_key
from gearlib.data.schema import WINDOW_UNITS, feature_units, record_units
from gearlib.physics.faults import run_fault
from gearlib.physics.gear_errors import draw_ideal
from gearlib.signals.features import FEATURE_NAMES
from gearlib.signals.records import average_ladder

# A fresh interpreter: imports, then (mode "stream") the assembly of the runs of a JSON list of
# paths, or (mode "concat") every windows file held at once; its peak RSS at both marks and, with
# "trace", the peaks of what Python (numpy included) and Arrow allocated: exact, where the RSS also
# holds what the allocators keep of freed memory.
_CHILD = r"""
import json, sys, time, tracemalloc
import pandas as pd
import pyarrow as pa
from gearlib.data.assembly import build_dataset
def peak_kib():
    with open("/proc/self/status") as fh:
        return int(next(line for line in fh if line.startswith("VmHWM:")).split()[1])
job = json.load(open(sys.argv[1]))
before = peak_kib()
if job["trace"]:
    tracemalloc.start()
arrow_before = pa.total_allocated_bytes()
start = time.perf_counter()
if job["mode"] == "stream":
    build_dataset(job["features"], job["windows"], job["records"], job["out"], job["config"])
else:
    held = pd.concat([pd.read_parquet(p) for p in job["windows"]], ignore_index=True)
seconds = time.perf_counter() - start
traced = tracemalloc.get_traced_memory()[1] if job["trace"] else None
print(json.dumps({"imports_kib": before, "peak_kib": peak_kib(),
                  "seconds": seconds, "python_peak_bytes": traced,
                  "arrow_peak_bytes": pa.default_memory_pool().max_memory() - arrow_before}))
"""


def _run(i: int, variants: list[str], grid: dict[str, Any]) -> dict[str, Any]:
    """The ``i``-th synthetic run: the grid's points in turn, the specimen counting the passes over it."""
    points = [(v, q, t, n) for v in variants for q in grid["crack_depth_mm"] for t in grid["input_torque_Nm"]
              for n in grid["speed_rpm"]]
    variant, q, torque, speed = points[i % len(points)]
    return {"variant": variant, "crack_depth_mm": float(q), "input_torque_Nm": float(torque),
            "speed_rpm": float(speed), "specimen": i // len(points)}


def write_synthetic_runs(folder: str | Path, n_runs: int, config: dict[str, Any] | None = None,
                         revolutions_per_window: int | None = None, seed: int = 0) -> dict[str, list[Path]]:
    """Write ``n_runs`` runs' features, windows and records files as the workflow's jobs would.

    Each run has the configuration's windows (``features.windows_per_run`` windows of
    ``revolutions_per_window`` revolutions, default ``features.revolutions_per_window``, at
    ``simulation.fs_hz``) on the default channels at every SNR level, and its records on
    ``features.record_channels`` for every N of the averaging ladder (a 1024-point average each); the
    values are random (finite) and the metadata that of a healthy or cracked run of the grid.

    Returns
    -------
    dict
        ``features``, ``windows``, ``records``: the files, in run order.
    """
    config = config or load_config()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    feat, fs = config["features"], float(config["simulation"]["fs_hz"])
    revolutions = revolutions_per_window or int(feat["revolutions_per_window"])
    levels = [snr_label(s) for s in config["noise"]["snr_db"]]
    gears = GearPair.default()
    ratio = config["gear_pair"]["teeth_gear"] / config["gear_pair"]["teeth_pinion"]  # T_e = T_p z2 / z1
    errors = draw_ideal(np.random.SeedSequence(seed), gears, 1e-8).summary(gears)
    rng = np.random.default_rng(seed)
    out: dict[str, list[Path]] = {"features": [], "windows": [], "records": []}
    for i in range(n_runs):
        run = {**_run(i, list(config["variants"]), config["grid"]), "fs_hz": fs}
        keys = {"run_id": run_key(run), "variant": run["variant"], **run_fault(run["crack_depth_mm"]),
                "crack_depth_mm": run["crack_depth_mm"], "input_torque_Nm": run["input_torque_Nm"],
                "speed_rpm": run["speed_rpm"], "profile": "constant", "specimen": np.int32(run["specimen"])}
        samples = round(fs * 60.0 / run["speed_rpm"] * revolutions)
        rows = [{**keys, "noise_level": lv, "channel": c, "window_id": np.int32(w)}
                for lv in levels for c in DEFAULT_CHANNELS for w in range(int(feat["windows_per_run"]))]
        values = {n: rng.standard_normal(len(rows)) for n in FEATURE_NAMES}
        windows = pd.DataFrame(rows).assign(
            start_sample=[r["window_id"] * samples for r in rows], fs_hz=fs,
            samples=list(rng.standard_normal((len(rows), samples), dtype=np.float32)))
        ladder = average_ladder(int(feat["record_revolutions"]))
        record_rows = [{**keys, "noise_level": lv, "channel": c, "revolutions_averaged": np.int32(n)}
                       for lv in levels for c in feat["record_channels"] for n in ladder]
        records = pd.DataFrame(record_rows).assign(
            **{n: rng.standard_normal(len(record_rows)) for n in FEATURE_NAMES},
            tsa=list(rng.standard_normal((len(record_rows), 1024), dtype=np.float32)))
        meta = {"run": run, "variation": {"errors": errors, "static_error_rms_m": 1e-6,
                                          "stiffness_factors": {"pinion_shaft.bearing_stiffness_N_per_m": 1.0},
                                          "damping_factors": {"pinion_shaft.bearing_damping_N_s_per_m": 1.0}},
                "applied_input_torque_Nm": run["input_torque_Nm"],
                "applied_load_torque_Nm": run["input_torque_Nm"] * ratio,
                "dt_s": 1.0 / fs / 10, "record": {"revolutions": int(feat["record_revolutions"]), "method": "periodic"},
                "channel_units": {c: channel_unit(c) for c in DEFAULT_CHANNELS}}
        for name, table, units in (("features", pd.DataFrame(rows).assign(**values), feature_units()),
                                   ("windows", windows, WINDOW_UNITS), ("records", records, record_units())):
            out[name].append(write_parquet(table, folder / f"run_{i:06d}_{name}.parquet", meta, units))
    return out


def measure_assembly(paths: dict[str, list[Path]], mode: str, config: dict[str, Any], out_dir: str | Path,
                     trace: bool = False) -> dict:
    """Peak RSS [bytes] of a fresh interpreter assembling ``paths`` (``mode`` ``stream``:
    :func:`gearlib.data.assembly.build_dataset` into ``out_dir``) or holding all their windows
    (``concat``), with the peak after its imports and the seconds the work took; with ``trace`` also
    the peak of Python's allocations (:mod:`tracemalloc`, slower) and of Arrow's during the work."""
    if mode not in ("stream", "concat"):
        raise ValueError(f"mode {mode!r} is neither 'stream' nor 'concat'")
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as fh:
        json.dump({"mode": mode, "config": config, "out": str(out_dir), "trace": trace,
                   **{name: [str(p) for p in files] for name, files in paths.items()}}, fh)
    try:
        proc = subprocess.run([sys.executable, "-c", _CHILD, fh.name], capture_output=True, text=True, check=False)
    finally:
        Path(fh.name).unlink()
    if proc.returncode != 0:
        raise RuntimeError(f"the assembly child failed:\n{proc.stderr[-3000:]}")
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"imports_rss_bytes": got["imports_kib"] * 1024, "peak_rss_bytes": got["peak_kib"] * 1024,
            "seconds": got["seconds"], "python_peak_bytes": got["python_peak_bytes"],
            "arrow_peak_bytes": got["arrow_peak_bytes"]}


def run_assembly_benchmark(config_path: str | None = None, runs: int = 20, factor: int = 8) -> dict[str, Any]:
    """Peak RSS of the assembly of ``runs`` and ``factor`` × ``runs`` synthetic runs of the configuration
    (``config_path`` overriding the defaults), and of holding their windows in memory."""
    check_range("--runs", runs, 1, None)
    check_range("factor", factor, 2, None)
    config = load_config(config_path)
    result: dict[str, Any] = {"runs": [runs, runs * factor]}
    with tempfile.TemporaryDirectory() as folder:
        t = time.perf_counter()
        paths = write_synthetic_runs(Path(folder) / "runs", runs * factor, config)
        result["write_s"] = time.perf_counter() - t
        for n in result["runs"]:
            some = {name: files[:n] for name, files in paths.items()}
            result[n] = {"windows_bytes": sum(p.stat().st_size for p in some["windows"]),
                         **{mode: measure_assembly(some, mode, config, Path(folder) / f"dataset_{n}")
                            for mode in ("stream", "concat")}}
    return result


def format_assembly_benchmark(result: dict[str, Any]) -> str:
    """The figures of :func:`run_assembly_benchmark` as a table: peak RSS, and its growth over the
    interpreter's own after its imports."""
    small, large = result["runs"]
    lines = [f"dataset assembly, synthetic runs of the configuration ({result['write_s']:.0f} s to write them)",
             f"{'runs':>6} {'windows MB':>11} {'assembly: peak MB':>18} {'above imports':>14} {'s':>6} "
             f"{'all windows held: peak MB':>26} {'above imports':>14}"]
    for n in (small, large):
        r = result[n]
        stream, held = r["stream"], r["concat"]
        lines.append(f"{n:>6} {r['windows_bytes'] / 1e6:>11.1f} {stream['peak_rss_bytes'] / 1e6:>18.0f} "
                     f"{(stream['peak_rss_bytes'] - stream['imports_rss_bytes']) / 1e6:>14.0f} "
                     f"{stream['seconds']:>6.1f} {held['peak_rss_bytes'] / 1e6:>26.0f} "
                     f"{(held['peak_rss_bytes'] - held['imports_rss_bytes']) / 1e6:>14.0f}")
    ratio = {mode: result[large][mode]["peak_rss_bytes"] / result[small][mode]["peak_rss_bytes"]
             for mode in ("stream", "concat")}
    lines.append(f"peak RSS ratio {large}/{small} runs: assembly {ratio['stream']:.2f}, "
                 f"all windows held {ratio['concat']:.2f}")
    return "\n".join(lines)
