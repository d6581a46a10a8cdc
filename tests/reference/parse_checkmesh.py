#!/usr/bin/env python3
"""Parse an OpenFOAM (v1912) checkMesh log into JSON.  Standard library only.

Usage:
    parse_checkmesh.py LOG [-o OUT.json]

Writes the JSON to stdout (or OUT.json).  Numbers are parsed with float()/int():
checkMesh prints doubles with the case's writePrecision (17 for the golden
logs), so the JSON floats are the exact doubles checkMesh printed.

Schema (keys absent from the log are null / empty):
  openfoam        {build, arch, exec}
  mesh_stats      {points, internal_points, faces, internal_faces, cells,
                   faces_per_cell, boundary_patches, point_zones, face_zones,
                   cell_zones}
  cell_types      {hexahedra, prisms, wedges, pyramids, tet_wedges,
                   tetrahedra, polyhedra}
  polyhedra_breakdown   {"<nFaces>": nCells, ...}
  topology        {boundary_definition_ok, cell_to_face_addressing_ok,
                   point_usage_ok, upper_triangular_ordering_ok,
                   face_vertices_ok, regions, regions_ok}
  patches         [{name, faces, points, surface_topology}]
  face_zones      [{name, faces, points, surface_topology}]
  cell_zones      [{name, cells, points, volume, bounding_box}]
  geometry        {bounding_box, geometric_directions, solution_directions,
                   edges_aligned, boundary_openness, boundary_openness_ok,
                   max_cell_openness, max_aspect_ratio, min_face_area,
                   max_face_area, min_volume, max_volume, total_volume,
                   max_non_orthogonality, average_non_orthogonality,
                   severely_non_orthogonal_faces, non_orthogonality_errors,
                   face_pyramids_ok, max_skewness, highly_skew_faces,
                   coupled_point_match_average, ...}
  warnings        checkMesh lines that start with '*' or '***' (failed/
                  flagged checks), stripped
  failed_checks   number from 'Failed N mesh checks.' (0 when Mesh OK)
  mesh_ok         true iff the log contains the line 'Mesh OK.'
"""

import argparse
import json
import re
import sys

NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|nan)"
VEC = r"\(\s*(%s)\s+(%s)\s+(%s)\s*\)" % (NUM, NUM, NUM)


def num(s):
    """int if it looks like an integer, else float."""
    s = s.strip()
    if re.fullmatch(r"[-+]?\d+", s):
        return int(s)
    return float(s)


def vec(m, start=1):
    return [float(m.group(start)), float(m.group(start + 1)),
            float(m.group(start + 2))]


STAT_KEYS = {
    "points": "points",
    "internal points": "internal_points",
    "faces": "faces",
    "internal faces": "internal_faces",
    "cells": "cells",
    "faces per cell": "faces_per_cell",
    "boundary patches": "boundary_patches",
    "point zones": "point_zones",
    "face zones": "face_zones",
    "cell zones": "cell_zones",
}

CELL_TYPE_KEYS = {
    "hexahedra": "hexahedra",
    "prisms": "prisms",
    "wedges": "wedges",
    "pyramids": "pyramids",
    "tet wedges": "tet_wedges",
    "tetrahedra": "tetrahedra",
    "polyhedra": "polyhedra",
}


def parse(text):
    out = {
        "openfoam": {},
        "mesh_stats": {v: None for v in STAT_KEYS.values()},
        "cell_types": {v: None for v in CELL_TYPE_KEYS.values()},
        "polyhedra_breakdown": {},
        "topology": {},
        "patches": [],
        "face_zones": [],
        "cell_zones": [],
        "geometry": {},
        "warnings": [],
        "failed_checks": 0,
        "mesh_ok": False,
    }
    geo = out["geometry"]
    topo = out["topology"]
    section = None

    for raw in text.splitlines():
        line = raw.rstrip()
        s = line.strip()
        if not s:
            continue

        # ---- header
        m = re.match(r"^(Build|Arch|Exec)\s*:\s*(.*)$", line)
        if m:
            out["openfoam"][m.group(1).lower()] = m.group(2).strip().strip('"')
            continue

        # ---- section switches
        if s == "Mesh stats":
            section = "stats"
            continue
        if s.startswith("Overall number of cells of each type"):
            section = "types"
            continue
        if s.startswith("Breakdown of polyhedra by number of faces"):
            section = "polybreak"
            continue
        if s.startswith("Checking topology"):
            section = "topology"
            continue
        if s.startswith("Checking patch topology") or \
                s.startswith("Checking basic patch addressing"):
            section = "patches"
            continue
        if s.startswith("Checking faceZone topology") or \
                s.startswith("Checking basic faceZone addressing"):
            section = "faceZones"
            continue
        if s.startswith("Checking basic cellZone addressing"):
            section = "cellZones"
            continue
        if s.startswith("Checking geometry"):
            section = "geometry"
            continue

        if s == "Mesh OK.":
            out["mesh_ok"] = True
            continue
        m = re.match(r"^Failed (\d+) mesh checks\.", s)
        if m:
            out["failed_checks"] = int(m.group(1))
            continue
        if s.startswith("*"):
            out["warnings"].append(s)

        # ---- per-section parsing
        if section == "stats":
            m = re.match(r"^([a-z ]+):\s+(\S+)$", s)
            if m and m.group(1) in STAT_KEYS:
                out["mesh_stats"][STAT_KEYS[m.group(1)]] = num(m.group(2))
            continue

        if section in ("types", "polybreak"):
            m = re.match(r"^([a-z ]+):\s+(\d+)$", s)
            if m and m.group(1) in CELL_TYPE_KEYS:
                out["cell_types"][CELL_TYPE_KEYS[m.group(1)]] = int(m.group(2))
                continue
            if section == "polybreak":
                m = re.match(r"^(\d+)\s+(\d+)$", s)
                if m:
                    out["polyhedra_breakdown"][m.group(1)] = int(m.group(2))
            continue

        if section == "topology":
            for key, txt in (
                ("boundary_definition_ok", "Boundary definition"),
                ("cell_to_face_addressing_ok", "Cell to face addressing"),
                ("point_usage_ok", "Point usage"),
                ("upper_triangular_ordering_ok", "Upper triangular ordering"),
                ("face_vertices_ok", "Face vertices"),
            ):
                if s.startswith(txt):
                    topo[key] = s.endswith("OK.")
            m = re.search(r"Number of regions:\s+(\d+)", s)
            if m:
                topo["regions"] = int(m.group(1))
                topo["regions_ok"] = "(OK)" in s
            continue

        if section in ("patches", "faceZones"):
            # header lines (left- or right-aligned) and 'No faceZones found.'
            toks = s.split()
            if toks[:1] in (["Patch"], ["FaceZone"]) or \
                    toks[:2] in (["Patch", "Faces"], ["FaceZone", "Faces"]):
                continue
            if s.startswith("No faceZones"):
                continue
            m = re.match(r"^(\S+)\s+(\d+)\s+(\d+)\s*(.*)$", s)
            if m:
                entry = {
                    "name": m.group(1),
                    "faces": int(m.group(2)),
                    "points": int(m.group(3)),
                    "surface_topology": m.group(4).strip() or None,
                }
                key = "patches" if section == "patches" else "face_zones"
                out[key].append(entry)
            continue

        if section == "cellZones":
            if s.startswith("CellZone") or s.startswith("No cellZones"):
                continue
            m = re.match(r"^(\S+)\s+(\d+)\s+(\d+)\s+(%s)\s+%s\s+%s$"
                         % (NUM, VEC, VEC), s)
            if m:
                out["cell_zones"].append({
                    "name": m.group(1),
                    "cells": int(m.group(2)),
                    "points": int(m.group(3)),
                    "volume": float(m.group(4)),
                    "bounding_box": [vec(m, 5), vec(m, 8)],
                })
            continue

        if section == "geometry":
            m = re.search(r"Overall domain bounding box\s+%s\s+%s" % (VEC, VEC), s)
            if m:
                geo["bounding_box"] = [vec(m, 1), vec(m, 4)]
                continue
            m = re.search(r"Mesh has (\d+) geometric \(non-empty/wedge\) "
                          r"directions \((\d+) (\d+) (\d+)\)", s)
            if m:
                geo["n_geometric_directions"] = int(m.group(1))
                geo["geometric_directions"] = [int(m.group(i)) for i in (2, 3, 4)]
                continue
            m = re.search(r"Mesh has (\d+) solution \(non-empty\) "
                          r"directions \((\d+) (\d+) (\d+)\)", s)
            if m:
                geo["n_solution_directions"] = int(m.group(1))
                geo["solution_directions"] = [int(m.group(i)) for i in (2, 3, 4)]
                continue
            if "edges aligned with or perpendicular" in s:
                geo["edges_aligned"] = s.startswith("All edges")
                continue
            m = re.search(r"Number of edges not aligned.*?:\s*(\d+)", s)
            if m:
                geo["edges_aligned"] = False
                geo["edges_not_aligned"] = int(m.group(1))
                continue
            m = re.search(r"Boundary openness\s+%s\s*(.*)$" % VEC, s)
            if m:
                geo["boundary_openness"] = vec(m, 1)
                geo["boundary_openness_ok"] = m.group(4).strip().startswith("OK")
                continue
            m = re.search(r"Max cell openness = (%s)" % NUM, s)
            if m:
                geo["max_cell_openness"] = float(m.group(1))
                geo["cell_openness_ok"] = s.endswith("OK.")
                continue
            m = re.search(r"Max aspect ratio = (%s)" % NUM, s)
            if m:
                geo["max_aspect_ratio"] = float(m.group(1))
                geo["aspect_ratio_ok"] = s.endswith("OK.")
                continue
            m = re.search(r"Minimum face area = (%s)\. Maximum face area = (%s)\."
                          % (NUM, NUM), s)
            if m:
                geo["min_face_area"] = float(m.group(1))
                geo["max_face_area"] = float(m.group(2))
                geo["face_areas_ok"] = "Face area magnitudes OK" in s
                continue
            m = re.search(r"Min volume = (%s)\. Max volume = (%s)\.\s+"
                          r"Total volume = (%s)\." % (NUM, NUM, NUM), s)
            if m:
                geo["min_volume"] = float(m.group(1))
                geo["max_volume"] = float(m.group(2))
                geo["total_volume"] = float(m.group(3))
                geo["cell_volumes_ok"] = "Cell volumes OK" in s
                continue
            m = re.search(r"Mesh non-orthogonality Max: (%s) average: (%s)"
                          % (NUM, NUM), s)
            if m:
                geo["max_non_orthogonality"] = float(m.group(1))
                geo["average_non_orthogonality"] = float(m.group(2))
                continue
            m = re.search(r"Number of severely non-orthogonal \(> (%s) degrees\) "
                          r"faces: (\d+)" % NUM, s)
            if m:
                geo["non_orthogonality_threshold"] = float(m.group(1))
                geo["severely_non_orthogonal_faces"] = int(m.group(2))
                continue
            m = re.search(r"Number of non-orthogonality errors: (\d+)", s)
            if m:
                geo["non_orthogonality_errors"] = int(m.group(1))
                continue
            if s.startswith("Non-orthogonality check"):
                geo["non_orthogonality_ok"] = s.endswith("OK.")
                continue
            if s.startswith("Face pyramids OK"):
                geo["face_pyramids_ok"] = True
                continue
            m = re.search(r"Error in face pyramids: (\d+) faces", s)
            if m:
                geo["face_pyramids_ok"] = False
                geo["incorrectly_oriented_faces"] = int(m.group(1))
                continue
            m = re.search(r"Max skewness = (%s)(.*)$" % NUM, s)
            if m:
                geo["max_skewness"] = float(m.group(1))
                m2 = re.search(r"(\d+) highly skew faces", m.group(2))
                geo["highly_skew_faces"] = int(m2.group(1)) if m2 else 0
                geo["skewness_ok"] = m2 is None
                continue
            m = re.search(r"Coupled point location match \(average (%s)\)" % NUM, s)
            if m:
                geo["coupled_point_match_average"] = float(m.group(1))
                continue
            # -allGeometry extras
            m = re.search(r"Face tets OK", s)
            if m:
                geo["face_tets_ok"] = True
                continue
            m = re.search(r"Min/max edge length = (%s) (%s)" % (NUM, NUM), s)
            if m:
                geo["min_edge_length"] = float(m.group(1))
                geo["max_edge_length"] = float(m.group(2))
                continue
            m = re.search(r"Face flatness \(1 = flat, 0 = butterfly\) : "
                          r"min = (%s)\s+average = (%s)" % (NUM, NUM), s)
            if m:
                geo["min_face_flatness"] = float(m.group(1))
                geo["average_face_flatness"] = float(m.group(2))
                continue
            m = re.search(r"Cell determinant \(wellposedness\) : minimum: (%s) "
                          r"average: (%s)" % (NUM, NUM), s)
            if m:
                geo["min_cell_determinant"] = float(m.group(1))
                geo["average_cell_determinant"] = float(m.group(2))
                continue
            m = re.search(r"Face interpolation weight : minimum: (%s) "
                          r"average: (%s)" % (NUM, NUM), s)
            if m:
                geo["min_face_weight"] = float(m.group(1))
                geo["average_face_weight"] = float(m.group(2))
                continue
            m = re.search(r"Face volume ratio : minimum: (%s) average: (%s)"
                          % (NUM, NUM), s)
            if m:
                geo["min_volume_ratio"] = float(m.group(1))
                geo["average_volume_ratio"] = float(m.group(2))
                continue
            m = re.search(r"Concave cells \(using face planes\) found, "
                          r"number of cells: (\d+)", s)
            if m:
                geo["concave_cells_ok"] = False
                geo["concave_cells"] = int(m.group(1))
                continue
            if s.startswith("All angles in faces OK"):
                geo["face_angles_ok"] = True
                continue
            if s.startswith("All face flatness OK"):
                geo["face_flatness_ok"] = True
                continue
            m = re.search(r"Concave cells OK|Concave faces OK", s)
            if m:
                geo["concave_cells_ok" if "cells" in s else "concave_faces_ok"] = True
                continue
            continue

    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("-o", "--output")
    args = ap.parse_args(argv)
    with open(args.log, encoding="utf-8", errors="replace") as fh:
        data = parse(fh.read())
    text = json.dumps(data, indent=2) + "\n"
    if args.output:
        with open(args.output, "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
    if data["mesh_stats"]["cells"] is None:
        print("parse_checkmesh: no 'Mesh stats' found in %s" % args.log,
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
