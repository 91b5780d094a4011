"""The command line's refusals: in the flag's name and the user's unit, before any work, writing nothing.

The bounds are checked against independent values: the crack limit against the closed form of a
standard involute tooth (half chordal thickness r_p sin(pi / (2 z1)) at the pitch circle, over
sin(45 deg)), the others against the ranges the library documents.
"""

import math
import subprocess
import sys

import pytest

from gearlib.cli import main
from gearlib.core.parameters import load_config

CONFIG = load_config()
_Z1 = CONFIG["gear_pair"]["teeth_pinion"]
_R_PITCH_MM = CONFIG["gear_pair"]["module_m"] * 1e3 * _Z1 / 2
Q_MAX_MM = _R_PITCH_MM * math.sin(math.pi / (2 * _Z1)) / math.sin(math.radians(CONFIG["crack"]["angle_deg"]))
FS_HZ = CONFIG["simulation"]["fs_hz"]

SIMULATE = {"--crack-depth": "1.1", "--torque": "40", "--speed": "1000", "--duration": "0.01"}


def _simulate_args(**changes: str) -> list[str]:
    flags = SIMULATE | {f"--{k.replace('_', '-')}": v for k, v in changes.items()}
    return ["simulate", *(x for item in flags.items() for x in item), "--quiet"]


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["stiffness", "--crack-depth", "3"],
         f"--crack-depth 3 mm is outside [0, {Q_MAX_MM:g}) mm: deeper cracks cut through the tooth"),
        (["stiffness", "--crack-depth", "-0.5"],
         f"--crack-depth -0.5 mm is outside [0, {Q_MAX_MM:g}) mm: deeper cracks cut through the tooth"),
        (_simulate_args(crack_depth="3"),
         f"--crack-depth 3 mm is outside [0, {Q_MAX_MM:g}) mm: deeper cracks cut through the tooth"),
        (_simulate_args(torque="2e5"), "--torque 200000 N·m is outside [-100000, 100000] N·m"),
        (_simulate_args(speed="0"), "--speed 0 rpm is outside (0, 100000] rpm"),
        (_simulate_args(speed="inf"), "--speed inf rpm is outside (0, 100000] rpm"),
        (_simulate_args(duration="-1"), "--duration -1 s is outside (0, 10000] s"),
        (_simulate_args(duration="1e-5"),
         f"--duration 1e-05 s is outside [{1 / FS_HZ:g}, 10000] s: a shorter record holds no sample "
         f"at the output rate of {FS_HZ:g} Hz"),
        (_simulate_args(fs="0"), "--fs 0 Hz is outside (0, 1e+08] Hz"),
    ],
)
def test_a_flag_out_of_range_is_refused_in_its_own_name_and_unit(tmp_path, capsys, argv, expected):
    out = tmp_path / "out.parquet"
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"gearlib {argv[0]}: error: {expected}\n"
    assert list(tmp_path.iterdir()) == []


def test_a_crack_just_short_of_the_closed_form_limit_is_accepted(tmp_path, capsys):
    out = tmp_path / "k.parquet"
    assert main(["stiffness", "--crack-depth", f"{0.999 * Q_MAX_MM:.6f}", "--out", str(out)]) == 0
    assert out.is_file() and capsys.readouterr().err == ""


def test_a_bad_value_from_the_config_keeps_the_library_message(tmp_path, capsys):
    """Only a value the user gave by a flag is re-expressed; one from --config is named as the config names it
    (by its key path: load_config checks the file against the workflow's schema before any work)."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulation:\n  fs_hz: 0.0\n")
    out = tmp_path / "out.parquet"
    assert main([*_simulate_args(), "--config", str(cfg), "--out", str(out)]) == 2
    assert capsys.readouterr().err == ("gearlib simulate: error: simulation.fs_hz = 0.0 is outside the allowed "
                                       "range [1000, 1e+06]\n")
    assert not out.exists()


@pytest.mark.parametrize("command", [["stiffness", "--crack-depth", "0.5"], _simulate_args(), ["modes"]])
@pytest.mark.parametrize(
    ("overlay", "expected"),
    [
        ("stiffness:\n  quadrature_nodes: 1\n", "stiffness.quadrature_nodes = 1 is outside the allowed range [2, 200]"),
        ("grid:\n  speed_rpm: [10.0]\n", "grid.speed_rpm[0] = 10.0 is outside the allowed range [60, 30000]"),
        ("specimens:\n  count: 2.5\n", "specimens.count: 2.5 is not of type 'integer'"),
    ],
)
def test_the_command_line_refuses_a_config_the_workflow_refuses(tmp_path, capsys, command, overlay, expected):
    """A value the schema refuses, even in a section the command does not read (the grid, the specimens):
    exit status 2, the key and its bound named, nothing written."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text(overlay)
    out = tmp_path / "out.parquet"
    argv = [*command, "--config", str(cfg)] + (["--out", str(out)] if command[0] != "modes" else [])
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err == f"gearlib {command[0]}: error: {expected}\n" and captured.out == ""
    assert sorted(tmp_path.iterdir()) == [cfg]


def test_a_reader_that_leaves_early_gets_no_traceback():
    """`gearlib modes | head -0`: the pipe is closed before gearlib writes (its imports take far longer)."""
    proc = subprocess.Popen([sys.executable, "-m", "gearlib.cli", "modes", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait() == 1 and err == ""
