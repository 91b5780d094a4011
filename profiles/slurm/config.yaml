# Run the same workflow on a SLURM cluster through snakemake-executor-plugin-slurm:
#   pip install -e ".[cluster]"
#   snakemake --profile profiles/slurm
# Snakemake runs on the login node and submits every job (or group of jobs) with sbatch.
# Without slurm_account the plugin takes the account of your recent jobs (sacct), without
# slurm_partition sbatch uses the cluster's default partition; uncomment them below to choose.
# Before the first job is submitted the workflow compares every submission's CPUs, memory and
# time with the nodes and limits of its partition (sinfo) and stops if one can never start.
executor: slurm
jobs: 100                       # jobs queued or running at once
cores: 2                        # the most CPUs one submission asks for: a simulate job's 2 threads
latency-wait: 60                # seconds to wait for outputs to appear on the shared file system
retries: 1                      # resubmit a job once (e.g. after a node failure or scancel)
rerun-incomplete: true
printshellcmds: true

# Resources are per rule name; the simulate jobs' rules are simulate_<j>, simulate_fault_<j> and baseline_<j>
# (j = 0, 1, ...: one per job of jobs.runs_per_job runs, workflow/rules/simulate.smk), which the defaults serve.
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "short"
  runtime: 10                   # minutes: a simulate job of 64 runs takes about 1 min of wall time on 2 CPUs
  mem_mb: 2000                  # a simulate job's two processes hold a run's record each

set-resources:
  stiffness:
    runtime: 3                  # a job takes about 3 s (1 s of it start-up)
  fault_stiffness:
    runtime: 3                  # a job takes 3 to 9 s
  dataset:
    runtime: 20                 # streams the runs one at a time, in the default memory (README: The published tables)
  # The benchmark stage as jobs (gearlib.ml.parts): once one job of 26 min on a loaded 2-core machine (11 min
  # of CPU, 4.2 GB peak) on the default grid, now a part each for detection and averaging per variant, the
  # crack-model transfer, the classifiers, the fault types and the cross-speed protocol, the saved models and
  # the gather; each reads the whole features table (and windows or records), hence the single job's memory.
  benchmark_part:
    mem_mb: 4000
    runtime: 30                 # the largest part is a fraction of the stage's 11 CPU minutes
  benchmark_models:
    mem_mb: 4000
    runtime: 10                 # a few fits at the clean level
  benchmark:
    mem_mb: 4000                # the gather: every part's tables, the POD fits over every variant
    runtime: 15
  report_benchmark:
    mem_mb: 4000

# Every simulate job (the runs of jobs.runs_per_job of one variant and crack depth or fault case) is a submission of
# its own, asking for its 2 threads, so a grid of more jobs than crack depths spreads over as many nodes. A crack
# depth's stiffness table (with stiffness.method: fem, after its fem_crack job) takes seconds: the two are one
# submission per crack depth. Without `cores: 2` a submission asks for the CPUs of all the jobs it could run at
# once, more than a small node may have, and SLURM leaves it pending for ever; the pre-flight check
# (workflow/rules/cluster.smk) says so before anything is submitted.
groups:
  - fem_crack=depth
  - stiffness=depth
