"""Progress of a long stage: one line per finished item in a log, a bar on a terminal."""

from __future__ import annotations

import sys
import time
from typing import Sequence, TextIO

def progress(results, labels: Sequence[str], log: TextIO | None, desc: str):
    """Yield ``results`` (one per label, in order), reporting each as it arrives.

    One line per result to ``log`` (``desc [k/N] label; R remain``) and, when the process's
    original standard error is a terminal (Snakemake scripts redirect ``sys.stderr`` to the
    log), a tqdm bar there, as ``gearlib simulate`` shows.
    """
    from tqdm.auto import tqdm

    terminal = sys.__stderr__ is not None and sys.__stderr__.isatty()
    n = len(labels)
    t0 = time.perf_counter()
    with tqdm(total=n, desc=desc, disable=not terminal, file=sys.__stderr__, leave=False) as bar:
        for k, (result, label) in enumerate(zip(results, labels), 1):
            if log is not None:
                print(f"{desc} [{k}/{n}] {label}; {n - k} remain ({time.perf_counter() - t0:.0f} s)",
                      file=log, flush=True)
            bar.update(1)
            yield result


