# Each tooth fault of the configuration's faults section at each severity (gearlib.physics.faults), run
# nominally (no specimen variation, no sensor noise) at the paper's operating point: its time response, one job
# per case, for reports/faults.html beside the paper's healthy run (the stiffness tables: rule fault_stiffness).


rule fault_run:
    input:
        config="data/paper/config.yaml",
    output:
        signals="data/faults/{case}/signals.parquet",
    params:
        case=lambda wildcards: FAULT_CASES[wildcards.case].to_dict(),
        paper=config["paper"],
    log:
        "data/logs/faults/{case}.log",
    benchmark:
        "data/benchmarks/faults/{case}.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/fault_run.py"


# The root crack's independent check: the potential energy method against plane finite elements on the same
# tooth at each configured depth, across the whole width (gearlib.physics.fem.comparison.root_crack_comparison).
rule fault_fem:
    output:
        "data/faults/root_crack_fem.parquet",
    params:
        config={**physics_config(config), "fem": config["fem"], "operating_point": config["operating_point"]},
        cases=[c.to_dict() for c in FAULT_CASES.values() if c.fault == "root_crack"],
    log:
        "data/logs/faults/root_crack_fem.log",
    benchmark:
        "data/benchmarks/faults/root_crack_fem.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/fault_fem.py"


rule report_faults:
    input:
        fem=["data/faults/root_crack_fem.parquet"] if any(c.fault == "root_crack" for c in FAULT_CASES.values()) else [],
        stiffness=expand("data/stiffness/faults/{case}.parquet", case=FAULT_CASES),
        signals=expand("data/faults/{case}/signals.parquet", case=FAULT_CASES),
        healthy_stiffness=stiffness_table(config, "0.0"),
        healthy_signals="data/paper/signals_0.0mm.parquet",
    output:
        html="reports/faults.html",
        figures=report_figures("faults", fault_figures(FAULT_CASES), "Tooth faults"),
    params:
        channel=config["paper"]["channel"],
        features=config["report"]["dataset_features"],
    log:
        "data/logs/report/faults.log",
    benchmark:
        "data/benchmarks/report/faults.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/report_faults.py"
