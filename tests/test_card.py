"""Tests of gearlib.data.card: the dataset card answers the usual questions (on the dataset of tests/test_publish.py)."""

import pytest

from gearlib.core.io import read_list_lengths, read_table, sha256, table_files, table_rows
from gearlib.core.parameters import ParameterError
from gearlib.data.card import dataset_card, errors_description
from test_assembly import tables  # noqa: F401 (fixtures)
from test_publish import built  # noqa: F401
from test_runs import config  # noqa: F401


def test_card_answers_the_usual_questions(built):
    paths, config = built
    card = paths["card"].read_text()
    for heading in ("## Columns", "## Channels", "## Gear, shaft and bearing parameters",
                    "## How the windows were cut", "## Labels", "## Recommended splits", "## Licence",
                    "## How to cite", "## How to rebuild"):
        assert heading in card
    assert "CC-BY-4.0" in card
    for key, value in config["pinion_shaft"].items():
        assert f"| `{key}` | {value} |" in card
    assert str(config["gear_pair"]["tooth_width_m"]) in card
    assert "float32" in card and "1000 rpm: 1200 samples" in card



def test_card_lists_every_file_with_rows_size_and_sha256(built):
    paths, _ = built
    card = paths["card"].read_text()
    for name in ("features", "windows", "runs", "records"):
        for f in table_files(paths[name]):
            relative = f.relative_to(paths["card"].parent).as_posix()
            assert f"| `{relative}` | {table_rows(f)} | {f.stat().st_size} | `{sha256(f)}` |" in card
    assert "`features/variant=realistic/part-00000.parquet`" in card


def test_card_names_every_errors_model_it_describes():
    assert "ISO 1328-1:2013 flank tolerance class 5" in errors_description(
        {"model": "iso1328", "grade": 5, "tolerance_sigmas": 3.0})
    with pytest.raises(ValueError, match="has no description"):
        errors_description({"model": "measured"})


def test_card_refuses_a_crack_model_it_cannot_describe(tables):
    paths, config = tables
    features, runs = read_table(paths["features"]), read_table(paths["runs"])
    windows = read_list_lengths(paths["windows"], "samples", ["speed_rpm", "profile"])
    records = read_table(paths["records"], columns=["channel", "revolutions_averaged"])
    config = {**config, "stiffness": {**config["stiffness"], "method": "measured"}}
    with pytest.raises(ParameterError, match="stiffness.method = 'measured' must be one of"):
        dataset_card(features, windows, runs, records, config, {}, {"features": 1, "windows": 1, "runs": 1,
                                                                   "records": 1}, [], "")
