//! Drag: the momentum exchange coefficient K \[kg/(m³ s)\] of the particle–gas pair, with the
//! force on the particles K (U_g − U_p) per unit volume (the seed's I_p).
//!
//! As in OpenFOAM's twoPhaseEulerFoam, every model gives the dimensionless C_D Re of a
//! particle in the swarm as a function of the dispersed fraction α_d and the particle
//! Reynolds number Re = |U_r| d ρ_c / μ_c (no voidage factor), and
//!
//! K = max(α_d, residualAlpha_d) · 3/4 · C_D Re · C_s · μ_c / d²,
//!
//! with C_s the swarm correction. Written this way K is finite at zero slip. The entry is the
//! dictionary of a `drag ( (particles in air) { ... } );` list of constant/phaseProperties:
//!
//! ```text
//! type            GidaspowErgunWenYu;   // a name of [`NAMES`]
//! residualRe      1e-3;                 // required by SchillerNaumann, WenYu,
//!                                       //   GidaspowSchillerNaumann, GidaspowErgunWenYu
//! swarmCorrection { type none; }        // required; none | TomiyamaSwarm (l, residualAlpha)
//! ```
//!
//! The residual fractions are those of the phases (`residualAlpha` of the `particles` and
//! `air` dictionaries), passed in. [`pair_entry`] finds the entry of a pair.

use crate::io::foam::{Dict, FoamError, Item, List};
use std::fmt::Debug;

pub mod ergun;
pub mod gidaspow_ergun_wen_yu;
pub mod gidaspow_schiller_naumann;
pub mod schiller_naumann;
pub mod swarm;
pub mod syamlal_obrien;
pub mod wen_yu;

pub use ergun::Ergun;
pub use gidaspow_ergun_wen_yu::GidaspowErgunWenYu;
pub use gidaspow_schiller_naumann::GidaspowSchillerNaumann;
pub use schiller_naumann::SchillerNaumann;
pub use swarm::SwarmCorrection;
pub use syamlal_obrien::SyamlalOBrien;
pub use wen_yu::WenYu;

/// A drag model: C_D Re of a particle in the swarm.
pub trait DragModel: Debug + Send + Sync {
    /// The OpenFOAM name.
    fn name(&self) -> &'static str;
    /// C_D Re \[-\] at dispersed fraction `alpha_d` and Re = |U_r| d ρ_c/μ_c (α_c = 1 − α_d).
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64;
}

/// The valid drag `type` names.
pub const NAMES: &[&str] = &[
    "SchillerNaumann",
    "WenYu",
    "Ergun",
    "GidaspowErgunWenYu",
    "GidaspowSchillerNaumann",
    "SyamlalOBrien",
];

/// Reads `residualRe` (required, > 0).
pub(crate) fn residual_re(d: &Dict) -> Result<f64, FoamError> {
    super::coeffs::req(d, "residualRe", super::coeffs::positive, "positive")
}

/// The drag of one phase pair.
#[derive(Debug)]
pub struct Drag {
    /// The model (`type`).
    pub model: Box<dyn DragModel>,
    /// `swarmCorrection`.
    pub swarm: SwarmCorrection,
    /// residualAlpha of the dispersed phase.
    pub residual_alpha: f64,
}

impl Drag {
    /// From the pair's entry, with the residual fractions of the dispersed and the
    /// continuous phase.
    pub fn from_dict(
        d: &Dict,
        residual_alpha_dispersed: f64,
        residual_alpha_continuous: f64,
    ) -> Result<Self, FoamError> {
        let name = super::coeffs::select(d, "type", NAMES)?;
        let rc = residual_alpha_continuous;
        let model: Box<dyn DragModel> = match name.as_str() {
            "SchillerNaumann" => Box::new(SchillerNaumann::from_dict(d)?),
            "WenYu" => Box::new(WenYu::from_dict(d, rc)?),
            "Ergun" => Box::new(Ergun::new(rc)),
            "GidaspowErgunWenYu" => Box::new(GidaspowErgunWenYu::from_dict(d, rc)?),
            "GidaspowSchillerNaumann" => Box::new(GidaspowSchillerNaumann::from_dict(d, rc)?),
            _ => Box::new(SyamlalOBrien::new(rc)),
        };
        let swarm =
            SwarmCorrection::from_dict(d.req_dict("swarmCorrection")?, residual_alpha_dispersed)?;
        Ok(Drag {
            model,
            swarm,
            residual_alpha: residual_alpha_dispersed,
        })
    }

    /// K \[kg/(m³ s)\] from the dispersed fraction, the slip |U_d − U_c| \[m/s\], the continuous
    /// phase's density ρ_c \[kg/m³\] and dynamic viscosity μ_c \[Pa s\], and the diameter d \[m\].
    pub fn k(&self, alpha_d: f64, slip: f64, rho_c: f64, mu_c: f64, d: f64) -> f64 {
        let re = slip.abs() * d * rho_c / mu_c;
        alpha_d.max(self.residual_alpha)
            * 0.75
            * self.model.cd_re(alpha_d, re)
            * self.swarm.cs(1.0 - alpha_d)
            * mu_c
            / (d * d)
    }

    /// K over a field (uniform ρ_c, μ_c, d).
    pub fn k_field(
        &self,
        alpha_d: &[f64],
        slip: &[f64],
        rho_c: f64,
        mu_c: f64,
        d: f64,
        out: &mut [f64],
    ) {
        assert!(alpha_d.len() == slip.len() && alpha_d.len() == out.len());
        for i in 0..alpha_d.len() {
            out[i] = self.k(alpha_d[i], slip[i], rho_c, mu_c, d);
        }
    }
}

/// The dictionary of the `(dispersed in continuous)` entry of the pair list `key` (e.g.
/// `drag`) of phaseProperties, e.g. `pair_entry(pp, "drag", "particles", "air")`.
pub fn pair_entry<'a>(
    pp: &'a Dict,
    key: &str,
    dispersed: &str,
    continuous: &str,
) -> Result<&'a Dict, FoamError> {
    let items = match pp
        .stream(key)
        .and_then(|s| s.first())
        .and_then(|i| i.as_list())
    {
        Some(List::Items(items)) => items,
        _ => {
            return Err(FoamError::content(
                pp.location(key),
                format!("'{key}' must be a list of (phase in phase) {{ ... }} entries"),
            ))
        }
    };
    let mut found = Vec::new();
    for w in items.windows(2) {
        if let (Some(List::Items(pair)), Item::Dict(d)) = (w[0].as_list(), &w[1]) {
            let words: Vec<&str> = pair.iter().filter_map(|i| i.as_word()).collect();
            if words == [dispersed, "in", continuous] {
                return Ok(d);
            }
            found.push(format!("({})", words.join(" ")));
        }
    }
    Err(FoamError::content(
        pp.location(key),
        format!(
            "'{key}' has no entry for ({dispersed} in {continuous}) (entries: {})",
            if found.is_empty() {
                "none".into()
            } else {
                found.join(", ")
            }
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, dict};

    const RHO: f64 = 1.2;
    const MU: f64 = 1.85e-5;

    fn drag(ty: &str) -> Drag {
        let d = dict(&format!(
            "type {ty}; residualRe 1e-3; swarmCorrection {{ type none; }}"
        ));
        Drag::from_dict(&d, 1e-6, 0.0).unwrap()
    }

    /// python3 (published forms, see each model's file), rho_g 1.2, mu_g 1.85e-5, at
    /// (alpha_d, slip, d) = (0.01, 0.5, 3e-3) Re 97.3, (0.1, 0.05, 3e-4) Re 0.973,
    /// (0.3, 0.5, 3e-3), (0.55, 0.01, 3e-3) Re 1.95, (0.05, 10, 3e-3) Re 1946 (Newton range)
    const POINTS: [(f64, f64, f64); 5] = [
        (0.01, 0.5, 3e-3),
        (0.1, 0.05, 3e-4),
        (0.3, 0.5, 3e-3),
        (0.55, 0.01, 3e-3),
        (0.05, 10.0, 3e-3),
    ];

    fn check(ty: &str, expect: [f64; 5]) {
        let m = drag(ty);
        for ((a, s, d), k) in POINTS.into_iter().zip(expect) {
            assert_close(m.k(a, s, RHO, MU, d), k, 1e-12);
        }
    }

    #[test]
    fn schiller_naumann() {
        // 0.75*Cd(Re)*ad*rho*slip/d, Cd = 24/Re*(1+0.15*Re**0.687) (Re < 1000) else 0.44
        check(
            "SchillerNaumann",
            [
                1.658600266166067,
                424.46508888426996,
                49.758007984982015,
                25.172680745779797,
                66.0,
            ],
        );
    }

    #[test]
    fn wen_yu() {
        // 0.75*Cd(ac*Re)*ad*ac*rho*slip/d*ac**-2.65
        check(
            "WenYu",
            [
                1.6942620052614314,
                556.1483989803759,
                106.42318836103631,
                191.9918835607258,
                71.82902754899774,
            ],
        );
    }

    #[test]
    fn gidaspow_schiller_naumann_is_wen_yu() {
        // Enwald et al. (1996) eq. 86-87: the same published formula as Wen & Yu
        check(
            "GidaspowSchillerNaumann",
            [
                1.6942620052614314,
                556.1483989803759,
                106.42318836103631,
                191.9918835607258,
                71.82902754899774,
            ],
        );
    }

    #[test]
    fn ergun() {
        // 150*ad**2*mu/(ac*d**2) + 1.75*ad*rho*slip/d
        check(
            "Ergun",
            [
                3.531144781144781,
                377.59259259259255,
                144.64285714285714,
                211.11851851851858,
                350.81140350877195,
            ],
        );
    }

    #[test]
    fn gidaspow_ergun_wen_yu() {
        // Ergun for ac < 0.8, Wen-Yu above
        check(
            "GidaspowErgunWenYu",
            [
                1.6942620052614314,
                556.1483989803759,
                144.64285714285714,
                211.11851851851858,
                71.82902754899774,
            ],
        );
    }

    #[test]
    fn syamlal_obrien() {
        // 0.75*ad*ac*rho/(Vr**2*d)*(0.63+4.8/sqrt(Re/Vr))**2*slip, Vr of Garside & Al-Dibouni
        check(
            "SyamlalOBrien",
            [
                1.9368460632086775,
                656.1498690430337,
                125.53886316496039,
                129.84340780808807,
                100.2171920008262,
            ],
        );
    }

    #[test]
    fn zero_slip_and_limits() {
        // python3, slip -> 0 at (0.3, d 3e-3): SN 18*mu*ad/d**2; WY 18*mu*ad*ac**-2.65/d**2;
        // SO 0.75*ad*ac*4.8**2*mu/(A*d**2) with A = ac**4.14; Ergun 150*ad**2*mu/(ac*d**2)
        assert_close(
            drag("SchillerNaumann").k(0.3, 0.0, RHO, MU, 3e-3),
            11.099999999999998,
            1e-13,
        );
        assert_close(
            drag("WenYu").k(0.3, 0.0, RHO, MU, 3e-3),
            28.56361513322963,
            1e-13,
        );
        assert_close(
            drag("SyamlalOBrien").k(0.3, 0.0, RHO, MU, 3e-3),
            32.65775797525221,
            1e-13,
        );
        assert_close(
            drag("Ergun").k(0.3, 0.0, RHO, MU, 3e-3),
            39.64285714285714,
            1e-13,
        );
        for ty in NAMES {
            let m = drag(ty);
            // alpha_d -> 0: K -> residualAlpha_d * K_i, finite and non-negative
            let k0 = m.k(0.0, 0.5, RHO, MU, 3e-3);
            assert!((0.0..1e-3).contains(&k0), "{ty}: {k0}");
            // alpha_d -> alpha_max
            let km = m.k(0.64, 0.5, RHO, MU, 3e-3);
            assert!(km.is_finite() && km > 0.0, "{ty}: {km}");
            // slip sign does not matter
            assert_eq!(m.k(0.3, -0.5, RHO, MU, 3e-3), m.k(0.3, 0.5, RHO, MU, 3e-3));
        }
    }

    #[test]
    fn swarm_correction() {
        // TomiyamaSwarm l = 1: Cs = ac**(3-2l) = ac; python3: SN at (0.3, 0.5, 3e-3) * 0.7
        let d = dict(
            "type SchillerNaumann; residualRe 1e-3; swarmCorrection { type TomiyamaSwarm; l 1; }",
        );
        let m = Drag::from_dict(&d, 1e-6, 0.0).unwrap();
        assert_close(m.k(0.3, 0.5, RHO, MU, 3e-3), 34.830605589487405, 1e-13);
    }

    #[test]
    fn bad_entries_name_the_keyword() {
        let e = |text: &str| {
            Drag::from_dict(&dict(text), 1e-6, 0.0)
                .unwrap_err()
                .to_string()
        };
        let s = e("type Stokes; residualRe 1e-3; swarmCorrection { type none; }");
        assert!(
            s.contains("unknown type 'Stokes' (valid: SchillerNaumann, WenYu, Ergun, GidaspowErgunWenYu, GidaspowSchillerNaumann, SyamlalOBrien)"),
            "{s}"
        );
        let s = e("type WenYu; swarmCorrection { type none; }");
        assert!(s.contains("missing keyword 'residualRe'"), "{s}");
        let s = e("type GidaspowErgunWenYu; swarmCorrection { type none; }");
        assert!(s.contains("missing keyword 'residualRe'"), "{s}");
        let s = e("type Ergun;");
        assert!(s.contains("missing keyword 'swarmCorrection'"), "{s}");
        let s = e("type Ergun; swarmCorrection { type Zuber; }");
        assert!(
            s.contains("unknown type 'Zuber' (valid: none, TomiyamaSwarm)"),
            "{s}"
        );
        let s = e("type Ergun; swarmCorrection { type TomiyamaSwarm; }");
        assert!(s.contains("missing keyword 'l'"), "{s}");
        // Ergun and SyamlalOBrien need no residualRe (as in OpenFOAM)
        assert!(Drag::from_dict(
            &dict("type Ergun; swarmCorrection { type none; }"),
            1e-6,
            0.0
        )
        .is_ok());
    }

    #[test]
    fn reads_the_fluidised_bed_phase_properties() {
        // the drag list of OpenFOAM 1912's twoPhaseEulerFoam/RAS/fluidisedBed
        let pp = dict(
            "phases (particles air);
             drag
             (
                 (particles in air)
                 {
                     type            GidaspowErgunWenYu;
                     residualRe      1e-3;
                     swarmCorrection
                     {
                         type        none;
                     }
                 }
             );",
        );
        let d = pair_entry(&pp, "drag", "particles", "air").unwrap();
        let m = Drag::from_dict(d, 1e-6, 0.0).unwrap();
        assert_eq!(m.model.name(), "GidaspowErgunWenYu");
        let e = pair_entry(&pp, "drag", "air", "particles")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no entry for (air in particles) (entries: (particles in air))"),
            "{e}"
        );
        let e = pair_entry(&pp, "lift", "particles", "air")
            .unwrap_err()
            .to_string();
        assert!(e.contains("'lift' must be a list"), "{e}");
    }
}
