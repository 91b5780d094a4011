"""reports/dataset.html and its figures (rule report_dataset)."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.report.dataset_page import write_dataset_report

settings = snakemake.params.report
path = write_dataset_report(
    snakemake.output.html,
    snakemake.input.features,
    channel=settings["dataset_channel"],
    feature_names=settings["dataset_features"],
    figure_dir=Path(snakemake.output.figures[0]).parent,
    profile_signals_path=snakemake.input.profile[0] if snakemake.input.profile else None,
)
print(f"wrote {path}", file=sys.stderr)
