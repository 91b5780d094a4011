"""The cost of a grid on a cluster of N nodes, projected from a finished run's Snakemake benchmark files
(CLI ``gearlib bench --grid-cost``).

A finished run's ``data/benchmarks/`` holds each job's wall time and peak RSS. From them:

- **simulate jobs** (``simulate/``, ``baseline/``): a least-squares fit of a job's wall time
  t = S + c n + c_p n_p over every job of both runs, n its runs at constant speed and n_p at a profile point
  (the job's runs are :func:`gearlib.data.jobs.depth_runs` cut by :func:`gearlib.data.jobs.job_chunks` of
  the run's configuration), so S is a job's start-up, c and c_p a run's cost [s of a 2-core node]; jobs
  all of one size cannot tell S from c, hence the second run;
- **every other job of the dataset and benchmark stages** (the dataset, its card, each benchmark part, the
  saved models, the gather, the reports): its wall time and peak RSS grow with R, the runs of the grid, by
  the exponent k = log(t_m / t_r) / log(R_m / R_r) measured per job from a second, smaller run
  (``reference``). Where k >= 1 the projection is t_m (R_t / R_m)^k; where k < 1 (a fixed cost, start-up or
  imports, weighs on the smaller run) it is the straight line through both runs, so a job is never
  projected to grow slower than its measured increment per run. Without a reference k is taken as 1;
- **stiffness and finite-element jobs**: their measured mean, one job per crack depth (and per fault case).

The target grid's jobs are those its workflow plans (the same functions), placed on N nodes by longest-first
list scheduling: a node runs one simulate job (2 threads) at a time, or two one-thread jobs. The stages run
one after the other (the dataset waits for every run, the benchmark for the dataset), so a grid's wall time
on N nodes is the sum of the stages' makespans: queueing and the shared file system's latency are not in it.
The paper's and the fault page's jobs do not depend on the grid and are left out.
"""

from __future__ import annotations

import heapq
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd
from scipy.optimize import nnls

from gearlib.core.parameters import ParameterError, check_range, load_config
from gearlib.core.variants import variant_config
from gearlib.data.jobs import depth_runs, job_chunks
from gearlib.physics.faults import fault_cases

_SIMULATE = re.compile(r"simulate/(?P<variant>[^/]+)/(?:crack_depth_mm~[\d.]+|fault~[^/]+)_job(?P<job>\d+)\.tsv"
                       r"|baseline/(?P<bvariant>[^/]+)_job(?P<bjob>\d+)\.tsv")
# the jobs that grow with the grid's runs, by stage; each one's benchmark file, relative to data/benchmarks
_SCALED = (("dataset", "dataset.tsv"), ("benchmark parts", "benchmark/*.tsv"), ("benchmark gather", "benchmark.tsv"),
           ("dataset card", "dataset_card.tsv"), ("reports", "report/*.tsv"))
STAGES = ("stiffness and FE", "simulate", "dataset", "benchmark parts", "benchmark gather", "dataset card", "reports")
"""The stages of a run, in their order: each waits for the one before."""


@dataclass(frozen=True)
class Grid:
    """The runs of a configuration's grid: ``runs`` of all variants (dataset rows come from them), the
    ``jobs`` of the simulate stage as (runs at constant speed, runs at a profile point), and its ``depths``
    and fault ``cases`` (one stiffness job each)."""

    runs: int
    jobs: tuple[tuple[int, int], ...]
    depths: int
    cases: int


def _mix(runs: Sequence[tuple], chunk: range) -> tuple[int, int]:
    """(runs at constant speed, runs at a profile point) of a job's ``chunk`` of ``runs``
    (:func:`~gearlib.data.jobs.depth_runs`: a profile point's run carries the point as a fourth item)."""
    of = runs[chunk.start:chunk.stop]
    profiled = sum(len(r) == 4 for r in of)
    return len(of) - profiled, profiled


def grid_of(config: dict[str, Any], variants_dir: str | Path | None = None) -> Grid:
    """The :class:`Grid` of ``config``: per variant, a crack depth's and a fault case's runs
    (:func:`~gearlib.data.jobs.depth_runs`) cut into jobs of ``jobs.runs_per_job``, and the variant's baseline
    records likewise where its ``baseline.enabled``, as the workflow's rules cut them (the variants from
    ``variants_dir``, by default the project's ``config/variants``)."""
    runs = depth_runs(config)
    chunks = job_chunks(len(runs), config["jobs"]["runs_per_job"])
    per_chunk = [_mix(runs, c) for c in chunks]
    depths, cases = len(config["grid"]["crack_depth_mm"]), len(fault_cases(config))
    jobs, total = [], 0
    for name in config["variants"]:
        baseline = variant_config(config, name, variants_dir)["baseline"]["enabled"]
        tables = depths + cases + (1 if baseline else 0)
        jobs += per_chunk * tables
        total += (depths + cases) * len(runs)
    return Grid(total, tuple(jobs), depths, cases)


def _bench(path: Path) -> pd.Series:
    """The last row of a Snakemake benchmark file: ``s`` (wall time [s]) and ``max_rss`` [MB] among others."""
    return pd.read_csv(path, sep="\t").iloc[-1]


def simulate_fit(runs: Sequence[tuple[Path, dict[str, Any]]]) -> dict[str, float]:
    """The non-negative least-squares fit t = S + c n + c_p n_p of the simulate and baseline jobs' wall times [s] of ``runs``
    (each the ``data/benchmarks`` of a finished run and its configuration), with the jobs' number and largest
    peak RSS [MB] and the fit's residual RMS [s].

    Raises
    ------
    ValueError
        If the jobs cannot tell S, c and c_p apart: when every job holds as many runs (a grid cut into jobs of
        one size), S is not told from c; a second run with jobs of another size (``jobs.runs_per_job``) is needed.
    """
    rows, walls, rss = [], [], []
    for benchmarks, config in runs:
        of_depth = depth_runs(config)
        chunks = job_chunks(len(of_depth), config["jobs"]["runs_per_job"])
        for path in sorted(Path(benchmarks).rglob("*.tsv")):
            m = _SIMULATE.fullmatch(path.relative_to(benchmarks).as_posix())
            if not m:
                continue
            b = _bench(path)
            rows.append((1.0, *_mix(of_depth, chunks[int(m["job"] or m["bjob"])])))
            walls.append(float(b["s"]))
            rss.append(float(b["max_rss"]))
    a, t = np.array(rows).reshape(-1, 3), np.array(walls)
    if np.linalg.matrix_rank(a) < 3:
        sizes = sorted({int(n + p) for _, n, p in rows})
        raise ValueError(f"{len(rows)} simulate or baseline jobs of {sizes} runs cannot tell a job's start-up from a "
                         "run's cost at constant speed and at a profile point: add a run whose jobs hold another "
                         "number of runs (jobs.runs_per_job) or another mix")
    # non-negative: runs of one session and of another differ in speed, and a free fit can give S < 0
    (start, const, profile), _ = nnls(a, t)
    return {"jobs": len(rows), "start_s": float(start), "run_s": float(const), "profile_run_s": float(profile),
            "residual_rms_s": float(np.sqrt(np.mean((a @ (start, const, profile) - t) ** 2))),
            "peak_rss_mb": max(rss)}


def _scaled_jobs(benchmarks: Path) -> dict[str, tuple[str, float, float]]:
    """Job name -> (stage, wall time [s], peak RSS [MB]) of the jobs of :data:`_SCALED` in ``benchmarks``."""
    out = {}
    for stage, pattern in _SCALED:
        for path in sorted(benchmarks.glob(pattern)):
            b = _bench(path)
            out[path.relative_to(benchmarks).as_posix().removesuffix(".tsv")] = (stage, float(b["s"]),
                                                                                 float(b["max_rss"]))
    return out


def _project(measured: float, reference: float | None, runs: tuple[float, float, float]) -> tuple[float, float]:
    """The growth exponent k and the projection to R_t runs of a job's ``measured`` figure at R_m runs, from its
    ``reference`` figure at R_r runs (``runs`` = (R_r, R_m, R_t); see the module's description)."""
    r_r, r_m, r_t = runs
    if reference is None or r_r == r_m:
        return 1.0, measured * r_t / r_m
    k = math.log(measured / reference) / math.log(r_m / r_r)
    if k >= 1:
        return k, measured * (r_t / r_m) ** k
    return k, measured + (measured - reference) / (r_m - r_r) * (r_t - r_m)


def makespan(durations: Sequence[float], nodes: int, slots: int = 1) -> float:
    """Wall time [s] of jobs of ``durations`` [s] on ``nodes`` nodes of ``slots`` jobs at once each, by
    longest-first list scheduling (each job to the slot free first; within 4/3 of the optimum)."""
    free = [0.0] * (nodes * slots)
    for d in sorted(durations, reverse=True):
        heapq.heappush(free, heapq.heappop(free) + d)
    return max(free, default=0.0)


def grid_cost(measured_dir: str | Path, measured_config: str | Path, target_config: str | Path,
              nodes: Sequence[int] = (1, 10, 100), reference_dir: str | Path | None = None,
              reference_config: str | Path | None = None) -> dict[str, Any]:
    """Project the wall time of the grid of ``target_config`` on each number of ``nodes`` (of 2 cores) from the
    benchmark files of a finished run (``measured_dir``, its ``data/benchmarks``) of ``measured_config``, the
    growth exponents from a smaller run (``reference_dir`` of ``reference_config``) if given.

    Returns
    -------
    dict
        ``fit`` (:func:`simulate_fit`), ``grids`` (runs, simulate jobs, crack depths and fault cases of each), ``jobs`` (per scaled job: stage,
        exponent, measured and projected wall time [s] and peak RSS [MB]) and ``stages`` (per stage: jobs, their
        summed wall time [s], and the makespan [s] on each number of nodes).

    Raises
    ------
    ParameterError
        If a number of nodes is below 1, or only one of ``reference_dir`` and ``reference_config`` is given.
    """
    for n in nodes:
        check_range("nodes", n, 1, None)
    if (reference_dir is None) != (reference_config is None):
        raise ParameterError("give both reference_dir and reference_config (the smaller run), or neither")
    measured_cfg, target_cfg = load_config(measured_config), load_config(target_config)
    bench_m = Path(measured_dir) / "data/benchmarks"
    grid_m, grid_t = grid_of(measured_cfg), grid_of(target_cfg)
    fitted, ref = [(bench_m, measured_cfg)], None
    if reference_dir is not None:
        reference_cfg, bench_r = load_config(reference_config), Path(reference_dir) / "data/benchmarks"
        fitted.append((bench_r, reference_cfg))
        ref = (_scaled_jobs(bench_r), grid_of(reference_cfg).runs)
    fit = simulate_fit(fitted)
    jobs, runs = {}, (ref[1] if ref is not None else grid_m.runs, grid_m.runs, grid_t.runs)
    for name, (stage, wall, rss) in _scaled_jobs(bench_m).items():
        of_ref = ref[0].get(name) if ref is not None else None
        k_t, wall_t = _project(wall, of_ref[1] if of_ref else None, runs)
        k_m, rss_t = _project(rss, of_ref[2] if of_ref else None, runs)
        jobs[name] = {"stage": stage, "time_exponent": k_t, "rss_exponent": k_m, "wall_s": wall,
                      "projected_wall_s": wall_t, "peak_rss_mb": rss, "projected_peak_rss_mb": rss_t}
    stiffness = [float(_bench(p)["s"]) for sub in ("stiffness/pem", "fem") for p in sorted((bench_m / sub).rglob("*.tsv"))]
    per_case = [float(_bench(p)["s"]) for p in sorted((bench_m / "stiffness/faults").glob("*.tsv"))]
    durations = {
        "stiffness and FE": ([float(np.mean(stiffness))] * round(len(stiffness) * grid_t.depths / grid_m.depths)
                             if stiffness else []) + ([float(np.mean(per_case))] * grid_t.cases if per_case else []),
        "simulate": [fit["start_s"] + fit["run_s"] * n + fit["profile_run_s"] * p for n, p in grid_t.jobs],
    }
    for stage in STAGES[2:]:
        durations[stage] = [j["projected_wall_s"] for j in jobs.values() if j["stage"] == stage]
    # a simulate job takes a node's 2 cores; every other job one (the benchmark's parts run two to a node)
    slots = {stage: 1 if stage == "simulate" else 2 for stage in STAGES}
    stages = {stage: {"jobs": len(d), "job_s": float(sum(d)),
                      "makespan_s": {n: makespan(d, n, slots[stage]) for n in nodes}}
              for stage, d in durations.items()}
    grids = {name: {"runs": g.runs, "simulate_jobs": len(g.jobs), "depths": g.depths, "cases": g.cases}
             for name, g in (("measured", grid_m), ("target", grid_t))}
    return {"fit": fit, "grids": grids, "jobs": jobs, "stages": stages,
            "nodes": list(nodes), "reference": reference_dir is not None}


def format_grid_cost(result: dict[str, Any]) -> str:
    """:func:`grid_cost` as text: the fit, the scaled jobs and each stage's wall time on each number of nodes."""
    fit, grids, nodes = result["fit"], result["grids"], result["nodes"]
    m, t = grids["measured"], grids["target"]
    lines = [f"measured grid: {m['runs']} runs, {m['simulate_jobs']} simulate jobs; target: {t['runs']} runs "
             f"({t['runs'] / m['runs']:.1f}x), {t['simulate_jobs']} simulate jobs",
             f"simulate jobs ({fit['jobs']} measured): t = {fit['start_s']:.2f} s + {fit['run_s']:.3f} s per run "
             f"+ {fit['profile_run_s']:.3f} s per profile run (residual RMS {fit['residual_rms_s']:.2f} s), "
             f"peak RSS {fit['peak_rss_mb']:.0f} MB",
             "", f"{'job':<28}{'k (time)':>9}{'k (RSS)':>9}{'wall [s]':>10}{'-> [s]':>10}{'RSS [MB]':>10}{'-> [MB]':>10}"]
    if not result["reference"]:
        lines.insert(2, "no reference run: every exponent k is taken as 1 (not measured)")
    for name, j in result["jobs"].items():
        lines.append(f"{name:<28}{j['time_exponent']:>9.2f}{j['rss_exponent']:>9.2f}{j['wall_s']:>10.0f}"
                     f"{j['projected_wall_s']:>10.0f}{j['peak_rss_mb']:>10.0f}{j['projected_peak_rss_mb']:>10.0f}")
    lines += ["", f"{'stage':<20}{'jobs':>6}{'job hours':>11}" + "".join(f"{f'{n} nodes [h]':>15}" for n in nodes)]
    totals = dict.fromkeys(nodes, 0.0)
    for stage, s in result["stages"].items():
        lines.append(f"{stage:<20}{s['jobs']:>6}{s['job_s'] / 3600:>11.2f}"
                     + "".join(f"{s['makespan_s'][n] / 3600:>15.2f}" for n in nodes))
        for n in nodes:
            totals[n] += s["makespan_s"][n]
    lines.append(f"{'total':<37}" + "".join(f"{totals[n] / 3600:>15.2f}" for n in nodes))
    lead = {n: max(result["stages"], key=lambda s: result["stages"][s]["makespan_s"][n]) for n in nodes}
    lines.append("largest stage: " + ", ".join(f"{lead[n]} on {n}" for n in nodes))
    return "\n".join(lines)
