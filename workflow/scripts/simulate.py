"""The runs of one job of a crack depth or tooth fault (rules simulate_<j>, simulate_fault_<j>): signals, then features, windows and
records; a diverging run fails the job."""

import sys
import time

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import pandas as pd

from gearlib.data.jobs import listed_files, write_manifest, write_runs
from gearlib.physics.faults import FaultCase

start = time.perf_counter()
table = pd.read_parquet(snakemake.input.stiffness)
out = snakemake.output
params = snakemake.params
# the records of params.runs' baselines, in their order, each listed by the baseline job's manifest
baselines = (listed_files(snakemake.input.baselines, {"records": params.baseline_records})["records"]
             if params.baseline_records else None)
fault = FaultCase.from_metadata(params.fault) if params.fault else None
for rid, rows in write_runs(params.simulation, params.features, table, params.crack_depth_mm, params.runs,
                            out.signals, out.features, out.windows, out.records, snakemake.threads, baselines, fault):
    print(f"run {rid}: {rows} feature rows, {time.perf_counter() - start:.2f} s into the job", file=sys.stderr)
write_manifest(out.manifest, {"signals": out.signals, "features": out.features, "windows": out.windows,
                              "records": out.records})
