"""drum_md2_report.py on the MD2 drum as prepared (foam-cases/drum-md2/prepare.sh, t = 0):
a horizontal free surface at the chord of the 35 % fill, no tilt, no flow."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

import granfoam_convert as gc

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "converters" / "drum_md2_report.py"


def test_md2_at_rest(tmp_path):
    try:
        exe = gc.find_granfoam()
    except gc.ConvertError as e:
        pytest.skip(f"granfoam binary not found: {e}")
    case = tmp_path / "md2"
    env = dict(os.environ, GRANFOAM=str(exe))
    r = subprocess.run([str(REPO / "foam-cases" / "drum-md2" / "prepare.sh"), str(case)], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, str(SCRIPT), str(case), "--time", "0", "--granfoam", str(exe)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "tilt" in r.stdout
    with open(case / "md2-report" / "figures.csv") as f:
        row = next(csv.DictReader(f))
    assert abs(float(row["tilt_deg"])) < 1.0, row
    assert abs(float(row["tilt_central_deg"])) < 1.0, row
    # the chord of the 35 % fill is at y = -0.028546 m (cells, so within a cell size)
    assert abs(float(row["surface_a_m"]) + 0.028546) < 3e-3, row
    assert row["active_depth_m"] == "", row
    assert float(row["surface_speed_max_m_s"]) == 0.0, row
