"""One nominal run of the paper's operating point (rule paper_simulation), as `gearlib simulate`."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.dynamics.signal_file import write_simulation

paper = snakemake.params.paper
path = write_simulation(
    snakemake.output[0],
    crack_depth_m=float(snakemake.wildcards.q) * 1e-3,
    input_torque_Nm=paper["input_torque_Nm"],
    speed_rpm=paper["speed_rpm"],
    duration_s=paper["duration_s"],
    config_path=snakemake.input.config,
    progress=False,
)
print(f"wrote {path}", file=sys.stderr)
