"""Mesh stiffness under both readings of the crack point g (rule paper_g_readings)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.core.io import write_parquet
from gearlib.core.parameters import load_config
from gearlib.physics.g_readings import g_reading_comparison

config = load_config(snakemake.input.config)
table = g_reading_comparison(config, config["paper"]["crack_depth_mm"])
write_parquet(table, snakemake.output[0], metadata={"config": config},
              units={"reading": "1", "crack_depth_mm": "mm", "pinion_angle_rad": "rad",
                     "mesh_stiffness_N_per_m": "N/m"})
