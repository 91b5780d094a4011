# The published dataset: the tables (features, raw windows, record-level averages, runs), then, once the benchmark has
# run on them, the card that says what it found (the fault-type benchmark's tables too) and the descriptors holding
# every file's sha256.
from gearlib.ml.fault_types import COLUMNS as FAULT_BENCHMARK_TABLES
from gearlib.ml.speed_shift import COLUMNS as SPEED_SHIFT_TABLES


rule dataset:
    input:
        manifests=every_job_manifest(),  # the simulate jobs' lists of their runs' files, one input per job
    output:
        dataset_table_outputs(),
    params:
        config=dataset_config(config),
        features=every_run("data/features/{variant}/{point}/specimen_{specimen}.parquet"),
        windows=every_run("data/features/{variant}/{point}/specimen_{specimen}_windows.parquet"),
        records=every_run("data/features/{variant}/{point}/specimen_{specimen}_records.parquet"),
    log:
        "data/logs/dataset.log",
    benchmark:
        "data/benchmarks/dataset.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/dataset.py"


rule dataset_card:
    input:
        tables=dataset_tables(),
        detection_metrics="data/benchmark/detection_metrics.parquet",
        pod="data/benchmark/pod.parquet",
        **{name: f"data/benchmark/{name}.parquet" for name in FAULT_BENCHMARK_TABLES},
        **{name: f"data/benchmark/{name}.parquet" for name in SPEED_SHIFT_TABLES},
    output:
        card="data/dataset/README.md",
        croissant="data/dataset/croissant.json",
        datapackage="data/dataset/datapackage.json",
    params:
        config=dataset_config(config),
        benchmark=config["benchmark"],
    log:
        "data/logs/dataset_card.log",
    benchmark:
        "data/benchmarks/dataset_card.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/dataset_card.py"
