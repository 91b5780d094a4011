"""The configuration of the paper's nominal runs, as a file the CLI functions read (rule paper_config)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import yaml

from gearlib.core.io import atomic_path

with atomic_path(snakemake.output[0]) as tmp:
    tmp.write_text(yaml.safe_dump(snakemake.params.config, sort_keys=True))
