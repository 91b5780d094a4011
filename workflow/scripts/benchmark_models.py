"""The benchmark's saved models (rule benchmark_models; gearlib.ml.parts.save_models)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.ml.parts import Benchmark, save_models
from gearlib.ml.stage import DatasetTables

tables = DatasetTables(snakemake.input.features, snakemake.input.windows, snakemake.input.records)
for path in save_models(Benchmark(tables, snakemake.params.benchmark, n_jobs=snakemake.threads, log=sys.stderr),
                        snakemake.output.models):
    print(f"saved: {path}", file=sys.stderr)
