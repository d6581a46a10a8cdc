#!/usr/bin/env python3
"""Independent (stdlib-only) re-implementation of OpenFOAM v1912's face/cell
geometry and of checkMesh's volume, non-orthogonality and skewness figures,
checked against the golden files.  It is the executable form of the notes in
README.md ('Notes for granfoam'); granfoam's Rust code should agree with it.

Usage:
    verify_geometry.py CASE_DIR_WITH_polyMesh GOLDEN_DIR
e.g.
    verify_geometry.py tests/reference/golden/distorted3d tests/reference/golden/distorted3d
    verify_geometry.py tests/reference/out/drumOgrid/ascii/constant tests/reference/golden/drumOgrid

Reads ASCII (optionally .gz) polyMesh files only.  Exits 1 on mismatch.
"""

import gzip
import json
import math
import os
import re
import sys


def read_foam(path):
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        path += ".gz"
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as fh:
        text = fh.read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"FoamFile\s*\{.*?\}", "", text, count=1, flags=re.S)
    return text


def list_body(text):
    """Return the text between the outermost '(' ... ')' of the first list."""
    m = re.search(r"(\d+)\s*\(", text)
    start = m.end()
    depth, i = 1, start
    while depth:
        ch = text[i]
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        i += 1
    return int(m.group(1)), text[start:i - 1]


def read_points(d):
    n, body = list_body(read_foam(os.path.join(d, "points")))
    vals = [float(x) for x in re.findall(r"[^\s()]+", body)]
    pts = [tuple(vals[3 * i:3 * i + 3]) for i in range(n)]
    assert len(pts) == n
    return pts


def read_faces(d):
    n, body = list_body(read_foam(os.path.join(d, "faces")))
    faces = [[int(x) for x in grp.split()] for grp in re.findall(r"\d+\s*\(([^)]*)\)", body)]
    assert len(faces) == n
    return faces


def read_labels(d, name):
    n, body = list_body(read_foam(os.path.join(d, name)))
    lab = [int(x) for x in body.split()]
    assert len(lab) == n
    return lab


def read_boundary(d):
    text = read_foam(os.path.join(d, "boundary"))
    patches = []
    for m in re.finditer(r"(\w+)\s*\{([^}]*)\}", text):
        body = m.group(2)
        typ = re.search(r"\btype\s+(\w+);", body).group(1)
        start = int(re.search(r"startFace\s+(\d+);", body).group(1))
        nf = int(re.search(r"nFaces\s+(\d+);", body).group(1))
        patches.append((m.group(1), typ, start, nf))
    return patches


def read_internal_field(path):
    text = read_foam(path)
    i = text.index("internalField")
    n, body = list_body(text[i:])
    vals = [float(x) for x in re.findall(r"[^\s()]+", body)]
    return n, vals


# --- vector helpers --------------------------------------------------------
def add(a, b): return (a[0] + b[0], a[1] + b[1], a[2] + b[2])
def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def mul(s, a): return (s * a[0], s * a[1], s * a[2])
def div(a, s): return (a[0] / s, a[1] / s, a[2] / s)   # vector/scalar
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])
def mag(a): return math.sqrt(dot(a, a))


ROOTVSMALL = 1.0e-150
VSMALL = 1.0e-300


def face_centres_areas(pts, faces):
    """primitiveMeshFaceCentresAndAreas (v1912): triangles directly; other
    faces: fan of triangles around the vertex average, centre = area-
    magnitude-weighted triangle centroids, area vector = sum of triangle
    area vectors."""
    ctrs, areas = [], []
    for f in faces:
        n = len(f)
        if n == 3:
            p0, p1, p2 = (pts[i] for i in f)
            ctrs.append(mul(1.0 / 3.0, add(add(p0, p1), p2)))
            areas.append(mul(0.5, cross(sub(p1, p0), sub(p2, p0))))
            continue
        fc = pts[f[0]]
        for i in f[1:]:
            fc = add(fc, pts[i])
        fc = (fc[0] / n, fc[1] / n, fc[2] / n)          # fCentre /= nPoints
        sumN = (0.0, 0.0, 0.0)
        sumA = 0.0
        sumAc = (0.0, 0.0, 0.0)
        for k in range(n):
            p = pts[f[k]]
            q = pts[f[(k + 1) % n]]
            c = add(add(p, q), fc)
            nv = cross(sub(q, p), sub(fc, p))
            a = mag(nv)
            sumN = add(sumN, nv)
            sumA += a
            sumAc = add(sumAc, mul(a, c))
        if sumA < ROOTVSMALL:
            ctrs.append(fc)
            areas.append((0.0, 0.0, 0.0))
        else:
            t = mul(1.0 / 3.0, sumAc)                      # (1/3)*sumAc/sumA
            ctrs.append((t[0] / sumA, t[1] / sumA, t[2] / sumA))
            areas.append(mul(0.5, sumN))
    return ctrs, areas


def cell_centres_vols(nCells, own, nei, fC, fA):
    """primitiveMeshCellCentresAndVols (v1912): estimate = mean of the cell's
    face centres; sum face pyramids (apex at the estimate)."""
    cEst = [(0.0, 0.0, 0.0)] * nCells
    nf = [0] * nCells
    for f, c in enumerate(own):
        cEst[c] = add(cEst[c], fC[f]); nf[c] += 1
    for f, c in enumerate(nei):
        cEst[c] = add(cEst[c], fC[f]); nf[c] += 1
    cEst = [(e[0] / k, e[1] / k, e[2] / k) for e, k in zip(cEst, nf)]
    cc = [(0.0, 0.0, 0.0)] * nCells
    vol = [0.0] * nCells
    for f, c in enumerate(own):
        pv = dot(fA[f], sub(fC[f], cEst[c]))
        pc = add(mul(0.75, fC[f]), mul(0.25, cEst[c]))
        cc[c] = add(cc[c], mul(pv, pc)); vol[c] += pv
    for f, c in enumerate(nei):
        pv = dot(fA[f], sub(cEst[c], fC[f]))
        pc = add(mul(0.75, fC[f]), mul(0.25, cEst[c]))
        cc[c] = add(cc[c], mul(pv, pc)); vol[c] += pv
    for c in range(nCells):
        if abs(vol[c]) > VSMALL:
            v = vol[c]
            cc[c] = (cc[c][0] / v, cc[c][1] / v, cc[c][2] / v)
        else:
            cc[c] = cEst[c]
    return cc, [v * (1.0 / 3.0) for v in vol]


def skew_internal(pts, f, fc, fa, cO, cN):
    Cpf = sub(fc, cO)
    d = sub(cN, cO)
    sv = sub(Cpf, mul(dot(fa, Cpf) / (dot(fa, d) + ROOTVSMALL), d))
    svHat = div(sv, mag(sv) + ROOTVSMALL)
    fd = 0.2 * mag(d) + ROOTVSMALL
    for i in f:
        fd = max(fd, abs(dot(svHat, sub(pts[i], fc))))
    return mag(sv) / fd


def skew_boundary(pts, f, fc, fa, cO):
    Cpf = sub(fc, cO)
    nrm = div(fa, mag(fa) + ROOTVSMALL)
    d = mul(dot(nrm, Cpf), nrm)
    sv = sub(Cpf, mul(dot(fa, Cpf) / (dot(fa, d) + ROOTVSMALL), d))
    svHat = div(sv, mag(sv) + ROOTVSMALL)
    fd = 0.4 * mag(d) + ROOTVSMALL
    for i in f:
        fd = max(fd, abs(dot(svHat, sub(pts[i], fc))))
    return mag(sv) / fd


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 64
    mesh_dir = argv[1]
    if os.path.isdir(os.path.join(mesh_dir, "polyMesh")):
        mesh_dir = os.path.join(mesh_dir, "polyMesh")
    gold = argv[2]
    pts = read_points(mesh_dir)
    faces = read_faces(mesh_dir)
    own = read_labels(mesh_dir, "owner")
    nei = read_labels(mesh_dir, "neighbour")
    patches = read_boundary(mesh_dir)
    nCells = max(own) + 1
    nInt = len(nei)

    fC, fA = face_centres_areas(pts, faces)
    cc, vol = cell_centres_vols(nCells, own, nei, fC, fA)

    # non-orthogonality: internal faces only (no coupled patches here)
    minDDotS, sumDDotS = 1e300, 0.0
    for f in range(nInt):
        d = sub(cc[nei[f]], cc[own[f]])
        s = fA[f]
        o = dot(d, s) / (mag(d) * mag(s) + ROOTVSMALL)
        minDDotS = min(minDDotS, o)
        sumDDotS += o
    # radToDeg(acos(clamped)) with radToDeg(x) = x*180/pi, in that order
    deg = lambda c: math.acos(min(1.0, max(-1.0, c))) * 180.0 / math.pi
    maxNonOrth = deg(minDDotS) if nInt else 0.0
    avgNonOrth = deg(sumDDotS / nInt) if nInt else 0.0

    # skewness: internal faces + every boundary face of non-coupled patches
    skews = [skew_internal(pts, faces[f], fC[f], fA[f], cc[own[f]], cc[nei[f]])
             for f in range(nInt)]
    coupled = {"cyclic", "processor", "cyclicAMI", "cyclicACMI", "processorCyclic"}
    for name, typ, start, nf in patches:
        if typ in coupled:
            raise SystemExit("coupled patches not handled by this script")
        for f in range(start, start + nf):
            skews.append(skew_boundary(pts, faces[f], fC[f], fA[f], cc[own[f]]))
    maxSkew = max(skews)
    iMax = skews.index(maxSkew)
    print("  max skewness at face %d (%s)" % (iMax, "internal" if iMax < nInt else "boundary"))

    # compare
    nV, V = read_internal_field(os.path.join(gold, "V"))
    nC, Cflat = read_internal_field(os.path.join(gold, "C"))
    C = [tuple(Cflat[3 * i:3 * i + 3]) for i in range(nC)]
    g = json.load(open(os.path.join(gold, "checkmesh.json")))["geometry"]

    ok = True
    def report(what, ours, theirs, tol):
        nonlocal ok
        err = abs(ours - theirs) / max(abs(theirs), 1e-300) if theirs else abs(ours)
        # values at round-off level (e.g. skewness 1e-14 of a cartesian
        # mesh) only need to agree absolutely
        flag = "ok" if err <= tol or abs(ours - theirs) < 1e-12 else "MISMATCH"
        if flag != "ok":
            ok = False
        print("  %-26s ours=%.17g openfoam=%.17g relerr=%.2e %s" % (what, ours, theirs, err, flag))

    assert nV == nCells == nC
    exactV = sum(1 for a, b in zip(vol, V) if a == b)
    maxRelV = max(abs(a - b) / abs(b) for a, b in zip(vol, V))
    maxRelC = max(mag(sub(a, b)) / max(mag(b), 1e-300) for a, b in zip(cc, C))
    print("%s: %d cells, %d faces" % (gold, nCells, len(faces)))
    print("  V bit-identical: %d/%d, max rel err %.2e" % (exactV, nCells, maxRelV))
    print("  C max rel err %.2e" % maxRelC)
    if maxRelV > 1e-12 or maxRelC > 1e-12:
        ok = False
        print("  MISMATCH in V or C")
    total = 0.0
    for v in vol:               # gSum: plain running sum in cell order
        total += v
    report("total volume", total, g["total_volume"], 1e-12)
    report("min volume", min(vol), g["min_volume"], 1e-12)
    report("max volume", max(vol), g["max_volume"], 1e-12)
    report("max non-orthogonality", maxNonOrth, g["max_non_orthogonality"], 1e-9)
    report("avg non-orthogonality", avgNonOrth, g["average_non_orthogonality"], 1e-9)
    report("max skewness", maxSkew, g["max_skewness"], 1e-9)
    magA = [mag(a) for a in fA]
    report("min face area", min(magA), g["min_face_area"], 1e-12)
    report("max face area", max(magA), g["max_face_area"], 1e-12)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
