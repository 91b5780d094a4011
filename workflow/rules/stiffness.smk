# Mesh stiffness over one pinion revolution, one table per crack model and crack depth. The
# crack model (gearlib.physics.stiffness_table.crack_model_name) is pem, or the finite-element
# crack with its crack-face friction (fem_mu0, fem_stuck, ...), whose cracked pair takes the
# added compliance of rule fem_crack. Each variant's own stiffness and fem sections pick its model.


rule fem_crack:
    output:
        "data/fem/{model}/crack_{q}mm.parquet",
    wildcard_constraints:
        model="fem_[a-z0-9.]+",
    params:
        config=lambda wildcards: crack_model_config(
            {**physics_config(config), "fem": config["fem"], "operating_point": config["operating_point"]},
            wildcards.model),
    log:
        "data/logs/fem/{model}/crack_{q}mm.log",
    benchmark:
        "data/benchmarks/fem/{model}/crack_{q}mm.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/fem_crack.py"


rule stiffness:
    input:
        fem=fem_table,
    output:
        "data/stiffness/{model}/crack_{q}mm.parquet",
    params:
        config=lambda wildcards: crack_model_config({**physics_config(config), "fem": config["fem"]},
                                                    wildcards.model),
    log:
        "data/logs/stiffness/{model}/crack_{q}mm.log",
    benchmark:
        "data/benchmarks/stiffness/{model}/crack_{q}mm.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/stiffness.py"


# The mesh stiffness of a tooth fault of the faults section at one severity (gearlib.physics.faults): one table per
# case, shared by every variant (their crack models differ in the pitch crack only), by the dataset's runs of that
# case and by the fault page's nominal run.
rule fault_stiffness:
    output:
        "data/stiffness/faults/{case}.parquet",
    params:
        config=physics_config(config),
        case=lambda wildcards: FAULT_CASES[wildcards.case].to_dict(),
    log:
        "data/logs/stiffness/faults/{case}.log",
    benchmark:
        "data/benchmarks/stiffness/faults/{case}.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/fault_stiffness.py"
