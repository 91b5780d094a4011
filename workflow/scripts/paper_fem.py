"""The crack model against finite elements for the paper report (rule paper_fem)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import pandas as pd

from gearlib.physics.fem.comparison import pem_fem_comparison
from gearlib.core.io import read_metadata, write_parquet

tables = {read_metadata(p)["crack_depth_m"]: pd.read_parquet(p) for p in snakemake.input}
summary, curves = pem_fem_comparison(snakemake.params.config, tables)
write_parquet(summary, snakemake.output.summary, metadata={"config": snakemake.params.config},
              units={"crack_depth_mm": "mm", "model": "1", "max_pair_drop_pct": "%",
                     "max_pair_drop_at_s_minus_pitch_mm": "mm", "max_mesh_drop_pct": "%",
                     "max_mesh_drop_at_deg": "deg"})
write_parquet(curves, snakemake.output.curves, metadata={"config": snakemake.params.config},
              units={"crack_depth_mm": "mm", "model": "1", "path_m": "m", "s_minus_pitch_mm": "mm",
                     "added_compliance_m_per_N": "m/N"})
print(summary.to_string(), file=sys.stderr)
