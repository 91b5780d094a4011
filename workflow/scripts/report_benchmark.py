"""reports/benchmark.html and its figures (rule report_benchmark)."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.report.benchmark_page import FAULT_INPUTS, SPEED_SHIFT_INPUTS, write_benchmark_report

path = write_benchmark_report(
    snakemake.output.html,
    snakemake.input.scores,
    snakemake.input.summary,
    snakemake.input.confusion,
    {"detections": snakemake.input.detections, "metrics": snakemake.input.detection_metrics,
     "pods": snakemake.input.pod, "curves": snakemake.input.pod_curves,
     "averaging_a90": snakemake.input.averaging_a90, "crack_models": snakemake.input.crack_models,
     "crack_model_transfer": snakemake.input.crack_model_transfer},
    figure_dir=Path(snakemake.output.figures[0]).parent,
    fault_paths={name: snakemake.input[name] for name in FAULT_INPUTS},
    speed_shift_paths={name: snakemake.input[name] for name in SPEED_SHIFT_INPUTS},
)
print(f"wrote {path}", file=sys.stderr)
