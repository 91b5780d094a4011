# Helpers of the workflow: the grid, the file names and the checks the schema cannot express.
import itertools
import re

import pandas as pd
from snakemake.utils import Paramspace

from gearlib.signals.windows import record_spans_s, window_starts
from gearlib.core.channels import DEFAULT_CHANNELS
from gearlib.sensors.housing import check_resonances
from gearlib.core.parameters import ParameterError
from gearlib.core.variants import variant_config
from gearlib.data.jobs import depth_runs, grid_points, job_chunks
from gearlib.ml.parts import part_names
from gearlib.sensors.path import sensor_config
from gearlib.physics.faults import fault_cases
from gearlib.physics.stiffness_table import crack_model_config, crack_model_name
from gearlib.data.schema import TABLE_PATHS


def grid_table(config):
    """Every (crack depth, input torque, speed) combination of the config's grid, one per row."""
    g = config["grid"]
    names = ["crack_depth_mm", "input_torque_Nm", "speed_rpm"]
    rows = itertools.product(*(sorted(float(v) for v in g[n]) for n in names))
    return pd.DataFrame(list(rows), columns=names)


def check_config(config):
    """Cross-key checks beyond the schema, before any job runs (ParameterError names the keys)."""
    z1 = config["gear_pair"]["teeth_pinion"]
    n = config["stiffness"]["positions_per_revolution"]
    if n % z1:
        raise ParameterError(f"stiffness.positions_per_revolution = {n} must be a multiple of "
                             f"gear_pair.teeth_pinion = {z1}")
    check_record(config)


def check_record(config, tachometer=False):
    """The record each simulate job asks for must hold every window and the record-level averages
    (with the tachometer the windows of gearlib.signals.windows.tacho_windows, which the duration
    provides for)."""
    fs = config["simulation"]["fs_hz"]
    f = config["features"]
    for speed in config["grid"]["speed_rpm"]:
        record_s, _ = record_spans_s(fs, speed, f, tachometer)
        window_starts(int(record_s * fs), fs, speed, f["revolutions_per_window"], f["windows_per_run"])
        window_starts(int(record_s * fs), fs, speed, f["record_revolutions"], 1)


def check_sensor(config):
    """A variant's sensor path against its simulation (gearlib.sensors.path; ParameterError names the keys)."""
    sensor = sensor_config(config)
    if sensor.housing:
        check_resonances(sensor.housing.resonances, config["simulation"]["fs_hz"], config["simulation"]["transient_s"])
    if sensor.adc:
        channels = DEFAULT_CHANNELS + (("acc_housing",) if sensor.housing else ())
        unknown = sorted(set(sensor.adc.full_scale) - set(channels))
        if unknown:
            raise ParameterError(f"sensor.adc.range names channels {unknown}; the runs record {list(channels)}")
    check_record(config, sensor.tachometer)


check_config(config)

# Every tooth fault and severity of the faults section, checked against the pair's geometry before any job
# (gearlib.physics.faults; ParameterError names the key and its range in its unit), by file-name label.
FAULT_CASES = {case.name: case for case in fault_cases(config)}


def fault_figures(cases):
    """The fault page's figures: a stiffness and a spectrum figure per fault type (gearlib.report.faults_page)."""
    kinds = list(dict.fromkeys(c.fault for c in cases.values()))
    return [f"{what}_{kind}" for kind in kinds for what in ("stiffness", "spectrum")]


def variant_configs(config):
    """Each variant's configuration (config/variants/<name>.yaml laid over the config), checked by
    variant_config against workflow/schemas/variant.schema.yaml (and config.schema.yaml)."""
    out = {}
    for name in config["variants"]:
        merged = variant_config(config, name, "config/variants")
        check_sensor(merged)
        out[name] = merged
    return out


def variant_sections(config):
    """The sections each variant sets (as checked): what differs between the datasets."""
    return {name: {k: v for k, v in merged.items() if k != "variant" and config.get(k) != v}
            for name, merged in VARIANT_CONFIGS.items()}


VARIANT_CONFIGS = variant_configs(config)

# After the variants' own checks: the classifier experiments' variant must be one of them.
CLASSIFIER_VARIANT = config["benchmark"]["classifier_variant"]
if len(config["variants"]) > 1 and CLASSIFIER_VARIANT not in config["variants"]:  # as gearlib.ml.config.classifier_variant_of
    raise ParameterError(f"benchmark.classifier_variant = {CLASSIFIER_VARIANT!r} must be one of variants = "
                         f"{config['variants']} (the classifier experiments run on one variant)")

# Directory-style wildcard pattern: crack_depth_mm~0.3/input_torque_Nm~40.0/speed_rpm~1000.0
paramspace = Paramspace(grid_table(config))
SPECIMENS = list(range(config["specimens"]["count"]))


# The runs of one variant and crack depth (or tooth fault case), which share its stiffness table: every operating
# point (torque, speed) and specimen, then the profile points of grid.profiles (each checked here, before any job)
# at every torque of grid.profile_torques_Nm: (input torque, speed) and (input torque, point), in the grid's
# order (gearlib.data.jobs.grid_points, the order of depth_runs too).
POINTS, PROFILE_POINTS = grid_points(config)
# Those runs (gearlib.data.jobs.depth_runs) cut into simulate jobs of at most jobs.runs_per_job
# (gearlib.data.jobs.job_chunks), so that a job's work outweighs its start-up (Python, imports, numba's cache) and
# the number of jobs grows with the grid: each job's runs as a range of indices into DEPTH_RUNS. A variant's
# baseline records are cut the same way.
DEPTH_RUNS = depth_runs(config)
JOB_CHUNKS = job_chunks(len(DEPTH_RUNS), config["jobs"]["runs_per_job"])


def point_directories():
    """The ``{point}`` of every operating point: input_torque_Nm~<T>/speed_rpm~<n> (as in
    paramspace.instance_patterns), then input_torque_Nm~<T>/profile~<name>."""
    return ([f"input_torque_Nm~{T}/speed_rpm~{n}" for T, n in POINTS]
            + [f"input_torque_Nm~{T}/profile~{point.name}" for T, point in PROFILE_POINTS])


def per_crack_depth(pattern, chunk=None):
    """One path per operating point and specimen of a crack depth: ``pattern`` with ``{point}``
    (:func:`point_directories`) and ``{specimen}`` filled, ``{variant}`` and ``{crack_depth_mm}`` left; only
    the runs of ``chunk`` (a range of :data:`JOB_CHUNKS`), if given."""
    paths = [pattern.replace("{point}", point).replace("{specimen}", str(s))
             for point in point_directories() for s in SPECIMENS]
    return paths if chunk is None else paths[chunk.start:chunk.stop]


def crack_depth_runs(chunk):
    """The runs of ``chunk`` (a range of :data:`JOB_CHUNKS`) of a crack depth (gearlib.data.jobs.depth_runs), in
    the order of per_crack_depth's paths: (input torque [N·m], speed [rpm], specimen), a profile point's with
    the point (gearlib.dynamics.profile_points.ProfilePoint.to_dict) and its n(0) as the speed."""
    return DEPTH_RUNS[chunk.start:chunk.stop]


def job_manifest(root, job):
    """The manifest of simulate job ``job`` under ``root`` (``{variant}/crack_depth_mm~{crack_depth_mm}``,
    ``{variant}/fault~{case}`` or ``{variant}/baseline``): the list of its files (gearlib.data.jobs.write_manifest).
    Later jobs take it as their input in place of the files it lists, so that Snakemake matches one
    input per job, not one per run file, against the rules' outputs."""
    return f"data/features/{root}/job{job}.json"


def run_files(root, chunk):
    """The signals, features, windows and records files of the runs of ``chunk`` under ``root`` (the
    ``{variant}/crack_depth_mm~{crack_depth_mm}`` or ``{variant}/fault~{case}`` of data/signals and data/features)."""
    features = f"data/features/{root}/{{point}}/specimen_{{specimen}}"
    return {"signals": per_crack_depth(f"data/signals/{root}/{{point}}/specimen_{{specimen}}.parquet", chunk),
            "features": per_crack_depth(f"{features}.parquet", chunk),
            "windows": per_crack_depth(f"{features}_windows.parquet", chunk),
            "records": per_crack_depth(f"{features}_records.parquet", chunk)}


def baseline_records(variant, chunk):
    """The baseline records a simulate job of ``variant`` reads for the runs of ``chunk``, in the order of its runs
    (none when the variant's baseline.enabled is false)."""
    if not VARIANT_CONFIGS[variant]["baseline"]["enabled"]:
        return []
    return [p.replace("{variant}", variant) for p in per_crack_depth(
        "data/features/{variant}/baseline/{point}/specimen_{specimen}.parquet", chunk)]


def chunk_baselines(job):
    """The input function of a simulate job's baseline records: the manifest of the variant's baseline job of
    the same runs (gearlib.data.jobs.listed_files checks it lists baseline_records), none when
    baseline.enabled is false."""
    return lambda wildcards: ([job_manifest(f"{wildcards.variant}/baseline", job)]
                              if VARIANT_CONFIGS[wildcards.variant]["baseline"]["enabled"] else [])


def chunk_baseline_records(chunk):
    """The params function of a simulate job's baseline records (:func:`baseline_records` of its runs)."""
    return lambda wildcards: baseline_records(wildcards.variant, chunk)


def every_run(pattern):
    """``pattern`` (with ``{variant}``, ``{point}``, ``{specimen}``) for every run of every variant: the
    pitch crack's grid (``{point}`` a crack depth, torque and speed), its profile points (a crack depth, torque
    and ``profile~<name>``), then each tooth fault's (``fault~<case>``, each operating point)."""
    profiled = [f"crack_depth_mm~{q}/input_torque_Nm~{T}/profile~{point.name}"
                for q in sorted(float(v) for v in config["grid"]["crack_depth_mm"]) for T, point in PROFILE_POINTS]
    faulted = [f"fault~{case}/{point}" for case in FAULT_CASES for point in point_directories()]
    return expand(pattern, variant=config["variants"], point=[*paramspace.instance_patterns, *profiled, *faulted],
                  specimen=SPECIMENS)


def every_job_manifest():
    """The manifest of every simulate job of every variant (job_manifest): each crack depth's jobs (its
    constant points, then its profile points), then each tooth fault's; together they list every run."""
    depths = sorted(float(v) for v in config["grid"]["crack_depth_mm"])
    roots = [f"crack_depth_mm~{q}" for q in depths] + [f"fault~{case}" for case in FAULT_CASES]
    return [job_manifest(f"{variant}/{root}", job) for variant in config["variants"] for root in roots
            for job in range(len(JOB_CHUNKS))]


def physics_config(config):
    """The sections that define the machine and the simulation (rerun when they change)."""
    keys = ("gear_pair", "crack", "disks", "pinion_shaft", "gear_shaft", "stiffness", "simulation", "drive")
    return {k: config[k] for k in keys}


def simulation_config(config):
    """What a simulation job of a variant depends on (``config``: the variant's): physics, seed,
    the specimens and their errors, the sensor path, record length."""
    keys = ("seed", "specimens", "errors", "sensor", "variant", "features")
    return {**physics_config(config), **{k: config[k] for k in keys}}


def features_config(config):
    """What the features of a run depend on: the teeth (for the mesh orders), seed, windows, noise."""
    return {
        "gear_pair": config["gear_pair"],
        "seed": config["seed"],
        "features": config["features"],
        "noise": config["noise"],
        "sensor": config["sensor"],
        "dataset": {"window_dtype": config["dataset"]["window_dtype"]},
    }


def dataset_config(config):
    """The experiment as the dataset card records it (not the benchmark or report settings)."""
    keys = ("seed", "grid", "faults", "variants", "specimens", "features", "noise", "dataset", "fem")
    return {**physics_config(config), **{k: config[k] for k in keys}, "variant_sections": variant_sections(config)}


def dataset_table(name):
    """The path of a published table: a folder partitioned by variant, or runs.parquet (gearlib.data.schema)."""
    return f"data/dataset/{TABLE_PATHS[name]}"


def dataset_tables():
    """The tables of the published dataset (rule dataset), the partitioned ones as folders."""
    return [dataset_table(name) for name in ("features", "windows", "records", "runs")]


def dataset_table_outputs():
    """dataset_tables() as the outputs of the dataset rule, the folders marked directory()."""
    return [p if p.endswith(".parquet") else directory(p) for p in dataset_tables()]


def dataset_card_files():
    """The card and descriptors, written after the benchmark they report (rule dataset_card)."""
    return expand("data/dataset/{name}", name=["README.md", "croissant.json", "datapackage.json"])


def dataset_files():
    return dataset_tables() + dataset_card_files()


# The benchmark stage's parts, one job each (gearlib.ml.parts), and the tables every one of its jobs reads.
BENCHMARK_PARTS = part_names(config["variants"])
BENCHMARK_PART = "|".join(re.escape(p) for p in BENCHMARK_PARTS)  # the {part} wildcard: one of them
BENCHMARK_INPUTS = {name: dataset_table(name) for name in ("features", "windows", "records")}


def all_outputs():
    """Default targets: the dataset, the benchmark (its saved models a job of their own) and the reports."""
    benchmark = expand("data/benchmark/{name}", name=["scores.parquet", "summary.parquet",
                                                      "summary.md", "confusion.parquet", "models"])
    reports = expand("reports/{name}.html", name=["paper", "dataset", "benchmark"] + (["faults"] if FAULT_CASES else []))
    return dataset_files() + benchmark + reports


def paper_depths(config):
    """The paper's crack depths as file-name strings; 0 (the healthy reference) is required."""
    depths = [float(q) for q in config["paper"]["crack_depth_mm"]]
    if 0.0 not in depths:
        raise ParameterError(f"paper.crack_depth_mm = {depths} must include 0.0 (the healthy case)")
    return [str(q) for q in sorted(depths)]


def report_figures(page, names, category):
    """The PNG outputs of one report page, each captioned by workflow/report/<page>_<name>.rst."""
    # "report(" must not start a line: the Snakemake parser would read it as the report: keyword.
    return [report(f"reports/figures/{page}/{name}.png", caption=f"../report/{page}_{name}.rst",
                   category=category) for name in names]


def fem_table(wildcards):
    """The FE table the stiffness table of a crack model and depth q needs (none for pem or q = 0)."""
    if wildcards.model != "pem" and float(wildcards.q) > 0.0:
        return f"data/fem/{wildcards.model}/crack_{wildcards.q}mm.parquet"
    return []


def stiffness_table(variant_config, q):
    """The stiffness table of crack depth q under a (variant's) configuration's crack model."""
    return f"data/stiffness/{crack_model_name(variant_config)}/crack_{q}mm.parquet"


# The finite-element crack model of the configuration's fem section: the paper report compares it with the PEM.
FEM_MODEL = crack_model_name({**config, "stiffness": {**config["stiffness"], "method": "fem"}})


def fem_comparison_depths(config):
    """The grid's crack depths above 0, as written there: the PEM-vs-FE comparison of the paper report."""
    return [q for q in config["grid"]["crack_depth_mm"] if float(q) > 0.0]


def profile_record():
    """The signals file the dataset page shows under a varying speed: the healthy run of the first profile
    point at its first torque, specimen 0, in the first variant with a tachometer (else the first); none
    without profile points."""
    if not PROFILE_POINTS:
        return []
    tacho = [v for v in config["variants"] if sensor_config(VARIANT_CONFIGS[v]).tachometer]
    variant = (tacho or config["variants"])[0]
    torque, point = PROFILE_POINTS[0]
    return [f"data/signals/{variant}/crack_depth_mm~0.0/input_torque_Nm~{torque}/profile~{point.name}/specimen_0.parquet"]
