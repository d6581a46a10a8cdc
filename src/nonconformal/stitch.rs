//! Stitching: the overlaps of each non-conformal patch pair become internal faces
//! ("sub-faces") of a stitched mesh (equations in [`super`]).
//!
//! The stitched mesh has the base mesh's cells, internal faces and patches, plus one internal
//! face per overlap. The base internal faces keep their indices, the sub-faces follow them
//! (sorted by owner, then neighbour), then the boundary faces (shifted by the number of
//! sub-faces): a moving mesh re-stitched every step then rewrites only the rotor's entries,
//! the sub-faces and, when their number changes, the place of the boundary block. Every
//! matrix, smoother and preconditioner treats sub-faces as ordinary internal faces (the
//! solvers' compressed rows are sorted by column, so the faces need not be in
//! upper-triangular order). The interface patches keep their faces (so fields keep their
//! sizes) but with zero area: they take no part in any operator. Sub-faces have no point list
//! (their geometry is computed here, not from points).

use super::overlap::{overlaps_with, Frame, OverlapError, Target};
use crate::mesh::geometry::face_coefficients;
use crate::mesh::{Geometry, PolyMesh, Vec3};
use thiserror::Error;

/// Errors of the stitching layer.
#[derive(Debug, Error)]
pub enum StitchError {
    /// The overlap engine refused a face.
    #[error("interface {interface}: {message}")]
    Overlap {
        /// `rotorPatch/statorPatch`
        interface: String,
        /// the engine's error, with the patch names
        message: String,
        /// the engine's error
        source: OverlapError,
    },
    /// A face of one side overlaps (almost) nothing of the other side.
    #[error("interface {interface}: face {face} of patch '{patch}' (centre {centre:?}) is covered to {covered:.3e} of its area by patch '{other}': the two interface surfaces do not coincide there")]
    Uncovered {
        /// the pair
        interface: String,
        /// the patch
        patch: String,
        /// the other patch
        other: String,
        /// face index within the patch
        face: usize,
        /// its centre
        centre: [f64; 3],
        /// covered fraction
        covered: f64,
    },
}

/// One sub-face of an interface.
#[derive(Debug, Clone, Copy)]
pub struct SubFace {
    /// Index in the stitched mesh.
    pub face: u32,
    /// Base-mesh face on the rotor (first) side.
    pub rotor_face: u32,
    /// Base-mesh face on the stator (second) side.
    pub stator_face: u32,
    /// A_ij / A_i.
    pub w_rotor: f64,
    /// A_ij / A_j.
    pub w_stator: f64,
    /// Whether the rotor-side cell is the sub-face's owner.
    pub rotor_owns: bool,
}

/// Weight-sum report of one interface (for the log).
#[derive(Debug, Clone)]
pub struct InterfaceReport {
    /// `AMI1/AMI2`.
    pub name: String,
    /// Faces on each side.
    pub n_faces: (usize, usize),
    /// Sub-faces.
    pub n_sub: usize,
    /// (min, max) of Σ w on the first (rotor) side, before any normalisation.
    pub rotor_sum: (f64, f64),
    /// (min, max) on the second (stator) side.
    pub stator_sum: (f64, f64),
    /// Whether sums off 1 by more than 1e-9 were renormalised (non-coincident surfaces).
    pub normalised: bool,
}

impl std::fmt::Display for InterfaceReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Interface {}: {} + {} faces, {} sub-faces; weight sums min/max {:.15}/{:.15} and {:.15}/{:.15}{}",
            self.name,
            self.n_faces.0,
            self.n_faces.1,
            self.n_sub,
            self.rotor_sum.0,
            self.rotor_sum.1,
            self.stator_sum.0,
            self.stator_sum.1,
            if self.normalised { " (renormalised: the surfaces do not coincide exactly)" } else { "" }
        )
    }
}

/// A patch pair to stitch: (first = rotor side, second = stator side) and its axis.
#[derive(Debug, Clone)]
pub struct Pair {
    /// Rotor-side patch.
    pub rotor_patch: usize,
    /// Stator-side patch.
    pub stator_patch: usize,
    /// Axis frame of the surface of revolution.
    pub frame: Frame,
}

/// The stitched mesh and the maps between it and the base mesh.
#[derive(Debug, Clone, Default)]
pub struct Stitched {
    /// The mesh the solver works on.
    pub mesh: PolyMesh,
    /// Its geometry (cells as in the base mesh).
    pub geo: Geometry,
    /// Stitched index of every base face.
    pub base_to_stitched: Vec<u32>,
    /// Sub-faces of all interfaces.
    pub subs: Vec<SubFace>,
    /// Per interface.
    pub reports: Vec<InterfaceReport>,
    /// Base faces that are interface faces (zero area in the stitched mesh).
    pub interface_face: Vec<bool>,
    /// The base faces as runs (base start, stitched start, length) that keep their order in
    /// the stitched mesh: the maps between the two copy slices.
    pub runs: Vec<(u32, u32, u32)>,
    /// The interface faces' base indices.
    pub interface_faces: Vec<u32>,
    /// The stator side of each interface, prepared for the overlap engine (static: kept by
    /// every re-stitching of a moving mesh).
    targets: Vec<std::sync::Arc<Target>>,
    /// The base mesh's number of internal faces (the first sub-face's index).
    base_internal: usize,
    /// Each sub-face's rotor and stator face as positions in `interface_faces`.
    sub_nodes: Vec<(u32, u32)>,
}

/// Below this deviation of a weight sum from 1 nothing is renormalised.
const SUM_TOL: f64 = 1e-9;
/// A face covered to less than this fraction is an error.
const MIN_COVER: f64 = 0.5;

/// Map the parameter-plane centroid of an overlap onto the plane of a face.
fn onto_plane(frame: &Frame, r_ref: f64, c: [f64; 2], cyl: bool, fc: &Vec3, s: &Vec3) -> Vec3 {
    let n = s.normalize();
    if cyl {
        let theta = c[0] / r_ref;
        let e = frame.radial(theta);
        let base = frame.origin + frame.axis * c[1];
        let den = n.dot(&e);
        let rho = if den.abs() > 1e-12 {
            n.dot(&(fc - base)) / den
        } else {
            r_ref
        };
        base + e * rho
    } else {
        let p = frame.from_planar(c[0], c[1], 0.0);
        let den = n.dot(&frame.axis);
        let t = if den.abs() > 1e-12 {
            n.dot(&(fc - p)) / den
        } else {
            0.0
        };
        p + frame.axis * t
    }
}

/// Stitch `base` (points at their current positions, geometry `geo` of those positions).
pub fn stitch(base: &PolyMesh, geo: &Geometry, pairs: &[Pair]) -> Result<Stitched, StitchError> {
    stitch_into(base, geo, pairs, &mut Stitched::default(), None)
}

/// What differs between the base mesh's current position and the one an earlier stitched
/// mesh was built from: the points, faces and cells of a rigidly moved rotor (its faces'
/// and cells' vectors differ; weights, delta coefficients and volumes do not).
#[derive(Debug, Clone, Copy)]
pub struct Moved<'a> {
    /// Points that moved.
    pub points: &'a [u32],
    /// Faces whose geometry changed (base numbering).
    pub faces: &'a [u32],
    /// Cells whose centre (or volume) changed.
    pub cells: &'a [u32],
}

/// Move the block `v[from..from + len]` to `v[to..to + len]` and end `v` there.
fn shift_tail<T: Copy + Default>(v: &mut Vec<T>, from: usize, to: usize, len: usize) {
    if to > from {
        v.resize(to + len, T::default());
        v.copy_within(from..from + len, to);
    } else {
        if to < from {
            v.copy_within(from..from + len, to);
        }
        v.truncate(to + len);
    }
}

/// [`stitch`], reusing the arrays of `recycle` (an earlier stitched mesh, or parts of one: an
/// empty mesh or geometry is fine), which is left empty. A moving mesh re-stitched every step
/// then allocates nothing of the mesh's size.
///
/// Face layout: the base internal faces keep their indices, the sub-faces follow them
/// (sorted by owner, then neighbour), then the base boundary faces (shifted by the number of
/// sub-faces). The faces are therefore not in upper-triangular order; the solvers' rows are
/// sorted by column ([`crate::linear::csr::CsrPattern`]), so nothing depends on it.
///
/// With `moved`, `recycle` must come from stitching this same base mesh, at a position that
/// differs from the current one only in the points, faces and cells `moved` lists: then only
/// those entries, the sub-faces and (when their number changed) the boundary block are
/// written, instead of every face.
pub fn stitch_into(
    base: &PolyMesh,
    geo: &Geometry,
    pairs: &[Pair],
    recycle: &mut Stitched,
    moved: Option<&Moved>,
) -> Result<Stitched, StitchError> {
    let nf = base.n_faces();
    let ni = base.n_internal_faces();
    let mut interface_face = vec![false; nf];
    // (owner, neighbour, S, centre, sub)
    struct Raw {
        o: u32,
        n: u32,
        s: Vec3,
        c: Vec3,
        sub: SubFace,
    }
    let mut raw: Vec<Raw> = Vec::with_capacity(recycle.subs.len() + 16);
    let mut reports = Vec::new();
    // the stators do not move: their prepared sides are kept from the recycled mesh
    let kept = if moved.is_some() && recycle.targets.len() == pairs.len() {
        std::mem::take(&mut recycle.targets)
    } else {
        Vec::new()
    };
    let mut targets = Vec::with_capacity(pairs.len());
    for (pk, pair) in pairs.iter().enumerate() {
        let (rp, sp) = (
            &base.patches[pair.rotor_patch],
            &base.patches[pair.stator_patch],
        );
        let name = format!("{}/{}", rp.name, sp.name);
        for f in rp.range().chain(sp.range()) {
            interface_face[f] = true;
        }
        let polys = |p: &crate::mesh::Patch| -> Vec<Vec<Vec3>> {
            p.range()
                .map(|f| {
                    base.face(f)
                        .iter()
                        .map(|&q| base.points[q as usize])
                        .collect()
                })
                .collect()
        };
        let engine_error = |e: OverlapError| StitchError::Overlap {
            interface: name.clone(),
            message: e
                .to_string()
                .replacen("source face", &format!("patch '{}', face", rp.name), 1)
                .replacen("target face", &format!("patch '{}', face", sp.name), 1),
            source: e,
        };
        let target = match kept.get(pk) {
            Some(t) if t.len() == sp.size => t.clone(),
            _ => std::sync::Arc::new(Target::new(&pair.frame, &polys(sp)).map_err(engine_error)?),
        };
        let rpoly = polys(rp);
        let ov = overlaps_with(&pair.frame, &rpoly, &target).map_err(engine_error)?;
        targets.push(target);
        let rs = ov.source_range();
        let ss = ov.target_range();
        for (side, sums, patch, other) in [(0, &ov.source_sum, rp, sp), (1, &ov.target_sum, sp, rp)]
        {
            if let Some((k, &s)) = sums.iter().enumerate().find(|(_, &s)| s < MIN_COVER) {
                let _ = side;
                let c = geo.face_centres[patch.start + k];
                return Err(StitchError::Uncovered {
                    interface: name,
                    patch: patch.name.clone(),
                    other: other.name.clone(),
                    face: k,
                    centre: [c.x, c.y, c.z],
                    covered: s,
                });
            }
        }
        let normalise = (rs.0 - 1.0).abs() > SUM_TOL
            || (rs.1 - 1.0).abs() > SUM_TOL
            || (ss.0 - 1.0).abs() > SUM_TOL
            || (ss.1 - 1.0).abs() > SUM_TOL;
        reports.push(InterfaceReport {
            name,
            n_faces: (rp.size, sp.size),
            n_sub: ov.pairs.len(),
            rotor_sum: rs,
            stator_sum: ss,
            normalised: normalise,
        });
        for o in &ov.pairs {
            let fi = rp.start + o.source as usize;
            let fj = sp.start + o.target as usize;
            let mut wr = o.area / ov.source_area[o.source as usize];
            let mut ws = o.area / ov.target_area[o.target as usize];
            if normalise {
                wr /= ov.source_sum[o.source as usize];
                ws /= ov.target_sum[o.target as usize];
            }
            let (si, sj) = (geo.face_areas[fi], geo.face_areas[fj]);
            let s = 0.5 * (wr * si - ws * sj);
            let cyl = {
                let m = si.norm();
                (si.dot(&pair.frame.axis) / m).abs() < 0.2
            };
            let ci = onto_plane(
                &pair.frame,
                ov.r_ref,
                o.centroid,
                cyl,
                &geo.face_centres[fi],
                &si,
            );
            let cj = onto_plane(
                &pair.frame,
                ov.r_ref,
                o.centroid,
                cyl,
                &geo.face_centres[fj],
                &sj,
            );
            let (cr, cs) = (base.owner[fi], base.owner[fj]);
            let rotor_owns = cr < cs;
            raw.push(Raw {
                o: cr.min(cs),
                n: cr.max(cs),
                s: if rotor_owns { s } else { -s },
                c: 0.5 * (ci + cj),
                sub: SubFace {
                    face: 0,
                    rotor_face: fi as u32,
                    stator_face: fj as u32,
                    w_rotor: wr,
                    w_stator: ws,
                    rotor_owns,
                },
            });
        }
    }
    raw.sort_by_key(|a| (a.o, a.n));
    let ns = raw.len();
    let nb = nf - ni;
    let nif = ni + ns;
    let snf = nf + ns;
    let Stitched {
        mut mesh,
        geo: mut g,
        mut base_to_stitched,
        mut subs,
        ..
    } = std::mem::take(recycle);
    // the recycled mesh and geometry keep the base faces where they are; each may come from
    // a step with another number of sub-faces (its boundary block then moves)
    let mesh_ns = (moved.is_some()
        && mesh.n_cells == base.n_cells
        && mesh.points.len() == base.points.len()
        && mesh.face_points.len() == base.face_points.len()
        && mesh.owner.len() >= nf
        && mesh.neighbour.len() >= ni
        && mesh.owner.len() - nf == mesh.neighbour.len() - ni
        && mesh.face_offsets.len() == mesh.owner.len() + 1)
        .then(|| mesh.owner.len() - nf);
    let gl = g.face_areas.len();
    let geo_ns = (moved.is_some()
        && gl >= nf
        && g.cell_centres.len() == base.n_cells
        && g.cell_volumes.len() == base.n_cells
        && [
            g.face_centres.len(),
            g.weights.len(),
            g.delta_coeffs.len(),
            g.non_orth_delta_coeffs.len(),
            g.non_orth_correction.len(),
        ]
        .iter()
        .all(|&l| l == gl))
    .then(|| gl - nf);
    match (mesh_ns, moved) {
        (Some(m), Some(mv)) => {
            for &p in mv.points {
                mesh.points[p as usize] = base.points[p as usize];
            }
            shift_tail(&mut mesh.owner, ni + m, nif, nb);
            shift_tail(&mut mesh.face_offsets, ni + m, nif, nb + 1);
            mesh.neighbour.truncate(ni);
        }
        _ => {
            mesh.points.clone_from(&base.points);
            mesh.face_points.clone_from(&base.face_points);
            mesh.owner.clear();
            mesh.owner.extend_from_slice(&base.owner[..ni]);
            mesh.owner.resize(nif, 0);
            mesh.owner.extend_from_slice(&base.owner[ni..]);
            mesh.neighbour.clone_from(&base.neighbour);
            mesh.face_offsets.clear();
            mesh.face_offsets
                .extend_from_slice(&base.face_offsets[..=ni]);
            mesh.face_offsets.resize(nif, 0);
            mesh.face_offsets
                .extend_from_slice(&base.face_offsets[ni..]);
        }
    }
    // the sub-faces: no points, each from its two cells
    let p_ni = base.face_offsets[ni];
    mesh.face_offsets[ni..=nif]
        .iter_mut()
        .for_each(|o| *o = p_ni);
    mesh.neighbour.resize(nif, 0);
    for (k, r) in raw.iter().enumerate() {
        mesh.owner[ni + k] = r.o;
        mesh.neighbour[ni + k] = r.n;
    }
    // patches and zones: the recycled mesh's are the base's (patch starts and face-zone
    // labels shifted by its number of sub-faces)
    let zones_kept =
        mesh_ns.is_some() && moved.is_some() && mesh.patches.len() == base.patches.len();
    mesh.n_cells = base.n_cells;
    if !zones_kept {
        mesh.patches.clone_from(&base.patches);
        mesh.cell_zones.clone_from(&base.cell_zones);
        mesh.point_zones.clone_from(&base.point_zones);
    }
    for (p, b) in mesh.patches.iter_mut().zip(&base.patches) {
        p.start = b.start + ns;
    }
    if !zones_kept || mesh_ns != Some(ns) {
        mesh.face_zones = base
            .face_zones
            .iter()
            .map(|z| {
                let mut z = z.clone();
                for l in &mut z.labels {
                    if *l as usize >= ni {
                        *l += ns as u32;
                    }
                }
                z
            })
            .collect();
    }
    match (geo_ns, moved) {
        (Some(m), Some(mv)) => {
            let (from, to) = (ni + m, nif);
            shift_tail(&mut g.face_centres, from, to, nb);
            shift_tail(&mut g.face_areas, from, to, nb);
            shift_tail(&mut g.weights, from, to, nb);
            shift_tail(&mut g.delta_coeffs, from, to, nb);
            shift_tail(&mut g.non_orth_delta_coeffs, from, to, nb);
            shift_tail(&mut g.non_orth_correction, from, to, nb);
            // a rigid motion changes the vectors only (weights, delta coefficients and
            // volumes stay)
            for &f in mv.faces {
                let f = f as usize;
                let s = if f < ni { f } else { f + ns };
                g.face_centres[s] = geo.face_centres[f];
                g.face_areas[s] = geo.face_areas[f];
                g.non_orth_correction[s] = geo.non_orth_correction[f];
            }
            for &c in mv.cells {
                g.cell_centres[c as usize] = geo.cell_centres[c as usize];
            }
        }
        _ => {
            fn spread<T: Copy + Default>(v: &mut Vec<T>, b: &[T], ni: usize, ns: usize) {
                v.clear();
                v.extend_from_slice(&b[..ni]);
                v.resize(ni + ns, T::default());
                v.extend_from_slice(&b[ni..]);
            }
            spread(&mut g.face_centres, &geo.face_centres, ni, ns);
            spread(&mut g.face_areas, &geo.face_areas, ni, ns);
            spread(&mut g.weights, &geo.weights, ni, ns);
            spread(&mut g.delta_coeffs, &geo.delta_coeffs, ni, ns);
            spread(
                &mut g.non_orth_delta_coeffs,
                &geo.non_orth_delta_coeffs,
                ni,
                ns,
            );
            spread(&mut g.non_orth_correction, &geo.non_orth_correction, ni, ns);
            g.cell_centres.clone_from(&geo.cell_centres);
            g.cell_volumes.clone_from(&geo.cell_volumes);
        }
    }
    debug_assert_eq!(g.face_areas.len(), snf);
    debug_assert_eq!(mesh.owner.len(), snf);
    if base_to_stitched.len() != nf || (nb > 0 && base_to_stitched[ni] as usize != nif) {
        base_to_stitched.clear();
        base_to_stitched.extend(0..ni as u32);
        base_to_stitched.extend(nif as u32..snf as u32);
    }
    subs.clear();
    for (k, r) in raw.iter().enumerate() {
        let at = ni + k;
        let mut sub = r.sub;
        sub.face = at as u32;
        subs.push(sub);
        let (w, dc, nodc, kv) = face_coefficients(
            &r.s,
            &r.c,
            &geo.cell_centres[r.o as usize],
            Some(&geo.cell_centres[r.n as usize]),
        );
        g.face_centres[at] = r.c;
        g.face_areas[at] = r.s;
        g.weights[at] = w;
        g.delta_coeffs[at] = dc;
        g.non_orth_delta_coeffs[at] = nodc;
        g.non_orth_correction[at] = kv;
    }
    let mut map_runs: Vec<(u32, u32, u32)> = Vec::with_capacity(2);
    if ni > 0 {
        map_runs.push((0, 0, ni as u32));
    }
    if nb > 0 {
        map_runs.push((ni as u32, nif as u32, nb as u32));
    }
    // interface faces take no part: zero area, no correction
    for f in (ni..nf).filter(|&f| interface_face[f]) {
        let k = f + ns;
        g.face_areas[k] = Vec3::zeros();
        g.weights[k] = 1.0;
        g.non_orth_correction[k] = Vec3::zeros();
    }
    // the stitched mesh's cell-to-face table is built when something asks for it
    g.clear_cell_faces();
    g.partner_cell.clear();
    g.partner_cell.resize(snf, u32::MAX);
    // closure defects of the cells next to an interface, Σ_f ±S_f over the stitched faces in
    // the stitched mesh's cell-face order (owned ascending: base internal faces, sub-faces,
    // boundary faces; then neighboured ascending), from the base mesh's table
    let mut touch: Vec<(u32, bool, u32)> = Vec::with_capacity(2 * ns);
    for (k, r) in raw.iter().enumerate() {
        touch.push((r.o, false, k as u32));
        touch.push((r.n, true, k as u32));
    }
    touch.sort_unstable();
    let base_cf = geo.cell_faces(base);
    let mut closure = std::mem::take(&mut g.closure);
    closure.clear();
    let mut i = 0;
    while i < touch.len() {
        let c = touch[i].0;
        let mut j = i;
        while j < touch.len() && touch[j].0 == c {
            j += 1;
        }
        let own_subs = touch[i..j].iter().filter(|t| !t.1).map(|t| t.2 as usize);
        let nbr_subs = touch[i..j].iter().filter(|t| t.1).map(|t| t.2 as usize);
        let fs = base_cf.of(c as usize);
        let (owned, nbrd) = fs.split_at(base_cf.n_owned[c as usize] as usize);
        let split = owned.partition_point(|&f| (f as usize) < ni);
        let mut e = Vec3::zeros();
        for &f in &owned[..split] {
            e += g.face_areas[f as usize];
        }
        for k in own_subs {
            e += g.face_areas[ni + k];
        }
        for &f in &owned[split..] {
            e += g.face_areas[f as usize + ns];
        }
        for &f in nbrd {
            e -= g.face_areas[f as usize];
        }
        for k in nbr_subs {
            e -= g.face_areas[ni + k];
        }
        closure.push((c, e));
        i = j;
    }
    g.closure = closure;
    let interface_faces: Vec<u32> = (0..nf as u32)
        .filter(|&f| interface_face[f as usize])
        .collect();
    let node = |f: u32| interface_faces.binary_search(&f).unwrap_or(0) as u32;
    let sub_nodes: Vec<(u32, u32)> = subs
        .iter()
        .map(|sf| (node(sf.rotor_face), node(sf.stator_face)))
        .collect();
    Ok(Stitched {
        mesh,
        geo: g,
        base_to_stitched,
        subs,
        reports,
        interface_faces,
        interface_face,
        runs: map_runs,
        targets,
        base_internal: ni,
        sub_nodes,
    })
}

impl Stitched {
    /// Number of stitched faces (also while `mesh` is lent out).
    pub fn n_faces(&self) -> usize {
        self.base_to_stitched.len() + self.subs.len()
    }

    /// Copy the base faces' values `base` to their stitched faces in `out` (sized
    /// [`Stitched::n_faces`]); sub-faces are left as they are.
    pub fn copy_base_faces<T: Copy>(&self, base: &[T], out: &mut [T]) {
        for &(b, st, n) in &self.runs {
            let (b, st, n) = (b as usize, st as usize, n as usize);
            out[st..st + n].copy_from_slice(&base[b..b + n]);
        }
    }

    /// `out` sized to the stitched faces, the base faces' values from `phi_base` and 0 on
    /// the interface faces; the sub-faces' entries are left for the caller to write.
    fn base_part(&self, phi_base: &[f64], out: &mut Vec<f64>) {
        out.resize(self.n_faces(), 0.0);
        self.copy_base_faces(phi_base, out);
        for &f in &self.interface_faces {
            out[self.base_to_stitched[f as usize] as usize] = 0.0;
        }
    }

    /// Fluxes of the stitched faces from fluxes of the base faces: sub-face flux (owner to
    /// neighbour) ½ (w_r φ_i − w_s φ_j), each φ out of its own cell.
    pub fn flux_from_base(&self, phi_base: &[f64], out: &mut Vec<f64>) {
        self.base_part(phi_base, out);
        self.sub_face_fluxes(|i| phi_base[self.interface_faces[i] as usize], out);
    }

    /// The sub-faces' fluxes ½ (w_r φ_i − w_s φ_j) from the interface faces' (`value` of a
    /// position in [`Stitched::interface_faces`]).
    fn sub_face_fluxes(&self, value: impl Fn(usize) -> f64, out: &mut [f64]) {
        for (sf, &(i, j)) in self.subs.iter().zip(&self.sub_nodes) {
            let x = 0.5 * (sf.w_rotor * value(i as usize) - sf.w_stator * value(j as usize));
            out[sf.face as usize] = if sf.rotor_owns { x } else { -x };
        }
    }

    /// As [`Stitched::flux_from_base`], then corrected so that every interface face keeps
    /// its flux: Σ_j φ_ij = φ_i on the rotor side and Σ_i φ_ij = −φ_j on the stator side
    /// (each cell's net flux is what it was before the re-matching). Minimum-norm
    /// correction φ_ij = g_ij + a_ij (λ_i + μ_j) (a_ij the overlap area fraction), the
    /// multipliers from the interface graph's (signless) Laplacian
    /// ([`solve_overlap_graph`]); solvable because the old fluxes balance: Σ_i φ_i = −Σ_j φ_j.
    pub fn flux_from_base_conservative(&self, phi_base: &[f64], out: &mut Vec<f64>) {
        self.flux_from_base(phi_base, out);
        self.conserve(|i| phi_base[self.interface_faces[i] as usize], out);
    }

    /// The conservative correction of the sub-faces' fluxes in `out` (see
    /// [`Stitched::flux_from_base_conservative`]), the interface faces' fluxes by `value` (of
    /// a position in [`Stitched::interface_faces`]).
    fn conserve(&self, value: impl Fn(usize) -> f64, out: &mut [f64]) {
        if self.subs.is_empty() {
            return;
        }
        let n = self.interface_faces.len();
        let pairs: Vec<(usize, usize, f64)> = self
            .subs
            .iter()
            .zip(&self.sub_nodes)
            .map(|(sf, &(i, j))| (i as usize, j as usize, 0.5 * (sf.w_rotor + sf.w_stator)))
            .collect();
        let g: Vec<f64> = self
            .subs
            .iter()
            .map(|sf| {
                let x = out[sf.face as usize];
                if sf.rotor_owns {
                    x
                } else {
                    -x
                }
            })
            .collect();
        // residuals of the marginals
        let mut r = vec![0.0; n];
        for &(i, j) in &self.sub_nodes {
            r[i as usize] = value(i as usize);
            r[j as usize] = -value(j as usize);
        }
        for (k, &(i, j, _)) in pairs.iter().enumerate() {
            r[i] -= g[k];
            r[j] -= g[k];
        }
        let scale = r.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if scale == 0.0 {
            return;
        }
        // z: +1 on the rotor faces, −1 on the stator faces (a node no sub-face touches: 0)
        let mut z = vec![0.0; n];
        for &(i, j) in &self.sub_nodes {
            z[i as usize] = 1.0;
            z[j as usize] = -1.0;
        }
        let (x, _) = solve_overlap_graph(n, &pairs, &z, &r);
        for (k, sf) in self.subs.iter().enumerate() {
            let (i, j, a) = pairs[k];
            let v = g[k] + a * (x[i] + x[j]);
            out[sf.face as usize] = if sf.rotor_owns { v } else { -v };
        }
    }

    /// The interface faces' values of a stitched face field (`value` of a stitched face):
    /// each the sum of its sub-faces', out of its own cell, as [`Stitched::flux_to_base`]
    /// gives them; in the order of [`Stitched::interface_faces`]. What
    /// [`Stitched::carry_in_place`] rebuilds the next stitching's sub-faces from.
    pub fn interface_values(&self, value: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut out = vec![0.0; self.interface_faces.len()];
        for (sf, &(i, j)) in self.subs.iter().zip(&self.sub_nodes) {
            let x = value(sf.face as usize);
            let r2s = if sf.rotor_owns { x } else { -x };
            out[i as usize] += r2s;
            out[j as usize] -= r2s;
        }
        out
    }

    /// Carry a face field of the previous stitching (with `prev_subs` sub-faces) over to this
    /// one in place: what [`Stitched::flux_to_base`] on the previous stitching and then
    /// [`Stitched::flux_from_base`] (`conservative`: [`Stitched::flux_from_base_conservative`])
    /// give, without copying the base faces: they keep their values (the boundary block moves
    /// when the number of sub-faces changed), the interface faces get 0, and the sub-faces
    /// are rebuilt from `iface` ([`Stitched::interface_values`] of the previous stitching).
    pub fn carry_in_place(
        &self,
        prev_subs: usize,
        iface: &[f64],
        phi: &mut Vec<f64>,
        conservative: bool,
    ) {
        let ni = self.base_internal;
        let nb = self.base_to_stitched.len() - ni;
        let ns = self.subs.len();
        assert_eq!(
            phi.len(),
            ni + prev_subs + nb,
            "a face field of the previous stitching"
        );
        shift_tail(phi, ni + prev_subs, ni + ns, nb);
        for &f in &self.interface_faces {
            phi[self.base_to_stitched[f as usize] as usize] = 0.0;
        }
        let value = |i: usize| iface[i];
        self.sub_face_fluxes(value, phi);
        if conservative {
            self.conserve(value, phi);
        }
    }

    /// Mesh fluxes of the stitched faces from the base faces' swept-volume fluxes: a
    /// sub-face takes w_r of its rotor face's (the stator side does not move), so each rotor
    /// cell's mesh fluxes still sum to its volume change.
    pub fn mesh_flux_from_base(&self, phi_base: &[f64], out: &mut Vec<f64>) {
        self.base_part(phi_base, out);
        for sf in &self.subs {
            let x = sf.w_rotor * phi_base[sf.rotor_face as usize];
            out[sf.face as usize] = if sf.rotor_owns { x } else { -x };
        }
    }

    /// Base-face fluxes from stitched ones: an interface face gets the sum of its sub-faces'
    /// fluxes, out of its own cell.
    pub fn flux_to_base(&self, phi: &[f64], out: &mut Vec<f64>) {
        // the runs cover every base face
        out.resize(self.base_to_stitched.len(), 0.0);
        for &(b, st, n) in &self.runs {
            let (b, st, n) = (b as usize, st as usize, n as usize);
            out[b..b + n].copy_from_slice(&phi[st..st + n]);
        }
        for &f in &self.interface_faces {
            out[f as usize] = 0.0;
        }
        for sf in &self.subs {
            let x = phi[sf.face as usize];
            let r2s = if sf.rotor_owns { x } else { -x };
            out[sf.rotor_face as usize] += r2s;
            out[sf.stator_face as usize] -= r2s;
        }
    }
}

/// Solve the conservative re-matching's multipliers: Σ_{edges (i,j,a) at k} a (x_i + x_j) =
/// r_k on the overlap graph (nodes the interface faces, one edge per sub-face).
///
/// The matrix is the graph's signless Laplacian; with s_k = z_k (+1 on the rotor faces, −1
/// on the stator faces; the graph is bipartite) y = S x solves the ordinary weighted
/// Laplacian system L y = S r, singular along the constants (x along z: λ_i + μ_j = 0 on
/// every edge, which changes no flux). In exact arithmetic r ⟂ z; in floating point r keeps a
/// round-off component along z, so r is projected onto z⊥ and one node of every connected
/// component is held at 0 (grounded): the rest is symmetric positive definite. (A CG on the
/// singular system without both, once the rest had converged, divided by ever smaller pᵀAp
/// and let x grow until the corrected fluxes were garbage: seen on the V1 drum, one cell's
/// net flux off by 400 1/s.)
///
/// Solved by conjugate gradients preconditioned by the diagonal incomplete Cholesky
/// factorisation, in an order that eliminates the trees hanging off the graph leaves first,
/// then the rest breadth-first from the grounded nodes. The overlaps of a 2-D interface form
/// a ring (a path for an open arc) with such trees: every elimination then removes a leaf or
/// an end of the remaining path, nothing fills in, the factorisation is exact and one
/// iteration converges. On a 3-D interface it is a preconditioner. Stops at
/// ‖r‖ ≤ 1e-14 ‖r₀‖.
fn solve_overlap_graph(
    n: usize,
    pairs: &[(usize, usize, f64)],
    z: &[f64],
    r: &[f64],
) -> (Vec<f64>, usize) {
    // adjacency (CSR) with the Laplacian's off-diagonal −a, diagonal Σ a
    let mut off = vec![0usize; n + 1];
    for &(i, j, _) in pairs {
        off[i + 1] += 1;
        off[j + 1] += 1;
    }
    for k in 0..n {
        off[k + 1] += off[k];
    }
    let mut fill = off[..n].to_vec();
    let mut adj = vec![(0usize, 0.0f64); off[n]];
    let mut diag = vec![0.0; n];
    for &(i, j, a) in pairs {
        adj[fill[i]] = (j, a);
        fill[i] += 1;
        adj[fill[j]] = (i, a);
        fill[j] += 1;
        diag[i] += a;
        diag[j] += a;
    }
    // elimination order: first the trees hanging off the graph, leaves first (rotor faces
    // inside one stator face, and so on), then what is left breadth-first from its first
    // node, which is grounded (one per component)
    let mut pos = vec![usize::MAX; n];
    let mut order: Vec<usize> = Vec::with_capacity(n);
    let mut grounded = vec![false; n];
    let mut deg: Vec<usize> = (0..n).map(|k| off[k + 1] - off[k]).collect();
    let mut leaves: Vec<usize> = (0..n).filter(|&k| deg[k] == 1).collect();
    while let Some(k) = leaves.pop() {
        if pos[k] != usize::MAX || deg[k] != 1 {
            continue;
        }
        pos[k] = order.len();
        order.push(k);
        for &(v, _) in &adj[off[k]..off[k + 1]] {
            if pos[v] == usize::MAX {
                deg[v] -= 1;
                if deg[v] == 1 {
                    leaves.push(v);
                }
            }
        }
    }
    for s in 0..n {
        if pos[s] != usize::MAX {
            continue;
        }
        grounded[s] = true;
        pos[s] = order.len();
        order.push(s);
        let mut head = order.len() - 1;
        while head < order.len() {
            let u = order[head];
            head += 1;
            for &(v, _) in &adj[off[u]..off[u + 1]] {
                if pos[v] == usize::MAX {
                    pos[v] = order.len();
                    order.push(v);
                }
            }
        }
    }
    let free = |k: usize| !grounded[k] && diag[k] > 0.0;
    // the right-hand side S r, projected onto the constants' complement
    let zz: f64 = z.iter().map(|v| v * v).sum();
    let c = if zz > 0.0 {
        r.iter().zip(z).map(|(a, b)| a * b).sum::<f64>() / zz
    } else {
        0.0
    };
    let b: Vec<f64> = (0..n)
        .map(|k| {
            if free(k) {
                z[k] * (r[k] - c * z[k])
            } else {
                0.0
            }
        })
        .collect();
    // DIC: rD_k = d_k − Σ_{earlier neighbours j} a_kj² / rD_j, then its reciprocal
    let mut rd = diag.clone();
    for &k in &order {
        if !free(k) {
            continue;
        }
        for &(j, a) in &adj[off[k]..off[k + 1]] {
            if pos[j] < pos[k] && free(j) {
                rd[k] -= a * a / rd[j];
            }
        }
    }
    for k in 0..n {
        rd[k] = if free(k) { 1.0 / rd[k] } else { 0.0 };
    }
    // A y on the free nodes (L: diagonal d, off-diagonal −a)
    let apply = |y: &[f64], out: &mut [f64]| {
        for k in 0..n {
            out[k] = if free(k) {
                let mut s = diag[k] * y[k];
                for &(j, a) in &adj[off[k]..off[k + 1]] {
                    s -= a * y[j];
                }
                s
            } else {
                0.0
            };
        }
    };
    // w = M⁻¹ v: forward (D̃ + L) u = v, backward (D̃ + Lᵀ) w = D̃ u (D̃ = 1/rd)
    let precondition = |v: &[f64], w: &mut [f64]| {
        for &k in &order {
            if !free(k) {
                w[k] = 0.0;
                continue;
            }
            let mut s = v[k];
            for &(j, a) in &adj[off[k]..off[k + 1]] {
                if pos[j] < pos[k] {
                    s += a * w[j];
                }
            }
            w[k] = s * rd[k];
        }
        for &k in order.iter().rev() {
            if !free(k) {
                continue;
            }
            let mut s = 0.0;
            for &(j, a) in &adj[off[k]..off[k + 1]] {
                if pos[j] > pos[k] {
                    s += a * w[j];
                }
            }
            w[k] += s * rd[k];
        }
    };
    let mut y = vec![0.0; n];
    let mut res = b;
    let r0: f64 = res.iter().map(|v| v * v).sum();
    let tol = (1e-28 * r0).max(1e-300);
    let mut w = vec![0.0; n];
    precondition(&res, &mut w);
    let mut p = w.clone();
    let mut rw: f64 = res.iter().zip(&w).map(|(a, b)| a * b).sum();
    let mut ap = vec![0.0; n];
    let mut rr = r0;
    let mut iterations = 0;
    for _ in 0..4 * n + 100 {
        if rr <= tol {
            break;
        }
        iterations += 1;
        apply(&p, &mut ap);
        let pap: f64 = p.iter().zip(&ap).map(|(a, b)| a * b).sum();
        if pap <= 0.0 {
            break;
        }
        let alpha = rw / pap;
        for k in 0..n {
            y[k] += alpha * p[k];
            res[k] -= alpha * ap[k];
        }
        rr = res.iter().map(|v| v * v).sum();
        precondition(&res, &mut w);
        let rw_new: f64 = res.iter().zip(&w).map(|(a, b)| a * b).sum();
        let beta = rw_new / rw;
        rw = rw_new;
        for k in 0..n {
            p[k] = w[k] + beta * p[k];
        }
    }
    // back to the signless unknowns
    ((0..n).map(|k| z[k] * y[k]).collect(), iterations)
}

/// The non-conformal patch pairs of a mesh: patches of type `cyclicAMI` with a
/// `neighbourPatch`, each pair once, as (first, second) in patch order.
pub fn interface_patches(mesh: &PolyMesh) -> Vec<(usize, usize)> {
    let mut out = vec![];
    for (i, p) in mesh.patches.iter().enumerate() {
        if p.patch_type != "cyclicAMI" {
            continue;
        }
        if let Some(j) = p
            .extra
            .word("neighbourPatch")
            .and_then(|n| mesh.patch_index(&n))
        {
            if i < j {
                out.push((i, j));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meshgen::annulus::{annulus_mesh, AnnulusParams};

    fn pair_of(m: &PolyMesh) -> Vec<Pair> {
        let (a, b) = interface_patches(m)[0];
        // the rotor ring is inside: its interface faces are the nearer to the axis
        let g = Geometry::new(m);
        let r = |p: usize| g.face_centres[m.patches[p].start].xy().norm();
        let (rot, sta) = if r(a) <= r(b) { (a, b) } else { (b, a) };
        vec![Pair {
            rotor_patch: rot,
            stator_patch: sta,
            frame: Frame::new(Vec3::zeros(), Vec3::z()).unwrap(),
        }]
    }

    /// The base internal faces keep their indices, the sub-faces follow them (sorted by
    /// owner, then neighbour), then the boundary faces; the same faces whether the base's
    /// internal faces come sorted or not.
    #[test]
    fn sub_faces_follow_the_base_internal_faces() {
        let m = annulus_mesh(&AnnulusParams {
            n_rotor_t: 16,
            n_stator_t: 11,
            stator_phase: 0.3,
            ..Default::default()
        })
        .unwrap();
        let g = Geometry::new(&m);
        let pairs = pair_of(&m);
        let s = stitch(&m, &g, &pairs).unwrap();
        let ni = s.mesh.n_internal_faces();
        let nib = m.n_internal_faces();
        let ns = s.subs.len();
        assert_eq!(ni, nib + ns);
        assert!(ns >= 16 + 11 - 1, "{ns} sub-faces");
        let key = |f: usize| (s.mesh.owner[f], s.mesh.neighbour[f]);
        assert!(
            (nib + 1..ni).all(|f| key(f - 1) < key(f)),
            "sub-faces sorted"
        );
        assert!((0..ns).all(|k| s.subs[k].face as usize == nib + k));
        assert!((0..ni).all(|f| s.mesh.owner[f] < s.mesh.neighbour[f]));
        for (f, &k) in s.base_to_stitched.iter().enumerate() {
            let k = k as usize;
            assert_eq!(k, if f < nib { f } else { f + ns });
            assert_eq!(s.mesh.owner[k], m.owner[f]);
            assert_eq!(s.mesh.face(k), m.face(f));
            if !s.interface_face[f] {
                assert_eq!(s.geo.face_areas[k], g.face_areas[f]);
                assert_eq!(s.geo.non_orth_correction[k], g.non_orth_correction[f]);
            } else {
                assert_eq!(s.geo.face_areas[k], Vec3::zeros());
            }
        }
        for (p, q) in s.mesh.patches.iter().zip(&m.patches) {
            assert_eq!(p.start, q.start + ns);
        }
        // the closure defects, as the stitched mesh's own cell-face table sums them
        let cf = s.geo.cell_faces(&s.mesh);
        assert!(!s.geo.closure.is_empty());
        for &(c, e) in &s.geo.closure {
            let no = cf.n_owned[c as usize] as usize;
            let mut x = Vec3::zeros();
            for (k, &f) in cf.of(c as usize).iter().enumerate() {
                if k < no {
                    x += s.geo.face_areas[f as usize];
                } else {
                    x -= s.geo.face_areas[f as usize];
                }
            }
            assert_eq!(x, e, "cell {c}");
        }
        for sf in &s.subs {
            assert!(s.mesh.face(sf.face as usize).is_empty());
        }
        // the runs cover every base face once, as base_to_stitched maps it, and the flux
        // maps round-trip on the base faces that are not interface faces
        for st in [&s] {
            let mut seen = vec![0u8; m.n_faces()];
            for &(b, t, n) in &st.runs {
                for i in 0..n {
                    seen[(b + i) as usize] += 1;
                    assert_eq!(st.base_to_stitched[(b + i) as usize], t + i);
                }
            }
            assert!(seen.iter().all(|&k| k == 1));
            let phi: Vec<f64> = (0..m.n_faces()).map(|f| 1.0 + f as f64).collect();
            let (mut a, mut b) = (vec![], vec![]);
            st.flux_from_base(&phi, &mut a);
            assert_eq!(a.len(), st.mesh.n_faces());
            st.flux_to_base(&a, &mut b);
            for f in 0..m.n_faces() {
                if !st.interface_face[f] {
                    assert_eq!(b[f], phi[f]);
                    assert_eq!(a[st.base_to_stitched[f] as usize], phi[f]);
                } else {
                    assert_eq!(a[st.base_to_stitched[f] as usize], 0.0);
                }
            }
        }
        // the same mesh with its internal faces reversed (not upper-triangular)
        let mut u = m.clone();
        let nib = m.n_internal_faces();
        let perm: Vec<usize> = (0..nib).rev().chain(nib..m.n_faces()).collect();
        u.owner = perm.iter().map(|&f| m.owner[f]).collect();
        u.neighbour = perm[..nib].iter().map(|&f| m.neighbour[f]).collect();
        u.face_points.clear();
        u.face_offsets = vec![0];
        for &f in &perm {
            u.face_points.extend_from_slice(m.face(f));
            u.face_offsets.push(u.face_points.len());
        }
        let gu = Geometry::new(&u);
        let su = stitch(&u, &gu, &pair_of(&u)).unwrap();
        let covered: u32 = su.runs.iter().map(|r| r.2).sum();
        assert_eq!(covered as usize, u.n_faces());
        for &(b, t, n) in &su.runs {
            for i in 0..n {
                assert_eq!(su.base_to_stitched[(b + i) as usize], t + i);
            }
        }
        // the same sub-faces, and every base face where its base index puts it
        assert_eq!(su.mesh.owner[nib..ni], s.mesh.owner[nib..ni]);
        assert_eq!(su.mesh.neighbour[nib..], s.mesh.neighbour[nib..]);
        for f in nib..ni {
            assert!((su.geo.face_areas[f] - s.geo.face_areas[f]).norm() < 1e-15);
        }
        for (fu, &f) in perm.iter().enumerate() {
            let (a, b) = (
                su.base_to_stitched[fu] as usize,
                s.base_to_stitched[f] as usize,
            );
            assert_eq!(su.mesh.owner[a], s.mesh.owner[b]);
            assert!((su.geo.face_areas[a] - s.geo.face_areas[b]).norm() < 1e-15);
        }
    }

    /// The overlap-graph solve: exact in one or two iterations on a ring (a 2-D interface:
    /// 160 rotor against 128 stator faces), convergent on a grid-like graph (a 3-D one), and
    /// the signless system satisfied to round-off in both.
    #[test]
    fn overlap_graph_solve_is_exact_on_a_ring() {
        let check = |n_r: usize, pairs: &[(usize, usize, f64)], n: usize, max_it: usize| {
            let mut z = vec![0.0; n];
            for &(i, j, _) in pairs {
                z[i] = 1.0;
                z[j] = -1.0;
            }
            // a consistent right-hand side: M x* for some x*
            let xs: Vec<f64> = (0..n).map(|k| ((k * 7919) % 101) as f64 / 101.0).collect();
            let mut r = vec![0.0; n];
            for &(i, j, a) in pairs {
                r[i] += a * (xs[i] + xs[j]);
                r[j] += a * (xs[i] + xs[j]);
            }
            let (x, it) = solve_overlap_graph(n, pairs, &z, &r);
            let mut m = vec![0.0; n];
            for &(i, j, a) in pairs {
                m[i] += a * (x[i] + x[j]);
                m[j] += a * (x[i] + x[j]);
            }
            let scale = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let err = m
                .iter()
                .zip(&r)
                .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
            assert!(err <= 1e-12 * scale, "{n_r}: residual {err:e} of {scale:e}");
            assert!(it <= max_it, "{n_r}: {it} iterations");
            it
        };
        // ring: rotor faces [i/160, (i+1)/160), stator faces shifted by 0.3 of one, both
        // round the circle; one edge per overlap, weight the overlap's length
        let (nr, ns) = (160usize, 128usize);
        let mut pairs = vec![];
        for i in 0..nr {
            for j in 0..ns {
                let mut len = 0.0;
                for shift in [-1.0, 0.0, 1.0] {
                    let (a0, a1) = (i as f64 / nr as f64, (i + 1) as f64 / nr as f64);
                    let b0 = (j as f64 + 0.3) / ns as f64 + shift;
                    let b1 = (j as f64 + 1.3) / ns as f64 + shift;
                    len += (a1.min(b1) - a0.max(b0)).max(0.0);
                }
                if len > 1e-12 {
                    pairs.push((i, nr + j, len));
                }
            }
        }
        assert_eq!(pairs.len(), nr + ns, "a ring of overlaps");
        check(nr, &pairs, nr + ns, 2);
        // a grid of overlaps (two layers of 40 against 29 tangential faces, 4 against 3
        // axial): an approximate preconditioner, still convergent
        let (ar, as_) = (4usize, 3usize);
        let mut pairs3 = vec![];
        for i in 0..40 * ar {
            for j in 0..29 * as_ {
                let (ti, zi) = (i % 40, i / 40);
                let (tj, zj) = (j % 29, j / 29);
                let lo = (ti as f64 / 40.0).max(tj as f64 / 29.0);
                let hi = ((ti + 1) as f64 / 40.0).min((tj + 1) as f64 / 29.0);
                let zlo = (zi as f64 / ar as f64).max(zj as f64 / as_ as f64);
                let zhi = ((zi + 1) as f64 / ar as f64).min((zj + 1) as f64 / as_ as f64);
                if hi > lo + 1e-12 && zhi > zlo + 1e-12 {
                    pairs3.push((i, 40 * ar + j, (hi - lo) * (zhi - zlo)));
                }
            }
        }
        let it = check(40, &pairs3, 40 * ar + 29 * as_, 200);
        println!("3-D overlap graph: {it} iterations");
    }
}
