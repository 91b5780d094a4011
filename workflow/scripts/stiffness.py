"""Mesh stiffness table of one crack depth (rule stiffness)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import pandas as pd

from gearlib.physics.fem.crack import added_compliance_interpolant
from gearlib.core.io import write_parquet
from gearlib.physics.stiffness_table import STIFFNESS_UNITS, stiffness_method, stiffness_table_from_config

config = snakemake.params.config
crack_depth_m = float(snakemake.wildcards.q) * 1e-3
method = stiffness_method(config)
added = added_compliance_interpolant(pd.read_parquet(snakemake.input.fem)) if snakemake.input.fem else None
table = stiffness_table_from_config(config, crack_depth_m, added)
write_parquet(table, snakemake.output[0],
              metadata={"crack_depth_m": crack_depth_m, "stiffness_method": method, "config": config},
              units=STIFFNESS_UNITS)
print(f"crack depth {crack_depth_m:g} m ({method}): mean mesh stiffness "
      f"{table['mesh_stiffness_N_per_m'].mean():.6g} N/m", file=sys.stderr)
