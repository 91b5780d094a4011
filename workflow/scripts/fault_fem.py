"""The root crack by the potential energy method against finite elements (rule fault_fem)."""

import math
import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.core.io import write_parquet
from gearlib.physics.faults import FaultCase
from gearlib.physics.fem.comparison import root_crack_comparison

cases = [FaultCase.from_metadata(c) for c in snakemake.params.cases]
summary, _ = root_crack_comparison(snakemake.params.config, [c.severity * 1e-3 for c in cases],
                                   math.radians(cases[0].parameter("angle_deg")))
write_parquet(summary, snakemake.output[0], metadata={"faults": snakemake.params.cases},
              units={"crack_depth_mm": "mm", "max_pair_drop_pct": "%", "max_pair_drop_at_s_minus_pitch_mm": "mm",
                     "max_mesh_drop_pct": "%", "max_mesh_drop_at_deg": "deg"})
print(summary.to_string(), file=sys.stderr)
