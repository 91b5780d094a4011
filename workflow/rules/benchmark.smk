# The fault-classifier benchmark on the published dataset (gearlib.ml.stage): nested cross-validated
# scores under each protocol, confusion matrices, the summary and the saved models; detectors
# at a fixed false-alarm rate and their probability of detection (gearlib.ml.detection, gearlib.ml.pod),
# per window and per revolutions averaged (gearlib.ml.averaging); for a dataset with tooth faults the
# fault-type benchmark (gearlib.ml.fault_types; its tables empty, with their columns, without them); the
# cross-speed protocol (gearlib.ml.speed_shift: trained at constant speed, tested under the speed profiles,
# and the reverse; its tables empty with the status no_profile_rows for a dataset without profile rows).
# As several jobs (gearlib.ml.parts): one per part (detection and averaging per variant, the crack-model
# transfer, the classifiers, the fault types, the cross-speed protocol), the saved models, and the gather,
# which writes what gearlib.ml.stage.write_benchmark writes in one process, byte for byte.


rule benchmark_part:
    input:
        **BENCHMARK_INPUTS,
    output:
        directory("data/benchmark/parts/{part}"),
    params:
        benchmark=config["benchmark"],
    wildcard_constraints:
        part=BENCHMARK_PART,
    # One thread: on 2 cores two parts run at once. Tiny grid, idle machine: 71 s wall for the stage, against 127 s
    # with 2 threads a part and 61 s for the single job in one process (README: The benchmark stage as jobs).
    threads: 1
    log:
        "data/logs/benchmark/{part}.log",
    benchmark:
        "data/benchmarks/benchmark/{part}.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/benchmark_part.py"


rule benchmark_models:
    input:
        **BENCHMARK_INPUTS,
    output:
        models=directory("data/benchmark/models"),
    params:
        benchmark=config["benchmark"],
    threads: 1
    log:
        "data/logs/benchmark/models.log",
    benchmark:
        "data/benchmarks/benchmark/models.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/benchmark_models.py"


rule benchmark:
    input:
        **BENCHMARK_INPUTS,
        parts=expand("data/benchmark/parts/{part}", part=BENCHMARK_PARTS),
    output:
        scores="data/benchmark/scores.parquet",
        confusion="data/benchmark/confusion.parquet",
        summary="data/benchmark/summary.parquet",
        summary_md="data/benchmark/summary.md",
        detections="data/benchmark/detections.parquet",
        detection_metrics="data/benchmark/detection_metrics.parquet",
        pod="data/benchmark/pod.parquet",
        pod_curves="data/benchmark/pod_curves.parquet",
        averaging_detections="data/benchmark/averaging_detections.parquet",
        averaging_metrics="data/benchmark/averaging_metrics.parquet",
        averaging_pod="data/benchmark/averaging_pod.parquet",
        averaging_a90="data/benchmark/averaging_a90.parquet",
        crack_models="data/benchmark/crack_models.parquet",
        crack_model_transfer="data/benchmark/crack_model_transfer.parquet",
        fault_scores="data/benchmark/fault_scores.parquet",
        fault_confusion="data/benchmark/fault_confusion.parquet",
        fault_recall="data/benchmark/fault_recall.parquet",
        fault_severity="data/benchmark/fault_severity.parquet",
        fault_detection_metrics="data/benchmark/fault_detection_metrics.parquet",
        fault_detection_recall="data/benchmark/fault_detection_recall.parquet",
        fault_pod="data/benchmark/fault_pod.parquet",
        speed_shift_detection="data/benchmark/speed_shift_detection.parquet",
        speed_shift_classifiers="data/benchmark/speed_shift_classifiers.parquet",
        speed_shift_headline="data/benchmark/speed_shift_headline.parquet",
    params:
        benchmark=config["benchmark"],
    log:
        "data/logs/benchmark.log",
    benchmark:
        "data/benchmarks/benchmark.tsv"
    conda:
        "../envs/gearlib.yaml"
    script:
        "../scripts/benchmark.py"
