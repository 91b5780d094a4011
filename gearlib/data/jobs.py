"""The simulate job's driver: simulate the runs of one crack depth (or the baseline records) and write their files.

The workflow's simulate and baseline jobs: the runs are integrated a few at a time
(:func:`gearlib.dynamics.variation.simulate_runs`), each one's signals file written, then its
features and windows (:func:`gearlib.data.runs.write_run_tables`) or its baseline record
(:func:`gearlib.data.runs.baseline_record`) made from the written file, as a separate job would. Last, the
job writes its manifest (:func:`write_manifest`): the list of its files, which the jobs after it depend on.
"""

from __future__ import annotations

import json
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

from gearlib.core.channels import channel_unit
from gearlib.core.io import atomic_path, read_metadata, read_units, write_parquet
from gearlib.core.parameters import ParameterError
from gearlib.data.runs import baseline_id, baseline_record, read_record, run_id, write_run_tables
from gearlib.data.schema import baseline_record_units
from gearlib.dynamics.profile_points import ProfilePoint, profile_points, transient_end_s
from gearlib.dynamics.simulate import SimulationDiverged
from gearlib.dynamics.variation import simulate_runs
from gearlib.physics.faults import FaultCase
from gearlib.sensors.path import sensor_config
from gearlib.signals.windows import profile_record_s, record_spans_s


def grid_points(config: dict[str, Any]) -> tuple[list[tuple[float, float]], list[tuple[float, ProfilePoint]]]:
    """The operating points of the grid: (input torque T_p [N·m], speed [rpm]) of each, torque-major, and
    (T_p, point) of each profile point (:func:`~gearlib.dynamics.profile_points.profile_points`, each checked) at
    every torque of ``grid.profile_torques_Nm``: the order of a crack depth's runs and files."""
    grid = config["grid"]
    points = [(float(T), float(n)) for T in sorted(grid["input_torque_Nm"]) for n in sorted(grid["speed_rpm"])]
    profiled = [(float(T), point) for point in profile_points(config) for T in sorted(grid.get("profile_torques_Nm") or [])]
    return points, profiled


def depth_runs(config: dict[str, Any]) -> list[tuple]:
    """The runs of one variant and crack depth (or tooth fault case, or a variant's baseline records), which share
    one stiffness table, in the order of their files: (input torque T_p [N·m], speed [rpm], specimen) of every
    operating point of the grid (torque-major) and specimen, then (T_p, n(0) [rpm], specimen,
    :meth:`~gearlib.dynamics.profile_points.ProfilePoint.to_dict`) of every profile point at every torque of
    ``grid.profile_torques_Nm`` and specimen. The simulate jobs are cuts of this list (:func:`job_chunks`)."""
    (points, profiled), specimens = grid_points(config), range(config["specimens"]["count"])
    return ([(T, n, s) for T, n in points for s in specimens]
            + [(T, point.speed_rpm, s, point.to_dict()) for T, point in profiled for s in specimens])


def job_chunks(n_runs: int, runs_per_job: int) -> list[range]:
    """The runs of each job when ``n_runs`` runs sharing one stiffness table are cut into jobs of at most
    ``runs_per_job``: the fewest jobs, of even size (their sizes differ by at most one), each a
    range of indices into the runs in their order.

    Raises
    ------
    ParameterError
        If ``runs_per_job`` (``jobs.runs_per_job``) is below 1.
    """
    if runs_per_job < 1:
        raise ParameterError(f"jobs.runs_per_job = {runs_per_job} must be at least 1")
    if n_runs < 1:
        return []
    bounds = np.linspace(0, n_runs, -(-n_runs // runs_per_job) + 1).round().astype(int)
    return [range(a, b) for a, b in zip(bounds[:-1], bounds[1:])]


def write_manifest(path: str | Path, files: dict[str, Sequence[str]]) -> Path:
    """Write a job's manifest at ``path``: its files of each kind (``signals``, ``features``, ...), in the
    order of its runs, as JSON. Written after every one of them, so a manifest stands for a finished job.

    The workflow's later jobs take the manifests as inputs in place of the files they read (and check those
    with :func:`listed_files`): Snakemake matches each input file against the outputs of every rule, and
    with one input per run file that match grows as the number of runs times the number of simulate rules
    (minutes for ``config/huge.yaml``).
    """
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps({kind: list(paths) for kind, paths in files.items()}, indent=1) + "\n",
                       encoding="utf-8")
    return Path(path)


def listed_files(manifests: Sequence[str | Path], expected: dict[str, Sequence[str]]) -> dict[str, list[str]]:
    """The files ``expected`` of each kind (``features``, ``records``, ...), after checking that the manifests
    (:func:`write_manifest`) of the jobs that wrote them list every one, and that each exists.

    The workflow says which files a job reads (from the configuration); the manifests, written last by the
    jobs, say which exist complete. A manifest of an earlier cut of the grid (kept by ``--rerun-triggers
    mtime`` after ``jobs.runs_per_job`` or the grid changed) may list other files: what it does not list is
    refused, not read.

    Raises
    ------
    ValueError
        If an expected file is not listed by the manifests, or is missing.
    """
    listed: set[str] = set()
    for path in manifests:
        listed.update(f for files in json.loads(Path(path).read_text(encoding="utf-8")).values() for f in files)
    unlisted = [f for files in expected.values() for f in files if f not in listed]
    if unlisted:
        raise ValueError(f"{len(unlisted)} files are listed by none of the {len(manifests)} job manifests, e.g. "
                         f"{unlisted[0]}: the jobs that write them have not run for this grid (run without "
                         "--rerun-triggers mtime)")
    missing = [f for files in expected.values() for f in files if not Path(f).is_file()]
    if missing:
        raise ValueError(f"{len(missing)} files listed by the job manifests are missing, e.g. {missing[0]}")
    return {kind: [str(f) for f in files] for kind, files in expected.items()}


def job_runs(simulation_config: dict[str, Any], crack_depth_mm: float, runs: Sequence[tuple],
             baseline: bool = False) -> list[tuple]:
    """The :func:`gearlib.dynamics.variation.simulate_runs` arguments of ``runs`` (T_p, speed, specimen, and
    for a profile point its :meth:`gearlib.dynamics.profile_points.ProfilePoint.to_dict`) at ``crack_depth_mm``:
    each records ``features.record_revolutions``; at constant speed it integrates at least its published
    windows (:func:`gearlib.signals.windows.record_spans_s`), repeating the period beyond; at a profile
    point its whole record (:func:`gearlib.signals.windows.profile_record_s`)."""
    sim, features = simulation_config["simulation"], simulation_config["features"]
    fs = sim["fs_hz"]
    tacho = sensor_config(simulation_config).tachometer
    out = []
    for T, n, r, *point in runs:
        if point:
            profile = ProfilePoint.from_dict(point[0])
            speed = profile.speed_profile()
            record_s = profile_record_s(speed, transient_end_s(speed, sim["transient_s"]),
                                        features["record_revolutions"], fs)
            out.append((crack_depth_mm, float(T), float(n), int(r), record_s, baseline, None, profile))
            continue
        record_s, windows_s = record_spans_s(fs, float(n), features, tacho)
        out.append((crack_depth_mm, float(T), float(n), int(r), record_s, baseline, windows_s))
    return out


def _run_name(variant: str, run: tuple, baseline: bool, fault: FaultCase | None) -> str:
    """The run id of a :func:`job_runs` entry."""
    profile = run[7].name if len(run) > 7 else None
    if baseline:
        return baseline_id(variant, *run[1:4], profile=profile)
    return run_id(variant, *run[:4], fault.name if fault is not None else None, profile=profile)


def _simulated(simulation_config: dict[str, Any], stiffness_table: pd.DataFrame, crack_depth_mm: float,
               runs: Sequence[tuple], signal_paths: Sequence[str | Path], threads: int,
               baseline: bool = False, fault: FaultCase | None = None):
    """Simulate ``runs`` (T_p, speed, specimen) and write each signals file: yields ``(run id, path)``."""
    full = job_runs(simulation_config, crack_depth_mm, runs, baseline)
    results = simulate_runs(simulation_config, stiffness_table, full, threads, fault)
    variant = simulation_config["variant"]
    for run, signals_path in zip(full, signal_paths, strict=True):
        rid = _run_name(variant, run, baseline, fault)
        try:
            signals, metadata = next(results)
        except SimulationDiverged as err:
            raise SimulationDiverged(f"run {rid}: {err}") from err
        write_parquet(signals, signals_path, metadata=metadata, units={c: channel_unit(c) for c in signals.columns})
        yield rid, signals_path


def write_runs(simulation_config: dict[str, Any], features_config: dict[str, Any], stiffness_table: pd.DataFrame,
               crack_depth_mm: float, runs: Sequence[tuple], signal_paths: Sequence[str | Path],
               feature_paths: Sequence[str | Path], window_paths: Sequence[str | Path],
               record_paths: Sequence[str | Path], threads: int = 1,
               baseline_paths: Sequence[str | Path] | None = None, fault: FaultCase | None = None):
    """Simulate runs of one crack depth (or of one tooth fault) and write each one's signals, features,
    windows and records files.

    The workflow's job: the runs are integrated ``threads`` at a time
    (:func:`gearlib.dynamics.variation.simulate_runs`); each run's features and windows come from its
    written signals file (:func:`gearlib.data.runs.write_run_tables`), as they would in a separate job.

    Parameters
    ----------
    simulation_config : dict
        A variant's configuration: the physics sections, ``seed``, ``specimens``, ``errors``,
        ``variant`` and ``features`` (recorded whole in each
        signals file's metadata, so nothing else belongs in it).
    features_config : dict
        ``gear_pair``, ``seed``, ``features`` and ``dataset.window_dtype``.
    stiffness_table : DataFrame
        Mesh stiffness over one pinion revolution at ``crack_depth_mm`` [mm] (of the ``fault``, with one).
    runs : sequence of tuple
        Nominal input torque T_p [N·m], speed [rpm] and specimen of each run, and at a profile point of
        ``grid.profiles`` the point (:meth:`gearlib.dynamics.profile_points.ProfilePoint.to_dict`;
        its speed is the point's n(0)).
    signal_paths, feature_paths, window_paths, record_paths : sequence of path
        The four files of each run, in the order of ``runs``.
    threads : int
        Runs integrated at once.
    baseline_paths : sequence of path, optional
        The baseline record of each run's specimen and operating point (:func:`write_baselines`),
        in the order of ``runs``: the runs get the baseline-relative features.
    fault : FaultCase, optional
        The tooth fault of the ``faults`` section every run carries (``crack_depth_mm`` 0;
        :func:`gearlib.dynamics.variation.simulate_specimen`).

    Yields
    ------
    (str, int)
        Each run's :func:`gearlib.data.runs.run_id` and feature rows, once its files are written.

    Raises
    ------
    gearlib.dynamics.simulate.SimulationDiverged
        If a run blows up; the message names the run.
    """
    if not len(runs) == len(signal_paths) == len(feature_paths) == len(window_paths) == len(record_paths) \
            or (baseline_paths is not None and len(baseline_paths) != len(runs)):
        raise ValueError(f"{len(runs)} runs need as many signal, feature, window, record (and baseline) paths")
    baselines = baseline_paths if baseline_paths is not None else [None] * len(runs)
    written = _simulated(simulation_config, stiffness_table, crack_depth_mm, runs, signal_paths, threads, fault=fault)
    yield from _in_processes(((rid, write_run_tables, (signals_path, *paths[:3], features_config, paths[3]))
                              for (rid, signals_path), paths in zip(written, zip(feature_paths, window_paths,
                                                                                 record_paths, baselines))),
                             threads)


def write_baselines(simulation_config: dict[str, Any], features_config: dict[str, Any], stiffness_table: pd.DataFrame,
                    runs: Sequence[tuple], signal_paths: Sequence[str | Path],
                    record_paths: Sequence[str | Path], threads: int = 1):
    """Simulate the baseline record of each specimen and operating point, and write its signals
    and its :func:`gearlib.data.runs.baseline_record`.

    A baseline is a healthy run (``stiffness_table`` must be the healthy one) of its own, as a
    monitoring system records a gearbox before it watches it: the specimen's errors and scatter,
    but its own torque draw and sensor noise (:data:`gearlib.core.seeds.BASELINE_KEY`). It is never
    a row of the published tables. Arguments as :func:`write_runs` (``record_paths`` in place of
    the features and windows files); yields each record's
    :func:`gearlib.data.runs.baseline_id` and rows.
    """
    if not len(runs) == len(signal_paths) == len(record_paths):
        raise ValueError(f"{len(runs)} baseline runs need as many signal and record paths")
    written = _simulated(simulation_config, stiffness_table, 0.0, runs, signal_paths, threads, baseline=True)
    yield from _in_processes(((rid, write_baseline_record, (signals_path, record_path, features_config))
                              for (rid, signals_path), record_path in zip(written, record_paths)), threads)


def write_baseline_record(signals_path: str | Path, record_path: str | Path, features_config: dict[str, Any]) -> int:
    """Write a baseline run's :func:`gearlib.data.runs.baseline_record` from its signals file; its rows."""
    meta = read_metadata(signals_path)
    record = baseline_record(read_record(signals_path), meta["run"], features_config)
    provenance = {"run": meta["run"], "variation": meta["variation"],
                  "applied_input_torque_Nm": meta["input_torque_Nm"],
                  "channel_units": {c: u for c, u in read_units(signals_path).items() if c != "time_s"}}
    write_parquet(record, record_path, metadata=provenance, units=baseline_record_units())
    return len(record)


def _in_processes(tasks, workers: int):
    """Run ``(rid, function, args)`` tasks as they come, ``workers`` at a time in processes; yield
    ``(rid, result)`` in their order.

    A run's tables are numpy and scipy work that holds the GIL, so threads would not share it
    out; processes do, while the next runs integrate. Each run's noise comes from its own stream,
    so the results do not depend on ``workers``. One worker: in this process.
    """
    if workers == 1:
        for rid, function, args in tasks:
            yield rid, function(*args)
        return
    # Forked (a spawned worker would re-run the job's script as its main module), and all of them
    # at the first task, before ``tasks`` starts the integrating threads: a fork copies no thread.
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork")) as pool:
        pool.submit(int).result()
        pending = [(rid, pool.submit(function, *args)) for rid, function, args in tasks]
        for rid, future in pending:
            yield rid, future.result()
