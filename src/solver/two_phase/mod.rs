//! The two-fluid (Euler–Euler) solver for gas–particle flows, run on twoPhaseEulerFoam cases
//! of OpenFOAM 1912 (SPEC §4). [`setup::TwoPhaseSetup::read`] reads the dictionaries
//! twoPhaseEulerFoam reads, with its keywords and model names, and refuses what granfoam does
//! not model with an error naming the file, line and keyword; [`solver`] is the coupled step
//! (its header gives the equations and their discretisation), [`theta`] the granular
//! temperature equation, [`energy`] the phases' energy equations and the gas density of
//! non-isothermal runs, [`k_epsilon`] the gas's k–ε, [`run`] the time loop (static meshes, sliding walls, MRF zones, and
//! rotor/stator meshes re-matched every step).
//!
//! # What is read
//!
//! | file | entries |
//! |---|---|
//! | constant/phaseProperties | `phases (a b)`; per phase `diameterModel constant` (`constantCoeffs { d; }`), `residualAlpha`, `alphaMax` (optional); `blending { default { type none; continuousPhase <gas>; } }`; `drag` of the (particles in gas) pair ([`crate::models::drag`]); `virtualMass` (`constantCoefficient` with `Cvm`, or `none`); `sigma`; `pMin`; `heatTransfer` (`RanzMarshall` with `residualAlpha`: used in non-isothermal runs, ignored in isothermal ones); `lift`, `wallLubrication`, `turbulentDispersion` (empty or `type none`), `aspectRatio`, `phaseTransfer` (empty) |
//! | constant/thermophysicalProperties.&lt;phase&gt; | `thermoType { transport const; equationOfState rhoConst \| perfectGas \| perfectFluid \| incompressiblePerfectGas; }`, `mixture { specie { molWeight; } equationOfState { rho \| R rho0 \| pRef; } thermodynamics { Cp; } transport { mu; Pr; } }`: isothermal runs take a constant density, evaluated at the initial p and T where the equation of state needs them; non-isothermal runs evaluate the gas's density per cell from the local p and T, and need `thermo hConst` (Cp) and Pr (κ = Cp μ/Pr) |
//! | constant/turbulenceProperties.&lt;phase&gt; | particles: `laminar`, or `RAS` with `kineticTheory` / `phasePressure` ([`crate::models::particle_stress`]); gas: `laminar` (`Stokes`), `RAS` with `kEpsilon` (solved, [`k_epsilon`]; `kEpsilonCoeffs` optional; then 0/k.&lt;gas&gt; and 0/epsilon.&lt;gas&gt; with `kqRWallFunction` / `epsilonWallFunction` walls are read and written), or another `RAS` model name of OpenFOAM's phase models (recorded, the gas solved laminar with a warning) |
//! | 0/T.&lt;phase&gt;, 0/p | the initial temperatures and pressure (first time directory); both phases at one uniform temperature with no boundary bringing another one: isothermal, no energy equation; otherwise both phases' temperature equations are solved and written |
//! | constant/g | `value (gx gy gz)` |
//! | system/fvSolution | `PIMPLE { nOuterCorrectors nCorrectors nNonOrthogonalCorrectors nEnergyCorrectors faceMomentum pRefCell pRefValue hydrostaticDensity extrapolatePressure }`, `solvers { "alpha.*" { nAlphaCorr nAlphaSubCycles cAlpha implicitPhasePressure } }` |
//! | system/fvSchemes | `ddtSchemes`: `Euler`; the momentum terms `ddt(alpha.<phase>,thermo:rho.<phase>,U.<phase>)` also `backward` (any other scheme is refused where it is written); `divSchemes` `div(phi,alpha.*)`, `div(phir,alpha.*)`, `div(alphaRhoPhi.*,U.*)` (the convection schemes of [`crate::discretisation::convection`], `limitedLinearV` included; no entry: upwind; an entry that cannot be run is an error where it is written, it used to be upwind); `laplacianSchemes` (`laplacian(p_rgh)`: no entry, uncorrected) |
//! | system/controlDict | `deltaT adjustTimeStep maxCo maxAlphaCo maxDeltaT` |
//! | constant/MRFProperties, constant/dynamicMeshDict | as the single-phase solvers read them ([`crate::solver::mrf`], [`crate::motion::dict`]) |
//!
//! # What is refused, and why
//!
//! granfoam has one incompressible dispersed (particle) phase in one continuous (gas) phase
//! (SPEC §4); the gas is incompressible in isothermal runs and follows its equation of state
//! in non-isothermal ones. So it refuses, with "not supported": diameter models
//! other than `constant` (OpenFOAM's `isothermal`, d = d0 (p0/p)^(1/3), and `IATE`); blending
//! other than `none` (which fixes the continuous phase); drag models of OpenFOAM that granfoam
//! lacks (`segregated`, the Tomiyama models, ...); non-empty `lift`, `wallLubrication`,
//! `turbulentDispersion`, `aspectRatio`, `phaseTransfer` entries for the particle–gas pair;
//! equations of state other than the four above; transport other than `const`; LES;
//! fvOptions sources; MRF zones together with a rotating mesh; heat-transfer models other than
//! `RanzMarshall`; and non-isothermal runs whose dispersed phase has a variable density (the
//! bubble columns' air). Entries of the other pairs ((gas in
//! particles), (gas and particles)) have weight 0 under `blending none` in OpenFOAM and are
//! ignored with a note.

pub mod energy;
pub mod k_epsilon;
pub mod run;
pub mod setup;
pub mod solver;
pub mod theta;

pub use setup::{
    AlphaControls, Density, Phase, PhaseTurbulence, PimpleControls, TimeControls, TwoPhaseSetup,
};

#[cfg(test)]
mod tests;
