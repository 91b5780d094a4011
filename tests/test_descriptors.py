"""Tests of gearlib.data.descriptors: datapackage.json, croissant.json and the card's front matter.

Each is read by the tool it is written for (frictionless, mlcroissant, Hugging Face datasets),
on the whole dataset of tests/test_publish.py.
"""

import json
import os

# The Hugging Face loader must never reach the network here (read by `datasets` at import).
os.environ["HF_DATASETS_OFFLINE"] = "1"
os.environ["HF_HUB_OFFLINE"] = "1"

import frictionless
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import yaml

from gearlib.core.io import read_schema, read_table, sha256, table_files
from gearlib.data.schema import TABLES
from test_publish import built  # noqa: F401 (fixtures)
from test_runs import config  # noqa: F401


def _parts(paths):
    """Every part file of every table, by its path relative to the dataset folder."""
    folder = paths["card"].parent
    return {f.relative_to(folder).as_posix(): f for name in ("features", "windows", "runs", "records")
            for f in table_files(paths[name])}


def test_datapackage_valid_with_hashes(built):
    """One resource per file, each with its sha256: the parts of the partitioned tables, runs.parquet,
    the card and croissant.json."""
    paths, _ = built
    descriptor = json.loads(paths["datapackage"].read_text())
    report = frictionless.validate(str(paths["datapackage"]))
    assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])
    for resource in descriptor["resources"]:
        path = paths["datapackage"].parent / resource["path"]
        assert resource["hash"] == f"sha256:{sha256(path)}"
    parts = _parts(paths)
    assert [r["path"] for r in descriptor["resources"]] == [*parts, "README.md", "croissant.json"]
    assert "features/variant=idealised/part-00000.parquet" in parts and "runs.parquet" in parts
    assert descriptor["resources"][0]["name"] == "features/variant-idealised/part-00000"
    fields = {f["name"]: f for f in descriptor["resources"][0]["schema"]["fields"]}
    assert fields["speed_rpm"]["unit"] == "rpm" and fields["kurtosis"]["type"] == "number"


def test_datapackage_detects_a_changed_file(built):
    paths, _ = built
    with open(table_files(paths["windows"])[-1], "ab") as fh:  # one part of a partitioned table
        fh.write(b"\0")
    report = frictionless.validate(str(paths["datapackage"]))
    assert not report.valid


def test_croissant_validates_and_reads_the_records(built):
    import mlcroissant as mlc

    paths, _ = built
    ds = mlc.Dataset(jsonld=str(paths["croissant"]))  # raises on a validation error
    assert not ds.metadata.issues.errors
    meta = json.loads(paths["croissant"].read_text())
    objects = [f for f in meta["distribution"] if f["@type"] == "cr:FileObject"]
    assert [f["contentUrl"] for f in objects] == list(_parts(paths))
    for file in objects:
        path = paths["datapackage"].parent / file["contentUrl"]
        assert file["sha256"] == sha256(path) and file["contentSize"] == f"{path.stat().st_size} B"
    sets = {f["@id"]: f["includes"] for f in meta["distribution"] if f["@type"] == "cr:FileSet"}
    assert sets == {"features-files": "features/*=*/part-*.parquet", "windows-files": "windows/*=*/part-*.parquet",
                    "records-files": "records/*=*/part-*.parquet"}
    for name in ("features", "windows", "runs", "records"):
        df = read_table(paths[name])
        records = list(ds.records(name))
        assert len(records) == len(df)
        for i in (0, len(df) - 1):  # mlcroissant keeps the file's row order
            for column in df.columns:
                got, want = records[i][f"{name}/{column}"], df[column].iloc[i]
                if isinstance(got, bytes):
                    assert got.decode() == want
                elif got is None:  # a missing value (a run's periodicity_error where none was checked)
                    assert pd.isna(want)
                else:
                    np.testing.assert_array_equal(got, want)
    fields = {f["name"]: f for f in meta["recordSet"][0]["field"]}
    assert fields["label"]["dataType"] == ["sc:Integer", "cr:Label"]
    assert fields["speed_rpm"]["description"].endswith("[rpm]")
    windows = {f["name"]: f for f in meta["recordSet"][1]["field"]}
    assert windows["samples"]["repeated"] is True and windows["samples"]["dataType"] == "sc:Float"


def _front_matter(card_path):
    text = card_path.read_text()
    assert text.startswith("---\n")
    return yaml.safe_load(text.split("---\n")[1])


def test_hugging_face_configs_load_every_table(built, tmp_path):
    import datasets

    paths, config = built
    folder = paths["card"].parent
    meta = _front_matter(paths["card"])
    assert meta["license"] == "cc-by-4.0" and meta["pretty_name"] == config["dataset"]["title"]
    assert [c["config_name"] for c in meta["configs"]] == ["features", "windows", "runs", "records"]
    info = {i["config_name"]: datasets.Features._from_yaml_list(i["features"]) for i in meta["dataset_info"]}
    for cfg in meta["configs"]:
        name = cfg["config_name"]
        files = {f["split"]: str(folder / f["path"]) for f in cfg["data_files"]}
        assert cfg["data_files"][0]["path"] == ("runs.parquet" if name == "runs" else f"{name}/*=*/part-*.parquet")
        table = pq.read_table(table_files(paths[name]), partitioning=None)
        loaded = datasets.load_dataset("parquet", data_files=files, split="train", cache_dir=str(tmp_path / "hf"))
        assert loaded.num_rows == table.num_rows
        assert loaded.column_names == table.column_names
        assert loaded.features == info[name]  # the card's dataset_info is what the loader finds
        assert loaded["run_id"] == table.column("run_id").to_pylist()  # the table's order
        # the folder itself, driven by the card's configs
        by_card = datasets.load_dataset(str(folder), name, split="train", cache_dir=str(tmp_path / "hf"))
        assert by_card.num_rows == table.num_rows and by_card.features == info[name]


def test_the_three_descriptions_list_the_same_fields(built):
    paths, _ = built
    package = json.loads(paths["datapackage"].read_text())
    croissant = json.loads(paths["croissant"].read_text())
    hf = {i["config_name"]: i["features"] for i in _front_matter(paths["card"])["dataset_info"]}
    for i, name in enumerate(("features", "windows", "runs")):
        stored = read_schema(paths[name]).names
        frictionless_fields = next(r for r in package["resources"] if r["title"] == TABLES[name])["schema"]["fields"]
        croissant_fields = croissant["recordSet"][i]["field"]
        assert [f["name"] for f in frictionless_fields] == stored
        assert [f["name"] for f in croissant_fields] == stored
        assert [f["name"] for f in hf[name]] == stored
        for fr, cr in zip(frictionless_fields, croissant_fields):
            assert cr["description"] == fr["description"] + (f" [{fr['unit']}]" if "unit" in fr else "")

