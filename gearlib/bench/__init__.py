"""Benchmarks (CLI ``gearlib bench``): the RK4 engine against scipy (:mod:`~gearlib.bench.engine`), the
angle-indexed kernel against the constant-speed one (:mod:`~gearlib.bench.kernels`), the
workflow's jobs (:mod:`~gearlib.bench.jobs`), the dataset assembly's memory (:mod:`~gearlib.bench.assembly`) and a
grid's cost on a cluster, projected from a finished run (:mod:`~gearlib.bench.grid_cost`)."""

from gearlib.bench.assembly import format_assembly_benchmark, run_assembly_benchmark

from gearlib.bench.engine import format_benchmark, run_benchmark
from gearlib.bench.grid_cost import format_grid_cost, grid_cost
from gearlib.bench.jobs import (
    STARTUP_PHASES,
    format_batch_benchmark,
    format_pipeline_benchmark,
    run_batch_benchmark,
    run_pipeline_benchmark,
)
from gearlib.bench.kernels import format_kernel_benchmark, run_kernel_benchmark

__all__ = ["STARTUP_PHASES", "format_assembly_benchmark", "format_batch_benchmark", "format_benchmark", "format_grid_cost",
           "format_kernel_benchmark", "grid_cost",
           "format_pipeline_benchmark", "run_batch_benchmark", "run_benchmark", "run_kernel_benchmark",
           "run_assembly_benchmark", "run_pipeline_benchmark"]
