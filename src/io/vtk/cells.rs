//! polyMesh cells as VTK cells.
//!
//! A cell whose faces are those of a tetrahedron (4 triangles), pyramid (1 quad, 4
//! triangles), wedge (2 triangles, 3 quads) or hexahedron (6 quads) gets the matching VTK
//! type with its vertices in VTK's order:
//!
//! * the base face (a hexahedron's or pyramid's quad, a wedge's or tetrahedron's triangle)
//!   is one of the cell's faces turned to point *into* the cell, so that (right-hand rule)
//!   its normal points at the opposite vertex or face;
//! * the opposite vertices follow, each joined by an edge to the base vertex of the same
//!   position (hexahedron `4` above `0`, wedge `3` above `0`), or the apex.
//!
//! The ordering found is then checked: every face of the cell, turned outward, must be one
//! of VTK's faces of that cell type with the same orientation (VTK's tables, all outward).
//! A cell failing the check, or of any other shape, becomes a VTK polyhedron (type 42)
//! described by its outward faces.

use crate::mesh::poly_mesh::PolyMesh;

/// VTK's empty cell (a polyMesh cell without faces).
pub const VTK_EMPTY_CELL: u8 = 0;
/// VTK's triangle.
pub const VTK_TRIANGLE: u8 = 5;
/// VTK's polygon.
pub const VTK_POLYGON: u8 = 7;
/// VTK's quadrilateral.
pub const VTK_QUAD: u8 = 9;
/// VTK's tetrahedron.
pub const VTK_TETRA: u8 = 10;
/// VTK's hexahedron.
pub const VTK_HEXAHEDRON: u8 = 12;
/// VTK's wedge (triangular prism).
pub const VTK_WEDGE: u8 = 13;
/// VTK's pyramid.
pub const VTK_PYRAMID: u8 = 14;
/// VTK's polyhedron.
pub const VTK_POLYHEDRON: u8 = 42;

// VTK's faces of each linear cell (vtkTetra, vtkPyramid, vtkWedge, vtkHexahedron of
// VTK 9.x), each with its normal pointing out of a positive-volume cell.
const TET_FACES: [&[u8]; 4] = [&[0, 1, 3], &[1, 2, 3], &[2, 0, 3], &[0, 2, 1]];
const PYRAMID_FACES: [&[u8]; 5] = [
    &[0, 3, 2, 1],
    &[0, 1, 4],
    &[1, 2, 4],
    &[2, 3, 4],
    &[3, 0, 4],
];
const WEDGE_FACES: [&[u8]; 5] = [
    &[0, 2, 1],
    &[3, 4, 5],
    &[0, 1, 4, 3],
    &[1, 2, 5, 4],
    &[2, 0, 3, 5],
];
const HEX_FACES: [&[u8]; 6] = [
    &[0, 4, 7, 3],
    &[1, 2, 6, 5],
    &[0, 1, 5, 4],
    &[3, 7, 6, 2],
    &[0, 3, 2, 1],
    &[4, 5, 6, 7],
];

/// The cells of a mesh in VTK's unstructured-grid form.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VtkCells {
    /// Point labels of all cells, concatenated (a polyhedron lists its distinct points).
    pub connectivity: Vec<u32>,
    /// End offset of each cell in `connectivity`.
    pub offsets: Vec<i64>,
    /// VTK cell type of each cell.
    pub types: Vec<u8>,
    /// VTK's polyhedron face stream: for each polyhedron `[n_faces, n_0, p.., n_1, p..,
    /// ...]` with outward faces and global point labels. Empty when there is no polyhedron.
    pub faces: Vec<u32>,
    /// End offset of each cell's face stream in `faces`, -1 for other cells. Empty when
    /// there is no polyhedron.
    pub face_offsets: Vec<i64>,
}

impl VtkCells {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.types.len()
    }
    /// True when there are no cells.
    pub fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
    /// Number of cells of VTK type `ty`.
    pub fn count(&self, ty: u8) -> usize {
        self.types.iter().filter(|&&t| t == ty).count()
    }
}

/// Check the addressing of `mesh` so that every label used is in range.
pub fn check_addressing(mesh: &PolyMesh) -> Result<(), String> {
    let nf = mesh.n_faces();
    if mesh.face_offsets.first().is_some_and(|&o| o != 0)
        || mesh.face_offsets.windows(2).any(|w| w[0] > w[1])
        || mesh.face_offsets.last().copied().unwrap_or(0) != mesh.face_points.len()
    {
        return Err("face offsets are not a valid compact list".into());
    }
    if mesh.owner.len() != nf {
        return Err(format!("{} owners for {nf} faces", mesh.owner.len()));
    }
    if mesh.neighbour.len() > nf {
        return Err(format!(
            "{} neighbours for {nf} faces",
            mesh.neighbour.len()
        ));
    }
    let n_cells = mesh.n_cells;
    if let Some(f) = mesh.owner.iter().position(|&c| c as usize >= n_cells) {
        return Err(format!(
            "face {f}: owner {} >= {n_cells} cells",
            mesh.owner[f]
        ));
    }
    if let Some(f) = mesh.neighbour.iter().position(|&c| c as usize >= n_cells) {
        return Err(format!(
            "face {f}: neighbour {} >= {n_cells} cells",
            mesh.neighbour[f]
        ));
    }
    let np = mesh.n_points();
    if let Some(i) = mesh.face_points.iter().position(|&p| p as usize >= np) {
        return Err(format!("face point {} >= {np} points", mesh.face_points[i]));
    }
    for p in &mesh.patches {
        if p.start + p.size > nf {
            return Err(format!(
                "patch '{}': faces {}..{} beyond the {nf} faces",
                p.name,
                p.start,
                p.start + p.size
            ));
        }
    }
    Ok(())
}

/// Cell to face addressing in compact form: cell `c`'s faces are
/// `faces[start[c]..start[c + 1]]`, in increasing face order.
struct CellFaces {
    start: Vec<usize>,
    faces: Vec<u32>,
}

fn cell_faces(mesh: &PolyMesh) -> CellFaces {
    let n_int = mesh.n_internal_faces();
    let mut start = vec![0usize; mesh.n_cells + 1];
    for &o in &mesh.owner {
        start[o as usize + 1] += 1;
    }
    for &n in &mesh.neighbour {
        start[n as usize + 1] += 1;
    }
    for c in 0..mesh.n_cells {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut faces = vec![0u32; start[mesh.n_cells]];
    for f in 0..mesh.n_faces() {
        let o = mesh.owner[f] as usize;
        faces[fill[o]] = f as u32;
        fill[o] += 1;
        if f < n_int {
            let n = mesh.neighbour[f] as usize;
            faces[fill[n]] = f as u32;
            fill[n] += 1;
        }
    }
    CellFaces { start, faces }
}

/// Point `k` of face `pts` seen from a cell: as stored for the owner, reversed
/// (`p0, p_{n-1}, ..., p1`) for the neighbour, so that the normal points out of the cell.
#[inline]
fn outward(pts: &[u32], flip: bool, k: usize) -> u32 {
    if flip {
        pts[(pts.len() - k) % pts.len()]
    } else {
        pts[k]
    }
}

/// Classify cell `cell` (faces `faces`) and find its VTK vertex order. Returns the VTK type
/// and the number of vertices written to `order`, or `None` for a polyhedron.
fn classify(
    mesh: &PolyMesh,
    cell: u32,
    faces: &[u32],
    order: &mut [u32; 8],
) -> Option<(u8, usize)> {
    let (mut n_tri, mut n_quad) = (0, 0);
    for &f in faces {
        match mesh.face(f as usize).len() {
            3 => n_tri += 1,
            4 => n_quad += 1,
            _ => return None,
        }
    }
    let (ty, n_pts, table, base_size): (u8, usize, &[&[u8]], usize) =
        match (faces.len(), n_tri, n_quad) {
            (4, 4, 0) => (VTK_TETRA, 4, &TET_FACES, 3),
            (5, 4, 1) => (VTK_PYRAMID, 5, &PYRAMID_FACES, 4),
            (5, 2, 3) => (VTK_WEDGE, 6, &WEDGE_FACES, 3),
            (6, 0, 6) => (VTK_HEXAHEDRON, 8, &HEX_FACES, 4),
            _ => return None,
        };
    let base_face = *faces
        .iter()
        .find(|&&f| mesh.face(f as usize).len() == base_size)?;
    let pts = mesh.face(base_face as usize);
    // Inward orientation: the outward sequence reversed.
    let inward_flip = mesh.owner[base_face as usize] == cell;
    for (k, o) in order[..base_size].iter_mut().enumerate() {
        *o = outward(pts, inward_flip, k);
    }
    let (base, rest) = order.split_at_mut(base_size);
    match ty {
        VTK_TETRA | VTK_PYRAMID => {
            rest[0] = faces
                .iter()
                .filter(|&&f| f != base_face)
                .flat_map(|&f| mesh.face(f as usize))
                .copied()
                .find(|p| !base.contains(p))?;
        }
        _ => {
            // Each base vertex's edge-neighbour off the base.
            for i in 0..base_size {
                let b = base[i];
                rest[i] = faces.iter().filter(|&&f| f != base_face).find_map(|&f| {
                    let q = mesh.face(f as usize);
                    let n = q.len();
                    let k = q.iter().position(|&p| p == b)?;
                    [q[(k + 1) % n], q[(k + n - 1) % n]]
                        .into_iter()
                        .find(|p| !base.contains(p))
                })?;
            }
        }
    }
    let order = &order[..n_pts];
    if (1..n_pts).any(|i| order[..i].contains(&order[i])) {
        return None;
    }
    matches_table(mesh, cell, faces, order, table).then_some((ty, n_pts))
}

/// True when the outward faces of the cell are exactly VTK's faces `table` of vertex order
/// `order`, orientation included.
fn matches_table(
    mesh: &PolyMesh,
    cell: u32,
    faces: &[u32],
    order: &[u32],
    table: &[&[u8]],
) -> bool {
    let mut used = 0u32;
    for &f in faces {
        let pts = mesh.face(f as usize);
        let flip = mesh.owner[f as usize] != cell;
        let n = pts.len();
        let mut local = [0u8; 4];
        for (k, l) in local[..n].iter_mut().enumerate() {
            match order.iter().position(|&p| p == outward(pts, flip, k)) {
                Some(i) => *l = i as u8,
                None => return false,
            }
        }
        let local = &local[..n];
        let hit = table.iter().enumerate().position(|(t, canon)| {
            used & (1 << t) == 0 && canon.len() == n && is_rotation(local, canon)
        });
        match hit {
            Some(t) => used |= 1 << t,
            None => return false,
        }
    }
    used.count_ones() as usize == table.len()
}

/// True when `a` is a cyclic rotation of `b` (same length).
fn is_rotation(a: &[u8], b: &[u8]) -> bool {
    let n = b.len();
    match b.iter().position(|&x| x == a[0]) {
        Some(s) => (0..n).all(|k| a[k] == b[(s + k) % n]),
        None => false,
    }
}

/// The cells of `mesh` as VTK cells. With `polyhedra_only`, every cell with faces is
/// written as a polyhedron. Fails when the mesh addressing is inconsistent.
pub fn vtk_cells(mesh: &PolyMesh, polyhedra_only: bool) -> Result<VtkCells, String> {
    check_addressing(mesh)?;
    let cf = cell_faces(mesh);
    let n = mesh.n_cells;
    let mut out = VtkCells {
        connectivity: Vec::with_capacity(cf.faces.len() + n),
        offsets: Vec::with_capacity(n),
        types: Vec::with_capacity(n),
        faces: Vec::new(),
        face_offsets: Vec::with_capacity(n),
    };
    let mut order = [0u32; 8];
    let mut scratch: Vec<u32> = Vec::new();
    let mut any_polyhedron = false;
    for c in 0..n {
        let faces = &cf.faces[cf.start[c]..cf.start[c + 1]];
        let shape = if polyhedra_only || faces.is_empty() {
            None
        } else {
            classify(mesh, c as u32, faces, &mut order)
        };
        match shape {
            Some((ty, np)) => {
                out.connectivity.extend_from_slice(&order[..np]);
                out.types.push(ty);
                out.face_offsets.push(-1);
            }
            None if faces.is_empty() => {
                out.types.push(VTK_EMPTY_CELL);
                out.face_offsets.push(-1);
            }
            None => {
                any_polyhedron = true;
                out.faces.push(faces.len() as u32);
                scratch.clear();
                for &f in faces {
                    let pts = mesh.face(f as usize);
                    let flip = mesh.owner[f as usize] != c as u32;
                    out.faces.push(pts.len() as u32);
                    out.faces
                        .extend((0..pts.len()).map(|k| outward(pts, flip, k)));
                    scratch.extend_from_slice(pts);
                }
                scratch.sort_unstable();
                scratch.dedup();
                out.connectivity.extend_from_slice(&scratch);
                out.types.push(VTK_POLYHEDRON);
                out.face_offsets.push(out.faces.len() as i64);
            }
        }
        out.offsets.push(out.connectivity.len() as i64);
    }
    if !any_polyhedron {
        out.face_offsets = Vec::new();
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::mesh::poly_mesh::{Patch, Vec3};
    use std::collections::HashMap;

    /// Build a polyMesh from cells given as lists of outward faces. Shared faces (same
    /// point set) become internal faces owned by the lower cell, in upper-triangular
    /// order; the others form one patch `walls`.
    pub(crate) fn mesh_from_cells(points: Vec<Vec3>, cells: &[Vec<Vec<u32>>]) -> PolyMesh {
        let key = |f: &[u32]| {
            let mut k = f.to_vec();
            k.sort_unstable();
            k
        };
        let mut seen: HashMap<Vec<u32>, (usize, usize)> = HashMap::new();
        let mut internal = Vec::new(); // (owner, neighbour, face as seen by owner)
        for (c, faces) in cells.iter().enumerate() {
            for (i, f) in faces.iter().enumerate() {
                match seen.remove(&key(f)) {
                    Some((oc, oi)) => internal.push((oc, c, cells[oc][oi].clone())),
                    None => {
                        seen.insert(key(f), (c, i));
                    }
                }
            }
        }
        internal.sort_by_key(|&(o, n, _)| (o, n));
        let mut boundary: Vec<(usize, Vec<u32>)> = seen
            .into_values()
            .map(|(c, i)| (c, cells[c][i].clone()))
            .collect();
        boundary.sort();
        let mut m = PolyMesh {
            points,
            n_cells: cells.len(),
            face_offsets: vec![0],
            ..Default::default()
        };
        for (o, n, f) in &internal {
            m.face_points.extend_from_slice(f);
            m.face_offsets.push(m.face_points.len());
            m.owner.push(*o as u32);
            m.neighbour.push(*n as u32);
        }
        for (o, f) in &boundary {
            m.face_points.extend_from_slice(f);
            m.face_offsets.push(m.face_points.len());
            m.owner.push(*o as u32);
        }
        m.patches.push(Patch {
            name: "walls".into(),
            patch_type: "wall".into(),
            start: internal.len(),
            size: boundary.len(),
            extra: Default::default(),
        });
        m
    }

    /// Outward faces of a hexahedron with vertices in VTK order.
    pub(crate) fn hex_faces(v: [u32; 8]) -> Vec<Vec<u32>> {
        HEX_FACES
            .iter()
            .map(|f| f.iter().map(|&i| v[i as usize]).collect())
            .collect()
    }

    /// `nx * ny * nz` unit-spaced hexahedra, scaled by `h`, points deformed by `warp`.
    pub(crate) fn hex_block(n: [usize; 3], h: f64, warp: impl Fn(Vec3) -> Vec3) -> PolyMesh {
        let [nx, ny, nz] = n;
        let pid = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + (ny + 1) * k)) as u32;
        let mut points = Vec::new();
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    points.push(warp(Vec3::new(i as f64, j as f64, k as f64) * h));
                }
            }
        }
        let mut cells = Vec::new();
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    cells.push(hex_faces([
                        pid(i, j, k),
                        pid(i + 1, j, k),
                        pid(i + 1, j + 1, k),
                        pid(i, j + 1, k),
                        pid(i, j, k + 1),
                        pid(i + 1, j, k + 1),
                        pid(i + 1, j + 1, k + 1),
                        pid(i, j + 1, k + 1),
                    ]));
                }
            }
        }
        mesh_from_cells(points, &cells)
    }

    /// How [`split_block`] fills each hexahedron of a block.
    #[derive(Clone, Copy, Debug)]
    pub(crate) enum Split {
        /// One hexahedron.
        Hex,
        /// Six tetrahedra around the diagonal 0-6 (conforming between cubes).
        Tet,
        /// Two wedges split by the diagonal plane 0-2-6-4.
        Wedge,
        /// Six pyramids around an added centre point.
        Pyramid,
    }

    /// An `n` block of unit cubes scaled by `h`, each split as `split`, points mapped by
    /// `warp` (centre points of pyramids: the mean of the warped corners).
    pub(crate) fn split_block(
        n: [usize; 3],
        h: f64,
        split: Split,
        warp: impl Fn(Vec3) -> Vec3,
    ) -> PolyMesh {
        let [nx, ny, nz] = n;
        let pid = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + (ny + 1) * k)) as u32;
        let mut points = Vec::new();
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    points.push(warp(Vec3::new(i as f64, j as f64, k as f64) * h));
                }
            }
        }
        // Kuhn tetrahedra, oriented on the unit cube (the same for every cube).
        let unit: Vec<Vec3> = (0..8)
            .map(|c| {
                let b = [[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.]][c % 4];
                Vec3::new(b[0], b[1], (c / 4) as f64)
            })
            .collect();
        let ring = [1usize, 2, 3, 7, 4, 5];
        let tets: Vec<[usize; 4]> = (0..6)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % 6]);
                let t = [0, a, b, 6];
                let q: Vec<Vec3> = t.iter().map(|&x| unit[x]).collect();
                if vtk_affine_volume(VTK_TETRA, &q) > 0.0 {
                    t
                } else {
                    [0, b, a, 6]
                }
            })
            .collect();
        let mut cells = Vec::new();
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let v = [
                        pid(i, j, k),
                        pid(i + 1, j, k),
                        pid(i + 1, j + 1, k),
                        pid(i, j + 1, k),
                        pid(i, j, k + 1),
                        pid(i + 1, j, k + 1),
                        pid(i + 1, j + 1, k + 1),
                        pid(i, j + 1, k + 1),
                    ];
                    match split {
                        Split::Hex => cells.push(hex_faces(v)),
                        Split::Tet => {
                            for t in &tets {
                                let ids: Vec<u32> = t.iter().map(|&x| v[x]).collect();
                                cells.push(table_faces(&TET_FACES, &ids));
                            }
                        }
                        Split::Wedge => {
                            cells.push(table_faces(
                                &WEDGE_FACES,
                                &[v[0], v[1], v[2], v[4], v[5], v[6]],
                            ));
                            cells.push(table_faces(
                                &WEDGE_FACES,
                                &[v[0], v[2], v[3], v[4], v[6], v[7]],
                            ));
                        }
                        Split::Pyramid => {
                            let c = points.len() as u32;
                            let ctr = v.iter().map(|&p| points[p as usize]).sum::<Vec3>() / 8.0;
                            points.push(ctr);
                            for f in hex_faces(v) {
                                let b: Vec<u32> = f.iter().rev().copied().collect();
                                cells.push(table_faces(
                                    &PYRAMID_FACES,
                                    &[b[0], b[1], b[2], b[3], c],
                                ));
                            }
                        }
                    }
                }
            }
        }
        mesh_from_cells(points, &cells)
    }

    /// A honeycomb of hexagonal prisms (polyhedra of 8 faces): hexagons of circumradius 1
    /// on a `n x n` rhombus of axial coordinates, extruded over `layers` unit layers.
    pub(crate) fn honeycomb(n: i32, layers: u32) -> PolyMesh {
        let mut key_to_id: HashMap<(i64, i64), u32> = HashMap::new();
        let mut xy: Vec<(f64, f64)> = Vec::new();
        let mut hexagons = Vec::new();
        for q in 0..n {
            for r in 0..n {
                let cx = 3f64.sqrt() * (q as f64 + r as f64 / 2.0);
                let cy = 1.5 * r as f64;
                let ring: Vec<u32> = (0..6)
                    .map(|k| {
                        let a = (60.0 * k as f64 + 30.0).to_radians();
                        let (x, y) = (cx + a.cos(), cy + a.sin());
                        let key = ((x * 1e6).round() as i64, (y * 1e6).round() as i64);
                        *key_to_id.entry(key).or_insert_with(|| {
                            xy.push((x, y));
                            (xy.len() - 1) as u32
                        })
                    })
                    .collect();
                hexagons.push(ring); // counter-clockwise seen from +z
            }
        }
        let np = xy.len() as u32;
        let mut points = Vec::new();
        for l in 0..=layers {
            points.extend(xy.iter().map(|&(x, y)| Vec3::new(x, y, l as f64)));
        }
        let mut cells = Vec::new();
        for l in 0..layers {
            for h in &hexagons {
                let lo: Vec<u32> = h.iter().map(|&p| p + l * np).collect();
                let hi: Vec<u32> = h.iter().map(|&p| p + (l + 1) * np).collect();
                let mut faces = vec![lo.iter().rev().copied().collect(), hi.clone()];
                for k in 0..6 {
                    let k1 = (k + 1) % 6;
                    faces.push(vec![lo[k], lo[k1], hi[k1], hi[k]]);
                }
                cells.push(faces);
            }
        }
        mesh_from_cells(points, &cells)
    }

    #[test]
    fn split_blocks_and_honeycomb() {
        for (split, ty, per) in [
            (Split::Hex, VTK_HEXAHEDRON, 1),
            (Split::Tet, VTK_TETRA, 6),
            (Split::Wedge, VTK_WEDGE, 2),
            (Split::Pyramid, VTK_PYRAMID, 6),
        ] {
            let m = split_block([2, 2, 2], 0.5, split, affine);
            let vc = vtk_cells(&m, false).unwrap();
            assert_eq!(vc.count(ty), 8 * per, "{split:?}");
            check_volumes(&m, &vc);
        }
        let m = honeycomb(3, 2);
        let vc = vtk_cells(&m, false).unwrap();
        assert_eq!(vc.count(VTK_POLYHEDRON), 18);
        let area = 1.5 * 3f64.sqrt();
        for c in 0..18 {
            assert!((polymesh_cell_volume(&m, c) - area).abs() < 1e-12);
        }
    }

    /// Signed volume of a polyMesh cell from its outward faces (divergence theorem, faces
    /// fanned around their centroid).
    pub(crate) fn polymesh_cell_volume(m: &PolyMesh, c: usize) -> f64 {
        let mut v = 0.0;
        for f in 0..m.n_faces() {
            let sign = if m.owner[f] as usize == c {
                1.0
            } else if f < m.n_internal_faces() && m.neighbour[f] as usize == c {
                -1.0
            } else {
                continue;
            };
            let pts: Vec<Vec3> = m.face(f).iter().map(|&p| m.points[p as usize]).collect();
            let ctr = pts.iter().sum::<Vec3>() / pts.len() as f64;
            for k in 0..pts.len() {
                let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                v += sign * ctr.dot(&a.cross(&b)) / 6.0;
            }
        }
        v
    }

    /// Signed volume of a VTK cell from its vertices, through the Jacobian of VTK's
    /// parametric coordinates at vertex 0 (exact for affine cells): independent of the face
    /// tables above.
    pub(crate) fn vtk_affine_volume(ty: u8, p: &[Vec3]) -> f64 {
        let det = |a: Vec3, b: Vec3, c: Vec3| a.cross(&b).dot(&c);
        match ty {
            // pcoords 0:(0,0,0) 1:(1,0,0) 2:(0,1,0) 3:(0,0,1)
            VTK_TETRA => det(p[1] - p[0], p[2] - p[0], p[3] - p[0]) / 6.0,
            // 0:(0,0,0) 1:(1,0,0) 3:(0,1,0) 4:(0,0,1) apex
            VTK_PYRAMID => det(p[1] - p[0], p[3] - p[0], p[4] - p[0]) / 3.0,
            // 0:(0,0,0) 1:(1,0,0) 2:(0,1,0) 3:(0,0,1)
            VTK_WEDGE => det(p[1] - p[0], p[2] - p[0], p[3] - p[0]) / 2.0,
            // 0:(0,0,0) 1:(1,0,0) 3:(0,1,0) 4:(0,0,1)
            VTK_HEXAHEDRON => det(p[1] - p[0], p[3] - p[0], p[4] - p[0]),
            _ => panic!("type {ty}"),
        }
    }

    fn cell_points(m: &PolyMesh, cells: &VtkCells, c: usize) -> Vec<Vec3> {
        let s = if c == 0 {
            0
        } else {
            cells.offsets[c - 1] as usize
        };
        cells.connectivity[s..cells.offsets[c] as usize]
            .iter()
            .map(|&p| m.points[p as usize])
            .collect()
    }

    /// Check every standard cell: affine VTK volume equals the polyMesh volume (> 0).
    fn check_volumes(m: &PolyMesh, cells: &VtkCells) {
        for c in 0..m.n_cells {
            let want = polymesh_cell_volume(m, c);
            assert!(want > 0.0, "cell {c} inverted in the test mesh");
            if cells.types[c] == VTK_POLYHEDRON {
                continue;
            }
            let got = vtk_affine_volume(cells.types[c], &cell_points(m, cells, c));
            assert!(
                (got - want).abs() < 1e-12 * want.max(1.0),
                "cell {c}: {got} vs {want}"
            );
        }
    }

    /// An affine map with shear and a reflection-free positive determinant.
    pub(crate) fn affine(p: Vec3) -> Vec3 {
        Vec3::new(
            2.0 * p.x + 0.3 * p.y - 0.2 * p.z + 1.0,
            0.1 * p.x + 1.5 * p.y + 0.25 * p.z - 2.0,
            -0.2 * p.x + 0.1 * p.y + 0.8 * p.z,
        )
    }

    /// Unit cube points in VTK hexahedron order, mapped by `affine`.
    fn cube() -> Vec<Vec3> {
        [
            [0., 0., 0.],
            [1., 0., 0.],
            [1., 1., 0.],
            [0., 1., 0.],
            [0., 0., 1.],
            [1., 0., 1.],
            [1., 1., 1.],
            [0., 1., 1.],
        ]
        .iter()
        .map(|c| affine(Vec3::new(c[0], c[1], c[2])))
        .collect()
    }

    fn table_faces(table: &[&[u8]], v: &[u32]) -> Vec<Vec<u32>> {
        table
            .iter()
            .map(|f| f.iter().map(|&i| v[i as usize]).collect())
            .collect()
    }

    /// Every variant of one cell: each face rotated to start at each of its points, the
    /// faces in forward or reverse order.
    fn variants(faces: &[Vec<u32>]) -> Vec<Vec<Vec<u32>>> {
        let mut out = Vec::new();
        for r in 0..4 {
            for rev in [false, true] {
                let mut fs: Vec<Vec<u32>> = faces
                    .iter()
                    .map(|f| {
                        let mut f = f.clone();
                        let n = f.len();
                        f.rotate_left(r % n);
                        f
                    })
                    .collect();
                if rev {
                    fs.reverse();
                }
                out.push(fs);
            }
        }
        out
    }

    /// A single standard cell in many presentations (face start points, face order).
    fn check_single_shape(ty: u8, n_pts: usize, table: &[&[u8]]) {
        let pts = cube();
        // Shape vertices inside the cube, VTK order, positive volume.
        let v: Vec<u32> = match ty {
            VTK_HEXAHEDRON => (0..8).collect(),
            VTK_WEDGE => vec![0, 1, 3, 4, 5, 7],
            VTK_PYRAMID => vec![0, 1, 2, 3, 6],
            VTK_TETRA => vec![0, 1, 3, 4],
            _ => unreachable!(),
        };
        assert_eq!(v.len(), n_pts);
        let faces = table_faces(table, &v);
        for cell_faces in variants(&faces) {
            let m = mesh_from_cells(pts.clone(), std::slice::from_ref(&cell_faces));
            let cells = vtk_cells(&m, false).unwrap();
            assert_eq!(cells.types, vec![ty]);
            assert!(cells.faces.is_empty() && cells.face_offsets.is_empty());
            check_volumes(&m, &cells);
        }
    }

    #[test]
    fn single_cells_of_each_shape() {
        check_single_shape(VTK_HEXAHEDRON, 8, &HEX_FACES);
        check_single_shape(VTK_WEDGE, 6, &WEDGE_FACES);
        check_single_shape(VTK_PYRAMID, 5, &PYRAMID_FACES);
        check_single_shape(VTK_TETRA, 4, &TET_FACES);
    }

    #[test]
    fn vtk_tables_are_outward_for_positive_cells() {
        // Cross-check the face tables against the parametric volume: unit reference cells.
        type Reference<'a> = (u8, &'a [&'a [u8]], Vec<[f64; 3]>);
        let refs: [Reference; 4] = [
            (
                VTK_TETRA,
                &TET_FACES,
                vec![[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]],
            ),
            (
                VTK_PYRAMID,
                &PYRAMID_FACES,
                vec![
                    [0., 0., 0.],
                    [1., 0., 0.],
                    [1., 1., 0.],
                    [0., 1., 0.],
                    [0., 0., 1.],
                ],
            ),
            (
                VTK_WEDGE,
                &WEDGE_FACES,
                vec![
                    [0., 0., 0.],
                    [1., 0., 0.],
                    [0., 1., 0.],
                    [0., 0., 1.],
                    [1., 0., 1.],
                    [0., 1., 1.],
                ],
            ),
            (
                VTK_HEXAHEDRON,
                &HEX_FACES,
                vec![
                    [0., 0., 0.],
                    [1., 0., 0.],
                    [1., 1., 0.],
                    [0., 1., 0.],
                    [0., 0., 1.],
                    [1., 0., 1.],
                    [1., 1., 1.],
                    [0., 1., 1.],
                ],
            ),
        ];
        for (ty, table, pc) in refs {
            let pts: Vec<Vec3> = pc.iter().map(|c| Vec3::new(c[0], c[1], c[2])).collect();
            let ids: Vec<u32> = (0..pts.len() as u32).collect();
            let m = mesh_from_cells(pts.clone(), &[table_faces(table, &ids)]);
            let v = polymesh_cell_volume(&m, 0);
            assert!(
                (v - vtk_affine_volume(ty, &pts)).abs() < 1e-14,
                "type {ty}: {v}"
            );
        }
    }

    #[test]
    fn hex_block_internal_faces_and_neighbours() {
        let m = hex_block([3, 2, 2], 0.5, affine);
        let cells = vtk_cells(&m, false).unwrap();
        assert_eq!(cells.count(VTK_HEXAHEDRON), 12);
        assert!(m.n_internal_faces() > 0);
        check_volumes(&m, &cells);
        assert_eq!(*cells.offsets.last().unwrap(), 8 * 12);
    }

    /// A cube split into 6 tetrahedra around its main diagonal 0-6.
    #[test]
    fn tet_mesh() {
        let pts = cube();
        let ring = [1u32, 2, 3, 7, 4, 5];
        let mut cells = Vec::new();
        for i in 0..6 {
            let (a, b) = (ring[i], ring[(i + 1) % 6]);
            // Orient (0, a, b, 6) positively.
            let v = if vtk_affine_volume(
                VTK_TETRA,
                &[pts[0], pts[a as usize], pts[b as usize], pts[6]],
            ) > 0.0
            {
                [0, a, b, 6]
            } else {
                [0, b, a, 6]
            };
            cells.push(table_faces(&TET_FACES, &v));
        }
        let m = mesh_from_cells(pts, &cells);
        let vc = vtk_cells(&m, false).unwrap();
        assert_eq!(vc.count(VTK_TETRA), 6);
        check_volumes(&m, &vc);
        let total: f64 = (0..6).map(|c| polymesh_cell_volume(&m, c)).sum();
        let want = vtk_affine_volume(VTK_HEXAHEDRON, &cube());
        assert!((total - want).abs() < 1e-12);
    }

    /// Two cubes side by side along x: cube A (x 0..1) split into 2 wedges, cube B
    /// (x 1..2) into 6 pyramids around its centre; plus a hexahedron on top of A whose
    /// bottom face is split in two triangles by A's wedge diagonal -> a polyhedron.
    /// Points mapped by `affine`.
    pub(crate) fn mixed_mesh() -> PolyMesh {
        let mut pts: Vec<Vec3> = Vec::new();
        for k in 0..3 {
            for j in 0..2 {
                for i in 0..3 {
                    pts.push(affine(Vec3::new(i as f64, j as f64, k as f64)));
                }
            }
        }
        let p = |i: u32, j: u32, k: u32| i + 3 * (j + 2 * k);
        let centre = pts.len() as u32;
        pts.push(affine(Vec3::new(1.5, 0.5, 0.5)));
        let a = [
            p(0, 0, 0),
            p(1, 0, 0),
            p(1, 1, 0),
            p(0, 1, 0),
            p(0, 0, 1),
            p(1, 0, 1),
            p(1, 1, 1),
            p(0, 1, 1),
        ];
        let b = [
            p(1, 0, 0),
            p(2, 0, 0),
            p(2, 1, 0),
            p(1, 1, 0),
            p(1, 0, 1),
            p(2, 0, 1),
            p(2, 1, 1),
            p(1, 1, 1),
        ];
        let top = [
            p(0, 0, 1),
            p(1, 0, 1),
            p(1, 1, 1),
            p(0, 1, 1),
            p(0, 0, 2),
            p(1, 0, 2),
            p(1, 1, 2),
            p(0, 1, 2),
        ];
        let mut cells = Vec::new();
        // Wedges: split A by the vertical diagonal plane through a0-a2 / a4-a6; their
        // triangles are A's bottom and top faces.
        cells.push(table_faces(
            &WEDGE_FACES,
            &[a[0], a[1], a[2], a[4], a[5], a[6]],
        ));
        cells.push(table_faces(
            &WEDGE_FACES,
            &[a[0], a[2], a[3], a[4], a[6], a[7]],
        ));
        // Pyramids of B: each outward face of B as base, reversed to point inwards.
        for f in hex_faces(b) {
            let base: Vec<u32> = f.iter().rev().copied().collect();
            cells.push(table_faces(
                &PYRAMID_FACES,
                &[base[0], base[1], base[2], base[3], centre],
            ));
        }
        // The top hexahedron with its bottom split into the two wedges' top triangles.
        let mut faces = hex_faces(top);
        let bottom = faces.remove(4);
        assert_eq!(bottom, vec![top[0], top[3], top[2], top[1]]);
        faces.push(vec![top[0], top[2], top[1]]);
        faces.push(vec![top[0], top[3], top[2]]);
        cells.push(faces);
        mesh_from_cells(pts, &cells)
    }

    /// Wedges, pyramids and a polyhedron in one mesh.
    #[test]
    fn mixed_mesh_cells() {
        let m = mixed_mesh();
        let vc = vtk_cells(&m, false).unwrap();
        assert_eq!(vc.count(VTK_WEDGE), 2);
        assert_eq!(vc.count(VTK_PYRAMID), 6);
        assert_eq!(vc.count(VTK_POLYHEDRON), 1);
        check_volumes(&m, &vc);
        // Polyhedron: 7 faces, 8 distinct points; face offsets -1 except the last cell.
        assert_eq!(vc.types[8], VTK_POLYHEDRON);
        assert_eq!(vc.offsets[8] - vc.offsets[7], 8);
        assert_eq!(&vc.face_offsets[..8], &[-1; 8]);
        assert_eq!(vc.face_offsets[8] as usize, vc.faces.len());
        assert_eq!(vc.faces[0], 7);
        assert_eq!(vc.faces.len(), 1 + 5 * 5 + 2 * 4);
        // The polyhedron's faces are outward: divergence volume from the stream > 0.
        let mut at = 1;
        let mut vol = 0.0;
        for _ in 0..vc.faces[0] {
            let n = vc.faces[at] as usize;
            let q: Vec<Vec3> = vc.faces[at + 1..at + 1 + n]
                .iter()
                .map(|&i| m.points[i as usize])
                .collect();
            at += n + 1;
            let ctr = q.iter().sum::<Vec3>() / n as f64;
            for k in 0..n {
                vol += ctr.dot(&q[k].cross(&q[(k + 1) % n])) / 6.0;
            }
        }
        assert!((vol - polymesh_cell_volume(&m, 8)).abs() < 1e-12, "{vol}");
    }

    #[test]
    fn polyhedra_only_and_other_shapes() {
        let m = hex_block([2, 1, 1], 1.0, |p| p);
        let vc = vtk_cells(&m, true).unwrap();
        assert_eq!(vc.types, vec![VTK_POLYHEDRON; 2]);
        assert_eq!(vc.face_offsets, vec![31, 62]);
        // A pentagonal prism (7 faces) is a polyhedron.
        let mut pts = Vec::new();
        for z in [0.0, 1.0] {
            for i in 0..5 {
                let a = i as f64 * std::f64::consts::TAU / 5.0;
                pts.push(Vec3::new(a.cos(), a.sin(), z));
            }
        }
        let mut faces = vec![vec![0, 4, 3, 2, 1], vec![5, 6, 7, 8, 9]];
        for i in 0..5u32 {
            let j = (i + 1) % 5;
            faces.push(vec![i, j, j + 5, i + 5]);
        }
        let m = mesh_from_cells(pts, &[faces]);
        assert!(polymesh_cell_volume(&m, 0) > 0.0);
        let vc = vtk_cells(&m, false).unwrap();
        assert_eq!(vc.types, vec![VTK_POLYHEDRON]);
        assert_eq!(vc.connectivity, (0..10).collect::<Vec<u32>>());
    }

    #[test]
    fn inconsistent_faces_fall_back_to_polyhedron() {
        // A hexahedron with one face turned inwards is not a valid VTK hexahedron.
        let mut faces = hex_faces([0, 1, 2, 3, 4, 5, 6, 7]);
        faces[2].reverse();
        let m = mesh_from_cells(cube(), &[faces]);
        let vc = vtk_cells(&m, false).unwrap();
        assert_eq!(vc.types, vec![VTK_POLYHEDRON]);
        // A "hexahedron" of 6 quads over 10 points (not closed) likewise.
        let mut faces = hex_faces([0, 1, 2, 3, 4, 5, 6, 7]);
        faces[5] = vec![8, 9, 6, 7];
        let mut pts = cube();
        pts.push(Vec3::new(5.0, 5.0, 5.0));
        pts.push(Vec3::new(6.0, 5.0, 5.0));
        let m = mesh_from_cells(pts, &[faces]);
        assert_eq!(vtk_cells(&m, false).unwrap().types, vec![VTK_POLYHEDRON]);
    }

    #[test]
    fn bad_addressing_is_an_error() {
        let mut m = hex_block([1, 1, 1], 1.0, |p| p);
        m.face_points[3] = 99;
        assert!(vtk_cells(&m, false).unwrap_err().contains("99"));
        let mut m = hex_block([1, 1, 1], 1.0, |p| p);
        m.owner[0] = 5;
        assert!(vtk_cells(&m, false).is_err());
    }
}
