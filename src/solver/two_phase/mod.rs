//! The two-fluid (Euler–Euler) solver for gas–particle flows, run on twoPhaseEulerFoam cases
//! of OpenFOAM 1912 (SPEC §4). [`setup::TwoPhaseSetup::read`] reads the dictionaries
//! twoPhaseEulerFoam reads, with its keywords and model names, and refuses what granfoam does
//! not model with an error naming the file, line and keyword; [`solver`] is the coupled step
//! (its header gives the equations and their discretisation), [`theta`] the granular
//! temperature equation, [`run`] the time loop (static meshes, sliding walls, MRF zones, and
//! rotor/stator meshes re-matched every step).
//!
//! # What is read
//!
//! | file | entries |
//! |---|---|
//! | constant/phaseProperties | `phases (a b)`; per phase `diameterModel constant` (`constantCoeffs { d; }`), `residualAlpha`, `alphaMax` (optional); `blending { default { type none; continuousPhase <gas>; } }`; `drag` of the (particles in gas) pair ([`crate::models::drag`]); `virtualMass` (`constantCoefficient` with `Cvm`, or `none`); `sigma`; `pMin`; `heatTransfer` (ignored: the run is isothermal); `lift`, `wallLubrication`, `turbulentDispersion` (empty or `type none`), `aspectRatio`, `phaseTransfer` (empty) |
//! | constant/thermophysicalProperties.&lt;phase&gt; | `thermoType { transport const; equationOfState rhoConst \| perfectGas \| perfectFluid \| incompressiblePerfectGas; }`, `mixture { specie { molWeight; } equationOfState { rho \| R rho0 \| pRef; } transport { mu; } }`: a constant density, evaluated at the initial p and T where the equation of state needs them |
//! | constant/turbulenceProperties.&lt;phase&gt; | particles: `laminar`, or `RAS` with `kineticTheory` / `phasePressure` ([`crate::models::particle_stress`]); gas: `laminar` (`Stokes`) or a `RAS` model name of OpenFOAM's phase models (recorded) |
//! | 0/T.&lt;phase&gt;, 0/p | the initial temperatures (one for both phases: isothermal) and pressure (first time directory) |
//! | constant/g | `value (gx gy gz)` |
//! | system/fvSolution | `PIMPLE { nOuterCorrectors nCorrectors nNonOrthogonalCorrectors nEnergyCorrectors faceMomentum pRefCell pRefValue }`, `solvers { "alpha.*" { nAlphaCorr nAlphaSubCycles cAlpha implicitPhasePressure } }` |
//! | system/controlDict | `deltaT adjustTimeStep maxCo maxAlphaCo maxDeltaT` |
//! | constant/MRFProperties, constant/dynamicMeshDict | as the single-phase solvers read them ([`crate::solver::mrf`], [`crate::motion::dict`]) |
//!
//! # What is refused, and why
//!
//! granfoam's phases are incompressible and isothermal with one dispersed (particle) phase in
//! one continuous (gas) phase (SPEC §4). So it refuses, with "not supported": diameter models
//! other than `constant` (OpenFOAM's `isothermal`, d = d0 (p0/p)^(1/3), and `IATE`); blending
//! other than `none` (which fixes the continuous phase); drag models of OpenFOAM that granfoam
//! lacks (`segregated`, the Tomiyama models, ...); non-empty `lift`, `wallLubrication`,
//! `turbulentDispersion`, `aspectRatio`, `phaseTransfer` entries for the particle–gas pair;
//! equations of state other than the four above; transport other than `const`; LES;
//! fvOptions sources; MRF zones together with a rotating mesh; and phases that start at
//! different temperatures (boundary temperatures that differ are noted and ignored). Entries of the other pairs ((gas in
//! particles), (gas and particles)) have weight 0 under `blending none` in OpenFOAM and are
//! ignored with a note.

pub mod run;
pub mod setup;
pub mod solver;
pub mod theta;

pub use setup::{
    AlphaControls, Density, Phase, PhaseTurbulence, PimpleControls, TimeControls, TwoPhaseSetup,
};

#[cfg(test)]
mod tests;
