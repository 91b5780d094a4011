"""The runs of one job of a crack depth or tooth fault (rules simulate_<j>, simulate_fault_<j>): signals, then features, windows and
records; a diverging run fails the job."""

import sys
import time

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import pandas as pd

from gearlib.data.jobs import write_runs
from gearlib.physics.faults import FaultCase

start = time.perf_counter()
table = pd.read_parquet(snakemake.input.stiffness)
out = snakemake.output
params = snakemake.params
baselines = list(snakemake.input.baselines) or None  # in the order of params.runs (crack_depth_runs)
fault = FaultCase.from_metadata(params.fault) if params.fault else None
for rid, rows in write_runs(params.simulation, params.features, table, params.crack_depth_mm, params.runs,
                            out.signals, out.features, out.windows, out.records, snakemake.threads, baselines, fault):
    print(f"run {rid}: {rows} feature rows, {time.perf_counter() - start:.2f} s into the job", file=sys.stderr)
