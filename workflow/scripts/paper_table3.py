"""The paper's Table 3 indices of every channel of the nominal runs (rule paper_table3)."""

import sys

sys.stderr = open(snakemake.log[0], "w", buffering=1)

import pandas as pd

from gearlib.core.io import read_metadata, write_parquet
from gearlib.report.table3 import table3

signals = {read_metadata(p)["crack_depth_m"]: pd.read_parquet(p) for p in snakemake.input}
table = table3(signals).reset_index()
write_parquet(table, snakemake.output[0], units={c: "mm" if c == "crack_depth_mm" else "1"
                                                 for c in table.columns if c != "channel"})
print(table.to_string(), file=sys.stderr)
