//! Boundary conditions behind one coefficient interface (OpenFOAM's fvPatchField):
//!
//! * face value:    φ_b = vic ⊙ φ_P + vbc
//! * face gradient: (∂φ/∂n)_b = gic ⊙ φ_P + gbc
//!
//! (⊙ component-wise). Discretisation schemes use only these four coefficient sets, so no
//! scheme special-cases a boundary type. One file per type; each opens with its dictionary
//! usage. `select` builds a condition from a field file's patch entry and lists the valid
//! types for an unknown one.

pub mod calculated;
pub mod empty;
pub mod fixed_value;
pub mod zero_gradient;

use crate::fields::{FieldValue, PatchField};
use crate::io::foam::FoamError;
use crate::mesh::{Geometry, PolyMesh};

/// What a condition sees of its patch.
pub struct PatchCtx<'a> {
    /// The mesh.
    pub mesh: &'a PolyMesh,
    /// Its geometry.
    pub geo: &'a Geometry,
    /// Patch index.
    pub patch: usize,
}

impl PatchCtx<'_> {
    /// Face range of the patch.
    pub fn faces(&self) -> std::ops::Range<usize> {
        self.mesh.patches[self.patch].range()
    }
    /// Cell next to each face.
    pub fn face_cells(&self) -> &[u32] {
        &self.mesh.owner[self.faces()]
    }
    /// 1/(n·d) of each face (boundary delta coefficients).
    pub fn delta_coeffs(&self) -> &[f64] {
        &self.geo.delta_coeffs[self.faces()]
    }
    /// Number of faces.
    pub fn size(&self) -> usize {
        self.mesh.patches[self.patch].size
    }
}

/// A boundary condition for a field of `T`.
pub trait BoundaryCondition<T: FieldValue>: Send + Sync {
    /// OpenFOAM type name.
    fn type_name(&self) -> &str;
    /// Update the face values from the cell values (called after each solve).
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]);
    /// vic: weight of the cell value in the face value.
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T>;
    /// vbc: constant part of the face value.
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T>;
    /// gic: weight of the cell value in the face-normal gradient.
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T>;
    /// gbc: constant part of the face-normal gradient.
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T>;
    /// True when the condition fixes the value (no pressure reference needed, HbyA takes it).
    fn fixes_value(&self) -> bool {
        false
    }
    /// True for `empty`: the patch takes no part in the discretisation.
    fn is_empty(&self) -> bool {
        false
    }
    /// Whether the face values should be written as `value` and which extra keywords to
    /// write (the original entry is kept; this adds/overrides).
    fn write_value(&self) -> bool {
        true
    }
}

/// The types `select` knows.
pub const VALID_TYPES: &[&str] = &[
    "fixedValue",
    "zeroGradient",
    "calculated",
    "empty",
    "noSlip",
    "movingWallVelocity",
];

/// `n` copies of the all-ones value.
pub(crate) fn unit_coeffs<T: FieldValue>(n: usize) -> Vec<T> {
    let c = vec![1.0; T::N];
    vec![T::from_components(&c); n]
}

/// A selected condition and its initial face values.
pub type Selected<T> = (Box<dyn BoundaryCondition<T>>, Vec<T>);

/// Build the condition of a patch entry (its type, keywords and `value`).
pub fn select<T: FieldValue>(
    pf: &PatchField<T>,
    ctx: &PatchCtx,
    field: &str,
    file: &str,
) -> Result<Selected<T>, FoamError> {
    let n = ctx.size();
    let value = pf.value.clone();
    let need_value = |v: Option<Vec<T>>| -> Result<Vec<T>, FoamError> {
        v.ok_or_else(|| {
            FoamError::content(
                file.to_string(),
                format!(
                    "field {field}, patch '{}': type {} needs a 'value' entry",
                    pf.patch, pf.bc_type
                ),
            )
        })
    };
    Ok(match pf.bc_type.as_str() {
        "fixedValue" => (
            Box::new(fixed_value::FixedValue::new("fixedValue")),
            need_value(value)?,
        ),
        "movingWallVelocity" => (
            Box::new(fixed_value::FixedValue::new("movingWallVelocity")),
            need_value(value)?,
        ),
        "noSlip" => (
            Box::new(fixed_value::FixedValue::new("noSlip")),
            vec![T::default(); n],
        ),
        "zeroGradient" => (
            Box::new(zero_gradient::ZeroGradient),
            value.unwrap_or_else(|| vec![T::default(); n]),
        ),
        "calculated" | "extrapolatedCalculated" => (
            Box::new(calculated::Calculated),
            value.unwrap_or_else(|| vec![T::default(); n]),
        ),
        "empty" => (Box::new(empty::Empty), vec![]),
        other => {
            return Err(FoamError::content(
                file.to_string(),
                format!(
                "field {field}, patch '{}': unknown boundary condition type '{other}' (valid: {})",
                pf.patch,
                VALID_TYPES.join(", ")
            ),
            ))
        }
    })
}
