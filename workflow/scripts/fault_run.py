"""One tooth fault at one severity (rule fault_run): its nominal run at the paper's operating point."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.dynamics.signal_file import write_simulation
from gearlib.physics.faults import FaultCase

case = FaultCase.from_metadata(snakemake.params.case)
paper = snakemake.params.paper
path = write_simulation(snakemake.output.signals, 0.0, paper["input_torque_Nm"], paper["speed_rpm"],
                        paper["duration_s"], config_path=snakemake.input.config, progress=False, fault=case)
print(f"wrote {path}", file=sys.stderr)
