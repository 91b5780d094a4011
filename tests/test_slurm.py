"""The SLURM profile on a real SLURM, and the checks that stop a run SLURM could never finish.

The cluster tests need a running SLURM whose nodes share this file system, such as the
single-node one of ``profiles/slurm/local-cluster.sh up`` (which ``.ci/run`` starts). Without
one they are skipped, except under CI=true, where a missing cluster fails them. The references:
a local run of the same workflow (byte-identical dataset), the profile's own group settings
against SLURM's records of what each submission asked for (squeue), and SLURM's documented
time formats.
"""

import math
import re
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from gearlib.core.io import sha256
from gearlib.core.parameters import load_config
from gearlib.slurm import SINFO, ClusterError, Partition, Request, check, parse_sinfo, time_limit_minutes

ROOT = Path(__file__).resolve().parents[1]
TARGET = "dataset"  # the rule that writes the dataset tables (the card follows the benchmark)
# Without accounting (slurmdbd) sacct does not work: poll squeue, submit without an account.
LOCAL_CLUSTER = ["--slurm-no-account", "--slurm-status-command", "squeue",
                 "--slurm-init-seconds-before-status-checks", "2"]
# squeue's record of each job, kept MinJobAge seconds after it ends.
SQUEUE = ["squeue", "--states=all", "--noheader", "--format=%i|%k|%T|%C|%m|%l|%Z"]


# --- the check itself, against SLURM's documented formats and hand-made partitions ---

@pytest.mark.parametrize(("text", "minutes"), [
    ("30", 30), ("30:00", 30), ("45:30", 45.5), ("2:00:00", 120), ("1-0", 1440),
    ("1-02", 1560), ("1-02:30", 1590), ("2-00:00:30", 2880.5), ("infinite", math.inf),
])
def test_time_limits_in_slurm_formats(text, minutes):
    assert time_limit_minutes(text) == minutes


def test_sinfo_lines_become_partitions():
    parts = parse_sinfo("debug*|2|24105|infinite\nbig|64|512000|1-00:00:00\nbig|32|256000+|1-00:00:00\n")
    assert parts == {"debug": Partition("debug", True, ((2, 24105),), math.inf),
                     "big": Partition("big", False, ((64, 512000), (32, 256000)), 1440.0)}


PARTS = {"small": Partition("small", True, ((2, 4000),), 60.0),
         "big": Partition("big", False, ((8, 2000), (4, 16000)), math.inf)}


@pytest.mark.parametrize(("request_", "message"), [
    (Request("group 'runs'", 3, 3000, 30), "3 CPUs and 3000 MB, more than any node of partition 'small'"),
    (Request("rule dataset", 1, 8000, 30), "Reason=PartitionConfig"),
    (Request("rule dataset", 1, 1000, 61), "more than partition 'small' allows (60 min)"),
    (Request("rule x", 8, 16000, None, "big"), "more than any node of partition 'big'"),  # no node has both
    (Request("rule x", 1, 1000, 10, "gpu"), "partition 'gpu', which does not exist"),
])
def test_a_submission_no_node_can_run_is_refused(request_, message):
    fits = Request("rule stiffness", 2, 4000, 60)
    with pytest.raises(ClusterError, match=re.escape(message)) as err:
        check([fits, request_], PARTS)
    assert "1 of the 2 submissions" in str(err.value) and request_.label in str(err.value)


def test_submissions_that_fit_pass():
    check([Request("a", 2, 4000, 60), Request("b", 4, 16000, None, "big"), Request("c", 8, 2000, 10**6, "big")],
          PARTS)


# --- the workflow on the cluster ---

def slurm_running() -> bool:
    try:
        return subprocess.run(["sinfo", "--noheader"], capture_output=True, timeout=60).returncode == 0
    except (FileNotFoundError, subprocess.TimeoutExpired):
        return False


@pytest.fixture(scope="module")
def cluster():
    if not slurm_running():
        reason = "no SLURM running (start one with: sudo profiles/slurm/local-cluster.sh up)"
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but {reason}")
        pytest.skip(reason)


def copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True)
    shutil.copy(ROOT / "Snakefile", dest)
    for name in ("config", "workflow", "profiles"):
        shutil.copytree(ROOT / name, dest / name)
    return dest


def snakemake(cwd: Path, *args: str, env=None, configs=("config/test.yaml",)) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", TARGET, "--configfile", *configs, *args],
                          cwd=cwd, capture_output=True, text=True, env=env, timeout=600)


def records(cwd: Path) -> list[dict]:
    """squeue's records of the jobs submitted from ``cwd``."""
    out = subprocess.run(SQUEUE, capture_output=True, text=True, check=True).stdout
    keys = ("id", "comment", "state", "cpus", "mem", "time_limit", "workdir")
    rows = [dict(zip(keys, line.split("|"))) for line in out.splitlines()]
    return [r for r in rows if Path(r["workdir"]) == cwd]


def dataset_files(cwd: Path) -> dict[str, str]:
    """SHA-256 of every Parquet file (signals, features, windows, dataset) and every dataset file."""
    data = cwd / "data"
    paths = set(data.rglob("*.parquet")) | {p for p in (data / "dataset").rglob("*") if p.is_file()}
    return {str(p.relative_to(data)): sha256(p) for p in sorted(paths)}


# The tiny grid's 12 runs per variant and crack depth cut into jobs of 6 on the cluster: two simulate jobs each. Its
# tooth faults are left out of both runs: their jobs are the crack depths' (the same rules' code), and each
# submission costs tens of seconds on a single-node cluster whose 2 CPUs run one simulate job at a time.
RUNS_PER_JOB = 6
NO_FAULTS = "faults: null\n"


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """The tiny grid without tooth faults, each crack depth's simulate stage one job (12 runs per job)."""
    cwd = copy_workflow(tmp_path_factory.mktemp("local") / "wf")
    (cwd / "config/no-faults.yaml").write_text(NO_FAULTS)
    proc = snakemake(cwd, "--cores", "2", configs=("config/test.yaml", "config/no-faults.yaml"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    return cwd


def test_profile_on_slurm_gives_the_local_bytes_and_survives_scancel(cluster, local_run, tmp_path):
    """Tiny grid through the profile, its simulate stage cut into jobs of RUNS_PER_JOB runs (the local run: one
    job per crack depth); one simulate job is killed by scancel part-way and resubmitted."""
    cwd = copy_workflow(tmp_path / "wf")
    (cwd / "config/chunks.yaml").write_text(f"jobs:\n  runs_per_job: {RUNS_PER_JOB}\n{NO_FAULTS}")
    log = open(tmp_path / "snakemake.log", "w")
    cmd = [sys.executable, "-m", "snakemake", TARGET, "--configfile", "config/test.yaml", "config/chunks.yaml",
           "--profile", "profiles/slurm", *LOCAL_CLUSTER]
    started = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT)
    killed = None
    try:
        # Kill the first simulate job seen running once a signal file is written (a job part-way through).
        while killed is None and proc.poll() is None and time.monotonic() - started < 900:
            running = [r for r in records(cwd) if r["comment"].startswith("rule_simulate_") and r["state"] == "RUNNING"]
            if running and any((cwd / "data/signals").rglob("*.parquet")):
                killed = running[0]["id"]
                subprocess.run(["scancel", killed], check=True)
            time.sleep(1)
        proc.wait(timeout=max(1, 900 - (time.monotonic() - started)))
    finally:
        if proc.poll() is None:
            proc.terminate()
            proc.wait(30)
        log.close()
    text = (tmp_path / "snakemake.log").read_text()
    print(f"SLURM run: {time.monotonic() - started:.0f} s")
    assert proc.returncode == 0, text[-4000:]
    assert killed is not None, "no simulate job was seen running"

    # The same bytes as the local run, whose simulate stage is one job per crack depth and fault case: every
    # signal, feature and window file and the dataset.
    assert dataset_files(cwd) == dataset_files(local_run)

    # Submitted as the profile says: each simulate job alone, asking for its 2 threads, the default memory and
    # runtime; each crack depth's stiffness job in its group.
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    assert "stiffness=depth" in profile["groups"] and not [g for g in profile["groups"] if "simulate" in g]
    test_config = load_config(ROOT / "config/test.yaml")
    variants, depths = test_config["variants"], test_config["grid"]["crack_depth_mm"]
    grid = test_config["grid"]
    points = (len(grid["input_torque_Nm"]) * len(grid["speed_rpm"])
              + len(grid["profile_torques_Nm"]) * sum(p is not None for p in grid["profiles"].values()))
    chunks = math.ceil(points * test_config["specimens"]["count"] / RUNS_PER_JOB)
    assert chunks > 1
    defaults = profile["default-resources"]
    jobs = records(cwd)
    simulate = [r for r in jobs if r["comment"].startswith(("rule_simulate_", "rule_baseline_"))]
    assert all((int(r["cpus"]), r["mem"], time_limit_minutes(r["time_limit"]))
               == (profile["cores"], f"{defaults['mem_mb']}M", defaults["runtime"]) for r in simulate)
    assert next(r for r in simulate if r["id"] == killed)["state"] == "CANCELLED"
    finished = [r["comment"] for r in simulate if r["id"] != killed]
    assert all(r["state"] == "COMPLETED" for r in simulate if r["id"] != killed)
    kinds = [re.match(r"rule_(simulate|simulate_fault|baseline)_(\d+)_wildcards_", c) for c in finished]
    assert all(kinds) and {int(k[2]) for k in kinds} == set(range(chunks))
    per_rule = {kind: sum(k[1] == kind for k in kinds) for kind in ("simulate", "simulate_fault", "baseline")}
    assert per_rule == {"simulate": len(variants) * len(depths) * chunks, "simulate_fault": 0,
                        "baseline": len(variants) * chunks}
    assert sorted(r["comment"] for r in jobs if "stiffness" in r["comment"]) == ["rule_depth_stiffness"] * len(depths)
    # The killed submission came back once.
    assert len(simulate) == sum(per_rule.values()) + 1
    assert "Trying to restart job" in text


# --- faults: each stops before anything is submitted and leaves no data behind ---

def assert_stopped_before_any_job(cwd: Path, proc: subprocess.CompletedProcess, message: str):
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr, proc.stderr[-3000:]
    assert not (cwd / "data").exists()
    assert records(cwd) == []


def test_group_larger_than_any_node_is_refused_before_submission(cluster, tmp_path):
    """The issue's stall: a submission asking for more CPUs than a node has (here: the stiffness
    and simulate jobs of several crack depths in one group, all allowed to run at once)."""
    cwd = copy_workflow(tmp_path / "wf")
    sinfo = subprocess.run(SINFO, capture_output=True, text=True, check=True).stdout
    too_many = 1 + max(cpus for part in parse_sinfo(sinfo).values() for cpus, _ in part.nodes)
    proc = snakemake(cwd, "--profile", "profiles/slurm", *LOCAL_CLUSTER, "--cores", str(too_many),
                     "--group-components", f"depth={too_many}")
    assert_stopped_before_any_job(cwd, proc, "Reason=PartitionConfig")
    assert f"asks for {too_many} CPUs" in proc.stderr


def test_unreachable_cluster_is_reported(cluster, tmp_path):
    cwd = copy_workflow(tmp_path / "wf")
    conf = Path(os.environ.get("SLURM_CONF", "/etc/slurm/slurm.conf")).read_text()
    # A port nothing listens on; a short MessageTimeout makes each failing call take 1 s, not 9.
    (tmp_path / "slurm.conf").write_text(conf + "\nSlurmctldPort=6899\nMessageTimeout=2\n")
    proc = snakemake(cwd, "--profile", "profiles/slurm", *LOCAL_CLUSTER,
                     env={**os.environ, "SLURM_CONF": str(tmp_path / "slurm.conf")})
    assert_stopped_before_any_job(cwd, proc, "SLURM is not reachable, so nothing was submitted")
    assert "Unable to contact slurm controller" in proc.stderr


def test_rejected_account_is_reported(cluster, tmp_path):
    """The account check of the plugin itself, with sacctmgr answering as a cluster with
    accounting would (this one has none): account 'gearlib' only."""
    cwd = copy_workflow(tmp_path / "wf")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "sacctmgr").write_text("#!/bin/sh\necho gearlib\n")
    (bin_dir / "sacctmgr").chmod(0o755)
    proc = snakemake(cwd, "--profile", "profiles/slurm", "--slurm-status-command", "squeue",
                     "--default-resources", "slurm_account='nosuch'", "mem_mb=1000", "runtime=10",
                     env={**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"})
    assert_stopped_before_any_job(cwd, proc, "SLURM account 'nosuch' is rejected, so nothing was submitted")
    assert "appears to be invalid" in proc.stderr


def test_status_command_that_cannot_work_is_reported(cluster, tmp_path):
    """The plugin's default status command, sacct, on a cluster without accounting."""
    if subprocess.run(["sacct", "--noheader", "--starttime=now"], capture_output=True).returncode == 0:
        pytest.skip("sacct works on this cluster")
    cwd = copy_workflow(tmp_path / "wf")
    proc = snakemake(cwd, "--profile", "profiles/slurm", "--slurm-no-account")
    assert_stopped_before_any_job(cwd, proc, "--slurm-status-command squeue")


def test_missing_plugin_stops_before_any_job(tmp_path):
    """Without snakemake-executor-plugin-slurm the profile's executor is refused (not run locally)."""
    cwd = copy_workflow(tmp_path / "wf")
    # Snakemake finds executor plugins with pkgutil.iter_modules: hide this one as if not installed.
    hide = ("import pkgutil, sys; _iter = pkgutil.iter_modules; "
            "pkgutil.iter_modules = lambda *a: (m for m in _iter(*a) "
            "if not m.name.startswith('snakemake_executor_plugin_slurm')); "
            "from snakemake.cli import main; sys.argv[0] = 'snakemake'; main()")
    proc = subprocess.run([sys.executable, "-c", hide, TARGET, "--configfile", "config/test.yaml",
                           "--profile", "profiles/slurm"], cwd=cwd, capture_output=True, text=True, timeout=300)
    assert proc.returncode != 0
    assert "invalid choice: 'slurm'" in proc.stderr, proc.stderr[-2000:]
    assert not (cwd / "data").exists()
