"""The dataset assembly holds one run at a time: its peak memory does not grow with the number of runs.

Synthetic runs (gearlib.bench.assembly.write_synthetic_runs, windows of eight revolutions: about 6 MB a
run) are assembled by build_dataset in a fresh interpreter, for N = 4 and 8N = 32 runs, and its peaks
compared with those of the same interpreter holding every windows file at once (the least an in-memory
assembly holds): the control shows that each measure sees data kept in memory. Arrow's allocations
are counted exactly (its pool's peak); the RSS also holds what the allocators keep of freed memory,
so its bound is looser. No timing is measured.
"""

import pytest

from gearlib.bench.assembly import measure_assembly, write_synthetic_runs
from gearlib.core.io import table_rows
from gearlib.core.parameters import load_config

N, FACTOR = 4, 8


@pytest.fixture(scope="module")
def peaks(tmp_path_factory):
    """Per (runs, mode): the child's peaks; the bytes of windows the 8N runs add to the N; the folder."""
    folder = tmp_path_factory.mktemp("memory")
    config = load_config()
    paths = write_synthetic_runs(folder / "runs", N * FACTOR, config, revolutions_per_window=8)
    out = {}
    for n in (N, N * FACTOR):
        some = {name: files[:n] for name, files in paths.items()}
        for mode in ("stream", "concat"):
            out[n, mode] = measure_assembly(some, mode, config, folder / f"dataset_{n}", trace=mode == "stream")
    added = sum(p.stat().st_size for p in paths["windows"][N:])
    return out, added, folder


def _growth(peaks, mode, key):
    return peaks[N * FACTOR, mode][key] - peaks[N, mode][key]


def test_the_control_holds_the_added_windows(peaks):
    """Holding every window shows up in both measures: the test can see what an in-memory assembly keeps."""
    peaks, added, _ = peaks
    assert added > 150e6  # large against the bounds below
    assert _growth(peaks, "concat", "arrow_peak_bytes") > 0.6 * added
    assert _growth(peaks, "concat", "peak_rss_bytes") > 0.6 * added


def test_the_assembly_peak_does_not_grow_with_the_runs(peaks):
    peaks, added, folder = peaks
    assert _growth(peaks, "stream", "arrow_peak_bytes") < 0.1 * added
    assert _growth(peaks, "stream", "python_peak_bytes") < 0.1 * added
    assert _growth(peaks, "stream", "peak_rss_bytes") < 0.3 * added
    # every run was assembled: eight times the rows
    assert table_rows(folder / f"dataset_{N * FACTOR}/windows") == FACTOR * table_rows(folder / f"dataset_{N}/windows")
