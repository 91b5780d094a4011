"""The dataset card, croissant.json and datapackage.json, after the benchmark (rule dataset_card)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from pathlib import Path

from gearlib.ml import fault_types, speed_shift
from gearlib.publish.card import write_card

paths = write_card(Path(snakemake.output.card).parent, snakemake.params.config,
                   snakemake.input.detection_metrics, snakemake.input.pod, snakemake.params.benchmark,
                   {name: snakemake.input[name] for name in fault_types.COLUMNS},
                   {name: snakemake.input[name] for name in speed_shift.COLUMNS})
for name, path in paths.items():
    print(f"{name}: {path} ({path.stat().st_size} bytes)", file=sys.stderr)
