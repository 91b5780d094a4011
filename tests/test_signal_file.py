"""The signal file of one simulation: its metadata and units, determinism, and the CLI that writes it."""

import pandas as pd
import pytest

from gearlib.cli import main
from gearlib.core.io import read_metadata, read_units
from gearlib.core.parameters import load_config
from gearlib.dynamics.signal_file import write_simulation

CONFIG = load_config()
SPEED = 1000.0  # rpm


def test_write_simulation_metadata_units_and_determinism(tmp_path):
    cfg = tmp_path / "short.yaml"
    cfg.write_text("simulation:\n  transient_s: 0.01\n")
    a = write_simulation(tmp_path / "a.parquet", 0.7e-3, 40.0, SPEED, 0.02, config_path=cfg, progress=False)
    b = write_simulation(tmp_path / "b.parquet", 0.7e-3, 40.0, SPEED, 0.02, config_path=cfg, progress=False)
    assert a.read_bytes() == b.read_bytes()
    meta = read_metadata(a)
    for key in ("crack_depth_m", "input_torque_Nm", "load_torque_Nm", "speed_rpm", "fs_hz", "teeth_pinion",
                "teeth_gear", "transient_s", "duration_s", "dt_s", "config", "gearlib_version"):
        assert key in meta
    assert meta["load_torque_Nm"] == pytest.approx(100.0) and meta["transient_s"] == 0.01
    assert meta["config"]["simulation"]["transient_s"] == 0.01
    units = read_units(a)
    assert units["time_s"] == "s" and units["acc_y1"] == "m/s^2" and units["dte"] == "m"
    assert units["mesh_force"] == "N"
    df = pd.read_parquet(a)
    assert len(df) == round(0.02 * CONFIG["simulation"]["fs_hz"])


def test_cli_simulate_writes_the_file_and_refuses_bad_input(tmp_path, capsys):
    out = tmp_path / "sig.parquet"
    cfg = tmp_path / "short.yaml"
    cfg.write_text("simulation:\n  transient_s: 0.0\n")
    assert main(["simulate", "--crack-depth", "0", "--torque", "40", "--speed", "1000", "--duration", "0.005",
                 "--fs", "10000", "--config", str(cfg), "--out", str(out), "--quiet"]) == 0
    assert len(pd.read_parquet(out)) == 50
    bad = tmp_path / "bad.parquet"
    assert main(["simulate", "--crack-depth", "0", "--torque", "40", "--speed", "-5", "--duration", "0.005",
                 "--out", str(bad), "--quiet"]) == 2
    assert "--speed -5 rpm is outside" in capsys.readouterr().err and not bad.exists()
    assert list(tmp_path.glob(".*tmp")) == []
