//! Pairwise agglomeration (OpenFOAM's `pairGAMGAgglomeration`, used by `faceAreaPair` and
//! `algebraicPair`), coarse addressing, and the transfer operators.
//!
//! **Pairing.** Each face f carries a weight w_f (face-area based for `faceAreaPair`,
//! |a_f| for `algebraicPair`). The cells are visited in order (alternating forward and
//! backward from level to level); an unassigned cell P is paired with the unassigned
//! neighbour across its face of largest weight; when all its neighbours are taken, P joins
//! the cluster across its face of largest weight; a cell without faces becomes its own
//! cluster. Each pass roughly halves the number of cells. Ties go to the first face in
//! OpenFOAM's per-cell face order (faces where P is the neighbour, then those where it is the
//! owner, each ascending), so on the same mesh and weights the clusters are OpenFOAM's.
//!
//! **Levels.** Passes repeat on the coarse graphs, whose face weights are the sums of the fine
//! weights, while a pass leaves at least `nCellsInCoarsestLevel` cells and still coarsens;
//! `mergeLevels` m > 1 combines m consecutive passes into one level (2^m : 1).
//!
//! **Coarse addressing** (OpenFOAM's `agglomerateLduAddressing`). A fine face between
//! clusters I ≠ J becomes (part of) the coarse face between min(I,J) and max(I,J); coarse faces
//! are ordered by owner, then by first appearance, and a fine face is *flipped* when its owner
//! lies in the coarse neighbour. A fine face inside a cluster is internal (it adds to the
//! coarse diagonal).
//!
//! **Transfer.** Restriction is summation over a cluster, (R r)_I = Σ_{i∈I} r_i, prolongation
//! is injection, (P e)_i = e_{I(i)}, and the coarse matrix is the Galerkin product A_c = R A P:
//!
//! d_I = Σ_{i∈I} d_i + Σ_{f inside I} (u_f + l_f),   u_F = Σ_{f→F} (u_f or l_f if flipped),
//!
//! summed in fine order as OpenFOAM does. For deterministic parallel evaluation each coarse
//! cell keeps its member cells and internal faces, and each coarse face its fine faces.

use std::borrow::Cow;

/// Flip flag in [`AggLevel::cface_fine`].
pub(crate) const FLIP: u32 = 1 << 31;

/// One agglomeration step, fine level → coarse level.
#[derive(Debug, Clone)]
pub(crate) struct AggLevel {
    /// Fine cells.
    pub n_fine: usize,
    /// Coarse cells.
    pub n_coarse: usize,
    /// Fine cell → coarse cell.
    pub restrict: Vec<u32>,
    /// Fine face → coarse face (≥ 0) or −(coarse cell + 1) for a face inside a cluster.
    pub face_restrict: Vec<i64>,
    /// Fine face orientation opposite to its coarse face.
    pub face_flip: Vec<bool>,
    /// Coarse owner per coarse face.
    pub lower: Vec<u32>,
    /// Coarse neighbour per coarse face.
    pub upper: Vec<u32>,
    /// `n_coarse + 1` offsets into `members`.
    pub members_off: Vec<u32>,
    /// Fine cells of each coarse cell, ascending.
    pub members: Vec<u32>,
    /// `n_coarse + 1` offsets into `internal`.
    pub internal_off: Vec<u32>,
    /// Fine faces inside each coarse cell, ascending.
    pub internal: Vec<u32>,
    /// `n_coarse_faces + 1` offsets into `cface_fine`.
    pub cface_off: Vec<u32>,
    /// Fine faces of each coarse face, ascending, [`FLIP`] set when flipped.
    pub cface_fine: Vec<u32>,
}

/// The whole hierarchy.
#[derive(Debug, Clone, Default)]
pub(crate) struct Agglomeration {
    /// Steps from the finest level down.
    pub levels: Vec<AggLevel>,
}

/// Per-cell face lists in OpenFOAM's order: faces where the cell is the neighbour, then where
/// it is the owner, each in face order.
fn cell_faces(n: usize, lower: &[u32], upper: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let mut off = vec![0u32; n + 1];
    for (&l, &u) in lower.iter().zip(upper) {
        off[l as usize + 1] += 1;
        off[u as usize + 1] += 1;
    }
    for i in 0..n {
        off[i + 1] += off[i];
    }
    let mut fill: Vec<u32> = off[..n].to_vec();
    let mut faces = vec![0u32; 2 * lower.len()];
    for (f, &u) in upper.iter().enumerate() {
        faces[fill[u as usize] as usize] = f as u32;
        fill[u as usize] += 1;
    }
    for (f, &l) in lower.iter().enumerate() {
        faces[fill[l as usize] as usize] = f as u32;
        fill[l as usize] += 1;
    }
    (off, faces)
}

/// One pairing pass (OpenFOAM's `pairGAMGAgglomeration::agglomerate`). Returns the fine →
/// coarse map and the number of coarse cells.
pub(crate) fn pair_pass(
    n: usize,
    lower: &[u32],
    upper: &[u32],
    weights: &[f64],
    forward: bool,
    regions: Option<&[u32]>,
) -> (Vec<u32>, usize) {
    let (off, faces) = cell_faces(n, lower, upper);
    // faces between cells of different regions are never agglomerated across
    let joins = |f: usize| regions.is_none_or(|r| r[lower[f] as usize] == r[upper[f] as usize]);
    let mut map = vec![-1i64; n];
    let mut nc: i64 = 0;
    for ci in 0..n {
        let c = if forward { ci } else { n - 1 - ci };
        if map[c] >= 0 {
            continue;
        }
        let fs = &faces[off[c] as usize..off[c + 1] as usize];
        let mut best = None;
        let mut wmax = f64::NEG_INFINITY;
        for &f in fs {
            let f = f as usize;
            if map[upper[f] as usize] < 0
                && map[lower[f] as usize] < 0
                && weights[f] > wmax
                && joins(f)
            {
                best = Some(f);
                wmax = weights[f];
            }
        }
        if let Some(f) = best {
            map[upper[f] as usize] = nc;
            map[lower[f] as usize] = nc;
            nc += 1;
        } else {
            let mut best = None;
            let mut wmax = f64::NEG_INFINITY;
            for &f in fs {
                let f = f as usize;
                if weights[f] > wmax && joins(f) {
                    best = Some(f);
                    wmax = weights[f];
                }
            }
            if let Some(f) = best {
                map[c] = map[upper[f] as usize].max(map[lower[f] as usize]);
            }
        }
    }
    for ci in 0..n {
        let c = if forward { ci } else { n - 1 - ci };
        if map[c] < 0 {
            map[c] = nc;
            nc += 1;
        }
    }
    if !forward {
        let last = nc - 1;
        for v in &mut map {
            *v = last - *v;
        }
    }
    (map.into_iter().map(|v| v as u32).collect(), nc as usize)
}

/// Coarse addressing for a fine → coarse map (OpenFOAM's `agglomerateLduAddressing`).
pub(crate) fn coarse_level(
    lower: &[u32],
    upper: &[u32],
    restrict: Vec<u32>,
    n_coarse: usize,
) -> AggLevel {
    let nf = lower.len();
    let mut face_restrict = vec![0i64; nf];
    // fine faces between clusters, grouped by coarse owner (stable: fine face order kept)
    let mut own_of = vec![u32::MAX; nf];
    let mut count = vec![0u32; n_coarse + 1];
    for f in 0..nf {
        let ru = restrict[upper[f] as usize];
        let rl = restrict[lower[f] as usize];
        if ru == rl {
            face_restrict[f] = -(ru as i64 + 1);
        } else {
            let own = ru.min(rl);
            own_of[f] = own;
            count[own as usize + 1] += 1;
        }
    }
    for i in 0..n_coarse {
        count[i + 1] += count[i];
    }
    let mut fill: Vec<u32> = count[..n_coarse].to_vec();
    let mut by_owner = vec![0u32; count[n_coarse] as usize];
    for (f, &own) in own_of.iter().enumerate() {
        if own != u32::MAX {
            by_owner[fill[own as usize] as usize] = f as u32;
            fill[own as usize] += 1;
        }
    }
    // per owner, one coarse face per distinct neighbour in order of first appearance
    // (`seen[nei]` holds the coarse face of the owner being processed)
    let mut seen = vec![u32::MAX; n_coarse];
    let mut clower = Vec::new();
    let mut cupper = Vec::new();
    for own in 0..n_coarse {
        let fs = &by_owner[count[own] as usize..count[own + 1] as usize];
        let first = clower.len() as u32;
        for &f in fs {
            let f = f as usize;
            let nei = restrict[upper[f] as usize].max(restrict[lower[f] as usize]);
            let id = seen[nei as usize];
            let id = if id != u32::MAX && id >= first {
                id
            } else {
                let id = clower.len() as u32;
                seen[nei as usize] = id;
                clower.push(own as u32);
                cupper.push(nei);
                id
            };
            face_restrict[f] = id as i64;
        }
    }
    let mut face_flip = vec![false; nf];
    for f in 0..nf {
        if face_restrict[f] >= 0 {
            face_flip[f] = clower[face_restrict[f] as usize] == restrict[upper[f] as usize];
        }
    }
    with_tables(restrict, n_coarse, face_restrict, face_flip, clower, cupper)
}

/// Complete a step from its maps: members and internal faces per coarse cell, fine faces per
/// coarse face.
fn with_tables(
    restrict: Vec<u32>,
    n_coarse: usize,
    face_restrict: Vec<i64>,
    face_flip: Vec<bool>,
    lower: Vec<u32>,
    upper: Vec<u32>,
) -> AggLevel {
    fn table(n: usize, keys: impl Iterator<Item = Option<usize>> + Clone) -> (Vec<u32>, Vec<u32>) {
        let mut off = vec![0u32; n + 1];
        for k in keys.clone().flatten() {
            off[k + 1] += 1;
        }
        for i in 0..n {
            off[i + 1] += off[i];
        }
        let mut fill: Vec<u32> = off[..n].to_vec();
        let mut items = vec![0u32; off[n] as usize];
        for (i, k) in keys.enumerate() {
            if let Some(k) = k {
                items[fill[k] as usize] = i as u32;
                fill[k] += 1;
            }
        }
        (off, items)
    }
    let (members_off, members) = table(n_coarse, restrict.iter().map(|&c| Some(c as usize)));
    let (internal_off, internal) = table(
        n_coarse,
        face_restrict
            .iter()
            .map(|&c| if c < 0 { Some((-c - 1) as usize) } else { None }),
    );
    let (cface_off, mut cface_fine) = table(
        lower.len(),
        face_restrict
            .iter()
            .map(|&c| if c >= 0 { Some(c as usize) } else { None }),
    );
    for v in &mut cface_fine {
        if face_flip[*v as usize] {
            *v |= FLIP;
        }
    }
    AggLevel {
        n_fine: restrict.len(),
        n_coarse,
        restrict,
        face_restrict,
        face_flip,
        lower,
        upper,
        members_off,
        members,
        internal_off,
        internal,
        cface_off,
        cface_fine,
    }
}

/// Σ of fine face values into coarse faces (faces inside clusters dropped).
pub(crate) fn restrict_faces(l: &AggLevel, fine: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; l.lower.len()];
    for (f, &cf) in l.face_restrict.iter().enumerate() {
        if cf >= 0 {
            c[cf as usize] += fine[f];
        }
    }
    c
}

/// Compose two consecutive steps into one (OpenFOAM's `combineLevels`): the result maps
/// `a`'s fine level onto `b`'s coarse level, with `b`'s coarse faces.
fn combine(a: &AggLevel, b: &AggLevel) -> AggLevel {
    let restrict: Vec<u32> = a.restrict.iter().map(|&c| b.restrict[c as usize]).collect();
    let nf = a.face_restrict.len();
    let mut face_restrict = vec![0i64; nf];
    let mut face_flip = vec![false; nf];
    for f in 0..nf {
        let c1 = a.face_restrict[f];
        if c1 < 0 {
            let c = b.restrict[(-c1 - 1) as usize];
            face_restrict[f] = -(c as i64 + 1);
        } else {
            let c2 = b.face_restrict[c1 as usize];
            face_restrict[f] = c2;
            face_flip[f] = c2 >= 0 && (a.face_flip[f] != b.face_flip[c1 as usize]);
        }
    }
    with_tables(
        restrict,
        b.n_coarse,
        face_restrict,
        face_flip,
        b.lower.clone(),
        b.upper.clone(),
    )
}

/// The same cell agglomeration on a new finest face addressing (same cells): the coarse
/// faces of every level are rebuilt from the kept fine→coarse cell maps. Used when a
/// non-conformal interface is re-matched: its sub-faces change every step, the cells do not,
/// and re-pairing the cells each step would cost more than the solve gains.
pub(crate) fn reface(agg: &Agglomeration, lower: &[u32], upper: &[u32]) -> Agglomeration {
    let mut levels = Vec::with_capacity(agg.levels.len());
    let mut cur_lower: Cow<[u32]> = lower.into();
    let mut cur_upper: Cow<[u32]> = upper.into();
    for l in &agg.levels {
        let step = coarse_level(&cur_lower, &cur_upper, l.restrict.clone(), l.n_coarse);
        cur_lower = step.lower.clone().into();
        cur_upper = step.upper.clone().into();
        levels.push(step);
    }
    Agglomeration { levels }
}

/// One level's part that a re-matched interface leaves unchanged: the coarse faces and tables
/// built from the level's static fine faces (the finest level's base faces, then the static
/// coarse faces of the level above), the static coarse faces of each owner, and their
/// compressed-row pattern. [`extend_level`] adds a matching's faces to it.
#[derive(Debug, Clone)]
pub(crate) struct StaticLevel {
    /// The level on the static fine faces only.
    pub step: AggLevel,
    /// `n_coarse + 1` offsets: the static coarse faces owned by each coarse cell (contiguous,
    /// coarse faces being ordered by owner).
    pub own_off: Vec<u32>,
    /// The pattern of the static coarse faces.
    pub pat: std::sync::Arc<crate::linear::csr::CsrPattern>,
}

/// The static part of a level whose fine → coarse map is `restrict`, from the static fine
/// faces (`lower`, `upper`).
pub(crate) fn static_level(
    lower: &[u32],
    upper: &[u32],
    restrict: Vec<u32>,
    n_coarse: usize,
) -> StaticLevel {
    let step = coarse_level(lower, upper, restrict, n_coarse);
    let mut own_off = vec![0u32; n_coarse + 1];
    for &o in &step.lower {
        own_off[o as usize + 1] += 1;
    }
    for i in 0..n_coarse {
        own_off[i + 1] += own_off[i];
    }
    let pat = std::sync::Arc::new(crate::linear::csr::CsrPattern::new(
        n_coarse,
        &step.lower,
        &step.upper,
    ));
    StaticLevel { step, own_off, pat }
}

/// A table (`off`, `items`, rows of ascending items) with the `extra` (row, item) entries
/// merged in, `n_rows` rows in all (rows past the table's are new). `extra` is sorted by row
/// and each of its items is larger than any of the table's in the same row (ignoring
/// [`FLIP`]), so that rows stay ascending; rows without extras are copied in blocks.
fn merge_table(
    off: &[u32],
    items: &[u32],
    extra: &[(u32, u32)],
    n_rows: usize,
) -> (Vec<u32>, Vec<u32>) {
    let nb = off.len() - 1;
    let mut o = Vec::with_capacity(n_rows + 1);
    let mut it = Vec::with_capacity(items.len() + extra.len());
    o.push(0u32);
    let (mut row, mut e) = (0usize, 0usize);
    while row < n_rows {
        let next = extra.get(e).map_or(n_rows, |x| x.0 as usize);
        // rows row..next without extras: the table's in one block, then empty new rows
        let upto = next.min(nb);
        if upto > row {
            let (a, b) = (off[row] as usize, off[upto] as usize);
            let shift = it.len() as i64 - a as i64;
            it.extend_from_slice(&items[a..b]);
            o.extend(
                off[row + 1..=upto]
                    .iter()
                    .map(|&v| (v as i64 + shift) as u32),
            );
            row = upto;
        }
        while row < next {
            o.push(it.len() as u32);
            row += 1;
        }
        if row < n_rows {
            // row `next`: its items, then its extras
            if row < nb {
                it.extend_from_slice(&items[off[row] as usize..off[row + 1] as usize]);
            }
            while e < extra.len() && extra[e].0 as usize == row {
                it.push(extra[e].1);
                e += 1;
            }
            o.push(it.len() as u32);
            row += 1;
        }
    }
    (o, it)
}

/// The level `st` with the fine faces (`lower[k]`, `upper[k]`) added, numbered after its
/// static fine faces: a fine face inside a cluster adds to that cluster's internal faces, one
/// between clusters joins their static coarse face if they have one, else a new coarse face,
/// numbered after the static ones in (owner, neighbour) order. Returns the level (as
/// [`coarse_level`] of the joined fine faces would give it but for the numbering of the coarse
/// faces: the same cells, coarse face pairs and per-face fine faces, ascending). Its coarse
/// faces past the static level's are the next level's new fine faces.
pub(crate) fn extend_level(st: &StaticLevel, lower: &[u32], upper: &[u32]) -> AggLevel {
    let s = &st.step;
    let (nbf, nbc, nc) = (s.face_restrict.len(), s.lower.len(), s.n_coarse);
    let nd = lower.len();
    let mut face_restrict = Vec::with_capacity(nbf + nd);
    face_restrict.extend_from_slice(&s.face_restrict);
    let mut face_flip = Vec::with_capacity(nbf + nd);
    face_flip.extend_from_slice(&s.face_flip);
    let mut internal_extra: Vec<(u32, u32)> = Vec::new();
    let mut joined: Vec<(u32, u32)> = Vec::with_capacity(nd);
    let mut missed: Vec<(u32, u32, u32)> = Vec::new();
    for k in 0..nd {
        let f = (nbf + k) as u32;
        let (ru, rl) = (s.restrict[upper[k] as usize], s.restrict[lower[k] as usize]);
        if ru == rl {
            face_restrict.push(-(ru as i64 + 1));
            face_flip.push(false);
            internal_extra.push((ru, f));
            continue;
        }
        let (own, nei) = (ru.min(rl), ru.max(rl));
        // flipped when the coarse owner holds the fine face's neighbour
        let flip = own == ru;
        face_flip.push(flip);
        let fl = if flip { f | FLIP } else { f };
        let (a, b) = (
            st.own_off[own as usize] as usize,
            st.own_off[own as usize + 1] as usize,
        );
        match s.upper[a..b].iter().position(|&u| u == nei) {
            Some(p) => {
                face_restrict.push((a + p) as i64);
                joined.push(((a + p) as u32, fl));
            }
            None => {
                face_restrict.push(-1); // set below
                missed.push((own, nei, k as u32));
            }
        }
    }
    missed.sort_unstable();
    let mut clower = Vec::with_capacity(nbc + missed.len());
    clower.extend_from_slice(&s.lower);
    let mut cupper = Vec::with_capacity(nbc + missed.len());
    cupper.extend_from_slice(&s.upper);
    for (i, &(own, nei, k)) in missed.iter().enumerate() {
        if i == 0 || (missed[i - 1].0, missed[i - 1].1) != (own, nei) {
            clower.push(own);
            cupper.push(nei);
        }
        let id = clower.len() - 1;
        let f = nbf + k as usize;
        face_restrict[f] = id as i64;
        joined.push((
            id as u32,
            if face_flip[f] {
                f as u32 | FLIP
            } else {
                f as u32
            },
        ));
    }
    // per row ascending fine faces (new faces come after every static one)
    internal_extra.sort_unstable();
    joined.sort_unstable_by_key(|&(r, f)| (r, f & !FLIP));
    let (internal_off, internal) = merge_table(&s.internal_off, &s.internal, &internal_extra, nc);
    let (cface_off, cface_fine) = merge_table(&s.cface_off, &s.cface_fine, &joined, clower.len());
    AggLevel {
        n_fine: s.n_fine,
        n_coarse: nc,
        restrict: s.restrict.clone(),
        face_restrict,
        face_flip,
        lower: clower,
        upper: cupper,
        members_off: s.members_off.clone(),
        members: s.members.clone(),
        internal_off,
        internal,
        cface_off,
        cface_fine,
    }
}

/// Build the hierarchy from the finest addressing and face weights.
pub(crate) fn agglomerate(
    n: usize,
    lower: &[u32],
    upper: &[u32],
    weights: &[f64],
    n_cells_in_coarsest: usize,
    merge_levels: usize,
    regions: Option<&[u32]>,
) -> Agglomeration {
    const MAX_LEVELS: usize = 50;
    let merge = merge_levels.max(1);
    let mut levels: Vec<AggLevel> = Vec::new();
    // addressing of the current finest-unagglomerated level
    let mut cur_n = n;
    let mut cur_lower: Cow<[u32]> = lower.into();
    let mut cur_upper: Cow<[u32]> = upper.into();
    let mut cur_w: Cow<[f64]> = weights.into();
    let mut cur_regions: Option<Vec<u32>> = regions.map(|r| r.to_vec());
    let mut forward = true;
    let mut n_pair = 0usize;
    while levels.len() < MAX_LEVELS - 1 {
        let (map, nc) = pair_pass(
            cur_n,
            &cur_lower,
            &cur_upper,
            &cur_w,
            forward,
            cur_regions.as_deref(),
        );
        forward = !forward;
        if nc < n_cells_in_coarsest.max(1) || nc >= cur_n {
            break;
        }
        if let Some(r) = &cur_regions {
            // every coarse cell lies in one region (its members' one)
            let mut next = vec![0u32; nc];
            for (c, &cc) in map.iter().enumerate() {
                next[cc as usize] = r[c];
            }
            cur_regions = Some(next);
        }
        let step = coarse_level(&cur_lower, &cur_upper, map, nc);
        let w = restrict_faces(&step, &cur_w);
        let (next_lower, next_upper) = (step.lower.clone(), step.upper.clone());
        if !n_pair.is_multiple_of(merge) {
            let prev = levels.pop().unwrap();
            levels.push(combine(&prev, &step));
        } else {
            levels.push(step);
        }
        n_pair += 1;
        cur_n = nc;
        cur_lower = next_lower.into();
        cur_upper = next_upper.into();
        cur_w = w.into();
    }
    Agglomeration { levels }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::poisson_box;

    #[test]
    fn hierarchy_is_consistent() {
        let (m, _) = poisson_box(9, 8, 7);
        let w: Vec<f64> = m.upper.iter().map(|v| v.abs()).collect();
        for merge in [1, 2] {
            let agg = agglomerate(m.n(), &m.addr.lower, &m.addr.upper, &w, 10, merge, None);
            assert!(!agg.levels.is_empty());
            let (mut lo, mut up) = (m.addr.lower.clone(), m.addr.upper.clone());
            let mut n = m.n();
            for l in &agg.levels {
                assert_eq!(l.n_fine, n);
                assert!(l.n_coarse < n && l.n_coarse >= 10);
                assert!(l.restrict.iter().all(|&c| (c as usize) < l.n_coarse));
                // every coarse cell has members; coarse faces owner < neighbour, owner-sorted
                assert!(l.members_off.windows(2).all(|w| w[1] > w[0]));
                assert!(l.lower.iter().zip(&l.upper).all(|(a, b)| a < b));
                assert!(l.lower.windows(2).all(|w| w[0] <= w[1]));
                for f in 0..lo.len() {
                    let (ro, rn) = (l.restrict[lo[f] as usize], l.restrict[up[f] as usize]);
                    let cf = l.face_restrict[f];
                    if ro == rn {
                        assert_eq!(cf, -(ro as i64 + 1));
                    } else {
                        let cf = cf as usize;
                        let (co, cn) = if l.face_flip[f] { (rn, ro) } else { (ro, rn) };
                        assert_eq!((l.lower[cf], l.upper[cf]), (co, cn));
                    }
                }
                if merge == 1 {
                    // pairwise: at most ~ half plus stragglers
                    assert!(l.n_coarse <= (n * 3) / 4, "{} -> {}", n, l.n_coarse);
                }
                n = l.n_coarse;
                lo = l.lower.clone();
                up = l.upper.clone();
            }
        }
    }

    /// The level as seen through its coarse faces: per coarse cell pair, the fine faces (with
    /// their flips), per coarse cell the members and internal faces.
    type Canonical = (Vec<(u32, u32, Vec<u32>)>, Vec<Vec<u32>>, Vec<Vec<u32>>);

    fn canonical(l: &AggLevel) -> Canonical {
        let mut faces: Vec<(u32, u32, Vec<u32>)> = (0..l.lower.len())
            .map(|cf| {
                let fs = &l.cface_fine[l.cface_off[cf] as usize..l.cface_off[cf + 1] as usize];
                (l.lower[cf], l.upper[cf], fs.to_vec())
            })
            .collect();
        faces.sort();
        let rows = |off: &[u32], it: &[u32]| -> Vec<Vec<u32>> {
            off.windows(2)
                .map(|w| it[w[0] as usize..w[1] as usize].to_vec())
                .collect()
        };
        (
            faces,
            rows(&l.members_off, &l.members),
            rows(&l.internal_off, &l.internal),
        )
    }

    #[test]
    fn extended_level_is_the_joined_faces_level() {
        let (m, _) = poisson_box(6, 5, 4);
        let n = m.n();
        let w: Vec<f64> = m.upper.iter().map(|v| v.abs()).collect();
        let agg = agglomerate(n, &m.addr.lower, &m.addr.upper, &w, 4, 1, None);
        // "new" faces: pairs of cells not already neighbours (some inside a cluster, some
        // between clusters with a static coarse face, some making new coarse faces), and
        // the last base faces treated as new
        let nb = m.addr.n_faces() - 7;
        let (mut lo, mut up) = (m.addr.lower[nb..].to_vec(), m.addr.upper[nb..].to_vec());
        for k in 0..40u32 {
            let (a, b) = ((k * 37) % n as u32, (k * 53 + 11) % n as u32);
            if a != b {
                lo.push(a.min(b));
                up.push(a.max(b));
            }
        }
        let (sl, su) = (&m.addr.lower[..nb], &m.addr.upper[..nb]);
        let mut all_l = sl.to_vec();
        all_l.extend_from_slice(&lo);
        let mut all_u = su.to_vec();
        all_u.extend_from_slice(&up);
        let (mut sl, mut su) = (sl.to_vec(), su.to_vec());
        let (mut jl, mut ju) = (all_l.clone(), all_u.clone());
        let (mut dl, mut du) = (lo, up);
        let mut any_inside = false;
        let mut any_joined = false;
        let mut any_new = false;
        for l in &agg.levels {
            let st = static_level(&sl, &su, l.restrict.clone(), l.n_coarse);
            let ext = extend_level(&st, &dl, &du);
            let full = coarse_level(&jl, &ju, l.restrict.clone(), l.n_coarse);
            assert_eq!(canonical(&ext), canonical(&full));
            let nbc = st.step.lower.len();
            any_new |= ext.lower.len() > nbc;
            // face maps: same coarse pair, same flip
            for f in 0..jl.len() {
                let (a, b) = (ext.face_restrict[f], full.face_restrict[f]);
                assert_eq!(a < 0, b < 0);
                if a < 0 {
                    assert_eq!(a, b);
                    any_inside |= f >= sl.len();
                } else {
                    let (a, b) = (a as usize, b as usize);
                    assert_eq!((ext.lower[a], ext.upper[a]), (full.lower[b], full.upper[b]));
                    assert_eq!(ext.face_flip[f], full.face_flip[f]);
                    any_joined |= f >= sl.len() && a < nbc;
                }
            }
            // and the pattern of the extended faces is the joined faces' one
            let pat = st
                .pat
                .with_appended_faces(nbc, &ext.lower[nbc..], &ext.upper[nbc..]);
            let fresh = crate::linear::csr::CsrPattern::new(l.n_coarse, &ext.lower, &ext.upper);
            assert_eq!(
                (pat.offsets, pat.cols, pat.src),
                (fresh.offsets, fresh.cols, fresh.src)
            );
            (sl, su) = (st.step.lower.clone(), st.step.upper.clone());
            (dl, du) = (ext.lower[nbc..].to_vec(), ext.upper[nbc..].to_vec());
            (jl, ju) = (ext.lower.clone(), ext.upper.clone());
        }
        assert!(any_inside && any_joined && any_new);
    }
}
