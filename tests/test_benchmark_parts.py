"""The benchmark stage as parts (gearlib.ml.parts): each part in a fresh call, then the saved models and the
gather, as the workflow's jobs run them, write every file that write_benchmark writes in one call, byte for byte."""

import json
import re
import types
import zipfile

import pandas as pd
import pytest
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline

from gearlib.core.io import write_parquet
from gearlib.ml import classifiers, parts, persistence, stage
from test_crack_models import _dataset_config
from test_fault_types import FAULTS, SECTION, _records
from test_inputs import FEATURES, synthetic
from test_speed_shift import GROUPS, with_profile

# Two variants of one family under two crack models (so the crack-model transfer runs), with a baseline-relative
# column, tooth faults and a speed profile's rows; the classifiers on the second.
VARIANTS = ("idealised", "idealised_fem_mu0")
BENCHMARK = {**SECTION, "speed_shift": {"feature_groups": GROUPS, "models": ["dummy", "linear"]},
             "detection": {**SECTION["detection"], "baseline_indicators": ["na4_star"],
                           "feature_sets": ["standard", "specimen_baseline"]},
             "classifier_variant": VARIANTS[1]}


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("parts")
    long, windows = synthetic(specimens=2, raw=True, faults=FAULTS)
    other, other_windows = synthetic(specimens=2, raw=True, faults=FAULTS, seed=1)
    rows = with_profile(long, other)
    rows = pd.concat([rows.assign(variant=VARIANTS[0], na4_star=rows["fm4"]),
                      rows.assign(variant=VARIANTS[1], na4_star=2 * rows["fm4"])], ignore_index=True)
    windows = pd.concat([windows.assign(profile="constant"),
                         other_windows.assign(run_id="ramp-" + other_windows["run_id"], profile="ramp")],
                        ignore_index=True)
    windows = pd.concat([windows.assign(variant=v) for v in VARIANTS], ignore_index=True)
    config = _dataset_config()
    config["variant_sections"] = {v: config["variant_sections"][v] for v in VARIANTS}
    write_parquet(rows, root / "features.parquet", {"config": config})
    windows.to_parquet(root / "windows.parquet")
    write_parquet(_records(rows), root / "records.parquet", {"config": {"gear_pair": {"teeth_pinion": 36}}})
    return root


def _bench(root):
    """A fresh stage, as a job of the workflow starts one."""
    tables = stage.DatasetTables(root / "features.parquet", root / "windows.parquet", root / "records.parquet")
    return parts.Benchmark(tables, BENCHMARK, FEATURES)


def _skops_tree(path):
    """A saved model's files with what differs between two saves of the same model blanked: the zip's time
    stamps and the object ids skops names the arrays and shared objects by, each id replaced by the order in
    which it first appears (so that which objects are one is still compared)."""
    with zipfile.ZipFile(path) as z:
        arrays = [n for n in z.namelist() if n != "schema.json"]
        schema = z.read("schema.json").decode()
        order: dict[str, str] = {}
        schema = re.sub(r'(?<="__id__": )\d+|\d+(?=\.npy")',
                        lambda m: order.setdefault(m.group(), f"<{len(order)}>"), schema)
        return schema, [z.read(name) for name in arrays]


def test_the_parts_and_the_gather_write_what_the_single_call_writes_byte_for_byte(dataset, monkeypatch):
    # the fit and predict times are the only values that change from run to run: a clock that stands still
    monkeypatch.setattr(classifiers, "time", types.SimpleNamespace(perf_counter=lambda: 0.0))
    one = stage.write_benchmark(dataset / "features.parquet", dataset / "one", BENCHMARK,
                                windows_path=dataset / "windows.parquet", feature_names=FEATURES,
                                records_path=dataset / "records.parquet")
    names = parts.part_names(VARIANTS)
    for name in reversed(names):  # each on its own: in any order
        stage.write_part(_bench(dataset), name, dataset / "parts" / name)
    parts.save_models(_bench(dataset), dataset / "gathered" / "models")
    gathered = stage.gather_benchmark(_bench(dataset), {n: stage.read_part(dataset / "parts" / n) for n in names},
                                      dataset / "gathered")
    assert set(gathered) | {"models"} == set(one)
    files = sorted(p.relative_to(dataset / "one") for p in (dataset / "one").rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(dataset / "gathered") for p in (dataset / "gathered").rglob("*")
                           if p.is_file())
    assert len(files) == 23 + 1 + 1 + 2 * 4  # the tables, summary.md, the models' README, 4 models and sidecars
    for f in files:
        a, b = (dataset / d / f for d in ("one", "gathered"))
        if f.suffix == ".skops":
            assert _skops_tree(a) == _skops_tree(b), f
        else:
            assert a.read_bytes() == b.read_bytes(), f
    # what was compared is the whole stage: every part had rows to write
    empty = [f"{n}/{t}" for n in names for t, frame in stage.read_part(dataset / "parts" / n)[0].items()
             if not len(frame)]
    assert not empty
    assert json.loads((dataset / "one" / "models" / "severity__spectrum_linear.json").read_text())["windows_sha256"]


def test_the_skops_comparison_sees_a_different_model(dataset, tmp_path):
    """The blanking above hides only what differs between two saves of one model, not the model."""
    rows = pd.read_parquet(dataset / "features.parquet").iloc[:200]
    X, y = rows[["fm4", "kurtosis"]].to_numpy(float), (rows["crack_depth_mm"] > 0).to_numpy()
    saved = [persistence.save_model(make_pipeline(LogisticRegression(C=c)).fit(X, y), tmp_path / f"{i}.skops", {})
             for i, c in enumerate((1.0, 1.0, 0.01))]
    assert _skops_tree(saved[0]) == _skops_tree(saved[1]) != _skops_tree(saved[2])
