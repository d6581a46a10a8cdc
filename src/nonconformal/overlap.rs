//! Geometric overlap engine for non-conformal interfaces (knows nothing of finite volumes).
//!
//! Two sets of faces (`source`, `target`), each a polygon in 3-D lying on (or close to) a
//! surface of revolution about an axis, are mapped to a parameter plane and intersected
//! there:
//!
//! * **cylindrical** faces (normal nearly perpendicular to the axis): (u, v) = (R_ref θ, a),
//!   θ the angle about the axis (unwrapped along each polygon, shifted by 2π as needed to meet
//!   its candidates), a the axial coordinate, R_ref the mean radius of all interface points;
//! * **disc** faces (normal nearly parallel to the axis, the end caps of a 3-D rotor):
//!   (u, v) = the Cartesian coordinates in the plane perpendicular to the axis; a disc face
//!   only meets disc faces at the same axial position (within half a face size).
//!
//! In the parameter plane each overlap is the intersection of a source polygon with a target
//! polygon: the source is clipped (Sutherland–Hodgman) against the target when the target is
//! convex, else against each triangle of the target's fan about its vertex average. The
//! overlap area A_ij and centroid are computed with the shoelace formulas. The weights are
//! w^s_ij = A_ij / A_i and w^t_ij = A_ij / A_j with A_i, A_j the parameter-plane areas of the
//! faces, so Σ_j w^s_ij = 1 exactly (to round-off) wherever the target faces tile the source
//! face, and conversely: two faceted approximations of the same cylinder (different chords)
//! map to exactly matching parameter domains, which is why the parameter plane rather than
//! the 3-D facets is intersected. Candidate pairs come from a uniform bin grid over the
//! parameter plane (O(N) overall).

use crate::mesh::Vec3;
use thiserror::Error;

/// Errors of the overlap engine.
#[derive(Debug, Error, PartialEq)]
pub enum OverlapError {
    /// A face whose normal is neither nearly perpendicular nor nearly parallel to the axis.
    #[error("{side} face {face}: its normal makes {angle_deg:.1} degrees with the rotation axis; an interface face must lie on a cylinder about the axis (90 degrees) or on a plane perpendicular to it (0 degrees)")]
    NotOnSurfaceOfRevolution {
        /// `source` or `target`
        side: &'static str,
        /// index within its set
        face: usize,
        /// angle between the face normal and the axis
        angle_deg: f64,
    },
    /// A face of zero area, or one touching the axis.
    #[error("{side} face {face} is degenerate (zero area, or on the rotation axis)")]
    Degenerate {
        /// `source` or `target`
        side: &'static str,
        /// index within its set
        face: usize,
    },
    /// The axis vector is zero.
    #[error("the rotation axis is the zero vector")]
    ZeroAxis,
}

/// A cylindrical frame: origin, unit axis and two unit vectors completing it.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// A point on the axis.
    pub origin: Vec3,
    /// Unit axis.
    pub axis: Vec3,
    e1: Vec3,
    e2: Vec3,
}

impl Frame {
    /// The frame of the axis through `origin` along `axis` (any length but zero).
    pub fn new(origin: Vec3, axis: Vec3) -> Result<Self, OverlapError> {
        let n = axis.norm();
        if n < 1e-300 || !n.is_finite() {
            return Err(OverlapError::ZeroAxis);
        }
        let a = axis / n;
        let t = if a.x.abs() < 0.9 {
            Vec3::new(1.0, 0.0, 0.0)
        } else {
            Vec3::new(0.0, 1.0, 0.0)
        };
        let e1 = (t - a * a.dot(&t)).normalize();
        let e2 = a.cross(&e1);
        Ok(Frame {
            origin,
            axis: a,
            e1,
            e2,
        })
    }
    /// (radius, angle in (−π, π], axial coordinate) of a point.
    #[inline]
    pub fn cylindrical(&self, p: &Vec3) -> (f64, f64, f64) {
        let d = p - self.origin;
        let x = d.dot(&self.e1);
        let y = d.dot(&self.e2);
        (x.hypot(y), y.atan2(x), d.dot(&self.axis))
    }
    /// Unit radial direction at angle `theta`.
    #[inline]
    pub fn radial(&self, theta: f64) -> Vec3 {
        self.e1 * theta.cos() + self.e2 * theta.sin()
    }
    /// In-plane Cartesian coordinates (e1, e2) of a point.
    #[inline]
    pub fn planar(&self, p: &Vec3) -> (f64, f64) {
        let d = p - self.origin;
        (d.dot(&self.e1), d.dot(&self.e2))
    }
    /// The 3-D point with in-plane coordinates (u, v) and axial coordinate `a`.
    #[inline]
    pub fn from_planar(&self, u: f64, v: f64, a: f64) -> Vec3 {
        self.origin + self.e1 * u + self.e2 * v + self.axis * a
    }
}

/// Which parameterisation a face uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// On a cylinder about the axis: (R_ref θ, a).
    Cylinder,
    /// On a plane perpendicular to the axis at this axial coordinate: (x, y).
    Disc(f64),
}

/// A face mapped to the parameter plane.
#[derive(Debug, Clone)]
pub struct ParamFace {
    /// Family.
    pub family: Family,
    /// Counter-clockwise polygon in the parameter plane.
    pub poly: Vec<[f64; 2]>,
    /// Parameter-plane area.
    pub area: f64,
    /// Bounding box (min u, min v, max u, max v).
    pub bbox: [f64; 4],
    /// Square root of the area (a length scale).
    pub size: f64,
}

/// One overlap of a source face with a target face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    /// Source face.
    pub source: u32,
    /// Target face.
    pub target: u32,
    /// Parameter-plane area of the overlap.
    pub area: f64,
    /// Centroid in the parameter plane (in the source face's unwrapping).
    pub centroid: [f64; 2],
}

/// All overlaps and per-face weight sums.
#[derive(Debug, Clone, Default)]
pub struct Overlaps {
    /// Overlapping pairs, sorted by source then target.
    pub pairs: Vec<Overlap>,
    /// Parameter-plane area of each source face.
    pub source_area: Vec<f64>,
    /// Parameter-plane area of each target face.
    pub target_area: Vec<f64>,
    /// Σ_j w^s_ij per source face.
    pub source_sum: Vec<f64>,
    /// Σ_i w^t_ij per target face.
    pub target_sum: Vec<f64>,
    /// R_ref of the cylindrical parameterisation.
    pub r_ref: f64,
}

impl Overlaps {
    /// (min, max) of the source weight sums (1, 1 when empty).
    pub fn source_range(&self) -> (f64, f64) {
        min_max(&self.source_sum)
    }
    /// (min, max) of the target weight sums.
    pub fn target_range(&self) -> (f64, f64) {
        min_max(&self.target_sum)
    }
}

fn min_max(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (1.0, 1.0);
    }
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Shoelace area (positive for counter-clockwise) and centroid.
pub fn area_centroid(poly: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let n = poly.len();
    if n < 3 {
        return (0.0, [0.0, 0.0]);
    }
    // relative to the first point, for round-off
    let o = poly[0];
    let mut a2 = 0.0;
    let mut cx = 0.0;
    let mut cy = 0.0;
    for i in 1..n - 1 {
        let p = [poly[i][0] - o[0], poly[i][1] - o[1]];
        let q = [poly[i + 1][0] - o[0], poly[i + 1][1] - o[1]];
        let c = p[0] * q[1] - p[1] * q[0];
        a2 += c;
        cx += c * (p[0] + q[0]);
        cy += c * (p[1] + q[1]);
    }
    let a = 0.5 * a2;
    if a2.abs() < 1e-300 {
        let mut m = [0.0, 0.0];
        for p in poly {
            m[0] += p[0] / n as f64;
            m[1] += p[1] / n as f64;
        }
        return (a, m);
    }
    (a, [o[0] + cx / (3.0 * a2), o[1] + cy / (3.0 * a2)])
}

fn is_convex_ccw(poly: &[[f64; 2]]) -> bool {
    let n = poly.len();
    (0..n).all(|i| {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let c = poly[(i + 2) % n];
        (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) >= 0.0
    })
}

/// Sutherland–Hodgman: clip `subject` against the convex counter-clockwise polygon `clip`.
/// `buf` is scratch space; the result is left in `out`.
fn clip_convex(
    subject: &[[f64; 2]],
    clip: &[[f64; 2]],
    out: &mut Vec<[f64; 2]>,
    buf: &mut Vec<[f64; 2]>,
) {
    out.clear();
    out.extend_from_slice(subject);
    let m = clip.len();
    for e in 0..m {
        if out.is_empty() {
            return;
        }
        let a = clip[e];
        let b = clip[(e + 1) % m];
        let side = |p: &[f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        std::mem::swap(out, buf);
        out.clear();
        let n = buf.len();
        for i in 0..n {
            let p = buf[i];
            let q = buf[(i + 1) % n];
            let sp = side(&p);
            let sq = side(&q);
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
}

/// Map faces (each a list of 3-D points, any orientation) to the parameter plane.
/// `r_ref` is the radius that turns angles into lengths.
pub fn parameterise(
    frame: &Frame,
    faces: &[Vec<Vec3>],
    r_ref: f64,
    side: &'static str,
) -> Result<Vec<ParamFace>, OverlapError> {
    let mut out = Vec::with_capacity(faces.len());
    for (i, f) in faces.iter().enumerate() {
        let (c, s) = crate::mesh::geometry::face_centre_area_of(f);
        let ms = s.norm();
        if f.len() < 3 || ms < 1e-300 {
            return Err(OverlapError::Degenerate { side, face: i });
        }
        let cos = (s.dot(&frame.axis) / ms).abs();
        let mut poly: Vec<[f64; 2]>;
        let family;
        if cos < 0.2 {
            family = Family::Cylinder;
            poly = Vec::with_capacity(f.len());
            let mut prev = 0.0;
            for (k, p) in f.iter().enumerate() {
                let (r, mut th, a) = frame.cylindrical(p);
                if r < 1e-12 * r_ref {
                    return Err(OverlapError::Degenerate { side, face: i });
                }
                if k > 0 {
                    while th - prev > std::f64::consts::PI {
                        th -= TWO_PI;
                    }
                    while prev - th > std::f64::consts::PI {
                        th += TWO_PI;
                    }
                }
                prev = th;
                poly.push([r_ref * th, a]);
            }
            // shift so that the vertex average lies in [0, 2π R_ref)
            let mean = poly.iter().map(|p| p[0]).sum::<f64>() / poly.len() as f64;
            let shift = (mean / (TWO_PI * r_ref)).floor() * TWO_PI * r_ref;
            for p in &mut poly {
                p[0] -= shift;
            }
        } else if cos > 0.8 {
            let (_, _, a) = frame.cylindrical(&c);
            family = Family::Disc(a);
            poly = f
                .iter()
                .map(|p| {
                    let (u, v) = frame.planar(p);
                    [u, v]
                })
                .collect();
        } else {
            return Err(OverlapError::NotOnSurfaceOfRevolution {
                side,
                face: i,
                angle_deg: cos.acos().to_degrees(),
            });
        }
        let (mut area, _) = area_centroid(&poly);
        if area < 0.0 {
            poly.reverse();
            area = -area;
        }
        if area < 1e-300 {
            return Err(OverlapError::Degenerate { side, face: i });
        }
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &poly {
            bbox[0] = bbox[0].min(p[0]);
            bbox[1] = bbox[1].min(p[1]);
            bbox[2] = bbox[2].max(p[0]);
            bbox[3] = bbox[3].max(p[1]);
        }
        out.push(ParamFace {
            family,
            poly,
            area,
            bbox,
            size: area.sqrt(),
        });
    }
    Ok(out)
}

/// Mean distance of the points of `faces` from the axis.
pub fn mean_radius(frame: &Frame, faces: &[&[Vec<Vec3>]]) -> f64 {
    let mut s = 0.0;
    let mut n = 0usize;
    for set in faces {
        for f in set.iter() {
            for p in f {
                s += frame.cylindrical(p).0;
                n += 1;
            }
        }
    }
    if n == 0 {
        1.0
    } else {
        s / n as f64
    }
}

/// Uniform bins over the parameter plane of one family.
#[derive(Debug, Clone)]
struct Bins {
    u0: f64,
    v0: f64,
    du: f64,
    dv: f64,
    nu: usize,
    nv: usize,
    /// wrap in u with period `nu` bins (cylinder)
    periodic: bool,
    offsets: Vec<usize>,
    items: Vec<u32>,
}

impl Bins {
    fn new(faces: &[ParamFace], members: &[u32], periodic_len: Option<f64>) -> Bins {
        let mut bb = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut mean_size = 0.0;
        for &j in members {
            let f = &faces[j as usize];
            bb[0] = bb[0].min(f.bbox[0]);
            bb[1] = bb[1].min(f.bbox[1]);
            bb[2] = bb[2].max(f.bbox[2]);
            bb[3] = bb[3].max(f.bbox[3]);
            mean_size += f.size;
        }
        let n = members.len().max(1);
        mean_size /= n as f64;
        let mean_size = mean_size.max(1e-300);
        let (u0, ulen) = match periodic_len {
            Some(l) => (0.0, l),
            None => (bb[0], (bb[2] - bb[0]).max(mean_size)),
        };
        let vlen = (bb[3] - bb[1]).max(mean_size);
        let nu = ((ulen / mean_size).ceil() as usize).clamp(1, 4 * n + 1);
        let nv = ((vlen / mean_size).ceil() as usize).clamp(1, 4 * n + 1);
        let mut b = Bins {
            u0,
            v0: bb[1],
            du: ulen / nu as f64,
            dv: vlen / nv as f64,
            nu,
            nv,
            periodic: periodic_len.is_some(),
            offsets: vec![0; nu * nv + 1],
            items: vec![],
        };
        let mut cells: Vec<(usize, u32)> = Vec::new();
        for &j in members {
            let f = &faces[j as usize];
            b.for_cells(f.bbox, |c| cells.push((c, j)));
        }
        for &(c, _) in &cells {
            b.offsets[c + 1] += 1;
        }
        for c in 0..nu * nv {
            b.offsets[c + 1] += b.offsets[c];
        }
        let mut fill = b.offsets.clone();
        b.items = vec![0; cells.len()];
        for (c, j) in cells {
            b.items[fill[c]] = j;
            fill[c] += 1;
        }
        b
    }

    fn for_cells(&self, bbox: [f64; 4], mut f: impl FnMut(usize)) {
        let iu0 = ((bbox[0] - self.u0) / self.du).floor() as i64;
        let iu1 = ((bbox[2] - self.u0) / self.du).floor() as i64;
        let iv0 = (((bbox[1] - self.v0) / self.dv).floor() as i64).clamp(0, self.nv as i64 - 1);
        let iv1 = (((bbox[3] - self.v0) / self.dv).floor() as i64).clamp(0, self.nv as i64 - 1);
        let nu = self.nu as i64;
        let (iu0, iu1) = if self.periodic {
            if iu1 - iu0 + 1 >= nu {
                (0, nu - 1)
            } else {
                (iu0, iu1)
            }
        } else {
            (iu0.clamp(0, nu - 1), iu1.clamp(0, nu - 1))
        };
        for iu in iu0..=iu1 {
            let iu = iu.rem_euclid(nu) as usize;
            for iv in iv0..=iv1 {
                f(iu * self.nv + iv as usize);
            }
        }
    }
}

/// Intersect every source face with the target faces.
pub fn overlaps(
    frame: &Frame,
    source: &[Vec<Vec3>],
    target: &[Vec<Vec3>],
) -> Result<Overlaps, OverlapError> {
    overlaps_with(frame, source, &Target::new(frame, target)?)
}

/// The target side of [`overlaps`], prepared once for any number of source positions (a
/// static stator against a rotor re-matched every step): faces mapped to the parameter
/// plane with the reference radius of the target's points, binned, and cut into convex
/// pieces.
#[derive(Debug, Clone)]
pub struct Target {
    r_ref: f64,
    tp: Vec<ParamFace>,
    cyl_bins: Bins,
    disc_bins: Bins,
    pieces: Vec<Vec<Vec<[f64; 2]>>>,
}

impl Target {
    /// Prepare the target faces (polygons, as [`overlaps`] takes them).
    pub fn new(frame: &Frame, target: &[Vec<Vec3>]) -> Result<Self, OverlapError> {
        let r_ref = mean_radius(frame, &[target]);
        let tp = parameterise(frame, target, r_ref, "target")?;
        let period = TWO_PI * r_ref;
        let cyl: Vec<u32> = (0..tp.len() as u32)
            .filter(|&j| tp[j as usize].family == Family::Cylinder)
            .collect();
        let disc: Vec<u32> = (0..tp.len() as u32)
            .filter(|&j| matches!(tp[j as usize].family, Family::Disc(_)))
            .collect();
        let cyl_bins = Bins::new(&tp, &cyl, Some(period));
        let disc_bins = Bins::new(&tp, &disc, None);
        // convex decomposition of the targets
        let pieces: Vec<Vec<Vec<[f64; 2]>>> = tp
            .iter()
            .map(|t| {
                if is_convex_ccw(&t.poly) {
                    vec![t.poly.clone()]
                } else {
                    let n = t.poly.len() as f64;
                    let c = t
                        .poly
                        .iter()
                        .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
                    (0..t.poly.len())
                        .map(|k| vec![t.poly[k], t.poly[(k + 1) % t.poly.len()], c])
                        .filter(|tri| area_centroid(tri).0 > 0.0)
                        .collect()
                }
            })
            .collect();
        Ok(Target {
            r_ref,
            tp,
            cyl_bins,
            disc_bins,
            pieces,
        })
    }

    /// Number of target faces.
    pub fn len(&self) -> usize {
        self.tp.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.tp.is_empty()
    }
}

/// [`overlaps`] of `source` with a prepared target (the parameter plane's reference radius
/// is the target's).
pub fn overlaps_with(
    frame: &Frame,
    source: &[Vec<Vec3>],
    target: &Target,
) -> Result<Overlaps, OverlapError> {
    let Target {
        r_ref,
        tp,
        cyl_bins,
        disc_bins,
        pieces,
    } = target;
    let r_ref = *r_ref;
    let sp = parameterise(frame, source, r_ref, "source")?;
    let period = TWO_PI * r_ref;
    let mut res = Overlaps {
        source_area: sp.iter().map(|f| f.area).collect(),
        target_area: tp.iter().map(|f| f.area).collect(),
        source_sum: vec![0.0; sp.len()],
        target_sum: vec![0.0; tp.len()],
        r_ref,
        pairs: vec![],
    };
    let mut cand: Vec<u32> = Vec::new();
    let mut out = Vec::new();
    let mut buf = Vec::new();
    let mut shifted: Vec<[f64; 2]> = Vec::new();
    for (i, s) in sp.iter().enumerate() {
        cand.clear();
        match s.family {
            Family::Cylinder => cyl_bins.for_cells(s.bbox, |c| {
                cand.extend_from_slice(
                    &cyl_bins.items[cyl_bins.offsets[c]..cyl_bins.offsets[c + 1]],
                )
            }),
            Family::Disc(_) => disc_bins.for_cells(s.bbox, |c| {
                cand.extend_from_slice(
                    &disc_bins.items[disc_bins.offsets[c]..disc_bins.offsets[c + 1]],
                )
            }),
        }
        cand.sort_unstable();
        cand.dedup();
        for &j in &cand {
            let t = &tp[j as usize];
            let shifts: &[f64] = match (s.family, t.family) {
                (Family::Cylinder, Family::Cylinder) => &[0.0, -1.0, 1.0],
                (Family::Disc(a), Family::Disc(b)) => {
                    if (a - b).abs() > 0.5 * s.size.min(t.size) {
                        continue;
                    }
                    &[0.0]
                }
                _ => continue,
            };
            let mut area = 0.0;
            let mut cx = 0.0;
            let mut cy = 0.0;
            for &k in shifts {
                let du = k * period;
                if s.bbox[0] > t.bbox[2] + du || s.bbox[2] < t.bbox[0] + du {
                    continue;
                }
                if s.bbox[1] > t.bbox[3] || s.bbox[3] < t.bbox[1] {
                    continue;
                }
                for piece in &pieces[j as usize] {
                    shifted.clear();
                    shifted.extend(piece.iter().map(|p| [p[0] + du, p[1]]));
                    clip_convex(&s.poly, &shifted, &mut out, &mut buf);
                    let (a, c) = area_centroid(&out);
                    if a > 0.0 {
                        area += a;
                        cx += a * c[0];
                        cy += a * c[1];
                    }
                }
            }
            // drop slivers below round-off of the faces' areas
            if area > 1e-12 * s.area.min(t.area) {
                res.pairs.push(Overlap {
                    source: i as u32,
                    target: j,
                    area,
                    centroid: [cx / area, cy / area],
                });
                res.source_sum[i] += area / s.area;
                res.target_sum[j as usize] += area / t.area;
            }
        }
    }
    Ok(res)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(n: usize, r: f64, z0: f64, z1: f64, phase: f64, nz: usize) -> Vec<Vec<Vec3>> {
        let mut faces = vec![];
        for k in 0..nz {
            let za = z0 + (z1 - z0) * k as f64 / nz as f64;
            let zb = z0 + (z1 - z0) * (k + 1) as f64 / nz as f64;
            for i in 0..n {
                let a = phase + TWO_PI * i as f64 / n as f64;
                let b = phase + TWO_PI * (i + 1) as f64 / n as f64;
                let p = |t: f64, z: f64| Vec3::new(r * t.cos(), r * t.sin(), z);
                faces.push(vec![p(a, za), p(b, za), p(b, zb), p(a, zb)]);
            }
        }
        faces
    }

    #[test]
    fn weights_sum_to_one_on_both_sides_2d() {
        let fr = Frame::new(Vec3::zeros(), Vec3::z()).unwrap();
        for phase in [0.0, 0.1234, 1.0, 2.5, -3.0, 1e-9] {
            let s = ring(160, 0.09, 0.0, 0.01, phase, 1);
            let t = ring(97, 0.09, 0.0, 0.01, 0.0, 1);
            let o = overlaps(&fr, &s, &t).unwrap();
            let (a, b) = o.source_range();
            let (c, d) = o.target_range();
            assert!(
                (a - 1.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12,
                "{a} {b}"
            );
            assert!(
                (c - 1.0).abs() < 1e-12 && (d - 1.0).abs() < 1e-12,
                "{c} {d}"
            );
        }
    }

    #[test]
    fn weights_sum_to_one_3d_tilted_axis() {
        let axis = Vec3::new(1.0, 2.0, 3.0).normalize();
        let origin = Vec3::new(0.3, -0.2, 0.1);
        let fr = Frame::new(origin, axis).unwrap();
        // build rings in a local frame then map
        let map = |f: Vec<Vec<Vec3>>| -> Vec<Vec<Vec3>> {
            f.into_iter()
                .map(|pts| {
                    pts.into_iter()
                        .map(|p| {
                            let (u, v) = (p.x, p.y);
                            fr.from_planar(u, v, p.z)
                        })
                        .collect()
                })
                .collect()
        };
        let s = map(ring(40, 0.5, 0.0, 1.0, 0.37, 4));
        let t = map(ring(29, 0.5, 0.0, 1.0, 0.0, 3));
        let o = overlaps(&fr, &s, &t).unwrap();
        let (a, b) = o.source_range();
        let (c, d) = o.target_range();
        assert!(
            (a - 1.0).abs() < 1e-12 && (b - 1.0).abs() < 1e-12,
            "{a} {b}"
        );
        assert!(
            (c - 1.0).abs() < 1e-12 && (d - 1.0).abs() < 1e-12,
            "{c} {d}"
        );
    }

    fn annulus_disc(nr: usize, nt: usize, r0: f64, r1: f64, z: f64, phase: f64) -> Vec<Vec<Vec3>> {
        let mut faces = vec![];
        for j in 0..nr {
            let ra = r0 + (r1 - r0) * j as f64 / nr as f64;
            let rb = r0 + (r1 - r0) * (j + 1) as f64 / nr as f64;
            for i in 0..nt {
                let a = phase + TWO_PI * i as f64 / nt as f64;
                let b = phase + TWO_PI * (i + 1) as f64 / nt as f64;
                let p = |r: f64, t: f64| Vec3::new(r * t.cos(), r * t.sin(), z);
                faces.push(vec![p(ra, a), p(rb, a), p(rb, b), p(ra, b)]);
            }
        }
        faces
    }

    #[test]
    fn disc_faces_meet_only_at_their_axial_position() {
        let fr = Frame::new(Vec3::zeros(), Vec3::z()).unwrap();
        let mut s = annulus_disc(3, 40, 0.0 + 0.1, 0.5, 0.0, 0.3);
        s.extend(annulus_disc(3, 40, 0.1, 0.5, 1.0, 0.3));
        let mut t = annulus_disc(2, 33, 0.1, 0.5, 0.0, 0.0);
        t.extend(annulus_disc(2, 33, 0.1, 0.5, 1.0, 0.0));
        let o = overlaps(&fr, &s, &t).unwrap();
        // polygons (chords) of different polar divisions do not tile each other exactly:
        // the sums differ from 1 by the chord sagitta, at most about (pi/33)^2/8
        let (a, b) = o.source_range();
        assert!(a > 0.98 && b < 1.02, "{a} {b}");
        for p in &o.pairs {
            assert_eq!(p.source < 120, p.target < 66, "{p:?} crosses end caps");
        }
    }

    #[test]
    fn clip_of_squares() {
        let a = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let b = vec![[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
        let mut out = vec![];
        let mut buf = vec![];
        clip_convex(&a, &b, &mut out, &mut buf);
        let (ar, c) = area_centroid(&out);
        assert!((ar - 1.0).abs() < 1e-14);
        assert!((c[0] - 1.5).abs() < 1e-14 && (c[1] - 1.5).abs() < 1e-14);
    }

    #[test]
    fn oblique_face_is_refused() {
        let fr = Frame::new(Vec3::zeros(), Vec3::z()).unwrap();
        let f = vec![vec![
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 2.0, 1.0),
            Vec3::new(2.0, 0.0, 1.0),
        ]];
        let f2 = vec![vec![
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]];
        // a face on a cone at 45 degrees
        assert!(matches!(
            overlaps(&fr, &f, &f),
            Err(OverlapError::NotOnSurfaceOfRevolution { .. })
        ));
        assert!(matches!(
            overlaps(&fr, &f2, &f2),
            Err(OverlapError::NotOnSurfaceOfRevolution { .. })
        ));
    }
}
