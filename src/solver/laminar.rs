//! Laminar momentum transport as pimpleFoam selects it (`constant/turbulenceProperties` or
//! `momentumTransport`): `simulationType laminar` with `laminarModel Stokes` (Newtonian,
//! the default). Other models are refused with the list of valid ones.

use crate::io::foam::{read_file, FoamError};
use std::path::Path;

/// Valid laminar models.
pub const LAMINAR_MODELS: &[&str] = &["Stokes"];

/// Check that the case asks for Newtonian laminar flow.
pub fn check_laminar(case: &Path) -> Result<(), FoamError> {
    let p = case.join("constant/turbulenceProperties");
    if !crate::io::foam::file::resolve(&p).exists() {
        return Ok(());
    }
    let f = read_file(&p)?;
    let st = f.dict.req_word("simulationType")?;
    if st != "laminar" {
        return Err(FoamError::content(
            f.dict.location("simulationType"),
            format!("simulationType '{st}' is not available yet (valid: laminar)"),
        ));
    }
    if let Some(l) = f.dict.sub_dict("laminar") {
        if let Some(m) = l.word("laminarModel") {
            if !LAMINAR_MODELS.contains(&m.as_str()) {
                return Err(FoamError::content(
                    l.location("laminarModel"),
                    format!(
                        "laminarModel '{m}' is not available yet (valid: {})",
                        LAMINAR_MODELS.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(())
}
