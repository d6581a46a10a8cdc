//! Multiple reference frame zones (`constant/MRFProperties`, OpenFOAM's MRFZone), absolute
//! velocity formulation: in the cells of the zone the momentum equation gains the frame
//! term and the flux is relative to the rotating frame,
//!
//! ∂U/∂t + ∇·(φ_r U) + Ω × U = −∇p + ∇·(ν∇U),   φ_r = φ − (Ω × (C_f − o))·S_f,
//!
//! with Ω = ω a. As OpenFOAM 1912 does: every internal face touching a zone cell is a zone
//! face (its flux made relative, its ddtCorr zeroed); boundary faces of zone cells on
//! patches not listed in `nonRotatingPatches` (and not coupled or empty) rotate with the
//! frame: U_b = Ω × (C_f − o), relative flux 0; on the listed patches the flux is made
//! relative. Ω × U is explicit (source −V Ω × U).
//!
//! ```text
//! MRF1
//! {
//!     cellZone    rotor;
//!     active      yes;
//!     nonRotatingPatches ();
//!     origin    (0 0 0);
//!     axis      (0 0 1);
//!     omega     104.72;      // rad/s, a Function1 (constant, table)
//! }
//! ```

use crate::fields::bc::function1::Function1;
use crate::fields::GeoField;
use crate::io::foam::{read_file, EntryValue, FoamError};
use crate::matrix::FvMatrix;
use crate::mesh::{Geometry, PolyMesh, Vec3};
use std::path::Path;

/// One MRF zone.
#[derive(Debug, Clone)]
pub struct MrfZone {
    /// Entry name (`MRF1`).
    pub name: String,
    /// cellZone name.
    pub cell_zone: String,
    cells: Vec<u32>,
    internal_faces: Vec<u32>,
    /// (patch, local face) rotating with the frame.
    included: Vec<(usize, usize)>,
    /// (patch, local face) of nonRotatingPatches.
    excluded: Vec<(usize, usize)>,
    origin: Vec3,
    axis: Vec3,
    omega: Function1,
}

fn vector(d: &crate::io::foam::Dict, key: &str) -> Result<Vec3, FoamError> {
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

/// Read `constant/MRFProperties` (absent: no zone).
pub fn read(case: &Path, mesh: &PolyMesh) -> Result<Vec<MrfZone>, FoamError> {
    let path = case.join("constant/MRFProperties");
    if !crate::io::foam::file::resolve(&path).exists() {
        return Ok(vec![]);
    }
    let f = read_file(&path)?;
    let mut zones = vec![];
    for e in &f.dict.entries {
        let EntryValue::Dict(d) = &e.value else {
            continue;
        };
        if !d.opt_switch("active")?.unwrap_or(true) {
            continue;
        }
        let zone = d.req_word("cellZone")?;
        let cz = mesh.cell_zone(&zone).ok_or_else(|| {
            FoamError::content(
                d.location("cellZone"),
                format!(
                    "MRF zone {}: cellZone '{zone}' not found (cellZones: {})",
                    e.key,
                    mesh.cell_zones
                        .iter()
                        .map(|z| z.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        let origin = vector(d, "origin")?;
        let axis = vector(d, "axis")?;
        if axis.norm() == 0.0 {
            return Err(FoamError::content(
                d.location("axis"),
                "'axis' must not be the zero vector",
            ));
        }
        let items = d.stream("omega").ok_or_else(|| {
            FoamError::content(d.location("omega"), "missing keyword 'omega' (rad/s)")
        })?;
        let omega = Function1::parse(items, 1)
            .map_err(|m| FoamError::content(d.location("omega"), format!("omega: {m}")))?;
        let non_rot = d.word_list("nonRotatingPatches").unwrap_or_default();
        for n in &non_rot {
            if mesh.patch_index(n).is_none() {
                return Err(FoamError::content(
                    d.location("nonRotatingPatches"),
                    format!(
                        "nonRotatingPatches: no patch '{n}' (patches: {})",
                        mesh.patches
                            .iter()
                            .map(|p| p.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        let mut in_zone = vec![false; mesh.n_cells];
        for &c in &cz.labels {
            if (c as usize) < mesh.n_cells {
                in_zone[c as usize] = true;
            }
        }
        let internal_faces = (0..mesh.n_internal_faces() as u32)
            .filter(|&f| {
                in_zone[mesh.owner[f as usize] as usize]
                    || in_zone[mesh.neighbour[f as usize] as usize]
            })
            .collect();
        let (mut included, mut excluded) = (vec![], vec![]);
        for (pi, p) in mesh.patches.iter().enumerate() {
            let coupled = matches!(p.patch_type.as_str(), "cyclic" | "cyclicAMI" | "processor");
            let excl = coupled || non_rot.contains(&p.name);
            if p.patch_type == "empty" && !excl {
                continue;
            }
            for (k, f) in p.range().enumerate() {
                if in_zone[mesh.owner[f] as usize] {
                    if excl {
                        excluded.push((pi, k));
                    } else {
                        included.push((pi, k));
                    }
                }
            }
        }
        zones.push(MrfZone {
            name: e.key.clone(),
            cell_zone: zone,
            cells: cz.labels.clone(),
            internal_faces,
            included,
            excluded,
            origin,
            axis: axis.normalize(),
            omega,
        });
    }
    Ok(zones)
}

impl MrfZone {
    /// Ω at time `t`.
    pub fn omega(&self, t: f64) -> Vec3 {
        self.axis * self.omega.scalar(t)
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.cells.len()
    }

    /// source −= V Ω × U in the zone's cells.
    pub fn add_coriolis(&self, m: &mut FvMatrix<Vec3>, u: &[Vec3], geo: &Geometry, t: f64) {
        let om = self.omega(t);
        for &c in &self.cells {
            let c = c as usize;
            m.source[c] -= geo.cell_volumes[c] * om.cross(&u[c]);
        }
    }

    /// φ → φ − (Ω × (C_f − o))·S_f on zone faces; 0 on rotating boundary faces.
    pub fn make_relative(&self, phi: &mut [f64], mesh: &PolyMesh, geo: &Geometry, t: f64) {
        let om = self.omega(t);
        let frame = |f: usize| {
            om.cross(&(geo.face_centres[f] - self.origin))
                .dot(&geo.face_areas[f])
        };
        for &f in &self.internal_faces {
            phi[f as usize] -= frame(f as usize);
        }
        for &(pi, k) in &self.included {
            phi[mesh.patches[pi].start + k] = 0.0;
        }
        for &(pi, k) in &self.excluded {
            let f = mesh.patches[pi].start + k;
            phi[f] -= frame(f);
        }
    }

    /// Clear `mask` on every zone face (OpenFOAM's zeroFilter of ddtCorr).
    pub fn zero_filter(&self, mask: &mut [bool], mesh: &PolyMesh) {
        for &f in &self.internal_faces {
            mask[f as usize] = false;
        }
        for &(pi, k) in self.included.iter().chain(&self.excluded) {
            mask[mesh.patches[pi].start + k] = false;
        }
    }

    /// U_b = Ω × (C_f − o) on the rotating boundary faces.
    pub fn correct_boundary_velocity(
        &self,
        u: &mut GeoField<Vec3>,
        mesh: &PolyMesh,
        geo: &Geometry,
        t: f64,
    ) {
        let om = self.omega(t);
        for &(pi, k) in &self.included {
            let f = mesh.patches[pi].start + k;
            if let Some(v) = u.boundary[pi].get_mut(k) {
                *v = om.cross(&(geo.face_centres[f] - self.origin));
            }
        }
    }
}
