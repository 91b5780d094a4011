"""The published dataset from every run's features, windows and records, each listed by its simulate job's manifest (rule dataset)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from pathlib import Path

from gearlib.core.io import table_files
from gearlib.data.assembly import build_dataset
from gearlib.data.jobs import listed_files

params = snakemake.params
runs = listed_files(snakemake.input.manifests,
                    {"features": params.features, "windows": params.windows, "records": params.records})
paths = build_dataset(runs["features"], runs["windows"], runs["records"], Path(snakemake.output[0]).parent,
                      params.config)
for name, path in paths.items():
    files = table_files(path)
    print(f"{name}: {path} ({len(files)} files, {sum(f.stat().st_size for f in files)} bytes)", file=sys.stderr)
