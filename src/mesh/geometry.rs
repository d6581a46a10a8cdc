//! Cached mesh geometry, computed as OpenFOAM 1912 computes it (so that cell volumes agree
//! with OpenFOAM's to round-off, bit for bit on the reference meshes):
//!
//! * face area vector and centre: a triangle directly, S = ½ (p1−p0)×(p2−p0),
//!   C = (p0+p1+p2)/3; any other face is split into the fan of triangles
//!   (p_i, p_{i+1}, c̄) about the vertex average c̄: n_i = (p_{i+1}−p_i)×(c̄−p_i),
//!   S = ½ Σ n_i, C = (⅓ Σ |n_i| (p_i+p_{i+1}+c̄)) / Σ |n_i|;
//! * cell volume and centre: with c_e the mean of the cell's face centres, each face
//!   forms a pyramid of signed volume V_f = ⅓ S·(C_f − c_e) (sign flipped for the
//!   neighbour) and centroid ¾ C_f + ¼ c_e; V = Σ V_f, C = Σ V_f c_f / Σ V_f;
//! * interpolation weight w = |S·(C_N − C_f)| / (|S·(C_f − C_P)| + |S·(C_N − C_f)|)
//!   (1 on boundary faces);
//! * delta coefficient 1/|d| with d = C_N − C_P (boundary: d = n (n·(C_f − C_P)));
//!   non-orthogonal delta coefficient 1/max(n·d, 0.05 |d|) and correction vector
//!   k = n − d /max(n·d, 0.05 |d|).
//!
//! Accumulation runs per cell over its owned faces then its neighbour faces in face order
//! (OpenFOAM's order), which keeps results identical whatever the number of threads.

use super::poly_mesh::{PolyMesh, Vec3};
use rayon::prelude::*;

const ROOTVSMALL: f64 = 1.0e-150;
const VSMALL: f64 = 1.0e-300;

#[inline]
fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}
#[inline]
fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    Vec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}
#[inline]
fn mag(a: &Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Centre and area vector of one face (OpenFOAM 1912 algorithm).
pub fn face_centre_area(points: &[Vec3], f: &[u32]) -> (Vec3, Vec3) {
    let p = |i: usize| &points[f[i] as usize];
    if f.len() == 3 {
        let c = (1.0 / 3.0) * (p(0) + p(1) + p(2));
        let a = 0.5 * cross(&(p(1) - p(0)), &(p(2) - p(0)));
        return (c, a);
    }
    let mut fc = *p(0);
    for i in 1..f.len() {
        fc += p(i);
    }
    fc /= f.len() as f64;
    let mut sum_n = Vec3::zeros();
    let mut sum_a = 0.0;
    let mut sum_ac = Vec3::zeros();
    for i in 0..f.len() {
        let this = p(i);
        let next = p((i + 1) % f.len());
        let c = this + next + fc;
        let n = cross(&(next - this), &(fc - this));
        let a = mag(&n);
        sum_n += n;
        sum_a += a;
        sum_ac += a * c;
    }
    if sum_a < ROOTVSMALL {
        (fc, Vec3::zeros())
    } else {
        (((1.0 / 3.0) * sum_ac) / sum_a, 0.5 * sum_n)
    }
}

/// Centre and area vector of a face given by its points (same algorithm as
/// [`face_centre_area`]).
pub fn face_centre_area_of(pts: &[Vec3]) -> (Vec3, Vec3) {
    let idx: Vec<u32> = (0..pts.len() as u32).collect();
    if pts.is_empty() {
        return (Vec3::zeros(), Vec3::zeros());
    }
    face_centre_area(pts, &idx)
}

/// Cell-to-face addressing in CSR form: for each cell, its owned faces (ascending), then the
/// faces it neighbours (ascending).
#[derive(Debug, Clone, Default)]
pub struct CellFaces {
    /// `n_cells + 1` offsets.
    pub offsets: Vec<usize>,
    /// Face labels.
    pub faces: Vec<u32>,
    /// Number of owned faces of each cell (the first ones of its range).
    pub n_owned: Vec<u32>,
}

impl CellFaces {
    /// Build from owner/neighbour.
    pub fn new(mesh: &PolyMesh) -> Self {
        let nc = mesh.n_cells;
        let mut n_owned = vec![0u32; nc];
        let mut count = vec![0usize; nc + 1];
        for &o in &mesh.owner {
            n_owned[o as usize] += 1;
            count[o as usize + 1] += 1;
        }
        for &n in &mesh.neighbour {
            count[n as usize + 1] += 1;
        }
        for i in 0..nc {
            count[i + 1] += count[i];
        }
        let mut fill: Vec<usize> = count[..nc].to_vec();
        let mut faces = vec![0u32; count[nc]];
        for (f, &o) in mesh.owner.iter().enumerate() {
            faces[fill[o as usize]] = f as u32;
            fill[o as usize] += 1;
        }
        for (f, &n) in mesh.neighbour.iter().enumerate() {
            faces[fill[n as usize]] = f as u32;
            fill[n as usize] += 1;
        }
        CellFaces {
            offsets: count,
            faces,
            n_owned,
        }
    }
    /// Faces of cell `c`.
    #[inline]
    pub fn of(&self, c: usize) -> &[u32] {
        &self.faces[self.offsets[c]..self.offsets[c + 1]]
    }
}

/// Weight, delta coefficient, non-orthogonal delta coefficient and correction vector of a
/// face with area vector `s` and centre `cf` between the cell centres `co` and `cn`
/// (`None`: a boundary face).
pub fn face_coefficients(
    s: &Vec3,
    cf: &Vec3,
    co: &Vec3,
    cn: Option<&Vec3>,
) -> (f64, f64, f64, Vec3) {
    let ms = mag(s);
    let n = if ms > ROOTVSMALL {
        s / ms
    } else {
        Vec3::zeros()
    };
    match cn {
        Some(cn) => {
            let sfd_own = dot(s, &(cf - co)).abs();
            let sfd_nei = dot(s, &(cn - cf)).abs();
            let w = if sfd_own + sfd_nei > VSMALL {
                sfd_nei / (sfd_own + sfd_nei)
            } else {
                0.5
            };
            let d = cn - co;
            let dc = 1.0 / mag(&d);
            let nodc = 1.0 / dot(&n, &d).max(0.05 * mag(&d));
            (w, dc, nodc, n - d * nodc)
        }
        None => {
            let d = n * dot(&n, &(cf - co));
            let dc = 1.0 / mag(&d).max(VSMALL);
            (1.0, dc, dc, Vec3::zeros())
        }
    }
}

/// Geometry of a mesh, cached.
#[derive(Debug, Clone, Default)]
pub struct Geometry {
    /// Face centres.
    pub face_centres: Vec<Vec3>,
    /// Face area vectors (normal × area, pointing out of the owner).
    pub face_areas: Vec<Vec3>,
    /// Cell centres.
    pub cell_centres: Vec<Vec3>,
    /// Cell volumes.
    pub cell_volumes: Vec<f64>,
    /// Cell-to-face addressing, built on first use ([`Geometry::cell_faces`]: a re-stitched
    /// mesh, whose solvers mostly never ask for it, does not build it every step).
    cell_faces: std::sync::OnceLock<CellFaces>,
    /// Interpolation weights (owner side) of all faces (1 on the boundary).
    pub weights: Vec<f64>,
    /// Delta coefficients 1/|d| of all faces.
    pub delta_coeffs: Vec<f64>,
    /// Non-orthogonal delta coefficients 1/max(n·d, 0.05|d|).
    pub non_orth_delta_coeffs: Vec<f64>,
    /// Non-orthogonal correction vectors n − d·nonOrthDeltaCoeff (zero on the boundary).
    pub non_orth_correction: Vec<Vec3>,
    /// For faces of coupled (`cyclic`) patches: the cell on the other side (`u32::MAX` for
    /// every other face). Weights, delta coefficients and correction vectors of those faces
    /// are the coupled ones (as if the face were internal, neighbour translated across).
    pub partner_cell: Vec<u32>,
    /// Cells that are not closed by their face area vectors (next to a non-conformal
    /// interface, see [`crate::nonconformal`]) and their defect E = Σ_f ±S_f; Gauss
    /// gradients subtract φ_P E. Empty for an ordinary mesh.
    pub closure: Vec<(u32, Vec3)>,
}

impl Geometry {
    /// The cell-to-face addressing of `mesh`, the mesh this geometry is of (built on the
    /// first call).
    pub fn cell_faces(&self, mesh: &PolyMesh) -> &CellFaces {
        self.cell_faces.get_or_init(|| CellFaces::new(mesh))
    }

    /// Forget the cell-to-face addressing (the mesh's faces changed).
    pub fn clear_cell_faces(&mut self) {
        self.cell_faces = std::sync::OnceLock::new();
    }

    /// Compute everything for `mesh` (rayon-parallel; deterministic).
    pub fn new(mesh: &PolyMesh) -> Self {
        let nf = mesh.n_faces();
        let (face_centres, face_areas): (Vec<Vec3>, Vec<Vec3>) = (0..nf)
            .into_par_iter()
            .map(|f| face_centre_area(&mesh.points, mesh.face(f)))
            .unzip();
        let cell_faces = CellFaces::new(mesh);
        let (cell_centres, cell_volumes): (Vec<Vec3>, Vec<f64>) = (0..mesh.n_cells)
            .into_par_iter()
            .map(|c| {
                let fs = cell_faces.of(c);
                let mut ce = Vec3::zeros();
                for &f in fs {
                    ce += face_centres[f as usize];
                }
                ce /= fs.len() as f64;
                let no = cell_faces.n_owned[c] as usize;
                let mut cc = Vec3::zeros();
                let mut v = 0.0;
                for (k, &f) in fs.iter().enumerate() {
                    let f = f as usize;
                    let fcv = &face_centres[f];
                    let pyr3 = if k < no {
                        dot(&face_areas[f], &(fcv - ce))
                    } else {
                        dot(&face_areas[f], &(ce - fcv))
                    };
                    let pc = (3.0 / 4.0) * fcv + (1.0 / 4.0) * ce;
                    cc += pyr3 * pc;
                    v += pyr3;
                }
                let cc = if v.abs() > VSMALL { cc / v } else { ce };
                (cc, v * (1.0 / 3.0))
            })
            .unzip();
        let ni = mesh.n_internal_faces();
        let per_face: Vec<(f64, f64, f64, Vec3)> = (0..nf)
            .into_par_iter()
            .map(|f| {
                let cn = (f < ni).then(|| &cell_centres[mesh.neighbour[f] as usize]);
                face_coefficients(
                    &face_areas[f],
                    &face_centres[f],
                    &cell_centres[mesh.owner[f] as usize],
                    cn,
                )
            })
            .collect();
        let mut g = Geometry {
            face_centres,
            face_areas,
            cell_centres,
            cell_volumes,
            cell_faces: cell_faces.into(),
            ..Default::default()
        };
        g.weights = per_face.iter().map(|x| x.0).collect();
        g.delta_coeffs = per_face.iter().map(|x| x.1).collect();
        g.non_orth_delta_coeffs = per_face.iter().map(|x| x.2).collect();
        g.non_orth_correction = per_face.iter().map(|x| x.3).collect();
        g.partner_cell = vec![u32::MAX; nf];
        g.couple_cyclics(mesh);
        g
    }

    /// Coupled geometry of `cyclic` patch pairs (translational: face i of a patch matches
    /// face i of its `neighbourPatch`): d = (C_f − C_P) + (C_N − C_f'), w = |S·(C_f' − C_N)| /
    /// (|S·(C_f − C_P)| + |S·(C_f' − C_N)|).
    fn couple_cyclics(&mut self, mesh: &PolyMesh) {
        for p in &mesh.patches {
            if p.patch_type != "cyclic" {
                continue;
            }
            let Some(nb) = p
                .extra
                .word("neighbourPatch")
                .and_then(|n| mesh.patch_index(&n))
            else {
                continue;
            };
            let q = &mesh.patches[nb];
            if q.size != p.size {
                continue;
            }
            for j in 0..p.size {
                let f = p.start + j;
                let g = q.start + j;
                let s = self.face_areas[f];
                let cp = self.cell_centres[mesh.owner[f] as usize];
                let cn = self.cell_centres[mesh.owner[g] as usize];
                let d_own = self.face_centres[f] - cp;
                let d_nei = cn - self.face_centres[g];
                let d = d_own + d_nei;
                let a = dot(&s, &d_own).abs();
                let b = dot(&s, &d_nei).abs();
                let ms = mag(&s);
                let n = if ms > ROOTVSMALL {
                    s / ms
                } else {
                    Vec3::zeros()
                };
                self.weights[f] = if a + b > VSMALL { b / (a + b) } else { 0.5 };
                self.delta_coeffs[f] = 1.0 / mag(&d).max(VSMALL);
                let nodc = 1.0 / dot(&n, &d).max(0.05 * mag(&d)).max(VSMALL);
                self.non_orth_delta_coeffs[f] = nodc;
                self.non_orth_correction[f] = n - d * nodc;
                self.partner_cell[f] = mesh.owner[g];
            }
        }
    }

    /// Face area magnitudes.
    pub fn mag_face_areas(&self) -> Vec<f64> {
        self.face_areas.iter().map(mag).collect()
    }
}
