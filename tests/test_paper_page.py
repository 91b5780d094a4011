"""Tests of gearlib.report.paper_page: the paper page rendered from tiny inputs holds every figure and
table, opens offline, and states the paper's Table 3 inconsistencies with their numbers."""

from __future__ import annotations

import functools
import html

import pytest

from gearlib.core.parameters import load_config
from gearlib.report.html import HtmlReport
from gearlib.report.paper_page import PAPER_FIGURES, PAPER_TABLES, paper_report, write_paper_report
from report_helpers import (DEPTHS, RUN_METADATA, check_page, synthetic_fem, synthetic_readings, synthetic_signal,
                            synthetic_spectrum, synthetic_stiffness, synthetic_table3, write_tiny_inputs)


@functools.lru_cache(maxsize=1)
def _paper() -> HtmlReport:
    signals = {q: synthetic_signal(q) for q in DEPTHS}
    return paper_report(
        stiffness={q: synthetic_stiffness(q) for q in DEPTHS},
        signals=signals,
        spectra={q: synthetic_spectrum(s) for q, s in signals.items()},
        table3=synthetic_table3(),
        natural_frequencies_hz=[0.0, 812.5, 1500.25],
        config=load_config(),
        run_metadata=RUN_METADATA,
        channel="acc_y2",
        readings=synthetic_readings(),
        fem_summary=synthetic_fem()[0],
        fem_curves=synthetic_fem()[1],
    )


def test_paper_report_holds_every_figure_and_table():
    rep = _paper()
    page = rep.render()
    check_page(page, PAPER_FIGURES, PAPER_TABLES)
    assert list(rep.figures) == list(PAPER_FIGURES)
    width_mm = load_config()["gear_pair"]["tooth_width_m"] * 1e3
    assert f"L = {width_mm:.3f} mm" in page
    assert "812.5" in page  # a natural frequency
    # every parameter of the configuration is listed
    params = rep.tables["parameters"]
    assert {"teeth_pinion", "tooth_width_m", "bearing_damping_N_s_per_m", "dt_s"} <= set(params["parameter"])
    width = params.set_index("parameter").loc["tooth_width_m", "value"]
    assert width == f"{load_config()['gear_pair']['tooth_width_m']:.6g}"


def test_paper_report_states_table3_inconsistencies_with_numbers():
    page = html.unescape(_paper().render())
    assert "1.399 × 1.014 = 1.419, but its impulse factor is 1.389" in page
    assert "the smallest of the three is margin_factor" in page
    assert "Channels showing all of the paper's trends:" in page
    side = _paper().tables["table3"]
    assert list(side["source"].unique()) == ["paper", "acc_y2", "mesh_force"]


def test_paper_report_from_files_needs_the_healthy_run(tmp_path):
    p = write_tiny_inputs(tmp_path)
    with pytest.raises(ValueError, match="must cover the same depths, 0 included"):
        write_paper_report(tmp_path / "paper.html", load_config(), p["stiffness"][1:],
                                  p["signals"][1:], p["table3"], p["modes"], p["readings"], "acc_y2",
                                  fem_summary_path=p["fem_summary"], fem_curves_path=p["fem_curves"])
    assert not (tmp_path / "paper.html").exists()


def test_paper_report_from_files(tmp_path):
    p = write_tiny_inputs(tmp_path)
    out = write_paper_report(tmp_path / "paper.html", load_config(), p["stiffness"],
                                    p["signals"], p["table3"], p["modes"], p["readings"], "acc_y2",
                                    figure_dir=tmp_path / "fig_paper", fem_summary_path=p["fem_summary"],
                                    fem_curves_path=p["fem_curves"])
    check_page(out.read_text(encoding="utf-8"), PAPER_FIGURES, PAPER_TABLES)
    assert sorted(f.stem for f in (tmp_path / "fig_paper").glob("*.png")) == sorted(PAPER_FIGURES)
