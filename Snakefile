# gearlib workflow: mesh stiffness -> simulations and features -> dataset -> benchmark -> reports.
# Run: snakemake --cores 2 (default grid) or --configfile config/test.yaml (tiny CI grid).
from snakemake.utils import min_version

from gearlib.core.parameters import validate_config

min_version("9.0")


configfile: "config/config.yaml"


# Stop on a bad value before any job is scheduled: the library's check (workflow/schemas/config.schema.yaml),
# the one load_config and the command line run. The schema fills nothing: config/config.yaml holds every default.
validate_config(config)


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/cluster.smk"


# Grid values in file names are plain decimal numbers.
wildcard_constraints:
    q=r"\d+(\.\d+)?",
    crack_depth_mm=r"\d+(\.\d+)?",
    input_torque_Nm=r"\d+(\.\d+)?",
    speed_rpm=r"\d+(\.\d+)?",
    variant=r"[a-z][a-z0-9_]*",
    model=r"pem|fem_[a-z0-9.]+",
    case=r"[a-z_]+?(_\d+(\.\d+)?mm)?",


rule all:
    input:
        all_outputs(),
    default_target: True


include: "workflow/rules/stiffness.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/benchmark.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/faults.smk"
include: "workflow/rules/report.smk"
