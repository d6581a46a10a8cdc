//! Rotating-drum mesh generator (validation cases V1/V2 of the spec, seed paper section 3).
//!
//! # Geometry
//!
//! A cylinder of radius [`DrumParams::radius`] (default 0.12 m, the MD2 drum) whose axis is
//! the z axis through the origin, extruded from `z = 0` to `z = length`. The cross-section is
//! an O-grid in two parts separated by the *joining circle* of radius
//! [`DrumParams::joining_radius`] (default 0.09 m):
//!
//! * the **stator** (cellZone `stator`, inside the joining circle): a square core block of
//!   `n_core x n_core` cells, half-width `core_fraction * joining_radius`, whose edges are
//!   bulged outwards (blend, weight `core_bulge`, of the square and of the elliptical
//!   square-to-disc map scaled to keep the corners), surrounded by four curved blocks of
//!   `n_core x n_ring` cells that map the core's edges onto the four quarter arcs of the
//!   joining circle (corners of the core on the diagonals, at 45 degrees). The radial lines of
//!   these blocks are cubic Hermite curves from the core's boundary points to equally spaced
//!   points of the joining circle: they leave the core in a direction between the core's grid
//!   line and the radial direction and meet the joining circle at right angles; points are
//!   placed on them by arc length with a geometric grading (`ring_grading`, automatic by
//!   default: on the axes the ring's last cell is as thick as the crown's first cell, so the
//!   radial cell size is continuous across the interface). The stator has `4 * n_core` faces
//!   on the joining circle.
//! * the **rotor** (cellZone `rotor`, between the joining circle and the wall): a polar crown
//!   of `n_crown_tangential x n_crown_radial` cells, radial grading `crown_grading`.
//!
//! Every point of the joining circle (on both sides) and of the wall lies exactly on its circle
//! (`r (cos t, sin t)`), so each side of the interface is a polygon inscribed in the joining
//! circle. With the default (non-conformal) topology the rotor and the stator share no point:
//! the rotor's inner faces form patch `AMI1` and the stator's outer faces patch `AMI2`, a
//! `cyclicAMI` pair written as OpenFOAM 1912's blockMesh writes the mixerVesselAMI2D
//! tutorial's. The two polygons (160 and 128 chords by default) are not the same surface: the
//! rotating-mesh layer deals with that. With [`DrumParams::conformal`] the crown has as many
//! tangential cells as the stator has on the joining circle and shares its points: one
//! conformal mesh, no interface patches, still with both cellZones (sliding-wall approach).
//!
//! Patches, in this order: `wall` (type `wall`, the outer cylinder), `AMI1`, `AMI2` (only
//! without `conformal`), `front` (`z = length`) and `back` (`z = 0`). In 2-D
//! ([`EndCaps::Empty`], one cell layer) `front`/`back` are `empty`; in 3-D ([`EndCaps::Wall`],
//! any number of layers) they are walls.
//!
//! Cell order: all stator cells (core block row by row, then the ring, inner layer first),
//! then all rotor cells; in 3-D each zone is stored layer by layer from `z = 0`.
//!
//! # Defaults (V1/V2)
//!
//! `n_core = 32`, `n_ring = 22`: stator `32^2 + 4 * 32 * 22 = 3840` cells, 128 faces on the
//! joining circle; crown `160 x 8 = 1280` cells; 5120 cells in all, one layer of 0.01 m
//! (the thickness of OpenFOAM's 2-D tutorials, mixerVesselAMI2D included; it only scales
//! volumes). The joining radius 0.09 m makes the crown cells nearly square (radial 3.75 mm,
//! tangential 3.53 mm at the joining circle and 4.71 mm at the wall) and close in size to
//! the stator cells next to the interface (tangential 4.42 mm, radial 3.75 mm). The core
//! half-width `0.3 * 0.09 = 27 mm` (core cells about 1.8 mm) makes the ring's first cells
//! about as thick as the core's (1.96 mm; the automatic ring grading, 1.92, grows them to
//! 3.75 mm at the interface);
//! a larger core (0.5-0.6) squeezes the ring into flat cells and raises the skewness near
//! the core corners. With the defaults OpenFOAM 1912's checkMesh reports a maximum
//! non-orthogonality of about 20 degrees and a maximum skewness of about 0.57 (Mesh OK).
//! The conformal variant ([`DrumParams::conformal`]) uses a `128 x 10 = 1280` crown.

use crate::io::foam::{Dict, Item, List};
use crate::mesh::builder::{build, BuildError, CellShape, PatchSpec};
use crate::mesh::poly_mesh::{Label, PolyMesh, Vec3};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, SQRT_2};
use thiserror::Error;

/// What closes the drum at `z = 0` and `z = length`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndCaps {
    /// 2-D drum: patches `front`/`back` of type `empty`; requires `layers == 1`.
    Empty,
    /// 3-D drum: patches `front`/`back` of type `wall`.
    Wall,
}

/// Parameters of [`drum_mesh`]. All lengths in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct DrumParams {
    /// Drum (wall) radius. Default 0.12.
    pub radius: f64,
    /// Radius of the circle separating the rotating crown from the static inside. Must lie in
    /// `(0, radius)`. Default 0.09.
    pub joining_radius: f64,
    /// Half-width of the core square as a fraction of `joining_radius`, in `(0, 0.65]`.
    /// Default 0.3.
    pub core_fraction: f64,
    /// Outward bulge of the core square's edges, in `[0, 1)`: 0 keeps straight edges (90
    /// degree core corners), values towards 1 approach a circle through the corners; the
    /// middle of each edge moves out by `core_bulge * (sqrt(2) - 1)` times the half-width,
    /// and `2 - sqrt(3)` makes the three angles at each core corner 120 degrees. Default 0.2
    /// (core corner angle 113 degrees).
    pub core_bulge: f64,
    /// Cells along each edge of the core square (and tangentially in each ring block); the
    /// stator has `4 * n_core` faces on the joining circle. At least 2. Default 32.
    pub n_core: usize,
    /// Radial cells of the stator ring between the core and the joining circle. At least 1.
    /// Default 22.
    pub n_ring: usize,
    /// Tangential cells of the rotating crown. At least 8; equal to `4 * n_core` when
    /// `conformal`. Default 160 (128 in [`DrumParams::conformal`]).
    pub n_crown_tangential: usize,
    /// Radial cells of the rotating crown. At least 1. Default 8 (10 in
    /// [`DrumParams::conformal`]).
    pub n_crown_radial: usize,
    /// Expansion ratio (last / first radial cell size, outwards, as blockMesh's
    /// `simpleGrading`) of the stator ring. `None` (default): chosen so that, on the core's
    /// axes, the ring's last cell is as thick as the crown's first cell.
    pub ring_grading: Option<f64>,
    /// Expansion ratio (last / first radial cell, outwards) of the crown. Default 1 (uniform).
    pub crown_grading: f64,
    /// Extent along z: the thickness of a 2-D drum, the length of a 3-D one. Default 0.01.
    pub length: f64,
    /// Cell layers along z. Must be 1 with [`EndCaps::Empty`]. Default 1.
    pub layers: usize,
    /// Patch type of the end caps. Default [`EndCaps::Empty`] (2-D).
    pub end_caps: EndCaps,
    /// One conformal mesh (crown shares the stator's points on the joining circle, no `AMI`
    /// patches) instead of the rotor/stator pair. Default `false`.
    pub conformal: bool,
}

impl Default for DrumParams {
    fn default() -> Self {
        DrumParams {
            radius: 0.12,
            joining_radius: 0.09,
            core_fraction: 0.3,
            core_bulge: 0.2,
            n_core: 32,
            n_ring: 22,
            n_crown_tangential: 160,
            n_crown_radial: 8,
            ring_grading: None,
            crown_grading: 1.0,
            length: 0.01,
            layers: 1,
            end_caps: EndCaps::Empty,
            conformal: false,
        }
    }
}

impl DrumParams {
    /// The default drum as one conformal mesh for the sliding-wall approach: crown
    /// `128 x 10 = 1280` cells sharing the stator's points, 5120 cells, no interface.
    pub fn conformal() -> Self {
        DrumParams {
            n_crown_tangential: 128,
            n_crown_radial: 10,
            conformal: true,
            ..Default::default()
        }
    }

    /// The default cross-section extruded into a 3-D drum of `length` with `layers` cell
    /// layers, closed by `wall` end caps `front` and `back`.
    pub fn three_d(length: f64, layers: usize) -> Self {
        DrumParams {
            length,
            layers,
            end_caps: EndCaps::Wall,
            ..Default::default()
        }
    }
}

/// Errors of [`drum_mesh`].
#[derive(Debug, Error, PartialEq)]
pub enum DrumError {
    /// A parameter out of its range.
    #[error("drum mesh: parameter `{name}` = {value} is invalid: {reason}")]
    BadParameter {
        /// Field of [`DrumParams`].
        name: &'static str,
        /// Its value, formatted.
        value: String,
        /// What was expected.
        reason: String,
    },
    /// The O-grid parameters produced folded or non-convex cells.
    #[error(
        "drum mesh: {count} cells of the cross-section are inverted or non-convex (first: 2-D \
         cell {first}); reduce `core_fraction`/`core_bulge` or choose a milder `ring_grading`"
    )]
    InvalidCells {
        /// Number of bad cells in the cross-section.
        count: usize,
        /// First bad cross-section cell.
        first: usize,
    },
    /// Mesh assembly failed (an internal inconsistency).
    #[error("drum mesh: assembly failed: {0}")]
    Build(#[from] BuildError),
}

fn bad(name: &'static str, value: impl std::fmt::Display, reason: &str) -> DrumError {
    DrumError::BadParameter {
        name,
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn validate(p: &DrumParams) -> Result<(), DrumError> {
    let pos = |name, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(bad(name, v, "must be a finite number > 0"))
        }
    };
    pos("radius", p.radius)?;
    pos("joining_radius", p.joining_radius)?;
    pos("length", p.length)?;
    pos("crown_grading", p.crown_grading)?;
    if let Some(g) = p.ring_grading {
        pos("ring_grading", g)?;
    }
    if p.joining_radius >= p.radius {
        return Err(bad(
            "joining_radius",
            p.joining_radius,
            &format!("must be smaller than radius ({})", p.radius),
        ));
    }
    if !(p.core_fraction > 0.0 && p.core_fraction <= 0.65) {
        return Err(bad(
            "core_fraction",
            p.core_fraction,
            "must lie in (0, 0.65]",
        ));
    }
    if !(p.core_bulge >= 0.0 && p.core_bulge < 1.0) {
        return Err(bad("core_bulge", p.core_bulge, "must lie in [0, 1)"));
    }
    if p.n_core < 2 {
        return Err(bad("n_core", p.n_core, "must be at least 2"));
    }
    if p.n_ring < 1 {
        return Err(bad("n_ring", p.n_ring, "must be at least 1"));
    }
    if p.n_crown_radial < 1 {
        return Err(bad(
            "n_crown_radial",
            p.n_crown_radial,
            "must be at least 1",
        ));
    }
    if p.n_crown_tangential < 8 {
        return Err(bad(
            "n_crown_tangential",
            p.n_crown_tangential,
            "must be at least 8",
        ));
    }
    if p.conformal && p.n_crown_tangential != 4 * p.n_core {
        return Err(bad(
            "n_crown_tangential",
            p.n_crown_tangential,
            &format!(
                "a conformal drum needs as many crown cells as stator faces on the joining \
                 circle (4 * n_core = {})",
                4 * p.n_core
            ),
        ));
    }
    if p.layers < 1 {
        return Err(bad("layers", p.layers, "must be at least 1"));
    }
    if p.end_caps == EndCaps::Empty && p.layers != 1 {
        return Err(bad(
            "layers",
            p.layers,
            "a 2-D drum (end_caps Empty) has exactly one cell layer",
        ));
    }
    Ok(())
}

/// Fractions `0 = s_0 < ... < s_n = 1` of a geometric distribution of `n` cells whose last
/// cell is `ratio` times the first.
fn graded(n: usize, ratio: f64) -> Vec<f64> {
    let r = if n > 1 {
        ratio.powf(1.0 / (n - 1) as f64)
    } else {
        1.0
    };
    let mut s = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    let mut h = 1.0;
    s.push(0.0);
    for _ in 0..n {
        acc += h;
        s.push(acc);
        h *= r;
    }
    for v in &mut s {
        *v /= acc;
    }
    s[n] = 1.0;
    s
}

/// Expansion ratio of `n` geometric cells whose last cell is the fraction `last` of the
/// total (bisection in log space; clamped to `[1e-3, 1e3]`).
fn ratio_for_last_fraction(n: usize, last: f64) -> f64 {
    if n < 2 {
        return 1.0;
    }
    let f = |g: f64| {
        let s = graded(n, g);
        s[n] - s[n - 1]
    };
    let (mut lo, mut hi) = (
        -3.0 * std::f64::consts::LN_10,
        3.0 * std::f64::consts::LN_10,
    );
    if f(lo.exp()) >= last {
        return lo.exp();
    }
    if f(hi.exp()) <= last {
        return hi.exp();
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid.exp()) < last {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

type P2 = [f64; 2];

/// Start direction of the ring's radial lines: this blend between the core grid line's
/// direction (0) and the radial direction of the line's end point on the joining circle (1).
/// Tuned, with the two tangent magnitudes below, for checkMesh's non-orthogonality and
/// skewness on the default drum and on 1/4 to 4 times its resolution.
const RING_START_BLEND: f64 = 0.7;
/// Hermite tangent magnitude (times the chord) where the ring lines leave the core.
const RING_START_TANGENT: f64 = 1.0;
/// Hermite tangent magnitude (times the chord) where the ring lines reach the joining circle.
const RING_END_TANGENT: f64 = 0.6;

/// Core map from logical `(xi, eta)` in `[-1, 1]^2`: blend of the square of half-width `a`
/// and the elliptical square-to-disc map scaled so that the corners stay at `(+-a, +-a)`.
fn core_point(a: f64, beta: f64, xi: f64, eta: f64) -> P2 {
    let w = beta * SQRT_2;
    [
        a * ((1.0 - beta) * xi + w * xi * (1.0 - 0.5 * eta * eta).sqrt()),
        a * ((1.0 - beta) * eta + w * eta * (1.0 - 0.5 * xi * xi).sqrt()),
    ]
}

/// `d core_point / d xi` at `xi = 1` (the outward direction of the core's grid lines on its
/// `+x` edge).
fn core_dxi_at_edge(a: f64, beta: f64, eta: f64) -> P2 {
    [
        a * ((1.0 - beta) + beta * SQRT_2 * (1.0 - 0.5 * eta * eta).sqrt()),
        -a * beta * eta,
    ]
}

fn unit(v: P2) -> P2 {
    let n = v[0].hypot(v[1]);
    [v[0] / n, v[1] / n]
}

/// Rotate by `q` quarter turns (exact).
fn rot90(v: P2, q: usize) -> P2 {
    match q % 4 {
        0 => v,
        1 => [-v[1], v[0]],
        2 => [-v[0], -v[1]],
        _ => [v[1], -v[0]],
    }
}

/// A cubic Hermite curve from `c` to `o`, leaving `c` along `d0` and reaching `o` along
/// `d1` (unit vectors), tangent magnitudes `m0` and `m1` times the chord; evaluated by arc
/// length (tabulated).
struct Hermite {
    c: P2,
    o: P2,
    t0: P2,
    t1: P2,
    /// cumulative arc length at `s = i / SAMPLES`
    len: Vec<f64>,
}

const SAMPLES: usize = 256;

impl Hermite {
    fn new(c: P2, d0: P2, m0: f64, o: P2, d1: P2, m1: f64) -> Self {
        let chord = (o[0] - c[0]).hypot(o[1] - c[1]);
        let mut h = Hermite {
            c,
            o,
            t0: [m0 * chord * d0[0], m0 * chord * d0[1]],
            t1: [m1 * chord * d1[0], m1 * chord * d1[1]],
            len: Vec::with_capacity(SAMPLES + 1),
        };
        let mut acc = 0.0;
        let mut prev = c;
        h.len.push(0.0);
        for i in 1..=SAMPLES {
            let q = h.at(i as f64 / SAMPLES as f64);
            acc += (q[0] - prev[0]).hypot(q[1] - prev[1]);
            h.len.push(acc);
            prev = q;
        }
        h
    }

    fn at(&self, s: f64) -> P2 {
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        [
            h00 * self.c[0] + h10 * self.t0[0] + h01 * self.o[0] + h11 * self.t1[0],
            h00 * self.c[1] + h10 * self.t0[1] + h01 * self.o[1] + h11 * self.t1[1],
        ]
    }

    /// The point at the fraction `f` of the curve's length (linear in each sample interval,
    /// then evaluated on the curve).
    fn at_length_fraction(&self, f: f64) -> P2 {
        let target = f * self.len[SAMPLES];
        let i = self.len.partition_point(|&l| l < target).clamp(1, SAMPLES);
        let (l0, l1) = (self.len[i - 1], self.len[i]);
        let u = if l1 > l0 {
            (target - l0) / (l1 - l0)
        } else {
            0.0
        };
        self.at((i as f64 - 1.0 + u) / SAMPLES as f64)
    }
}

/// The cross-section: 2-D points, stator quads and rotor quads (counter-clockwise).
struct Section {
    pts: Vec<P2>,
    stator: Vec<[usize; 4]>,
    rotor: Vec<[usize; 4]>,
}

fn cross_section(p: &DrumParams) -> Section {
    let n = p.n_core;
    let m = p.n_ring;
    let rj = p.joining_radius;
    let a = p.core_fraction * rj;
    let beta = p.core_bulge;
    let mut pts: Vec<P2> = Vec::new();

    // core nodes (i, j), i fastest
    let core = |i: usize, j: usize| i + j * (n + 1);
    for j in 0..=n {
        for i in 0..=n {
            let xi = -1.0 + 2.0 * i as f64 / n as f64;
            let eta = -1.0 + 2.0 * j as f64 / n as f64;
            pts.push(core_point(a, beta, xi, eta));
        }
    }
    // core boundary, counter-clockwise from the corner (+a, -a)
    let nt = 4 * n;
    let boundary: Vec<usize> = (0..nt)
        .map(|t| match t / n {
            0 => core(n, t),
            1 => core(2 * n - t, n),
            2 => core(0, 3 * n - t),
            _ => core(t - 3 * n, 0),
        })
        .collect();

    // crown radial fractions and the ring grading
    let crown_s = graded(p.n_crown_radial, p.crown_grading);
    let h_crown = (p.radius - rj) * crown_s[1];
    let r_edge = core_point(a, beta, 1.0, 0.0)[0];
    let ring_ratio = p
        .ring_grading
        .unwrap_or_else(|| ratio_for_last_fraction(m, h_crown / (rj - r_edge)));
    let ring_s = graded(m, ring_ratio);

    // ring nodes (t, k) for k >= 1, built for the +x block and rotated to the others
    let ring0 = pts.len();
    let ring = |t: usize, k: usize| {
        if k == 0 {
            boundary[t % nt]
        } else {
            ring0 + (t % nt) + (k - 1) * nt
        }
    };
    let mut ring_pts = vec![[0.0; 2]; nt * m];
    for t in 0..n {
        let eta = -1.0 + 2.0 * t as f64 / n as f64;
        let c = core_point(a, beta, 1.0, eta);
        let phi = -FRAC_PI_4 + FRAC_PI_2 * t as f64 / n as f64;
        let o = [rj * phi.cos(), rj * phi.sin()];
        let d0 = if t == 0 {
            unit([1.0, -1.0])
        } else {
            let cd = unit(core_dxi_at_edge(a, beta, eta));
            let rd = unit(o);
            let w = RING_START_BLEND;
            unit([(1.0 - w) * cd[0] + w * rd[0], (1.0 - w) * cd[1] + w * rd[1]])
        };
        let curve = Hermite::new(c, d0, RING_START_TANGENT, o, unit(o), RING_END_TANGENT);
        for (k, &s) in ring_s.iter().enumerate().skip(1) {
            let q = if k == m {
                o
            } else {
                curve.at_length_fraction(s)
            };
            for b in 0..4 {
                ring_pts[(t + b * n) + (k - 1) * nt] = rot90(q, b);
            }
        }
    }
    pts.extend_from_slice(&ring_pts);

    let mut stator = Vec::with_capacity(n * n + nt * m);
    for j in 0..n {
        for i in 0..n {
            stator.push([
                core(i, j),
                core(i + 1, j),
                core(i + 1, j + 1),
                core(i, j + 1),
            ]);
        }
    }
    for k in 0..m {
        for t in 0..nt {
            stator.push([
                ring(t, k),
                ring(t, k + 1),
                ring(t + 1, k + 1),
                ring(t + 1, k),
            ]);
        }
    }

    // crown nodes (j, k): angle -pi/4 + 2 pi j / nc, radius from crown_s
    let nc = p.n_crown_tangential;
    let mc = p.n_crown_radial;
    let crown0 = pts.len();
    let first_layer = if p.conformal { 1 } else { 0 };
    for (k, &s) in crown_s.iter().enumerate().skip(first_layer) {
        let r = if k == mc {
            p.radius
        } else if k == 0 {
            rj
        } else {
            rj + (p.radius - rj) * s
        };
        for j in 0..nc {
            let th = -FRAC_PI_4 + 2.0 * std::f64::consts::PI * j as f64 / nc as f64;
            pts.push([r * th.cos(), r * th.sin()]);
        }
    }
    let crown = |j: usize, k: usize| {
        if p.conformal && k == 0 {
            ring(j, m)
        } else {
            crown0 + (j % nc) + (k - first_layer) * nc
        }
    };
    let mut rotor = Vec::with_capacity(nc * mc);
    for k in 0..mc {
        for j in 0..nc {
            rotor.push([
                crown(j, k),
                crown(j, k + 1),
                crown(j + 1, k + 1),
                crown(j + 1, k),
            ]);
        }
    }
    Section { pts, stator, rotor }
}

/// True when the counter-clockwise quad is strictly convex.
fn convex(pts: &[P2], q: &[usize; 4]) -> bool {
    (0..4).all(|i| {
        let a = pts[q[i]];
        let b = pts[q[(i + 1) % 4]];
        let c = pts[q[(i + 2) % 4]];
        (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) > 0.0
    })
}

fn groups(g: &str) -> Dict {
    let mut d = Dict::new();
    d.set_stream(
        "inGroups",
        vec![Item::List(List::Items(vec![Item::Word(g.into())]))],
    );
    d
}

fn ami_patch(name: &str, neighbour: &str) -> PatchSpec {
    let mut extra = groups("cyclicAMI");
    extra.set_stream("matchTolerance", vec![Item::Scalar(1e-4)]);
    extra.set_stream("transform", vec![Item::Word("noOrdering".into())]);
    extra.set_stream("neighbourPatch", vec![Item::Word(neighbour.into())]);
    PatchSpec {
        name: name.into(),
        patch_type: "cyclicAMI".into(),
        extra,
    }
}

fn plain_patch(name: &str, patch_type: &str) -> PatchSpec {
    PatchSpec {
        name: name.into(),
        patch_type: patch_type.into(),
        extra: groups(patch_type),
    }
}

/// Generate the drum mesh described by `p` (see the module documentation for the geometry,
/// patches, zones and cell order).
pub fn drum_mesh(p: &DrumParams) -> Result<PolyMesh, DrumError> {
    validate(p)?;
    let sec = cross_section(p);
    let bad_cells: Vec<usize> = sec
        .stator
        .iter()
        .chain(&sec.rotor)
        .enumerate()
        .filter(|(_, q)| !convex(&sec.pts, q))
        .map(|(i, _)| i)
        .collect();
    if let Some(&first) = bad_cells.first() {
        return Err(DrumError::InvalidCells {
            count: bad_cells.len(),
            first,
        });
    }

    let np2 = sec.pts.len();
    let nl = p.layers;
    let mut points = Vec::with_capacity(np2 * (nl + 1));
    for l in 0..=nl {
        let z = if l == nl {
            p.length
        } else {
            p.length * l as f64 / nl as f64
        };
        points.extend(sec.pts.iter().map(|q| Vec3::new(q[0], q[1], z)));
    }
    let hex = |q: &[usize; 4], l: usize| {
        let lo = |i: usize| (q[i] + l * np2) as Label;
        let hi = |i: usize| (q[i] + (l + 1) * np2) as Label;
        CellShape::Hex([lo(0), lo(1), lo(2), lo(3), hi(0), hi(1), hi(2), hi(3)])
    };
    let mut cells = Vec::with_capacity((sec.stator.len() + sec.rotor.len()) * nl);
    for l in 0..nl {
        cells.extend(sec.stator.iter().map(|q| hex(q, l)));
    }
    let n_stator = cells.len();
    for l in 0..nl {
        cells.extend(sec.rotor.iter().map(|q| hex(q, l)));
    }
    let n_cells = cells.len();

    let end_type = match p.end_caps {
        EndCaps::Empty => "empty",
        EndCaps::Wall => "wall",
    };
    let mut patches = vec![plain_patch("wall", "wall")];
    if !p.conformal {
        patches.push(ami_patch("AMI1", "AMI2"));
        patches.push(ami_patch("AMI2", "AMI1"));
    }
    let front = patches.len();
    patches.push(plain_patch("front", end_type));
    patches.push(plain_patch("back", end_type));
    let n_patches = patches.len();

    let ztol = 1e-9 * p.length;
    let r_mid = 0.5 * (p.radius + p.joining_radius);
    let (length, conformal) = (p.length, p.conformal);
    let classify = |cell: usize, _f: &[Label], c: Vec3| -> usize {
        if (c.z - length).abs() < ztol {
            front
        } else if c.z.abs() < ztol {
            front + 1
        } else if cell >= n_stator {
            if c.x.hypot(c.y) > r_mid {
                0
            } else if conformal {
                n_patches // impossible: the builder reports it
            } else {
                1
            }
        } else if conformal {
            n_patches
        } else {
            2
        }
    };
    let zones = vec![
        (
            "rotor".to_string(),
            (n_stator as Label..n_cells as Label).collect(),
        ),
        ("stator".to_string(), (0..n_stator as Label).collect()),
    ];
    Ok(build(points, &cells, patches, classify, zones)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::builder::face_area_centre;
    use std::f64::consts::PI;

    /// Area of the regular `n`-gon inscribed in a circle of radius `r`.
    fn polygon_area(n: usize, r: f64) -> f64 {
        0.5 * n as f64 * r * r * (2.0 * PI / n as f64).sin()
    }

    /// OpenFOAM's face centres and area vectors (triangles about the point average).
    fn face_geometry(m: &PolyMesh) -> (Vec<Vec3>, Vec<Vec3>) {
        (0..m.n_faces())
            .map(|f| {
                let pts: Vec<Vec3> = m.face(f).iter().map(|&i| m.points[i as usize]).collect();
                let c0 = pts.iter().fold(Vec3::zeros(), |a, p| a + p) / pts.len() as f64;
                let (mut sn, mut sa, mut sac) = (Vec3::zeros(), 0.0, Vec3::zeros());
                for i in 0..pts.len() {
                    let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                    let n = (b - a).cross(&(c0 - a));
                    sn += n;
                    sa += n.norm();
                    sac += n.norm() * (a + b + c0);
                }
                (sac / (3.0 * sa), 0.5 * sn)
            })
            .unzip()
    }

    /// OpenFOAM's cell centres and volumes (pyramids on the faces about the average of the
    /// face centres).
    fn cell_geometry(m: &PolyMesh, fc: &[Vec3], fs: &[Vec3]) -> (Vec<Vec3>, Vec<f64>) {
        let nc = m.n_cells;
        let nif = m.n_internal_faces();
        let mut est = vec![Vec3::zeros(); nc];
        let mut cnt = vec![0.0; nc];
        for f in 0..m.n_faces() {
            est[m.owner[f] as usize] += fc[f];
            cnt[m.owner[f] as usize] += 1.0;
            if f < nif {
                est[m.neighbour[f] as usize] += fc[f];
                cnt[m.neighbour[f] as usize] += 1.0;
            }
        }
        for c in 0..nc {
            est[c] /= cnt[c];
        }
        let mut cc = vec![Vec3::zeros(); nc];
        let mut vol = vec![0.0; nc];
        let mut add = |c: usize, v: f64, e: Vec3, f: usize| {
            cc[c] += v * (0.75 * fc[f] + 0.25 * e);
            vol[c] += v;
        };
        for f in 0..m.n_faces() {
            let o = m.owner[f] as usize;
            add(o, fs[f].dot(&(fc[f] - est[o])), est[o], f);
            if f < nif {
                let n = m.neighbour[f] as usize;
                add(n, fs[f].dot(&(est[n] - fc[f])), est[n], f);
            }
        }
        for c in 0..nc {
            cc[c] /= vol[c];
            vol[c] /= 3.0;
        }
        (cc, vol)
    }

    /// Maximum non-orthogonality (degrees) and skewness, as checkMesh computes them.
    fn quality(m: &PolyMesh) -> (f64, f64) {
        let (fc, fs) = face_geometry(m);
        let (cc, _) = cell_geometry(m, &fc, &fs);
        let (mut non_orth, mut skew) = (0.0f64, 0.0f64);
        for f in 0..m.n_faces() {
            let (o, s) = (cc[m.owner[f] as usize], fs[f]);
            let cpf = fc[f] - o;
            let d = if f < m.n_internal_faces() {
                let d = cc[m.neighbour[f] as usize] - o;
                let cos = (d.dot(&s) / (d.norm() * s.norm())).clamp(-1.0, 1.0);
                non_orth = non_orth.max(cos.acos().to_degrees());
                d
            } else {
                let nh = s / s.norm();
                nh * nh.dot(&cpf)
            };
            let sv = cpf - (s.dot(&cpf) / s.dot(&d)) * d;
            let svh = sv / (sv.norm() + 1e-300);
            let fd = m
                .face(f)
                .iter()
                .map(|&p| svh.dot(&(m.points[p as usize] - fc[f])).abs())
                .fold(0.2 * d.norm(), f64::max);
            skew = skew.max(sv.norm() / fd);
        }
        (non_orth, skew)
    }

    fn patch<'a>(m: &'a PolyMesh, name: &str) -> &'a crate::mesh::poly_mesh::Patch {
        &m.patches[m
            .patch_index(name)
            .unwrap_or_else(|| panic!("no patch {name}"))]
    }

    fn zone_volume(m: &PolyMesh, vol: &[f64], zone: &str) -> f64 {
        m.cell_zone(zone)
            .unwrap()
            .labels
            .iter()
            .map(|&c| vol[c as usize])
            .sum()
    }

    #[test]
    fn default_counts_patches_and_zones() {
        let m = drum_mesh(&DrumParams::default()).unwrap();
        assert_eq!(m.n_cells, 5120);
        assert_eq!(
            m.n_faces(),
            m.n_internal_faces() + 160 + 160 + 128 + 2 * 5120
        );
        assert_eq!(
            2 * m.n_internal_faces() + m.n_faces() - m.n_internal_faces(),
            6 * 5120
        );
        let names: Vec<&str> = m.patches.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["wall", "AMI1", "AMI2", "front", "back"]);
        for (name, ty, size) in [
            ("wall", "wall", 160),
            ("AMI1", "cyclicAMI", 160),
            ("AMI2", "cyclicAMI", 128),
            ("front", "empty", 5120),
            ("back", "empty", 5120),
        ] {
            let p = patch(&m, name);
            assert_eq!((p.patch_type.as_str(), p.size), (ty, size), "patch {name}");
            assert_eq!(p.groups(), [ty]);
        }
        let rotor = m.cell_zone("rotor").unwrap();
        let stator = m.cell_zone("stator").unwrap();
        assert_eq!(rotor.labels, (3840..5120).collect::<Vec<Label>>());
        assert_eq!(stator.labels, (0..3840).collect::<Vec<Label>>());
        // AMI1 faces belong to rotor cells, AMI2 faces to stator cells
        assert!(patch(&m, "AMI1").range().all(|f| m.owner[f] >= 3840));
        assert!(patch(&m, "AMI2").range().all(|f| m.owner[f] < 3840));
        assert!(patch(&m, "wall").range().all(|f| m.owner[f] >= 3840));
        // no internal face joins the two zones
        for f in 0..m.n_internal_faces() {
            assert_eq!(m.owner[f] < 3840, m.neighbour[f] < 3840);
        }
    }

    #[test]
    fn ami_entries_as_openfoam_writes_them() {
        let m = drum_mesh(&DrumParams::default()).unwrap();
        for (name, nb) in [("AMI1", "AMI2"), ("AMI2", "AMI1")] {
            let e = &patch(&m, name).extra;
            let keys: Vec<&str> = e.keys().collect();
            assert_eq!(
                keys,
                ["inGroups", "matchTolerance", "transform", "neighbourPatch"]
            );
            assert_eq!(e.word_list("inGroups").unwrap(), ["cyclicAMI"]);
            assert_eq!(e.scalar("matchTolerance"), Some(1e-4));
            assert_eq!(e.word("transform").as_deref(), Some("noOrdering"));
            assert_eq!(e.word("neighbourPatch").as_deref(), Some(nb));
        }
    }

    #[test]
    fn volumes_positive_and_exact() {
        let p = DrumParams::default();
        let m = drum_mesh(&p).unwrap();
        let (fc, fs) = face_geometry(&m);
        let (_, vol) = cell_geometry(&m, &fc, &fs);
        assert!(vol.iter().all(|&v| v > 0.0));
        let stator = polygon_area(128, p.joining_radius) * p.length;
        let rotor = (polygon_area(160, p.radius) - polygon_area(160, p.joining_radius)) * p.length;
        let vs = zone_volume(&m, &vol, "stator");
        let vr = zone_volume(&m, &vol, "rotor");
        assert!((vs - stator).abs() <= 1e-12 * stator, "{vs} vs {stator}");
        assert!((vr - rotor).abs() <= 1e-12 * rotor, "{vr} vs {rotor}");
        let total: f64 = vol.iter().sum();
        assert!((total - stator - rotor).abs() <= 1e-12 * total);
    }

    #[test]
    fn cells_closed_and_faces_oriented() {
        let m = drum_mesh(&DrumParams::default()).unwrap();
        let mut sum = vec![Vec3::zeros(); m.n_cells];
        let mut mag = vec![0.0; m.n_cells];
        let (_, fs) = face_geometry(&m);
        let (fc, _) = face_geometry(&m);
        let (cc, _) = cell_geometry(&m, &fc, &fs);
        for f in 0..m.n_faces() {
            let (s, c) = face_area_centre(&m.points, m.face(f));
            let o = m.owner[f] as usize;
            sum[o] += s;
            mag[o] += s.norm();
            // outward from the owner
            assert!(s.dot(&(c - cc[o])) > 0.0, "face {f}");
            if f < m.n_internal_faces() {
                let n = m.neighbour[f] as usize;
                assert!(m.owner[f] < m.neighbour[f]);
                sum[n] -= s;
                mag[n] += s.norm();
            }
        }
        for c in 0..m.n_cells {
            assert!(sum[c].norm() <= 1e-13 * mag[c], "cell {c} open: {}", sum[c]);
        }
    }

    #[test]
    fn interface_and_wall_points_on_their_circles() {
        let p = DrumParams::default();
        let m = drum_mesh(&p).unwrap();
        let pts_of = |name: &str| {
            let mut v: Vec<Label> = patch(&m, name)
                .range()
                .flat_map(|f| m.face(f).to_vec())
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let r = |i: &Label| m.points[*i as usize].xy().norm();
        for (name, radius, n) in [
            ("AMI1", p.joining_radius, 320),
            ("AMI2", p.joining_radius, 256),
            ("wall", p.radius, 320),
        ] {
            let v = pts_of(name);
            assert_eq!(v.len(), n, "{name}");
            for i in &v {
                assert!((r(i) - radius).abs() <= 1e-14, "{name}: {}", r(i) - radius);
            }
        }
        let (a1, a2) = (pts_of("AMI1"), pts_of("AMI2"));
        assert!(a1.iter().all(|i| a2.binary_search(i).is_err()));
        // every other point is strictly inside its part
        let on_circle: Vec<Label> = [a1, a2, pts_of("wall")].concat();
        for (i, q) in m.points.iter().enumerate() {
            if !on_circle.contains(&(i as Label)) {
                let rr = q.xy().norm();
                assert!(rr < p.radius && (rr - p.joining_radius).abs() > 1e-6);
            }
        }
    }

    #[test]
    fn default_quality_matches_checkmesh_figures() {
        let m = drum_mesh(&DrumParams::default()).unwrap();
        let (non_orth, skew) = quality(&m);
        // checkMesh (OpenFOAM 1912) on this mesh: Max 19.75 deg, skewness 0.567
        assert!(non_orth < 20.0, "non-orthogonality {non_orth}");
        assert!(skew < 0.6, "skewness {skew}");
        // resolution scaled by 1/2 and 2: still a good mesh
        for f in [0.5, 2.0] {
            let s = |n: usize| ((n as f64 * f).round() as usize).max(1);
            let d = DrumParams::default();
            let q = DrumParams {
                n_core: s(d.n_core),
                n_ring: s(d.n_ring),
                n_crown_tangential: s(d.n_crown_tangential),
                n_crown_radial: s(d.n_crown_radial),
                ..d
            };
            let (no, sk) = quality(&drum_mesh(&q).unwrap());
            assert!(no < 25.0 && sk < 0.8, "scale {f}: {no} {sk}");
        }
    }

    #[test]
    fn conformal_variant() {
        let p = DrumParams::conformal();
        let m = drum_mesh(&p).unwrap();
        assert_eq!(m.n_cells, 5120);
        assert_eq!(m.cell_zone("rotor").unwrap().labels.len(), 1280);
        assert_eq!(m.cell_zone("stator").unwrap().labels.len(), 3840);
        let names: Vec<&str> = m.patches.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["wall", "front", "back"]);
        assert!(m.patches.iter().all(|p| p.patch_type != "cyclicAMI"));
        assert_eq!(patch(&m, "wall").size, 128);
        // 128 internal faces join the zones
        let joined = (0..m.n_internal_faces())
            .filter(|&f| (m.owner[f] < 3840) != (m.neighbour[f] < 3840))
            .count();
        assert_eq!(joined, 128);
        let (fc, fs) = face_geometry(&m);
        let (_, vol) = cell_geometry(&m, &fc, &fs);
        assert!(vol.iter().all(|&v| v > 0.0));
        let exact = polygon_area(128, p.radius) * p.length;
        let total: f64 = vol.iter().sum();
        assert!((total - exact).abs() <= 1e-12 * exact);
        let (no, sk) = quality(&m);
        assert!(no < 20.0 && sk < 0.6, "{no} {sk}");
    }

    #[test]
    fn three_d_variant() {
        let p = DrumParams::three_d(0.1, 3);
        let m = drum_mesh(&p).unwrap();
        assert_eq!(m.n_cells, 15360);
        assert_eq!(m.cell_zone("rotor").unwrap().labels.len(), 3840);
        assert_eq!(m.cell_zone("stator").unwrap().labels.len(), 11520);
        for (name, ty, size) in [
            ("wall", "wall", 480),
            ("AMI1", "cyclicAMI", 480),
            ("AMI2", "cyclicAMI", 384),
            ("front", "wall", 5120),
            ("back", "wall", 5120),
        ] {
            let q = patch(&m, name);
            assert_eq!((q.patch_type.as_str(), q.size), (ty, size), "patch {name}");
        }
        let (fc, fs) = face_geometry(&m);
        for f in patch(&m, "front").range() {
            assert!((fc[f].z - 0.1).abs() < 1e-15);
            assert!(fs[f].z > 0.0);
        }
        for f in patch(&m, "back").range() {
            assert!(fc[f].z.abs() < 1e-15);
            assert!(fs[f].z < 0.0);
        }
        let (_, vol) = cell_geometry(&m, &fc, &fs);
        let exact = (polygon_area(128, p.joining_radius) + polygon_area(160, p.radius)
            - polygon_area(160, p.joining_radius))
            * p.length;
        let total: f64 = vol.iter().sum();
        assert!((total - exact).abs() <= 1e-12 * exact);
        // the conformal 3-D drum
        let c = DrumParams {
            conformal: true,
            n_crown_tangential: 128,
            n_crown_radial: 10,
            ..DrumParams::three_d(0.2, 4)
        };
        let m = drum_mesh(&c).unwrap();
        assert_eq!(m.n_cells, 4 * 5120);
        assert_eq!(m.patches.len(), 3);
        assert_eq!(patch(&m, "wall").size, 4 * 128);
    }

    #[test]
    fn custom_resolution_counts() {
        let p = DrumParams {
            n_core: 8,
            n_ring: 5,
            n_crown_tangential: 48,
            n_crown_radial: 3,
            ..Default::default()
        };
        let m = drum_mesh(&p).unwrap();
        assert_eq!(m.n_cells, 64 + 4 * 8 * 5 + 48 * 3);
        assert_eq!(patch(&m, "AMI1").size, 48);
        assert_eq!(patch(&m, "AMI2").size, 32);
        assert_eq!(patch(&m, "wall").size, 48);
    }

    #[test]
    fn invalid_parameters_are_reported() {
        let d = DrumParams::default;
        let name_of = |p: DrumParams| match drum_mesh(&p) {
            Err(DrumError::BadParameter { name, .. }) => name,
            other => panic!("expected BadParameter, got {other:?}"),
        };
        assert_eq!(
            name_of(DrumParams {
                joining_radius: 0.12,
                ..d()
            }),
            "joining_radius"
        );
        assert_eq!(
            name_of(DrumParams {
                radius: f64::NAN,
                ..d()
            }),
            "radius"
        );
        assert_eq!(name_of(DrumParams { n_core: 1, ..d() }), "n_core");
        assert_eq!(name_of(DrumParams { n_ring: 0, ..d() }), "n_ring");
        assert_eq!(
            name_of(DrumParams {
                n_crown_radial: 0,
                ..d()
            }),
            "n_crown_radial"
        );
        assert_eq!(
            name_of(DrumParams {
                core_fraction: 0.8,
                ..d()
            }),
            "core_fraction"
        );
        assert_eq!(
            name_of(DrumParams {
                core_bulge: -0.1,
                ..d()
            }),
            "core_bulge"
        );
        assert_eq!(
            name_of(DrumParams {
                ring_grading: Some(0.0),
                ..d()
            }),
            "ring_grading"
        );
        assert_eq!(name_of(DrumParams { layers: 3, ..d() }), "layers");
        assert_eq!(
            name_of(DrumParams {
                length: -1.0,
                ..d()
            }),
            "length"
        );
        // conformal needs matching counts
        let e = drum_mesh(&DrumParams {
            conformal: true,
            ..d()
        })
        .unwrap_err();
        assert!(
            e.to_string().contains("n_crown_tangential") && e.to_string().contains("128"),
            "{e}"
        );
    }

    #[test]
    fn convexity_check_and_grading_helpers() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.8, 0.2]];
        assert!(convex(&pts, &[0, 1, 2, 3]));
        assert!(!convex(&pts, &[0, 3, 2, 1])); // clockwise
        assert!(!convex(&pts, &[0, 1, 2, 4])); // re-entrant
        let s = graded(10, 3.0);
        let (first, last) = (s[1] - s[0], s[10] - s[9]);
        assert!((last / first - 3.0).abs() < 1e-12 && s[10] == 1.0);
        let g = ratio_for_last_fraction(10, 0.2);
        let s = graded(10, g);
        assert!((s[10] - s[9] - 0.2).abs() < 1e-12);
        assert_eq!(ratio_for_last_fraction(1, 0.5), 1.0);
    }
}
