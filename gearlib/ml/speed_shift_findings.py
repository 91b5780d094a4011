"""The cross-speed protocol's findings: its section of ``summary.md`` and the benchmark page's table.

:func:`speed_shift_markdown` renders ``gearlib/templates/speed_shift.md.j2`` from the tables of
:mod:`gearlib.ml.speed_shift`: the headline table (:func:`headline_cells`) and one sentence per
direction and feature group (:func:`headline_sentences`), or, for a dataset without speed-profile
rows, that the protocol did not run.
"""

from __future__ import annotations

from typing import Mapping

import pandas as pd

from gearlib.core.templates import render
from gearlib.ml.config import SpeedShiftConfig
from gearlib.ml.speed_shift import OK

HEADER = ["feature group", "direction", "task", "choice", "detector or model", "balanced accuracy in domain",
          "across", "drop", "false-alarm rate in domain", "across", "detection rate across"]


def _num(value: float) -> str:
    return "" if pd.isna(value) else f"{value:.3f}"


def headline_cells(headline: pd.DataFrame) -> pd.DataFrame:
    """The ``speed_shift_headline`` rows as the table the summary and the page show (:data:`HEADER`)."""
    rows = [[r.feature_group, r.direction, r.task, r.choice, r.name,
             *(_num(v) for v in (r.in_domain_balanced_accuracy, r.cross_balanced_accuracy, r.balanced_accuracy_drop,
                                 r.in_domain_false_alarm_rate, r.cross_false_alarm_rate, r.cross_detection_rate))]
            for r in headline.itertuples()]
    return pd.DataFrame(rows, columns=HEADER)


def headline_sentences(headline: pd.DataFrame) -> list[str]:
    """One sentence per direction and feature group: the best detector's and classifiers' figures in
    and across domains."""
    out = []
    best = headline[headline["choice"] == "best"]
    for (d, group), g in best.groupby(["direction", "feature_group"], sort=False):
        parts = []
        for r in g.itertuples():
            if r.kind == "detector":
                parts.append(f"the best detector, {r.name}, reaches a balanced accuracy of "
                             f"{r.in_domain_balanced_accuracy:.3f} in domain and {r.cross_balanced_accuracy:.3f} across "
                             f"(false-alarm rate {r.in_domain_false_alarm_rate:.3f} in domain, "
                             f"{r.cross_false_alarm_rate:.3f} across, target {r.fa_target:g})")
            else:
                parts.append(f"the best {r.task} classifier, {r.name}, {r.in_domain_balanced_accuracy:.3f} in domain "
                             f"and {r.cross_balanced_accuracy:.3f} across")
        out.append(f"- **{d}, {group} features**: " + "; ".join(parts) + ".")
    return out


def speed_shift_markdown(tables: Mapping[str, pd.DataFrame], status: str, scfg: SpeedShiftConfig,
                         level: int = 2) -> str:
    """The summary's section of the cross-speed protocol (its tables and status,
    :func:`gearlib.ml.speed_shift.speed_shift_benchmark`), its heading at Markdown ``level``."""
    if status != OK:
        return render("speed_shift.md.j2", h="#" * level, ran=False, status=status)
    headline = tables["speed_shift_headline"]
    cells = headline_cells(headline)
    detection = tables["speed_shift_detection"]
    variant = str(headline["variant"].iloc[0]) if len(headline) else ""
    noise = str(detection["noise_level"].iloc[0]) if len(detection) else "the cleanest noise level"
    return render("speed_shift.md.j2", h="#" * level, ran=True, status=status, variant=variant, level=noise,
                  rate=f"{min(scfg.detection.false_alarm_rates):g}", reference=scfg.detection.reference,
                  groups=", ".join(f"`{g}` ({', '.join(f)})" for g, f in scfg.feature_groups.items()),
                  table={"header": list(cells.columns), "rows": cells.to_numpy().tolist()},
                  sentences=headline_sentences(headline))
