"""The baseline records of one job of a variant (rules baseline_<j>): a healthy run per specimen and operating point."""

import sys
import time

sys.stderr = open(snakemake.log[0], "w", buffering=1)

from gearlib.data.jobs import write_baselines, write_manifest
from gearlib.physics.stiffness_table import stiffness_table_from_config

start = time.perf_counter()
params = snakemake.params
table = stiffness_table_from_config(params.simulation, 0.0)  # healthy: no finite-element term
out = snakemake.output
for rid, rows in write_baselines(params.simulation, params.features, table, params.runs, out.signals, out.records,
                                 snakemake.threads):
    print(f"baseline {rid}: {rows} record rows, {time.perf_counter() - start:.2f} s into the job", file=sys.stderr)
write_manifest(out.manifest, {"signals": out.signals, "records": out.records})
