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
cores: 1                        # the most CPUs one submission asks for (and any job's threads)
latency-wait: 60                # seconds to wait for outputs to appear on the shared file system
retries: 1                      # resubmit a job once (e.g. after a node failure or scancel)
rerun-incomplete: true
printshellcmds: true

default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "short"
  runtime: 10                   # minutes
  mem_mb: 1000

set-resources:
  stiffness:
    runtime: 3                  # a job takes about 3 s (1 s of it start-up)
  simulate:
    runtime: 10                 # every run of one variant and crack depth: about 15 s on the default grid (27 runs)
  fault_stiffness:
    runtime: 3                  # a job takes 3 to 9 s
  simulate_fault:
    runtime: 10                 # every run of one variant and tooth fault: as a crack depth's
  dataset:
    mem_mb: 4000                # holds every window of the dataset in memory
    runtime: 20
  # The benchmark stage as jobs (gearlib.ml.parts): once one job of 26 min on a loaded 2-core machine (11 min
  # of CPU, 4.2 GB peak) on the default grid, now a part each for detection and averaging per variant, the
  # crack-model transfer, the classifiers, the fault types and the cross-speed protocol, the saved models and
  # the gather; each reads the whole features table (and windows or records), hence the single job's memory.
  benchmark_part:
    mem_mb: 4000
    runtime: 30                 # the largest part is a fraction of the stage's 11 CPU minutes (1 thread here)
  benchmark_models:
    mem_mb: 4000
    runtime: 10                 # a few fits at the clean level
  benchmark:
    mem_mb: 4000                # the gather: every part's tables, the POD fits over every variant
    runtime: 15
  report_benchmark:
    mem_mb: 4000

# A stiffness job takes seconds, and the simulate jobs of its crack depth (one per variant, every
# run of that variant and depth: signals, features, windows) need its table: they (and fem_crack,
# with stiffness.method: fem) form one submission per crack depth, so the default grid's 18 short
# jobs (2 variants) become 6 SLURM jobs (the baseline job of each variant, lone, makes its own
# healthy table so that the q = 0 group does not depend on itself). The plugin runs a submission's jobs one after another
# (--jobs 1), so it needs one CPU: `cores: 1` makes Snakemake ask for 1 CPU, 1000 MB and the
# runtimes of its jobs in series (3 + 2 x 10 = 23 minutes). Without it a submission asks for the CPUs of all the jobs it could run
# at once (a group of 9 grid points asked for 9 CPUs), more than a small node may have, and SLURM
# leaves it pending for ever; the pre-flight check (workflow/rules/cluster.smk) now says so.
groups:
  - fem_crack=depth
  - stiffness=depth
  - simulate=depth
  - fault_stiffness=depth       # likewise one submission per tooth fault case: its table and its simulate jobs
  - simulate_fault=depth
