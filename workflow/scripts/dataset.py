"""The published dataset from every run's features, windows and records (rule dataset)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from pathlib import Path

from gearlib.core.io import table_files
from gearlib.data.assembly import build_dataset

paths = build_dataset(snakemake.input.features, snakemake.input.windows, snakemake.input.records,
                      Path(snakemake.output[0]).parent, snakemake.params.config)
for name, path in paths.items():
    files = table_files(path)
    print(f"{name}: {path} ({len(files)} files, {sum(f.stat().st_size for f in files)} bytes)", file=sys.stderr)
