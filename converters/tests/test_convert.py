"""Tests of granfoam_convert.py: meshio/gmsh -> granfoam-cells JSON, the CLI, and (end to end)
gmsh -> granfoam mesh import -> OpenFOAM checkMesh."""

from __future__ import annotations

import json
import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import meshio
import numpy as np
import pytest

import granfoam_convert as gc
from conftest import BOX_FACES, make_2d, make_second_order, make_tet_box

SCRIPT = Path(gc.__file__).resolve()


def cli(*args, env=None):
    """Run the converter as a program; returns CompletedProcess."""
    e = dict(os.environ)
    if env:
        e.update(env)
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, env=e)


def load(path):
    with open(path) as fh:
        return json.load(fh)


def check_document(doc):
    """Invariants of every granfoam-cells document."""
    assert doc["format"] == "granfoam-cells" and doc["version"] == 1
    n_pts = len(doc["points"])
    used = np.zeros(n_pts, dtype=bool)
    n_cells = 0
    for blk in doc["cells"]:
        nv = gc.VOLUME_TYPES.get(blk["type"])
        for c in blk["connectivity"]:
            if blk["type"] == "polyhedron":
                flat = [p for f in c for p in f]
            else:
                assert len(c) == nv
                flat = c
            assert all(0 <= p < n_pts for p in flat)
            used[flat] = True
            n_cells += 1
    assert used.all(), "every point must be used by a volume cell"
    for name, labels in doc["cell_zones"].items():
        assert all(0 <= c < n_cells for c in labels)
        assert labels == sorted(set(labels))
    keys = set()
    for p in doc["patches"]:
        assert p["faces"], p["name"]
        for f in p["faces"]:
            assert all(0 <= q < n_pts for q in f)
            k = tuple(sorted(f))
            assert k not in keys, "a face in two patches"
            keys.add(k)
    return n_cells


# --------------------------------------------------------------------------- to-cells: gmsh


def test_tet_box_groups_and_dropped_points(tet_box, tmp_path):
    path, n_tets = tet_box
    out = tmp_path / "box.json"
    doc, s = gc.to_cells(path, out, quiet=True)
    assert load(out) == doc  # the file holds exactly the document
    n_cells = check_document(doc)
    assert n_cells == n_tets
    assert [b["type"] for b in doc["cells"]] == ["tetra"]
    # the separate square (saved with Mesh.SaveAll) has points no tet uses
    assert s.dropped_points > 0
    assert s.points_in == s.points + s.dropped_points
    assert len(doc["points"]) == s.points
    assert all(p[0] <= 1.0 + 1e-12 for p in doc["points"]), "points of the square at x=3 are dropped"
    names = {p["name"]: p["type"] for p in doc["patches"]}
    assert names == {
        "inlet": "patch", "outlet": "patch", "front": "patch", "back": "patch",
        "bottomWall": "wall", "topWall": "wall",
    }
    assert doc["cell_zones"] == {"fluid": list(range(n_tets))}
    assert s.default_faces == 0
    assert sum(len(p["faces"]) for p in doc["patches"]) == s.boundary_faces
    # each patch face lies on its side of the box
    pts = np.array(doc["points"])
    for p in doc["patches"]:
        (axis, side), = [k for k, v in BOX_FACES.items() if v == p["name"]]
        for f in p["faces"]:
            assert np.allclose(pts[f, axis], side)
    assert doc["default_patch"] == {"name": "defaultFaces", "type": "wall"}


@pytest.mark.parametrize("version,binary", [(2.2, False), (4.1, True), (4.1, False)])
def test_msh_versions(tmp_path, version, binary):
    p = tmp_path / "box.msh"
    n = make_tet_box(p, msh_version=version, binary=binary, save_all=False)
    doc, s = gc.to_cells(p, tmp_path / "m.json", quiet=True)
    assert check_document(doc) == n
    assert sorted(q["name"] for q in doc["patches"]) == sorted(BOX_FACES.values())
    assert s.default_faces == 0 and s.dropped_points == 0


def test_msh22_saveall_warns_and_defaults(tmp_path):
    # gmsh writes physical tag 0 for every element of a 2.2 file saved with Mesh.SaveAll
    p = tmp_path / "box.msh"
    make_tet_box(p, msh_version=2.2, save_all=True)
    doc, s = gc.to_cells(p, tmp_path / "m.json", quiet=True)
    check_document(doc)
    assert doc["patches"] == []
    assert s.default_faces == s.boundary_faces > 0
    assert any("no element carries one" in w for w in s.warnings)


def test_patch_type_option(tet_box, tmp_path):
    path, _ = tet_box
    out = tmp_path / "box.json"
    r = cli("to-cells", path, "-o", out, "--patch-type", "front=symmetryPlane", "--patch-type", "top*=patch",
            "--patch-type", "nothing=wall", "--default-patch", "rest", "--default-patch-type", "patch")
    assert r.returncode == 0, r.stderr
    doc = load(out)
    types = {p["name"]: p["type"] for p in doc["patches"]}
    assert types["front"] == "symmetryPlane"
    assert types["topWall"] == "patch"  # the rule wins over the 'wall' in the name
    assert types["bottomWall"] == "wall"
    assert doc["default_patch"] == {"name": "rest", "type": "patch"}
    assert "no patch matches 'nothing'" in r.stderr
    assert "patch front (symmetryPlane): " in r.stderr


def test_extruded_hex_and_prisms(extruded, tmp_path):
    path, counts = extruded
    doc, s = gc.to_cells(path, tmp_path / "e.json", quiet=True)
    n = check_document(doc)
    assert s.cells == {"hexahedron": counts["Hexahedron"], "wedge": counts["Prism"]}
    assert n == counts["Hexahedron"] + counts["Prism"]
    types = {p["name"]: p["type"] for p in doc["patches"]}
    assert types == {"front": "patch", "back": "patch", "inlet": "patch", "outlet": "patch", "sideWalls": "wall"}
    nh = counts["Hexahedron"]
    assert doc["cell_zones"]["hexZone"] == list(range(nh))
    assert doc["cell_zones"]["prismZone"] == list(range(nh, n))
    assert s.default_faces == 0


def test_2d_mesh_rejected(tmp_path):
    p = tmp_path / "flat.msh"
    make_2d(p)
    with pytest.raises(gc.ConvertError, match="only 2-D cells.*Extrude"):
        gc.to_cells(p, tmp_path / "x.json", quiet=True)
    r = cli("to-cells", p, "-o", tmp_path / "x.json")
    assert r.returncode == 1
    assert "error:" in r.stderr and "extrude" in r.stderr.lower()
    assert not (tmp_path / "x.json").exists()


def test_second_order_rejected(tmp_path):
    p = tmp_path / "o2.msh"
    make_second_order(p)
    with pytest.raises(gc.ConvertError, match="tetra10.*higher-order.*first-order"):
        gc.to_cells(p, tmp_path / "x.json", quiet=True)


def test_overlapping_groups_rejected(tmp_path):
    p = tmp_path / "ov.msh"
    make_tet_box(p, save_all=False, overlap=True)
    with pytest.raises(gc.ConvertError, match="is in both physical groups"):
        gc.to_cells(p, tmp_path / "x.json", quiet=True)


def test_missing_and_unreadable_input(tmp_path):
    r = cli("to-cells", tmp_path / "nope.msh", "-o", tmp_path / "x.json")
    assert r.returncode == 1 and "no such file" in r.stderr
    bad = tmp_path / "bad.msh"
    bad.write_text("this is not a mesh\n")
    r = cli("to-cells", bad, "-o", tmp_path / "x.json")
    assert r.returncode == 1 and "cannot read" in r.stderr
    r = cli("to-cells", bad, "-o", tmp_path / "x.json", "--patch-type", "oops")
    assert r.returncode == 1 and "expected NAME=TYPE" in r.stderr
    r = cli("bogus")
    assert r.returncode == 2


# --------------------------------------------------------------------------- to-cells: meshio meshes


def two_hexes():
    """Two unit hexes along x (points 0..11) plus an unused point 12 between them in the list."""
    pts = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0],
           [0, 0, 1], [1, 0, 1], [2, 0, 1], [0, 1, 1], [1, 1, 1], [2, 1, 1]]
    pts = pts[:6] + [[9, 9, 9]] + pts[6:]  # unused point at index 6
    old = lambda i: i if i < 6 else i + 1  # noqa: E731
    hexes = [[old(i) for i in h] for h in ([0, 1, 4, 3, 6, 7, 10, 9], [1, 2, 5, 4, 7, 8, 11, 10])]
    inlet = [[old(i) for i in (0, 3, 9, 6)]]
    return np.array(pts, float), hexes, inlet, old


def test_unused_points_renumbered():
    pts, hexes, inlet, _ = two_hexes()
    m = meshio.Mesh(pts, [("hexahedron", hexes), ("quad", inlet)],
                    cell_sets={"inlet": [np.array([], int), np.array([0])]})
    doc, s = gc.mesh_to_cells(m)
    check_document(doc)
    assert s.dropped_points == 1 and len(doc["points"]) == 12
    assert [9.0, 9.0, 9.0] not in doc["points"]
    # coordinates follow the renumbering
    P = np.array(doc["points"])
    for old_c, new_c in zip(hexes, doc["cells"][0]["connectivity"]):
        assert np.allclose(pts[old_c], P[new_c])
    assert doc["patches"] == [{"name": "inlet", "type": "patch", "faces": [[0, 3, 9, 6]]}]
    assert s.boundary_faces == 10 and s.default_faces == 9


def test_tag_array_groups_and_names():
    pts, hexes, inlet, old = two_hexes()
    outlet = [[old(i) for i in (2, 5, 11, 8)]]
    wall = [[old(i) for i in (0, 1, 7, 6)]]
    m = meshio.Mesh(
        pts, [("hexahedron", hexes), ("quad", inlet + outlet + wall)],
        cell_data={"gmsh:physical": [np.array([7, 8]), np.array([1, 2, 3])]},
        field_data={"in let": np.array([1, 2]), "lowerWall": np.array([3, 2]), "left": np.array([7, 3])},
    )
    doc, s = gc.mesh_to_cells(m, ["patch2=cyclic"])
    check_document(doc)
    assert [(p["name"], p["type"]) for p in doc["patches"]] == [
        ("in_let", "patch"), ("lowerWall", "wall"), ("patch2", "cyclic")]
    assert doc["cell_zones"] == {"left": [0], "zone8": [1]}
    # --group-data naming a missing array
    with pytest.raises(gc.ConvertError, match="no such cell data array"):
        gc.mesh_to_cells(m, group_data="nope")


def test_duplicate_cells_removed():
    pts, hexes, _, _ = two_hexes()
    # the first hex twice (another physical volume on the same entity in a gmsh 2 file)
    m = meshio.Mesh(pts, [("hexahedron", hexes), ("hexahedron", [hexes[0][::-1]])],
                    cell_sets={"a": [np.array([0, 1]), np.array([], int)], "b": [np.array([], int), np.array([0])]})
    doc, s = gc.mesh_to_cells(m)
    assert check_document(doc) == 2
    assert s.duplicate_cells == 1
    assert doc["cell_zones"] == {"a": [0, 1], "b": [0]}


def test_internal_group_faces_dropped_with_warning():
    pts, hexes, _, old = two_hexes()
    mid = [[old(i) for i in (1, 4, 10, 7)]]  # the face between the two hexes
    m = meshio.Mesh(pts, [("hexahedron", hexes), ("quad", mid)], cell_sets={"baffle": [np.array([], int), np.array([0])]})
    doc, s = gc.mesh_to_cells(m)
    assert doc["patches"] == []
    assert s.dropped_group_faces == {"baffle": 1}
    assert any("not on the boundary" in w for w in s.warnings)


def test_pyramid_tet_mesh():
    # a pyramid on a square base plus a tet glued on one of its triangular faces
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1], [1.5, 0.5, 1]], float)
    m = meshio.Mesh(pts, [("pyramid", [[0, 1, 2, 3, 4]]), ("tetra", [[1, 2, 4, 5]])])
    doc, s = gc.mesh_to_cells(m)
    assert check_document(doc) == 2
    assert s.boundary_faces == 5 - 1 + 4 - 1


def test_polyhedron_vtu(tmp_path):
    pts, hexes, _, _ = two_hexes()
    faces_of = lambda h: [[h[i] for i in f] for f in gc.CELL_FACES["hexahedron"]]  # noqa: E731
    m = meshio.Mesh(pts, [("polyhedron8", [[np.array(f) for f in faces_of(h)] for h in hexes])])
    p = tmp_path / "poly.vtu"
    meshio.write(p, m)
    doc, s = gc.to_cells(p, tmp_path / "p.json", quiet=True)
    assert check_document(doc) == 2
    assert doc["cells"][0]["type"] == "polyhedron"
    assert len(doc["cells"][0]["connectivity"][0]) == 6
    assert s.boundary_faces == 10 and s.dropped_points == 1


def test_vtu_input_without_groups(tmp_path):
    pts, hexes, _, _ = two_hexes()
    p = tmp_path / "h.vtu"
    meshio.write(p, meshio.Mesh(pts, [("hexahedron", hexes)]))
    doc, s = gc.to_cells(p, tmp_path / "h.json", quiet=True, scale=0.001)
    check_document(doc)
    assert doc["patches"] == [] and s.default_faces == 10
    assert max(max(q) for q in doc["points"]) == pytest.approx(0.002)


def test_bad_cell_data_rejected():
    pts, hexes, _, _ = two_hexes()
    degenerate = [hexes[0][:7] + [hexes[0][0]]]
    with pytest.raises(gc.ConvertError, match="repeated vertex"):
        gc.mesh_to_cells(meshio.Mesh(pts, [("hexahedron", degenerate)]))
    with pytest.raises(gc.ConvertError, match="more than two cells"):
        gc.mesh_to_cells(meshio.Mesh(pts, [("tetra", [[0, 1, 3, 7], [0, 1, 3, 8], [0, 1, 3, 9]])]))
    with pytest.raises(gc.ConvertError, match="no cells"):
        gc.mesh_to_cells(meshio.Mesh(pts, []))


# --------------------------------------------------------------------------- granfoam binary, to-foam, from-foam


def fake_granfoam(tmp_path, vtu: Path | None = None) -> Path:
    """A stand-in granfoam that logs its arguments; for to-vtk it copies `vtu` into CASE/VTK."""
    log = tmp_path / "granfoam-args.txt"
    exe = tmp_path / "fake-granfoam"
    exe.write_text(
        "#!/bin/sh\n"
        f'printf "%s\\n" "$@" > "{log}"\n'
        'if [ "$1" = to-vtk ]; then mkdir -p "$3/VTK" && '
        + (f'cp "{vtu}" "$3/VTK/case_1.vtu"' if vtu else "true")
        + "; fi\n"
        'if [ "$1" = fail ]; then exit 3; fi\n'
    )
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    return exe


def test_find_granfoam(tmp_path, monkeypatch):
    exe = fake_granfoam(tmp_path)
    assert gc.find_granfoam(str(exe)) == exe
    with pytest.raises(gc.ConvertError, match="not an executable"):
        gc.find_granfoam(str(tmp_path / "missing"))
    monkeypatch.setenv("GRANFOAM", str(exe))
    assert gc.find_granfoam() == exe
    monkeypatch.setenv("GRANFOAM", str(tmp_path / "missing"))
    with pytest.raises(gc.ConvertError, match=r"\$GRANFOAM"):
        gc.find_granfoam()
    monkeypatch.delenv("GRANFOAM")
    monkeypatch.setattr(gc, "REPO", tmp_path / "norepo")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    with pytest.raises(gc.ConvertError, match="cannot find the granfoam binary"):
        gc.find_granfoam()
    (tmp_path / "norepo" / "target" / "debug").mkdir(parents=True)
    dbg = tmp_path / "norepo" / "target" / "debug" / "granfoam"
    shutil.copy(exe, dbg)
    assert gc.find_granfoam() == dbg


def test_system_files_created_once(tmp_path):
    made = gc.ensure_system_files(tmp_path)
    assert sorted(p.name for p in made) == ["controlDict", "fvSchemes", "fvSolution"]
    (tmp_path / "system" / "controlDict").write_text("mine")
    assert gc.ensure_system_files(tmp_path) == []
    assert (tmp_path / "system" / "controlDict").read_text() == "mine"
    assert "deltaT" in gc.SYSTEM_FILES["controlDict"]


def test_to_foam_runs_mesh_import(tet_box, tmp_path):
    exe = fake_granfoam(tmp_path)
    case = tmp_path / "case"
    keep = tmp_path / "kept.json"
    r = cli("to-foam", tet_box[0], case, "--granfoam", exe, "--json", keep)
    # the fake writes no polyMesh
    assert r.returncode == 1 and "lacks points, faces, owner, neighbour, boundary" in r.stderr
    pm = case / "constant" / "polyMesh"
    pm.mkdir(parents=True)
    for f in ("points", "faces", "owner", "neighbour", "boundary"):
        (pm / f).write_text("")
    r = cli("to-foam", tet_box[0], case, "--granfoam", exe, "--json", keep)
    assert r.returncode == 0, r.stderr
    args = (tmp_path / "granfoam-args.txt").read_text().split("\n")
    assert args[:5] == ["mesh", "import", str(keep), "-case", str(case)]
    assert load(keep)["format"] == "granfoam-cells"
    for f in ("controlDict", "fvSchemes", "fvSolution"):
        assert (case / "system" / f).is_file()


def test_to_foam_reports_granfoam_failure(tet_box, tmp_path):
    exe = tmp_path / "failing"
    exe.write_text("#!/bin/sh\necho \"error: unrecognized subcommand 'mesh'\" >&2\nexit 2\n")
    exe.chmod(0o755)
    r = cli("to-foam", tet_box[0], tmp_path / "case", "--granfoam", exe)
    assert r.returncode == 1
    assert "failed with exit status 2" in r.stderr and "may not have `mesh import`" in r.stderr
    r = cli("to-foam", tet_box[0], tmp_path / "case", "--granfoam", tmp_path / "nothing")
    assert r.returncode == 1 and "not an executable" in r.stderr


def test_from_foam(tmp_path):
    pts, hexes, _, _ = two_hexes()
    vtu = tmp_path / "src.vtu"
    meshio.write(vtu, meshio.Mesh(pts, [("hexahedron", hexes)], cell_data={"p": [np.array([1.0, 2.0])]}))
    exe = fake_granfoam(tmp_path, vtu)
    case = tmp_path / "case"
    (case / "constant" / "polyMesh").mkdir(parents=True)
    out = tmp_path / "out.vtu"
    r = cli("from-foam", case, out, "--granfoam", exe)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes() == vtu.read_bytes()
    assert (tmp_path / "granfoam-args.txt").read_text().split("\n")[:4] == ["to-vtk", "-case", str(case), "--latest"]
    for ext in ("vtk", "msh", "inp"):
        o = tmp_path / f"out.{ext}"
        r = cli("from-foam", case, o, "--granfoam", exe, "--time", "0.5")
        assert r.returncode == 0, r.stderr
        m = meshio.read(o)
        assert sum(len(b) for b in m.cells if b.type == "hexahedron") == 2
    assert (tmp_path / "granfoam-args.txt").read_text().split("\n")[:5] == ["to-vtk", "-case", str(case), "--time", "0.5"]
    r = cli("from-foam", tmp_path, out, "--granfoam", exe)
    assert r.returncode == 1 and "not an OpenFOAM case" in r.stderr
    empty = fake_granfoam(tmp_path, None)
    r = cli("from-foam", case, tmp_path / "o2.vtu", "--granfoam", empty)
    assert r.returncode == 1 and "wrote no .vtu" in r.stderr


# --------------------------------------------------------------------------- end to end with checkMesh

FOAM_BASHRC = Path(os.environ.get("FOAM_BASHRC", "/usr/share/openfoam/etc/bashrc"))


def _checkmesh_available():
    return FOAM_BASHRC.is_file() or shutil.which("checkMesh") is not None


def run_checkmesh(case: Path) -> str:
    if FOAM_BASHRC.is_file():
        cmd = (f'export WM_PROJECT_DIR="{FOAM_BASHRC.parent.parent}"; source "{FOAM_BASHRC}" >/dev/null 2>&1; '
               f'checkMesh -case "{case}"')
    else:
        cmd = f'checkMesh -case "{case}"'
    r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True)
    return r.stdout + r.stderr


def _real_granfoam():
    if not _checkmesh_available():
        pytest.skip("OpenFOAM's checkMesh is not installed (no /usr/share/openfoam/etc/bashrc, none on PATH)")
    try:
        return gc.find_granfoam()
    except gc.ConvertError as e:
        pytest.skip(f"granfoam binary not found: {e}")


def _stat(out: str, key: str) -> int:
    m = re.search(rf"^\s*{key}:\s+(\d+)", out, re.M)
    assert m, f"no '{key}' in checkMesh output:\n{out}"
    return int(m.group(1))


def test_gmsh_to_foam_checkmesh(tet_box, tmp_path):
    exe = _real_granfoam()
    path, n_tets = tet_box
    case = tmp_path / "case"
    r = cli("to-foam", path, case, "--granfoam", exe)
    assert r.returncode == 0, r.stdout + r.stderr
    out = run_checkmesh(case)
    assert "Mesh OK." in out, out
    assert _stat(out, "cells") == n_tets
    assert _stat(out, "tetrahedra") == n_tets
    assert _stat(out, "boundary patches") == 6
    assert _stat(out, "cell zones") == 1
    for name in BOX_FACES.values():
        assert re.search(rf"^\s*{name}\s+\d+\s+\d+\s+ok", out, re.M), f"patch {name} missing:\n{out}"


def test_extruded_to_foam_checkmesh(extruded, tmp_path):
    exe = _real_granfoam()
    path, counts = extruded
    case = tmp_path / "case"
    r = cli("to-foam", path, case, "--granfoam", exe)
    assert r.returncode == 0, r.stdout + r.stderr
    out = run_checkmesh(case)
    assert "Mesh OK." in out, out
    assert _stat(out, "hexahedra") == counts["Hexahedron"]
    assert _stat(out, "prisms") == counts["Prism"]
    assert _stat(out, "boundary patches") == 5
    assert _stat(out, "cell zones") == 2


# --------------------------------------------------------------------------- granfoam to-vtk, read by VTK

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("case_name", ["polyDual", "distorted3d", "cavity"])
def test_to_vtk_read_by_vtk(case_name, tmp_path):
    """granfoam to-vtk output (polyhedra included) is read by VTK's own reader with the
    cell count and total volume of OpenFOAM's checkMesh (golden data)."""
    vtk = pytest.importorskip("vtk", reason="vtk Python package not installed (converters/setup-venv.sh)")
    try:
        exe = gc.find_granfoam()
    except gc.ConvertError as e:
        pytest.skip(f"granfoam binary not found: {e}")
    golden = REPO / "tests" / "reference" / "golden" / case_name
    case = tmp_path / case_name
    shutil.copytree(golden / "polyMesh", case / "constant" / "polyMesh")
    r = subprocess.run([str(exe), "to-vtk", "-case", str(case)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    internal = case / "VTK" / f"{case_name}_0" / "internal.vtu"
    sys.path.insert(0, str(Path(__file__).parent))
    import check_vtu

    got = check_vtu.read_with_vtk(str(internal))
    ref = json.loads((golden / "checkmesh.json").read_text())
    assert got["n_cells"] == ref["mesh_stats"]["cells"]
    assert got["n_points"] == ref["mesh_stats"]["points"]
    tv = ref["geometry"]["total_volume"]
    # VTK integrates a polyhedron with warped faces differently from OpenFOAM (its volume is
    # close to the convex hull's), so polyhedral meshes agree to 1e-3, the others to 1e-9
    tol = 1e-3 if ref["cell_types"]["polyhedra"] else 1e-9
    assert abs(got["total_volume"] - tv) <= tol * tv, (got["total_volume"], tv)
    assert got["min_cell_volume"] > 0
    if ref["cell_types"]["polyhedra"]:
        assert got["cell_types"].get("polyhedron", 0) == ref["cell_types"]["polyhedra"], got["cell_types"]
    pvd = (case / "VTK" / f"{case_name}.pvd").read_text()
    assert "internal.vtu" in pvd and "boundary/" in pvd
