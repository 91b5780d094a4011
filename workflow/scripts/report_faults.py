"""reports/faults.html and its figures (rule report_faults)."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.report.faults_page import write_faults_report

path = write_faults_report(snakemake.output.html, snakemake.input.stiffness, snakemake.input.signals,
                           snakemake.input.healthy_stiffness, snakemake.input.healthy_signals,
                           snakemake.params.channel, snakemake.params.features,
                           figure_dir=Path(snakemake.output.figures[0]).parent,
                           fem_paths={"root_crack": p for p in snakemake.input.fem})
print(f"wrote {path}", file=sys.stderr)
