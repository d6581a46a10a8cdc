//! Closures of the Eulerian two-fluid model with kinetic theory of granular flow (SPEC §4,
//! the seed's section 2), selected by OpenFOAM's names and read from OpenFOAM's dictionaries
//! (work in progress: the module table comes with the last model families).

pub mod coeffs;
pub mod conductivity;
pub mod drag;
pub mod frictional_stress;
pub mod granular_pressure;
pub mod granular_temperature;
pub mod kinetic_theory;
pub mod radial;
pub mod viscosity;

pub use drag::Drag;
pub use kinetic_theory::KineticTheory;

#[cfg(test)]
pub(crate) mod test_util {
    use crate::io::foam::{parse_str, Dict};

    /// A dictionary from OpenFOAM text.
    pub fn dict(text: &str) -> Dict {
        parse_str(text, "test").unwrap().dict
    }

    /// |got − want| <= rtol |want| (exact when rtol = 0).
    #[track_caller]
    pub fn assert_close(got: f64, want: f64, rtol: f64) {
        let ok = if rtol == 0.0 {
            got == want
        } else {
            (got - want).abs() <= rtol * want.abs()
        };
        assert!(ok, "got {got:e}, want {want:e} (rtol {rtol:e})");
    }

    /// The analytic derivative `d` of `f` at `x` against a central finite difference, within
    /// `tol` relative to |d| + |f(x)| (the scale of the function).
    #[track_caller]
    pub fn fd_check(f: impl Fn(f64) -> f64, d: f64, x: f64, tol: f64) {
        let h = 1e-6 * x.abs().max(1e-3);
        let fd = (f(x + h) - f(x - h)) / (2.0 * h);
        let scale = d.abs() + f(x).abs();
        assert!(
            (fd - d).abs() <= tol * scale.max(1e-300),
            "at {x}: analytic {d:e}, finite difference {fd:e}"
        );
    }
}
