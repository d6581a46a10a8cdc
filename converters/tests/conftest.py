"""Shared fixtures: small gmsh meshes generated with the gmsh Python API."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

CONVERTERS = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(CONVERTERS))

gmsh = pytest.importorskip("gmsh", reason="gmsh Python package not installed (run converters/setup-venv.sh)")

#: physical surface names of the tet box, by (axis, side)
BOX_FACES = {
    (0, 0): "inlet",
    (0, 1): "outlet",
    (1, 0): "bottomWall",
    (1, 1): "topWall",
    (2, 0): "front",
    (2, 1): "back",
}


def _start():
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.Verbosity", 0)


def make_tet_box(path: Path, size=0.35, msh_version=4.1, binary=False, extra_surface=True, overlap=False,
                 save_all=None):
    """Unit cube meshed with tetrahedra: 6 named physical surfaces (BOX_FACES), a physical
    volume 'fluid'. With extra_surface, a separate meshed square (no volume) is added and
    everything is saved (Mesh.SaveAll, unless save_all=False), so the file holds points no
    volume cell uses."""
    _start()
    try:
        gmsh.model.add("box")
        occ = gmsh.model.occ
        occ.addBox(0, 0, 0, 1, 1, 1)
        if extra_surface:
            occ.addRectangle(3, 0, 0, 1, 1)
        occ.synchronize()
        vols = gmsh.model.getEntities(3)
        assert len(vols) == 1
        box_surfs = [s for _, s in gmsh.model.getBoundary(vols, oriented=False)]
        for s in box_surfs:
            c = occ.getCenterOfMass(2, s)
            for axis in range(3):
                for side in (0, 1):
                    if abs(c[axis] - side) < 1e-9 and all(
                        0 < c[a] < 1 for a in range(3) if a != axis
                    ):
                        gmsh.model.addPhysicalGroup(2, [s], name=BOX_FACES[(axis, side)])
        if overlap:
            gmsh.model.addPhysicalGroup(2, box_surfs[:2], name="overlapping")
        gmsh.model.addPhysicalGroup(3, [vols[0][1]], name="fluid")
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", size / 2)
        gmsh.option.setNumber("Mesh.SaveAll", 1 if (extra_surface if save_all is None else save_all) else 0)
        gmsh.model.mesh.generate(3)
        n_tets = sum(len(t) for et, t in zip(*gmsh.model.mesh.getElements(3)[:2]))
        gmsh.option.setNumber("Mesh.MshFileVersion", msh_version)
        gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return n_tets


def make_extruded(path: Path, layers=3):
    """A 2x1 rectangle: the left half meshed with transfinite quads, the right half with
    triangles, extruded by 1 in z with `layers` layers: hexahedra + wedges. Physical groups:
    'front' (z=0), 'back' (z=1), 'inlet' (x=0), 'outlet' (x=2), 'sideWalls' (y=0, y=1),
    volumes 'hexZone' and 'prismZone'."""
    _start()
    try:
        gmsh.model.add("ext")
        g = gmsh.model.geo
        p = [g.addPoint(x, y, 0, 0.25) for x, y in [(0, 0), (1, 0), (2, 0), (2, 1), (1, 1), (0, 1)]]
        l_b1, l_b2 = g.addLine(p[0], p[1]), g.addLine(p[1], p[2])
        l_r = g.addLine(p[2], p[3])
        l_t2, l_t1 = g.addLine(p[3], p[4]), g.addLine(p[4], p[5])
        l_l = g.addLine(p[5], p[0])
        l_m = g.addLine(p[1], p[4])
        s_left = g.addPlaneSurface([g.addCurveLoop([l_b1, l_m, l_t1, l_l])])
        s_right = g.addPlaneSurface([g.addCurveLoop([l_b2, l_r, l_t2, -l_m])])
        for c in (l_b1, l_m, l_t1, l_l):
            g.mesh.setTransfiniteCurve(c, 5)
        for c in (l_b2, l_t2, l_r):
            g.mesh.setTransfiniteCurve(c, 5)
        g.mesh.setTransfiniteSurface(s_left)
        g.mesh.setRecombine(2, s_left)
        out_l = g.extrude([(2, s_left)], 0, 0, 1, numElements=[layers], recombine=True)
        out_r = g.extrude([(2, s_right)], 0, 0, 1, numElements=[layers], recombine=True)
        g.synchronize()
        # out: [top, volume, lateral surfaces in the order of the curve loop]
        top_l, vol_l, lat_l = out_l[0][1], out_l[1][1], [d[1] for d in out_l[2:]]
        top_r, vol_r, lat_r = out_r[0][1], out_r[1][1], [d[1] for d in out_r[2:]]
        gmsh.model.addPhysicalGroup(2, [s_left, s_right], name="front")
        gmsh.model.addPhysicalGroup(2, [top_l, top_r], name="back")
        gmsh.model.addPhysicalGroup(2, [lat_l[3]], name="inlet")
        gmsh.model.addPhysicalGroup(2, [lat_r[1]], name="outlet")
        gmsh.model.addPhysicalGroup(2, [lat_l[0], lat_l[2], lat_r[0], lat_r[2]], name="sideWalls")
        gmsh.model.addPhysicalGroup(3, [vol_l], name="hexZone")
        gmsh.model.addPhysicalGroup(3, [vol_r], name="prismZone")
        gmsh.model.mesh.generate(3)
        counts = {}
        for et, tags in zip(*gmsh.model.mesh.getElements(3)[:2]):
            name = gmsh.model.mesh.getElementProperties(et)[0]
            counts[name.split()[0]] = counts.get(name.split()[0], 0) + len(tags)
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return counts


def make_2d(path: Path):
    _start()
    try:
        gmsh.model.add("flat")
        gmsh.model.occ.addRectangle(0, 0, 0, 1, 1)
        gmsh.model.occ.synchronize()
        gmsh.model.addPhysicalGroup(2, [1], name="surf")
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.3)
        gmsh.model.mesh.generate(2)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


def make_second_order(path: Path):
    _start()
    try:
        gmsh.model.add("o2")
        gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
        gmsh.model.occ.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.6)
        gmsh.model.mesh.generate(3)
        gmsh.model.mesh.setOrder(2)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


@pytest.fixture(scope="session")
def tet_box(tmp_path_factory):
    """(path, number of tetrahedra) of the tet box in gmsh 4.1 ASCII with SaveAll."""
    d = tmp_path_factory.mktemp("tetbox")
    p = d / "box.msh"
    n = make_tet_box(p)
    return p, n


@pytest.fixture(scope="session")
def extruded(tmp_path_factory):
    d = tmp_path_factory.mktemp("extruded")
    p = d / "ext.msh"
    counts = make_extruded(p)
    return p, counts
