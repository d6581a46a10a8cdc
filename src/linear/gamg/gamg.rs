//! The GAMG solver: agglomeration algebraic multigrid with V-cycles (OpenFOAM's `GAMG`).
//!
//! Levels 0 (the matrix) … L (coarsest) come from [`super::agglomeration`]; A_{l+1} =
//! R_l A_l P_l (Galerkin, restriction = sum, prolongation = injection). One iteration is one
//! V-cycle, exactly OpenFOAM's `GAMGSolver::Vcycle`:
//!
//! 1. r₀ = b − A x;  r₁ = R₀ r₀; on the way down, optionally pre-smooth e_l from 0 on
//!    A_l e_l = r_l (`nPreSweeps`), r_l ← r_l − A_l e_l, then r_{l+1} = R_l r_l.
//! 2. Solve A_L e_L = r_L ([`super::coarsest`]).
//! 3. On the way up: e_l = P_l e_{l+1}; with `scaleCorrection`, rescale (below); add back the
//!    pre-smoothed part; smooth A_l e_l = r_l with `nPostSweeps` (+1 per level, at most
//!    `maxPostSweeps`).
//! 4. e₀ = P₀ e₁, scaled; x ← x + e₀; smooth A x = b with `nFinestSweeps`.
//!
//! *Correction scaling* (OpenFOAM's `GAMGSolver::scale`) minimises the energy along e and adds
//! a Jacobi step: s = (r·e) / (A e · e), e ← s e + (r − s A e) / diag(A). It is skipped on the
//! level right above the coarsest, as in OpenFOAM.
//!
//! The residual normalisation and stopping test are those of all solvers ([`crate::linear`]).
//! The agglomeration is built on the first solve and kept (`cacheAgglomeration yes`, the
//! default) while the matrix addressing stays the same; coarse matrices, smoother
//! factorisations and the coarsest factorisation are refreshed on every solve. Coupled
//! interfaces act on the finest level only (residuals and smoothing); the coarse levels see
//! the internal coefficients. All work vectors are allocated once.

use super::agglomeration::{
    agglomerate, extend_level, static_level, AggLevel, Agglomeration, StaticLevel, FLIP,
};
use super::coarsest::Coarsest;
use crate::linear::blocks;
use crate::linear::csr::{Csr, CsrPattern, Loaded, Op};
use crate::linear::par::{self, Partials};
use crate::linear::pcg::VSMALL;
use crate::linear::performance::{Convergence, Outcome, SolverPerformance};
use crate::linear::smoother::{Smoother, SmootherKind};
use crate::linear::LinearSolver;
use crate::matrix::{LduAddressing, LduMatrix};
use crate::mesh::Vec3;
use std::sync::Arc;

/// How the face weights for agglomeration are obtained (fvSolution `agglomerator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Agglomerator {
    /// `faceAreaPair`: OpenFOAM's face-area weights, see [`face_area_pair_weights`]; falls
    /// back to `algebraicPair` weights when no face weights are supplied.
    FaceAreaPair,
    /// `algebraicPair`: |u_f| of the first matrix solved.
    AlgebraicPair,
}

/// Parameters of [`Gamg`] (fvSolution keywords and OpenFOAM's defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct GamgParams {
    /// Tolerances and iteration limits (iterations = V-cycles).
    pub convergence: Convergence,
    /// `smoother` (required in fvSolution; default here GaussSeidel).
    pub smoother: SmootherKind,
    /// `nPreSweeps` (0).
    pub n_pre_sweeps: usize,
    /// `preSweepsLevelMultiplier` (1).
    pub pre_sweeps_level_multiplier: usize,
    /// `maxPreSweeps` (4).
    pub max_pre_sweeps: usize,
    /// `nPostSweeps` (2).
    pub n_post_sweeps: usize,
    /// `postSweepsLevelMultiplier` (1).
    pub post_sweeps_level_multiplier: usize,
    /// `maxPostSweeps` (4).
    pub max_post_sweeps: usize,
    /// `nFinestSweeps` (2).
    pub n_finest_sweeps: usize,
    /// `scaleCorrection` (yes).
    pub scale_correction: bool,
    /// `directSolveCoarsest` (no).
    pub direct_solve_coarsest: bool,
    /// `nCellsInCoarsestLevel` (10).
    pub n_cells_in_coarsest_level: usize,
    /// `mergeLevels` (1).
    pub merge_levels: usize,
    /// `agglomerator` (faceAreaPair).
    pub agglomerator: Agglomerator,
    /// `cacheAgglomeration` (yes).
    pub cache_agglomeration: bool,
    /// Face weights for `faceAreaPair` (one per internal face), e.g. from
    /// [`face_area_pair_weights`]; `None`: algebraic weights |u_f|.
    pub face_weights: Option<Arc<Vec<f64>>>,
}

impl Default for GamgParams {
    fn default() -> Self {
        GamgParams {
            convergence: Convergence::default(),
            smoother: SmootherKind::GaussSeidel,
            n_pre_sweeps: 0,
            pre_sweeps_level_multiplier: 1,
            max_pre_sweeps: 4,
            n_post_sweeps: 2,
            post_sweeps_level_multiplier: 1,
            max_post_sweeps: 4,
            n_finest_sweeps: 2,
            scale_correction: true,
            direct_solve_coarsest: false,
            n_cells_in_coarsest_level: 10,
            merge_levels: 1,
            agglomerator: Agglomerator::FaceAreaPair,
            cache_agglomeration: true,
            face_weights: None,
        }
    }
}

/// OpenFOAM's `faceAreaPair` weights of the internal faces:
/// w_f = |(S_x, 1.01 S_y, 1.02 S_z)| / √|S_f| (the direction factors break ties between
/// equal faces of structured meshes).
pub fn face_area_pair_weights(face_areas: &[Vec3], n_internal_faces: usize) -> Vec<f64> {
    face_areas[..n_internal_faces]
        .iter()
        .map(|s| {
            let m = s.norm().sqrt();
            if m == 0.0 {
                0.0
            } else {
                Vec3::new(s.x / m, 1.01 * s.y / m, 1.02 * s.z / m).norm()
            }
        })
        .collect()
}

/// A coarse level: LDU values (for the next Galerkin product) and the row copy.
#[derive(Debug, Clone)]
struct Level {
    diag: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    csr: Csr,
}

#[derive(Debug, Default)]
struct Work {
    apsi: Vec<f64>,
    finest_corr: Vec<f64>,
    finest_res: Vec<f64>,
    scratch1: Vec<f64>,
    scratch2: Vec<f64>,
    corr: Vec<Vec<f64>>,
    src: Vec<Vec<f64>>,
}

/// The static parts of the kept agglomeration's levels (see [`StaticLevel`]) and the
/// addressing whose faces they were built from (its number of faces and identity).
#[derive(Debug)]
struct Statics {
    base: (usize, u64),
    levels: Vec<StaticLevel>,
}

/// Each level's compressed-row pattern, built from its faces.
fn patterns(agg: &Agglomeration) -> Vec<Arc<CsrPattern>> {
    agg.levels
        .iter()
        .map(|l| Arc::new(CsrPattern::new(l.n_coarse, &l.lower, &l.upper)))
        .collect()
}

/// Geometric-agglomeration algebraic multigrid (OpenFOAM `solver GAMG;`).
#[derive(Debug)]
pub struct Gamg {
    field: String,
    params: GamgParams,
    loaded: Loaded,
    agg: Option<Arc<Agglomeration>>,
    /// The cell regions the agglomeration was built with.
    agg_regions: Option<Arc<Vec<u32>>>,
    statics: Option<Statics>,
    /// The hierarchy extended ahead for the addressing of that [`LduAddressing::id`]
    /// ([`LinearSolver::prepare_addressing`]), taken by the first solve on it.
    ///
    /// [`LduAddressing::id`]: crate::matrix::LduAddressing
    ahead: Option<(u64, Agglomeration, Vec<Arc<CsrPattern>>)>,
    levels: Vec<Level>,
    smoothers: Vec<Smoother>,
    coarsest: Coarsest,
    ws: Work,
    parts: Partials,
    block: usize,
}

impl Gamg {
    /// A GAMG solver for `field`.
    pub fn new(field: &str, params: GamgParams) -> Self {
        let coarsest = Coarsest::new(params.direct_solve_coarsest, params.convergence);
        Gamg {
            field: field.into(),
            params,
            loaded: Loaded::default(),
            agg: None,
            agg_regions: None,
            statics: None,
            ahead: None,
            levels: Vec::new(),
            smoothers: Vec::new(),
            coarsest,
            ws: Work::default(),
            parts: Partials::default(),
            block: blocks::BLOCK,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &GamgParams {
        &self.params
    }

    /// Cells per level, finest first (empty before the first solve).
    pub fn level_sizes(&self) -> Vec<usize> {
        match &self.agg {
            Some(a) if !a.levels.is_empty() => std::iter::once(a.levels[0].n_fine)
                .chain(a.levels.iter().map(|l| l.n_coarse))
                .collect(),
            _ => self
                .loaded
                .csr
                .as_ref()
                .map(|c| vec![c.n()])
                .unwrap_or_default(),
        }
    }

    fn build_hierarchy(&mut self, m: &LduMatrix, keep_cells: bool) {
        let nf = m.addr.n_faces();
        let kept = keep_cells && self.keeps_cells_on(&m.addr);
        let ahead = self.ahead.take();
        let (agg, pats) = if kept {
            let a = self.agg.clone().unwrap();
            match m.addr.appended_at {
                Some(base) => match ahead {
                    Some((id, agg, pats)) if id == m.addr.id => (agg, pats),
                    _ => self.extended(&a, &m.addr, base),
                },
                None => {
                    let agg = super::agglomeration::reface(&a, &m.addr.lower, &m.addr.upper);
                    let pats = patterns(&agg);
                    (agg, pats)
                }
            }
        } else {
            self.statics = None;
            let weights: Vec<f64> = match (&self.params.face_weights, self.params.agglomerator) {
                (Some(w), Agglomerator::FaceAreaPair) if w.len() == nf => w.to_vec(),
                _ => m.upper.iter().map(|v| v.abs()).collect(),
            };
            let agg = agglomerate(
                m.n(),
                &m.addr.lower,
                &m.addr.upper,
                &weights,
                self.params.n_cells_in_coarsest_level,
                self.params.merge_levels,
                m.addr.regions.as_deref().map(|r| r.as_slice()),
            );
            let pats = patterns(&agg);
            (agg, pats)
        };
        let same_cells = kept && self.levels.len() == agg.levels.len();
        if same_cells {
            // the same cells: keep the value and work arrays, resize the face ones
            for ((lev, l), pat) in self.levels.iter_mut().zip(&agg.levels).zip(pats) {
                lev.lower.resize(l.lower.len(), 0.0);
                lev.upper.resize(l.lower.len(), 0.0);
                lev.csr.set_pattern(pat);
            }
        } else {
            self.levels = agg
                .levels
                .iter()
                .zip(pats)
                .map(|(l, pat)| Level {
                    diag: vec![0.0; l.n_coarse],
                    lower: vec![0.0; l.lower.len()],
                    upper: vec![0.0; l.lower.len()],
                    csr: Csr::zeros(pat),
                })
                .collect();
            self.smoothers = (0..=self.levels.len())
                .map(|_| Smoother::new(self.params.smoother, self.block))
                .collect();
            let n0 = m.n();
            let ws = &mut self.ws;
            for v in [
                &mut ws.apsi,
                &mut ws.finest_corr,
                &mut ws.finest_res,
                &mut ws.scratch1,
                &mut ws.scratch2,
            ] {
                v.clear();
                v.resize(n0, 0.0);
            }
            ws.corr = agg.levels.iter().map(|l| vec![0.0; l.n_coarse]).collect();
            ws.src = ws.corr.clone();
        }
        self.agg = Some(Arc::new(agg));
        self.agg_regions = m.addr.regions.clone();
    }

    /// Whether the cell agglomeration is kept for a matrix on `addr` (the same cells, the
    /// faces maybe others): only if built with the same regions, as agglomerates that span a
    /// re-matched interface would join cells that are no longer neighbours.
    fn keeps_cells_on(&self, addr: &LduAddressing) -> bool {
        self.agg.as_ref().is_some_and(|a| {
            a.levels.first().is_some_and(|l| l.n_fine == addr.n_cells)
                && self.agg_regions == addr.regions
        })
    }

    /// [`LinearSolver::prepare_addressing`]: the kept hierarchy extended to a re-stitched
    /// addressing, as the next solve on it would extend it.
    fn extend_ahead(&mut self, addr: &LduAddressing) {
        self.ahead = None;
        let Some(base) = addr.appended_at else {
            return;
        };
        if !self.params.cache_agglomeration || !self.keeps_cells_on(addr) {
            return;
        }
        let a = self.agg.clone().unwrap();
        let (agg, pats) = self.extended(&a, addr, base);
        self.ahead = Some((addr.id, agg, pats));
    }

    /// The kept agglomeration `a` on the addressing `addr`, whose first `base.0` faces are
    /// those of the addressing `base.1` (a re-stitched mesh's base faces): each level's
    /// static part is built once (again for another base), then only the new faces are added
    /// to it, level by level, with its compressed-row pattern.
    fn extended(
        &mut self,
        a: &Agglomeration,
        addr: &LduAddressing,
        base: (usize, u64),
    ) -> (Agglomeration, Vec<Arc<CsrPattern>>) {
        let nb = base.0;
        let (sl, su) = (&addr.lower[..nb], &addr.upper[..nb]);
        let valid = self
            .statics
            .as_ref()
            .is_some_and(|s| s.levels.len() == a.levels.len() && s.base == base);
        if !valid {
            let mut levels: Vec<StaticLevel> = Vec::with_capacity(a.levels.len());
            for l in &a.levels {
                let st = match levels.last() {
                    None => static_level(sl, su, l.restrict.clone(), l.n_coarse),
                    Some(p) => {
                        static_level(&p.step.lower, &p.step.upper, l.restrict.clone(), l.n_coarse)
                    }
                };
                levels.push(st);
            }
            self.statics = Some(Statics { base, levels });
        }
        let statics = self.statics.as_ref().unwrap();
        let mut levels = Vec::with_capacity(a.levels.len());
        let mut pats = Vec::with_capacity(a.levels.len());
        for st in &statics.levels {
            let (dl, du): (&[u32], &[u32]) = match levels.last() {
                None => (&addr.lower[nb..], &addr.upper[nb..]),
                Some(p) => {
                    let p: &AggLevel = p;
                    let k = pats.len() - 1;
                    let nbc = statics.levels[k].step.lower.len();
                    (&p.lower[nbc..], &p.upper[nbc..])
                }
            };
            let l = extend_level(st, dl, du);
            let nbc = st.step.lower.len();
            pats.push(Arc::new(st.pat.with_appended_faces(
                nbc,
                &l.lower[nbc..],
                &l.upper[nbc..],
            )));
            levels.push(l);
        }
        (Agglomeration { levels }, pats)
    }

    /// Galerkin coarse matrices for the loaded fine matrix.
    fn coarse_matrices(&mut self, m: &LduMatrix) {
        let agg = self.agg.clone().unwrap();
        let parts = &mut self.parts;
        for (li, al) in agg.levels.iter().enumerate() {
            let (done, rest) = self.levels.split_at_mut(li);
            let (fd, fl, fu): (&[f64], &[f64], &[f64]) = if li == 0 {
                (&m.diag, &m.lower, &m.upper)
            } else {
                let p = &done[li - 1];
                (&p.diag, &p.lower, &p.upper)
            };
            let lev = &mut rest[0];
            galerkin(al, fd, fl, fu, lev, parts);
            lev.csr.fill(&lev.diag, &lev.lower, &lev.upper, &[], parts);
        }
    }
}

/// A_c = R A P on LDU values.
fn galerkin(
    al: &AggLevel,
    fd: &[f64],
    fl: &[f64],
    fu: &[f64],
    lev: &mut Level,
    parts: &mut Partials,
) {
    par::map_chunks1::<(), _>(&mut lev.diag, parts, |s, dc| {
        for (i, d) in dc.iter_mut().enumerate() {
            let c = s + i;
            let mut t = 0.0;
            for &fc in &al.members[al.members_off[c] as usize..al.members_off[c + 1] as usize] {
                t += fd[fc as usize];
            }
            for &f in &al.internal[al.internal_off[c] as usize..al.internal_off[c + 1] as usize] {
                t += fu[f as usize] + fl[f as usize];
            }
            *d = t;
        }
    });
    par::map_chunks2::<(), _>(&mut lev.upper, &mut lev.lower, parts, |s, uc, lc| {
        for i in 0..uc.len() {
            let cf = s + i;
            let (mut u, mut l) = (0.0, 0.0);
            for &e in &al.cface_fine[al.cface_off[cf] as usize..al.cface_off[cf + 1] as usize] {
                let f = (e & !FLIP) as usize;
                if e & FLIP == 0 {
                    u += fu[f];
                    l += fl[f];
                } else {
                    u += fl[f];
                    l += fu[f];
                }
            }
            uc[i] = u;
            lc[i] = l;
        }
    });
}

/// r_c = R r (sum over each cluster, members ascending).
fn restrict(al: &AggLevel, fine: &[f64], coarse: &mut [f64], parts: &mut Partials) {
    par::map_chunks1::<(), _>(coarse, parts, |s, cc| {
        for (i, v) in cc.iter_mut().enumerate() {
            let c = s + i;
            let mut t = 0.0;
            for &fc in &al.members[al.members_off[c] as usize..al.members_off[c + 1] as usize] {
                t += fine[fc as usize];
            }
            *v = t;
        }
    });
}

/// e = P e_c (injection).
fn prolong(al: &AggLevel, coarse: &[f64], fine: &mut [f64], parts: &mut Partials) {
    par::map_chunks1::<(), _>(fine, parts, |s, fc| {
        for (i, v) in fc.iter_mut().enumerate() {
            *v = coarse[al.restrict[s + i] as usize];
        }
    });
}

/// OpenFOAM's `stabilise(den, VSMALL)`: den moved away from zero.
fn stabilise(den: f64) -> f64 {
    if den >= 0.0 {
        den + VSMALL
    } else {
        den - VSMALL
    }
}

/// OpenFOAM's `GAMGSolver::scale`: e ← s e + (r − s A e)/diag(A), s = (r·e)/(Ae·e).
fn scale(op: &Op, e: &mut [f64], ae: &mut [f64], r: &[f64], parts: &mut Partials) {
    let ev: &[f64] = e;
    let [num, den] =
        op.amul_with::<[f64; 2], _>(ev, ae, parts, |c, aec| [r[c] * ev[c], aec * ev[c]]);
    let sf = num / stabilise(den);
    let d = &op.a.rdiag;
    let aev: &[f64] = ae;
    par::map_chunks1::<(), _>(e, parts, |s, ec| {
        for (i, v) in ec.iter_mut().enumerate() {
            let c = s + i;
            *v = sf * *v + (r[c] - sf * aev[c]) * d[c];
        }
    });
}

impl Gamg {
    fn vcycle(&mut self, fine: &Op, x: &mut [f64], b: &[f64]) {
        let agg = self.agg.clone().unwrap();
        let p = &self.params;
        let parts = &mut self.parts;
        let ws = &mut self.ws;
        let nl = self.levels.len();
        let coarsest = nl - 1;
        restrict(&agg.levels[0], &ws.finest_res, &mut ws.src[0], parts);
        for ci in 0..coarsest {
            let n = agg.levels[ci].n_coarse;
            if p.n_pre_sweeps > 0 {
                let op = Op::new(&self.levels[ci].csr);
                let sweeps =
                    (p.n_pre_sweeps + p.pre_sweeps_level_multiplier * ci).min(p.max_pre_sweeps);
                let (corr, src) = (&mut ws.corr[ci], &mut ws.src[ci]);
                corr.fill(0.0);
                self.smoothers[ci + 1].smooth(&op, corr, src, sweeps, parts);
                let acf = &mut ws.scratch1[..n];
                if p.scale_correction && ci + 1 < coarsest {
                    scale(&op, corr, acf, src, parts);
                }
                op.amul(corr, acf, parts);
                let acf: &[f64] = acf;
                par::map_chunks1::<(), _>(src, parts, |s, sc| {
                    for (i, v) in sc.iter_mut().enumerate() {
                        *v -= acf[s + i];
                    }
                });
            }
            let (a, bsrc) = ws.src.split_at_mut(ci + 1);
            restrict(&agg.levels[ci + 1], &a[ci], &mut bsrc[0], parts);
        }
        self.coarsest.solve(
            &self.levels[coarsest].csr,
            &mut ws.corr[coarsest],
            &ws.src[coarsest],
            parts,
        );
        for ci in (0..coarsest).rev() {
            let n = agg.levels[ci].n_coarse;
            let op = Op::new(&self.levels[ci].csr);
            let (lo, hi) = ws.corr.split_at_mut(ci + 1);
            let corr = &mut lo[ci];
            let pre = &mut ws.scratch2[..n];
            if p.n_pre_sweeps > 0 {
                pre.copy_from_slice(corr);
            }
            prolong(&agg.levels[ci + 1], &hi[0], corr, parts);
            let src = &ws.src[ci];
            if p.scale_correction && ci + 1 < coarsest {
                scale(&op, corr, &mut ws.scratch1[..n], src, parts);
            }
            if p.n_pre_sweeps > 0 {
                let pre: &[f64] = pre;
                par::map_chunks1::<(), _>(corr, parts, |s, cc| {
                    for (i, v) in cc.iter_mut().enumerate() {
                        *v += pre[s + i];
                    }
                });
            }
            let sweeps =
                (p.n_post_sweeps + p.post_sweeps_level_multiplier * ci).min(p.max_post_sweeps);
            self.smoothers[ci + 1].smooth(&op, corr, src, sweeps, parts);
        }
        let (l0, c0) = (&agg.levels[0], &ws.corr[0]);
        if p.scale_correction {
            // e = P e₁; x += s e + (r − s A e)/diag(A), fused (the scaled e is not stored)
            prolong(l0, c0, &mut ws.finest_corr, parts);
            let e: &[f64] = &ws.finest_corr;
            let r: &[f64] = &ws.finest_res;
            let [num, den] = fine.amul_with::<[f64; 2], _>(e, &mut ws.apsi, parts, |c, aec| {
                [r[c] * e[c], aec * e[c]]
            });
            let sf = num / stabilise(den);
            let (ae, rd): (&[f64], &[f64]) = (&ws.apsi, &fine.a.rdiag);
            par::map_chunks1::<(), _>(x, parts, |s, xc| {
                for (i, v) in xc.iter_mut().enumerate() {
                    let c = s + i;
                    *v += sf * e[c] + (r[c] - sf * ae[c]) * rd[c];
                }
            });
        } else {
            par::map_chunks1::<(), _>(x, parts, |s, xc| {
                for (i, v) in xc.iter_mut().enumerate() {
                    *v += c0[l0.restrict[s + i] as usize];
                }
            });
        }
        self.smoothers[0].smooth(fine, x, b, p.n_finest_sweeps, parts);
    }
}

impl Gamg {
    /// Kernel timings for benchmarks (minimum over `reps` runs, seconds): the finest-level
    /// product, two finest Gauss-Seidel sweeps, the smoothing of all coarse levels, and one
    /// whole V-cycle. Solves `m` once first (to build the hierarchy).
    #[doc(hidden)]
    pub fn profile(&mut self, m: &LduMatrix, b: &[f64], reps: usize) -> Vec<(&'static str, f64)> {
        use std::time::Instant;
        let mut x = vec![0.0; m.n()];
        self.solve(m, &mut x, b);
        let best = |f: &mut dyn FnMut()| {
            let mut t = f64::INFINITY;
            for _ in 0..reps.max(1) {
                let s = Instant::now();
                f();
                t = t.min(s.elapsed().as_secs_f64());
            }
            t
        };
        let fine = self.loaded.csr.take().unwrap();
        let op = Op {
            a: &fine,
            interfaces: &m.interfaces,
        };
        let mut y = vec![0.0; m.n()];
        let mut out = Vec::new();
        let parts = &mut self.parts;
        out.push(("amul (finest)", best(&mut || op.amul(&x, &mut y, parts))));
        let sm = &mut self.smoothers[0];
        let parts = &mut self.parts;
        out.push((
            "2 smoothing sweeps (finest)",
            best(&mut || sm.smooth(&op, &mut x, b, 2, parts)),
        ));
        let (levels, smoothers, ws, parts) = (
            &self.levels,
            &mut self.smoothers,
            &mut self.ws,
            &mut self.parts,
        );
        let p = &self.params;
        out.push((
            "post-smoothing of all coarse levels",
            best(&mut || {
                for (ci, l) in levels.iter().enumerate() {
                    let sweeps = (p.n_post_sweeps + p.post_sweeps_level_multiplier * ci)
                        .min(p.max_post_sweeps);
                    smoothers[ci + 1].smooth(
                        &Op::new(&l.csr),
                        &mut ws.corr[ci],
                        &ws.src[ci],
                        sweeps,
                        parts,
                    );
                }
            }),
        ));
        let mut t = f64::INFINITY;
        for _ in 0..reps.max(1) {
            let s = Instant::now();
            self.vcycle(&op, &mut x, b);
            t = t.min(s.elapsed().as_secs_f64());
        }
        out.push(("V-cycle", t));
        self.loaded.csr = Some(fine);
        out
    }
}

impl Gamg {
    /// Loads `m`'s values and brings the hierarchy, the coarse matrices, the smoothers and
    /// the coarsest solver up to date (the start of every solve).
    fn prepare(&mut self, m: &LduMatrix) {
        let new_pattern = self.loaded.load(m, &mut self.parts);
        if self.agg.is_none() || !self.params.cache_agglomeration {
            self.build_hierarchy(m, false);
        } else if new_pattern {
            // same cells, new faces (a re-matched interface): keep the cell agglomeration
            // (valid as long as no agglomerate spans the interface: cell regions)
            self.build_hierarchy(m, true);
        }
        self.coarse_matrices(m);
        let a = self.loaded.csr.as_ref().unwrap();
        self.smoothers[0].update(a);
        for (s, l) in self.smoothers[1..].iter_mut().zip(&self.levels) {
            s.update(&l.csr);
        }
        let coarsest_csr = self.levels.last().map(|l| &l.csr).unwrap_or(a);
        self.coarsest.update(coarsest_csr, &mut self.parts);
    }

    /// As a preconditioner (OpenFOAM's `GAMGPreconditioner`): z = M⁻¹ r by `n_vcycles`
    /// V-cycles from z = 0, the finest residual r − A z recomputed between them. `fine` is
    /// the matrix [`Gamg::prepare`] loaded (taken out by [`Gamg::take_matrix`]).
    pub(crate) fn precondition(&mut self, fine: &Op, r: &[f64], z: &mut [f64], n_vcycles: usize) {
        z.fill(0.0);
        self.ws.finest_res.copy_from_slice(r);
        for cycle in 0..n_vcycles.max(1) {
            if self.levels.is_empty() {
                let ws = &mut self.ws;
                self.coarsest
                    .solve(fine.a, &mut ws.finest_corr, &ws.finest_res, &mut self.parts);
                z.copy_from_slice(&ws.finest_corr);
                return;
            }
            self.vcycle(fine, z, r);
            if cycle + 1 < n_vcycles {
                fine.residual_mag(z, r, &mut self.ws.finest_res, &mut self.parts);
            }
        }
    }

    /// Prepares for `m` and lends out its row copy (the preconditioner's owner iterates on
    /// it; give it back with [`Gamg::put_matrix`]).
    pub(crate) fn take_matrix(&mut self, m: &LduMatrix) -> crate::linear::csr::Csr {
        self.prepare(m);
        self.ws.finest_res.resize(m.n(), 0.0);
        self.ws.finest_corr.resize(m.n(), 0.0);
        self.ws.apsi.resize(m.n(), 0.0);
        self.loaded.csr.take().expect("loaded by prepare")
    }

    /// Gives back the row copy lent by [`Gamg::take_matrix`].
    pub(crate) fn put_matrix(&mut self, csr: crate::linear::csr::Csr) {
        self.loaded.csr = Some(csr);
    }
}

impl LinearSolver for Gamg {
    fn prepare_addressing(&mut self, addr: &LduAddressing) {
        self.extend_ahead(addr);
    }

    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "GAMG: x has the wrong length");
        assert_eq!(b.len(), m.n(), "GAMG: b has the wrong length");
        self.prepare(m);
        let a = self.loaded.csr.as_ref().unwrap();
        let conv = self.params.convergence;
        let fine = Op {
            a,
            interfaces: &m.interfaces,
        };
        let parts = &mut self.parts;
        let ws = &mut self.ws;
        fine.amul(x, &mut ws.apsi, parts);
        let norm = fine.norm_factor(x, b, &ws.apsi, parts);
        let apsi: &[f64] = &ws.apsi;
        let s0 = par::map_chunks1::<f64, _>(&mut ws.finest_res, parts, |s, rc| {
            let mut acc = 0.0;
            for (i, v) in rc.iter_mut().enumerate() {
                *v = b[s + i] - apsi[s + i];
                acc += v.abs();
            }
            acc
        });
        let init = s0 / norm;
        let mut out = Outcome {
            initial: init,
            final_: init,
            iterations: 0,
            converged: conv.converged(init, init),
        };
        if conv.min_iter > 0 || !out.converged {
            // the loaded matrix is borrowed by `fine`; the V-cycle needs `self` mutably, so
            // take the row copy out for the duration of the iterations
            let fine_csr = self.loaded.csr.take().unwrap();
            let fine = Op {
                a: &fine_csr,
                interfaces: &m.interfaces,
            };
            loop {
                if self.levels.is_empty() {
                    // too small to agglomerate: the coarsest solver on the matrix itself
                    let ws = &mut self.ws;
                    self.coarsest.solve(
                        &fine_csr,
                        &mut ws.finest_corr,
                        &ws.finest_res,
                        &mut self.parts,
                    );
                    let fc: &[f64] = &ws.finest_corr;
                    par::map_chunks1::<(), _>(x, &mut self.parts, |s, xc| {
                        for (i, v) in xc.iter_mut().enumerate() {
                            *v += fc[s + i];
                        }
                    });
                } else {
                    self.vcycle(&fine, x, b);
                }
                let ws = &mut self.ws;
                out.final_ = fine.residual_mag(x, b, &mut ws.finest_res, &mut self.parts) / norm;
                out.iterations += 1;
                out.converged = conv.converged(out.initial, out.final_);
                if !conv.go_on(out.iterations, out.converged) {
                    break;
                }
            }
            self.loaded.csr = Some(fine_csr);
        }
        out.named("GAMG", &self.field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::*;
    use crate::mesh::Geometry;

    fn params(tol: f64) -> GamgParams {
        GamgParams {
            convergence: Convergence {
                tolerance: tol,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    #[test]
    fn converges_on_poisson_and_convection_diffusion() {
        let (po, _) = poisson_box(14, 12, 10);
        let (cd, _) = convection_diffusion(14, 12, 10, 20.0);
        for m in [&po, &cd] {
            let xr = reference_field(m.n());
            let b = rhs_of(m, &xr);
            for sm in [
                SmootherKind::GaussSeidel,
                SmootherKind::SymGaussSeidel,
                SmootherKind::Dilu,
            ] {
                let mut p = params(1e-10);
                p.smoother = sm;
                let mut g = Gamg::new("p", p);
                let mut x = vec![0.0; m.n()];
                let perf = g.solve(m, &mut x, &b);
                assert!(perf.converged, "{sm:?} {perf}");
                assert!(perf.n_iterations < 60, "{sm:?} {perf}");
                assert!(rel_err(&x, &xr) < 1e-7, "{sm:?}: {}", rel_err(&x, &xr));
                assert!(g.level_sizes().len() > 3);
            }
        }
    }

    #[test]
    fn options_and_face_weights() {
        let mesh = box_mesh(12, 10, 8);
        let g = Geometry::new(&mesh);
        let (m, _) = poisson_box(12, 10, 8);
        let xr = reference_field(m.n());
        let b = rhs_of(&m, &xr);
        let w = Arc::new(face_area_pair_weights(
            &g.face_areas,
            mesh.n_internal_faces(),
        ));
        type Variant<'a> = Box<dyn Fn(&mut GamgParams) + 'a>;
        let variants: Vec<Variant> = vec![
            Box::new(|p| p.face_weights = Some(w.clone())),
            Box::new(|p| p.n_pre_sweeps = 2),
            Box::new(|p| p.merge_levels = 2),
            Box::new(|p| p.direct_solve_coarsest = true),
            Box::new(|p| p.scale_correction = false),
            Box::new(|p| p.smoother = SmootherKind::DicGaussSeidel),
            Box::new(|p| p.cache_agglomeration = false),
        ];
        for (k, v) in variants.iter().enumerate() {
            let mut p = params(1e-10);
            v(&mut p);
            let mut s = Gamg::new("p", p);
            for _ in 0..2 {
                let mut x = vec![0.0; m.n()];
                let perf = s.solve(&m, &mut x, &b);
                assert!(perf.converged, "variant {k}: {perf}");
                assert!(rel_err(&x, &xr) < 1e-7, "variant {k}");
            }
        }
    }

    /// Two boxes of n × n × 2 cells side by side (regions 0 and 1), a Laplacian (OpenFOAM's
    /// signs) with a fixed value on the far side of box 0, coupled through the faces between
    /// them with box 1's cells shifted by `shift` rows: a rotor/stator interface re-matched
    /// at another angle.
    fn shifted_pair(n: usize, shift: usize) -> LduMatrix {
        shifted_pair_as(n, shift, None)
    }

    /// [`shifted_pair`], with the coupling faces appended to `base`, the boxes' own faces (as
    /// a re-stitched mesh's sub-faces are, [`crate::matrix::LduAddressing::with_appended_faces`])
    /// when given, else all faces sorted.
    fn shifted_pair_as(
        n: usize,
        shift: usize,
        base: Option<&crate::matrix::LduAddressing>,
    ) -> LduMatrix {
        let nz = 2;
        let per = n * n * nz;
        let id = |b: usize, i: usize, j: usize, k: usize| b * per + i + n * (j + n * k);
        let mut pairs = vec![];
        for b in 0..2 {
            for k in 0..nz {
                for j in 0..n {
                    for i in 0..n {
                        let c = id(b, i, j, k);
                        if i + 1 < n {
                            pairs.push((c, id(b, i + 1, j, k)));
                        }
                        if j + 1 < n {
                            pairs.push((c, id(b, i, j + 1, k)));
                        }
                        if k + 1 < nz {
                            pairs.push((c, id(b, i, j, k + 1)));
                        }
                    }
                }
            }
        }
        pairs.sort();
        let nb = pairs.len();
        for k in 0..nz {
            for j in 0..n {
                pairs.push((id(0, n - 1, j, k), id(1, 0, (j + shift) % n, k)));
            }
        }
        if base.is_none() {
            pairs.sort();
        }
        let (lower, upper): (Vec<u32>, Vec<u32>) =
            pairs.iter().map(|&(a, b)| (a as u32, b as u32)).unzip();
        let regions: Vec<u32> = (0..2 * per).map(|c| (c >= per) as u32).collect();
        let addr = if let Some(b) = base {
            assert!(b.lower == lower[..nb] && b.upper == upper[..nb]);
            b.with_appended_faces(&lower[nb..], &upper[nb..])
        } else {
            crate::matrix::LduAddressing::new(2 * per, lower, upper)
        }
        .with_regions(Arc::new(regions));
        let mut m = LduMatrix::new(Arc::new(addr));
        for f in 0..pairs.len() {
            m.upper[f] = 1.0;
            m.lower[f] = 1.0;
            m.diag[pairs[f].0] -= 1.0;
            m.diag[pairs[f].1] -= 1.0;
        }
        for k in 0..nz {
            for j in 0..n {
                m.diag[id(0, 0, j, k)] -= 2.0;
            }
        }
        m
    }

    /// The base addressing of [`shifted_pair_as`]: the boxes' own faces (those of the sorted
    /// pairs that do not couple the boxes), to which a re-match appends the coupling faces.
    fn pair_base(n: usize) -> crate::matrix::LduAddressing {
        let m0 = shifted_pair(n, 0);
        let per = n * n * 2;
        let own: Vec<(u32, u32)> = (0..m0.addr.n_faces())
            .map(|f| (m0.addr.lower[f], m0.addr.upper[f]))
            .filter(|&(a, b)| ((a as usize) < per) == ((b as usize) < per))
            .collect();
        let (bl, bu): (Vec<u32>, Vec<u32>) = own.into_iter().unzip();
        crate::matrix::LduAddressing::new(2 * per, bl, bu)
    }

    /// An agglomeration kept across a re-matched interface stays as good as a fresh one:
    /// with cell regions no agglomerate spans the interface, so the one built for the first
    /// matching needs no more V-cycles at another angle than one built there.
    #[test]
    fn kept_agglomeration_across_a_rematched_interface() {
        let n = 24;
        let m0 = shifted_pair(n, 0);
        let m1 = shifted_pair(n, n / 2 + 1);
        let regions = m0.addr.regions.clone().unwrap();
        let solve = |g: &mut Gamg, m: &LduMatrix| {
            let xr = reference_field(m.n());
            let b = rhs_of(m, &xr);
            let mut x = vec![0.0; m.n()];
            let perf = g.solve(m, &mut x, &b);
            assert!(perf.converged, "{perf}");
            assert!(rel_err(&x, &xr) < 1e-6);
            perf.n_iterations
        };
        let mut kept = Gamg::new("p", params(1e-10));
        solve(&mut kept, &m0);
        let agg = kept.agg.clone().unwrap();
        // no coarse cell of any level has members of both regions
        let mut fine_reg = regions.to_vec();
        for l in &agg.levels {
            let mut reg = vec![u32::MAX; l.n_coarse];
            for (c, &cc) in l.restrict.iter().enumerate() {
                let r = &mut reg[cc as usize];
                assert!(
                    *r == u32::MAX || *r == fine_reg[c],
                    "a coarse cell spans both regions"
                );
                *r = fine_reg[c];
            }
            fine_reg = reg;
        }
        assert!(agg.levels.len() > 2);
        let it_kept = solve(&mut kept, &m1);
        let mut fresh = Gamg::new("p", params(1e-10));
        let it_fresh = solve(&mut fresh, &m1);
        assert!(
            it_kept <= it_fresh + 2,
            "kept {it_kept} V-cycles, fresh {it_fresh}"
        );
    }

    /// On a re-stitched addressing (the coupling faces appended to static ones) the kept
    /// hierarchy is extended from its static part, not rebuilt: the same solution, in the
    /// same V-cycles, as rebuilding it on the same faces sorted, re-match after re-match.
    #[test]
    fn extended_hierarchy_solves_as_the_rebuilt_one() {
        let n = 20;
        let mut ext = Gamg::new("p", params(1e-10));
        let mut reb = Gamg::new("p", params(1e-10));
        let base = pair_base(n);
        for (i, shift) in [0, 3, 4, 11, 0].into_iter().enumerate() {
            let (ma, ms) = (
                shifted_pair_as(n, shift, Some(&base)),
                shifted_pair(n, shift),
            );
            assert_eq!(ma.addr.appended_at.unwrap().0, ma.addr.n_faces() - 2 * n);
            let xr = reference_field(ma.n());
            let (ba, bs) = (rhs_of(&ma, &xr), rhs_of(&ms, &xr));
            let (mut xa, mut xs) = (vec![0.0; ma.n()], vec![0.0; ms.n()]);
            let (pa, ps) = (ext.solve(&ma, &mut xa, &ba), reb.solve(&ms, &mut xs, &bs));
            assert!(pa.converged && ps.converged, "{pa} {ps}");
            assert_eq!(pa.n_iterations, ps.n_iterations, "shift {shift}");
            assert!(
                rel_err(&xa, &xs) < 1e-11,
                "shift {shift}: {}",
                rel_err(&xa, &xs)
            );
            // built at the first re-match (the first solve agglomerates), then kept
            assert_eq!(ext.statics.is_some(), i > 0);
            if i > 0 {
                assert_eq!(
                    ext.statics.as_ref().unwrap().base,
                    (base.n_faces(), base.id)
                );
            }
        }
        assert!(ext.statics.is_some() && reb.statics.is_none());
    }

    /// The levels of a re-stitched addressing extended ahead ([`LinearSolver::prepare_addressing`],
    /// as a rotor/stator run does beside the Θ solve) are the ones the next solve on that
    /// addressing uses, and it solves bit for bit as the solver that extends them itself;
    /// levels made for another addressing are not used.
    #[test]
    fn levels_extended_ahead_are_taken_by_the_next_solve() {
        let n = 16;
        let base = pair_base(n);
        let mut ahead = Gamg::new("p", params(1e-10));
        let mut plain = Gamg::new("p", params(1e-10));
        for (i, shift) in [0, 3, 7, 3].into_iter().enumerate() {
            let m = shifted_pair_as(n, shift, Some(&base));
            // (after the first solve, which agglomerates: a wrong addressing's levels first,
            // on the third re-match, to be dropped)
            if i == 2 {
                let other = shifted_pair_as(n, 5, Some(&base));
                ahead.prepare_addressing(&other.addr);
                assert!(ahead.ahead.is_some());
            } else if i > 0 {
                ahead.prepare_addressing(&m.addr);
            }
            let made: Option<Vec<Arc<CsrPattern>>> = ahead
                .ahead
                .as_ref()
                .filter(|(id, _, _)| *id == m.addr.id)
                .map(|(_, _, p)| p.clone());
            assert_eq!(made.is_some(), i == 1 || i == 3, "re-match {i}");
            let xr = reference_field(m.n());
            let b = rhs_of(&m, &xr);
            let (mut xa, mut xp) = (vec![0.0; m.n()], vec![0.0; m.n()]);
            let (pa, pp) = (ahead.solve(&m, &mut xa, &b), plain.solve(&m, &mut xp, &b));
            assert!(pa.converged, "{pa}");
            assert_eq!(pa.n_iterations, pp.n_iterations, "re-match {i}");
            assert_eq!(xa, xp, "re-match {i}: not bit for bit");
            assert!(ahead.ahead.is_none());
            if let Some(p) = made {
                for (lev, pat) in ahead.levels.iter().zip(&p) {
                    assert!(
                        Arc::ptr_eq(&lev.csr.pat, pat),
                        "re-match {i}: not the levels made ahead"
                    );
                }
            }
        }
    }

    #[test]
    fn tiny_matrix_without_levels() {
        let (m, b) = poisson_box(2, 2, 2);
        let mut g = Gamg::new("p", params(1e-12));
        let mut x = vec![0.0; m.n()];
        let perf = g.solve(&m, &mut x, &b);
        assert!(perf.converged, "{perf}");
        assert_eq!(g.level_sizes(), vec![8]);
    }
}
