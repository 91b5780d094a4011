# Self-contained HTML reports under reports/, and their figures as PNG for Snakemake's own
# report (snakemake --report reports/workflow-report.html), each with a caption from
# workflow/report/<page>_<figure>.rst (report_figures in common.smk).
from gearlib.report.benchmark_page import BENCHMARK_FIGURES, FAULT_FIGURES, FAULT_INPUTS, SPEED_SHIFT_INPUTS
from gearlib.report.dataset_page import DATASET_FIGURES, PROFILE_FIGURE
from gearlib.report.paper_page import PAPER_FIGURES



rule report_paper:
    input:
        config="data/paper/config.yaml",
        stiffness=[stiffness_table(config, q) for q in PAPER_DEPTHS],
        signals=expand("data/paper/signals_{q}mm.parquet", q=PAPER_DEPTHS),
        table3="data/paper/table3.parquet",
        modes="data/paper/modes.json",
        readings="data/paper/g_readings.parquet",
        fem_summary="data/paper/fem_comparison.parquet",
        fem_curves="data/paper/fem_curves.parquet",
    output:
        html="reports/paper.html",
        figures=report_figures("paper", PAPER_FIGURES, "Paper reproduction"),
    log:
        "data/logs/report/paper.log",
    benchmark:
        "data/benchmarks/report/paper.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/report_paper.py"


rule report_dataset:
    input:
        features=dataset_table("features"),
        profile=profile_record(),
    output:
        html="reports/dataset.html",
        figures=report_figures("dataset", DATASET_FIGURES + ((PROFILE_FIGURE,) if profile_record() else ()), "Dataset"),
    params:
        report=config["report"],
    log:
        "data/logs/report/dataset.log",
    benchmark:
        "data/benchmarks/report/dataset.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/report_dataset.py"


rule report_benchmark:
    input:
        scores="data/benchmark/scores.parquet",
        summary="data/benchmark/summary.parquet",
        confusion="data/benchmark/confusion.parquet",
        detections="data/benchmark/detections.parquet",
        detection_metrics="data/benchmark/detection_metrics.parquet",
        pod="data/benchmark/pod.parquet",
        pod_curves="data/benchmark/pod_curves.parquet",
        averaging_a90="data/benchmark/averaging_a90.parquet",
        crack_models="data/benchmark/crack_models.parquet",
        crack_model_transfer="data/benchmark/crack_model_transfer.parquet",
        **{name: f"data/benchmark/{name}.parquet" for name in FAULT_INPUTS},
        **{name: f"data/benchmark/{name}.parquet" for name in SPEED_SHIFT_INPUTS},
    output:
        html="reports/benchmark.html",
        figures=report_figures("benchmark", BENCHMARK_FIGURES + FAULT_FIGURES, "Benchmark"),
    log:
        "data/logs/report/benchmark.log",
    benchmark:
        "data/benchmarks/report/benchmark.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/report_benchmark.py"
