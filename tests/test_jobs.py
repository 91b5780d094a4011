"""Tests of gearlib.data.jobs: the simulate job's driver and the cut of a grid into jobs (tests/test_workflow.py
and tests/test_slurm.py run them for real)."""

import json
import math
from pathlib import Path

import pytest

from gearlib.core.io import sha256
from gearlib.core.parameters import ParameterError, load_config
from gearlib.core.variants import variant_config
from gearlib.data.jobs import job_chunks, listed_files, write_baselines, write_manifest, write_runs
from gearlib.physics.stiffness_table import stiffness_table_from_config

ROOT = Path(__file__).resolve().parents[1]


def test_jobs_refuse_paths_that_do_not_match_the_runs():
    runs = [(40.0, 1000.0, 0), (40.0, 1000.0, 1)]
    with pytest.raises(ValueError, match="2 runs need as many signal, feature, window"):
        next(write_runs({}, {}, None, 0.0, runs, ["s0", "s1"], ["f0", "f1"], ["w0"], ["r0", "r1"]))
    with pytest.raises(ValueError, match="2 runs need as many signal, feature, window, record"):
        next(write_runs({}, {}, None, 0.0, runs, ["s0", "s1"], ["f0", "f1"], ["w0", "w1"], ["r0"]))
    with pytest.raises(ValueError, match="2 runs need as many"):
        next(write_runs({}, {}, None, 0.0, runs, ["s0", "s1"], ["f0", "f1"], ["w0", "w1"], ["r0", "r1"],
                        baseline_paths=["b0"]))
    with pytest.raises(ValueError, match="2 baseline runs need as many signal and record paths"):
        next(write_baselines({}, {}, None, runs, ["s0", "s1"], ["r0"]))


@pytest.mark.parametrize(("n_runs", "runs_per_job"), [(1, 64), (12, 4), (12, 5), (64, 64), (65, 64), (135, 64),
                                                      (100_000, 64), (7, 1)])
def test_job_chunks_are_the_fewest_even_jobs_covering_every_run_once(n_runs, runs_per_job):
    chunks = job_chunks(n_runs, runs_per_job)
    assert len(chunks) == math.ceil(n_runs / runs_per_job)
    assert [i for chunk in chunks for i in chunk] == list(range(n_runs))  # in order, each once
    sizes = [len(chunk) for chunk in chunks]
    assert max(sizes) <= runs_per_job and max(sizes) - min(sizes) <= 1


def test_manifests_vouch_for_the_files_a_job_reads_and_refuse_unlisted_or_missing_ones(tmp_path):
    files = {kind: [str(tmp_path / f"{kind}_{i}.parquet") for i in range(5)] for kind in ("features", "windows")}
    for listed in files.values():
        for f in listed:
            Path(f).write_bytes(b"x")
    first = write_manifest(tmp_path / "a" / "job0.json", {k: v[:3] for k, v in files.items()})
    second = write_manifest(tmp_path / "a" / "job1.json", {k: v[3:] for k, v in files.items()})
    assert json.loads(first.read_text()) == {k: v[:3] for k, v in files.items()}
    # the expected files in the order asked for, a subset of those listed included
    assert listed_files([first, second], files) == files
    assert listed_files([second, first], {"features": files["features"][::-1]}) == {"features": files["features"][::-1]}
    with pytest.raises(ValueError, match="2 files are listed by none of the 1 job manifests, e.g. .*features_3"):
        listed_files([first], {"features": files["features"]})
    Path(files["windows"][4]).unlink()
    with pytest.raises(ValueError, match="1 files listed by the job manifests are missing, e.g. .*windows_4"):
        listed_files([first, second], files)


def test_job_chunks_refuse_fewer_than_one_run_per_job_naming_the_key():
    with pytest.raises(ParameterError, match=r"jobs.runs_per_job = 0 must be at least 1"):
        job_chunks(10, 0)
    assert job_chunks(0, 4) == []


@pytest.fixture(scope="module")
def job_inputs():
    """The tiny grid's idealised variant, its 0.5 mm stiffness table and three runs (two points, two specimens)."""
    config = variant_config(load_config(ROOT / "config/test.yaml"), "idealised")
    features = {"gear_pair": config["gear_pair"], "seed": config["seed"], "features": config["features"],
                "noise": config["noise"], "sensor": config["sensor"],
                "dataset": {"window_dtype": config["dataset"]["window_dtype"]}}
    runs = [(20.0, 1500.0, 0), (60.0, 1500.0, 1), (60.0, 1000.0, 0)]
    return config, features, stiffness_table_from_config(config, 0.5e-3), runs


def _write(folder: Path, job_inputs, cut, threads):
    """Every file of the runs, written job by job as ``cut`` (ranges of the runs) says: name -> sha256."""
    config, features, table, runs = job_inputs
    names = [f"run{i}" for i in range(len(runs))]
    for chunk in cut:
        paths = [[folder / f"{names[i]}_{kind}.parquet" for i in chunk]
                 for kind in ("signals", "features", "windows", "records")]
        list(write_runs(config, features, table, 0.5, [runs[i] for i in chunk], *paths, threads=threads))
    return {p.name: sha256(p) for p in sorted(folder.iterdir())}


def test_a_runs_files_do_not_depend_on_the_job_it_is_in_or_its_threads(tmp_path, job_inputs):
    """One job of all three runs on two threads against jobs of one and two runs on one thread: the same bytes
    (each run draws its torque and noise from its own stream, whatever else its job holds)."""
    (tmp_path / "one").mkdir()
    (tmp_path / "cut").mkdir()
    whole = _write(tmp_path / "one", job_inputs, job_chunks(3, 3), threads=2)
    cut = _write(tmp_path / "cut", job_inputs, job_chunks(3, 2), threads=1)
    assert len(whole) == 12 and whole == cut
