#!/usr/bin/env python3
"""Mesh converters between meshio formats and granfoam / OpenFOAM cases.

    granfoam_convert.py to-cells  INPUT -o mesh.json [--patch-type NAME=TYPE ...]
    granfoam_convert.py to-foam   INPUT CASE_DIR [--granfoam PATH] [to-cells options]
    granfoam_convert.py from-foam CASE_DIR OUTPUT [--granfoam PATH] [--time T | --latest]

`to-cells` reads any mesh meshio reads (gmsh .msh 2/4, .vtu, .vtk, MED, ...) and writes the
"granfoam-cells" JSON interchange file (see README.md); `to-foam` then runs
`granfoam mesh import mesh.json -case CASE_DIR`, which writes constant/polyMesh.
`from-foam` runs `granfoam to-vtk` and re-saves the .vtu in OUTPUT's format with meshio.

Exit status: 0 on success, 1 on a conversion error, 2 on a usage error.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

FORMAT_NAME = "granfoam-cells"
FORMAT_VERSION = 1

#: first-order volume cells: meshio type -> number of vertices
VOLUME_TYPES = {"tetra": 4, "hexahedron": 8, "wedge": 6, "pyramid": 5}
#: first-order boundary faces
FACE_TYPES = {"triangle": 3, "quad": 4}

#: local faces of each volume type (orientation is fixed by granfoam, only the sets matter)
CELL_FACES = {
    "tetra": [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]],
    "hexahedron": [[0, 4, 7, 3], [1, 2, 6, 5], [0, 1, 5, 4], [3, 7, 6, 2], [0, 3, 2, 1], [4, 5, 6, 7]],
    "wedge": [[0, 2, 1], [3, 4, 5], [0, 3, 5, 2], [1, 2, 5, 4], [0, 1, 4, 3]],
    "pyramid": [[0, 3, 2, 1], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
}

#: cell-data arrays that hold integer group tags, tried in this order
TAG_ARRAYS = ["gmsh:physical", "medit:ref", "CellEntityIds"]

DEFAULT_PATCH = ("defaultFaces", "wall")

HERE = Path(__file__).resolve().parent
REPO = HERE.parent

_BAD_WORD_CHARS = re.compile(r"[\s\"'/\\;{}]+")


class ConvertError(Exception):
    """A conversion failed; the message is meant for the user."""


def _log(msg: str) -> None:
    print(msg, file=sys.stderr)


def _np():
    try:
        import numpy as np
    except ImportError as e:  # pragma: no cover - environment problem
        raise ConvertError(
            f"numpy is not installed ({e}); run converters/setup-venv.sh and use converters/.venv/bin/python"
        ) from e
    return np


def _meshio():
    try:
        import meshio
    except ImportError as e:  # pragma: no cover - environment problem
        raise ConvertError(
            f"meshio is not installed ({e}); run converters/setup-venv.sh and use converters/.venv/bin/python"
        ) from e
    return meshio


def foam_word(name: str) -> str:
    """`name` made into a valid OpenFOAM word (whitespace, quotes, / \\ ; { } become '_')."""
    w = _BAD_WORD_CHARS.sub("_", str(name)).strip("_")
    return w or "unnamed"


def parse_patch_types(specs) -> list[tuple[str, str]]:
    """`["inlet=patch", "side*=symmetryPlane"]` -> `[("inlet", "patch"), ...]`."""
    out = []
    for s in specs or []:
        if "=" not in s:
            raise ConvertError(f"--patch-type {s!r}: expected NAME=TYPE (e.g. --patch-type inlet=patch)")
        name, ty = s.split("=", 1)
        name, ty = name.strip(), ty.strip()
        if not name or not ty or foam_word(ty) != ty:
            raise ConvertError(f"--patch-type {s!r}: expected NAME=TYPE with a non-empty name and a valid type word")
        out.append((name, ty))
    return out


def patch_type_for(name: str, rules: list[tuple[str, str]], original: str | None = None) -> str:
    """Type of patch `name`: the last `--patch-type` rule whose pattern (fnmatch, e.g. `side*`)
    matches the name (or the group's original name), else `wall` when the name contains 'wall'
    (any case), else `patch`."""
    ty = None
    for pat, t in rules:
        if fnmatch.fnmatchcase(name, pat) or (original is not None and fnmatch.fnmatchcase(original, pat)):
            ty = t
    if ty is not None:
        return ty
    return "wall" if "wall" in name.lower() else "patch"


@dataclass
class Summary:
    """What a conversion did (printed by the CLI, checked by the tests)."""

    points_in: int = 0
    points: int = 0
    dropped_points: int = 0
    cells: dict = field(default_factory=dict)
    duplicate_cells: int = 0
    boundary_faces: int = 0
    patch_faces: dict = field(default_factory=dict)
    default_faces: int = 0
    dropped_group_faces: dict = field(default_factory=dict)
    cell_zones: dict = field(default_factory=dict)
    ignored_blocks: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    def lines(self):
        yield f"points: {self.points} (of {self.points_in}; {self.dropped_points} not used by any volume cell dropped)"
        yield "cells: " + ", ".join(f"{t} {n}" for t, n in self.cells.items()) + f" (total {sum(self.cells.values())})"
        if self.duplicate_cells:
            yield f"duplicate cells removed: {self.duplicate_cells}"
        yield f"boundary faces: {self.boundary_faces}"
        for name, (ty, n) in self.patch_faces.items():
            yield f"  patch {name} ({ty}): {n} faces"
        yield f"  default patch: {self.default_faces} faces"
        for name, n in self.cell_zones.items():
            yield f"cellZone {name}: {n} cells"
        for w in self.warnings:
            yield f"warning: {w}"


def _block_dim(block) -> int:
    if block.type.startswith("polyhedron"):
        return 3
    d = getattr(block, "dim", None)
    if d is None:
        from meshio._mesh import topological_dimension

        d = topological_dimension.get(block.type, -1)
    return d


def _collect_groups(mesh, group_data: str | None):
    """Groups of elements: {(dim, name): {block index: set of local indices}} plus the
    original names {(dim, name): original}."""
    np = _np()
    groups: dict = {}
    original: dict = {}
    dims = [_block_dim(b) for b in mesh.cells]

    def add(dim, name, b, idx):
        key = (dim, foam_word(name))
        original.setdefault(key, str(name))
        groups.setdefault(key, {}).setdefault(b, set()).update(int(i) for i in idx)

    # integer tag arrays (gmsh:physical with names from field_data)
    names = {}
    for fname, v in (mesh.field_data or {}).items():
        v = list(np.asarray(v).ravel())
        if len(v) >= 2:
            names[(int(v[1]), int(v[0]))] = fname  # (dim, tag) -> name
    keys = [group_data] if group_data else [k for k in TAG_ARRAYS if k in (mesh.cell_data or {})]
    if group_data and group_data not in (mesh.cell_data or {}):
        raise ConvertError(
            f"--group-data {group_data!r}: no such cell data array (available: {', '.join(mesh.cell_data) or 'none'})"
        )
    for key in keys[:1]:
        for b, arr in enumerate(mesh.cell_data[key]):
            d = dims[b]
            if d not in (2, 3) or arr is None:
                continue
            arr = np.asarray(arr).ravel()
            if arr.size != len(mesh.cells[b]):
                continue
            for tag in np.unique(arr):
                tag = int(tag)
                if key == "gmsh:physical" and tag == 0:
                    continue  # gmsh: element in no physical group (Mesh.SaveAll)
                name = names.get((d, tag)) or (f"zone{tag}" if d == 3 else f"patch{tag}")
                add(d, name, b, np.nonzero(arr == tag)[0])
    # named cell sets (gmsh 4: every physical group of an element, MED families, ...)
    for name, per_block in (mesh.cell_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        for b, idx in enumerate(per_block or []):
            if idx is None or b >= len(dims) or dims[b] not in (2, 3):
                continue
            idx = np.asarray(idx).ravel()
            if idx.size:
                add(dims[b], name, b, idx)
    return groups, original


def mesh_to_cells(
    mesh,
    patch_types=None,
    default_patch=DEFAULT_PATCH,
    group_data: str | None = None,
    scale: float = 1.0,
    source: str = "input",
):
    """Convert a meshio.Mesh to the granfoam-cells document (a dict ready for json.dump).

    Returns (document, Summary). Raises ConvertError with a user-facing message.
    """
    np = _np()
    rules = parse_patch_types(patch_types) if patch_types and isinstance(patch_types[0], str) else list(patch_types or [])
    summary = Summary()
    points = np.asarray(mesh.points, dtype=float)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise ConvertError(f"{source}: points array has shape {points.shape}, expected (N, 3)")
    if points.shape[1] == 2:
        points = np.hstack([points, np.zeros((len(points), 1))])
    summary.points_in = len(points)

    # --- classify blocks
    vol_blocks, face_blocks = [], []
    counts2d: dict = {}
    for b, blk in enumerate(mesh.cells):
        t, d = blk.type, _block_dim(blk)
        if d == 3:
            if t in VOLUME_TYPES or t.startswith("polyhedron"):
                vol_blocks.append(b)
            else:
                raise ConvertError(
                    f"{source}: cell type '{t}' ({len(blk)} cells) is a higher-order element; granfoam needs "
                    f"first-order cells ({', '.join(VOLUME_TYPES)} or polyhedra). Re-mesh with first-order "
                    f"elements (gmsh: -order 1 or Mesh.ElementOrder = 1)"
                )
        elif d == 2:
            face_blocks.append(b)
            counts2d[t] = counts2d.get(t, 0) + len(blk)
        else:
            summary.ignored_blocks[t] = summary.ignored_blocks.get(t, 0) + len(blk)
    if not vol_blocks:
        if counts2d:
            msg = (
                f"{source}: the mesh has only 2-D cells ("
                + ", ".join(f"{t}: {n}" for t, n in counts2d.items())
                + ") and no volume cells; granfoam needs a 3-D mesh. Extrude it first, e.g. in gmsh "
                "`Extrude {0, 0, h} { Surface{...}; Layers{1}; Recombine; }` (one cell thick, then set the "
                "front/back patches to type empty with --patch-type front=empty), or with OpenFOAM's extrudeMesh"
            )
            if "gmsh:physical" in (mesh.cell_data or {}):
                msg += (
                    ". (If the geometry is 3-D: gmsh saves only elements of physical groups when any are "
                    "defined, so add a Physical Volume or set Mesh.SaveAll = 1.)"
                )
            raise ConvertError(msg)
        raise ConvertError(f"{source}: the mesh has no cells")

    groups, original = _collect_groups(mesh, group_data)
    if not groups and mesh.field_data:
        summary.warnings.append(
            "the file names physical groups (" + ", ".join(map(str, mesh.field_data)) + ") but no element "
            "carries one (gmsh 2.2 files written with Mesh.SaveAll = 1 lose them: save as gmsh 4 or without "
            "SaveAll); all boundary faces go to the default patch"
        )

    # --- volume cells, merged by type (first appearance order), duplicates removed
    order: list = []
    for b in vol_blocks:
        t = "polyhedron" if mesh.cells[b].type.startswith("polyhedron") else mesh.cells[b].type
        if t not in order:
            order.append(t)
    cell_index: dict = {}  # block -> array local -> global cell label
    out_blocks = []
    n_cells = 0
    for t in order:
        blocks = [b for b in vol_blocks if (mesh.cells[b].type.startswith("polyhedron") if t == "polyhedron" else mesh.cells[b].type == t)]
        if t == "polyhedron":
            kept, seen = [], {}
            for b in blocks:
                gl = np.empty(len(mesh.cells[b]), dtype=np.int64)
                for i, faces in enumerate(mesh.cells[b].data):
                    faces = [[int(p) for p in np.asarray(f).ravel()] for f in faces]
                    key = frozenset(tuple(sorted(f)) for f in faces)
                    if key in seen:
                        gl[i] = seen[key]
                        summary.duplicate_cells += 1
                    else:
                        seen[key] = n_cells + len(kept)
                        gl[i] = seen[key]
                        kept.append(faces)
                cell_index[b] = gl
            out_blocks.append((t, kept))
            summary.cells[t] = len(kept)
            n_cells += len(kept)
            continue
        nv = VOLUME_TYPES[t]
        datas = []
        for b in blocks:
            d = np.asarray(mesh.cells[b].data, dtype=np.int64)
            if d.ndim != 2 or d.shape[1] != nv:
                raise ConvertError(f"{source}: {t} block {b} has connectivity of shape {d.shape}, expected (N, {nv})")
            datas.append(d)
        allc = np.concatenate(datas)
        if allc.size and (allc.min() < 0 or allc.max() >= len(points)):
            raise ConvertError(f"{source}: {t} cells refer to points outside 0..{len(points) - 1}")
        srt = np.sort(allc, axis=1)
        bad = np.nonzero((srt[:, 1:] == srt[:, :-1]).any(axis=1))[0]
        if bad.size:
            raise ConvertError(
                f"{source}: {bad.size} degenerate {t} cell(s) with a repeated vertex (first: {allc[bad[0]].tolist()}); "
                "collapsed elements are not supported"
            )
        _, first, inverse = np.unique(srt, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.ravel()
        keep = np.sort(first)
        newpos = np.empty(len(first), dtype=np.int64)  # unique id -> position among kept
        # unique id of each kept row, in kept order
        newpos[inverse[keep]] = np.arange(len(keep))
        gl_all = n_cells + newpos[inverse]
        summary.duplicate_cells += len(allc) - len(keep)
        off = 0
        for b, d in zip(blocks, datas):
            cell_index[b] = gl_all[off : off + len(d)]
            off += len(d)
        out_blocks.append((t, allc[keep]))
        summary.cells[t] = len(keep)
        n_cells += len(keep)

    # --- drop unused points
    used = np.zeros(len(points), dtype=bool)
    for t, data in out_blocks:
        if t == "polyhedron":
            for faces in data:
                for f in faces:
                    if min(f) < 0 or max(f) >= len(points):
                        raise ConvertError(f"{source}: polyhedron refers to a point outside 0..{len(points) - 1}")
                    used[f] = True
        else:
            used[data.ravel()] = True
    new_id = np.full(len(points), -1, dtype=np.int64)
    new_id[used] = np.arange(int(used.sum()))
    summary.points = int(used.sum())
    summary.dropped_points = len(points) - summary.points
    cells_json = []
    for t, data in out_blocks:
        if t == "polyhedron":
            conn = [[new_id[f].tolist() for f in faces] for faces in data]
        else:
            conn = new_id[data].tolist()
        cells_json.append({"type": t, "connectivity": conn})

    # --- boundary faces of the volume mesh (sorted point tuples, new numbering)
    boundary, over = boundary_faces(out_blocks, new_id)
    if over:
        raise ConvertError(
            f"{source}: {len(over)} face(s) shared by more than two cells (first: points {list(over[0])}); "
            "the volume mesh is not manifold"
        )
    summary.boundary_faces = len(boundary)

    # --- cell zones (dim 3 groups)
    zones = {}
    for (d, name), per_block in sorted(groups.items(), key=lambda kv: kv[0][1]):
        if d != 3:
            continue
        labels = set()
        for b, idx in per_block.items():
            if b in cell_index:
                labels.update(int(x) for x in cell_index[b][sorted(idx)])
        if labels:
            zones[name] = sorted(labels)
            summary.cell_zones[name] = len(labels)

    # --- patches (dim 2 groups)
    patches = []
    owner_of: dict = {}
    used_rules = set()
    for (d, name), per_block in groups.items():
        if d != 2:
            continue
        faces, dropped = [], 0
        seen = set()
        for b, idx in sorted(per_block.items()):
            blk = mesh.cells[b]
            if blk.type not in FACE_TYPES and not blk.type.startswith("polygon"):
                raise ConvertError(
                    f"{source}: physical group '{original[(d, name)]}' has {blk.type} elements; only first-order "
                    "triangle, quad and polygon faces are supported (re-mesh with first-order elements)"
                )
            data = blk.data
            for i in sorted(idx):
                f = [int(p) for p in np.asarray(data[i]).ravel()]
                nf = new_id[f]
                if (nf < 0).any():
                    dropped += 1
                    continue
                key = tuple(sorted(int(x) for x in nf))
                if key not in boundary:
                    dropped += 1
                    continue
                if key in seen:
                    continue
                if key in owner_of and owner_of[key] != name:
                    raise ConvertError(
                        f"{source}: face with points {list(nf)} is in both physical groups '{owner_of[key]}' and "
                        f"'{name}'; a boundary face can be in one patch only"
                    )
                owner_of[key] = name
                seen.add(key)
                faces.append([int(x) for x in nf])
        if dropped:
            summary.dropped_group_faces[name] = dropped
            summary.warnings.append(
                f"group '{name}': {dropped} face(s) are not on the boundary of the volume mesh (internal "
                "faces, or faces of surfaces that bound no volume); ignored"
            )
        if not faces:
            summary.warnings.append(f"group '{name}' has no boundary faces; no patch written")
            continue
        ty = patch_type_for(name, rules, original[(d, name)])
        for pat, _ in rules:
            if fnmatch.fnmatchcase(name, pat) or fnmatch.fnmatchcase(original[(d, name)], pat):
                used_rules.add(pat)
        patches.append({"name": name, "type": ty, "faces": faces})
        summary.patch_faces[name] = (ty, len(faces))
    patches.sort(key=lambda p: p["name"])
    summary.patch_faces = {p["name"]: summary.patch_faces[p["name"]] for p in patches}
    in_patches = sum(len(p["faces"]) for p in patches)
    summary.default_faces = len(boundary) - in_patches

    dname = foam_word(default_patch[0])
    dtype = default_patch[1]
    for pat, t in rules:
        if fnmatch.fnmatchcase(dname, pat):
            dtype = t
            used_rules.add(pat)
    for pat, _ in rules:
        if pat not in used_rules:
            summary.warnings.append(f"--patch-type {pat}=...: no patch matches '{pat}'")

    if scale != 1.0:
        points = points * scale
    doc = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "points": points[used].tolist(),
        "cells": cells_json,
        "cell_zones": zones,
        "patches": patches,
        "default_patch": {"name": dname, "type": dtype},
    }
    return doc, summary


def boundary_faces(out_blocks, new_id):
    """Faces used by one cell only, as a set of sorted point tuples (new numbering), and the
    faces used by more than two cells (a list). Triangles and quads are counted with numpy."""
    np = _np()
    by_size: dict = {}  # n points -> list of (m, n) sorted arrays
    other: dict = {}  # polyhedron faces with more than 4 points
    for t, data in out_blocks:
        if t == "polyhedron":
            for faces in data:
                for f in faces:
                    k = np.sort(new_id[f])
                    if len(k) in (3, 4):
                        by_size.setdefault(len(k), []).append(k[None, :])
                    else:
                        k = tuple(int(x) for x in k)
                        other[k] = other.get(k, 0) + 1
            continue
        d = new_id[np.asarray(data)]
        for lf in CELL_FACES[t]:
            by_size.setdefault(len(lf), []).append(np.sort(d[:, lf], axis=1))
    boundary, over = set(), []
    for n, arrs in by_size.items():
        keys = np.ascontiguousarray(np.concatenate(arrs), dtype=np.int64)
        void = keys.view(np.dtype((np.void, keys.itemsize * n))).ravel()
        _, first, counts = np.unique(void, return_index=True, return_counts=True)
        boundary.update(map(tuple, keys[first[counts == 1]].tolist()))
        over.extend(map(tuple, keys[first[counts > 2]].tolist()))
    boundary.update(k for k, c in other.items() if c == 1)
    over.extend(k for k, c in other.items() if c > 2)
    return boundary, over


def read_mesh(path, file_format=None):
    meshio = _meshio()
    path = Path(path)
    if not path.exists():
        raise ConvertError(f"{path}: no such file")
    try:
        return meshio.read(str(path), file_format=file_format)
    except SystemExit as e:  # meshio exits when no candidate format of an extension reads it
        raise ConvertError(f"{path}: cannot read with meshio (no reader for '{path.suffix}' accepted it; "
                           "pass --input-format to choose one)") from e
    except Exception as e:  # meshio raises many types
        if path.suffix.lower() == ".msh" and "Incompatible cell data" in str(e):
            # meshio 5.3 cannot read gmsh 4 files in which some entities have no physical
            # group (Mesh.SaveAll = 1): let gmsh itself re-save the file as version 2.2.
            m = _read_msh_with_gmsh(path)
            if m is not None:
                return m
        raise ConvertError(f"{path}: cannot read with meshio: {type(e).__name__}: {e}") from e


def _read_msh_with_gmsh(path: Path):
    """Read a gmsh file with the gmsh module into a meshio.Mesh (one block per entity and
    element type, named physical groups as cell_sets). None when gmsh is not installed."""
    try:
        import gmsh
    except ImportError:
        return None
    np = _np()
    meshio = _meshio()
    from meshio.gmsh.common import _gmsh_to_meshio_type, _gmsh_to_meshio_order

    _log(f"note: meshio cannot read {path} directly (gmsh 4 file with elements in no physical "
         "group); reading it with the gmsh module instead")
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        try:
            gmsh.open(str(path))
        except Exception as e:
            raise ConvertError(f"{path}: gmsh cannot read it: {e}") from e
        tags, coords, _ = gmsh.model.mesh.getNodes()
        tags = np.asarray(tags, dtype=np.int64)
        points = np.asarray(coords, dtype=float).reshape(-1, 3)
        index = np.full(int(tags.max()) + 1 if tags.size else 1, -1, dtype=np.int64)
        index[tags] = np.arange(len(tags))
        cells, sets = [], {}
        for dim, ent in gmsh.model.getEntities():
            groups = [gmsh.model.getPhysicalName(dim, pg) or f"{'zone' if dim == 3 else 'patch'}{pg}"
                      for pg in gmsh.model.getPhysicalGroupsForEntity(dim, ent)]
            ets, _, enodes = gmsh.model.mesh.getElements(dim, ent)
            for et, nodes in zip(ets, enodes):
                t = _gmsh_to_meshio_type.get(int(et))
                if t is None:
                    name = gmsh.model.mesh.getElementProperties(et)[0]
                    raise ConvertError(f"{path}: gmsh element type {et} ({name}) is not supported")
                n = gmsh.model.mesh.getElementProperties(et)[3]
                conn = index[np.asarray(nodes, dtype=np.int64).reshape(-1, n)]
                conn = _gmsh_to_meshio_order(t, conn)
                b = len(cells)
                cells.append((t, conn))
                for g in groups:
                    sets.setdefault(g, {})[b] = np.arange(len(conn))
    finally:
        gmsh.finalize()
    cell_sets = {g: [per.get(b, np.zeros(0, dtype=np.int64)) for b in range(len(cells))]
                 for g, per in sets.items()}
    return meshio.Mesh(points, cells, cell_sets=cell_sets)


def write_cells_json(doc, path) -> None:
    """Write the document compactly (one point / cell / face per line keeps it diffable)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    d = lambda v: json.dumps(v, separators=(",", ":"))  # noqa: E731

    def lst(items, indent="  "):
        if not items:
            return "[]"
        return "[\n" + ",\n".join(indent + d(x) for x in items) + "\n" + indent[:-2] + "]"

    parts = [
        f'"format":{d(doc["format"])}',
        f'"version":{d(doc["version"])}',
        f'"points":{lst(doc["points"])}',
    ]
    blocks = []
    for blk in doc["cells"]:
        blocks.append(
            '  {"type":' + d(blk["type"]) + ',"connectivity":' + lst(blk["connectivity"], "    ") + "}"
        )
    parts.append('"cells":[\n' + ",\n".join(blocks) + "\n]")
    parts.append(f'"cell_zones":{d(doc["cell_zones"])}')
    pl = []
    for p in doc["patches"]:
        extra = "".join(f",{d(k)}:{d(v)}" for k, v in p.items() if k not in ("name", "type", "faces"))
        pl.append(
            '  {"name":' + d(p["name"]) + ',"type":' + d(p["type"]) + extra + ',"faces":' + lst(p["faces"], "    ") + "}"
        )
    parts.append('"patches":[' + ("\n" + ",\n".join(pl) + "\n" if pl else "") + "]")
    parts.append(f'"default_patch":{d(doc["default_patch"])}')
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as fh:
        fh.write("{\n" + ",\n".join(parts) + "\n}\n")
    os.replace(tmp, path)


def to_cells(input_path, output, patch_types=None, default_patch=DEFAULT_PATCH, group_data=None,
             scale=1.0, input_format=None, quiet=False):
    mesh = read_mesh(input_path, input_format)
    doc, summary = mesh_to_cells(mesh, patch_types, default_patch, group_data, scale, source=str(input_path))
    write_cells_json(doc, output)
    if not quiet:
        _log(f"to-cells: {input_path} -> {output}")
        for line in summary.lines():
            _log("  " + line)
    return doc, summary


# ----------------------------------------------------------------------------- granfoam binary

def find_granfoam(explicit=None) -> Path:
    """--granfoam, else $GRANFOAM, else target/release/granfoam or target/debug/granfoam of the
    repository this script lives in, else `granfoam` on PATH."""
    tried = []
    if explicit:
        p = Path(explicit)
        if p.is_file() and os.access(p, os.X_OK):
            return p
        raise ConvertError(f"--granfoam {explicit}: not an executable file")
    env = os.environ.get("GRANFOAM")
    if env:
        p = Path(env)
        if p.is_file() and os.access(p, os.X_OK):
            return p
        raise ConvertError(f"$GRANFOAM={env}: not an executable file")
    for sub in ("release", "debug"):
        p = REPO / "target" / sub / "granfoam"
        tried.append(str(p))
        if p.is_file() and os.access(p, os.X_OK):
            return p
    w = shutil.which("granfoam")
    if w:
        return Path(w)
    raise ConvertError(
        "cannot find the granfoam binary (tried --granfoam, $GRANFOAM, "
        + ", ".join(tried)
        + ", PATH); build it with `cargo build --release` or pass --granfoam PATH"
    )


def _run_granfoam(exe: Path, args, what: str):
    cmd = [str(exe), *map(str, args)]
    _log("running: " + " ".join(cmd))
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        raise ConvertError(f"cannot run {exe}: {e}") from e
    if r.stdout:
        sys.stdout.write(r.stdout)
    if r.stderr:
        sys.stderr.write(r.stderr)
    if r.returncode != 0:
        hint = ""
        low = (r.stderr + r.stdout).lower()
        if "unrecognized subcommand" in low or "unexpected argument" in low or "invalid value" in low:
            hint = f" (this granfoam build may not have `{what}` yet; rebuild it)"
        raise ConvertError(f"`{' '.join(cmd)}` failed with exit status {r.returncode}{hint}")
    return r


def _foam_file(obj: str, body: str) -> str:
    return (
        "/*--------------------------------*- C++ -*----------------------------------*\\\n"
        f"  Minimal {obj} written by granfoam_convert.py to-foam, so that OpenFOAM\n"
        "  utilities such as checkMesh can open the case. Replace it for a real run.\n"
        "\\*---------------------------------------------------------------------------*/\n"
        "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
        f"    location    \"system\";\n    object      {obj};\n}}\n\n" + body
    )


#: files created in CASE/system when missing (checkMesh of OpenFOAM 1912 reads all three)
SYSTEM_FILES = {
    "controlDict": _foam_file("controlDict", """\
application     granfoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         1;
deltaT          1;
writeControl    timeStep;
writeInterval   1;
purgeWrite      0;
writeFormat     ascii;
writePrecision  12;
writeCompression off;
timeFormat      general;
timePrecision   6;
runTimeModifiable false;
"""),
    "fvSchemes": _foam_file("fvSchemes", """\
ddtSchemes           { default Euler; }
gradSchemes          { default Gauss linear; }
divSchemes           { default none; }
laplacianSchemes     { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes        { default corrected; }
"""),
    "fvSolution": _foam_file("fvSolution", """\
solvers
{
}
"""),
}


def ensure_system_files(case: Path) -> list:
    """Create case/system/{controlDict,fvSchemes,fvSolution} where missing; returns the
    files created (existing files are never touched)."""
    made = []
    for name, text in SYSTEM_FILES.items():
        f = case / "system" / name
        if f.exists():
            continue
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
        made.append(f)
    return made


def to_foam(input_path, case, granfoam=None, json_path=None, **kw):
    case = Path(case)
    exe = find_granfoam(granfoam)  # fail before the (possibly slow) conversion
    case.mkdir(parents=True, exist_ok=True)
    tmpdir = None
    if json_path is None:
        tmpdir = tempfile.mkdtemp(prefix="granfoam-cells-")
        json_path = Path(tmpdir) / "mesh.json"
    try:
        doc, summary = to_cells(input_path, json_path, **kw)
        for f in ensure_system_files(case):
            _log(f"to-foam: wrote a minimal {f}")
        (case / "constant").mkdir(exist_ok=True)
        _run_granfoam(exe, ["mesh", "import", json_path, "-case", case], "mesh import")
        pm = case / "constant" / "polyMesh"
        missing = [f for f in ("points", "faces", "owner", "neighbour", "boundary")
                   if not (pm / f).exists() and not (pm / (f + ".gz")).exists()]
        if missing:
            raise ConvertError(f"`{exe} mesh import` succeeded but {pm} lacks {', '.join(missing)} "
                               "(does this granfoam build implement `mesh import`?)")
    finally:
        if tmpdir:
            shutil.rmtree(tmpdir, ignore_errors=True)
    _log(f"to-foam: mesh written to {case / 'constant' / 'polyMesh'}")
    return doc, summary


# ----------------------------------------------------------------------------- from-foam

def _vtk_files(case: Path):
    out = {}
    for ext in ("*.vtu", "*.vtk"):
        for p in case.rglob(ext):
            try:
                out[p] = p.stat().st_mtime_ns
            except OSError:
                pass
    return out


def _pick_internal(files):
    """The internal-mesh file among the new VTK files: prefer names with 'internal', then files
    outside boundary/patch folders, then .vtu over .vtk, then the largest."""

    def score(p: Path):
        parts = [s.lower() for s in p.parts]
        name = p.name.lower()
        return (
            "internal" in name,
            not any(s in ("boundary", "patches", "patch") for s in parts[:-1]),
            p.suffix == ".vtu",
            p.stat().st_size,
        )

    return max(files, key=score)


def from_foam(case, output, granfoam=None, time_value=None, output_format=None):
    case = Path(case)
    output = Path(output)
    if not (case / "constant" / "polyMesh").is_dir() and not any(case.glob("*/polyMesh")):
        raise ConvertError(f"{case}: not an OpenFOAM case (no constant/polyMesh)")
    exe = find_granfoam(granfoam)
    before = _vtk_files(case)
    t0 = time.time_ns()
    args = ["to-vtk", "-case", case] + (["--time", time_value] if time_value is not None else ["--latest"])
    _run_granfoam(exe, args, "to-vtk")
    after = _vtk_files(case)
    new = [p for p, m in after.items() if p not in before or m != before[p] or m >= t0]
    if not new:
        raise ConvertError(f"`granfoam to-vtk` wrote no .vtu/.vtk file under {case}")
    src = _pick_internal(new)
    _log(f"from-foam: {src}")
    output.parent.mkdir(parents=True, exist_ok=True)
    if output_format is None and output.suffix.lower() == src.suffix.lower():
        shutil.copyfile(src, output)
    else:
        meshio = _meshio()
        try:
            m = meshio.read(str(src))
        except Exception as e:
            raise ConvertError(f"{src}: cannot read with meshio: {type(e).__name__}: {e}") from e
        try:
            meshio.write(str(output), m, file_format=output_format)
        except Exception as e:
            raise ConvertError(f"{output}: meshio cannot write this format: {type(e).__name__}: {e}") from e
    _log(f"from-foam: wrote {output}")
    return output


# ----------------------------------------------------------------------------- CLI

def _add_cells_options(p):
    p.add_argument("--patch-type", action="append", default=[], metavar="NAME=TYPE",
                   help="patch type for patches whose name matches NAME (fnmatch pattern, e.g. 'side*'); "
                        "repeatable, later rules win. Default: wall if the name contains 'wall', else patch")
    p.add_argument("--default-patch", default=DEFAULT_PATCH[0], metavar="NAME",
                   help="patch for boundary faces in no group (default: %(default)s)")
    p.add_argument("--default-patch-type", default=DEFAULT_PATCH[1], metavar="TYPE",
                   help="type of the default patch (default: %(default)s)")
    p.add_argument("--group-data", metavar="ARRAY",
                   help="integer cell-data array holding group tags (default: the first of "
                        + ", ".join(TAG_ARRAYS) + " present; named cell sets are always used)")
    p.add_argument("--scale", type=float, default=1.0, help="multiply coordinates by this (e.g. 0.001 for mm)")
    p.add_argument("--input-format", metavar="FMT", help="meshio format name when the extension is ambiguous")


def _cells_kw(a):
    return dict(
        patch_types=parse_patch_types(a.patch_type),
        default_patch=(a.default_patch, a.default_patch_type),
        group_data=a.group_data,
        scale=a.scale,
        input_format=a.input_format,
    )


def build_parser():
    p = argparse.ArgumentParser(prog="granfoam_convert.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("to-cells", help="mesh file -> granfoam-cells JSON")
    c.add_argument("input")
    c.add_argument("-o", "--output", required=True, help="the JSON file to write")
    _add_cells_options(c)
    f = sub.add_parser("to-foam", help="mesh file -> OpenFOAM case (via granfoam mesh import)")
    f.add_argument("input")
    f.add_argument("case")
    f.add_argument("--granfoam", metavar="PATH", help="granfoam binary")
    f.add_argument("--json", metavar="PATH", help="keep the interchange JSON here (default: a temporary file)")
    _add_cells_options(f)
    b = sub.add_parser("from-foam", help="OpenFOAM case -> mesh file (via granfoam to-vtk)")
    b.add_argument("case")
    b.add_argument("output", help="output file; its extension picks the meshio format (.vtu is copied)")
    b.add_argument("--granfoam", metavar="PATH", help="granfoam binary")
    g = b.add_mutually_exclusive_group()
    g.add_argument("--time", dest="time_value", metavar="T", help="time directory to convert")
    g.add_argument("--latest", action="store_true", help="latest time (the default)")
    b.add_argument("--output-format", metavar="FMT", help="meshio format name for OUTPUT")
    return p


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)
    try:
        if a.cmd == "to-cells":
            to_cells(a.input, a.output, **_cells_kw(a))
        elif a.cmd == "to-foam":
            to_foam(a.input, a.case, granfoam=a.granfoam, json_path=a.json, **_cells_kw(a))
        else:
            from_foam(a.case, a.output, granfoam=a.granfoam, time_value=a.time_value,
                      output_format=a.output_format)
    except ConvertError as e:
        _log(f"error: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
