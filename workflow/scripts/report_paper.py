"""reports/paper.html and its figures (rule report_paper)."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.core.parameters import load_config
from gearlib.report.paper_page import write_paper_report

config = load_config(snakemake.input.config)
path = write_paper_report(
    snakemake.output.html,
    config,
    stiffness_paths=snakemake.input.stiffness,
    signal_paths=snakemake.input.signals,
    table3_path=snakemake.input.table3,
    modes_path=snakemake.input.modes,
    readings_path=snakemake.input.readings,
    channel=config["paper"]["channel"],
    figure_dir=Path(snakemake.output.figures[0]).parent,
    fem_summary_path=snakemake.input.fem_summary,
    fem_curves_path=snakemake.input.fem_curves,
)
print(f"wrote {path}", file=sys.stderr)
