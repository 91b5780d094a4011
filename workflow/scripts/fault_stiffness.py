"""Mesh stiffness table of one tooth fault at one severity (rule fault_stiffness)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.core.io import write_parquet
from gearlib.physics.faults import FaultCase
from gearlib.physics.stiffness_table import STIFFNESS_UNITS, stiffness_table_from_config

config = snakemake.params.config
case = FaultCase.from_metadata(snakemake.params.case)
table = stiffness_table_from_config(config, 0.0, fault=case)
write_parquet(table, snakemake.output[0], metadata={"crack_depth_m": 0.0, "config": config, **case.to_dict()},
              units=STIFFNESS_UNITS)
print(f"{case.label}: mean mesh stiffness {table['mesh_stiffness_N_per_m'].mean():.6g} N/m", file=sys.stderr)
