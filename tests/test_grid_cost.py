"""Tests of gearlib.bench.grid_cost: the fit of the simulate jobs, the growth exponents and the scheduling on
N nodes, on benchmark files written with known costs."""

import math

import pytest
import yaml

from gearlib.bench.grid_cost import grid_cost, grid_of, makespan, simulate_fit
from gearlib.core.parameters import ParameterError, load_config
from gearlib.data.jobs import depth_runs, job_chunks

START_S, RUN_S, PROFILE_RUN_S = 2.5, 0.8, 2.6


def _config(tmp_path, name, specimens, runs_per_job):
    """config/test.yaml (12 runs per crack depth: 8 at constant speed, then 4 at the ramp) with ``specimens``."""
    test = yaml.safe_load(open("config/test.yaml"))
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({**test, "specimens": {**test["specimens"], "count": specimens},
                                    "jobs": {"runs_per_job": runs_per_job}}))
    return path


def _write(path, wall_s, rss_mb=500.0):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("s\th:m:s\tmax_rss\tcpu_time\n"
                    f"{wall_s}\t0:00:00\t{rss_mb}\t{wall_s}\n")


def _run(tmp_path, name, config_path, runs_exponent):
    """A finished run's data/benchmarks: each simulate job costing START_S + RUN_S n + PROFILE_RUN_S n_p, the
    dataset job 0.01 R^runs_exponent s and 100 R^0.1 MB, R the grid's runs."""
    config = load_config(config_path)
    runs = depth_runs(config)
    bench = tmp_path / name / "data/benchmarks"
    for variant in config["variants"]:
        for j, chunk in enumerate(job_chunks(len(runs), config["jobs"]["runs_per_job"])):
            of = runs[chunk.start:chunk.stop]
            n, p = sum(len(r) == 3 for r in of), sum(len(r) == 4 for r in of)
            _write(bench / f"simulate/{variant}/crack_depth_mm~0.5_job{j}.tsv", START_S + RUN_S * n + PROFILE_RUN_S * p)
    total = grid_of(config).runs
    _write(bench / "dataset.tsv", 0.01 * total ** runs_exponent, 100 * total ** 0.1)
    _write(bench / "stiffness/pem/crack_0.5mm.tsv", 3.0)
    return tmp_path / name, total


def test_makespan_is_longest_first_list_scheduling():
    assert makespan([4, 3, 3, 2], nodes=1, slots=2) == 6
    assert makespan([4, 3, 3, 2], nodes=1) == 12
    assert makespan([4, 3, 3, 2], nodes=10) == 4
    assert makespan([], nodes=3) == 0.0
    # longest first: 3, 3 then 2, 2, 2 on two slots ends at 7 (the optimum, 3+3 | 2+2+2, is 6)
    assert makespan([2, 3, 2, 3, 2], nodes=2) == 7


def test_simulate_fit_recovers_start_up_and_the_costs_of_a_run(tmp_path):
    three = _config(tmp_path, "m", 2, 3)  # jobs of 3, 3, 2 + 1 profile and 3 profile runs
    four = _config(tmp_path, "r", 2, 5)   # jobs of 4, 4 and 4 profile runs
    runs = [(_run(tmp_path, name, path, 1.0)[0] / "data/benchmarks", load_config(path))
            for name, path in (("m", three), ("r", four))]
    # jobs of one size: the start-up is not told from a run's cost
    with pytest.raises(ValueError, match=r"8 simulate or baseline jobs of \[3\] runs cannot tell"):
        simulate_fit(runs[:1])
    fit = simulate_fit(runs)
    assert fit["jobs"] == 14  # four and three jobs per variant
    assert fit["start_s"] == pytest.approx(START_S) and fit["run_s"] == pytest.approx(RUN_S)
    assert fit["profile_run_s"] == pytest.approx(PROFILE_RUN_S) and fit["residual_rms_s"] < 1e-9


def test_projection_uses_the_measured_exponents_and_schedules_the_target_jobs(tmp_path):
    reference, r_ref = _run(tmp_path, "ref", _config(tmp_path, "ref", 1, 2), 1.5)
    measured, r_m = _run(tmp_path, "m", _config(tmp_path, "m", 2, 3), 1.5)
    target = _config(tmp_path, "t", 6, 5)
    out = grid_cost(measured, tmp_path / "m.yaml", target, (1, 1000), reference, tmp_path / "ref.yaml")
    r_t = grid_of(load_config(target)).runs
    assert r_t == 3 * r_m == 6 * r_ref
    job = out["jobs"]["dataset"]
    assert job["time_exponent"] == pytest.approx(1.5) and job["rss_exponent"] == pytest.approx(0.1)
    assert job["projected_wall_s"] == pytest.approx(0.01 * r_t ** 1.5)
    # an exponent below 1 (a fixed part): the straight line through both runs
    rss_m, rss_ref = 100 * r_m ** 0.1, 100 * r_ref ** 0.1
    assert job["projected_peak_rss_mb"] == pytest.approx(rss_m + (rss_m - rss_ref) / (r_m - r_ref) * (r_t - r_m))
    runs = depth_runs(load_config(target))
    chunks = job_chunks(len(runs), 5)
    per_table = [START_S + RUN_S * sum(len(r) == 3 for r in runs[c.start:c.stop])
                 + PROFILE_RUN_S * sum(len(r) == 4 for r in runs[c.start:c.stop]) for c in chunks]
    grid = grid_of(load_config(target))
    simulate = out["stages"]["simulate"]
    # per variant: each crack depth's, fault case's and the baseline records' jobs
    assert simulate["jobs"] == len(grid.jobs) == 2 * len(per_table) * (grid.depths + grid.cases + 1)
    assert simulate["makespan_s"][1] == pytest.approx(simulate["job_s"])  # one node: one job after the other
    assert simulate["makespan_s"][1000] == pytest.approx(max(per_table))  # a node each: the longest job
    assert out["stages"]["dataset"]["makespan_s"][1000] == pytest.approx(job["projected_wall_s"])
    # without a reference every exponent is 1, said so by the result (the measured jobs are of two sizes)
    varied, _ = _run(tmp_path, "v", _config(tmp_path, "v", 3, 5), 1.5)
    plain = grid_cost(varied, tmp_path / "v.yaml", target, (1,))
    r_v = grid_of(load_config(tmp_path / "v.yaml")).runs
    assert not plain["reference"] and plain["jobs"]["dataset"]["projected_wall_s"] == pytest.approx(
        0.01 * r_v ** 1.5 * r_t / r_v)
    assert math.isclose(plain["jobs"]["dataset"]["time_exponent"], 1.0)


def test_grid_cost_refuses_bad_nodes_and_half_a_reference(tmp_path):
    measured, _ = _run(tmp_path, "m", _config(tmp_path, "m", 2, 3), 1.0)
    with pytest.raises(ParameterError, match="nodes"):
        grid_cost(measured, tmp_path / "m.yaml", tmp_path / "m.yaml", (0,))
    with pytest.raises(ParameterError, match="reference_dir and reference_config"):
        grid_cost(measured, tmp_path / "m.yaml", tmp_path / "m.yaml", (1,), reference_dir=measured)
    with pytest.raises(ValueError, match=r"0 simulate or baseline jobs of \[\] runs cannot tell"):
        simulate_fit([(tmp_path / "nothing", load_config(tmp_path / "m.yaml"))])
