"""The dataset card (``README.md`` of the dataset): its context, rendered from ``templates/dataset_card.md.j2``.

The card's prose is the template; :func:`dataset_card` gathers what it shows: the numbers of
the tables, the configuration's values and the rows of its tables (rendered with
:func:`gearlib.core.templates.markdown_table`). The Hugging Face front matter that opens the
file is :func:`gearlib.data.descriptors.card_front_matter`; what the benchmark found is given
(:func:`gearlib.publish.card.benchmark_findings`), since the card is written after the benchmark.
"""

from __future__ import annotations

from typing import Any, Sequence

import pandas as pd
import yaml

from gearlib import __version__
from gearlib.core.channels import channel_description
from gearlib.core.io import package_versions
from gearlib.core.templates import render
from gearlib.data.runs import labels
from gearlib.data.schema import KEY_DESCRIPTIONS, KEY_UNITS, RECORD_DESCRIPTIONS, run_units
from gearlib.dynamics.profile_points import CONSTANT, profile_points
from gearlib.physics.faults import fault_cases, run_fault
from gearlib.physics.stiffness_table import crack_model_name
from gearlib.signals.noise import describe_noise, noise_model
from gearlib.signals.features import BASELINE_FEATURE_DESCRIPTIONS, BASELINE_FEATURE_UNITS, FEATURE_NAMES, FEATURE_UNITS
from gearlib.sensors.path import describe, sensor_config


def _size(nbytes: int) -> str:
    """A file size in the card's unit: ``1.2 MB``."""
    return f"{nbytes / 1e6:.1f} MB"


def errors_description(errors: dict[str, Any]) -> str:
    """Plain words for a variant's ``errors`` section (the dataset card's variants table)."""
    if errors["model"] == "ideal":
        return (f"idealised: one profile offset per pinion tooth, normal with standard deviation "
                f"{errors['tooth_error_std_m']} m, zero mean over the teeth, applied as a displacement "
                "excitation along the line of action weighted by the stiffness of the pairs in contact; "
                "none on the gear, no runout. Far below real manufacturing errors (a micrometre or "
                "more), which would hide the small signature of a pitch-circle crack in this model "
                "(numbers in the `gearlib.dynamics.variation` documentation)")
    if errors["model"] == "iso1328":
        return (f"real gears at ISO 1328-1:2013 flank tolerance class {errors['grade']}: single pitch, profile "
                "slope and profile form deviations of every tooth of both gears and the runout (eccentricity) "
                f"of both, each normal with its tolerance at {errors['tolerance_sigmas']} standard deviations "
                "(gearlib.physics.gear_errors gives the tolerances and distributions); the mesh excitation spans the "
                "hunting period lcm(z1, z2) / z1 pinion revolutions. The drawn sizes of every specimen are in "
                "`runs.parquet`")
    raise ValueError(f"errors.model = {errors['model']!r} has no description")


def dataset_card(features: pd.DataFrame, windows: pd.DataFrame, runs: pd.DataFrame, records: pd.DataFrame,
                 config: dict[str, Any], channel_units: dict[str, str], sizes: dict[str, int],
                 files: Sequence[tuple[str, int, int, str]], findings: str) -> str:
    """The dataset card (``README.md``): content, what the benchmark found, columns and units,
    parameters, how it was made.

    ``features`` needs ``channel`` (and ``baseline_id`` if the tables have baselines), ``windows``
    ``speed_rpm``, ``profile`` and ``samples_length`` (the samples of each window,
    :func:`gearlib.core.io.read_list_lengths`), ``records`` ``channel`` and ``revolutions_averaged``; ``sizes`` gives the bytes of the ``features``, ``windows``,
    ``records`` and ``runs`` tables (all their files); ``files`` holds every file of the tables: its path
    in the dataset folder, rows, bytes and sha256; ``findings`` is :func:`gearlib.publish.card.benchmark_findings`.
    """
    ds, grid, feat, spec = config["dataset"], config["grid"], config["features"], config["specimens"]
    variants = config["variant_sections"]
    g = config["gear_pair"]
    channels = list(dict.fromkeys(features["channel"]))
    cases = fault_cases(config)
    units = {(f["fault"], f["severity"]): f["severity_unit"]
             for f in [*(run_fault(float(q)) for q in grid["crack_depth_mm"]), *(run_fault(0.0, c) for c in cases)]}
    label_rows = [(index, name, fault, f"{severity:g}", units.get((fault, severity)) or "—")
                  for (fault, severity), (index, name) in labels(grid["crack_depth_mm"], cases).items()]
    by_type = {c.fault: [d for d in cases if d.fault == c.fault] for c in cases}
    fault_rows = [(f"`{fault}`", ", ".join(f"{c.severity:g}" for c in same) + (f" {same[0].unit}" if same[0].unit else ""),
                   ", ".join(f"{k} = {v:g}" for k, v in same[0].parameters) or "—") for fault, same in by_type.items()]
    lengths = windows[windows["profile"] == CONSTANT].groupby("speed_rpm")["samples_length"].first()
    points = profile_points(config)
    profile_rows = [(f"`{p.name}`", p.parameters["kind"], f"{p.speed_rpm:g}",
                     ", ".join(f"{k} = {v:g}" for k, v in p.parameters.items() if k not in ("kind", "speed_rpm")))
                    for p in points]
    shaft_rows = [(f"`{f}`", config["pinion_shaft"][f], config["gear_shaft"][f]) for f in config["pinion_shaft"]]
    run_columns = ", ".join(f"`{c}`" + (f" [{u}]" if (u := run_units(runs).get(c)) else "") for c in runs.columns)
    # the baseline records' section, in a dataset built with them
    on = [v for v in variants if variants[v].get("baseline", {}).get("enabled", True)]
    changes = [n for n in BASELINE_FEATURE_UNITS if n.startswith("delta_")]
    noises = {name: noise_model({**config, "noise": sections.get("noise", config["noise"])})
              for name, sections in variants.items()}
    return render(
        "dataset_card.md.j2",
        version=__version__, config=config, ds=ds, grid=grid, feat=feat, spec=spec, variants=variants,
        channels=channels, findings=findings,
        rows={"features": len(features), "windows": len(windows), "runs": len(runs), "records": len(records)},
        sizes={name: _size(sizes[name]) for name in ("features", "windows", "runs", "records")},
        file_rows=[(f"`{path}`", rows, nbytes, f"`{digest}`") for path, rows, nbytes, digest in files],
        record_channels=", ".join(f"`{c}`" for c in dict.fromkeys(records["channel"])),
        ladder=", ".join(str(int(n)) for n in sorted(pd.unique(records["revolutions_averaged"]))),
        record_methods=", ".join(f"{m}: {k}" for m, k in runs["record_method"].value_counts().sort_index().items()),
        record_description=RECORD_DESCRIPTIONS["revolutions_averaged"],
        variant_names=", ".join(f"`{v}`" for v in variants),
        load_torques=", ".join(f"{v * g['teeth_gear'] / g['teeth_pinion']:g}" for v in grid["input_torque_Nm"]),
        key_rows=[(f"`{k}`", KEY_UNITS[k] or "—", KEY_DESCRIPTIONS[k]) for k in KEY_UNITS],
        feature_rows=[(f"`{n}`", FEATURE_UNITS[n]) for n in FEATURE_NAMES],
        baseline_variants=", ".join(f"`{v}`" for v in on) if "baseline_id" in features.columns else None,
        baseline_rows=[(f"`{n}`", BASELINE_FEATURE_UNITS[n], BASELINE_FEATURE_DESCRIPTIONS[n])
                       for n in BASELINE_FEATURE_UNITS if n not in changes],
        baseline_changes=len(changes),
        run_columns=run_columns,
        channel_rows=[(f"`{c}`", channel_units.get(c, "?"), channel_description(c)) for c in channels],
        gear_rows=[(f"`{k}`", v) for k, v in g.items()],
        g_reading=config["crack"]["g_reading"],
        crack_models=(models := {name: crack_model_name({**config, **sections}) for name, sections in variants.items()}),
        crack_methods=sorted({"pem" if m == "pem" else "fem" for m in models.values()}, reverse=True),
        disk_rows=[(i + 1, m, j) for i, (m, j) in enumerate(zip(config["disks"]["mass_kg"],
                                                                 config["disks"]["inertia_kg_m2"]))],
        shaft_rows=shaft_rows,
        variant_rows=[(f"`{name}`", sections.get("purpose", ""), errors_description(sections["errors"]))
                      for name, sections in variants.items()],
        window_lengths=", ".join(f"{speed:g} rpm: {n} samples" for speed, n in lengths.items()),
        sensor_paths={name: describe(sensor_config(sections)) for name, sections in variants.items()},
        noise_models={name: describe_noise(model, config["simulation"]["fs_hz"]) for name, model in noises.items()},
        noise_levels=sum(len(model.levels) for model in noises.values()),
        label_rows=label_rows,
        fault_rows=fault_rows,
        profile_rows=profile_rows,
        profile_torques=", ".join(f"{v:g}" for v in sorted(grid.get("profile_torques_Nm") or [])),
        classes=len(label_rows),
        version_rows=list(package_versions().items()),
        config_yaml=yaml.safe_dump(config, sort_keys=False, allow_unicode=True).rstrip(),
    )
