"""Finite-element added compliance dC(s) of one crack depth along the path (rule fem_crack)."""

import sys
import time

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.physics.fem.crack import ADDED_COMPLIANCE_UNITS, added_compliance_from_config
from gearlib.core.io import write_parquet

crack_depth_m = float(snakemake.wildcards.q) * 1e-3
start = time.perf_counter()
table, metadata = added_compliance_from_config(snakemake.params.config, crack_depth_m)
write_parquet(table, snakemake.output[0], metadata=metadata, units=ADDED_COMPLIANCE_UNITS)
print(f"crack depth {crack_depth_m:g} m: {metadata.get('dofs', 0)} DOFs, largest dC "
      f"{table['added_compliance_m_per_N'].max():.4g} m/N, {time.perf_counter() - start:.1f} s", file=sys.stderr)
