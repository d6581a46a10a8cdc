//! Build a [`PolyMesh`] from cells given by their vertices (hexahedra, prisms, pyramids,
//! tetrahedra) or by their faces (general polyhedra).
//!
//! Faces shared by two cells become internal faces; the others become boundary faces and are
//! assigned to patches by a caller-supplied classifier. The result follows OpenFOAM's
//! ordering: internal faces in upper-triangular order (by owner, then neighbour), owner <
//! neighbour, normals from owner to neighbour; boundary faces grouped by patch, normals out of
//! the domain. Face orientation is fixed geometrically (outward from the cell centroid), so any
//! vertex-ordering convention (gmsh, VTK, OpenFOAM) is accepted for convex cells.
//!
//! Matching is O(N): faces are bucketed by their smallest point label.

use super::poly_mesh::{Label, Patch, PolyMesh, Vec3, Zone};
use crate::io::foam::Dict;
use thiserror::Error;

/// A cell to build.
#[derive(Debug, Clone, PartialEq)]
pub enum CellShape {
    /// Hexahedron, OpenFOAM/VTK vertex order (0-3 one face, 4-7 the opposite one).
    Hex([Label; 8]),
    /// Prism (wedge): 0-2 one triangle, 3-5 the other.
    Prism([Label; 6]),
    /// Pyramid: 0-3 the base, 4 the apex.
    Pyramid([Label; 5]),
    /// Tetrahedron.
    Tet([Label; 4]),
    /// General polyhedron given by its faces (any orientation).
    Poly(Vec<Vec<Label>>),
}

/// Errors when building a mesh from cells.
#[derive(Debug, Error, PartialEq)]
pub enum BuildError {
    /// A vertex label past the point list.
    #[error("cell {cell} refers to point {point}, but there are only {n_points} points")]
    PointOutOfRange {
        /// cell index
        cell: usize,
        /// point label
        point: usize,
        /// number of points
        n_points: usize,
    },
    /// More than two cells share one face.
    #[error("face {face:?} is shared by more than two cells (cells {cells:?})")]
    NonManifold {
        /// the face points
        face: Vec<Label>,
        /// the cells
        cells: Vec<usize>,
    },
    /// The classifier returned a patch index past the patch list.
    #[error("boundary face {face:?} was assigned to patch {patch}, but only {n_patches} patches are defined")]
    BadPatch {
        /// the face points
        face: Vec<Label>,
        /// the patch index
        patch: usize,
        /// number of patches
        n_patches: usize,
    },
    /// A face with fewer than three points.
    #[error("cell {cell} has a face with {n} points (at least 3 needed)")]
    DegenerateFace {
        /// cell index
        cell: usize,
        /// number of points
        n: usize,
    },
}

const HEX_FACES: [&[usize]; 6] = [
    &[0, 4, 7, 3],
    &[1, 2, 6, 5],
    &[0, 1, 5, 4],
    &[3, 7, 6, 2],
    &[0, 3, 2, 1],
    &[4, 5, 6, 7],
];
const PRISM_FACES: [&[usize]; 5] = [
    &[0, 2, 1],
    &[3, 4, 5],
    &[0, 3, 5, 2],
    &[1, 2, 5, 4],
    &[0, 1, 4, 3],
];
const PYR_FACES: [&[usize]; 5] = [
    &[0, 3, 2, 1],
    &[0, 1, 4],
    &[1, 2, 4],
    &[2, 3, 4],
    &[3, 0, 4],
];
const TET_FACES: [&[usize]; 4] = [&[1, 2, 3], &[0, 3, 2], &[0, 1, 3], &[0, 2, 1]];

/// Faces of a cell shape as point lists (orientation not yet fixed).
pub fn shape_faces(shape: &CellShape) -> Vec<Vec<Label>> {
    fn pick(v: &[Label], table: &[&[usize]]) -> Vec<Vec<Label>> {
        table
            .iter()
            .map(|f| f.iter().map(|&i| v[i]).collect())
            .collect()
    }
    match shape {
        CellShape::Hex(v) => pick(v, &HEX_FACES),
        CellShape::Prism(v) => pick(v, &PRISM_FACES),
        CellShape::Pyramid(v) => pick(v, &PYR_FACES),
        CellShape::Tet(v) => pick(v, &TET_FACES),
        CellShape::Poly(f) => f.clone(),
    }
}

/// Area vector (0.5 * sum of edge cross products about the point average) and point average.
pub(crate) fn face_area_centre(points: &[Vec3], f: &[Label]) -> (Vec3, Vec3) {
    let n = f.len() as f64;
    let c = f.iter().fold(Vec3::zeros(), |a, &p| a + points[p as usize]) / n;
    let mut s = Vec3::zeros();
    for i in 0..f.len() {
        let a = points[f[i] as usize];
        let b = points[f[(i + 1) % f.len()] as usize];
        s += (b - a).cross(&(c - a));
    }
    (0.5 * s, c)
}

/// Input patch description for [`build`].
#[derive(Debug, Clone)]
pub struct PatchSpec {
    /// Patch name.
    pub name: String,
    /// Patch type.
    pub patch_type: String,
    /// Extra patch entries (`inGroups`, `neighbourPatch`, ...).
    pub extra: Dict,
}

impl PatchSpec {
    /// A patch with no extra entries.
    pub fn new(name: &str, patch_type: &str) -> Self {
        PatchSpec {
            name: name.into(),
            patch_type: patch_type.into(),
            extra: Dict::default(),
        }
    }
}

/// Build a mesh. `classify(cell, face_points, face_centre)` returns the patch index of each
/// boundary face (the points are already oriented outwards).
pub fn build(
    points: Vec<Vec3>,
    cells: &[CellShape],
    patches: Vec<PatchSpec>,
    mut classify: impl FnMut(usize, &[Label], Vec3) -> usize,
    cell_zones: Vec<(String, Vec<Label>)>,
) -> Result<PolyMesh, BuildError> {
    let np = points.len();
    // 1. all cell faces, oriented outwards
    let mut lf_off = vec![0usize];
    let mut lf_pts: Vec<Label> = Vec::new();
    let mut lf_cell: Vec<Label> = Vec::new();
    for (ci, shape) in cells.iter().enumerate() {
        let faces = shape_faces(shape);
        let mut cc = Vec3::zeros();
        let mut nc = 0.0;
        for f in &faces {
            if f.len() < 3 {
                return Err(BuildError::DegenerateFace {
                    cell: ci,
                    n: f.len(),
                });
            }
            for &p in f {
                if p as usize >= np {
                    return Err(BuildError::PointOutOfRange {
                        cell: ci,
                        point: p as usize,
                        n_points: np,
                    });
                }
                cc += points[p as usize];
                nc += 1.0;
            }
        }
        cc /= nc;
        for mut f in faces {
            let (a, c) = face_area_centre(&points, &f);
            if a.dot(&(c - cc)) < 0.0 {
                f.reverse();
            }
            lf_pts.extend_from_slice(&f);
            lf_off.push(lf_pts.len());
            lf_cell.push(ci as Label);
        }
    }
    let nlf = lf_cell.len();
    let lface = |i: usize| &lf_pts[lf_off[i]..lf_off[i + 1]];
    // 2. bucket by smallest point
    let mut count = vec![0usize; np + 1];
    let minp: Vec<Label> = (0..nlf).map(|i| *lface(i).iter().min().unwrap()).collect();
    for &m in &minp {
        count[m as usize + 1] += 1;
    }
    for i in 0..np {
        count[i + 1] += count[i];
    }
    let mut fill = count.clone();
    let mut bucket = vec![0usize; nlf];
    for (i, &m) in minp.iter().enumerate() {
        bucket[fill[m as usize]] = i;
        fill[m as usize] += 1;
    }
    let mut partner = vec![usize::MAX; nlf];
    let mut key_a: Vec<Label> = Vec::new();
    let mut key_b: Vec<Label> = Vec::new();
    for p in 0..np {
        let b = &bucket[count[p]..count[p + 1]];
        for (ii, &i) in b.iter().enumerate() {
            if partner[i] != usize::MAX {
                continue;
            }
            key_a.clear();
            key_a.extend_from_slice(lface(i));
            key_a.sort_unstable();
            for &j in &b[ii + 1..] {
                if lface(j).len() != key_a.len() {
                    continue;
                }
                key_b.clear();
                key_b.extend_from_slice(lface(j));
                key_b.sort_unstable();
                if key_a == key_b {
                    if partner[j] != usize::MAX || partner[i] != usize::MAX {
                        return Err(BuildError::NonManifold {
                            face: lface(i).to_vec(),
                            cells: vec![lf_cell[i] as usize, lf_cell[j] as usize],
                        });
                    }
                    partner[i] = j;
                    partner[j] = i;
                }
            }
        }
    }
    // 3. internal faces in upper-triangular order
    let mut internal: Vec<(Label, Label, usize)> = Vec::new();
    let mut boundary: Vec<(usize, Label, usize)> = Vec::new(); // (patch, cell, local face)
    let npatch = patches.len();
    for i in 0..nlf {
        let j = partner[i];
        if j == usize::MAX {
            let (_, c) = face_area_centre(&points, lface(i));
            let p = classify(lf_cell[i] as usize, lface(i), c);
            if p >= npatch {
                return Err(BuildError::BadPatch {
                    face: lface(i).to_vec(),
                    patch: p,
                    n_patches: npatch,
                });
            }
            boundary.push((p, lf_cell[i], i));
        } else if lf_cell[i] < lf_cell[j] {
            internal.push((lf_cell[i], lf_cell[j], i));
        }
    }
    internal.sort_unstable();
    boundary.sort_by_key(|&(p, c, i)| (p, c, i));
    let mut mesh = PolyMesh {
        points,
        n_cells: cells.len(),
        ..Default::default()
    };
    mesh.face_offsets.push(0);
    for &(o, n, i) in &internal {
        mesh.face_points.extend_from_slice(lface(i));
        mesh.face_offsets.push(mesh.face_points.len());
        mesh.owner.push(o);
        mesh.neighbour.push(n);
    }
    let mut start = internal.len();
    let mut bi = 0;
    for (pi, spec) in patches.into_iter().enumerate() {
        let s = start;
        while bi < boundary.len() && boundary[bi].0 == pi {
            let (_, c, i) = boundary[bi];
            mesh.face_points.extend_from_slice(lface(i));
            mesh.face_offsets.push(mesh.face_points.len());
            mesh.owner.push(c);
            bi += 1;
            start += 1;
        }
        mesh.patches.push(Patch {
            name: spec.name,
            patch_type: spec.patch_type,
            start: s,
            size: start - s,
            extra: spec.extra,
        });
    }
    mesh.cell_zones = cell_zones
        .into_iter()
        .map(|(name, labels)| Zone {
            name,
            labels,
            flip_map: vec![],
            extra: Dict::default(),
        })
        .collect();
    Ok(mesh)
}
