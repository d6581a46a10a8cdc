//! Construction of the conditions beyond the basic ones from their patch entries (called by
//! [`super::select`]): reads each type's keywords, reports a missing one with the field
//! file, the line of the entry and the keyword, and computes `value` where OpenFOAM allows it
//! to be omitted.

use super::function1::Function1;
use super::keywords::EntryCtx;
use super::{
    fixed_flux_pressure, fixed_gradient::FixedGradient, inlet_outlet::InletOutlet,
    pressure_inlet_outlet_velocity::PressureInletOutletVelocity,
    rotating_wall_velocity::RotatingWallVelocity, slip, symmetry, symmetry_plane, transform,
    uniform_fixed_value::UniformFixedValue, BoundaryCondition, PatchCtx, Selected,
};
use crate::fields::{FieldValue, PatchField};
use crate::io::foam::FoamError;
use crate::mesh::Vec3;

/// The types built here.
pub const TYPES: &[&str] = &[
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

fn boxed<T: FieldValue>(
    b: impl BoundaryCondition<T> + 'static,
    v: Vec<T>,
) -> Result<Selected<T>, FoamError> {
    Ok((Box::new(b), v))
}

fn to_t<T: FieldValue>(v: &Vec3) -> T {
    T::from_components(&[v.x, v.y, v.z])
}

fn function1<T: FieldValue>(
    e: &EntryCtx<T>,
    key: &str,
    width: usize,
) -> Result<Function1, FoamError> {
    match e.pf.dict.stream(key) {
        Some(items) => Function1::parse(items, width).map_err(|m| e.error(key, format!("{key}: {m}"))),
        None if e.pf.dict.contains(key) => Err(e.error(
            key,
            format!("{key}: the dictionary form of a Function1 is not supported; write it inline (e.g. '{key} table ((0 0) (1 1));')"),
        )),
        None => Err(e.missing(key, "a value or a Function1 (constant, table)")),
    }
}

/// Build the condition of type `pf.bc_type` when it is one of [`TYPES`].
pub fn select<T: FieldValue>(
    pf: &PatchField<T>,
    ctx: &PatchCtx,
    field: &str,
    file: &str,
) -> Option<Result<Selected<T>, FoamError>> {
    if !TYPES.contains(&pf.bc_type.as_str()) {
        return None;
    }
    let e = EntryCtx {
        pf,
        field,
        file,
        n: ctx.size(),
    };
    Some(build(&e, ctx))
}

fn build<T: FieldValue>(e: &EntryCtx<T>, ctx: &PatchCtx) -> Result<Selected<T>, FoamError> {
    let n = e.n;
    let pf = e.pf;
    // the value read, else zeros that the first evaluate replaces
    let value_or_zero = || pf.value.clone().unwrap_or_else(|| vec![T::default(); n]);
    let is_vector = T::N == 3;
    match pf.bc_type.as_str() {
        "fixedGradient" => {
            let g = e.req_field("gradient")?;
            boxed(
                FixedGradient::new::<T>("fixedGradient", &g),
                value_or_zero(),
            )
        }
        "fixedFluxPressure" => {
            if T::N != 1 {
                return Err(e.error("type", format!("type fixedFluxPressure applies to scalar (pressure) fields only, not to a {} field", T::NAME)));
            }
            let g: Vec<f64> = e
                .opt_field("gradient")?
                .map(|g| g.iter().map(|x| x.cmpt(0)).collect())
                .unwrap_or_else(|| vec![0.0; n]);
            boxed::<T>(fixed_flux_pressure::new(&g), value_or_zero())
        }
        "slip" => boxed::<T>(slip::new(), value_or_zero()),
        "symmetry" => boxed::<T>(symmetry::new(), value_or_zero()),
        "symmetryPlane" => {
            let nrm = symmetry_plane::plane_normal(ctx).map_err(|dev| {
                e.error(
                    "type",
                    format!(
                        "symmetryPlane patch is not planar (a face normal differs from the mean normal by {:.3e}); use type symmetry",
                        dev.sqrt()
                    ),
                )
            })?;
            boxed::<T>(symmetry_plane::new(nrm), value_or_zero())
        }
        "inletOutlet" => {
            let vin = e.req_field("inletValue")?;
            e.opt_word("phi")?;
            let v = pf.value.clone().unwrap_or_else(|| vin.clone());
            boxed(InletOutlet::new::<T>(&vin), v)
        }
        "pressureInletOutletVelocity" => {
            if !is_vector {
                return Err(e.vector_only());
            }
            e.opt_word("phi")?;
            let t: Option<Vec<Vec3>> = e.opt_field("tangentialVelocity")?.map(|t| {
                t.iter()
                    .map(|v| Vec3::new(v.cmpt(0), v.cmpt(1), v.cmpt(2)))
                    .collect()
            });
            let normals = transform::unit_normals(ctx);
            let b = PressureInletOutletVelocity::new(&normals, t.as_deref(), pf.value.is_some());
            boxed::<T>(b, value_or_zero())
        }
        "rotatingWallVelocity" => {
            if !is_vector {
                return Err(e.vector_only());
            }
            let origin = e.req_vector("origin")?;
            let axis = e.req_vector("axis")?;
            if axis.norm() == 0.0 {
                return Err(e.error("axis", "'axis' must not be the zero vector"));
            }
            let omega = function1(e, "omega", 1)?;
            let b = RotatingWallVelocity::new(origin, axis, omega);
            let v = match &pf.value {
                Some(v) => v.clone(),
                None => b.velocity(ctx, 0.0).iter().map(to_t::<T>).collect(),
            };
            boxed::<T>(b, v)
        }
        "uniformFixedValue" => {
            let f = function1(e, "uniformValue", T::N)?;
            let b = UniformFixedValue::new(f);
            let v = match &pf.value {
                Some(v) => v.clone(),
                None => vec![b.value_at::<T>(0.0); n],
            };
            boxed::<T>(b, v)
        }
        "interstitialInletVelocity" => {
            // U = inletVelocity/α_phase: the two-fluid solver sets the values each iteration
            if !is_vector {
                return Err(e.vector_only());
            }
            let vin = e.req_field("inletVelocity")?;
            e.opt_word("alpha")?;
            let v = pf.value.clone().unwrap_or(vin);
            boxed::<T>(
                super::fixed_value::FixedValue::new("interstitialInletVelocity"),
                v,
            )
        }
        "prghPressure" => {
            // p_rgh = p − ρ g·x: the two-fluid solver sets the values from `p` and ρ
            if T::N != 1 {
                return Err(e.error(
                    "type",
                    "type prghPressure applies to p_rgh (a scalar field) only",
                ));
            }
            let pv = e.req_field("p")?;
            let v = pf.value.clone().unwrap_or(pv);
            boxed::<T>(super::fixed_value::FixedValue::new("prghPressure"), v)
        }
        "JohnsonJacksonParticleSlip" => {
            // partial slip of the particles (Johnson & Jackson 1987): the two-fluid solver
            // sets the values from α, g0, Θ and μ of the wall cells each iteration
            if !is_vector {
                return Err(e.vector_only());
            }
            let phi =
                e.pf.dict
                    .scalar("specularityCoefficient")
                    .ok_or_else(|| e.missing("specularityCoefficient", "a number in [0, 1]"))?;
            if !(0.0..=1.0).contains(&phi) {
                return Err(e.error(
                    "specularityCoefficient",
                    format!("specularityCoefficient {phi} is outside [0, 1]"),
                ));
            }
            if e.pf.dict.contains("omega") {
                e.req_vector("origin")?;
                e.req_vector("axis")?;
                function1(e, "omega", 1)?;
            }
            boxed::<T>(
                super::fixed_value::FixedValue::new("JohnsonJacksonParticleSlip"),
                value_or_zero(),
            )
        }
        "JohnsonJacksonParticleTheta" => {
            // the Θ flux of Johnson & Jackson (1987): slip production minus collisional
            // dissipation at the wall; the two-fluid solver sets the gradient
            if T::N != 1 {
                return Err(e.error(
                    "type",
                    "type JohnsonJacksonParticleTheta applies to Theta (a scalar field) only",
                ));
            }
            for key in ["specularityCoefficient", "restitutionCoefficient"] {
                let v =
                    e.pf.dict
                        .scalar(key)
                        .ok_or_else(|| e.missing(key, "a number in [0, 1]"))?;
                if !(0.0..=1.0).contains(&v) {
                    return Err(e.error(key, format!("{key} {v} is outside [0, 1]")));
                }
            }
            boxed::<T>(
                FixedGradient::new::<T>("JohnsonJacksonParticleTheta", &vec![T::default(); n]),
                value_or_zero(),
            )
        }
        "kqRWallFunction" | "epsilonWallFunction" => {
            // wall functions of k–ε (the gas's RAS model): a zero gradient at the face; the
            // k–ε solver fixes ε in the wall cells of epsilonWallFunction patches
            if T::N != 1 {
                return Err(e.error(
                    "type",
                    format!(
                        "type {} applies to k or epsilon (scalar fields) only",
                        e.pf.bc_type
                    ),
                ));
            }
            boxed::<T>(
                FixedGradient::new::<T>(
                    if e.pf.bc_type == "kqRWallFunction" {
                        "kqRWallFunction"
                    } else {
                        "epsilonWallFunction"
                    },
                    &vec![T::default(); n],
                ),
                value_or_zero(),
            )
        }
        other => Err(e.error("type", format!("type {other} is not built here"))),
    }
}
