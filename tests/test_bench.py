"""Tests of gearlib.bench's job timing, kernel comparison and assembly memory (the RK4-against-scipy benchmark is run
by the CLI only; the assembly's memory bound is tested in tests/test_assembly_memory.py).

Each job runs in a fresh interpreter; its phases must come in order and fit in its wall time,
and a job covering more runs must spend a smaller share of its CPU time starting up (the start-up
phases do not depend on the number of runs), which is what the workflow's layout relies on.
"""

from pathlib import Path

import pytest

from gearlib import bench
from gearlib.core.parameters import ParameterError

TEST_CONFIG = Path(__file__).resolve().parents[1] / "config" / "test.yaml"


def test_pipeline_benchmark_phases_and_bigger_jobs_amortise_start_up():
    result = bench.run_pipeline_benchmark(TEST_CONFIG, threads=2)
    before, after = result["grid_point"]["jobs"], result["crack_depth"]["jobs"]
    assert [j["stage"] for j in before] == ["simulate", "features"] and [j["stage"] for j in after] == ["runs"]
    assert [j["runs"] for j in before] == [2, 2] and after[0]["runs"] == 2 * 2 * 2  # test grid: 2 x 2 points, 2 specimens
    for job in before + after:
        assert list(job["phases"]) == [*bench.STARTUP_PHASES, "read", "work"]
        assert sum(p["wall_s"] for p in job["phases"].values()) <= job["wall_s"]
        assert 0.0 < job["startup_fraction_cpu"] < 1.0
    assert after[0]["startup_fraction_cpu"] < min(j["startup_fraction_cpu"] for j in before)


def test_kernel_benchmark_times_every_variant_on_the_same_steps():
    """The figures' plumbing only (a timing ratio on a shared machine is no test): every variant is
    timed over the same steps and its ratio is its time over the nominal kernel's."""
    result = bench.run_kernel_benchmark(span_s=0.001, repeats=1)
    assert result["steps"] == 20 * 8 * 9  # 1 ms at 8 x 20 kHz, 9 steps a sample
    for name in ("actual", "ramp", "sinusoidal", "random_load"):
        assert result[f"{name}_ratio"] == result[f"{name}_cpu_s"] / result["nominal_cpu_s"] > 0
    assert "nominal kernel's time" in bench.format_kernel_benchmark(result)


def test_assembly_benchmark_measures_both_sizes_and_refuses_no_runs():
    result = bench.run_assembly_benchmark(runs=1, factor=2)
    assert result["runs"] == [1, 2] and result[2]["windows_bytes"] > result[1]["windows_bytes"] > 0
    for n in (1, 2):
        for mode in ("stream", "concat"):
            assert result[n][mode]["peak_rss_bytes"] >= result[n][mode]["imports_rss_bytes"] > 0
    assert "peak RSS ratio 2/1 runs: assembly" in bench.format_assembly_benchmark(result)
    with pytest.raises(ParameterError, match="--runs"):
        bench.run_assembly_benchmark(runs=0)
