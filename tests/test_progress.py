"""Progress lines of a long stage."""

import io

from gearlib.core.progress import progress


def test_progress_lines_count_down_in_order():
    log = io.StringIO()
    out = list(progress(iter([10, 20, 30]), ["a", "b", "c"], log, "classifiers"))
    assert out == [10, 20, 30]
    lines = log.getvalue().splitlines()
    assert [line.split(" (")[0] for line in lines] == ["classifiers [1/3] a; 2 remain", "classifiers [2/3] b; 1 remain",
                                                       "classifiers [3/3] c; 0 remain"]
