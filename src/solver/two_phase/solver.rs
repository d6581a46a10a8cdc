//! The coupled two-fluid step (SPEC §4; the structure of Passalacqua & Fox 2011 and of
//! twoPhaseEulerFoam). Phases k = d (dispersed, particles) and c (continuous, gas), α_c = 1 − α_d,
//! the particles incompressible, the gas too in isothermal runs (in non-isothermal ones its
//! density follows p and T_c per cell and mixture continuity gains the gas's compressibility,
//! see [`super::energy`]):
//!
//! ```text
//! ∂α_d/∂t + ∇·(α_d U_d) = 0
//! α_k ρ_k (∂U_k/∂t + U_k·∇U_k) = −α_k ∇p + ∇·τ_k + α_k ρ_k g + K (U_o − U_k)
//! τ_c = α_c μ_c (∇U_c + ∇U_cᵀ − ⅔ ∇·U_c I)
//! τ_d = −P_s I + μ_s (∇U_d + ∇U_dᵀ − ⅔ ∇·U_d I) + λ_s ∇·U_d I       (P_s, μ_s, λ_s per
//!                                                                  mixture volume, models/)
//! ```
//!
//! with p = p_rgh + ρ_m g·(x − x_ref), ρ_m = α_d ρ_d + α_c ρ_c, so that
//! −α_k ∇p + α_k ρ_k g = −α_k ∇p_rgh + α_k [(ρ_k − ρ_m) g − (g·x) ∇ρ_m].
//! (With PIMPLE's `hydrostaticDensity continuous` ρ_m is replaced by ρ_c throughout these
//! and the formulas below: p_rgh is then the gas's own non-hydrostatic pressure, which
//! stays smooth across a free surface where ρ_m jumps; see
//! [`super::setup::PimpleControls::hydrostatic_mixture`].)
//!
//! # Discretisation (one time step, `nOuterCorrectors` outer iterations)
//!
//! 1. **α equation**, implicit and bounded: V (α − α⁰)/Δt + Σ_f F_f = 0 with the face flux
//!    split as twoPhaseEulerFoam does into the mixture flux φ_m = α_f φ*_d + (1 − α_f) φ_c
//!    and the relative flux φ_r = φ*_d − φ_c, F_f = α^up(φ_m) φ_m + α^up(φ′_r) φ′_r −
//!    D_f ∇_f α |S_f|, where φ′_r = (1 − α)^up(−φ_r) φ_r (the gas fraction upwind against
//!    φ_r, from the latest iterate), φ*_d is the particle flux of the last pressure correction
//!    without its particle-pressure part and D_f = α_d,f (a_d/det) P′_f the implicit
//!    particle-pressure diffusivity (∇P_s = P′ ∇α), P′ lagged; where P′ of the solved α
//!    raises a face's diffusion number by more than 0.1 and its D_f more than twofold (a bed
//!    compacting within the step: P′ grows like (α_max − α)^−(s+1)), D_f is re-evaluated with
//!    it and α solved again (Picard, at most [`ALPHA_PICARD_MAX`] solves; D_f only grows).
//!    Upwind convection plus diffusion gives an
//!    M-matrix whose columns are diagonally dominant (V/Δt > 0), so α ≥ 0 whatever Δt. The
//!    named `div(phi,alpha)` / `div(phir,alpha)` schemes enter as an explicit correction
//!    of each part to the scheme's face value (deferred, `nAlphaCorr` passes). Then
//!    [`bound_alpha`] keeps α in [0, alphaMax] by scaling down inflows into overfull cells
//!    and outflows from negative ones.
//!    Each face carries one flux, and α is finally rebuilt from those face fluxes, so Σ α V
//!    changes only by the boundary fluxes, to round-off (on rotor/stator meshes too).
//!    With `nAlphaSubCycles n` this is done n times over Δt/n (the phase fluxes held), each
//!    from the last α; the step's α flux is the sub-steps' mean.
//! 2. **Momentum** of each phase: M_k U_k with M_k = (α_k + max(α_r − α_k, 0)) ρ_k/Δt + the
//!    bounded convection ∇·(α_k ρ_k φ_k U) − U ∇·(α_k ρ_k φ_k) − ∇·(μ_k,f ∇U) + K (drag
//!    implicit in U_k), explicit stress parts in the source. With `backward` for a phase's
//!    momentum term the 1/Δt becomes c/Δt and U⁰, φ⁰ their BDF2 combinations Ũ⁰, φ̃⁰
//!    ([`DdtOld`]) everywhere below (the pressure equation's old flux, the reconstruction).
//!    The first step of a run, a restart's included (the old-old level is not written), is
//!    Euler. Optional predictor (the
//!    `momentumPredictor` switch) with the cell pressure gradient and explicit drag partner.
//! 3. **Pressure** (`nCorrectors` times), face fluxes with partial elimination of drag:
//!    with a_k = 1/A_k (face), b_k = a_k K_f, G = |S| ∇_f p_rgh and the explicit part
//!    B_k = S·(H_k/A_k)_f + a_k ρ_k α_k,f φ⁰_k/Δt + a_k α_k,f [(ρ_k − ρ_m,f) g·S − (g·x)_f
//!    |S| ∇_f ρ_m] (− a_d P′_f |S| ∇_f α for the particles),
//!    φ_k = B_k + b_k φ_o − a_k α_k,f G is solved for both phases at once (det = 1 − b_d b_c,
//!    in (0, 1]); mixture continuity Σ_f (α_d,f φ_d + α_c,f φ_c) = 0 gives
//!    ∇·(Γ ∇p_rgh) = ∇·C with Γ_f = [α_d(a_d α_d + b_d a_c α_c) + α_c(a_c α_c + b_c a_d α_d)]/det.
//!    Then φ_k from the solved G, and U_k = H_k/A_k + (a_k α_k ρ_k/Δt) U⁰_k +
//!    R(φ_k − S·(H_k/A_k)_f − (a_k α_k ρ_k/Δt)_f φ⁰_k) with R the least-squares
//!    reconstruction of a cell vector from face fluxes (OpenFOAM's fvc::reconstruct): the
//!    cell velocity takes the forces at the faces (pressure, buoyancy, particle pressure,
//!    drag partner), which keeps buoyancy and particle pressure in balance at faces, while
//!    its old-time part stays the cell's own. Reconstructing the face's old flux as well
//!    (R(φ_k − S·(H_k/A_k + a α ρ U⁰/Δt)_f), as before) imprints the second difference of
//!    the cells' old-time part on the cells: an odd-even pattern in the particle velocity
//!    below a bed surface that compacted the surface layer (laminar fluidisedBed). On a
//!    rotor/stator mesh φ⁰_k on the faces of the new configuration is S·U⁰_f plus the old
//!    flux defect φ⁰ − S·U⁰_f carried over from the old faces, the re-matched interface
//!    sub-faces included ([`TwoPhaseState::ddt_defect`]).
//! 4. **Granular temperature**: the algebraic equilibrium Θ (`equilibrium on`), or a
//!    transport equation (see [`super::theta`]).
//!
//! Faces where a phase's velocity is fixed carry its boundary flux S·U_b and take no part in
//! the pressure equation (a_k = b_k = 0 there).

use super::setup::{PhaseTurbulence, TwoPhaseSetup};
use crate::case::{FvSchemes, FvSolution};
use crate::discretisation::{
    convection_scheme_or_upwind, ConvectionScheme, DdtScheme, LaplacianScheme,
};
use crate::fields::{GeoField, VolField};
use crate::io::foam::{read_file, FoamError};
use crate::matrix::{FvMatrix, LduAddressing};
use crate::mesh::{check::solution_directions, Geometry, PolyMesh, Vec3};
use crate::models::ParticleStress;
use crate::solver::log::RunLog;
use crate::solver::piso::g6;
use crate::{fvc, fvm};
use std::path::Path;
use std::sync::Arc;

/// The most α solves of one α step when the particle-pressure coefficient is re-evaluated
/// for a compacting bed (`solve_alpha`).
pub const ALPHA_PICARD_MAX: usize = 4;
/// The growth of a face's implicit diffusion number D α_f |S| δ Δt / V below which the
/// lagged particle-pressure coefficient is kept (`solve_alpha`).
pub const ALPHA_PICARD_MIN_DIFFUSION: f64 = 0.1;

/// fvSolution's `relaxationFactors { <section> { <name> w; } }` (`section` `fields` or
/// `equations`), looked up as OpenFOAM's fvMatrix::relax and GeometricField::relax do: in the
/// final outer iteration `<name>Final` where it resolves, else `<name>`, else the section's
/// `default`; 1 without an entry. Keys may be patterns (`"U.*"`).
pub fn relaxation_factor(
    solution: &FvSolution,
    section: &str,
    name: &str,
    final_iter: bool,
) -> f64 {
    relaxation_factor_of(solution, section, &[name], final_iter)
}

/// [`relaxation_factor`] of the first of `names` with an entry (a field OpenFOAM names
/// differently from granfoam: the energy equation's `e.<phase>` / `h.<phase>` for granfoam's
/// `T.<phase>`), else the section's `default`, else 1.
pub fn relaxation_factor_of(
    solution: &FvSolution,
    section: &str,
    names: &[&str],
    final_iter: bool,
) -> f64 {
    let Some(d) = solution
        .dict
        .sub_dict("relaxationFactors")
        .and_then(|r| r.sub_dict(section))
    else {
        return 1.0;
    };
    names
        .iter()
        .find_map(|name| {
            let final_w = if final_iter {
                d.scalar(&format!("{name}Final"))
            } else {
                None
            };
            final_w.or_else(|| d.scalar(name))
        })
        .or_else(|| d.scalar("default"))
        .unwrap_or(1.0)
}

/// The momentum equation's relaxation factor of phase `phase` (fvSolution's
/// `relaxationFactors { equations { U.<phase> w; } }`, see [`relaxation_factor`]).
pub fn momentum_relaxation(solution: &FvSolution, phase: &str, final_iter: bool) -> f64 {
    relaxation_factor(solution, "equations", &format!("U.{phase}"), final_iter)
}

/// The momentum equation's ddtSchemes term of phase `name`, as twoPhaseEulerFoam names it.
pub fn momentum_ddt_term(name: &str) -> String {
    format!("ddt(alpha.{name},thermo:rho.{name},U.{name})")
}

/// The divSchemes term of a phase's momentum convection.
pub(super) fn momentum_div_term(phase: &str) -> String {
    format!("div(alphaRhoPhi.{phase},U.{phase})")
}

/// The time schemes: each phase's momentum term (see [`momentum_ddt_term`]) may be `Euler`
/// or `backward`; every other entry (`default` included: it also stands for the α, Θ, k–ε
/// and energy terms, which integrate with implicit Euler only, the α equation so that it
/// stays bounded) must be `Euler`. Anything else is refused where it is written.
pub(super) fn check_ddt_schemes(
    schemes: &FvSchemes,
    phases: &[&str; 2],
) -> Result<[DdtScheme; 2], FoamError> {
    let d = schemes.dict.req_dict("ddtSchemes")?;
    let momentum = [momentum_ddt_term(phases[0]), momentum_ddt_term(phases[1])];
    for key in d.keys() {
        let first = d
            .stream(key)
            .and_then(|v| v.first())
            .and_then(|i| i.as_word())
            .unwrap_or("");
        let is_momentum = momentum.iter().any(|m| m == key);
        if first == "Euler" || (is_momentum && first == "backward") {
            continue;
        }
        let hint = if is_momentum {
            "valid: Euler, backward".to_string()
        } else {
            format!(
                "valid: Euler; the momentum terms may be backward: {} backward; {} backward;",
                momentum[0], momentum[1]
            )
        };
        return Err(FoamError::content(
            d.location(key),
            format!(
                "ddtSchemes '{key}': '{first}' is not supported by the two-fluid solver, which integrates the α, Θ, k-ε and energy equations with implicit Euler ({hint})"
            ),
        ));
    }
    let mut out = [DdtScheme::Euler; 2];
    for k in 0..2 {
        out[k] = crate::discretisation::ddt_scheme(schemes, &momentum[k])?;
    }
    Ok(out)
}

/// The old time levels of the momentum equations' time derivative, as one effective level:
/// with c (U − Ũ⁰)/Δt, Euler has c = 1, Ũ⁰ = U⁰; backward (BDF2, Δt⁰ the step before)
/// c = 1 + Δt/(Δt + Δt⁰), c₀₀ = Δt²/(Δt⁰ (Δt + Δt⁰)), c₀ = c + c₀₀ and
/// Ũ⁰ = (c₀ U⁰ − c₀₀ U⁰⁰)/c, and the same combination of the old face fluxes (on a rotating
/// mesh of their defects, see [`TwoPhaseState::ddt_defect`]).
pub(super) struct DdtOld {
    /// c per phase.
    pub c: [f64; 2],
    /// Ũ⁰ per phase.
    pub u: [Vec<Vec3>; 2],
    /// Static mesh: φ̃⁰; rotating mesh: the combined flux defect.
    pub phi: [Vec<f64>; 2],
}

/// One phase's face coefficients of the pressure equation (see
/// `TwoPhaseCase::pressure_corrector`): a = (α/A)_f, bb = (K/A)_f, big_b the explicit
/// flux, phi_hbya_ddt its HbyA-and-ddt part, the cells' HbyA, the fixed-velocity faces; the
/// particles' particle-pressure parts (empty for the gas).
struct PhaseFaces {
    a: Vec<f64>,
    bb: Vec<f64>,
    big_b: Vec<f64>,
    phi_hbya_ddt: Vec<f64>,
    hbya: Vec<Vec3>,
    fixed: Vec<bool>,
    ps_part: Vec<f64>,
    rp_d: Vec<f64>,
    ra_d_f: Vec<f64>,
}

/// Work a caller runs beside the Θ solve of [`TwoPhaseCase::step_with`]: given the case and
/// its fields once the fluxes of the step are final, the job to run (None: nothing).
pub type Overlap<'a> =
    Box<dyn FnOnce(&TwoPhaseCase, &TwoPhaseState) -> Option<OverlapJob<'a>> + 'a>;

/// The job of an [`Overlap`]: it may read the case and the fields (all but Θ, which is being
/// solved meanwhile) while it runs.
pub type OverlapJob<'a> = Box<dyn FnOnce(&TwoPhaseCase, &TwoPhaseState) + Send + 'a>;

/// Mesh, schemes and the per-step constants.
pub struct TwoPhaseCase {
    /// The dictionaries.
    pub setup: TwoPhaseSetup,
    /// [`Reconstruction`] of the current geometry, built on first use; cleared where the
    /// geometry changes (a rotor's step).
    pub reconstruction: std::sync::Mutex<Option<Arc<Reconstruction>>>,
    /// The kinetic-theory state of each cell at the α of the last [`TwoPhaseCase::contacts`]
    /// call.
    contact_memo: std::sync::Mutex<Option<Arc<Vec<crate::models::kinetic_theory::Contact>>>>,
    /// The phases' constant densities at the cells and faces of the last
    /// [`TwoPhaseCase::densities`] call where neither varies (rebuilt where the cell or face
    /// count changes).
    pub(super) density_memo: std::sync::Mutex<Option<Arc<Densities>>>,
    /// [`interface_cells`] of `mesh` (see [`TwoPhaseCase::mesh_changed`]).
    interface_at: Option<Vec<bool>>,
    /// Mesh.
    pub mesh: PolyMesh,
    /// Geometry.
    pub geo: Geometry,
    /// Matrix pattern.
    pub addr: Arc<LduAddressing>,
    /// fvSchemes.
    pub schemes: FvSchemes,
    /// The time scheme of each phase's momentum equation (`ddt(alpha.<k>,thermo:rho.<k>,U.<k>)`:
    /// Euler or backward; every other term Euler).
    pub ddt_u: [DdtScheme; 2],
    /// The phases' momentum convection schemes (`div(alphaRhoPhi.<phase>,U.<phase>)`, upwind
    /// without an entry), read once.
    pub div_u: [ConvectionScheme; 2],
    /// The phases' momentum relaxation factors (not final, final outer iteration), read once
    /// (see [`momentum_relaxation`]).
    pub relax_u: [(f64, f64); 2],
    /// p_rgh's field relaxation factors (`relaxationFactors { fields { p_rgh w; } }`; not
    /// final, final outer iteration), read once.
    pub relax_p_rgh: (f64, f64),
    /// fvSolution.
    pub solution: FvSolution,
    /// Linear solvers, reused.
    pub solvers: crate::solver::linsolve::SolverCache,
    /// Solved velocity components (2-D cases leave the empty direction out).
    pub directions: [bool; 3],
    /// g·x at the cell centres.
    pub gh: Vec<f64>,
    /// g·x at the face centres.
    pub ghf: Vec<f64>,
    /// The `momentumPredictor` switch of PIMPLE (default on, as OpenFOAM's pimpleControl).
    pub momentum_predictor: bool,
    /// MRF zones.
    pub mrf: Vec<crate::solver::mrf::MrfZone>,
    /// Mesh fluxes (swept volume / Δt) of the step on a rotating mesh: convection and the α
    /// equation use the flux relative to the mesh, φ − φ_mesh (ALE); mixture continuity
    /// keeps the absolute fluxes (the rigid rotation changes no volume).
    pub mesh_phi: Option<Vec<f64>>,
    /// Face velocities of a moving mesh (the wall velocity of moving walls).
    pub wall_velocity: Option<Vec<Vec3>>,
    /// The rotor's turn over the step (rotation matrix) and its cells (region 1): the first
    /// outer iteration starts from the old velocities turned with their cells.
    pub rotor_turn: Option<(nalgebra::Matrix3<f64>, std::sync::Arc<Vec<u32>>)>,
}

/// Each phase's density at the cells (`.0`) and at the faces (`.1`).
pub type Densities = ([Vec<f64>; 2], [Vec<f64>; 2]);

/// What a case needs of its mesh beside the mesh itself ([`TwoPhaseCase::mesh_derived`]).
pub struct MeshDerived {
    /// The cells next to a non-conformal interface ([`interface_cells`]).
    pub interface_at: Option<Vec<bool>>,
    /// g·x at the cell centres.
    pub gh: Vec<f64>,
    /// g·x at the face centres.
    pub ghf: Vec<f64>,
}

/// The fields of a run.
pub struct TwoPhaseState {
    /// α of the dispersed phase (`alpha.<particles>`).
    pub alpha: GeoField<f64>,
    /// Velocities, indexed as [`TwoPhaseSetup::phases`].
    pub u: [GeoField<Vec3>; 2],
    /// p − ρ_m g·x.
    pub p_rgh: GeoField<f64>,
    /// `extrapolatePressure`'s p_rgh history.
    pub p_rgh_history: crate::solver::linsolve::PressureHistory,
    /// The starting vector of the step's first p_rgh solve (`extrapolatePressure`).
    pub p_rgh_guess: Option<Vec<f64>>,
    /// The static pressure p (written; `calculated`).
    pub p: GeoField<f64>,
    /// Granular temperature (kinetic theory only).
    pub theta: Option<GeoField<f64>>,
    /// Volume fluxes of the phases (S·U_k at faces), indexed as the phases.
    pub phi: [Vec<f64>; 2],
    /// Old-time fluxes.
    pub phi_old: [Vec<f64>; 2],
    /// Old-old-time fluxes (backward momentum on a static mesh).
    pub phi_old_old: Option<[Vec<f64>; 2]>,
    /// The previous step's `ddt_defect` carried to the new faces (backward momentum on a
    /// rotating mesh).
    pub ddt_defect_old: Option<[Vec<f64>; 2]>,
    /// The last step's Δt.
    pub dt_last: Option<f64>,
    /// On a rotating mesh: the old-time flux defect φ⁰ − S·U⁰_f of each phase, evaluated in
    /// the old configuration and carried to the new faces; the ddt part of the face flux is
    /// then S·U⁰_f (new faces) + this defect (on a static mesh: φ⁰ itself).
    pub ddt_defect: Option<[Vec<f64>; 2]>,
    /// The particle flux of the last pressure correction without its particle-pressure
    /// part (the α equation's convecting flux).
    pub phi_star: Vec<f64>,
    /// The implicit particle-pressure coefficient (a_d/det) P′ at faces.
    pub dps: Vec<f64>,
    /// The particle mobility a_d/det at faces (`dps` without P′): the α equation
    /// re-evaluates P′ with it where the bed compacts within a step (see `solve_alpha`).
    pub mob_d: Vec<f64>,
    /// The conservative particle volume flux α_f φ_d of the last α solve.
    pub alpha_phi: Vec<f64>,
    /// Drag coefficient K per cell \[kg/(m³ s)\].
    pub k_drag: Vec<f64>,
    /// The particle viscosity per cell used last, kept where it is relaxed (PIMPLE's
    /// [`super::setup::PimpleControls::mu_relaxation`] below 1; written as `mu.<particles>`).
    pub mu_used: Option<Vec<f64>>,
    /// Total particle volume at the start (Σ α V).
    pub particle_volume0: f64,
    /// Particle volume that left through the boundary since the start.
    pub particle_volume_out: f64,
    /// Temperatures and gas density of a non-isothermal run.
    pub thermal: Option<super::energy::Thermal>,
    /// The gas's k–ε (`RASModel kEpsilon` of the continuous phase).
    pub k_eps: Option<super::k_epsilon::GasKEpsilon>,
}

/// The per-cell particle properties of an outer iteration.
struct ParticleProps {
    /// P_s \[Pa\].
    ps: Vec<f64>,
    /// ∂P_s/∂α \[Pa\].
    p_prime: Vec<f64>,
    /// Shear viscosity \[Pa s\].
    mu: Vec<f64>,
    /// Bulk viscosity \[Pa s\].
    lambda: Vec<f64>,
}

pub(super) fn read_scalar(
    dir: &Path,
    name: &str,
    c: &TwoPhaseCase,
) -> Result<GeoField<f64>, FoamError> {
    let f = read_file(&dir.join(name))?;
    GeoField::from_vol(
        VolField::<f64>::from_file(&f, &c.mesh)?,
        &c.mesh,
        &c.geo,
        &f.path.display().to_string(),
    )
}

fn read_vector(dir: &Path, name: &str, c: &TwoPhaseCase) -> Result<GeoField<Vec3>, FoamError> {
    let f = read_file(&dir.join(name))?;
    GeoField::from_vol(
        VolField::<Vec3>::from_file(&f, &c.mesh)?,
        &c.mesh,
        &c.geo,
        &f.path.display().to_string(),
    )
}

impl TwoPhaseCase {
    /// Read the case's dictionaries on `mesh`.
    pub fn new(setup: TwoPhaseSetup, mesh: PolyMesh) -> Result<Self, FoamError> {
        let geo = Geometry::new(&mesh);
        Self::with_geometry(setup, mesh, geo)
    }

    /// As [`TwoPhaseCase::new`] with the geometry given (a stitched mesh's).
    pub fn with_geometry(
        setup: TwoPhaseSetup,
        mesh: PolyMesh,
        geo: Geometry,
    ) -> Result<Self, FoamError> {
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        let schemes = FvSchemes::read(&setup.case)?;
        let ddt_u = check_ddt_schemes(&schemes, &[&setup.phases[0].name, &setup.phases[1].name])?;
        let div_u = [
            convection_scheme_or_upwind(&schemes, &momentum_div_term(&setup.phases[0].name))?,
            convection_scheme_or_upwind(&schemes, &momentum_div_term(&setup.phases[1].name))?,
        ];
        let solution = FvSolution::read(&setup.case)?;
        let relax_u = [0, 1].map(|k| {
            let name = &setup.phases[k].name;
            (
                momentum_relaxation(&solution, name, false),
                momentum_relaxation(&solution, name, true),
            )
        });
        let relax_p_rgh = (
            relaxation_factor(&solution, "fields", "p_rgh", false),
            relaxation_factor(&solution, "fields", "p_rgh", true),
        );
        let dirs = solution_directions(&mesh, &geo);
        let g = setup.g;
        let gh = geo.cell_centres.iter().map(|x| g.dot(x)).collect();
        let ghf = geo.face_centres.iter().map(|x| g.dot(x)).collect();
        let momentum_predictor = solution
            .algorithm("PIMPLE")
            .opt_switch("momentumPredictor")?
            .unwrap_or(true);
        let mrf = setup.read_mrf(&mesh)?;
        let solvers = crate::solver::linsolve::SolverCache::default();
        solvers.set_face_weights(&geo.face_areas, mesh.n_internal_faces());
        Ok(TwoPhaseCase {
            reconstruction: std::sync::Mutex::new(None),
            contact_memo: std::sync::Mutex::new(None),
            density_memo: std::sync::Mutex::new(None),
            interface_at: interface_cells(&mesh),
            setup,
            mesh,
            geo,
            addr,
            schemes,
            ddt_u,
            div_u,
            relax_u,
            relax_p_rgh,
            solution,
            solvers,
            directions: [dirs[0] == 1, dirs[1] == 1, dirs[2] == 1],
            gh,
            ghf,
            momentum_predictor,
            mrf,
            mesh_phi: None,
            wall_velocity: None,
            rotor_turn: None,
        })
    }

    /// The flux relative to the mesh (φ − φ_mesh on a rotating mesh).
    pub fn relative<'a>(&self, phi: &'a [f64]) -> std::borrow::Cow<'a, [f64]> {
        match &self.mesh_phi {
            Some(m) => std::borrow::Cow::Owned(phi.iter().zip(m).map(|(a, b)| a - b).collect()),
            None => std::borrow::Cow::Borrowed(phi),
        }
    }

    /// What depends on the mesh alone brought up to date after `mesh` and `geo` were
    /// replaced (a re-stitched rotor/stator interface): the interface cells and g·x at the
    /// cell and face centres, from `ahead` where they were made for this mesh beforehand
    /// ([`TwoPhaseCase::mesh_derived`], e.g. beside the last step's Θ solve).
    pub fn mesh_changed(&mut self, ahead: Option<MeshDerived>) {
        let m = ahead.unwrap_or_else(|| Self::mesh_derived(self.setup.g, &self.mesh, &self.geo));
        (self.interface_at, self.gh, self.ghf) = (m.interface_at, m.gh, m.ghf);
    }

    /// What [`TwoPhaseCase::mesh_changed`] needs of a mesh, made from the mesh alone.
    pub fn mesh_derived(g: Vec3, mesh: &PolyMesh, geo: &Geometry) -> MeshDerived {
        MeshDerived {
            interface_at: interface_cells(mesh),
            gh: geo.cell_centres.iter().map(|x| g.dot(x)).collect(),
            ghf: geo.face_centres.iter().map(|x| g.dot(x)).collect(),
        }
    }

    /// [`velocity_gradient`] of `u` on this case's mesh (its interface cells kept).
    pub fn velocity_gradient(&self, u: &GeoField<Vec3>) -> (Vec<[f64; 9]>, Vec<Vec<[f64; 9]>>) {
        debug_assert_eq!(
            self.interface_at,
            interface_cells(&self.mesh),
            "mesh_changed not called"
        );
        fvc::tensor::grad_vector_with(&self.mesh, &self.geo, u, self.interface_at.as_deref())
    }

    /// MRF: the frame flux (Ω × (x − x0))·S of the zones' faces as the "mesh flux", so that
    /// convection and the α equation see the flux relative to the rotating frame and
    /// continuity the absolute one (OpenFOAM's MRF.makeRelative); `None` without zones.
    pub fn update_mrf_frame_flux(&mut self, t: f64) {
        if self.mrf.is_empty() {
            return;
        }
        let mut r = vec![0.0; self.mesh.n_faces()];
        for z in &self.mrf {
            z.make_relative(&mut r, &self.mesh, &self.geo, t);
        }
        self.mesh_phi = Some(r.iter().map(|x| -x).collect());
    }

    /// Index of the dispersed phase.
    pub fn d(&self) -> usize {
        self.setup.dispersed
    }

    /// Index of the continuous phase.
    pub fn c(&self) -> usize {
        1 - self.setup.dispersed
    }

    /// Read the fields of time directory `dir`.
    /// The state written in time directory `dir`. The phase fluxes are read from
    /// `phi.<phase>` where present (as twoPhaseEulerFoam reads them: a restart continues
    /// with the fluxes the run ended with, each face's own memory of the momentum
    /// equation), else from the interpolated velocities. On a stitched mesh (`stitched`)
    /// they are written on the base faces, the sub-faces' own values in
    /// `interfaceSubFaces` ([`crate::fields::surface::write_sub_faces`]), taken from there;
    /// without that file they are spread onto the sub-faces so that every cell keeps its net
    /// flux ([`crate::nonconformal::stitch::Stitched::flux_from_base_conservative`]).
    /// `base`: the stitched mesh's base mesh and its faces' |S|. `turned`: the rotor turned
    /// over the last step (the old flux is then carried as a defect, see `move_mesh`).
    pub fn read_state(
        &self,
        dir: &Path,
        stitched: Option<&crate::nonconformal::stitch::Stitched>,
        base: Option<(&PolyMesh, &[f64])>,
        turned: bool,
    ) -> Result<TwoPhaseState, FoamError> {
        let d = self.d();
        let names = [&self.setup.phases[0].name, &self.setup.phases[1].name];
        let alpha = read_scalar(dir, &format!("alpha.{}", names[d]), self)?;
        let u = [
            read_vector(dir, &format!("U.{}", names[0]), self)?,
            read_vector(dir, &format!("U.{}", names[1]), self)?,
        ];
        let p_rgh = read_scalar(dir, "p_rgh", self)?;
        let p = if crate::io::foam::file::resolve(&dir.join("p")).exists() {
            read_scalar(dir, "p", self)?
        } else {
            let mut p = p_rgh.clone_as("p");
            p.internal = p_rgh.internal.clone();
            p
        };
        let theta = match &self.setup.phases[d].turbulence {
            PhaseTurbulence::Particles(ParticleStress::KineticTheory(_)) => {
                Some(read_scalar(dir, &format!("Theta.{}", names[d]), self)?)
            }
            _ => None,
        };
        // a stitched mesh: the sub-faces' own values where the run wrote them
        let written_subs = match stitched {
            Some(s) => crate::fields::surface::read_sub_faces(dir, s.subs.len())?,
            None => vec![],
        };
        let sub_values = |name: &str, out: &mut [f64]| {
            if let (Some(s), Some((_, v))) =
                (stitched, written_subs.iter().find(|(n, _)| n == name))
            {
                for (sf, x) in s.subs.iter().zip(v) {
                    out[sf.face as usize] = *x;
                }
            }
        };
        // a face field written with the fields (`None` where absent): on a stitched mesh from
        // the base faces, fluxes spread so that every cell keeps its net flux, coefficients
        // per unit area taken as the base face's, then the sub-faces' own values
        let stitched_area: Vec<f64> = match stitched {
            Some(_) => self.geo.face_areas.iter().map(|s| s.norm()).collect(),
            None => vec![],
        };
        let face_field = |name: &str, per_area: bool| -> Result<Option<Vec<f64>>, FoamError> {
            if !crate::io::foam::file::resolve(&dir.join(name)).exists() {
                return Ok(None);
            }
            let (Some(s), Some((b, base_area))) = (stitched, base) else {
                return crate::fields::surface::read_surface_scalar(dir, name, &self.mesh)
                    .map(Some);
            };
            let mut pb = crate::fields::surface::read_surface_scalar(dir, name, b)?;
            let mut out = vec![];
            if per_area {
                for (x, a) in pb.iter_mut().zip(base_area) {
                    *x *= a;
                }
                s.flux_from_base(&pb, &mut out);
                for (x, a) in out.iter_mut().zip(&stitched_area) {
                    *x = if *a > 0.0 { *x / a } else { 0.0 };
                }
            } else {
                s.flux_from_base_conservative(&pb, &mut out);
            }
            sub_values(name, &mut out);
            Ok(Some(out))
        };
        let read_phi = |k: usize| -> Result<Vec<f64>, FoamError> {
            Ok(face_field(&format!("phi.{}", names[k]), false)?
                .unwrap_or_else(|| fvc::flux(&self.mesh, &self.geo, &u[k])))
        };
        let phi = [read_phi(0)?, read_phi(1)?];
        // what the last step left for the next (see `write_state`): the particle flux
        // without its particle-pressure part and the α equation's face coefficients per
        // unit area; without them (a first start) the flux itself and no implicit particle
        // pressure in the first α step
        let pp = &names[d];
        // backward momentum: the old-time level written with the fields (`U.<phase>_0`,
        // `phi.<phase>_0`, see `write_state`), as OpenFOAM reads it
        let mut u = u;
        let mut phi_old = phi.clone();
        let mut ddt_defect: Option<[Vec<f64>; 2]> = None;
        let mut dt_last = None;
        for k in 0..2 {
            let n0 = format!("U.{}_0", names[k]);
            let p0 = format!("phi.{}_0", names[k]);
            if self.ddt_u[k] != DdtScheme::Backward
                || !crate::io::foam::file::resolve(&dir.join(&n0)).exists()
            {
                continue;
            }
            let Some(phi0) = face_field(&p0, false)? else {
                continue;
            };
            let u0 = read_vector(dir, &n0, self)?;
            if stitched.is_some() && turned {
                let fixed = fixed_faces(&self.mesh, &u[k]);
                let fu = flux_cells(&self.mesh, &self.geo, &u0.internal, &u[k], &fixed);
                let def: Vec<f64> = phi0.iter().zip(&fu).map(|(a, b)| a - b).collect();
                let nf = self.mesh.n_faces();
                let dd = ddt_defect.get_or_insert_with(|| [vec![0.0; nf], vec![0.0; nf]]);
                dd[k] = def;
            } else {
                phi_old[k] = phi0;
            }
            u[k].old = Some(u0.internal);
            dt_last = crate::case::read_uniform_time(dir)?.map(|(_, dt)| dt);
        }
        // the relaxed particle viscosity of the last step
        let mu_name = format!("mu.{pp}");
        let mu_used = if self.setup.pimple.mu_relaxation < 1.0
            && crate::io::foam::file::resolve(&dir.join(&mu_name)).exists()
        {
            Some(read_scalar(dir, &mu_name, self)?.internal)
        } else {
            None
        };
        let nf = self.mesh.n_faces();
        let phi_star =
            face_field(&format!("phiStar.{pp}"), false)?.unwrap_or_else(|| phi[d].clone());
        let dps = face_field(&format!("dps.{pp}"), true)?.unwrap_or_else(|| vec![0.0; nf]);
        let mob_d = face_field(&format!("mobility.{pp}"), true)?.unwrap_or_else(|| vec![0.0; nf]);
        let particle_volume0 = alpha
            .internal
            .iter()
            .zip(&self.geo.cell_volumes)
            .map(|(a, v)| a * v)
            .sum();
        let thermal = self.read_thermal(dir, &p)?;
        let k_eps = self.read_k_epsilon(dir)?;
        Ok(TwoPhaseState {
            thermal,
            k_eps,
            phi_star,
            phi_old,
            phi_old_old: None,
            ddt_defect_old: None,
            dt_last,
            ddt_defect,
            p_rgh_history: Default::default(),
            p_rgh_guess: None,
            phi,
            alpha,
            u,
            p_rgh,
            p,
            theta,
            dps,
            mob_d,
            alpha_phi: vec![0.0; nf],
            k_drag: vec![0.0; self.mesh.n_cells],
            mu_used,
            particle_volume0,
            particle_volume_out: 0.0,
        })
    }

    /// k and ε of the gas when its RAS model is kEpsilon.
    fn read_k_epsilon(
        &self,
        dir: &Path,
    ) -> Result<Option<super::k_epsilon::GasKEpsilon>, FoamError> {
        let gas = &self.setup.phases[self.c()];
        if !matches!(&gas.turbulence, PhaseTurbulence::GasRas(m) if m == "kEpsilon") {
            return Ok(None);
        }
        let tp = read_file(
            &self
                .setup
                .case
                .join(format!("constant/turbulenceProperties.{}", gas.name)),
        )?;
        let ras = tp.dict.req_dict("RAS")?;
        let coeffs = super::k_epsilon::KEpsilonCoeffs::read(ras)?;
        let k = read_scalar(dir, &format!("k.{}", gas.name), self)?;
        let eps = read_scalar(dir, &format!("epsilon.{}", gas.name), self)?;
        Ok(Some(super::k_epsilon::GasKEpsilon::new(
            coeffs, k, eps, self,
        )))
    }

    /// The kinetic-theory state ([`KineticTheory::at`]: α, g0, p_f, dp_f/dα) of every cell
    /// at `alpha`, kept from call to call: a cell whose α is bit for bit the one of the last
    /// call keeps its entry, so the cube root and the powers are evaluated once for each α a
    /// cell takes, not once for each closure that needs them (the properties, P′ in the α
    /// equation, the Θ equation); the values are those of a fresh evaluation.
    ///
    /// [`KineticTheory::at`]: crate::models::kinetic_theory::KineticTheory::at
    pub(super) fn contacts(
        &self,
        kt: &crate::models::kinetic_theory::KineticTheory,
        alpha: &[f64],
    ) -> Arc<Vec<crate::models::kinetic_theory::Contact>> {
        let same =
            |c: &crate::models::kinetic_theory::Contact, a: f64| c.alpha.to_bits() == a.to_bits();
        let mut memo = self.contact_memo.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(m) = memo.as_ref() {
            if m.len() == alpha.len() && m.iter().zip(alpha).all(|(c, &a)| same(c, a)) {
                return m.clone();
            }
        }
        let prev_arc = memo.take();
        let prev = prev_arc.as_deref().filter(|p| p.len() == alpha.len());
        let mut out = vec![crate::models::kinetic_theory::Contact::default(); alpha.len()];
        crate::linear::par::for_cells([&mut out[..]], |s, [o]| {
            for (i, c) in o.iter_mut().enumerate() {
                let a = alpha[s + i];
                *c = match prev.map(|p| p[s + i]) {
                    Some(q) if same(&q, a) => q,
                    _ => kt.at(a),
                };
            }
        });
        let out = Arc::new(out);
        *memo = Some(out.clone());
        out
    }

    /// P′ = ∂P_s/∂α per cell at the current α (and Θ), as [`Self::particle_props`] has it;
    /// `None` without a particle pressure.
    pub(super) fn p_prime_cells(&self, st: &TwoPhaseState) -> Option<Vec<f64>> {
        let ph = &self.setup.phases[self.d()];
        let a = &st.alpha.internal;
        match &ph.turbulence {
            PhaseTurbulence::Particles(ParticleStress::KineticTheory(kt)) => {
                let th = st.theta.as_ref().map(|t| &t.internal[..]);
                let contacts = self.contacts(kt, a);
                Some(crate::linear::par::map_cells(a.len(), |c| {
                    let theta = th.map(|t| t[c].max(0.0)).unwrap_or(0.0);
                    kt.p_prime_at(&contacts[c], theta, ph.rho).max(0.0)
                }))
            }
            PhaseTurbulence::Particles(ParticleStress::PhasePressure(pp)) => {
                Some(a.iter().map(|&x| pp.pressure_prime(x)).collect())
            }
            _ => None,
        }
    }

    /// Particle-stress properties from the current fields.
    fn particle_props(&self, st: &TwoPhaseState, grad_ud: &[[f64; 9]]) -> ParticleProps {
        let d = self.d();
        let ph = &self.setup.phases[d];
        let n = self.mesh.n_cells;
        let mut pr = ParticleProps {
            ps: vec![0.0; n],
            p_prime: self.p_prime_cells(st).unwrap_or_else(|| vec![0.0; n]),
            mu: vec![0.0; n],
            lambda: vec![0.0; n],
        };
        match &ph.turbulence {
            PhaseTurbulence::Particles(ParticleStress::KineticTheory(kt)) => {
                let th = st.theta.as_ref().map(|t| &t.internal[..]);
                let contacts = self.contacts(kt, &st.alpha.internal);
                // cell by cell, the two halves side by side where there is a team
                crate::linear::par::for_cells(
                    [&mut pr.ps[..], &mut pr.mu[..], &mut pr.lambda[..]],
                    |s, [ps, mu, lambda]| {
                        for i in 0..ps.len() {
                            let c = s + i;
                            let theta = th.map(|t| t[c].max(0.0)).unwrap_or(0.0);
                            let dd = dev_strain_sq(&grad_ud[c]);
                            let ct = contacts[c];
                            ps[i] = kt.pressure_at(&ct, theta, ph.rho);
                            mu[i] = kt.mu_at(&ct, theta, dd, ph.rho, ph.diameter);
                            lambda[i] = kt.lambda_at(&ct, theta, ph.rho, ph.diameter);
                        }
                    },
                );
            }
            PhaseTurbulence::Particles(ParticleStress::PhasePressure(pp)) => {
                for c in 0..n {
                    let a = st.alpha.internal[c];
                    pr.ps[c] = pp.pressure(a);
                }
            }
            _ => {
                // laminar particles: their own μ times α
                for c in 0..n {
                    pr.mu[c] = st.alpha.internal[c].max(0.0) * ph.mu;
                }
            }
        }
        pr
    }
}

impl GeoField<f64> {
    /// A copy under another name (the conditions are cloned through the source entry).
    pub fn clone_as(&self, name: &str) -> GeoField<f64> {
        let mut src = self.source.clone();
        src.name = name.to_string();
        for pf in &mut src.boundary {
            if !crate::fields::vol_field::CONSTRAINT_TYPES.contains(&pf.bc_type.as_str()) {
                pf.bc_type = "calculated".into();
                pf.dict = Default::default();
            }
        }
        let mut bcs = Vec::with_capacity(self.bcs.len());
        for pf in &src.boundary {
            let b: Box<dyn crate::fields::bc::BoundaryCondition<f64>> = if pf.bc_type == "empty" {
                Box::new(crate::fields::bc::empty::Empty)
            } else {
                Box::new(crate::fields::bc::calculated::Calculated)
            };
            bcs.push(b);
        }
        GeoField {
            name: name.to_string(),
            internal: self.internal.clone(),
            boundary: self.boundary.clone(),
            bcs,
            old: None,
            old_old: None,
            source: src,
        }
    }
}

/// D_dev:D_dev of a velocity gradient (row-major ∇U, G_ij = ∂U_j/∂x_i).
pub fn dev_strain_sq(g: &[f64; 9]) -> f64 {
    let tr = (g[0] + g[4] + g[8]) / 3.0;
    let mut s = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let d = 0.5 * (g[3 * i + j] + g[3 * j + i]) - if i == j { tr } else { 0.0 };
            s += d * d;
        }
    }
    s
}

/// D:D and tr D of a velocity gradient.
pub fn strain_invariants(g: &[f64; 9]) -> (f64, f64) {
    let mut s = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let d = 0.5 * (g[3 * i + j] + g[3 * j + i]);
            s += d * d;
        }
    }
    (g[0] + g[4] + g[8], s)
}

/// The cells next to the sub-faces of a stitched rotor/stator interface (faces without a
/// point list); `None` on a mesh without sub-faces.
pub fn interface_cells(mesh: &PolyMesh) -> Option<Vec<bool>> {
    let mut at: Option<Vec<bool>> = None;
    for f in 0..mesh.n_internal_faces() {
        if mesh.face(f).is_empty() {
            let a = at.get_or_insert_with(|| vec![false; mesh.n_cells]);
            a[mesh.owner[f] as usize] = true;
            a[mesh.neighbour[f] as usize] = true;
        }
    }
    at
}

/// ∇U of a phase for the two-fluid equations (strain rates, the stresses' explicit parts,
/// Θ's production, the gas's k–ε): Gauss linear, as `gradSchemes` asks, except in the cells
/// next to a stitched interface's sub-faces, which take the least-squares gradient
/// ([`fvc::tensor::least_squares_vector`]). Their Gauss gradient sums face values
/// interpolated across sub-faces whose centres lie off the line between the two cells', so
/// for the crown's rigid rotation it carried a strain rate that changed with the rotor's
/// position; in a nearly rigid bed that rate is most of |D|, and the frictional viscosity
/// p_f sin φ/|D| followed it. Least squares is exact for linear fields whatever the centres'
/// positions (V1 rotor/stator, restart over t = 20–22 s: p_rgh 14.74 → 13.10 V-cycles a
/// solve, U.particles 5.29 → 4.94 iterations; static rotor 12.22 → 12.48 and 4.14 → 3.34).
/// Conformal meshes are untouched.
pub fn velocity_gradient(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
) -> (Vec<[f64; 9]>, Vec<Vec<[f64; 9]>>) {
    let at = interface_cells(mesh);
    fvc::tensor::grad_vector_with(mesh, geo, u, at.as_deref())
}

/// The non-orthogonal part of the momentum laplacian −∇·(μ ∇U) on the sub-faces of a
/// stitched rotor/stator interface (faces without a point list), as a source per unit
/// volume: Σ_f μ_f |S_f| k_f·(∇U)_f with k_f = n_f − d_f/(n_f·d_f) and (∇U)_f the linear
/// interpolate of the cells' gradients (least squares in the interface cells, see
/// [`velocity_gradient`]); `None` on a mesh without sub-faces.
///
/// A sub-face joins a rotor cell and a stator cell whose centres are offset tangentially by
/// up to half a cell, and the uncorrected snGrad (U_N − U_P)/(n·d) then carries the
/// tangential variation of U along that offset: for the rigid rotation U = ω × x of the
/// crown and the passive bed, ω × d_t/(n·d), a radial force μ ω |d_t|/(n·d) |S| per face
/// that the frictional viscosity of a nearly rigid bed (μ ~ 10⁴ Pa s in the V1 drum) makes
/// large. Its pattern follows the rotor's position, so on the moving mesh it changed every
/// step: with it the interface cells' U, and with U the pressure equation's source, changed
/// ~250x more from one step to the next than on the static rotor. The two-fluid laplacians
/// are otherwise `uncorrected` (what the drum cases and the fluidisedBed tutorials ask for);
/// this is part of the interface's discretisation, on the static rotor's mesh too, and
/// leaves conformal meshes alone. For rigid rotation with uniform μ the corrected face
/// gradient is n·∇U = ω × n, which sums to zero over a closed cell
/// (`interface_correction_takes_rigid_rotation_out`).
pub fn interface_viscous_correction(
    mesh: &PolyMesh,
    geo: &Geometry,
    mu_f: &[f64],
    g: &[[f64; 9]],
) -> Option<Vec<Vec3>> {
    let mut out: Option<Vec<Vec3>> = None;
    for f in 0..mesh.n_internal_faces() {
        if !mesh.face(f).is_empty() {
            continue;
        }
        let d = out.get_or_insert_with(|| vec![Vec3::zeros(); mesh.n_cells]);
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        let w = geo.weights[f];
        let k = geo.non_orth_correction[f];
        // k·(∇U)_f, g[c][3 i + j] = ∂U_j/∂x_i
        let mut v = Vec3::zeros();
        for j in 0..3 {
            for i in 0..3 {
                v[j] += k[i] * (w * g[o][3 * i + j] + (1.0 - w) * g[n][3 * i + j]);
            }
        }
        let c = v * (mu_f[f] * geo.face_areas[f].norm());
        d[o] += c;
        d[n] -= c;
    }
    if let Some(d) = out.as_mut() {
        for (v, vol) in d.iter_mut().zip(&geo.cell_volumes) {
            *v /= *vol;
        }
    }
    out
}

/// ∇·X per unit volume for the explicit stress part X = μ (∇Uᵀ − ⅔ tr(∇U) I) + λ tr(∇U) I,
/// cell tensors interpolated linearly to faces, the boundary gradient on patches.
fn div_explicit_stress(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
    g: &[[f64; 9]],
    gb: &[Vec<[f64; 9]>],
    mu: &[f64],
    lambda: &[f64],
) -> Vec<Vec3> {
    let x_of = |t: &[f64; 9], m: f64, l: f64| -> [f64; 9] {
        let tr = t[0] + t[4] + t[8];
        let mut x = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                x[3 * i + j] = m * t[3 * j + i]
                    + if i == j {
                        (l - 2.0 / 3.0 * m) * tr
                    } else {
                        0.0
                    };
            }
        }
        x
    };
    let x: Vec<[f64; 9]> = (0..mesh.n_cells)
        .map(|c| x_of(&g[c], mu[c], lambda[c]))
        .collect();
    let dot = |s: &Vec3, t: &[f64; 9]| {
        Vec3::new(
            s.x * t[0] + s.y * t[3] + s.z * t[6],
            s.x * t[1] + s.y * t[4] + s.z * t[7],
            s.x * t[2] + s.y * t[5] + s.z * t[8],
        )
    };
    let mut d = vec![Vec3::zeros(); mesh.n_cells];
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        let mut xf = [0.0; 9];
        for k in 0..9 {
            xf[k] = w * x[o][k] + (1.0 - w) * x[n][k];
        }
        let v = dot(&geo.face_areas[f], &xf);
        d[o] += v;
        d[n] -= v;
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if u.bcs[pi].is_empty() {
            continue;
        }
        for (j, f) in p.range().enumerate() {
            let o = mesh.owner[f] as usize;
            let xf = x_of(&gb[pi][j], mu[o], lambda[o]);
            d[o] += dot(&geo.face_areas[f], &xf);
        }
    }
    for (v, vol) in d.iter_mut().zip(&geo.cell_volumes) {
        *v /= *vol;
    }
    d
}

/// The geometry part of [`reconstruct`] without skipped faces: the inverse tensor
/// (Σ_f S_f S_fᵀ/|S_f|)⁻¹ of every cell (zero where singular) and S_f/|S_f| of every face
/// (zero on zero-area faces), so that a reconstruction is one pass over the faces.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    inv: Vec<nalgebra::Matrix3<f64>>,
    unit: Vec<Vec3>,
}

impl Reconstruction {
    /// The tensors and unit normals of `geo`: [`Reconstruction::refit`] with every cell
    /// changed.
    pub fn new(mesh: &PolyMesh, geo: &Geometry) -> Self {
        let none = Reconstruction {
            inv: vec![nalgebra::Matrix3::zeros(); mesh.n_cells],
            unit: Vec::new(),
        };
        none.refit(mesh, geo, &vec![true; mesh.n_cells])
    }

    /// The same on a re-stitched mesh `mesh`/`geo` whose cells outside `changed` kept their
    /// faces (the static cells away from the interface, see
    /// [`crate::motion::MovingMesh::restitched_cells`]: their base faces keep their order):
    /// their tensors are taken over, the others' recomputed; so are the unit normals of the
    /// faces no changed cell touches where the face count is the old one (the same number of
    /// sub-faces: the boundary block did not move), else every unit normal is recomputed.
    /// Equal, bit for bit, to [`Reconstruction::new`] of the new mesh. The old
    /// reconstruction's arrays are reused (no zeroed tensor for every cell, no fresh array of
    /// unit normals): only the changed cells' tensors are summed, in face order.
    pub fn refit(self, mesh: &PolyMesh, geo: &Geometry, changed: &[bool]) -> Self {
        use nalgebra::Matrix3;
        assert_eq!(changed.len(), mesh.n_cells, "refit: one flag a cell");
        assert_eq!(
            self.inv.len(),
            mesh.n_cells,
            "refit: a reconstruction of these cells"
        );
        let Reconstruction { mut inv, mut unit } = self;
        let nf = mesh.n_faces();
        // the same number of faces: the same sub-face count, so every face of an unchanged
        // cell is the face it was (base faces keep their order, the boundary block its
        // place) and keeps its unit normal; else every unit normal anew
        let same_faces = unit.len() == nf;
        unit.resize(nf, Vec3::zeros());
        // the changed cells' slots in a compact array of sums
        let mut slot = vec![u32::MAX; mesh.n_cells];
        let mut n_changed = 0u32;
        for (c, _) in changed.iter().enumerate().filter(|(_, &x)| x) {
            slot[c] = n_changed;
            n_changed += 1;
        }
        let mut t = vec![Matrix3::<f64>::zeros(); n_changed as usize];
        let ni = mesh.n_internal_faces();
        for f in 0..nf {
            let so = slot[mesh.owner[f] as usize];
            let sn = if f < ni {
                slot[mesh.neighbour[f] as usize]
            } else {
                u32::MAX
            };
            let touched = so != u32::MAX || sn != u32::MAX;
            if !touched && same_faces {
                continue;
            }
            let s = &geo.face_areas[f];
            let m = s.norm();
            if m == 0.0 {
                unit[f] = Vec3::zeros();
                continue;
            }
            unit[f] = s / m;
            if !touched {
                continue;
            }
            let ss = s * s.transpose() / m;
            if so != u32::MAX {
                t[so as usize] += ss;
            }
            if sn != u32::MAX {
                t[sn as usize] += ss;
            }
        }
        for (c, &k) in slot.iter().enumerate() {
            if k != u32::MAX {
                inv[c] = t[k as usize].try_inverse().unwrap_or_else(Matrix3::zeros);
            }
        }
        Reconstruction { inv, unit }
    }

    /// [`reconstruct`] of the face fluxes `phi` (no face skipped).
    pub fn apply(&self, mesh: &PolyMesh, phi: &[f64]) -> Vec<Vec3> {
        let mut r = vec![Vec3::zeros(); mesh.n_cells];
        let ni = mesh.n_internal_faces();
        for f in 0..mesh.n_faces() {
            let v = self.unit[f] * phi[f];
            r[mesh.owner[f] as usize] += v;
            if f < ni {
                r[mesh.neighbour[f] as usize] += v;
            }
        }
        for (x, m) in r.iter_mut().zip(&self.inv) {
            *x = m * *x;
        }
        r
    }
}

/// fvc::reconstruct: the cell vector whose face projections best fit the face fluxes,
/// U = (Σ_f S_f S_fᵀ/|S_f|)⁻¹ Σ_f S_f φ_f/|S_f|. Faces of empty patches enter with zero
/// flux (they close the tensor of a 2-D cell without adding a velocity).
///
/// `skip` leaves faces out of the fit: the boundary faces where a phase's velocity is fixed,
/// whose flux difference is the wall's reaction rather than a force on the cell (counted,
/// they would halve the face forces' effect normal to the wall in every wall cell).
pub fn reconstruct(
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    skip: Option<&[bool]>,
) -> Vec<Vec3> {
    use nalgebra::Matrix3;
    let mut t = vec![Matrix3::<f64>::zeros(); mesh.n_cells];
    let mut r = vec![Vec3::zeros(); mesh.n_cells];
    let mut add = |c: usize, s: &Vec3, ph: f64| {
        let m = s.norm();
        if m > 0.0 {
            t[c] += s * s.transpose() / m;
            r[c] += s * (ph / m);
        }
    };
    for f in 0..mesh.n_faces() {
        if skip.is_some_and(|m| m[f]) {
            continue;
        }
        let s = &geo.face_areas[f];
        add(mesh.owner[f] as usize, s, phi[f]);
        if f < mesh.n_internal_faces() {
            add(mesh.neighbour[f] as usize, s, phi[f]);
        }
    }
    t.iter()
        .zip(&r)
        .map(|(m, v)| m.try_inverse().map(|i| i * v).unwrap_or_else(Vec3::zeros))
        .collect()
}

/// Face flux S·(x)_f of a cell vector field: linear inside; on patches the owner's value,
/// or the value of `boundary` where given (fixed velocities).
pub fn flux_cells(
    mesh: &PolyMesh,
    geo: &Geometry,
    x: &[Vec3],
    u: &GeoField<Vec3>,
    fixed: &[bool],
) -> Vec<f64> {
    // every face written once, in order (no zeroed array first; empty patches take 0)
    let (ni, nf) = (mesh.n_internal_faces(), mesh.n_faces());
    let mut phi = Vec::with_capacity(nf);
    phi.extend(
        mesh.owner[..ni]
            .iter()
            .zip(&mesh.neighbour[..ni])
            .zip(&geo.weights[..ni])
            .zip(&geo.face_areas[..ni])
            .map(|(((&o, &n), &w), s)| {
                let xf = x[o as usize] * w + x[n as usize] * (1.0 - w);
                xf.dot(s)
            }),
    );
    for (pi, p) in mesh.patches.iter().enumerate() {
        phi.resize(p.start, 0.0); // (patches follow each other: a no-op)
        if u.bcs[pi].is_empty() {
            phi.resize(p.start + p.size, 0.0);
            continue;
        }
        phi.extend(p.range().zip(&u.boundary[pi]).map(|(f, ub)| {
            let v = if fixed[f] {
                *ub
            } else {
                x[mesh.owner[f] as usize]
            };
            v.dot(&geo.face_areas[f])
        }));
        phi.resize(p.start + p.size, 0.0);
    }
    phi.resize(nf, 0.0);
    phi
}

/// Face values: linear inside, the boundary values on patches (0 on empty ones).
/// α of the particles at the faces (linear, boundary values on patches).
pub(super) fn face_alpha(case: &TwoPhaseCase, st: &TwoPhaseState) -> Vec<f64> {
    face_scalar(&case.mesh, &case.geo, &st.alpha.internal, Some(&st.alpha))
}

pub(super) fn face_scalar(
    mesh: &PolyMesh,
    geo: &Geometry,
    x: &[f64],
    b: Option<&GeoField<f64>>,
) -> Vec<f64> {
    let mut out = fvc::interpolate(mesh, geo, x);
    if let Some(b) = b {
        for (pi, p) in mesh.patches.iter().enumerate() {
            if b.boundary[pi].len() == p.size {
                for (j, f) in p.range().enumerate() {
                    out[f] = b.boundary[pi][j];
                }
            }
        }
    }
    out
}

/// The mask of faces where the velocity of `u` is fixed (fixes_value and not assignable as
/// a whole: inletOutlet-type conditions are left to the pressure equation).
pub fn fixed_faces(mesh: &PolyMesh, u: &GeoField<Vec3>) -> Vec<bool> {
    let mut m = vec![false; mesh.n_faces()];
    for (pi, p) in mesh.patches.iter().enumerate() {
        let b = &u.bcs[pi];
        if b.is_empty() || !b.assignable() {
            for f in p.range() {
                m[f] = true;
            }
        }
    }
    m
}

/// Result of one step, for the log and the checks.
#[derive(Debug, Clone, Copy, Default)]
pub struct StepReport {
    /// min α_d.
    pub alpha_min: f64,
    /// max α_d.
    pub alpha_max: f64,
    /// Relative change of the particle volume, corrected for what crossed the boundary.
    pub particle_volume_error: f64,
    /// Seconds the step waited after its last Θ solve for the job run beside it
    /// ([`TwoPhaseCase::step_with`]; 0 without one).
    pub overlap_wait: f64,
}

impl TwoPhaseCase {
    /// Boundary values that depend on other fields: `interstitialInletVelocity` (U/α of the
    /// phase), `prghPressure` (p_rgh = p − ρ_m g·x), the dispersed fraction's complement.
    fn update_coupled_bcs(&self, st: &mut TwoPhaseState) -> Result<(), FoamError> {
        let mesh = &self.mesh;
        let d = self.d();
        st.alpha.correct_bcs(mesh, &self.geo);
        for k in 0..2 {
            for (pi, p) in mesh.patches.iter().enumerate() {
                if st.u[k].bcs[pi].type_name() != "interstitialInletVelocity" {
                    continue;
                }
                let pf = &st.u[k].source.boundary[pi];
                let items = pf.dict.stream("inletVelocity").ok_or_else(|| {
                    FoamError::content(
                        pf.dict.location(""),
                        format!(
                            "U.{}: patch {}: missing 'inletVelocity'",
                            self.setup.phases[k].name, p.name
                        ),
                    )
                })?;
                let vin = crate::fields::vol_field::parse_field_values::<Vec3>(
                    items,
                    p.size,
                    &pf.dict.location("inletVelocity"),
                    "inletVelocity",
                )?;
                for (j, v) in vin.iter().enumerate() {
                    let ad = st.alpha.boundary[pi][j];
                    let a = if k == d { ad } else { 1.0 - ad };
                    st.u[k].boundary[pi][j] = v / a.max(1e-6);
                }
            }
        }
        let rho = [self.setup.phases[0].rho, self.setup.phases[1].rho];
        let rho_c_b = |pi: usize, j: usize| -> f64 {
            match st.thermal.as_ref().filter(|th| th.varies) {
                Some(th) if th.rho_c.boundary[pi].len() > j => th.rho_c.boundary[pi][j],
                _ => rho[1 - d],
            }
        };
        for (pi, p) in mesh.patches.iter().enumerate() {
            if st.p_rgh.bcs[pi].type_name() != "prghPressure" {
                continue;
            }
            let pf = &st.p_rgh.source.boundary[pi];
            let items = pf.dict.stream("p").ok_or_else(|| {
                FoamError::content(
                    pf.dict.location(""),
                    format!("p_rgh: patch {}: prghPressure needs 'p'", p.name),
                )
            })?;
            let pv = crate::fields::vol_field::parse_field_values::<f64>(
                items,
                p.size,
                &pf.dict.location("p"),
                "p",
            )?;
            for (j, f) in p.range().enumerate() {
                let rm = self.rho_h(st.alpha.boundary[pi][j], rho[d], rho_c_b(pi, j));
                st.p_rgh.boundary[pi][j] = pv[j] - rm * self.ghf[f];
            }
        }
        Ok(())
    }

    /// The granular wall conditions of Johnson & Jackson (1987), as OpenFOAM's
    /// JohnsonJacksonParticleSlip / JohnsonJacksonParticleTheta, evaluated from the wall
    /// cells' α, g0(α), Θ and μ (lagged one iteration):
    ///
    /// * slip: U_b = U_w + (1 − f) (I − n n)(U_P − U_w), f = c/(c + Δ),
    ///   c = π φ' α g0 √(3Θ) ρ_s/(6 μ α_max) (φ' the specularity coefficient, Δ the
    ///   boundary delta coefficient, U_w = 0, or Ω × (x − x0) with the optional granfoam
    ///   keywords origin/axis/omega of a turning wall, or the mesh velocity of a moving wall);
    /// * Θ: κ ∂Θ/∂n = π √3 φ' α ρ_s g0 √Θ |u_s|²/(6 α_max) − √3 π (1 − e_w²) α ρ_s g0 Θ^{3/2}/(4 α_max),
    ///   u_s = U_P − U_b the slip velocity.
    fn update_granular_wall_bcs(
        &self,
        st: &mut TwoPhaseState,
        props: &ParticleProps,
        t: f64,
        wall_velocity: Option<&[Vec3]>,
    ) -> Result<(), FoamError> {
        let d = self.d();
        let ph = &self.setup.phases[d];
        let PhaseTurbulence::Particles(ParticleStress::KineticTheory(kt)) = &ph.turbulence else {
            return Ok(());
        };
        let mesh = &self.mesh;
        let geo = &self.geo;
        let sqrt3 = 3f64.sqrt();
        let pi = std::f64::consts::PI;
        for (pi_, p) in mesh.patches.iter().enumerate() {
            let is_slip = st.u[d].bcs[pi_].type_name() == "JohnsonJacksonParticleSlip";
            let is_theta = st
                .theta
                .as_ref()
                .is_some_and(|th| th.bcs[pi_].type_name() == "JohnsonJacksonParticleTheta");
            if !is_slip && !is_theta {
                continue;
            }
            let mut uw = vec![Vec3::zeros(); p.size];
            if is_slip {
                let pf = &st.u[d].source.boundary[pi_];
                if pf.dict.contains("omega") {
                    let num = |k: &str| {
                        pf.dict
                            .stream(k)
                            .and_then(crate::fields::bc::function1::numbers)
                            .filter(|v| v.len() == 3)
                            .map(|v| Vec3::new(v[0], v[1], v[2]))
                            .unwrap_or_else(Vec3::zeros)
                    };
                    let (o, ax) = (num("origin"), num("axis"));
                    let om = crate::fields::bc::function1::Function1::parse(
                        pf.dict.stream("omega").unwrap_or(&[]),
                        1,
                    )
                    .map_err(|m| FoamError::content(pf.dict.location("omega"), m))?
                    .value(t)[0];
                    let w = ax.normalize() * om;
                    for (j, f) in p.range().enumerate() {
                        uw[j] = w.cross(&(geo.face_centres[f] - o));
                    }
                } else if let Some(v) = wall_velocity {
                    for (j, f) in p.range().enumerate() {
                        uw[j] = v[f];
                    }
                }
            }
            let theta_cells: Option<Vec<f64>> = st.theta.as_ref().map(|th| th.internal.clone());
            let spec_u = st.u[d].source.boundary[pi_]
                .dict
                .scalar("specularityCoefficient");
            let mut new_u = vec![Vec3::zeros(); p.size];
            let mut grad_t = vec![0.0; p.size];
            for (j, f) in p.range().enumerate() {
                let c = mesh.owner[f] as usize;
                let a = st.alpha.internal[c].max(0.0);
                let g0 = kt.g0(a);
                let th = theta_cells.as_ref().map(|x| x[c].max(0.0)).unwrap_or(0.0);
                let n = geo.face_areas[f].normalize();
                let up = st.u[d].internal[c];
                if is_slip {
                    let phi_s = spec_u.unwrap_or(0.0);
                    let mu = props.mu[c].max(1e-300);
                    let cc = pi * phi_s * a * g0 * (3.0 * th).sqrt() * ph.rho
                        / (6.0 * mu * kt.alpha_max);
                    let delta = geo.delta_coeffs[f];
                    let frac = if cc + delta > 0.0 {
                        cc / (cc + delta)
                    } else {
                        1.0
                    };
                    let rel = up - uw[j];
                    let tang = rel - n * n.dot(&rel);
                    new_u[j] = uw[j] + tang * (1.0 - frac);
                }
                if is_theta {
                    let pf = &st.theta.as_ref().expect("checked").source.boundary[pi_];
                    let phi_s = pf.dict.scalar("specularityCoefficient").unwrap_or(0.0);
                    let ew = pf.dict.scalar("restitutionCoefficient").unwrap_or(1.0);
                    let ub = if is_slip {
                        new_u[j]
                    } else {
                        st.u[d].boundary[pi_][j]
                    };
                    let us2 = (up - ub).norm_squared();
                    let prod = pi * sqrt3 * phi_s * a * ph.rho * g0 * th.sqrt() * us2
                        / (6.0 * kt.alpha_max);
                    let diss = sqrt3 * pi * (1.0 - ew * ew) * a * ph.rho * g0 * th * th.sqrt()
                        / (4.0 * kt.alpha_max);
                    let kappa = kt.kappa(a, th, ph.rho, ph.diameter).max(1e-300);
                    grad_t[j] = (prod - diss) / kappa;
                }
            }
            if is_slip {
                st.u[d].boundary[pi_] = new_u;
            }
            if is_theta {
                if let Some(th) = st.theta.as_mut() {
                    th.bcs[pi_].set_gradient(&grad_t);
                    let ctx = crate::fields::bc::PatchCtx {
                        mesh,
                        geo,
                        patch: pi_,
                    };
                    th.bcs[pi_].evaluate(&ctx, &th.internal, &mut th.boundary[pi_]);
                }
            }
        }
        Ok(())
    }

    /// One time step from t − Δt to t.
    pub fn step(
        &self,
        st: &mut TwoPhaseState,
        t: f64,
        dt: f64,
        log: &mut RunLog,
    ) -> Result<StepReport, FoamError> {
        self.step_with(st, t, dt, log, None)
    }

    /// [`TwoPhaseCase::step`], with work that does not touch the case or its fields run
    /// beside the last Θ solve: `overlap` is called once the final outer iteration's
    /// pressure correctors are done (the fluxes final) and may return a job, which runs on
    /// another thread of the pool while Θ is solved on this one (the team held meanwhile, so
    /// the two keep two cores busy; one thread runs it after Θ). The step's results do not
    /// depend on it.
    pub fn step_with(
        &self,
        st: &mut TwoPhaseState,
        t: f64,
        dt: f64,
        log: &mut RunLog,
        mut overlap: Option<Overlap<'_>>,
    ) -> Result<StepReport, FoamError> {
        let mesh = &self.mesh;
        let geo = &self.geo;
        let (d, c) = (self.d(), self.c());
        let nf = mesh.n_faces();
        let ni = mesh.n_internal_faces();
        let ncells = mesh.n_cells;
        st.alpha.store_old();
        for k in 0..2 {
            st.u[k].store_old();
            crate::fields::bc::hooks::set_time(&mut st.u[k], t);
        }
        if let Some(th) = &mut st.theta {
            th.store_old();
        }
        if let Some(ke) = &mut st.k_eps {
            ke.k.store_old();
            ke.epsilon.store_old();
        }
        if let Some(th) = &mut st.thermal {
            for tk in th.t.iter_mut() {
                tk.store_old();
                crate::fields::bc::hooks::set_time(tk, t);
            }
            th.rho_c_old = th.rho_c.internal.clone();
        }
        st.phi_old_old = Some(std::mem::replace(&mut st.phi_old, st.phi.clone()));
        let ddt_old = self.ddt_old(st, dt);
        st.dt_last = Some(dt);
        // extrapolatePressure: the first p_rgh solve starts from p + (Δt/Δt⁰)(p − p⁰)
        st.p_rgh_guess = st.p_rgh_history.start_step(
            &st.p_rgh.internal,
            dt,
            self.setup.pimple.extrapolate_pressure,
        );
        // A rotor turned by R over the step: its cells' velocities (old level kept as it was
        // for the ALE time derivative) start the first outer iteration turned with the cells,
        // u ← R u⁰. Material at rest in the rotor's frame then starts at its new velocity. From
        // u⁰ itself, the cells next to the moving wall saw the wall's new velocity against
        // their old one, a spurious strain rate |S| ~ Δθ |u| / Δx, so the frictional viscosity
        // μ_f ∝ p_f / |S| of the nearly rigid crown dropped far below its value of the steps
        // before and after (the V1 drum: Σ |A u − Ā u| of the particles' momentum in the crown's
        // wall cells 6.4 at the first outer iteration against 535 at the second). The first
        // outer iteration then solved a different equation, the second had to undo it, and the
        // particles' momentum took 16.0 / 10.3 PBiCGStab iterations from initial residuals
        // 3.6e-3 / 1.2e-4; from R u⁰: 5.0 / 4.9 from 7.1e-6 / 5.0e-6, as the sliding wall's
        // 6.6 / 4.8 (0.25 s restarted at t = 20 s).
        if let Some((r, regions)) = &self.rotor_turn {
            for k in 0..2 {
                for (u, &g) in st.u[k].internal.iter_mut().zip(regions.iter()) {
                    if g == 1 {
                        *u = r * *u;
                    }
                }
            }
        }
        let n_outer = self.setup.pimple.n_outer.max(1);
        let n_corr = self.setup.pimple.n_correctors.max(1);
        let mut alpha_phi_sum = vec![0.0; nf];
        let mut overlap_wait = 0.0;
        for outer in 0..n_outer {
            let final_outer = outer + 1 == n_outer;
            if n_outer > 1 {
                log.line(&format!("PIMPLE: iteration {}", outer + 1));
            }
            // relaxationFactors fields p_rgh (p_rghFinal in the final outer iteration): the
            // field relaxed against its value at the start of the outer iteration after each
            // pressure solve, the fluxes and velocities kept from the unrelaxed solution, as
            // p_rgh.relax() in twoPhaseEulerFoam's pEqn (storePrevIter at the loop's start)
            let w_p = if final_outer {
                self.relax_p_rgh.1
            } else {
                self.relax_p_rgh.0
            };
            let p_prev_iter = (w_p < 1.0).then(|| st.p_rgh.internal.clone());
            for k in 0..2 {
                let rel = self.relative(&st.phi[k]);
                crate::fields::bc::hooks::set_flux(&mut st.u[k], mesh, &rel);
            }
            let rel_d = self.relative(&st.phi[d]);
            crate::fields::bc::hooks::set_flux(&mut st.alpha, mesh, &rel_d);
            // 1. α
            self.solve_alpha(st, dt, log)?;
            self.check_finite(st, t)?;
            alpha_phi_sum.copy_from_slice(&st.alpha_phi);
            self.update_coupled_bcs(st)?;
            for k in 0..2 {
                st.u[k].correct_bcs(mesh, geo);
                for z in &self.mrf {
                    z.correct_boundary_velocity(&mut st.u[k], mesh, geo, t);
                }
            }
            self.update_coupled_bcs(st)?;
            self.update_gas_density(st);
            let dens = self.densities(st);
            let (rho_cells, rho_faces) = (&dens.0, &dens.1);
            let rho = rho_cells;
            // 2. properties
            // both phases' velocity gradients, side by side where there are threads (the
            // gas's velocity and its boundary values do not change before its momentum
            // matrix: the wall conditions below are the particles')
            let ((g_d, gb_d), (g_c, gb_c)) = crate::linear::par::join(
                mesh.n_cells,
                || self.velocity_gradient(&st.u[d]),
                || self.velocity_gradient(&st.u[c]),
            );
            let mut props = self.particle_props(st, &g_d);
            // relaxationFactors fields mu.<particles>: the viscosity's Picard iteration
            // damped (see PimpleControls::mu_relaxation)
            let w = self.setup.pimple.mu_relaxation;
            if w < 1.0 {
                if let Some(prev) = st.mu_used.as_ref().filter(|p| p.len() == ncells) {
                    for (m, p) in props.mu.iter_mut().zip(prev) {
                        *m = w * *m + (1.0 - w) * p;
                    }
                }
                st.mu_used = Some(props.mu.clone());
            }
            self.check_finite_props(&props, &g_d, t)?;
            self.update_granular_wall_bcs(st, &props, t, self.wall_velocity.as_deref())?;
            let ph_d = &self.setup.phases[d];
            let ph_c = &self.setup.phases[c];
            // (cell by cell, each entry from its own cell: the team's halves where there are
            // threads, the same values either way)
            {
                let (u, alpha) = (&st.u, &st.alpha.internal);
                crate::linear::par::for_cells([&mut st.k_drag[..]], |s, [kd]| {
                    for (i, kc) in kd.iter_mut().enumerate() {
                        let cell = s + i;
                        let slip = (u[d].internal[cell] - u[c].internal[cell]).norm();
                        *kc = self.setup.drag.k(
                            alpha[cell].max(0.0),
                            slip,
                            rho_cells[c][cell],
                            ph_c.mu,
                            ph_d.diameter,
                        );
                    }
                });
            }
            self.check_finite(st, t)?;
            let alpha_k = |k: usize, cell: usize| -> f64 {
                let a = st.alpha.internal[cell];
                if k == d {
                    a
                } else {
                    1.0 - a
                }
            };
            // 3. momentum matrices (without the ddt source)
            let mut mu_cells: [Vec<f64>; 2] = [vec![0.0; ncells], vec![0.0; ncells]];
            let mut lambda_cells: [Vec<f64>; 2] = [vec![0.0; ncells], vec![0.0; ncells]];
            mu_cells[d] = props.mu.clone();
            lambda_cells[d] = props.lambda.clone();
            crate::linear::par::for_cells([&mut mu_cells[c][..]], |s, [m]| {
                for (i, mc) in m.iter_mut().enumerate() {
                    let cell = s + i;
                    let nut = st.k_eps.as_ref().map_or(0.0, |t| t.nut[cell]);
                    *mc = alpha_k(c, cell).max(0.0) * (ph_c.mu + rho[c][cell] * nut);
                }
            });
            let mut ddt_coeff: [Vec<f64>; 2] = [vec![0.0; ncells], vec![0.0; ncells]];
            // virtual mass (constantCoefficient): F_vm = Cvm ρ_c α_d (DU_c/Dt − DU_d/Dt) on
            // the particles and its opposite on the gas; each phase's own acceleration
            // implicit in time (Vm/Δt on the ddt coefficient), its convective part and the
            // partner's acceleration explicit
            let vm: Vec<f64> = match self.setup.virtual_mass {
                Some(cvm) => (0..ncells)
                    .map(|cell| cvm * rho[c][cell] * st.alpha.internal[cell].clamp(0.0, 1.0))
                    .collect(),
                None => vec![0.0; ncells],
            };
            let conv_acc = |u: &[Vec3], g: &[[f64; 9]], cell: usize| -> Vec3 {
                let v = u[cell];
                let t = &g[cell];
                Vec3::new(
                    v.x * t[0] + v.y * t[3] + v.z * t[6],
                    v.x * t[1] + v.y * t[4] + v.z * t[7],
                    v.x * t[2] + v.y * t[5] + v.z * t[8],
                )
            };
            {
                let [dc0, dc1] = &mut ddt_coeff;
                let (res0, res1) = (
                    self.setup.phases[0].residual_alpha,
                    self.setup.phases[1].residual_alpha,
                );
                crate::linear::par::for_cells([&mut dc0[..], &mut dc1[..]], |s, [o0, o1]| {
                    for (k, (out, res)) in [(o0, res0), (o1, res1)].into_iter().enumerate() {
                        for (i, x) in out.iter_mut().enumerate() {
                            let cell = s + i;
                            let a = alpha_k(k, cell).max(0.0);
                            *x = ddt_old.c[k]
                                * ((a + (res - a).max(0.0)) * rho[k][cell] / dt + vm[cell] / dt);
                        }
                    }
                });
            }
            // the two phases' matrices are independent: built side by side where there are
            // threads (the same operations in the same order either way)
            let ddt_coeff_ref = &ddt_coeff;
            let build = |k: usize| -> FvMatrix<Vec3> {
                let ddt_coeff = ddt_coeff_ref;
                let ph = &self.setup.phases[k];
                // mass flux ρ α_f φ (the particles: the α equation's conservative flux)
                let mass_flux: Vec<f64> = if k == d {
                    st.alpha_phi.iter().map(|x| x * ph.rho).collect()
                } else {
                    let af = face_scalar(mesh, geo, &st.alpha.internal, Some(&st.alpha));
                    self.relative(&st.phi[k])
                        .iter()
                        .zip(&af)
                        .zip(&rho_faces[k])
                        .map(|((p, a), r)| p * (1.0 - a) * r)
                        .collect()
                };
                // limitedLinearV deferred: upwind in the matrix, its TVD face values as an
                // explicit correction on the current U (see run::momentum_scheme_warnings):
                // fully implicit, its weights made the laminar fluidisedBed tutorial's
                // momentum solve diverge at t = 1.59 s
                let written = self.div_u[k];
                let conv = match written {
                    ConvectionScheme::LimitedLinearV { .. } => {
                        fvm::div_deferred(&self.addr, mesh, geo, &mass_flux, &st.u[k], written)
                    }
                    s => fvm::div(&self.addr, mesh, geo, &mass_flux, &st.u[k], s),
                };
                // the convection's matrix with the ddt and drag diagonal added (as a zero
                // matrix with that diagonal plus the convection's, bit for bit: a sum of two
                // terms does not depend on their order)
                let mut m = conv;
                for cell in 0..ncells {
                    m.ldu.diag[cell] +=
                        (ddt_coeff[k][cell] + st.k_drag[cell]) * geo.cell_volumes[cell];
                }
                let dv = fvc::div_flux(mesh, geo, &mass_flux);
                let neg: Vec<f64> = dv.iter().map(|x| -x).collect();
                m.add_sp(&neg, geo);
                let mut mu_f = face_scalar(mesh, geo, &mu_cells[k], None);
                // the gas's wall-function viscosity on the wall faces (nutkWallFunction)
                if k == c {
                    if let Some(t) = &st.k_eps {
                        for &(f, nutw) in &t.nut_wall {
                            let a = 1.0 - st.alpha.internal[mesh.owner[f] as usize].clamp(0.0, 1.0);
                            mu_f[f] = a * (ph_c.mu + rho_faces[c][f] * nutw);
                        }
                    }
                }
                fvm::add_laplacian_uncorrected(&mut m, mesh, geo, &mu_f, &st.u[k], -1.0);
                let (g, gb) = if k == d { (&g_d, &gb_d) } else { (&g_c, &gb_c) };
                let ex =
                    div_explicit_stress(mesh, geo, &st.u[k], g, gb, &mu_cells[k], &lambda_cells[k]);
                m.add_volume_source(&ex, geo);
                // the stitched interface's sub-faces: the laplacian's non-orthogonal part
                if let Some(x) = interface_viscous_correction(mesh, geo, &mu_f, g) {
                    m.add_volume_source(&x, geo);
                }
                if self.setup.virtual_mass.is_some() {
                    let o = 1 - k;
                    let (gk, go) = if k == d { (&g_d, &g_c) } else { (&g_c, &g_d) };
                    let src: Vec<Vec3> = (0..ncells)
                        .map(|cell| {
                            let acc_o =
                                (st.u[o].internal[cell] - ddt_old.u[o][cell]) * ddt_old.c[o] / dt
                                    + conv_acc(&st.u[o].internal, go, cell);
                            (acc_o - conv_acc(&st.u[k].internal, gk, cell)) * vm[cell]
                        })
                        .collect();
                    m.add_volume_source(&src, geo);
                }
                for z in &self.mrf {
                    let scaled: Vec<Vec3> = st.u[k].internal.to_vec();
                    let mut mz: FvMatrix<Vec3> = FvMatrix::new(self.addr.clone(), mesh);
                    z.add_coriolis(&mut mz, &scaled, geo, t);
                    // Coriolis per unit mass: scale by α ρ
                    for cell in 0..ncells {
                        let s = alpha_k(k, cell).max(0.0) * rho[k][cell];
                        mz.ldu.diag[cell] *= s;
                        mz.source[cell] *= s;
                    }
                    m.add_scaled(&mz, 1.0);
                }
                // relaxationFactors equations U.<phase> (U.<phase>Final in the final outer
                // iteration, else U.<phase>), as UEqn.relax() in twoPhaseEulerFoam
                let w_u = if final_outer {
                    self.relax_u[k].1
                } else {
                    self.relax_u[k].0
                };
                if w_u < 1.0 {
                    crate::solver::piso::relax_matrix(&mut m, &st.u[k], mesh, w_u);
                }
                m
            };
            let (m0, m1) = crate::linear::par::join(mesh.n_cells, || build(0), || build(1));
            let eqns: Vec<FvMatrix<Vec3>> = vec![m0, m1];
            // momentum predictor
            // the hydrostatic density ρ_h (ρ_m, or ρ_c with `hydrostaticDensity continuous`)
            let rho_m: Vec<f64> = crate::linear::par::map_cells(ncells, |cell| {
                self.rho_h(alpha_k(d, cell), rho[d][cell], rho[c][cell])
            });
            if self.momentum_predictor {
                let mut rho_m_field = st.alpha.clone_as("rho_m");
                rho_m_field.internal = rho_m.clone();
                for (pi, p) in mesh.patches.iter().enumerate() {
                    if rho_m_field.boundary[pi].len() == p.size {
                        for (j, f) in p.range().enumerate() {
                            rho_m_field.boundary[pi][j] = self.rho_h(
                                st.alpha.boundary[pi][j],
                                rho_faces[d][f],
                                rho_faces[c][f],
                            );
                        }
                    }
                }
                let mut ps = st.alpha.clone_as("ps");
                ps.internal = props.ps.clone();
                for (pi, p) in mesh.patches.iter().enumerate() {
                    if ps.boundary[pi].len() == p.size {
                        for (j, f) in p.range().enumerate() {
                            ps.boundary[pi][j] = props.ps[mesh.owner[f] as usize];
                        }
                    }
                }
                // the three gradients side by side where there are threads (independent)
                let (gp, (grho, gps)) = crate::linear::par::join(
                    ncells,
                    || fvc::grad(mesh, geo, &st.p_rgh),
                    || {
                        crate::linear::par::join(
                            ncells,
                            || fvc::grad(mesh, geo, &rho_m_field),
                            || fvc::grad(mesh, geo, &ps),
                        )
                    },
                );
                for k in 0..2 {
                    let o = 1 - k;
                    let src: Vec<Vec3> = (0..ncells)
                        .map(|cell| {
                            let a = alpha_k(k, cell).max(0.0);
                            let mut f = -gp[cell] * a
                                + (self.setup.g * (rho[k][cell] - rho_m[cell])
                                    - grho[cell] * self.gh[cell])
                                    * a
                                + st.u[o].internal[cell] * st.k_drag[cell]
                                + ddt_old.u[k][cell] * ddt_coeff[k][cell];
                            if k == d {
                                f -= gps[cell];
                            }
                            f
                        })
                        .collect();
                    // (the predictor's source added to the equation's in the component
                    // systems: the equation itself is kept for the pressure corrector)
                    self.solve_vector(
                        &eqns[k],
                        Some(&src),
                        &mut st.u[k],
                        &format!("U.{}", self.setup.phases[k].name),
                        final_outer,
                        log,
                    )?;
                }
            }
            self.check_finite(st, t)?;
            // energy (non-isothermal runs), then the gas density from the new T
            if st.thermal.is_some() {
                self.solve_energy(st, rho_cells, rho_faces, dt, final_outer, log)?;
                self.update_gas_density(st);
            }
            // 4. pressure correctors
            for corr in 0..n_corr {
                let dens = self.densities(st);
                let (rho_cells, rho_faces) = (&dens.0, &dens.1);
                self.pressure_corrector(
                    st,
                    &eqns,
                    (&ddt_coeff, &ddt_old),
                    &props,
                    &rho_m,
                    rho_cells,
                    rho_faces,
                    dt,
                    final_outer && corr + 1 == n_corr,
                    log,
                )?;
                if let Some(prev) = &p_prev_iter {
                    for (x, x0) in st.p_rgh.internal.iter_mut().zip(prev) {
                        *x = x0 + w_p * (*x - x0);
                    }
                    st.p_rgh.correct_bcs(mesh, geo);
                }
                if st.thermal.as_ref().is_some_and(|th| th.varies) {
                    self.update_p(st, rho_cells, rho_faces);
                    self.update_gas_density(st);
                }
            }
            // 5. Θ (and beside it the caller's job, on the final outer iteration)
            let job = if final_outer {
                overlap.take().and_then(|f| f(self, st))
            } else {
                None
            };
            // (Θ taken out of the fields, which the job may read meanwhile)
            let mut theta = st.theta.take();
            let r = match job {
                Some(job) => {
                    let hold = crate::linear::team::hold();
                    let mut theta_done = None;
                    let fields: &TwoPhaseState = st;
                    let r = rayon::in_place_scope(|s| {
                        s.spawn(move |_| {
                            job(self, fields);
                            drop(hold);
                        });
                        let r = self.correct_theta(
                            fields,
                            theta.as_mut(),
                            dt,
                            &props,
                            final_outer,
                            log,
                        );
                        theta_done = Some(std::time::Instant::now());
                        r
                    });
                    overlap_wait = theta_done.map_or(0.0, |t| t.elapsed().as_secs_f64());
                    r
                }
                None => self.correct_theta(st, theta.as_mut(), dt, &props, final_outer, log),
            };
            st.theta = theta;
            r?;
            // 6. the gas's k–ε, on the final outer iteration (OpenFOAM's turbOnFinalIterOnly)
            if final_outer && st.k_eps.is_some() {
                let dens = self.densities(st);
                let (rho_cells, rho_faces) = (&dens.0, &dens.1);
                super::k_epsilon::solve_k_epsilon(self, st, &rho_cells[c], &rho_faces[c], dt, log)?;
            }
        }
        // p from p_rgh
        let dens = self.densities(st);
        self.update_p(st, &dens.0, &dens.1);
        // conservation and bounds
        let out: f64 = (ni..nf).map(|f| alpha_phi_sum[f]).sum::<f64>() * dt;
        st.particle_volume_out += out;
        let vol: f64 = st
            .alpha
            .internal
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(a, v)| a * v)
            .sum();
        let err = (vol + st.particle_volume_out - st.particle_volume0)
            / st.particle_volume0.abs().max(1e-300);
        let (amin, amax) = st
            .alpha
            .internal
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &a| (l.min(a), h.max(a)));
        log.line(&format!(
            "alpha.{} min {} max {}, particle volume error {}",
            self.setup.phases[d].name,
            g6(amin),
            g6(amax),
            g6(err)
        ));
        self.check_finite(st, t)?;
        Ok(StepReport {
            alpha_min: amin,
            alpha_max: amax,
            particle_volume_error: err,
            overlap_wait,
        })
    }

    /// The hydrostatic density ρ_h of p = p_rgh + ρ_h g·x from the dispersed fraction and
    /// both densities: ρ_m = α_d ρ_d + (1 − α_d) ρ_c (`hydrostaticDensity mixture`, the
    /// default) or ρ_c (`continuous`).
    fn rho_h(&self, alpha_d: f64, rho_d: f64, rho_c: f64) -> f64 {
        if self.setup.pimple.hydrostatic_mixture {
            alpha_d * rho_d + (1.0 - alpha_d) * rho_c
        } else {
            rho_c
        }
    }

    /// p = p_rgh + ρ_h g·x, cells and boundary faces.
    fn update_p(
        &self,
        st: &mut TwoPhaseState,
        rho_cells: &[Vec<f64>; 2],
        rho_faces: &[Vec<f64>; 2],
    ) {
        let mesh = &self.mesh;
        let (d, c) = (self.d(), self.c());
        for cell in 0..mesh.n_cells {
            let rm = self.rho_h(
                st.alpha.internal[cell],
                rho_cells[d][cell],
                rho_cells[c][cell],
            );
            st.p.internal[cell] = st.p_rgh.internal[cell] + rm * self.gh[cell];
        }
        for (pi, p) in mesh.patches.iter().enumerate() {
            if st.p.boundary[pi].len() == p.size {
                for (j, f) in p.range().enumerate() {
                    let rm = self.rho_h(st.alpha.boundary[pi][j], rho_faces[d][f], rho_faces[c][f]);
                    st.p.boundary[pi][j] = st.p_rgh.boundary[pi][j] + rm * self.ghf[f];
                }
            }
        }
    }

    /// The gas density from the current p and T (non-isothermal runs).
    fn update_gas_density(&self, st: &mut TwoPhaseState) {
        if let Some(mut th) = st.thermal.take() {
            if th.varies {
                self.gas_density(&mut th, &st.p);
            }
            st.thermal = Some(th);
        }
    }

    /// SPEC §8 for the particle properties of an outer iteration: the first non-finite
    /// one named (a NaN there shows up in the momentum solve otherwise, under U's name).
    fn check_finite_props(
        &self,
        props: &ParticleProps,
        grad_ud: &[[f64; 9]],
        t: f64,
    ) -> Result<(), FoamError> {
        let fields: [(&str, &[f64]); 4] = [
            ("the particle pressure P_s", &props.ps),
            ("P_s' (dP_s/dalpha)", &props.p_prime),
            ("the particle shear viscosity", &props.mu),
            ("the particle bulk viscosity", &props.lambda),
        ];
        let grad_bad = grad_ud
            .iter()
            .position(|g| !g.iter().all(|x| x.is_finite()));
        for (name, v) in fields
            .iter()
            .map(|(n, v)| (n.to_string(), v.iter().position(|x| !x.is_finite())))
            .chain(std::iter::once(("grad(U.particles)".to_string(), grad_bad)))
        {
            if let Some(cell) = v {
                let x = self.geo.cell_centres[cell];
                return Err(FoamError::content(
                    self.setup.case.display().to_string(),
                    format!(
                        "the solution diverged at time {}: {} is not finite in cell {} (centre ({} {} {})); the last written time directory is intact",
                        g6(t), name, cell, g6(x.x), g6(x.y), g6(x.z)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// SPEC §8: stop with the field, cell and time named when a value is not finite.
    fn check_finite(&self, st: &TwoPhaseState, t: f64) -> Result<(), FoamError> {
        let bad = |name: &str, cell: usize| {
            let x = self.geo.cell_centres[cell];
            Err(FoamError::content(
                self.setup.case.display().to_string(),
                format!(
                    "the solution diverged at time {}: {} is not finite in cell {} (centre ({} {} {})); the last written time directory is intact",
                    g6(t), name, cell, g6(x.x), g6(x.y), g6(x.z)
                ),
            ))
        };
        // (a branch-free scan of everything first, the search only where it fails)
        let all = |x: &[f64]| crate::linear::par::all(x, |v| v.is_finite());
        let all_vec = |x: &[Vec3]| {
            crate::linear::par::all(x, |v| v.x.is_finite() & v.y.is_finite() & v.z.is_finite())
        };
        if all(&st.alpha.internal)
            && all_vec(&st.u[0].internal)
            && all_vec(&st.u[1].internal)
            && all(&st.p_rgh.internal)
            && all(&st.k_drag)
            && st.theta.as_ref().is_none_or(|th| all(&th.internal))
        {
            return Ok(());
        }
        let dn = &self.setup.phases[self.d()].name;
        if let Some(c) = st.alpha.internal.iter().position(|a| !a.is_finite()) {
            return bad(&format!("alpha.{dn}"), c);
        }
        for k in 0..2 {
            if let Some(c) = st.u[k]
                .internal
                .iter()
                .position(|u| !u.iter().all(|x| x.is_finite()))
            {
                return bad(&format!("U.{}", self.setup.phases[k].name), c);
            }
        }
        if let Some(c) = st.p_rgh.internal.iter().position(|a| !a.is_finite()) {
            return bad("p_rgh", c);
        }
        if let Some(c) = st.k_drag.iter().position(|a| !a.is_finite()) {
            return bad("the drag coefficient K", c);
        }
        if let Some(th) = &st.theta {
            if let Some(c) = th.internal.iter().position(|a| !a.is_finite()) {
                return bad(&format!("Theta.{dn}"), c);
            }
        }
        Ok(())
    }

    /// `m` with the volume source `plus` (where given) solved for `u`.
    fn solve_vector(
        &self,
        m: &FvMatrix<Vec3>,
        plus: Option<&[Vec3]>,
        u: &mut GeoField<Vec3>,
        name: &str,
        final_iter: bool,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let controls = if final_iter {
            self.solution
                .solver(&format!("{name}Final"))
                .or_else(|_| self.solution.solver(name))?
        } else {
            self.solution.solver(name)?
        };
        // the solver cache is keyed by entry: the final iteration's solver is its own (built
        // from the ...Final dictionary where there is one), not the first iteration's
        let entry = if final_iter {
            format!("{name}Final")
        } else {
            name.to_string()
        };
        crate::solver::linsolve::solve_components(
            &self.solvers,
            m,
            plus.map(|su| (su, &self.geo)),
            u,
            &self.mesh,
            self.directions,
            &controls,
            (name, &entry),
            log,
        )?;
        u.correct_bcs(&self.mesh, &self.geo);
        Ok(())
    }

    /// The momentum equations' effective old level of this step (see [`DdtOld`]): backward
    /// from the second step on (Euler on the first, and wherever an old-old level is missing).
    fn ddt_old(&self, st: &TwoPhaseState, dt: f64) -> DdtOld {
        let moving = st.ddt_defect.is_some();
        let phi0 = |k: usize| -> &Vec<f64> {
            match &st.ddt_defect {
                Some(def) => &def[k],
                None => &st.phi_old[k],
            }
        };
        // each phase's old level, or its BDF2 combination, written once
        let level = |k: usize| -> (f64, Vec<Vec3>, Vec<f64>) {
            let (u0, p0) = (st.u[k].old_values(), phi0(k));
            let phi00: Option<&Vec<f64>> = if moving {
                st.ddt_defect_old.as_ref().map(|d| &d[k])
            } else {
                st.phi_old_old.as_ref().map(|p| &p[k])
            };
            match (st.dt_last, st.u[k].old_old.as_deref(), phi00) {
                (Some(dt0), Some(u00), Some(phi00))
                    if self.ddt_u[k] == DdtScheme::Backward && phi00.len() == p0.len() =>
                {
                    let c = 1.0 + dt / (dt + dt0);
                    let c00 = dt * dt / (dt0 * (dt + dt0));
                    let c0 = c + c00;
                    let u = u0
                        .iter()
                        .zip(u00)
                        .map(|(u, u00)| (*u * c0 - u00 * c00) / c)
                        .collect();
                    let phi = p0
                        .iter()
                        .zip(phi00)
                        .map(|(p, p00)| (*p * c0 - p00 * c00) / c)
                        .collect();
                    (c, u, phi)
                }
                _ => (1.0, u0.to_vec(), p0.clone()),
            }
        };
        // (the two phases side by side where there are threads: independent)
        let ((c0, u0, phi0), (c1, u1, phi1)) =
            crate::linear::par::join(st.alpha.internal.len(), || level(0), || level(1));
        DdtOld {
            c: [c0, c1],
            u: [u0, u1],
            phi: [phi0, phi1],
        }
    }

    /// The implicit, bounded α equation (see the module documentation), in `nAlphaSubCycles`
    /// sub-steps of Δt/n over the step's fixed phase fluxes: each sub-step starts from the
    /// last one's α, and the step's α flux (the particles' mass flux of the momentum
    /// equations) is the mean of the sub-steps'; Σ α V still changes only by the boundary
    /// fluxes.
    fn solve_alpha(
        &self,
        st: &mut TwoPhaseState,
        dt: f64,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let n = self.setup.alpha.n_alpha_sub_cycles.max(1);
        let mut old = st.alpha.old_values().to_vec();
        if n == 1 {
            return self.alpha_sub_step(st, &old, dt, log);
        }
        let dts = dt / n as f64;
        let mut mean = vec![0.0; self.mesh.n_faces()];
        for _ in 0..n {
            self.alpha_sub_step(st, &old, dts, log)?;
            for (m, x) in mean.iter_mut().zip(&st.alpha_phi) {
                *m += x / n as f64;
            }
            old.copy_from_slice(&st.alpha.internal);
        }
        // α stays the last sub-step's (bounded exactly; α⁰ minus the sum of the sub-steps'
        // flux divergences, i.e. minus Δt times the mean's, to round-off)
        st.alpha_phi = mean;
        Ok(())
    }

    /// One α sub-step from `old` over `dt`.
    fn alpha_sub_step(
        &self,
        st: &mut TwoPhaseState,
        old: &[f64],
        dt: f64,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let mesh = &self.mesh;
        let geo = &self.geo;
        let ni = mesh.n_internal_faces();
        let name = format!("alpha.{}", self.setup.phases[self.d()].name);
        // ALE: the α flux is relative to the mesh. On internal faces it is split as
        // twoPhaseEulerFoam does, into the mixture flux φ_c = α_f φ_d + (1 − α_f) φ_g and
        // the relative flux φ_r = φ_d − φ_g: α_d φ_d = α_d φ_c + α_d α_g φ_r, each α upwind
        // in its own flux (α_g against φ_r, lagged). On boundary faces the particle flux.
        let d = self.d();
        let c = self.c();
        let phi_d = self.relative(&st.phi_star);
        let mut phi_mix = phi_d.to_vec();
        let mut phi_rel = vec![0.0; mesh.n_faces()];
        let phi_g = self.relative(&st.phi[c]);
        let a_lin = face_scalar(mesh, geo, &st.alpha.internal, Some(&st.alpha));
        // (face by face: in parts where there are threads)
        crate::linear::par::for_cells([&mut phi_mix[..ni], &mut phi_rel[..ni]], |s, [pm, pr]| {
            for i in 0..pm.len() {
                let f = s + i;
                let a = a_lin[f].clamp(0.0, 1.0);
                pm[i] = a * phi_d[f] + (1.0 - a) * phi_g[f];
                let r = phi_d[f] - phi_g[f];
                let up = if r >= 0.0 {
                    mesh.neighbour[f] as usize
                } else {
                    mesh.owner[f] as usize
                };
                pr[i] = r * (1.0 - st.alpha.internal[up]).clamp(0.0, 1.0);
            }
        });
        // the two convection matrices side by side (independent)
        let div = |phi: &[f64]| {
            fvm::div(
                &self.addr,
                mesh,
                geo,
                phi,
                &st.alpha,
                ConvectionScheme::Upwind,
            )
        };
        let (c0, c1) = crate::linear::par::join(mesh.n_cells, || div(&phi_mix), || div(&phi_rel));
        let conv: Vec<FvMatrix<f64>> = vec![c0, c1];
        // (α has not changed since: the same face values)
        let af = a_lin;
        // the implicit particle pressure −∇·(D α_f ∇α), D = (a_d/det) P′ from the last
        // pressure correction (P′ of the α before this solve)
        let mut dps = st.dps.clone();
        let build = |dps: &[f64], alpha: &GeoField<f64>| {
            // the first convection term with the ddt terms added, then the second (as a zero
            // matrix with the ddt terms plus both, bit for bit)
            let mut m: FvMatrix<f64> = conv[0].clone();
            for cell in 0..mesh.n_cells {
                m.ldu.diag[cell] += geo.cell_volumes[cell] / dt;
                m.source[cell] += old[cell] * geo.cell_volumes[cell] / dt;
            }
            for c in &conv[1..] {
                m.add_scaled(c, 1.0);
            }
            let gamma: Vec<f64> = dps.iter().zip(&af).map(|(d, a)| d * a.max(0.0)).collect();
            let lap = fvm::laplacian(
                &self.addr,
                mesh,
                geo,
                &gamma,
                alpha,
                LaplacianScheme::Uncorrected,
                None,
            );
            m.add_scaled(&lap, -1.0);
            (m, lap)
        };
        let controls = self.solution.solver(&name)?;
        // the named div(phi,alpha) scheme: implicit upwind (an M-matrix, so α ≥ 0) plus
        // the scheme's difference from upwind as an explicit face correction evaluated on
        // the latest α (deferred correction, `nAlphaCorr` passes; each face still carries
        // one flux, so Σ α V stays exact)
        let scheme = convection_scheme_or_upwind(&self.schemes, &format!("div(phi,{name})"))?;
        let scheme_r = convection_scheme_or_upwind(&self.schemes, &format!("div(phir,{name})"))?;
        let passes = if scheme == ConvectionScheme::Upwind && scheme_r == ConvectionScheme::Upwind {
            1
        } else {
            1 + controls.dict.opt_label("nAlphaCorr")?.unwrap_or(1).max(1) as usize
        };
        let mut corr_flux = vec![0.0; ni];
        let mut lap;
        let mut picard = 0;
        loop {
            let (m, l) = build(&dps, &st.alpha);
            lap = l;
            let (mm, b0) = m.into_component_system(0, mesh);
            let mut b = b0.clone();
            corr_flux.iter_mut().for_each(|x| *x = 0.0);
            for pass in 0..passes {
                if pass > 0 {
                    self.alpha_correction_flux(st, &phi_mix, scheme, &mut corr_flux);
                    let mut cr = vec![0.0; ni];
                    self.alpha_correction_flux(st, &phi_rel, scheme_r, &mut cr);
                    for (x, y) in corr_flux.iter_mut().zip(&cr) {
                        *x += y;
                    }
                    b.copy_from_slice(&b0);
                    for (f, cf) in corr_flux.iter().enumerate() {
                        b[mesh.owner[f] as usize] -= cf;
                        b[mesh.neighbour[f] as usize] += cf;
                    }
                }
                let perf =
                    self.solvers
                        .solve(&mm, &mut st.alpha.internal, &b, &controls, &name, &name)?;
                log.line(&perf.to_string());
                st.alpha.correct_bcs(mesh, geo);
            }
            // A bed compacting within the step stiffens P′ by orders of magnitude
            // (F (α − α_min)^r/(α_max − α)^s), and the lagged coefficient then lets α run
            // up to α_max in one step (the MD2 bed's first collapse: α bounded at 0.64 and a
            // particle-pressure blast of 15-50 m/s). Where P′ of the solved α more than
            // doubles the coefficient, it is re-evaluated and α solved again (Picard; the
            // coefficient only grows, so this ends; at most ALPHA_PICARD_MAX solves).
            picard += 1;
            if picard >= ALPHA_PICARD_MAX {
                break;
            }
            let Some(pp) = self.p_prime_cells(st) else {
                break;
            };
            let pp_f = face_scalar(mesh, geo, &pp, None);
            let mut stiffened = 0usize;
            for f in 0..ni {
                let g = st.mob_d[f] * pp_f[f];
                if g <= 2.0 * dps[f] {
                    continue;
                }
                // only where it matters: the face's implicit diffusion number
                // D α_f |S| δ Δt / V grows by more than ALPHA_PICARD_MIN_DIFFUSION
                let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
                let v = geo.cell_volumes[o].min(geo.cell_volumes[nb]);
                let dn = (g - dps[f])
                    * af[f].max(0.0)
                    * geo.face_areas[f].norm()
                    * geo.delta_coeffs[f]
                    * dt
                    / v;
                if dn > ALPHA_PICARD_MIN_DIFFUSION {
                    dps[f] = g;
                    stiffened += 1;
                }
            }
            if stiffened == 0 {
                break;
            }
            log.line(&format!(
                "{name}: particle-pressure coefficient re-evaluated on {stiffened} compacting faces"
            ));
        }
        // the conservative flux: upwind convection (+ the scheme's correction) minus the
        // diffusion flux
        let lap_flux = lap.flux(&st.alpha, mesh);
        let a = &st.alpha.internal;
        let alpha_b = af_boundary_all(mesh, &st.alpha);
        crate::linear::par::for_cells([&mut st.alpha_phi[..]], |s, [ap]| {
            for (i, x) in ap.iter_mut().enumerate() {
                let f = s + i;
                *x = if f < ni {
                    let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
                    let up = |phi: f64| if phi >= 0.0 { a[o] } else { a[n] };
                    up(phi_mix[f]) * phi_mix[f] + up(phi_rel[f]) * phi_rel[f]
                } else {
                    alpha_b[f - ni] * phi_mix[f]
                } - lap_flux[f];
                if f < ni {
                    *x += corr_flux[f];
                }
            }
        });
        // α from its face fluxes, V (α − α⁰)/Δt + Σ_f F_f = 0 exactly: the linear solver's
        // tolerance then leaves no trace in Σ α V (the fluxes telescope)
        st.alpha.internal.copy_from_slice(old);
        for f in 0..mesh.n_faces() {
            let o = mesh.owner[f] as usize;
            st.alpha.internal[o] -= st.alpha_phi[f] * dt / geo.cell_volumes[o];
            if f < ni {
                let nb = mesh.neighbour[f] as usize;
                st.alpha.internal[nb] += st.alpha_phi[f] * dt / geo.cell_volumes[nb];
            }
        }
        let amax = self.setup.phases[d].alpha_max.unwrap_or(1.0);
        let b = self.bound_alpha(st, dt, amax);
        if b.cells > 0 {
            log.line(&format!(
                "{name} bounded to [0, {}]: {} cells limited, {} m3 of particles returned upstream",
                g6(amax),
                b.cells,
                g6(b.moved)
            ));
        }
        if b.over > 1e-12 || b.under > 1e-12 {
            log.line(&format!(
                "{name} still out of [0, {}] after bounding: max {} above, {} below",
                g6(amax),
                g6(b.over),
                g6(b.under)
            ));
        }
        Ok(())
    }

    /// α kept in [0, α_max] by [`bound_alpha`], the boundary values updated.
    fn bound_alpha(&self, st: &mut TwoPhaseState, dt: f64, amax: f64) -> Bounding {
        let n = self.mesh.n_cells;
        let (lo, hi) = (vec![0.0; n], vec![amax; n]);
        let r = bound_alpha(
            &self.addr,
            &self.geo.cell_volumes,
            &mut st.alpha.internal,
            &mut st.alpha_phi,
            dt,
            &lo,
            &hi,
        );
        st.alpha.correct_bcs(&self.mesh, &self.geo);
        r
    }

    /// The high-order part φ_f (α_f − α_f^upwind) of `scheme` on the internal faces (not
    /// limited here: [`bound_alpha`] keeps the result in bounds).
    fn alpha_correction_flux(
        &self,
        st: &TwoPhaseState,
        phi: &[f64],
        scheme: ConvectionScheme,
        out: &mut [f64],
    ) {
        let mesh = &self.mesh;
        let geo = &self.geo;
        let w = fvm::convection_weights(mesh, geo, phi, &st.alpha, scheme);
        let corr = fvm::convection_correction(mesh, geo, phi, &st.alpha, scheme);
        let a = &st.alpha.internal;
        for f in 0..out.len() {
            let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            let mut ho = w[f] * a[o] + (1.0 - w[f]) * a[n];
            if let Some(c) = &corr {
                ho += c[f];
            }
            let up = if phi[f] >= 0.0 { a[o] } else { a[n] };
            out[f] = phi[f] * (ho - up);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn pressure_corrector(
        &self,
        st: &mut TwoPhaseState,
        eqns: &[FvMatrix<Vec3>],
        (ddt_coeff, ddt_old): (&[Vec<f64>; 2], &DdtOld),
        props: &ParticleProps,
        rho_m: &[f64],
        rho_cells: &[Vec<f64>; 2],
        rho_faces: &[Vec<f64>; 2],
        dt: f64,
        final_iter: bool,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let mesh = &self.mesh;
        let geo = &self.geo;
        let (d, c) = (self.d(), self.c());
        let nf = mesh.n_faces();
        let ncells = mesh.n_cells;
        let alpha_d_f = face_scalar(mesh, geo, &st.alpha.internal, Some(&st.alpha));
        let alpha_f = |k: usize, f: usize| -> f64 {
            let a = alpha_d_f[f].clamp(0.0, 1.0);
            if k == d {
                a
            } else {
                1.0 - a
            }
        };
        let mag_s: Vec<f64> = crate::linear::par::map_cells(nf, |f| geo.face_areas[f].norm());
        // ρ_m at faces and its snGrad
        let rho_m_f: Vec<f64> = crate::linear::par::map_cells(nf, |f| {
            self.rho_h(alpha_f(d, f), rho_faces[d][f], rho_faces[c][f])
        });
        // zero-area faces (the interface patches of a stitched mesh, slivers) carry
        // nothing: their delta coefficients need not be finite
        let sn = |x: &[f64], xb: &dyn Fn(usize) -> f64, f: usize| -> f64 {
            if mag_s[f] == 0.0 {
                0.0
            } else if f < mesh.n_internal_faces() {
                (x[mesh.neighbour[f] as usize] - x[mesh.owner[f] as usize])
                    * geo.non_orth_delta_coeffs[f]
            } else {
                (xb(f) - x[mesh.owner[f] as usize]) * geo.delta_coeffs[f]
            }
        };
        let rho_m_b = |f: usize| rho_m_f[f];
        let alpha_b = af_boundary_all(mesh, &st.alpha);
        let a_d_b = |f: usize| alpha_b[f - mesh.n_internal_faces()];
        // each phase's face coefficients, independent of the other's: built side by side
        // where there are threads (the same operations in the same order either way)
        let st_r: &TwoPhaseState = st;
        let phase = |k: usize| -> PhaseFaces {
            let st = st_r;
            // (the face arrays are filled face by face below, each entry written once)
            let mut pf = PhaseFaces {
                a: Vec::with_capacity(nf),
                bb: Vec::with_capacity(nf),
                big_b: Vec::with_capacity(nf),
                phi_hbya_ddt: Vec::with_capacity(nf),
                hbya: vec![],
                fixed: vec![],
                ps_part: vec![],
                rp_d: vec![],
                ra_d_f: vec![],
            };
            if k == d {
                pf.ps_part = Vec::with_capacity(nf);
                pf.rp_d = Vec::with_capacity(nf);
            }
            let PhaseFaces {
                a: a_k,
                bb: bb_k,
                big_b: big_b_k,
                phi_hbya_ddt: phi_hbya_ddt_k,
                hbya: hbya_k,
                fixed: fixed_k,
                ps_part,
                rp_d,
                ra_d_f,
            } = &mut pf;
            let m = &eqns[k];
            let a_cells = m.a(mesh, geo);
            let ra: Vec<f64> = a_cells.iter().map(|x| 1.0 / x).collect();
            let h = m.h(&st.u[k].internal, mesh, geo);
            let hb: Vec<Vec3> = h.iter().zip(&ra).map(|(h, r)| h * *r).collect();
            *fixed_k = fixed_faces(mesh, &st.u[k]);
            let ph = flux_cells(mesh, geo, &hb, &st.u[k], &fixed_k[..]);
            // coefficients interpolated as whole products (OpenFOAM's alpharAUf): each is
            // bounded by its cell values, so an empty cell next to a packed one cannot give
            // a face a large particle mobility
            let interp_prod = |x: &dyn Fn(usize) -> f64| -> Vec<f64> {
                let v: Vec<f64> = (0..ncells).map(x).collect();
                face_scalar(mesh, geo, &v, None)
            };
            // α floored at the phase's residualAlpha as in OpenFOAM's alpharAUf: a face
            // between a packed and an empty cell keeps the packed side's mobility (both
            // α/A are about equal there), instead of half of it
            let res_k = self.setup.phases[k].residual_alpha;
            let ar_f = interp_prod(&|cell| {
                let a = st.alpha.internal[cell].clamp(0.0, 1.0);
                ra[cell] * (if k == d { a } else { 1.0 - a }).max(res_k)
            });
            // b = (K/A)_f: in [0, 1) on every face, so det > 0
            let rak_f = interp_prod(&|cell| ra[cell] * st.k_drag[cell]);
            let rddt_f = interp_prod(&|cell| ra[cell] * ddt_coeff[k][cell]);
            let rp_f = if k == d {
                *ra_d_f = interp_prod(&|cell| ra[cell]);
                interp_prod(&|cell| ra[cell] * props.p_prime[cell])
            } else {
                vec![]
            };
            // the old-time flux of the ddt part (see TwoPhaseState::ddt_defect)
            let phi_old_k: std::borrow::Cow<[f64]> = match &st.ddt_defect {
                Some(_) => {
                    let u0 = flux_cells(mesh, geo, &ddt_old.u[k], &st.u[k], &fixed_k[..]);
                    std::borrow::Cow::Owned(
                        u0.iter().zip(&ddt_old.phi[k]).map(|(a, b)| a + b).collect(),
                    )
                }
                None => std::borrow::Cow::Borrowed(&ddt_old.phi[k][..]),
            };
            for f in 0..nf {
                if fixed_k[f] || mag_s[f] == 0.0 {
                    let b = if mag_s[f] == 0.0 { 0.0 } else { ph[f] };
                    a_k.push(0.0);
                    bb_k.push(0.0);
                    big_b_k.push(b);
                    phi_hbya_ddt_k.push(b);
                    if k == d {
                        ps_part.push(0.0);
                        rp_d.push(0.0);
                    }
                    continue;
                }
                a_k.push(ar_f[f]);
                bb_k.push(rak_f[f]);
                let buoy = ar_f[f]
                    * ((rho_faces[k][f] - rho_m_f[f]) * self.setup.g.dot(&geo.face_areas[f])
                        - self.ghf[f] * sn(rho_m, &rho_m_b, f) * mag_s[f]);
                let mut b = ph[f] + rddt_f[f] * phi_old_k[f] + buoy;
                phi_hbya_ddt_k.push(ph[f] + rddt_f[f] * phi_old_k[f]);
                if k == d {
                    let ga = sn(&st.alpha.internal, &a_d_b, f) * mag_s[f];
                    let part = rp_f[f] * ga;
                    ps_part.push(part);
                    rp_d.push(rp_f[f]);
                    b -= part;
                }
                big_b_k.push(b);
            }
            // the cell velocity's HbyA with the ddt part
            let hb_full: Vec<Vec3> = (0..ncells)
                .map(|cell| hb[cell] + ddt_old.u[k][cell] * (ddt_coeff[k][cell] * ra[cell]))
                .collect();
            *hbya_k = hb_full;
            pf
        };
        let (p0, p1) = crate::linear::par::join(mesh.n_cells, || phase(0), || phase(1));
        let mut a: [Vec<f64>; 2] = [vec![], vec![]];
        let mut bb: [Vec<f64>; 2] = [vec![], vec![]];
        let mut big_b: [Vec<f64>; 2] = [vec![], vec![]];
        let mut hbya: [Vec<Vec3>; 2] = [vec![], vec![]];
        let mut fixed: [Vec<bool>; 2] = [vec![], vec![]];
        let mut phi_hbya_ddt: [Vec<f64>; 2] = [vec![], vec![]];
        let (mut ps_part, mut rp_d, mut ra_d_f) = (vec![], vec![], vec![]);
        for (k, pf) in [p0, p1].into_iter().enumerate() {
            a[k] = pf.a;
            bb[k] = pf.bb;
            big_b[k] = pf.big_b;
            hbya[k] = pf.hbya;
            fixed[k] = pf.fixed;
            phi_hbya_ddt[k] = pf.phi_hbya_ddt;
            if k == d {
                (ps_part, rp_d, ra_d_f) = (pf.ps_part, pf.rp_d, pf.ra_d_f);
            }
        }
        // elimination and the pressure equation
        // (face by face, each entry from its own face: in parts where there are threads)
        let [mut gamma, mut cflux, det] = crate::linear::par::new_cells(nf, |s, [gm, cf, de]| {
            for (i, ((g, x), dv)) in gm.iter_mut().zip(cf).zip(de).enumerate() {
                let f = s + i;
                let (ad, ac) = (alpha_f(d, f), alpha_f(c, f));
                let dt_ = 1.0 - bb[d][f] * bb[c][f];
                dv.write(dt_);
                let cd = (big_b[d][f] + bb[d][f] * big_b[c][f]) / dt_;
                let cc = (big_b[c][f] + bb[c][f] * big_b[d][f]) / dt_;
                let dd_ = (a[d][f] + bb[d][f] * a[c][f]) / dt_;
                let dc_ = (a[c][f] + bb[c][f] * a[d][f]) / dt_;
                g.write(ad * dd_ + ac * dc_);
                x.write(ad * cd + ac * cc);
            }
        });
        // empty faces carry nothing
        for (pi, p) in mesh.patches.iter().enumerate() {
            if st.p_rgh.bcs[pi].is_empty() {
                for f in p.range() {
                    gamma[f] = 0.0;
                    cflux[f] = 0.0;
                }
            }
        }
        // fixedFluxPressure: the gradient that gives the boundary flux (zero where Γ = 0)
        for (pi, p) in mesh.patches.iter().enumerate() {
            if st.p_rgh.bcs[pi].type_name() == "fixedFluxPressure" {
                let g: Vec<f64> = p
                    .range()
                    .map(|f| {
                        if gamma[f] > 0.0 {
                            let want = alpha_f(d, f)
                                * st.u[d].boundary[pi][f - p.start].dot(&geo.face_areas[f])
                                + alpha_f(c, f)
                                    * st.u[c].boundary[pi][f - p.start].dot(&geo.face_areas[f]);
                            (cflux[f] - want) / (gamma[f] * mag_s[f])
                        } else {
                            0.0
                        }
                    })
                    .collect();
                st.p_rgh.bcs[pi].set_gradient(&g);
            }
        }
        st.p_rgh.correct_bcs(mesh, geo);
        let p_fixed = st.p_rgh.bcs.iter().any(|b| b.fixes_value());
        // the gas's compressibility (non-isothermal runs with a p- or T-dependent density)
        let comp = self.compressibility(st, rho_cells, rho_faces, &|f| alpha_f(c, f), dt);
        let n_non_orth = self.setup.pimple.n_non_orth;
        // (no entry: uncorrected; an entry that cannot be read is an error, not uncorrected)
        let lap_scheme = if self
            .schemes
            .scheme("laplacianSchemes", "laplacian(p_rgh)")
            .is_ok()
        {
            crate::discretisation::laplacian_scheme(&self.schemes, "laplacian(p_rgh)")?
        } else {
            LaplacianScheme::Uncorrected
        };
        let mut gflux = vec![0.0; nf];
        for nonorth in 0..=n_non_orth {
            // (the gradient only where the scheme corrects with it)
            let gp = lap_scheme
                .needs_grad()
                .then(|| fvc::grad(mesh, geo, &st.p_rgh));
            let mut peqn = fvm::laplacian(
                &self.addr,
                mesh,
                geo,
                &gamma,
                &st.p_rgh,
                lap_scheme,
                gp.as_deref(),
            );
            let div = fvc::div_flux(mesh, geo, &cflux);
            peqn.add_volume_source(&div, geo);
            if let Some((ex, imp)) = &comp {
                // ∇·(Γ∇p) − c p = ∇·C + comp − c p*
                let src: Vec<f64> = (0..ncells)
                    .map(|cell| ex[cell] - imp[cell] * st.p_rgh.internal[cell])
                    .collect();
                peqn.add_volume_source(&src, geo);
                for cell in 0..ncells {
                    peqn.ldu.diag[cell] -= imp[cell] * geo.cell_volumes[cell];
                }
            }
            if !p_fixed {
                let (cell, v) = self.setup.pimple.p_ref.unwrap_or((0, st.p_rgh.internal[0]));
                if cell < mesh.n_cells {
                    peqn.set_reference(cell, v);
                }
            }
            let (mm, b) = peqn.take_component_system(0, mesh);
            let last = final_iter && nonorth == n_non_orth;
            let name = if last { "p_rghFinal" } else { "p_rgh" };
            let controls = self
                .solution
                .solver(name)
                .or_else(|_| self.solution.solver("p_rgh"))?;
            if let Some(g) = st.p_rgh_guess.take() {
                st.p_rgh.internal = g;
            }
            let perf =
                self.solvers
                    .solve(&mm, &mut st.p_rgh.internal, &b, &controls, "p_rgh", name)?;
            log.line(&perf.to_string());
            st.p_rgh.correct_bcs(mesh, geo);
            if nonorth == n_non_orth {
                gflux = peqn.flux_with(&mm, &st.p_rgh, mesh);
            }
        }
        // phase fluxes from the solved pressure
        {
            let [phi0, phi1] = &mut st.phi;
            let (phi_d, phi_c) = if d == 0 { (phi0, phi1) } else { (phi1, phi0) };
            crate::linear::par::for_cells(
                [
                    &mut phi_d[..],
                    &mut phi_c[..],
                    &mut st.dps[..],
                    &mut st.mob_d[..],
                    &mut st.phi_star[..],
                ],
                |s, [pd_, pc_, dps, mob, pstar]| {
                    for i in 0..pd_.len() {
                        let f = s + i;
                        let g = if gamma[f] > 0.0 {
                            gflux[f] / gamma[f]
                        } else {
                            0.0
                        };
                        let pd = (big_b[d][f] + bb[d][f] * big_b[c][f]
                            - (a[d][f] + bb[d][f] * a[c][f]) * g)
                            / det[f];
                        let pc = (big_b[c][f] + bb[c][f] * big_b[d][f]
                            - (a[c][f] + bb[c][f] * a[d][f]) * g)
                            / det[f];
                        pd_[i] = pd;
                        pc_[i] = pc;
                        dps[i] = if fixed[d][f] { 0.0 } else { rp_d[f] / det[f] };
                        mob[i] = if fixed[d][f] || mag_s[f] == 0.0 {
                            0.0
                        } else {
                            ra_d_f[f] / det[f]
                        };
                        pstar[i] = pd + ps_part[f] / det[f];
                    }
                },
            );
        }
        for (pi, p) in mesh.patches.iter().enumerate() {
            if st.p_rgh.bcs[pi].is_empty() {
                for f in p.range() {
                    st.phi[0][f] = 0.0;
                    st.phi[1][f] = 0.0;
                    st.phi_star[f] = 0.0;
                    st.dps[f] = 0.0;
                    st.mob_d[f] = 0.0;
                }
            }
        }
        // velocities
        let recon = {
            let mut g = self
                .reconstruction
                .lock()
                .unwrap_or_else(|e| e.into_inner());
            g.get_or_insert_with(|| Arc::new(Reconstruction::new(mesh, geo)))
                .clone()
        };
        // (the two phases side by side: independent)
        let reconstructed = |k: usize| -> Vec<Vec3> {
            // the face forces only: the old-time part stays the cell's own (module docs)
            let diff: Vec<f64> = (0..nf).map(|f| st.phi[k][f] - phi_hbya_ddt[k][f]).collect();
            // all faces in the fit, fixed-velocity boundary faces included: leaving those
            // out (their flux difference is the wall's reaction) made the rotor/stator drum
            // diverge at the first re-match near t = 0.095 s; not understood yet
            let r = recon.apply(mesh, &diff);
            (0..ncells).map(|cell| hbya[k][cell] + r[cell]).collect()
        };
        let (u0, u1) = crate::linear::par::join(ncells, || reconstructed(0), || reconstructed(1));
        for (k, u) in [u0, u1].into_iter().enumerate() {
            st.u[k].internal = u;
            st.u[k].correct_bcs(mesh, geo);
        }
        // continuity error of the mixture
        let mix: Vec<f64> = crate::linear::par::map_cells(nf, |f| {
            alpha_f(d, f) * st.phi[d][f] + alpha_f(c, f) * st.phi[c][f]
        });
        let mut cont = fvc::div_flux(mesh, geo, &mix);
        // with the compressibility of the solved fluxes
        if let Some((ex, _)) =
            self.compressibility(st, rho_cells, rho_faces, &|f| alpha_f(c, f), dt)
        {
            for (x, e) in cont.iter_mut().zip(&ex) {
                *x += e;
            }
        }
        let vt: f64 = geo.cell_volumes.iter().sum();
        let local = cont
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(x, v)| x.abs() * v)
            .sum::<f64>()
            / vt;
        log.line(&format!(
            "mixture continuity error: sum local = {} (1/s)",
            g6(local)
        ));
        Ok(())
    }

    /// Θ: the algebraic equilibrium, or the transport equation.
    /// Θ of the fields `st` (whose own `theta` is taken out: `theta`), so that `st` can be
    /// read beside it.
    fn correct_theta(
        &self,
        st: &TwoPhaseState,
        theta: Option<&mut GeoField<f64>>,
        dt: f64,
        _props: &ParticleProps,
        final_iter: bool,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let d = self.d();
        let ph = &self.setup.phases[d];
        let PhaseTurbulence::Particles(ParticleStress::KineticTheory(kt)) = &ph.turbulence else {
            return Ok(());
        };
        let (g, _) = self.velocity_gradient(&st.u[d]);
        let Some(theta) = theta else {
            return Ok(());
        };
        if kt.equilibrium {
            for cell in 0..self.mesh.n_cells {
                let (tr, dd) = strain_invariants(&g[cell]);
                theta.internal[cell] =
                    kt.equilibrium_theta(st.alpha.internal[cell], ph.rho, ph.diameter, tr, dd);
            }
            theta.correct_bcs(&self.mesh, &self.geo);
            return Ok(());
        }
        super::theta::solve_theta(self, st, theta, &g, dt, final_iter, log)
    }
}

/// What [`bound_alpha`] did: cells limited, particle volume moved [m³], and how far α is
/// still out of its bounds afterwards (0 when every cell is within them).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Bounding {
    pub cells: usize,
    pub moved: f64,
    /// max(α − hi) over the cells, ≥ 0.
    pub over: f64,
    /// max(lo − α) over the cells, ≥ 0.
    pub under: f64,
}

/// Keeps α in [lo, hi] per cell ([0, alphaMax] of the dispersed phase) conservatively, after
/// the α equation: a cell above its bound has its inflow on internal faces scaled down by its
/// excess, the particles staying in the cells they came from; a cell below its bound has its
/// outflow scaled down likewise. A first-in first-out worklist: a donor (or receiver) pushed
/// out of bounds by a correction is queued in turn, so that an excess travels upstream one
/// layer of cells per sweep (a packed bed hands a settling excess up to its surface) rather
/// than depth first. Each face flux only shrinks, so the process ends; it is capped at
/// 64 visits per cell of the mesh (O(cells)), and what is then still out of bounds is
/// returned. Each face flux `alpha_phi` (α_f φ_d, volume per second) changes once for both
/// its cells, so Σ α V is unchanged to round-off and α, `alpha_phi` still satisfy
/// V (α − α⁰)/Δt + Σ_f α_f φ_f = 0. O(cells) when nothing is out of bounds.
pub(crate) fn bound_alpha(
    addr: &LduAddressing,
    vols: &[f64],
    alpha: &mut [f64],
    alpha_phi: &mut [f64],
    dt: f64,
    lo: &[f64],
    hi: &[f64],
) -> Bounding {
    let n = addr.n_cells;
    // a tolerance well above round-off, so that round-off does not ping-pong between cells
    let tol = 1e-14;
    let out = |a: f64, c: usize| a > hi[c] + tol || a < lo[c] - tol;
    let mut queue: std::collections::VecDeque<usize> =
        (0..n).filter(|&c| out(alpha[c], c)).collect();
    let mut r = Bounding::default();
    if queue.is_empty() {
        return r;
    }
    let mut queued = vec![false; n];
    for &c in &queue {
        queued[c] = true;
    }
    let mut visits = 64 * n + 1000;
    while let Some(c) = queue.pop_front() {
        queued[c] = false;
        if visits == 0 {
            break;
        }
        visits -= 1;
        if !out(alpha[c], c) {
            continue;
        }
        let over = alpha[c] > hi[c];
        // the flux into c (over) or out of c (under) on each face, and its partner cell
        let into = |q: f64, owner: bool| if owner { -q } else { q };
        let mut total = 0.0;
        for (f, owner) in addr.faces_of(c) {
            let q = into(alpha_phi[f], owner);
            if (over && q > 0.0) || (!over && q < 0.0) {
                total += q.abs();
            }
        }
        if total <= 0.0 {
            continue;
        }
        r.cells += 1;
        let excess = if over {
            alpha[c] - hi[c]
        } else {
            lo[c] - alpha[c]
        } * vols[c]
            / dt;
        let keep = (1.0 - excess / total).max(0.0);
        for (f, owner) in addr.faces_of(c) {
            let q = into(alpha_phi[f], owner);
            if !((over && q > 0.0) || (!over && q < 0.0)) {
                continue;
            }
            let partner = if owner { addr.upper[f] } else { addr.lower[f] } as usize;
            let dq = alpha_phi[f] * (1.0 - keep);
            alpha_phi[f] -= dq;
            let dv = dq.abs() * dt;
            if over {
                alpha[c] -= dv / vols[c];
                alpha[partner] += dv / vols[partner];
            } else {
                alpha[c] += dv / vols[c];
                alpha[partner] -= dv / vols[partner];
            }
            r.moved += dv;
            if !queued[partner] && out(alpha[partner], partner) {
                queued[partner] = true;
                queue.push_back(partner);
            }
        }
    }
    // what the tolerance leaves below zero (|α| ≤ 1e-14: a change of Σ α V of at most
    // 1e-14 of the cells' volume)
    for (c, a) in alpha.iter_mut().enumerate() {
        if *a < lo[c] && *a >= lo[c] - tol {
            *a = lo[c];
        }
        r.over = r.over.max(*a - hi[c]);
        r.under = r.under.max(lo[c] - *a);
    }
    r
}

/// α at every boundary face, in face order from the first boundary face: the patch's value
/// where the patch holds values, the owner cell's elsewhere (one pass over the patches, not a
/// patch search per face).
fn af_boundary_all(mesh: &PolyMesh, alpha: &GeoField<f64>) -> Vec<f64> {
    let ni = mesh.n_internal_faces();
    let mut out: Vec<f64> = (ni..mesh.n_faces())
        .map(|f| alpha.internal[mesh.owner[f] as usize])
        .collect();
    for (pi, p) in mesh.patches.iter().enumerate() {
        if alpha.boundary[pi].len() == p.size {
            out[p.start - ni..p.start - ni + p.size].copy_from_slice(&alpha.boundary[pi]);
        }
    }
    out
}

#[cfg(test)]
mod bound_tests {
    use super::bound_alpha;
    use crate::linear::test_util::box_mesh;
    use crate::mesh::Geometry;

    /// A packed bed (α = α_max) settling onto a closed bottom: the bottom layer overfills, and
    /// its excess has to travel up through 49 packed layers to the bed's loose top layer. The
    /// limiter gets it there (no cell left out of bounds), Σ α V unchanged.
    #[test]
    fn bound_alpha_hands_a_settling_excess_up_a_packed_bed() {
        let (nx, ny) = (30usize, 60usize);
        let mesh = box_mesh(nx, ny, 1);
        let geo = Geometry::new(&mesh);
        let n = mesh.n_cells;
        let ni = mesh.n_internal_faces();
        let dt = 0.01;
        let amax = 0.62;
        let layer = |c: usize| (geo.cell_centres[c].y * ny as f64).floor() as usize;
        let old: Vec<f64> = (0..n)
            .map(|c| match layer(c) {
                l if l < 49 => amax,
                49 => 0.3,
                _ => 0.0,
            })
            .collect();
        // downward particle volume flux through every horizontal face of the bed: in = out
        // except in the bottom layer, which gains q Δt / V = 0.05
        let v = geo.cell_volumes[0];
        let q = 0.05 * v / dt;
        let mut phi = vec![0.0; mesh.n_faces()];
        for f in 0..ni {
            let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            let (lo, ln) = (layer(o), layer(nb));
            if lo != ln && lo.max(ln) <= 49 {
                phi[f] = if ln > lo { -q } else { q };
            }
        }
        let mut alpha = old.clone();
        for f in 0..ni {
            let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            alpha[o] -= phi[f] * dt / geo.cell_volumes[o];
            alpha[nb] += phi[f] * dt / geo.cell_volumes[nb];
        }
        let total =
            |a: &[f64]| -> f64 { a.iter().zip(&geo.cell_volumes).map(|(a, v)| a * v).sum() };
        let before = total(&alpha);
        let (lo, hi) = (vec![0.0; n], vec![amax; n]);
        let addr = crate::matrix::LduAddressing::from_mesh(&mesh);
        let b = bound_alpha(&addr, &geo.cell_volumes, &mut alpha, &mut phi, dt, &lo, &hi);
        assert!(b.over <= 1e-12 && b.under <= 1e-12, "{b:?}");
        assert!(((total(&alpha) - before) / before).abs() < 1e-13);
        // the excess 0.05 of each column ends in the loose layer: 0.3 - 0.05 (its own
        // outflow) + 0.05
        for c in 0..n {
            let want = match layer(c) {
                l if l < 49 => amax,
                49 => 0.3,
                _ => 0.0,
            };
            assert!(
                (alpha[c] - want).abs() < 1e-12,
                "cell {c} layer {}: {}",
                layer(c),
                alpha[c]
            );
        }
    }

    /// A column of cells whose α equation overfilled one cell and emptied another below 0:
    /// the limiter brings both into [0, α_max], keeps Σ α V, and the fluxes still explain
    /// the change of every cell from its old value.
    #[test]
    fn bound_alpha_is_conservative_and_bounded() {
        let mesh = box_mesh(1, 6, 1);
        let geo = Geometry::new(&mesh);
        let n = mesh.n_cells;
        let ni = mesh.n_internal_faces();
        let dt = 0.1;
        // cells stacked in y, volume 1/6 each (one x column); old α, and upward particle
        // volume fluxes through the faces between the layers [m³/s] that overfill layer 4
        // and empty layer 5 below zero
        let old: Vec<f64> = vec![0.55, 0.55, 0.55, 0.55, 0.6, 0.02];
        let q_up = [0.2, 0.2, 0.2, 0.3, -0.1];
        let layer = |c: usize| (geo.cell_centres[c].y * 6.0).floor() as usize;
        let mut phi = vec![0.0; mesh.n_faces()];
        for f in 0..ni {
            let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            let (lo, ln) = (layer(o), layer(nb));
            phi[f] = if ln > lo { q_up[lo] } else { -q_up[ln] };
        }
        let old: Vec<f64> = (0..n).map(|c| old[layer(c)]).collect();
        let mut alpha = old.clone();
        for f in 0..ni {
            let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            alpha[o] -= phi[f] * dt / geo.cell_volumes[o];
            alpha[nb] += phi[f] * dt / geo.cell_volumes[nb];
        }
        let amax = 0.62;
        let before: f64 = alpha
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(a, v)| a * v)
            .sum();
        assert!(
            alpha.iter().any(|&a| a > amax) && alpha.iter().any(|&a| a < 0.0),
            "{alpha:?}"
        );
        let (lo, hi) = (vec![0.0; n], vec![amax; n]);
        let addr = crate::matrix::LduAddressing::from_mesh(&mesh);
        let b = bound_alpha(&addr, &geo.cell_volumes, &mut alpha, &mut phi, dt, &lo, &hi);
        assert!(b.cells > 0 && b.moved > 0.0);
        assert!(b.over <= 1e-12 && b.under <= 1e-12, "{b:?}");
        let after: f64 = alpha
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(a, v)| a * v)
            .sum();
        assert!(
            ((after - before) / before).abs() < 1e-14,
            "{before} {after}"
        );
        for &a in &alpha {
            assert!((-1e-12..=amax + 1e-12).contains(&a), "{alpha:?}");
        }
        // the fluxes still explain α − α⁰
        let mut check = old.clone();
        for f in 0..ni {
            let (o, nb) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            check[o] -= phi[f] * dt / geo.cell_volumes[o];
            check[nb] += phi[f] * dt / geo.cell_volumes[nb];
        }
        for c in 0..n {
            assert!(
                (check[c] - alpha[c]).abs() < 1e-13,
                "cell {c}: {} {}",
                check[c],
                alpha[c]
            );
        }
    }
}

#[cfg(test)]
mod reconstruction_tests {
    use super::{
        interface_cells, interface_viscous_correction, reconstruct, velocity_gradient,
        Reconstruction,
    };
    use crate::fvc;
    use crate::mesh::{Geometry, Vec3};
    use crate::meshgen::drum::{drum_mesh, DrumParams};

    /// A small rotor/stator drum (crown 24 x 2 turning at 1.21 rad/s about z, core 4 x 4
    /// with a 3-cell ring) at t = 0.
    fn turning_drum() -> crate::motion::MovingMesh {
        use crate::fields::bc::function1::Function1;
        use crate::motion::dict::{MotionSpec, RotatingZoneSpec};
        let p = DrumParams {
            n_core: 4,
            n_ring: 3,
            n_crown_tangential: 24,
            n_crown_radial: 2,
            ..DrumParams::default()
        };
        let spec = MotionSpec::Rotating(vec![RotatingZoneSpec {
            cell_zone: "rotor".into(),
            origin: Vec3::zeros(),
            axis: Vec3::z(),
            omega: Function1::Constant(vec![1.21]),
            location: "test".into(),
        }]);
        crate::motion::MovingMesh::new(drum_mesh(&p).unwrap(), &spec, 0.0)
            .unwrap()
            .expect("a rotating zone")
    }

    /// The cached reconstruction is `reconstruct` (no skipped faces) on the drum mesh's
    /// distorted core and ring cells and its empty faces, and gives a uniform vector back
    /// from its face fluxes.
    #[test]
    fn cached_reconstruction_is_reconstruct() {
        let p = DrumParams {
            n_core: 8,
            n_ring: 4,
            n_crown_tangential: 32,
            n_crown_radial: 3,
            ..DrumParams::conformal()
        };
        let mesh = drum_mesh(&p).unwrap();
        let geo = Geometry::new(&mesh);
        let rec = Reconstruction::new(&mesh, &geo);
        let phi: Vec<f64> = (0..mesh.n_faces())
            .map(|f| ((f * 7919) % 1000) as f64 / 1000.0 - 0.5)
            .collect();
        let a = reconstruct(&mesh, &geo, &phi, None);
        let b = rec.apply(&mesh, &phi);
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.norm()));
        let err = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).norm()));
        assert!(
            err <= 1e-12 * scale,
            "cached reconstruction off by {err:e} (scale {scale:e})"
        );
        let u = Vec3::new(0.3, -1.2, 0.0);
        let phi_u: Vec<f64> = geo.face_areas.iter().map(|s| s.dot(&u)).collect();
        for v in rec.apply(&mesh, &phi_u) {
            assert!(
                (v - u).norm() < 1e-12,
                "uniform {u:?} reconstructed as {v:?}"
            );
        }
    }

    /// On a turning rotor/stator mesh, refitting the last step's reconstruction (the turned
    /// and the interface cells anew) is building it afresh, bit for bit, also when the number
    /// of sub-faces changes between steps.
    #[test]
    fn refitted_reconstruction_is_a_fresh_one() {
        let mut mm = turning_drum();
        let mut rec = Reconstruction::new(&mm.stitched.mesh, &mm.stitched.geo);
        let mut counts = std::collections::BTreeSet::new();
        // every third step lands where rotor and stator edges meet (7.5 degrees: the crown's
        // 15-degree and the core's 22.5-degree pitches), where sub-faces vanish
        let dt = 7.5f64.to_radians() / 1.21 / 3.0;
        for step in 1..=12 {
            mm.move_to(dt * step as f64).unwrap();
            let (mesh, geo) = (&mm.stitched.mesh, &mm.stitched.geo);
            counts.insert(mm.stitched.subs.len());
            rec = rec.refit(mesh, geo, &mm.restitched_cells(mesh));
            let fresh = Reconstruction::new(mesh, geo);
            assert_eq!(rec.unit, fresh.unit, "step {step}: unit normals");
            assert_eq!(rec.inv, fresh.inv, "step {step}: tensors");
        }
        assert!(
            counts.len() > 1,
            "the sub-face count never changed: {counts:?}"
        );
    }

    /// The sub-faces of a turned rotor/stator mesh with U = ω × x (the crown's rigid
    /// rotation) and μ = 1: per cell, the uncorrected snGrad terms of its sub-faces plus
    /// [`interface_viscous_correction`] are Σ μ |S| n·∇U = ω × Σ S over those faces, the
    /// exact face flux of the viscous term, to round-off; the uncorrected terms alone are
    /// off by a sizeable part of it.
    #[test]
    fn interface_correction_takes_rigid_rotation_out() {
        let mut mm = turning_drum();
        // conformal meshes have no sub-faces: no correction
        let conformal = drum_mesh(&DrumParams::conformal()).unwrap();
        let cg = Geometry::new(&conformal);
        let none = interface_viscous_correction(
            &conformal,
            &cg,
            &vec![1.0; conformal.n_faces()],
            &vec![[0.0; 9]; conformal.n_cells],
        );
        assert!(none.is_none());
        let omega = 1.21;
        let mut worst_uncorrected = 0.0f64;
        for step in [1, 2, 5] {
            mm.move_to(0.013 * step as f64).unwrap();
            let (mesh, geo) = (&mm.stitched.mesh, &mm.stitched.geo);
            let u: Vec<Vec3> = geo
                .cell_centres
                .iter()
                .map(|x| Vec3::new(-omega * x.y, omega * x.x, 0.0))
                .collect();
            // ∂U_j/∂x_i at [3 i + j]: ∂U_x/∂y = −ω, ∂U_y/∂x = ω
            let mut gt = [0.0; 9];
            gt[3] = -omega;
            gt[1] = omega;
            let g = vec![gt; mesh.n_cells];
            let mu = vec![1.0; mesh.n_faces()];
            let corr = interface_viscous_correction(mesh, geo, &mu, &g).expect("sub-faces");
            let mut unc = vec![Vec3::zeros(); mesh.n_cells];
            let mut exact = vec![Vec3::zeros(); mesh.n_cells];
            let mut touched = vec![false; mesh.n_cells];
            for f in 0..mesh.n_internal_faces() {
                if !mesh.face(f).is_empty() {
                    continue;
                }
                let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
                let s = geo.face_areas[f];
                let sn = (u[n] - u[o]) * (s.norm() * geo.non_orth_delta_coeffs[f]);
                let ex = Vec3::new(-omega * s.y, omega * s.x, 0.0);
                unc[o] += sn;
                unc[n] -= sn;
                exact[o] += ex;
                exact[n] -= ex;
                touched[o] = true;
                touched[n] = true;
            }
            let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.norm()));
            assert!(scale > 0.0);
            for c in (0..mesh.n_cells).filter(|&c| touched[c]) {
                let corrected = unc[c] + corr[c] * geo.cell_volumes[c];
                assert!(
                    (corrected - exact[c]).norm() < 1e-12 * scale,
                    "step {step}, cell {c}: {corrected:?} against {:?}",
                    exact[c]
                );
                worst_uncorrected = worst_uncorrected.max((unc[c] - exact[c]).norm() / scale);
            }
        }
        assert!(
            worst_uncorrected > 0.05,
            "the uncorrected terms were already exact ({worst_uncorrected:e})"
        );
    }

    /// [`velocity_gradient`] on a turned rotor/stator mesh: for a linear field U = A x + b the
    /// cells next to the sub-faces take ∇U = Aᵀ to round-off (least squares), where their
    /// Gauss gradient is off by a sizeable part of it; the other cells keep the Gauss
    /// gradient.
    #[test]
    fn interface_cells_take_exact_velocity_gradients() {
        use crate::fields::{GeoField, VolField};
        let mut mm = turning_drum();
        mm.move_to(0.05).unwrap();
        let (mesh, geo) = (&mm.stitched.mesh, &mm.stitched.geo);
        // U = A x + b in the plane (the mesh is one cell thick)
        let a = nalgebra::Matrix3::new(0.3, -1.21, 0.0, 1.4, -0.2, 0.0, 0.0, 0.0, 0.0);
        let b = Vec3::new(0.05, -0.02, 0.0);
        let lin = |x: &Vec3| a * x + b;
        let vf = VolField::uniform("U", mesh, Vec3::zeros(), "fixedValue");
        let mut u = GeoField::from_vol(vf, mesh, geo, "test").unwrap();
        u.internal = geo.cell_centres.iter().map(lin).collect();
        for (pi, pt) in mesh.patches.iter().enumerate() {
            if u.boundary[pi].len() == pt.size {
                for (j, f) in pt.range().enumerate() {
                    u.boundary[pi][j] = lin(&geo.face_centres[f]);
                }
            }
        }
        let at = interface_cells(mesh).expect("sub-faces");
        let (g, _) = velocity_gradient(mesh, geo, &u);
        let (gauss, _) = fvc::tensor::grad_vector(mesh, geo, &u);
        let scale = a.norm();
        let mut gauss_off = 0.0f64;
        for c in 0..mesh.n_cells {
            let mut e = 0.0f64;
            let mut eg = 0.0f64;
            for i in 0..3 {
                for j in 0..3 {
                    e = e.max((g[c][3 * i + j] - a[(j, i)]).abs());
                    eg = eg.max((gauss[c][3 * i + j] - a[(j, i)]).abs());
                }
            }
            if at[c] {
                assert!(e < 1e-10 * scale, "cell {c}: least squares off by {e:e}");
                gauss_off = gauss_off.max(eg / scale);
            } else {
                assert_eq!(g[c], gauss[c], "cell {c} away from the interface");
            }
        }
        assert!(gauss_off > 1e-3, "Gauss was already exact ({gauss_off:e})");
    }
}
