"""converters/fluidised_bed_compare.py: the figures of a synthetic 30 x 200 bed, and the
comparison against a golden directory (the committed twoPhaseEulerFoam series)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

import fluidised_bed_compare as fbc

CONVERTERS = Path(__file__).resolve().parent.parent
GOLDEN = CONVERTERS.parent / "tests" / "reference" / "golden" / "fluidised-bed"


def write_field(path: Path, values: np.ndarray) -> None:
    body = "\n".join(f"{v:.12g}" for v in values)
    path.write_text(
        "FoamFile { version 2.0; format ascii; class volScalarField; object x; }\n"
        f"dimensions [0 0 0 0 0 0 0];\ninternalField nonuniform List<scalar>\n{values.size}\n(\n"
        f"{body}\n);\nboundaryField {{}}\n"
    )


def synthetic_case(root: Path, height: float, dp: float, times=(1.0, 1.5, 2.0)) -> Path:
    """A uniform bed alpha = 0.55 up to `height` and a linear pressure with drop `dp`."""
    case = root / f"bed-{height}"
    y = (np.arange(fbc.NY) + 0.5) / fbc.NY
    alpha = np.repeat(np.where(y < height, 0.55, 0.0), fbc.NX)
    # the bottom row's mean minus the top row's mean is dp
    p = np.repeat(1e5 + dp * (y[-1] - y) / (y[-1] - y[0]), fbc.NX)
    for t in times:
        d = case / f"{t:g}"
        d.mkdir(parents=True)
        write_field(d / "alpha.particles", alpha)
        write_field(d / "p", p)
    return case


def test_figures_of_a_uniform_bed(tmp_path):
    case = synthetic_case(tmp_path, 0.5, 6000.0)
    f = fbc.figures(str(case), 1.0)
    assert f.shape == (3, 5)
    assert np.allclose(f[:, 1], 6000.0, rtol=1e-12)
    # 2 x centroid of a uniform bed of 100 rows, and the threshold height
    assert np.allclose(f[:, 2], 0.5, rtol=1e-12)
    assert np.allclose(f[:, 3], 0.5, rtol=1e-12)
    assert np.allclose(f[:, 4], 0.55)
    # samples before --from are left out
    assert fbc.figures(str(case), 1.2).shape[0] == 2


def test_golden_directory_as_reference(tmp_path):
    ref = fbc.figures(str(GOLDEN), 1.0)
    want = np.loadtxt(GOLDEN / "twoPhaseEulerFoam-averages.csv", delimiter=",", skiprows=1)
    assert abs(ref[:, 1].mean() - want[1]) / want[1] < 1e-5
    assert abs(ref[:, 2].mean() - want[2]) / want[2] < 1e-5
    script = CONVERTERS / "fluidised_bed_compare.py"
    # a bed matching the golden averages passes, one 20 % lighter fails
    near = synthetic_case(tmp_path, round(want[2] * fbc.NY) / fbc.NY, want[1])
    ok = subprocess.run([sys.executable, script, near, GOLDEN], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    light = synthetic_case(tmp_path, round(want[2] * fbc.NY) / fbc.NY + 0.0001, 0.8 * want[1])
    bad = subprocess.run([sys.executable, script, light, GOLDEN], capture_output=True, text=True)
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert "MISMATCH" in bad.stdout
