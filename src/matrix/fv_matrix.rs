//! The finite-volume matrix of a field of `T` (OpenFOAM's fvMatrix): an [`LduMatrix`] shared
//! by all components, a source, and per-patch coefficients. The equation for cell P is
//!
//! (d_P + Σ_b ic_b) φ_P + Σ_N a_N φ_N = s_P + Σ_b bc_b
//!
//! with `ic` (internalCoeffs) and `bc` (boundaryCoeffs) from the boundary conditions,
//! component-wise for vectors. `A = (d + ⟨ic⟩)/V` and `H = (s + Σ bc − Σ_N a_N φ_N +
//! (⟨ic⟩ − ic) φ_P)/V` are the pieces of the pressure-velocity coupling (⟨·⟩ the component
//! average).

use super::{LduAddressing, LduMatrix};
use crate::fields::{FieldValue, GeoField};
use crate::mesh::{Geometry, PolyMesh};
use std::sync::Arc;

/// A finite-volume matrix.
#[derive(Clone)]
pub struct FvMatrix<T: FieldValue> {
    /// Coefficients.
    pub ldu: LduMatrix,
    /// Right-hand side.
    pub source: Vec<T>,
    /// Per patch and face: coefficient added to the diagonal of the face's cell (none on an
    /// `empty` patch: its vector is empty, which every reader allows for).
    pub internal_coeffs: Vec<Vec<T>>,
    /// Per patch and face: term added to the source of the face's cell (as
    /// `internal_coeffs`, none on an `empty` patch).
    pub boundary_coeffs: Vec<Vec<T>>,
    /// Face-flux correction of a non-orthogonal laplacian (added to `flux`).
    pub face_flux_correction: Option<Vec<f64>>,
    /// Per patch: for coupled patches the partner cell of each face (empty otherwise).
    /// Their `boundary_coeffs` then multiply the partner's value: the equation of P holds
    /// −bc·φ_N (OpenFOAM's interface convention).
    pub coupled: Vec<Vec<u32>>,
}

/// Interface terms of coupled patches: result[P] += c · x[N].
struct Coupling {
    cells: Vec<u32>,
    partners: Vec<u32>,
    coeffs: Vec<f64>,
}

impl super::LduInterface for Coupling {
    fn add_product(&self, x: &[f64], result: &mut [f64]) {
        for ((&c, &n), &a) in self.cells.iter().zip(&self.partners).zip(&self.coeffs) {
            result[c as usize] += a * x[n as usize];
        }
    }
}

impl<T: FieldValue> FvMatrix<T> {
    /// A zero matrix.
    pub fn new(addr: Arc<LduAddressing>, mesh: &PolyMesh) -> Self {
        let n = addr.n_cells;
        // an empty patch's faces take no part in any equation: no coefficients (a 2-D mesh's
        // two empty patches hold twice as many faces as it has cells)
        let coeffs = || -> Vec<Vec<T>> {
            mesh.patches
                .iter()
                .map(|p| {
                    if p.patch_type == "empty" {
                        Vec::new()
                    } else {
                        vec![T::default(); p.size]
                    }
                })
                .collect()
        };
        FvMatrix {
            ldu: LduMatrix::new(addr),
            source: vec![T::default(); n],
            internal_coeffs: coeffs(),
            boundary_coeffs: coeffs(),
            face_flux_correction: None,
            coupled: vec![vec![]; mesh.patches.len()],
        }
    }

    /// Mark patch `pi` as coupled with the partner cells of its faces.
    pub fn set_coupled(&mut self, pi: usize, partners: Vec<u32>) {
        self.coupled[pi] = partners;
    }

    /// self += s·other.
    pub fn add_scaled(&mut self, other: &FvMatrix<T>, s: f64) {
        for (a, b) in self.ldu.diag.iter_mut().zip(&other.ldu.diag) {
            *a += s * b;
        }
        for (a, b) in self.ldu.lower.iter_mut().zip(&other.ldu.lower) {
            *a += s * b;
        }
        for (a, b) in self.ldu.upper.iter_mut().zip(&other.ldu.upper) {
            *a += s * b;
        }
        for (a, b) in self.source.iter_mut().zip(&other.source) {
            *a = a.add(&b.scale(s));
        }
        for (pa, pb) in self
            .internal_coeffs
            .iter_mut()
            .zip(&other.internal_coeffs)
            .chain(self.boundary_coeffs.iter_mut().zip(&other.boundary_coeffs))
        {
            if pa.len() < pb.len() {
                pa.resize(pb.len(), T::default());
            }
            for (a, b) in pa.iter_mut().zip(pb) {
                *a = a.add(&b.scale(s));
            }
        }
        for (a, b) in self.coupled.iter_mut().zip(&other.coupled) {
            if a.is_empty() && !b.is_empty() {
                *a = b.clone();
            }
        }
        match (&mut self.face_flux_correction, &other.face_flux_correction) {
            (Some(a), Some(b)) => a.iter_mut().zip(b).for_each(|(x, y)| *x += s * y),
            (None, Some(b)) => self.face_flux_correction = Some(b.iter().map(|y| s * y).collect()),
            _ => {}
        }
    }

    /// self += fvm::Sp(a): diagonal += V a (a per unit volume), in place.
    pub fn add_sp(&mut self, a: &[f64], geo: &Geometry) {
        for ((d, v), x) in self.ldu.diag.iter_mut().zip(&geo.cell_volumes).zip(a) {
            *d += v * x;
        }
    }

    /// `self == su`: source += V su (su per unit volume).
    pub fn add_volume_source(&mut self, su: &[T], geo: &Geometry) {
        for ((s, v), x) in self.source.iter_mut().zip(&geo.cell_volumes).zip(su) {
            *s = s.add(&x.scale(*v));
        }
    }

    /// Diagonal with the component average of the internal coefficients: `D`.
    pub fn d(&self, mesh: &PolyMesh) -> Vec<f64> {
        let mut d = self.ldu.diag.clone();
        for (pi, p) in mesh.patches.iter().enumerate() {
            for (k, f) in p.range().enumerate() {
                if let Some(ic) = self.internal_coeffs[pi].get(k) {
                    d[mesh.owner[f] as usize] += ic.cmpt_av();
                }
            }
        }
        d
    }

    /// `A = D / V`.
    pub fn a(&self, mesh: &PolyMesh, geo: &Geometry) -> Vec<f64> {
        self.d(mesh)
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(d, v)| d / v)
            .collect()
    }

    /// `H(φ)` per unit volume.
    pub fn h(&self, psi: &[T], mesh: &PolyMesh, geo: &Geometry) -> Vec<T> {
        let n = self.ldu.n();
        let mut h: Vec<T> = self.source.clone();
        let mut xk = vec![0.0; n];
        for k in 0..T::N {
            for (x, p) in xk.iter_mut().zip(psi) {
                *x = p.cmpt(k);
            }
            let xk = &xk;
            crate::linear::par::for_cells([&mut h[..]], |s, [hp]| {
                for (i, hc) in hp.iter_mut().enumerate() {
                    let off = self.ldu.row_off_diag(s + i, xk);
                    hc.set_cmpt(k, hc.cmpt(k) - off);
                }
            });
        }
        for (pi, p) in mesh.patches.iter().enumerate() {
            for (j, f) in p.range().enumerate() {
                let c = mesh.owner[f] as usize;
                let (Some(ic), Some(bc)) = (
                    self.internal_coeffs[pi].get(j),
                    self.boundary_coeffs[pi].get(j),
                ) else {
                    continue;
                };
                let av = ic.cmpt_av();
                let partner = self.coupled[pi].get(j).map(|&n| psi[n as usize]);
                let mut v = h[c];
                for k in 0..T::N {
                    let b = match &partner {
                        Some(pn) => bc.cmpt(k) * pn.cmpt(k),
                        None => bc.cmpt(k),
                    };
                    v.set_cmpt(k, v.cmpt(k) + b + (av - ic.cmpt(k)) * psi[c].cmpt(k));
                }
                h[c] = v;
            }
        }
        for (hc, v) in h.iter_mut().zip(&geo.cell_volumes) {
            *hc = hc.scale(1.0 / v);
        }
        h
    }

    /// Component `k` as a scalar system: (matrix with ic_k on the diagonal and the coupled
    /// patches as interfaces, rhs with the non-coupled bc_k).
    pub fn component_system(&self, k: usize, mesh: &PolyMesh) -> (LduMatrix, Vec<f64>) {
        self.component_system_of(self.ldu.clone(), k, mesh, None)
    }

    /// [`Self::component_system`] of this matrix with a volume source `su` added (as
    /// [`Self::add_volume_source`] would, bit for bit) without copying the matrix for it.
    pub fn component_system_plus(
        &self,
        k: usize,
        mesh: &PolyMesh,
        su: &[T],
        geo: &Geometry,
    ) -> (LduMatrix, Vec<f64>) {
        self.component_system_of(self.ldu.clone(), k, mesh, Some((su, geo)))
    }

    /// [`Self::component_system`] of a matrix not needed afterwards: its coefficients become
    /// the scalar system's without a copy.
    pub fn into_component_system(mut self, k: usize, mesh: &PolyMesh) -> (LduMatrix, Vec<f64>) {
        self.take_component_system(k, mesh)
    }

    /// [`Self::component_system`] without a copy of the coefficients: they move into the
    /// scalar system and this matrix keeps its source, patch coefficients and flux
    /// correction, so that [`Self::flux_with`] of the returned matrix (whose off-diagonals
    /// are this matrix's) gives the face fluxes afterwards; [`Self::flux`] of this matrix
    /// then panics (its coefficients are gone).
    pub fn take_component_system(&mut self, k: usize, mesh: &PolyMesh) -> (LduMatrix, Vec<f64>) {
        let empty = LduMatrix::empty(self.ldu.addr.clone());
        let m = std::mem::replace(&mut self.ldu, empty);
        self.component_system_of(m, k, mesh, None)
    }

    fn component_system_of(
        &self,
        mut m: LduMatrix,
        k: usize,
        mesh: &PolyMesh,
        plus: Option<(&[T], &Geometry)>,
    ) -> (LduMatrix, Vec<f64>) {
        let mut b: Vec<f64> = match plus {
            // (the source as add_volume_source leaves it: s + su V, then its component)
            Some((su, geo)) => self
                .source
                .iter()
                .zip(&geo.cell_volumes)
                .zip(su)
                .map(|((s, v), x)| s.add(&x.scale(*v)).cmpt(k))
                .collect(),
            None => self.source.iter().map(|s| s.cmpt(k)).collect(),
        };
        let mut coupling = Coupling {
            cells: vec![],
            partners: vec![],
            coeffs: vec![],
        };
        for (pi, p) in mesh.patches.iter().enumerate() {
            for (j, f) in p.range().enumerate() {
                let c = mesh.owner[f] as usize;
                if let Some(ic) = self.internal_coeffs[pi].get(j) {
                    m.diag[c] += ic.cmpt(k);
                }
                if let Some(bc) = self.boundary_coeffs[pi].get(j) {
                    match self.coupled[pi].get(j) {
                        Some(&n) => {
                            coupling.cells.push(c as u32);
                            coupling.partners.push(n);
                            coupling.coeffs.push(-bc.cmpt(k));
                        }
                        None => b[c] += bc.cmpt(k),
                    }
                }
            }
        }
        if !coupling.cells.is_empty() {
            m.interfaces.push(Arc::new(coupling));
        }
        (m, b)
    }

    /// Fix the value of cell `cell` (pressure reference): s += d v, d *= 2, as OpenFOAM.
    pub fn set_reference(&mut self, cell: usize, value: T) {
        let d = self.ldu.diag[cell];
        self.source[cell] = self.source[cell].add(&value.scale(d));
        self.ldu.diag[cell] += d;
    }
}

impl FvMatrix<f64> {
    /// Face flux of the matrix's operator for `psi` (the flux a laplacian implies):
    /// internal u_f φ_N − l_f φ_P, boundary ic φ_P − bc, plus the non-orthogonal correction.
    pub fn flux(&self, psi: &GeoField<f64>, mesh: &PolyMesh) -> Vec<f64> {
        self.flux_with(&self.ldu, psi, mesh)
    }

    /// [`Self::flux`] with the off-diagonal coefficients of `ldu` (the system
    /// [`Self::take_component_system`] returned).
    pub fn flux_with(&self, ldu: &LduMatrix, psi: &GeoField<f64>, mesh: &PolyMesh) -> Vec<f64> {
        let ni = mesh.n_internal_faces();
        let mut phi = vec![0.0; mesh.n_faces()];
        for f in 0..ni {
            phi[f] = ldu.upper[f] * psi.internal[mesh.neighbour[f] as usize]
                - ldu.lower[f] * psi.internal[mesh.owner[f] as usize];
        }
        for (pi, p) in mesh.patches.iter().enumerate() {
            for (j, f) in p.range().enumerate() {
                if let (Some(ic), Some(bc)) = (
                    self.internal_coeffs[pi].get(j),
                    self.boundary_coeffs[pi].get(j),
                ) {
                    let nb = self.coupled[pi]
                        .get(j)
                        .map_or(1.0, |&n| psi.internal[n as usize]);
                    phi[f] = ic * psi.internal[mesh.owner[f] as usize] - bc * nb;
                }
            }
        }
        if let Some(c) = &self.face_flux_correction {
            for (p, x) in phi.iter_mut().zip(c) {
                *p += x;
            }
        }
        phi
    }
}
