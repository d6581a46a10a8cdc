//! A cell field with live boundary conditions: cell values, face values on every patch
//! (none on `empty` patches), one [`BoundaryCondition`] per patch, and the old-time level.
//! Surface (face) fields are plain `Vec<f64>` indexed by face, internal faces first.

use super::bc::{self, BoundaryCondition, PatchCtx};
use super::{FieldValue, VolField};
use crate::io::foam::FoamError;
use crate::mesh::{Geometry, PolyMesh};

/// A volume field being solved for.
pub struct GeoField<T: FieldValue> {
    /// Name.
    pub name: String,
    /// Cell values.
    pub internal: Vec<T>,
    /// Face values per patch.
    pub boundary: Vec<Vec<T>>,
    /// Conditions per patch.
    pub bcs: Vec<Box<dyn BoundaryCondition<T>>>,
    /// Old-time cell values (set by [`GeoField::store_old`]).
    pub old: Option<Vec<T>>,
    /// Old-old-time cell values (second-order time schemes).
    pub old_old: Option<Vec<T>>,
    /// The field as read (dimensions, patch entries), for writing.
    pub source: VolField<T>,
}

impl<T: FieldValue> GeoField<T> {
    /// Build from a field read from a file.
    pub fn from_vol(
        vf: VolField<T>,
        mesh: &PolyMesh,
        geo: &Geometry,
        file: &str,
    ) -> Result<Self, FoamError> {
        let mut bcs = Vec::with_capacity(mesh.patches.len());
        let mut boundary = Vec::with_capacity(mesh.patches.len());
        for (pi, pf) in vf.boundary.iter().enumerate() {
            let ctx = PatchCtx {
                mesh,
                geo,
                patch: pi,
            };
            let (b, v) = bc::select(pf, &ctx, &vf.name, file)?;
            bcs.push(b);
            boundary.push(v);
        }
        let mut f = GeoField {
            name: vf.name.clone(),
            internal: vf.internal.clone(),
            boundary,
            bcs,
            old: None,
            old_old: None,
            source: vf,
        };
        f.correct_bcs(mesh, geo);
        Ok(f)
    }

    /// Re-evaluate the face values from the cell values.
    pub fn correct_bcs(&mut self, mesh: &PolyMesh, geo: &Geometry) {
        for (pi, b) in self.bcs.iter_mut().enumerate() {
            let ctx = PatchCtx {
                mesh,
                geo,
                patch: pi,
            };
            b.evaluate(&ctx, &self.internal, &mut self.boundary[pi]);
        }
    }

    /// Keep the current values as the old-time level.
    pub fn store_old(&mut self) {
        self.old_old = self.old.take();
        self.old = Some(self.internal.clone());
    }

    /// Old-time values (the current ones if none stored).
    pub fn old_values(&self) -> &[T] {
        self.old.as_deref().unwrap_or(&self.internal)
    }

    /// The field with current values, for writing.
    pub fn to_vol(&self) -> VolField<T> {
        let mut v = self.source.clone();
        v.internal = self.internal.clone();
        for (pi, pf) in v.boundary.iter_mut().enumerate() {
            if self.bcs[pi].write_value() {
                pf.value = Some(self.boundary[pi].clone());
            }
            for (k, v) in self.bcs[pi].write_entries() {
                pf.dict.set_stream(&k, v);
            }
        }
        v
    }

    /// Value on every face: linear interpolation inside, the boundary value on patches
    /// (default on empty patches).
    pub fn face_values(&self, mesh: &PolyMesh, geo: &Geometry) -> Vec<T> {
        let ni = mesh.n_internal_faces();
        let mut out = Vec::with_capacity(mesh.n_faces());
        out.extend(
            mesh.owner[..ni]
                .iter()
                .zip(&mesh.neighbour[..ni])
                .zip(&geo.weights[..ni])
                .map(|((&o, &n), &w)| {
                    let a = self.internal[o as usize].scale(w);
                    let b = self.internal[n as usize].scale(1.0 - w);
                    a.add(&b)
                }),
        );
        for (pi, p) in mesh.patches.iter().enumerate() {
            if self.boundary[pi].len() == p.size {
                out.extend_from_slice(&self.boundary[pi]);
            } else {
                out.extend(std::iter::repeat_n(T::default(), p.size));
            }
        }
        out
    }
}
