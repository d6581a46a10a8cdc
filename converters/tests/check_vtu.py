#!/usr/bin/env python3
"""Check .vtu files with independent readers (VTK's own reader, meshio).

    check_vtu.py FILE.vtu [FILE.vtu ...]
        prints one JSON object per file: number of points and cells, cell types,
        total and minimum cell volume (3D cells) and total area (2D cells), as read
        by VTK's vtkXMLUnstructuredGridReader (volumes from vtkCellSizeFilter) when
        the `vtk` package is installed, else by meshio (volumes computed here).
        Both readers' results are under "readers".

    check_vtu.py --manifest DIR/manifest.json
        checks every sample listed (as written by granfoam's ignored test
        `write_validation_samples`) against its expected counts and volume/area;
        prints a summary, exits 1 on any mismatch.

Exit status 2 when no reader could read a file.

Volumes are signed: a cell whose vertex order is wrong for its VTK type comes out
negative (vtkCellSizeFilter) or wrong (the face-table computation used with meshio).
"""

import argparse
import json
import math
import os
import sys

import numpy as np

VTK_NAMES = {
    0: "empty",
    1: "vertex",
    3: "line",
    5: "triangle",
    7: "polygon",
    9: "quad",
    10: "tetra",
    12: "hexahedron",
    13: "wedge",
    14: "pyramid",
    42: "polyhedron",
}

# VTK 9 face tables, each face outward for a positive cell.
FACES = {
    "tetra": [[0, 1, 3], [1, 2, 3], [2, 0, 3], [0, 2, 1]],
    "pyramid": [[0, 3, 2, 1], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
    "wedge": [[0, 2, 1], [3, 4, 5], [0, 1, 4, 3], [1, 2, 5, 4], [2, 0, 3, 5]],
    "hexahedron": [
        [0, 4, 7, 3],
        [1, 2, 6, 5],
        [0, 1, 5, 4],
        [3, 7, 6, 2],
        [0, 3, 2, 1],
        [4, 5, 6, 7],
    ],
}
SURFACE = {"triangle", "quad", "polygon"}


def _faces_volume(points, faces):
    """Signed volume enclosed by `faces` (lists of point ids, outward), each face
    fanned around its centroid."""
    vol = 0.0
    for f in faces:
        q = points[np.asarray(f)]
        c = q.mean(axis=0)
        nxt = np.roll(q, -1, axis=0)
        vol += float(np.einsum("j,ij->", c, np.cross(q, nxt))) / 6.0
    return vol


def _polygon_area(points, ids):
    q = points[np.asarray(ids)]
    a = np.cross(q, np.roll(q, -1, axis=0)).sum(axis=0)
    return float(np.linalg.norm(a)) / 2.0


def _summary(n_points, types, volumes, areas):
    counts = {}
    for t in types:
        counts[t] = counts.get(t, 0) + 1
    out = {
        "n_points": int(n_points),
        "n_cells": len(types),
        "cell_types": dict(sorted(counts.items())),
        "total_volume": float(sum(volumes)) if volumes else 0.0,
        "min_cell_volume": float(min(volumes)) if volumes else None,
        "total_area": float(sum(areas)) if areas else 0.0,
    }
    return out


def read_with_vtk(path):
    """Summary as VTK reads the file, or None when the vtk package is missing."""
    try:
        from vtkmodules.vtkCommonCore import vtkCommand
        from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    except ImportError:
        return None
    errors = []
    reader = vtkXMLUnstructuredGridReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda obj, ev: errors.append(ev))
    # Error text goes to VTK's output window; catch it through the observer above
    # and a quiet global window.
    try:
        from vtkmodules.vtkCommonCore import vtkObject

        vtkObject.GlobalWarningDisplayOff()
    except ImportError:
        pass
    reader.SetFileName(path)
    reader.Update()
    if errors or reader.GetErrorCode() != 0:
        raise RuntimeError(f"vtkXMLUnstructuredGridReader failed on {path}")
    grid = reader.GetOutput()
    n = grid.GetNumberOfCells()
    if n == 0 and grid.GetNumberOfPoints() == 0 and os.path.getsize(path) > 0:
        # An unreadable file gives an empty grid; make sure the file says so too.
        with open(path, "rb") as f:
            head = f.read(4096)
        if b'NumberOfCells="0"' not in head:
            raise RuntimeError(f"VTK read no cells from {path}")
    size = vtkCellSizeFilter()
    size.SetInputData(grid)
    size.ComputeVertexCountOff()
    size.ComputeLengthOff()
    size.ComputeAreaOn()
    size.ComputeVolumeOn()
    size.Update()
    cd = size.GetOutput().GetCellData()
    vol_arr, area_arr = cd.GetArray("Volume"), cd.GetArray("Area")
    from vtkmodules.util.numpy_support import vtk_to_numpy

    if n == 0:
        codes = np.zeros(0, dtype=np.uint8)
    else:
        try:  # VTK >= 9.6; older versions' GetCellTypes takes an argument
            codes = vtk_to_numpy(grid.GetCellTypes())
        except TypeError:
            codes = vtk_to_numpy(grid.GetCellTypesArray())
    vol = vtk_to_numpy(vol_arr) if n else np.zeros(0)
    area = vtk_to_numpy(area_arr) if n else np.zeros(0)
    types = [VTK_NAMES.get(int(c), str(int(c))) for c in codes]
    surface = np.isin(codes, [5, 7, 9])
    solid = np.isin(codes, [10, 12, 13, 14, 42])
    volumes = vol[solid].tolist()
    areas = area[surface].tolist()
    out = _summary(grid.GetNumberOfPoints(), types, volumes, areas)
    out["cell_arrays"] = sorted(
        grid.GetCellData().GetArrayName(k) for k in range(grid.GetCellData().GetNumberOfArrays())
    )
    return out


def read_with_meshio(path):
    """Summary as meshio reads the file (volumes computed from VTK's face tables)."""
    import meshio

    cell_data_dropped = False
    try:
        mesh = meshio.read(path)
    except ValueError as e:
        # meshio 5 mis-groups cell data when polyhedra have different point counts;
        # read the geometry alone from a copy without <CellData>.
        if "Incompatible cell data" not in str(e):
            raise
        import re
        import tempfile

        with open(path, "rb") as f:
            text = f.read()
        text = re.sub(rb"<CellData.*?</CellData>", b"", text, flags=re.S)
        with tempfile.NamedTemporaryFile(suffix=".vtu") as tmp:
            tmp.write(text)
            tmp.flush()
            mesh = meshio.read(tmp.name)
        cell_data_dropped = True
    pts = np.asarray(mesh.points, dtype=float)
    types, volumes, areas = [], [], []
    for block in mesh.cells:
        t = block.type
        if t.startswith("polyhedron"):
            for cell in block.data:
                types.append("polyhedron")
                volumes.append(_faces_volume(pts, cell))
            continue
        if isinstance(block.data, list):  # polygons of varying size
            for cell in block.data:
                types.append(t)
                if t in SURFACE:
                    areas.append(_polygon_area(pts, cell))
            continue
        cells = np.asarray(block.data)
        if t == "wedge":
            # meshio reorders VTK wedges to gmsh's order ([0,2,1,3,5,4]); undo it.
            cells = cells[:, [0, 2, 1, 3, 5, 4]]
        types.extend([t] * len(cells))
        if t in FACES:
            vol = np.zeros(len(cells))
            for f in FACES[t]:
                q = pts[cells[:, f]]  # (n, face points, 3)
                c = q.mean(axis=1)
                a = np.cross(q, np.roll(q, -1, axis=1)).sum(axis=1)
                vol += np.einsum("ij,ij->i", c, a) / 6.0
            volumes.extend(vol.tolist())
        elif t in SURFACE:
            q = pts[cells]
            a = np.cross(q, np.roll(q, -1, axis=1)).sum(axis=1)
            areas.extend((np.linalg.norm(a, axis=1) / 2.0).tolist())
    out = _summary(len(pts), types, volumes, areas)
    out["cell_arrays"] = sorted(mesh.cell_data.keys())
    if cell_data_dropped:
        out["cell_data_dropped"] = True
    return out


def check_file(path):
    readers = {}
    for name, fn in (("vtk", read_with_vtk), ("meshio", read_with_meshio)):
        try:
            r = fn(path)
        except ImportError as e:
            r = {"error": f"not installed: {e}"}
        except Exception as e:  # noqa: BLE001 - report any reader failure
            r = {"error": f"{type(e).__name__}: {e}"}
        if r is not None:
            readers[name] = r
    main = next((readers[k] for k in ("vtk", "meshio") if k in readers and "error" not in readers[k]), None)
    result = {"file": path}
    if main is not None:
        result["reader"] = "vtk" if main is readers.get("vtk") else "meshio"
        result.update({k: v for k, v in main.items()})
    result["readers"] = readers
    return result


def _close(a, b, tol):
    return abs(a - b) <= tol * max(abs(b), 1e-300)


def check_manifest(path):
    with open(path) as f:
        manifest = json.load(f)
    base = os.path.dirname(os.path.abspath(path))
    failures, skipped = [], []
    for s in manifest["samples"]:
        res = check_file(os.path.join(base, s["file"]))
        tol = s.get("rel_tol", 1e-9)
        problems = []
        readers = res["readers"]
        limitation = False
        for name, r in readers.items():
            if "error" in r:
                mixed = "polyhedron" in s["cell_types"] and len(s["cell_types"]) > 1
                if name == "meshio" and mixed and "Cannot handle combinations" in r["error"]:
                    limitation = True  # meshio cannot mix polyhedra with other cells
                    continue
                problems.append(f"{name}: {r['error']}")
                continue
            if r["n_cells"] != s["n_cells"]:
                problems.append(f"{name}: {r['n_cells']} cells, expected {s['n_cells']}")
            if r["cell_types"] != dict(sorted(s["cell_types"].items())):
                problems.append(f"{name}: types {r['cell_types']}, expected {s['cell_types']}")
            if "n_points" in s and r["n_points"] != s["n_points"]:
                problems.append(f"{name}: {r['n_points']} points, expected {s['n_points']}")
            if s["kind"] == "volume":
                if not _close(r["total_volume"], s["total_volume"], tol):
                    problems.append(f"{name}: volume {r['total_volume']!r}, expected {s['total_volume']!r}")
                if r["min_cell_volume"] is None or r["min_cell_volume"] <= 0:
                    problems.append(f"{name}: min cell volume {r['min_cell_volume']!r}")
            else:
                if not _close(r["total_area"], s["total_area"], tol):
                    problems.append(f"{name}: area {r['total_area']!r}, expected {s['total_area']!r}")
        skip = "reader" not in res and limitation and not problems and "vtk" not in readers
        if "reader" not in res and not skip:
            problems.append("no reader could read it")
        line = {
            "file": s["file"],
            "ok": not problems,
            "n_cells": res.get("n_cells"),
            "volume": {k: r.get("total_volume") for k, r in readers.items() if "error" not in r},
            "area": {k: r.get("total_area") for k, r in readers.items() if "error" not in r},
            "expected": s.get("total_volume", s.get("total_area")),
            "readers": {k: ("error" if "error" in r else "ok") for k, r in readers.items()},
        }
        if problems:
            line["problems"] = problems
            failures.append(s["file"])
        elif skip:
            line["skipped"] = "only meshio is installed, and it cannot read polyhedra mixed with other cells"
            skipped.append(s["file"])
        print(json.dumps(line))
    pvd = manifest.get("pvd")
    if pvd:
        import xml.etree.ElementTree as ET

        root = ET.parse(os.path.join(base, pvd)).getroot()
        sets = root.findall("./Collection/DataSet")
        missing = [d.get("file") for d in sets if not os.path.exists(os.path.join(base, d.get("file")))]
        ok = root.get("type") == "Collection" and len(sets) > 0 and not missing
        print(json.dumps({"file": pvd, "ok": ok, "datasets": len(sets), "missing": missing}))
        if not ok:
            failures.append(pvd)
    n = len(manifest["samples"]) + (1 if pvd else 0)
    print(f"{n - len(failures) - len(skipped)} passed, {len(failures)} failed, {len(skipped)} skipped")
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="*", help=".vtu files to summarise")
    ap.add_argument("--manifest", help="check the samples listed in this manifest.json")
    args = ap.parse_args()
    if args.manifest:
        sys.exit(check_manifest(args.manifest))
    if not args.files:
        ap.error("give .vtu files or --manifest")
    status = 0
    for p in args.files:
        res = check_file(p)
        if "reader" not in res:
            status = 2
        print(json.dumps(res))
    sys.exit(status)


if __name__ == "__main__":
    main()
