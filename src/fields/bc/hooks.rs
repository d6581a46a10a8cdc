//! What solvers call to feed conditions the state they depend on. The order within a time
//! step:
//!
//! 1. [`set_time`] on every field at the new time, then `GeoField::correct_bcs`
//!    (`uniformFixedValue`, `rotatingWallVelocity` recompute their values);
//! 2. [`set_flux`] on every field transported by φ whenever φ has changed (after the
//!    pressure correction, and once at the start from the φ read or computed), before
//!    assembling its equation and before `correct_bcs` (`inletOutlet`,
//!    `pressureInletOutletVelocity` switch per face on the sign of φ);
//! 3. [`constrain_pressure`] before each pressure equation (`fixedFluxPressure`).

use super::fixed_flux_pressure::constrain_gradient;
use super::PatchCtx;
use crate::fields::{FieldValue, GeoField};
use crate::mesh::{Geometry, PolyMesh, Vec3};

/// Give every condition of `field` the current time.
pub fn set_time<T: FieldValue>(field: &mut GeoField<T>, t: f64) {
    for b in &mut field.bcs {
        b.set_time(t);
    }
}

/// Give every condition of `field` its patch's slice of the face flux `phi` (all faces,
/// internal first; positive out of the domain on patches).
pub fn set_flux<T: FieldValue>(field: &mut GeoField<T>, mesh: &PolyMesh, phi: &[f64]) {
    for (b, p) in field.bcs.iter_mut().zip(&mesh.patches) {
        if !b.is_empty() && p.range().end <= phi.len() {
            b.set_flux(&phi[p.range()]);
        }
    }
}

/// OpenFOAM's `constrainPressure`: on every `fixedFluxPressure` patch of `p` set
/// snGrad(p) = (φ_HbyA − S·U_b)/(|S| rAU_f), so that the corrected flux equals the flux of
/// the velocity boundary values. `phi_hbya` and `rau_f` are indexed by face (all faces).
pub fn constrain_pressure(
    p: &mut GeoField<f64>,
    mesh: &PolyMesh,
    geo: &Geometry,
    phi_hbya: &[f64],
    u: &GeoField<Vec3>,
    rau_f: &[f64],
) {
    for (pi, patch) in mesh.patches.iter().enumerate() {
        if p.bcs[pi].type_name() != "fixedFluxPressure" {
            continue;
        }
        let r = patch.range();
        let ub = &u.boundary[pi];
        let phi_u: Vec<f64> = if ub.len() == patch.size {
            r.clone()
                .zip(ub)
                .map(|(f, v)| geo.face_areas[f].dot(v))
                .collect()
        } else {
            vec![0.0; patch.size]
        };
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let g = constrain_gradient(&ctx, &phi_hbya[r.clone()], &phi_u, &rau_f[r]);
        p.bcs[pi].set_gradient(&g);
    }
}
