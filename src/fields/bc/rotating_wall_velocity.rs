//! `rotatingWallVelocity`: the velocity of a wall rotating rigidly about an axis, the
//! sliding-wall approach of SPEC §5 (a static mesh whose wall moves).
//!
//! ```text
//! drumWall
//! {
//!     type            rotatingWallVelocity;
//!     origin          (0 0 0);        // required: a point on the axis
//!     axis            (0 0 1);        // required: need not be unit
//!     omega           1.21;           // required, rad/s: a Function1 (constant, table)
//!     value           uniform (0 0 0);// optional: computed when absent
//! }
//! ```
//!
//! U_b = ω â × (C_f − origin) at the face centres C_f (â = axis/|axis|), less its normal
//! component (U_b − n (n·U_b)) in case the wall is not exactly a surface of revolution.
//! Then fixedValue: vic = 0, vbc = U_b, gic = −Δ, gbc = Δ U_b.
//!
//! Time: ω may depend on time (`omega table (...)`); the solver gives the time with
//! [`BoundaryCondition::set_time`] and `evaluate` (`correct_bcs`) recomputes U_b. Until a time
//! is given the face values stay as read; when `value` is absent they are computed at t = 0.
//! Vector fields only.

use super::fixed_value::FixedValue;
use super::function1::Function1;
use super::{transform, BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;
use crate::mesh::Vec3;

/// Rotating wall.
pub struct RotatingWallVelocity {
    origin: Vec3,
    /// Unit axis.
    axis: Vec3,
    omega: Function1,
    time: Option<f64>,
    fixed: FixedValue,
}

impl RotatingWallVelocity {
    /// With the origin, the axis (any non-zero length) and ω(t).
    pub fn new(origin: Vec3, axis: Vec3, omega: Function1) -> Self {
        RotatingWallVelocity {
            origin,
            axis: axis / axis.norm(),
            omega,
            time: None,
            fixed: FixedValue::new("rotatingWallVelocity"),
        }
    }

    /// The wall velocity of each face at time `t`.
    pub fn velocity(&self, ctx: &PatchCtx, t: f64) -> Vec<Vec3> {
        let om = self.omega.scalar(t);
        ctx.faces()
            .map(|f| {
                let r = ctx.geo.face_centres[f] - self.origin;
                let u = om * self.axis.cross(&r);
                let n = transform::unit_normal(ctx, f);
                u - n * n.dot(&u)
            })
            .collect()
    }
}

impl<T: FieldValue> BoundaryCondition<T> for RotatingWallVelocity {
    fn type_name(&self) -> &str {
        "rotatingWallVelocity"
    }
    fn evaluate(&mut self, ctx: &PatchCtx, _: &[T], values: &mut [T]) {
        if let Some(t) = self.time {
            for (v, u) in values.iter_mut().zip(self.velocity(ctx, t)) {
                *v = T::from_components(&[u.x, u.y, u.z]);
            }
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.fixed.value_internal_coeffs(ctx)
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.fixed.value_boundary_coeffs(ctx, values)
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.fixed.gradient_internal_coeffs(ctx)
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.fixed.gradient_boundary_coeffs(ctx, values)
    }
    fn fixes_value(&self) -> bool {
        true
    }
    fn set_time(&mut self, t: f64) {
        self.time = Some(t);
    }
}
