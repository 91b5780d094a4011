"""End-to-end tests of the Snakemake workflow on the tiny test grid (config/test.yaml).

The whole workflow runs once in a temporary copy of the repository's workflow files; the tests
then check its targets and the published dataset, that a second run has nothing to do, that a killed run completes
with --rerun-incomplete and gives the same bytes, and that a bad config value stops the run
before any job.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import duckdb
import frictionless
import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest
import yaml

from gearlib.core.io import read_table, read_units, sha256, table_files
from gearlib.data.schema import TABLE_PATHS
from gearlib.dynamics.profile_points import profile_points
from gearlib.physics.faults import fault_cases
from gearlib.signals.features import FEATURE_NAMES

ROOT = Path(__file__).resolve().parents[1]
TARGET = "data/dataset/datapackage.json"


def copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "Snakefile", dest)
    shutil.copytree(ROOT / "config", dest / "config")
    shutil.copytree(ROOT / "workflow", dest / "workflow")
    return dest


def snakemake(cwd: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", *args]
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stderr[-4000:]}")
    return proc


@pytest.fixture(scope="module")
def test_config():
    with open(ROOT / "config" / "test.yaml") as fh:
        override = yaml.safe_load(fh)
    from gearlib.core.parameters import load_config, merge_config

    return merge_config(load_config(), override)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One complete run of the workflow (dataset, benchmark, reports) on the test grid."""
    cwd = copy_workflow(tmp_path_factory.mktemp("workflow"))
    snakemake(cwd, "--configfile", "config/test.yaml")
    return cwd


def test_every_default_target_is_made(run):
    for target in ("data/dataset/datapackage.json", "data/benchmark/summary.md", "reports/paper.html",
                   "reports/dataset.html", "reports/benchmark.html", "reports/faults.html"):
        assert (run / target).stat().st_size > 0, target


def test_the_benchmark_stage_ran_as_several_jobs(run, test_config):
    """One job per part (gearlib.ml.parts), one for the saved models and the gather, each with its own log and
    resource benchmark; the gather read the parts' tables and ran none of their work."""
    from gearlib.ml.parts import part_names

    names = part_names(test_config["variants"])
    assert len(names) == 8  # detection and averaging of both variants, transfer, classifiers, faults, speed shift
    for job in [*names, "models"]:
        assert (run / f"data/benchmarks/benchmark/{job}.tsv").is_file(), job
        assert (run / f"data/logs/benchmark/{job}.log").is_file(), job  # the transfer's is empty here: no pairs
    for name in names:
        assert list((run / "data/benchmark/parts" / name).glob("*.parquet")), name
    assert "classifiers [" in (run / "data/logs/benchmark/classifiers.log").read_text()
    gather = (run / "data/logs/benchmark.log").read_text()
    assert "detection: " in gather and "[" not in gather.split("detections: ")[0]  # no progress line: no fits


def noise_levels_of(config):
    """Each variant's noise-level labels (gearlib.signals.noise.noise_model of its configuration)."""
    from gearlib.core.variants import variant_config
    from gearlib.signals.noise import noise_model

    return {v: [lv.label for lv in noise_model(variant_config(config, v)).levels] for v in config["variants"]}


def test_dataset_is_complete_and_finite(run, test_config):
    grid, feat = test_config["grid"], test_config["features"]
    cases = fault_cases(test_config)
    # the operating points: the constant (torque, speed) points and the (torque, profile) points
    points = (len(grid["input_torque_Nm"]) * len(grid["speed_rpm"])
              + len(grid["profile_torques_Nm"]) * len(profile_points(test_config)))
    assert len(profile_points(test_config)) > 0
    n_runs = (len(test_config["variants"]) * (len(grid["crack_depth_mm"]) + len(cases)) * points
              * test_config["specimens"]["count"])
    features = dataset_table(run, "features")
    from gearlib.core.variants import variant_config
    from gearlib.sensors.path import sensor_config

    # 8 channels, and acc_housing where the variant's sensor path has the housing
    channels = [8 + bool(sensor_config(variant_config(test_config, v)).housing) for v in test_config["variants"]]
    # each variant's own noise levels: the idealised an SNR, the realistic its sensors' floors
    levels = noise_levels_of(test_config)
    assert len(features) == n_runs // len(channels) * feat["windows_per_run"] * sum(
        c * len(levels[v]) for c, v in zip(channels, test_config["variants"]))
    assert features["run_id"].nunique() == n_runs
    assert {v: sorted(set(g)) for v, g in features.groupby("variant")["noise_level"]} == {
        v: sorted(lv) for v, lv in levels.items()}
    assert all(lv.startswith("floor ") for lv in levels["realistic"]) and all(
        lv.startswith("SNR ") for lv in levels["idealised"])
    numeric = features.select_dtypes("number")
    assert set(FEATURE_NAMES) <= set(numeric.columns)
    assert np.isfinite(numeric.to_numpy()).all()
    assert not features.isna().any().any()
    assert features.groupby(["fault", "severity"])["label"].nunique().eq(1).all()
    # every tooth fault of the faults section is a class, at every grid point of every variant, without a pitch crack
    faulted = features[~features["fault"].isin(["healthy", "pitch_crack"])]
    assert set(faulted["label_name"]) == {c.name for c in cases} and set(faulted["crack_depth_mm"]) == {0.0}
    assert faulted.groupby("label_name")["run_id"].nunique().eq(n_runs // (len(grid["crack_depth_mm"]) + len(cases))).all()
    # every variant holds every specimen at every grid point: the same specimen throughout its growth history
    per_specimen = features.groupby(["variant", "specimen"])["run_id"].nunique()
    assert sorted(per_specimen.index.get_level_values("variant").unique()) == sorted(test_config["variants"])
    assert per_specimen.eq(n_runs // len(per_specimen)).all() and len(per_specimen) == (
        len(test_config["variants"]) * test_config["specimens"]["count"])
    runs = dataset_table(run, "runs")
    scatter = [c for c in runs.columns if c.startswith("factor_")]
    assert (runs.groupby("specimen")[scatter].nunique() == 1).all().all()  # drawn once per specimen
    assert runs.groupby("specimen")["applied_input_torque_Nm"].nunique().gt(1).all()  # per run
    # each variant's errors model, drawn once per specimen: the same sizes at every grid point (the
    # static transmission error itself is weighted by each crack depth's stiffness)
    from gearlib.core.variants import variant_config

    for variant, rows in runs.groupby("variant"):
        assert set(rows["errors_model"]) == {variant_config(test_config, variant)["errors"]["model"]}
        assert (rows.groupby("specimen")[["pinion_runout_m", "gear_cumulative_pitch_m", "pinion_profile_form_max_m"]]
                .nunique() == 1).all().all()
    windows = dataset_table(run, "windows")
    assert len(windows) == len(features)
    for samples in windows["samples"].iloc[:: max(1, len(windows) // 50)]:
        assert np.isfinite(samples).all()
    units = read_units(run / "data/dataset/features")
    assert units["speed_rpm"] == "rpm" and all(units[n] for n in FEATURE_NAMES)


def test_the_benchmark_of_the_tiny_run_scores_every_fault_type(run, test_config):
    """The fault-type benchmark on the pipeline's own tables: every configured fault scored in every
    variant, the classifier's confusion over every class; one severity of each tooth fault, so no POD
    fit and no severity regression but the pitch crack's."""
    from gearlib.physics.faults import fault_cases

    kinds = {c.fault for c in fault_cases(test_config)}
    metrics = pd.read_parquet(run / "data/benchmark/fault_detection_metrics.parquet")
    assert set(metrics["fault"]) == {"pitch_crack", *kinds} and set(metrics["variant"]) == set(test_config["variants"])
    pods = pd.read_parquet(run / "data/benchmark/fault_pod.parquet")
    assert (pods.loc[pods["fault"].isin(kinds), "status"] == "one_severity").all()
    confusion = pd.read_parquet(run / "data/benchmark/fault_confusion.parquet")
    assert set(confusion["true_class"]) == {"healthy", "pitch_crack", *kinds}
    assert set(pd.read_parquet(run / "data/benchmark/fault_severity.parquet")["fault"]) == {"pitch_crack"}
    assert "## Fault types" in (run / "data/benchmark/summary.md").read_text()


def test_records_hold_every_average_of_every_run_and_the_benchmark_reads_them(run, test_config):
    from gearlib.signals.records import average_ladder

    feat = test_config["features"]
    records = dataset_table(run, "records")
    features = dataset_table(run, "features")
    runs = dataset_table(run, "runs")
    # each run's record channels it has, every noise level, every N
    present = features.groupby("run_id")["channel"].agg(lambda c: len(set(c) & set(feat["record_channels"])))
    ladder = average_ladder(feat["record_revolutions"])
    levels = noise_levels_of(test_config)
    per_run = features.groupby("run_id")["variant"].first().map(lambda v: len(levels[v]))
    assert records.groupby("run_id").size().to_dict() == (present * per_run * len(ladder)).to_dict()
    assert sorted(records["revolutions_averaged"].unique()) == list(ladder)
    assert np.isfinite(records[list(FEATURE_NAMES)].to_numpy(float)).all()
    assert records["tsa"].map(len).eq(1024).all()
    # the grid's speeds hold a whole number of samples in a period: every constant-speed record repeats it,
    # exactly; a profile run's record is integrated in full
    constant = runs["profile"] == "constant"
    assert set(runs.loc[constant, "record_method"]) == {"periodic"} and runs["periodicity_error"].max() < 1e-9
    assert set(runs.loc[~constant, "record_method"]) == {"full"}
    assert set(runs["record_revolutions"]) == {feat["record_revolutions"]}
    a90 = pd.read_parquet(run / "data/benchmark/averaging_a90.parquet")
    assert set(a90["revolutions_averaged"]) == set(ladder) and set(a90["variant"]) == set(test_config["variants"])
    assert "## Revolutions averaged" in (run / "data/benchmark/summary.md").read_text()


def test_windows_are_whole_revolutions(run):
    from gearlib.signals.order_tracking import TACHO_MARGIN

    windows = dataset_table(run, "windows")
    windows = windows[windows["profile"] == "constant"]  # a profile's windows: test_profile_rows_...
    n_rev = windows["fs_hz"] * 60.0 / windows["speed_rpm"]
    tacho = windows["tacho_pulses_s"].notna() if "tacho_pulses_s" in windows else pd.Series(False, windows.index)
    nominal = ~tacho
    assert nominal.any()
    assert (windows["samples"][nominal].map(len) == n_rev[nominal].round()).all()
    revolutions = windows["start_time_s"][nominal] * windows["speed_rpm"][nominal] / 60.0
    assert np.allclose(revolutions, revolutions.round(), atol=0.5 / n_rev.min())
    # tacho windows (sensor.tachometer): pulse to pulse, one revolution at the constant speed, and the margins
    for (_, w), per_rev in zip(windows[tacho].iterrows(), n_rev[tacho]):
        assert len(w["samples"]) - 2 * TACHO_MARGIN - round(per_rev) in (1, 2)
        inside = w["tacho_pulses_s"][(w["tacho_pulses_s"] > 0) & (w["tacho_pulses_s"] * w["fs_hz"] < len(w["samples"]))]
        assert inside.size == 2 and np.diff(inside) * w["speed_rpm"] / 60 == pytest.approx(1.0, abs=1e-4)


def test_readable_by_pandas_pyarrow_polars_duckdb(run):
    """Each table read by pandas, polars and DuckDB as the README says, a partitioned one as the glob of
    its parts: every row, in gearlib's order."""
    for name in ("features", "windows", "records", "runs"):
        path = run / "data/dataset" / TABLE_PATHS[name]
        glob = str(path) if path.is_file() else f"{path}/*/*.parquet"
        ids = read_table(path, columns=["run_id"])["run_id"].tolist()
        assert sum(pq.read_metadata(f).num_rows for f in table_files(path)) == len(ids)
        assert pd.read_parquet(path, columns=["run_id"], partitioning=None)["run_id"].tolist() == ids
        assert pl.read_parquet(glob, columns=["run_id"])["run_id"].to_list() == ids
        assert [r[0] for r in duckdb.sql(f"SELECT run_id FROM '{glob}'").fetchall()] == ids


def test_datapackage_valid_and_hashes_match(run):
    path = run / "data/dataset/datapackage.json"
    report = frictionless.validate(str(path))
    assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])[:10]
    for resource in json.loads(path.read_text())["resources"]:
        assert resource["hash"] == "sha256:" + sha256(path.parent / resource["path"])


def test_card_reports_this_runs_benchmark(run):
    card = (run / "data/dataset/README.md").read_text()
    found = card[card.index("## What the benchmark found"):card.index("## Columns")]
    summary = (run / "data/benchmark/summary.md").read_text()
    # the card's tables are the summary's detection tables, one heading level down: a90 per variant
    # first, then each variant's best detectors
    headline = summary[summary.index("### a90 per variant"):summary.index("### Variant")]
    assert "#" + headline in found
    best = summary[summary.index("\n#### Best detector per protocol"):summary.index("\n#### Reference")]
    assert best.replace("\n#", "\n##") in found
    # its cross-speed section, one level down (the tiny grid has a profile point, so the protocol ran)
    shift = summary[summary.index("## Cross-speed protocol"):summary.index("## Fault types")].strip()
    assert "the best detector" in shift and "#" + shift.replace("\n#", "\n##") in found
    # and its fault-type section, one level down: detection per fault type and the fault-type classifiers
    faults = summary[summary.index("## Fault types"):]
    per_fault = faults[faults.index("### Detection per fault type"):faults.index("### Fault-type classification")]
    assert "#" + per_fault.replace("\n#", "\n##") in found


def test_baseline_records_stay_out_of_the_tables_and_each_run_uses_its_own(run, test_config):
    """Every row's baseline-relative features name the baseline record of its own variant,
    specimen and operating point; no baseline record is a run of the tables; each record is on
    disk; under leave_one_specimen_out every test fold is one specimen."""
    features = dataset_table(run, "features")
    # the speed part of an id: n<speed> at a constant speed, the profile point's name at a profile point
    speed = ("n" + features["speed_rpm"].astype(str)).where(features["profile"] == "constant", features["profile"])
    expected = (features["variant"] + "-baseline-T" + features["input_torque_Nm"].astype(str) + "-" + speed
                + "-s" + features["specimen"].astype(str))
    assert (features["baseline_id"] == expected).all() and (features["profile"] != "constant").any()
    assert not set(features["baseline_id"]) & set(features["run_id"])
    runs = dataset_table(run, "runs")
    assert not runs["run_id"].str.contains("baseline").any()
    for v, T, n, p, s in features[["variant", "input_torque_Nm", "speed_rpm", "profile", "specimen"]].drop_duplicates(
            ).itertuples(index=False):
        point = f"speed_rpm~{n}" if p == "constant" else f"profile~{p}"
        record = pd.read_parquet(run / f"data/features/{v}/baseline/input_torque_Nm~{T}/{point}/specimen_{s}.parquet")
        assert set(record["run_id"]) == {f"{v}-baseline-T{T}-{'n' + str(n) if p == 'constant' else p}-s{s}"}
    detections = pd.read_parquet(run / "data/benchmark/detections.parquet")
    loso = detections[detections["folds"] == "leave_one_specimen_out"]
    assert loso.groupby(["variant", "detector", "channel_set", "baseline", "features", "noise_level", "fold"])[
        "specimen"].nunique().eq(1).all()
    assert set(detections["features"]) == {"standard", "specimen_baseline"}


def test_profile_rows_and_the_constant_rows_as_without_profile_points(run, test_config, tmp_path):
    """The tiny run's profile point (config/test.yaml) runs at every crack depth, fault and specimen of each
    variant, its windows' lengths follow the ramp; the dataset assembled with grid.profile_torques_Nm: [] (no
    profile point) from the same run files equals the constant rows, value for value."""
    features = dataset_table(run, "features")
    runs = dataset_table(run, "runs")
    ramp = runs[runs["profile"] == "ramp"]
    cases = 1 + len(fault_cases(test_config)) + len(test_config["grid"]["crack_depth_mm"]) - 1
    torques = test_config["grid"]["profile_torques_Nm"]
    assert len(ramp) == len(test_config["variants"]) * cases * len(torques) * test_config["specimens"]["count"]
    assert set(ramp["record_method"]) == {"full"} and (ramp["speed_rpm"] == 1000.0).all()
    assert set(ramp["input_torque_Nm"]) == set(torques) and ramp["run_id"].str.contains("-ramp-s").all()
    windows = dataset_table(run, "windows", columns=["profile", "run_id", "noise_level", "channel", "samples",
                                                     "window_speed_rpm"])
    for _, one in windows[windows["profile"] == "ramp"].groupby(["run_id", "noise_level", "channel"]):
        assert one["window_speed_rpm"].is_monotonic_increasing and one["samples"].map(len).is_monotonic_decreasing
    constant = features["profile"] == "constant"
    assert (features.loc[constant, "window_speed_rpm"] == features.loc[constant, "speed_rpm"]).all()
    copy = tmp_path / "without"
    shutil.copytree(run, copy, symlinks=True)
    shutil.rmtree(copy / "data" / "dataset")
    (copy / "config" / "without.yaml").write_text("grid:\n  profile_torques_Nm: []\n")
    snakemake(copy, *dataset_tables_of(), "--configfile", "config/test.yaml", "config/without.yaml",
              "--rerun-triggers", "mtime")
    for name in ("features", "windows", "records", "runs"):
        with_, without = dataset_table(run, name), dataset_table(copy, name)
        kept = with_[with_["profile"] == "constant"].reset_index(drop=True)
        pd.testing.assert_frame_equal(without, kept[without.columns])


def dataset_tables_of():
    return [f"data/dataset/{TABLE_PATHS[name]}" for name in ("features", "windows", "records", "runs")]


def dataset_table(run, name, columns=None):
    """A published table of the workflow run in folder ``run`` (gearlib.core.io.read_table)."""
    return read_table(run / "data/dataset" / TABLE_PATHS[name], columns=columns)


def test_second_run_has_nothing_to_do(run):
    proc = snakemake(run, "--configfile", "config/test.yaml", "--dry-run")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_large_grid_plans_more_simulate_jobs_than_crack_depths(tmp_path):
    """config/large.yaml: 5 torques x 5 speeds and 2 profile points at one torque, 5 specimens: 135 runs per variant
    and crack depth, cut into jobs of at most jobs.runs_per_job = 64: three of 45 per variant and depth."""
    cwd = copy_workflow(tmp_path / "large")
    proc = snakemake(cwd, "--configfile", "config/large.yaml", "--dry-run", "--quiet", "rules")
    counts = {line.split()[0]: int(line.split()[1]) for line in proc.stdout.splitlines()
              if len(line.split()) == 2 and line.split()[1].isdigit()}
    large = yaml.safe_load((ROOT / "config/large.yaml").read_text())
    depths, variants = len(large["grid"]["crack_depth_mm"]), 2
    assert {r: n for r, n in counts.items() if r.startswith("simulate_") and "fault" not in r} == {
        "simulate_0": variants * depths, "simulate_1": variants * depths, "simulate_2": variants * depths}
    assert sum(n for r, n in counts.items() if r.startswith("simulate_")) > depths
    assert {r: n for r, n in counts.items() if r.startswith("baseline_")} == {f"baseline_{j}": variants for j in range(3)}
    assert counts["stiffness"] == depths  # the tables are still one job per crack depth


def test_crack_model_variants_get_their_own_stiffness_tables(run):
    """config/crack-models.yaml adds the idealised gears under the FE crack: their jobs read their
    own crack model's tables, the default variants' outputs stay up to date."""
    proc = snakemake(run, "--configfile", "config/test.yaml", "config/crack-models.yaml", "--dry-run")
    out = proc.stdout
    for model in ("fem_mu0", "fem_stuck"):
        assert f"data/fem/{model}/crack_1.1mm.parquet" in out and f"data/stiffness/{model}/crack_1.1mm.parquet" in out
        assert f"data/features/idealised_{model}/crack_depth_mm~1.1/" in out
    # no job of the default variants' or the PEM tables (their outputs are up to date)
    assert "variant=idealised," not in out and "variant=realistic," not in out and "model=pem" not in out


def test_killed_run_completes_and_gives_the_same_bytes(run, test_config, tmp_path):
    """Kill a fresh run part-way, rerun with --rerun-incomplete, compare bytes with the first run."""
    cwd = copy_workflow(tmp_path / "again")
    # One run's features: the jobs of its crack depth exercise every rule up to the per-run features.
    targets = sorted(str(p.relative_to(run)) for p in (run / "data/features").rglob("specimen_0.parquet"))[-1:]
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", *targets, "--configfile", "config/test.yaml"]
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + 120
    while not list((cwd / "data").rglob("signals/**/*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    for path in (cwd / "data").rglob("*.parquet"):
        pq.read_metadata(path)  # whatever is in place is complete
    # A killed Snakemake leaves its lock behind: unlock, then redo the jobs it left incomplete.
    snakemake(cwd, *targets, "--configfile", "config/test.yaml", "--unlock")
    snakemake(cwd, *targets, "--configfile", "config/test.yaml", "--rerun-incomplete")
    compared = 0
    for path in (cwd / "data").rglob("*.parquet"):
        rel = path.relative_to(cwd)
        assert sha256(path) == sha256(run / rel), f"{rel} differs between the two runs"
        compared += 1
    g = test_config["grid"]
    n = test_config["specimens"]["count"] * (len(g["input_torque_Nm"]) * len(g["speed_rpm"])
                                             + len(g["profile_torques_Nm"]) * len(profile_points(test_config)))
    # stiffness, signals, features, windows and records of one variant and crack depth (q > 0), and
    # the variant's baselines it reads: a signals file and a record per run (the baseline job makes
    # its own healthy stiffness table)
    assert "crack_depth_mm~0.0" not in targets[0]
    assert compared == 1 + n + 3 * n + 2 * n


SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


@pytest.mark.parametrize(
    ("section", "key", "value", "message"),
    [
        ("grid", "crack_depth_mm", [-0.1], "minimum of 0"),
        ("grid", "input_torque_Nm", [], "should be non-empty"),
        ("noise", "snr_db", [float("inf")], "maximum of 100"),
        ("features", "windows_per_run", 0, "minimum of 1"),
        ("specimens", "count", 2.5, "not of type 'integer'"),
        ("specimens", "stiffness_scatter_rel", 0.9, "maximum of 0.5"),
        ("dataset", "license", "MIT", "is not one of"),
        ("simulation", "step_safety", 1.5, "maximum of 1"),
        ("gear_pair", "poisson_ratio", 0.5, "maximum of 0.5"),
    ],
)
def test_schema_rejects_out_of_range_values(test_config, section, key, value, message):
    from snakemake.utils import validate
    from snakemake_interface_common.exceptions import WorkflowError

    validate(test_config, str(SCHEMA))  # the defaults themselves are valid
    bad = {**test_config, section: {**test_config[section], key: value}}
    with pytest.raises(WorkflowError, match=message) as err:
        validate(bad, str(SCHEMA))
    assert key in str(err.value)


def test_the_default_config_fills_missing_workflow_keys(tmp_path):
    """config/config.yaml is the one place of defaults (the schema fills nothing): a file laid over it
    keeps every key it omits, in the workflow (Snakemake's configfile) and in load_config alike."""
    from gearlib.core.parameters import load_config

    user = tmp_path / "partial.yaml"
    user.write_text("specimens:\n  count: 2\n")
    partial = load_config(user)
    assert partial["seed"] == 20261213 and partial["dataset"]["license"] == "CC-BY-4.0"
    assert partial["specimens"]["torque_scatter_rel"] == 0.02


VARIANT_SCHEMA = ROOT / "workflow" / "schemas" / "variant.schema.yaml"


def test_variant_schema_checks_the_variant_sections(test_config):
    from snakemake.utils import validate
    from snakemake_interface_common.exceptions import WorkflowError

    from gearlib.core.variants import variant_config

    for name in test_config["variants"]:
        validate(variant_config(test_config, name), str(VARIANT_SCHEMA))
    merged = variant_config(test_config, "idealised")
    for errors, message in (({"model": "perfect"}, "is not one of"), ({"tooth_error_std_m": -1.0}, "minimum of 0")):
        with pytest.raises(WorkflowError, match=message):
            validate({**merged, "errors": {**merged["errors"], **errors}}, str(VARIANT_SCHEMA))
    with pytest.raises(WorkflowError, match="'grade' is a required property"):
        validate({**merged, "errors": {"model": "iso1328", "tolerance_sigmas": 3.0}}, str(VARIANT_SCHEMA))
    # nothing fills a variant's own sections: an errors section without its model is refused
    with pytest.raises(WorkflowError, match="'model' is a required property"):
        validate({**merged, "errors": {"tooth_error_std_m": 1e-8}}, str(VARIANT_SCHEMA))


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"grid": {"speed_rpm": [10.0]}}, "grid.speed_rpm[0] = 10.0 is outside the allowed range [60, 30000]"),
        ({"stiffness": {"positions_per_revolution": 3601}}, "multiple of gear_pair.teeth_pinion"),
        ({"variants": ["idealised", "perfect"]}, "variant = 'perfect' is not one of the variants"),
        ({"variants": ["idealised", "realistic"], "benchmark": {"classifier_variant": "perfect"}},
         "benchmark.classifier_variant = 'perfect' must be one of variants"),
        ({"faults": {"spall": {"length_mm": [0.5, 2.5]}}},
         "faults.spall.length_mm = 2.5 is outside the allowed range (0, 2.16777] mm"),
        ({"grid": {"profiles": {"ramp": {"start_s": -1.0}}}},
         "grid.profiles.ramp.start_s = -1.0 is outside the allowed range [0, 10000]"),
        ({"grid": {"profiles": {"fluctuating": {"kind": "sinusoidal", "speed_rpm": 1000.0, "amplitude_rpm": 1200.0,
                                                "frequency_hz": 5.0}}}},
         "grid.profiles.fluctuating.amplitude_rpm = 1200.0 rpm is outside the allowed range [0, 1000] rpm"),
    ],
)
def test_bad_config_stops_the_run_before_any_job(tmp_path, override, message):
    cwd = copy_workflow(tmp_path / "bad")
    with open(cwd / "config" / "bad.yaml", "w") as fh:
        yaml.safe_dump(override, fh)
    proc = snakemake(cwd, TARGET, "--configfile", "config/bad.yaml", check=False)
    assert proc.returncode != 0
    assert message in proc.stderr
    assert not (cwd / "data").exists()


def test_lint_clean():
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Congratulations" in proc.stdout + proc.stderr


@pytest.mark.parametrize("page, kind", [("paper", "PAPER"), ("dataset", "DATASET"), ("benchmark", "BENCHMARK")])
def test_reports_of_the_tiny_run_hold_every_figure_and_table(run, page, kind):
    """The reports built from the pipeline's own outputs (not synthetic tables) are complete
    and self-contained."""
    import re

    from gearlib.report import benchmark_page, dataset_page, paper_page

    report = {"paper": paper_page, "dataset": dataset_page, "benchmark": benchmark_page}[page]
    html_page = (run / f"reports/{page}.html").read_text()
    figures, tables = getattr(report, f"{kind}_FIGURES"), getattr(report, f"{kind}_TABLES")
    if page == "benchmark":  # the tiny run has tooth faults: the fault-type section too
        figures, tables = figures + report.FAULT_FIGURES, tables + report.FAULT_TABLES
    if page == "dataset":  # and a profile point: the record of one of its runs
        figures = figures + (report.PROFILE_FIGURE,)
    for name in figures:
        assert f'id="fig-{name}"' in html_page, name
        assert (run / f"reports/figures/{page}/{name}.png").stat().st_size > 0, name
    for name in tables:
        assert f'id="table-{name}"' in html_page, name
    assert len(re.findall(r'src="data:image/png;base64,', html_page)) == len(figures)
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", html_page)


def test_the_fault_page_of_the_tiny_run_holds_each_configured_fault(run, test_config):
    """reports/faults.html from the pipeline's own fault jobs: per configured fault type its two
    figures, its indicators and its check within one table step; the root crack's FE table."""
    import re

    from gearlib.physics.faults import fault_cases

    html_page = (run / "reports/faults.html").read_text()
    kinds = {c.fault for c in fault_cases(test_config)}
    assert kinds == {"tip_chip", "spall", "root_crack", "missing_tooth"}
    for kind in kinds:
        for name in (f"stiffness_{kind}", f"spectrum_{kind}"):
            assert f'id="fig-{name}"' in html_page and (run / f"reports/figures/faults/{name}.png").stat().st_size
        assert f'id="table-indicators_{kind}"' in html_page
    assert 'id="table-fem_root_crack"' in html_page and 'id="table-checks"' in html_page
    assert len(re.findall(r'src="data:image/png;base64,', html_page)) == 2 * len(kinds)
    fem = pd.read_parquet(run / "data/faults/root_crack_fem.parquet")
    assert set(fem["model"]) == {"pem:half_thickness", "pem:crack_tip", "fem"} and (fem["max_pair_drop_pct"] > 0).all()
