//! `constant/dynamicMeshDict` for rigid rotation, in the forms OpenFOAM 1912 reads:
//!
//! ```text
//! dynamicFvMesh   dynamicMotionSolverFvMesh;     // or staticFvMesh (no motion)
//! motionSolver    solidBody;
//! cellZone        rotor;
//! solidBodyMotionFunction  rotatingMotion;
//! origin (0 0 0);  axis (0 0 1);  omega 6.2832;   // rad/s, a Function1 (constant, table)
//! ```
//!
//! The entries after `motionSolver` may also sit in a `solidBodyCoeffs` (or, with
//! `dynamicFvMesh solidBodyMotionFvMesh`, a `solidBodyMotionFvMeshCoeffs`) sub-dictionary, and
//! `origin`/`axis`/`omega` in a `rotatingMotionCoeffs` sub-dictionary, as older tutorials
//! write them.

use crate::fields::bc::function1::Function1;
use crate::io::foam::{read_file, Dict, FoamError};
use crate::mesh::Vec3;
use std::path::Path;

/// One rigidly rotating cell zone.
#[derive(Debug, Clone)]
pub struct RotatingZoneSpec {
    /// The cellZone that rotates.
    pub cell_zone: String,
    /// A point on the axis.
    pub origin: Vec3,
    /// Unit axis.
    pub axis: Vec3,
    /// Angular velocity (rad/s) as a function of time.
    pub omega: Function1,
    /// Where it was read (for messages).
    pub location: String,
}

impl RotatingZoneSpec {
    /// ω(t).
    pub fn omega_at(&self, t: f64) -> f64 {
        self.omega.scalar(t)
    }
    /// θ(t) = ∫₀ᵗ ω dt (exact for constant and piecewise-linear tables, clamped outside).
    pub fn angle(&self, t: f64) -> f64 {
        match &self.omega {
            Function1::Constant(c) => c[0] * t,
            Function1::Table { times, values, .. } => {
                let f = |x: f64| self.omega.scalar(x);
                // integrate the piecewise-linear function from 0 to t
                let (a, b, sign) = if t >= 0.0 {
                    (0.0, t, 1.0)
                } else {
                    (t, 0.0, -1.0)
                };
                let mut knots = vec![a];
                knots.extend(times.iter().copied().filter(|&x| x > a && x < b));
                knots.push(b);
                let _ = values;
                sign * knots
                    .windows(2)
                    .map(|w| 0.5 * (w[1] - w[0]) * (f(w[0]) + f(w[1])))
                    .sum::<f64>()
            }
        }
    }
}

/// What the case's mesh does.
#[derive(Debug, Clone)]
pub enum MotionSpec {
    /// No dynamicMeshDict, or `staticFvMesh`.
    Static,
    /// Rigid rotation of cell zones.
    Rotating(Vec<RotatingZoneSpec>),
}

const VALID_MESH: &[&str] = &[
    "staticFvMesh",
    "dynamicMotionSolverFvMesh",
    "solidBodyMotionFvMesh",
];

fn vector(d: &Dict, key: &str) -> Result<Vec3, FoamError> {
    let items = d.stream(key).ok_or_else(|| {
        FoamError::content(
            d.location(key),
            format!("missing keyword '{key}' (a vector (x y z) expected)"),
        )
    })?;
    match crate::fields::bc::function1::numbers(items) {
        Some(v) if v.len() == 3 => Ok(Vec3::new(v[0], v[1], v[2])),
        _ => Err(FoamError::content(
            d.location(key),
            format!("'{key}' must be a vector (x y z)"),
        )),
    }
}

/// Read `constant/dynamicMeshDict` of `case` (absent: static).
pub fn read_dynamic_mesh_dict(case: &Path) -> Result<MotionSpec, FoamError> {
    let path = case.join("constant/dynamicMeshDict");
    if !crate::io::foam::file::resolve(&path).exists() {
        return Ok(MotionSpec::Static);
    }
    let f = read_file(&path)?;
    let d = &f.dict;
    let kind = d.req_word("dynamicFvMesh")?;
    let coeffs: &Dict = match kind.as_str() {
        "staticFvMesh" => return Ok(MotionSpec::Static),
        "dynamicMotionSolverFvMesh" => {
            let solver = d.req_word("motionSolver")?;
            if solver != "solidBody" {
                return Err(FoamError::content(
                    d.location("motionSolver"),
                    format!("unsupported motionSolver '{solver}' (valid: solidBody)"),
                ));
            }
            d.sub_dict("solidBodyCoeffs").unwrap_or(d)
        }
        "solidBodyMotionFvMesh" => d.sub_dict("solidBodyMotionFvMeshCoeffs").unwrap_or(d),
        other => {
            return Err(FoamError::content(
                d.location("dynamicFvMesh"),
                format!(
                    "unsupported dynamicFvMesh '{other}' (valid: {})",
                    VALID_MESH.join(", ")
                ),
            ))
        }
    };
    if coeffs.contains("cellSet") && !coeffs.contains("cellZone") {
        return Err(FoamError::content(
            coeffs.location("cellSet"),
            "solidBody motion of a cellSet is not supported: give the rotating cells as a cellZone ('cellZone rotor;')",
        ));
    }
    let zone = coeffs.req_word("cellZone")?;
    let func = coeffs.req_word("solidBodyMotionFunction")?;
    if func != "rotatingMotion" {
        return Err(FoamError::content(
            coeffs.location("solidBodyMotionFunction"),
            format!("unsupported solidBodyMotionFunction '{func}' (valid: rotatingMotion)"),
        ));
    }
    let rm = coeffs.sub_dict("rotatingMotionCoeffs").unwrap_or(coeffs);
    let origin = vector(rm, "origin")?;
    let axis = vector(rm, "axis")?;
    if axis.norm() == 0.0 || !axis.norm().is_finite() {
        return Err(FoamError::content(
            rm.location("axis"),
            "'axis' must not be the zero vector",
        ));
    }
    let omega_items = rm.stream("omega").ok_or_else(|| {
        FoamError::content(
            rm.location("omega"),
            "missing keyword 'omega' (angular velocity in rad/s expected)",
        )
    })?;
    let omega = Function1::parse(omega_items, 1)
        .map_err(|m| FoamError::content(rm.location("omega"), format!("omega: {m}")))?;
    Ok(MotionSpec::Rotating(vec![RotatingZoneSpec {
        cell_zone: zone,
        origin,
        axis: axis.normalize(),
        omega,
        location: coeffs.location("cellZone"),
    }]))
}
