"""One part of the benchmark stage (rule benchmark_part; gearlib.ml.parts): its tables under data/benchmark/parts/."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.ml.parts import Benchmark
from gearlib.ml.stage import DatasetTables, write_part

tables = DatasetTables(snakemake.input.features, snakemake.input.windows, snakemake.input.records)
bench = Benchmark(tables, snakemake.params.benchmark, n_jobs=snakemake.threads, log=sys.stderr)
write_part(bench, snakemake.wildcards.part, snakemake.output[0])
