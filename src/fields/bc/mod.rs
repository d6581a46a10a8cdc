//! Boundary conditions behind one coefficient interface (OpenFOAM's fvPatchField):
//!
//! * face value:    φ_b = vic ⊙ φ_P + vbc
//! * face gradient: (∂φ/∂n)_b = gic ⊙ φ_P + gbc
//!
//! (⊙ component-wise). Discretisation schemes use only these four coefficient sets, so no
//! scheme special-cases a boundary type. One file per type; each opens with its dictionary
//! usage. `select` builds a condition from a field file's patch entry and lists the valid
//! types for an unknown one.

pub mod basic_symmetry;
pub mod calculated;
pub mod cyclic;
pub mod cyclic_ami;
pub mod empty;
pub mod fixed_flux_pressure;
pub mod fixed_gradient;
pub mod fixed_value;
pub mod function1;
pub mod hooks;
pub mod inlet_outlet;
pub mod keywords;
pub mod moving_wall_velocity;
pub mod pressure_inlet_outlet_velocity;
pub mod rotating_wall_velocity;
pub mod selection;
pub mod slip;
pub mod symmetry;
pub mod symmetry_plane;
pub mod transform;
pub mod uniform_fixed_value;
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
    /// True for coupled patches (`cyclic`): the face couples the cell to the cell on the
    /// other side (`Geometry::partner_cell`); `vbc`/`gbc` are then coefficients of the
    /// partner's value, not constants, and the matrix carries them as interface terms.
    fn coupled(&self) -> bool {
        false
    }
    /// Whether the face values should be written as `value` and which extra keywords to
    /// write (the original entry is kept; this adds/overrides).
    fn write_value(&self) -> bool {
        true
    }
    /// False when assigning a new value to the patch (e.g. `HbyA` in `constrainHbyA`) must
    /// not change it: the solver then takes this condition's own face values (OpenFOAM's
    /// `assignable()`). Defaults to `!fixes_value()`; `slip`/`symmetry` are not assignable,
    /// `inletOutlet` and `pressureInletOutletVelocity` fix values but are assignable.
    fn assignable(&self) -> bool {
        !self.fixes_value()
    }
    /// Give the condition the current face flux of its patch (`phi` on the patch faces,
    /// positive out of the domain). Flux-switched conditions (`inletOutlet`,
    /// `pressureInletOutletVelocity`) need it: solvers call it on every field's conditions
    /// whenever the flux changes, before assembling and before `correct_bcs` (see
    /// [`hooks::set_flux`]). Default: ignored.
    fn set_flux(&mut self, _flux: &[f64]) {}
    /// Give the condition the current time (`uniformFixedValue`, `rotatingWallVelocity`
    /// with a time-dependent `omega`). Solvers call it at the start of each time step, then
    /// `correct_bcs` (see [`hooks::set_time`]). Default: ignored.
    fn set_time(&mut self, _t: f64) {}
    /// Set the face-normal gradient (`fixedFluxPressure`, `fixedGradient`): solvers set
    /// snGrad = (φ_HbyA − φ)/(|S| rAU_f) before the pressure equation (see
    /// [`fixed_flux_pressure::constrain_gradient`]). Default: ignored.
    fn set_gradient(&mut self, _gradient: &[T]) {}
    /// Keywords to write besides `value` (they replace the entries read): e.g. the current
    /// `gradient` of `fixedFluxPressure`. Default: none.
    fn write_entries(&self) -> Vec<(String, Vec<crate::io::foam::Item>)> {
        vec![]
    }
}

/// The types `select` knows.
pub const VALID_TYPES: &[&str] = &[
    "fixedValue",
    "zeroGradient",
    "calculated",
    "empty",
    "cyclic",
    "cyclicAMI",
    "noSlip",
    "movingWallVelocity",
    "extrapolatedCalculated",
    "fixedGradient",
    "fixedFluxPressure",
    "slip",
    "symmetry",
    "symmetryPlane",
    "inletOutlet",
    "pressureInletOutletVelocity",
    "rotatingWallVelocity",
    "uniformFixedValue",
    "interstitialInletVelocity",
    "prghPressure",
    "JohnsonJacksonParticleSlip",
    "JohnsonJacksonParticleTheta",
    "kqRWallFunction",
    "epsilonWallFunction",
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
    if let Some(r) = selection::select(pf, ctx, field, file) {
        return r;
    }
    let n = ctx.size();
    let value = pf.value.clone();
    let entry = keywords::EntryCtx { pf, field, file, n };
    let need_value = |v: Option<Vec<T>>| -> Result<Vec<T>, FoamError> {
        v.ok_or_else(|| {
            FoamError::content(
                entry.location("value"),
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
        "movingWallVelocity" => (Box::new(moving_wall_velocity::new()), need_value(value)?),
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
        "cyclicAMI" => (
            Box::new(cyclic_ami::CyclicAmi),
            value.unwrap_or_else(|| vec![T::default(); n]),
        ),
        "cyclic" => (
            Box::new(cyclic::Cyclic),
            value.unwrap_or_else(|| vec![T::default(); n]),
        ),
        other => {
            return Err(FoamError::content(
                entry.location("type"),
                format!(
                "field {field}, patch '{}': unknown boundary condition type '{other}' (valid: {})",
                pf.patch,
                VALID_TYPES.join(", ")
            ),
            ))
        }
    })
}
