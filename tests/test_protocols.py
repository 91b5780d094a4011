"""Splitters of the benchmark: no run on both sides, leave-one-out holds out one condition."""

import itertools

import numpy as np
import pandas as pd
import pytest

from gearlib.core.parameters import ParameterError
from gearlib.ml.protocols import HELD_OUT_COLUMN, PROTOCOLS, inner_cv, outer_splits


@pytest.fixture(scope="module")
def meta():
    """3 depths x 2 torques x 3 speeds x 3 specimens = 54 runs, 3 windows each; each run names
    the baseline record its baseline-relative features were computed against (its specimen's,
    at its operating point)."""
    rows = []
    for q, T, n, s in itertools.product([0.0, 0.5, 1.1], [20.0, 60.0], [600.0, 1000.0, 1500.0], [0, 1, 2]):
        for w in range(3):
            rows.append({"run_id": f"q{q}-T{T}-n{n}-s{s}", "window_id": w, "crack_depth_mm": q,
                         "input_torque_Nm": T, "speed_rpm": n, "specimen": s,
                         "baseline_id": f"baseline-T{T}-n{n}-s{s}"})
    return pd.DataFrame(rows)


def _partition(meta, splits):
    """Test sets are disjoint and cover every row; train = complement of test."""
    test = np.concatenate([s.test for s in splits])
    assert np.array_equal(np.sort(test), np.arange(len(meta)))
    for s in splits:
        assert np.intersect1d(s.train, s.test).size == 0
        assert s.train.size + s.test.size == len(meta)


@pytest.mark.parametrize("protocol", ["group_by_run", "train_clean_test_noisy", "leave_one_speed_out",
                                      "leave_one_load_out", "leave_one_specimen_out"])
def test_no_run_on_both_sides(meta, protocol):
    splits = outer_splits(meta, protocol, n_splits=4, seed=3)
    _partition(meta, splits)
    runs = meta["run_id"].to_numpy()
    for s in splits:
        assert not set(runs[s.train]) & set(runs[s.test])


def test_group_by_run_folds_see_every_depth(meta):
    depths = meta["crack_depth_mm"].to_numpy()
    for s in outer_splits(meta, "group_by_run", n_splits=4, seed=0):
        assert set(depths[s.train]) == set(depths) and set(depths[s.test]) == set(depths)


def test_random_window_puts_runs_on_both_sides(meta):
    """The leaky protocol really does mix windows of one run (what the benchmark exposes)."""
    splits = outer_splits(meta, "random_window", n_splits=4, seed=0)
    _partition(meta, splits)
    runs = meta["run_id"].to_numpy()
    assert all(set(runs[s.train]) & set(runs[s.test]) for s in splits)


@pytest.mark.parametrize("protocol", sorted(HELD_OUT_COLUMN))
def test_leave_one_out_holds_out_exactly_one_condition(meta, protocol):
    column = HELD_OUT_COLUMN[protocol]
    values = meta[column].to_numpy()
    splits = outer_splits(meta, protocol)
    assert len(splits) == np.unique(values).size
    held = []
    for s in splits:
        test_values = np.unique(values[s.test])
        assert test_values.size == 1
        assert test_values[0] not in set(values[s.train])
        assert set(values[s.train]) | {test_values[0]} == set(values)
        assert s.held_out == f"{column}={test_values[0]:g}"
        held.append(test_values[0])
    assert sorted(held) == sorted(np.unique(values))


def test_leave_one_specimen_out_keeps_the_test_specimen_and_its_baseline_out_of_training(meta):
    """A new gearbox: none of the test specimen's runs, at any crack depth or operating point, and
    none of the rows computed against its baseline records are in training; every specimen is
    tested once, at every crack depth."""
    specimen, baseline = meta["specimen"].to_numpy(), meta["baseline_id"].to_numpy()
    depths = meta["crack_depth_mm"].to_numpy()
    splits = outer_splits(meta, "leave_one_specimen_out")
    assert sorted(int(np.unique(specimen[s.test])[0]) for s in splits) == [0, 1, 2]
    for s in splits:
        assert not set(specimen[s.train]) & set(specimen[s.test])
        assert not set(baseline[s.train]) & set(baseline[s.test])
        assert set(depths[s.test]) == set(depths) == set(depths[s.train])
    # group_by_run, by contrast, tests runs whose specimen (and baseline) trained the model
    shared = [set(specimen[s.train]) & set(specimen[s.test]) for s in outer_splits(meta, "group_by_run", 4, 0)]
    assert all(shared)
    with pytest.raises(ParameterError, match="specimen"):
        outer_splits(meta.drop(columns="specimen"), "leave_one_specimen_out")


def test_inner_splitter_is_group_aware(meta):
    runs = meta["run_id"].to_numpy()
    depth = meta["crack_depth_mm"].to_numpy()
    for s in outer_splits(meta, "group_by_run", n_splits=3, seed=1):
        X = np.zeros((s.train.size, 1))
        classes = np.rint(depth[s.train] * 1000).astype(int)
        for regression, y in ((False, classes), (True, depth[s.train])):
            for tr, te in inner_cv(3, seed=1, regression=regression).split(X, y, groups=runs[s.train]):
                assert not set(runs[s.train][tr]) & set(runs[s.train][te])
                assert set(classes[tr]) == set(classes)  # every depth, healthy included


def test_splits_are_deterministic_and_seeded(meta):
    a = outer_splits(meta, "group_by_run", n_splits=4, seed=7)
    b = outer_splits(meta, "group_by_run", n_splits=4, seed=7)
    c = outer_splits(meta, "group_by_run", n_splits=4, seed=8)
    assert all(np.array_equal(x.test, y.test) for x, y in zip(a, b))
    assert not all(np.array_equal(x.test, y.test) for x, y in zip(a, c))


def test_bad_arguments(meta):
    with pytest.raises(ParameterError, match="protocol"):
        outer_splits(meta, "by_vibes")
    with pytest.raises(ParameterError, match="outer_folds"):
        outer_splits(meta, "group_by_run", n_splits=55)
    with pytest.raises(ParameterError, match="speed_rpm"):
        outer_splits(meta[meta["speed_rpm"] == 600.0], "leave_one_speed_out")
    with pytest.raises(ParameterError, match="lacks columns"):
        outer_splits(meta.drop(columns="run_id"), "group_by_run")
    with pytest.raises(ParameterError, match="inner_folds"):
        inner_cv(1, 0)
    assert "group_by_run" in PROTOCOLS
