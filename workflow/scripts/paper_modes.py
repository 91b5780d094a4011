"""Natural frequencies and mode shapes, the output of `gearlib modes --json` (rule paper_modes)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.core.io import atomic_path
from gearlib.dynamics.modes import modes_report

text = modes_report(config_path=snakemake.input.config, as_json=True)
with atomic_path(snakemake.output[0]) as tmp:
    tmp.write_text(text + "\n")
