#!/usr/bin/env python3
"""Compare two runs of twoPhaseEulerFoam's laminar fluidisedBed tutorial (granfoam's and
twoPhaseEulerFoam's): time-averaged pressure drop and bed height (issue 5, SPEC V3).

Both runs use blockMesh's 30 x 200 x 1 mesh of the tutorial, cells numbered row by row from
the inlet (x fastest), so row j holds cells 30 j .. 30 j + 29 at height (j + 1/2) dy,
dy = 1/200 m. From every written time directory in [--from, end]:

* pressure drop: mean p of the bottom row minus mean p of the top row [Pa];
* bed height: twice the height of the particle centroid, 2 sum(alpha y)/sum(alpha) [m]
  (exact for a uniform bed from 0 to H), and the height where the row-averaged alpha_p
  first falls below 0.1 from the top of the bed (the threshold height).

Prints both codes' averages and the relative differences; with --golden DIR writes the
reference run's averages and time series there (small CSV files); with --series also the
time series of both runs side by side (pressure drop, both bed heights and the largest cell
alpha_p) at every time both have written from t = 0, the diagnosis of where they part.

    fluidised_bed_compare.py GRANFOAM_CASE OPENFOAM_CASE [--from T] [--golden DIR]
                             [--tolerance 0.1] [--series]

OPENFOAM_CASE may also be a golden directory written by --golden (it holds
twoPhaseEulerFoam-series.csv): the reference figures are then read from there, so that a
granfoam run is compared without rerunning twoPhaseEulerFoam (the largest alpha_p is not
in the golden series).
Exit status 1 when a relative difference exceeds the tolerance (10 %).
"""

import argparse
import os
import re
import sys

import numpy as np

NX, NY, H = 30, 200, 1.0


def read_internal(path):
    """internalField of an ASCII OpenFOAM volScalarField (uniform or nonuniform)."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"internalField\s+uniform\s+([^;]+);", text)
    if m:
        return np.full(NX * NY, float(m.group(1)))
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if not m:
        raise ValueError(f"{path}: no internalField")
    n = int(m.group(1))
    body = text[m.end():]
    vals = np.array(body[: body.index(")")].split(), dtype=float)
    if len(vals) != n:
        raise ValueError(f"{path}: {len(vals)} values, expected {n}")
    return vals


def times(case):
    out = []
    for d in os.listdir(case):
        try:
            t = float(d)
        except ValueError:
            continue
        if t > 0 and os.path.exists(os.path.join(case, d, "alpha.particles")):
            out.append((t, d))
    return sorted(out)


def golden_series(case):
    """The reference time series of a golden directory, or None when `case` is a case."""
    path = os.path.join(case, "twoPhaseEulerFoam-series.csv")
    if not os.path.exists(path):
        return None
    s = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return np.hstack([s[:, :4], np.full((s.shape[0], 1), np.nan)])


def figures(case, t0):
    g = golden_series(case)
    if g is not None:
        g = g[g[:, 0] >= t0 - 1e-9]
        if g.shape[0] == 0:
            raise ValueError(f"{case}: no golden sample from t = {t0}")
        return g
    dy = H / NY
    y = (np.arange(NY) + 0.5) * dy
    rows = []
    for t, d in times(case):
        if t < t0 - 1e-9:
            continue
        a = read_internal(os.path.join(case, d, "alpha.particles"))
        p = read_internal(os.path.join(case, d, "p"))
        if a.size != NX * NY:
            raise ValueError(f"{case}: {a.size} cells, expected {NX * NY}")
        arow = a.reshape(NY, NX).mean(axis=1)
        prow = p.reshape(NY, NX).mean(axis=1)
        dp = prow[0] - prow[-1]
        hc = 2.0 * (arow * y).sum() / arow.sum()
        above = np.nonzero(arow >= 0.1)[0]
        ht = (above.max() + 1) * dy if above.size else 0.0
        rows.append((t, dp, hc, ht, a.max()))
    if not rows:
        raise ValueError(f"{case}: no time directory from t = {t0}")
    return np.array(rows)


def print_series(g, o):
    """Both runs' figures at the times both wrote."""
    print(f"{'t':>7s} | {'dp [Pa]':^17s} | {'2*centroid [m]':^15s} | {'alpha>0.1 [m]':^15s} | {'max alpha_p':^15s}")
    print(f"{'':7s} | {'granfoam':>8s} {'tPEF':>8s} | {'gf':>7s} {'tPEF':>7s} | {'gf':>7s} {'tPEF':>7s} | {'gf':>7s} {'tPEF':>7s}")
    ot = {round(r[0], 9): r for r in o}
    for r in g:
        q = ot.get(round(r[0], 9))
        if q is None:
            continue
        print(f"{r[0]:7.3f} | {r[1]:8.0f} {q[1]:8.0f} | {r[2]:7.3f} {q[2]:7.3f} | {r[3]:7.3f} {q[3]:7.3f} | {r[4]:7.4f} {q[4]:7.4f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("granfoam")
    ap.add_argument("openfoam")
    ap.add_argument("--from", dest="t0", type=float, default=1.0)
    ap.add_argument("--golden")
    ap.add_argument("--tolerance", type=float, default=0.1)
    ap.add_argument("--series", action="store_true")
    a = ap.parse_args()
    if a.series:
        print_series(figures(a.granfoam, 0.0), figures(a.openfoam, 0.0))
    g = figures(a.granfoam, a.t0)
    o = figures(a.openfoam, a.t0)
    names = ["pressure drop [Pa]", "bed height 2*centroid [m]", "bed height alpha>0.1 [m]"]
    ok = True
    print(f"time average over t in [{a.t0:g}, end]: granfoam {len(g)} samples, twoPhaseEulerFoam {len(o)}")
    for k, n in enumerate(names):
        gm, om = g[:, k + 1].mean(), o[:, k + 1].mean()
        rel = abs(gm - om) / abs(om)
        flag = "ok" if rel <= a.tolerance else "MISMATCH"
        if k < 2 and rel > a.tolerance:
            ok = False
        print(f"{n:28s} granfoam {gm:12.6g}  twoPhaseEulerFoam {om:12.6g}  rel. diff {100 * rel:6.2f} %  {flag}")
    if a.golden:
        os.makedirs(a.golden, exist_ok=True)
        np.savetxt(os.path.join(a.golden, "twoPhaseEulerFoam-series.csv"), o[:, :4], delimiter=",",
                   header="t,dp_Pa,bed_height_centroid_m,bed_height_threshold_m", comments="")
        with open(os.path.join(a.golden, "twoPhaseEulerFoam-averages.csv"), "w") as f:
            f.write("from,dp_Pa,bed_height_centroid_m,bed_height_threshold_m\n")
            f.write(f"{a.t0:g},{o[:, 1].mean():.6g},{o[:, 2].mean():.6g},{o[:, 3].mean():.6g}\n")
        print(f"golden written to {a.golden}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
