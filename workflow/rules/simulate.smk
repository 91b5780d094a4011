# The simulate jobs. The runs of one variant and crack depth (or tooth fault case) share its stiffness table; they
# are cut into jobs of at most jobs.runs_per_job runs (JOB_CHUNKS, common.smk), one rule per job of that cut:
# simulate_<j> (a crack depth's), simulate_fault_<j> (a fault case's), baseline_<j> (a variant's baseline records),
# j = 0, 1, ... A job integrates its runs on its threads (gearlib.dynamics.variation.simulate_runs), then makes each
# one's windows, sensor noise and condition indicators on them too (gearlib.data.jobs.write_runs). One signals,
# features, windows and records file per run; the files do not depend on the cut. Last, the job's manifest
# (job_manifest, common.smk) lists them: the jobs that read a job's files take its manifest as their input.


for job, chunk in enumerate(JOB_CHUNKS):

    # The runs of ``chunk`` at one crack depth, from its stiffness table under the variant's crack model.
    rule:
        name:
            f"simulate_{job}"
        input:
            stiffness=lambda wildcards: stiffness_table(VARIANT_CONFIGS[wildcards.variant], wildcards.crack_depth_mm),
            baselines=chunk_baselines(job),
        output:
            **run_files("{variant}/crack_depth_mm~{crack_depth_mm}", chunk),
            manifest=job_manifest("{variant}/crack_depth_mm~{crack_depth_mm}", job),
        params:
            runs=crack_depth_runs(chunk),
            simulation=lambda wildcards: simulation_config(VARIANT_CONFIGS[wildcards.variant]),
            features=lambda wildcards: features_config(VARIANT_CONFIGS[wildcards.variant]),
            baseline=lambda wildcards: VARIANT_CONFIGS[wildcards.variant]["baseline"],
            baseline_records=chunk_baseline_records(chunk),
            crack_depth_mm=lambda wildcards: float(wildcards.crack_depth_mm),
            fault=None,
        threads: 2
        log:
            f"data/logs/simulate/{{variant}}/crack_depth_mm~{{crack_depth_mm}}_job{job}.log",
        benchmark:
            f"data/benchmarks/simulate/{{variant}}/crack_depth_mm~{{crack_depth_mm}}_job{job}.tsv"
        conda:
            "../envs/gearlib.yaml"
        script:
            "../scripts/simulate.py"

    # The same runs with a tooth fault of the faults section at one severity (gearlib.physics.faults) on pinion tooth
    # 0 and no pitch crack, from the case's stiffness table (rule fault_stiffness), each run with its own torque
    # and noise draws (gearlib.core.seeds.case_key).
    rule:
        name:
            f"simulate_fault_{job}"
        input:
            stiffness="data/stiffness/faults/{case}.parquet",
            baselines=chunk_baselines(job),
        output:
            **run_files("{variant}/fault~{case}", chunk),
            manifest=job_manifest("{variant}/fault~{case}", job),
        params:
            runs=crack_depth_runs(chunk),
            simulation=lambda wildcards: simulation_config(VARIANT_CONFIGS[wildcards.variant]),
            features=lambda wildcards: features_config(VARIANT_CONFIGS[wildcards.variant]),
            baseline=lambda wildcards: VARIANT_CONFIGS[wildcards.variant]["baseline"],
            baseline_records=chunk_baseline_records(chunk),
            crack_depth_mm=0.0,
            fault=lambda wildcards: FAULT_CASES[wildcards.case].to_dict(),
        threads: 2
        log:
            f"data/logs/simulate/{{variant}}/fault~{{case}}_job{job}.log",
        benchmark:
            f"data/benchmarks/simulate/{{variant}}/fault~{{case}}_job{job}.tsv"
        conda:
            "../envs/gearlib.yaml"
        script:
            "../scripts/simulate.py"

    # The baseline records of a variant's runs of ``chunk`` (baseline.enabled): for each specimen and operating
    # point a healthy run of its own (own torque and noise draws), recorded "before" the monitored history and
    # never a row of the dataset; data/features/{variant}/baseline/... holds what the monitored runs of that
    # specimen and point are compared with (gearlib.data.runs.baseline_record). Rules of their own, so the
    # simulate rules' outputs stay one pattern each: the simulate jobs of the same runs, q = 0 included, read
    # them. The job computes the healthy stiffness table itself (under a second, the same function and bytes as
    # data/stiffness/pem/crack_0.0mm.parquet), so that it does not wait for the stiffness stage.
    rule:
        name:
            f"baseline_{job}"
        output:
            signals=per_crack_depth("data/signals/{variant}/baseline/{point}/specimen_{specimen}.parquet", chunk),
            records=per_crack_depth("data/features/{variant}/baseline/{point}/specimen_{specimen}.parquet", chunk),
            manifest=job_manifest("{variant}/baseline", job),
        params:
            runs=crack_depth_runs(chunk),
            simulation=lambda wildcards: simulation_config(VARIANT_CONFIGS[wildcards.variant]),
            features=lambda wildcards: features_config(VARIANT_CONFIGS[wildcards.variant]),
        threads: 2
        log:
            f"data/logs/baseline/{{variant}}_job{job}.log",
        benchmark:
            f"data/benchmarks/baseline/{{variant}}_job{job}.tsv"
        conda:
            "../envs/gearlib.yaml"
        script:
            "../scripts/baseline.py"
