# Every run of one variant and crack depth in one job: its time response (on the job's threads,
# gearlib.dynamics.variation.simulate_runs), then its windows, sensor noise and condition indicators
# (gearlib.data.runs.write_run_tables). The runs share the crack depth's stiffness table, and
# together they outweigh the job's start-up (Python, imports, numba's cache: `gearlib bench
# --pipeline`). One signals, features, windows and records file per run.


rule simulate:
    input:
        stiffness=lambda wildcards: stiffness_table(VARIANT_CONFIGS[wildcards.variant], wildcards.crack_depth_mm),
        baselines=lambda wildcards: baseline_records(wildcards.variant),
    output:
        signals=per_crack_depth("data/signals/{variant}/crack_depth_mm~{crack_depth_mm}/{point}/specimen_{specimen}.parquet"),
        features=per_crack_depth(
            "data/features/{variant}/crack_depth_mm~{crack_depth_mm}/{point}/specimen_{specimen}.parquet"
        ),
        windows=per_crack_depth(
            "data/features/{variant}/crack_depth_mm~{crack_depth_mm}/{point}/specimen_{specimen}_windows.parquet"
        ),
        records=per_crack_depth(
            "data/features/{variant}/crack_depth_mm~{crack_depth_mm}/{point}/specimen_{specimen}_records.parquet"
        ),
    params:
        runs=crack_depth_runs(),
        simulation=lambda wildcards: simulation_config(VARIANT_CONFIGS[wildcards.variant]),
        features=lambda wildcards: features_config(VARIANT_CONFIGS[wildcards.variant]),
        baseline=lambda wildcards: VARIANT_CONFIGS[wildcards.variant]["baseline"],
        crack_depth_mm=lambda wildcards: float(wildcards.crack_depth_mm),
        fault=None,
    threads: 2
    log:
        "data/logs/simulate/{variant}/crack_depth_mm~{crack_depth_mm}.log",
    benchmark:
        "data/benchmarks/simulate/{variant}/crack_depth_mm~{crack_depth_mm}.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/simulate.py"


# The same job for a tooth fault of the faults section at one severity (gearlib.physics.faults): every operating
# point and specimen of a variant with that fault on pinion tooth 0 and no pitch crack, from the case's stiffness
# table (rule fault_stiffness), each run with its own torque and noise draws (gearlib.core.seeds.case_key).
use rule simulate as simulate_fault with:
    input:
        stiffness="data/stiffness/faults/{case}.parquet",
        baselines=lambda wildcards: baseline_records(wildcards.variant),
    output:
        signals=per_crack_depth("data/signals/{variant}/fault~{case}/{point}/specimen_{specimen}.parquet"),
        features=per_crack_depth("data/features/{variant}/fault~{case}/{point}/specimen_{specimen}.parquet"),
        windows=per_crack_depth("data/features/{variant}/fault~{case}/{point}/specimen_{specimen}_windows.parquet"),
        records=per_crack_depth("data/features/{variant}/fault~{case}/{point}/specimen_{specimen}_records.parquet"),
    params:  # laid over the simulate rule's (Snakemake merges params; input and output are replaced whole)
        crack_depth_mm=0.0,
        fault=lambda wildcards: FAULT_CASES[wildcards.case].to_dict(),
    log:
        "data/logs/simulate/{variant}/fault~{case}.log",
    benchmark:
        "data/benchmarks/simulate/{variant}/fault~{case}.tsv"


# The baseline records of a variant (baseline.enabled): for each specimen and operating point a
# healthy run of its own (own torque and noise draws), recorded "before" the monitored history
# and never a row of the dataset; data/features/{variant}/baseline/... holds what the monitored
# runs of that specimen and point are compared with (gearlib.data.runs.baseline_record). One job per
# variant, as a rule of its own so the simulate rule's outputs stay one pattern: every simulate
# job of the variant, q = 0 included, reads them. The job computes the healthy stiffness table
# itself (under a second, the same function and bytes as data/stiffness/pem/crack_0.0mm.parquet):
# reading that file would put it between the q = 0 stiffness and simulate jobs, which the SLURM
# profile submits as one group, and Snakemake refuses a group that depends on itself.
rule baseline:
    output:
        signals=per_crack_depth("data/signals/{variant}/baseline/{point}/specimen_{specimen}.parquet"),
        records=per_crack_depth("data/features/{variant}/baseline/{point}/specimen_{specimen}.parquet"),
    params:
        runs=crack_depth_runs(),
        simulation=lambda wildcards: simulation_config(VARIANT_CONFIGS[wildcards.variant]),
        features=lambda wildcards: features_config(VARIANT_CONFIGS[wildcards.variant]),
    threads: 2
    log:
        "data/logs/baseline/{variant}.log",
    benchmark:
        "data/benchmarks/baseline/{variant}.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/baseline.py"
