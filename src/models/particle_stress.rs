//! The particle-phase stress model of constant/turbulenceProperties.particles:
//! `simulationType RAS;` with `RAS { RASModel kineticTheory | phasePressure; ... }` and the
//! matching `kineticTheoryCoeffs` / `phasePressureCoeffs` (as twoPhaseEulerFoam reads them).

use super::coeffs;
use super::kinetic_theory::KineticTheory;
use super::phase_pressure::PhasePressure;
use crate::io::foam::{Dict, FoamError};

/// The selected particle-stress model.
#[derive(Debug)]
pub enum ParticleStress {
    /// `kineticTheory`.
    KineticTheory(KineticTheory),
    /// `phasePressure`.
    PhasePressure(PhasePressure),
}

/// The valid `RASModel` names for the particle phase.
pub const NAMES: &[&str] = &["kineticTheory", "phasePressure"];

impl ParticleStress {
    /// From the whole turbulenceProperties.particles dictionary.
    pub fn from_dict(d: &Dict) -> Result<Self, FoamError> {
        coeffs::select(d, "simulationType", &["RAS"])?;
        let ras = d.req_dict("RAS")?;
        match coeffs::select(ras, "RASModel", NAMES)?.as_str() {
            "kineticTheory" => Ok(ParticleStress::KineticTheory(KineticTheory::from_dict(
                ras.req_dict("kineticTheoryCoeffs")?,
            )?)),
            _ => Ok(ParticleStress::PhasePressure(PhasePressure::from_dict(
                ras.req_dict("phasePressureCoeffs")?,
            )?)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::foam::read_file;
    use std::path::Path;

    const TUTORIALS: &str =
        "/usr/share/doc/openfoam-examples/examples/multiphase/twoPhaseEulerFoam";

    #[test]
    fn reads_the_openfoam_fluidised_bed_tutorials() {
        // OpenFOAM 1912's own files, when the examples package is installed
        for (case, model) in [
            ("RAS/fluidisedBed", "kineticTheory"),
            ("laminar/fluidisedBed", "phasePressure"),
        ] {
            let p = Path::new(TUTORIALS)
                .join(case)
                .join("constant/turbulenceProperties.particles");
            if !p.exists() {
                eprintln!("skipped: {} not installed", p.display());
                continue;
            }
            let f = read_file(&p).unwrap();
            match (ParticleStress::from_dict(&f.dict).unwrap(), model) {
                (ParticleStress::KineticTheory(k), "kineticTheory") => {
                    assert_eq!(k.frictional_stress.name(), "JohnsonJackson");
                    assert_eq!(k.alpha_max, 0.62);
                }
                (ParticleStress::PhasePressure(p), "phasePressure") => {
                    assert_eq!(
                        (p.pre_alpha_exp, p.exp_max, p.alpha_max, p.g0),
                        (500.0, 1000.0, 0.62, 1000.0)
                    );
                }
                (m, _) => panic!("{case}: got {m:?}"),
            }
        }
    }

    #[test]
    fn unknown_ras_model_lists_the_valid_ones() {
        let d = crate::models::test_util::dict("simulationType RAS; RAS { RASModel kEpsilon; }");
        let e = ParticleStress::from_dict(&d).unwrap_err().to_string();
        assert!(
            e.contains("unknown RASModel 'kEpsilon' (valid: kineticTheory, phasePressure)"),
            "{e}"
        );
        let d = crate::models::test_util::dict("simulationType laminar;");
        let e = ParticleStress::from_dict(&d).unwrap_err().to_string();
        assert!(
            e.contains("unknown simulationType 'laminar' (valid: RAS)"),
            "{e}"
        );
    }
}
