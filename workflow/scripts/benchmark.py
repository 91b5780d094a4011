"""The benchmark stage's gather (rule benchmark; gearlib.ml.stage.gather_benchmark): its tables and summary.md
from the parts' (rule benchmark_part)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from pathlib import Path

from gearlib.ml.parts import Benchmark
from gearlib.ml.stage import DatasetTables, gather_benchmark, read_part

tables = DatasetTables(snakemake.input.features, snakemake.input.windows, snakemake.input.records)
bench = Benchmark(tables, snakemake.params.benchmark, log=sys.stderr)
parts = {Path(p).name: read_part(p) for p in snakemake.input.parts}
for name, path in gather_benchmark(bench, parts, Path(snakemake.output.scores).parent).items():
    print(f"{name}: {path}", file=sys.stderr)
