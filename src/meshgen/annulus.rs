//! Annulus (Taylor–Couette) mesh generator: the gap between two coaxial cylinders about the
//! z axis, `r_inner < r < r_outer`, from `z = 0` to `z = length`, split at the joining
//! radius `r_join` into a rotor ring (cellZone `rotor`, inside) and a stator ring (cellZone
//! `stator`, outside). Points are `r (cos θ, sin θ, z)` with θ = θ₀ + 2π i/n, uniform in r.
//!
//! Non-conformal (default): the rings have their own points and tangential/axial divisions;
//! the rotor's outer faces form patch `AMI1`, the stator's inner faces `AMI2`, a
//! `cyclicAMI` pair. Conformal: one ring of `n_rotor_t` tangential cells, no interface patch
//! (both zones kept): the sliding-wall and MRF variants of the same case.
//!
//! Patches in order: `inner` (wall), `outer` (wall), [`AMI1`, `AMI2`], `front` (`z =
//! length`), `back` (`z = 0`); front/back are `empty` in 2-D (one layer) and walls in 3-D.

use crate::io::foam::{Dict, Item, List};
use crate::mesh::builder::{build, BuildError, CellShape, PatchSpec};
use crate::mesh::poly_mesh::{Label, PolyMesh, Vec3};
use std::f64::consts::PI;

/// Parameters of [`annulus_mesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnnulusParams {
    /// Inner cylinder radius.
    pub r_inner: f64,
    /// Joining radius between rotor and stator rings.
    pub r_join: f64,
    /// Outer cylinder radius.
    pub r_outer: f64,
    /// Tangential cells of the rotor ring.
    pub n_rotor_t: usize,
    /// Tangential cells of the stator ring (ignored when conformal).
    pub n_stator_t: usize,
    /// Radial cells of the rotor ring.
    pub n_rotor_r: usize,
    /// Radial cells of the stator ring.
    pub n_stator_r: usize,
    /// Axial length.
    pub length: f64,
    /// Axial layers of the rotor ring (1 and `empty` ends: 2-D).
    pub layers_rotor: usize,
    /// Axial layers of the stator ring (= `layers_rotor` when conformal).
    pub layers_stator: usize,
    /// Angle of the stator ring's first point line (radians).
    pub stator_phase: f64,
    /// One conformal mesh without interface patches.
    pub conformal: bool,
    /// `empty` end caps (2-D; requires one layer) or walls.
    pub two_d: bool,
}

impl Default for AnnulusParams {
    fn default() -> Self {
        AnnulusParams {
            r_inner: 0.5,
            r_join: 0.75,
            r_outer: 1.0,
            n_rotor_t: 160,
            n_stator_t: 97,
            n_rotor_r: 10,
            n_stator_r: 10,
            length: 0.05,
            layers_rotor: 1,
            layers_stator: 1,
            stator_phase: 0.0,
            conformal: false,
            two_d: true,
        }
    }
}

fn groups(g: &str) -> Dict {
    let mut d = Dict::default();
    d.set_stream(
        "inGroups",
        vec![Item::List(List::Items(vec![Item::Word(g.into())]))],
    );
    d
}

/// A ring of `nt` tangential cells between consecutive `radii`, `nl` layers.
fn ring(
    points: &mut Vec<Vec3>,
    cells: &mut Vec<CellShape>,
    radii: &[f64],
    nt: usize,
    nl: usize,
    length: f64,
    phase: f64,
) {
    let base = points.len();
    let nr = radii.len() - 1;
    for l in 0..=nl {
        let z = if l == nl {
            length
        } else {
            length * l as f64 / nl as f64
        };
        for &r in radii {
            for i in 0..nt {
                let t = phase + 2.0 * PI * i as f64 / nt as f64;
                points.push(Vec3::new(r * t.cos(), r * t.sin(), z));
            }
        }
    }
    let id = |i: usize, j: usize, l: usize| (base + (l * (nr + 1) + j) * nt + i % nt) as Label;
    for l in 0..nl {
        for j in 0..nr {
            for i in 0..nt {
                cells.push(CellShape::Hex([
                    id(i, j, l),
                    id(i + 1, j, l),
                    id(i + 1, j + 1, l),
                    id(i, j + 1, l),
                    id(i, j, l + 1),
                    id(i + 1, j, l + 1),
                    id(i + 1, j + 1, l + 1),
                    id(i, j + 1, l + 1),
                ]));
            }
        }
    }
}

/// Build the annulus.
pub fn annulus_mesh(p: &AnnulusParams) -> Result<PolyMesh, String> {
    if !(0.0 < p.r_inner && p.r_inner < p.r_join && p.r_join < p.r_outer) {
        return Err("radii must satisfy 0 < r_inner < r_join < r_outer".into());
    }
    if p.n_rotor_t < 3 || p.n_stator_t < 3 || p.n_rotor_r == 0 || p.n_stator_r == 0 {
        return Err("at least 3 tangential and 1 radial cell per ring".into());
    }
    if p.two_d && (p.layers_rotor != 1 || (!p.conformal && p.layers_stator != 1)) {
        return Err("a 2-D annulus has one layer".into());
    }
    let mut points: Vec<Vec3> = Vec::new();
    let mut cells: Vec<CellShape> = Vec::new();
    let n_rotor;
    if p.conformal {
        let mut radii: Vec<f64> = (0..=p.n_rotor_r)
            .map(|j| p.r_inner + (p.r_join - p.r_inner) * j as f64 / p.n_rotor_r as f64)
            .collect();
        radii.extend(
            (1..=p.n_stator_r)
                .map(|j| p.r_join + (p.r_outer - p.r_join) * j as f64 / p.n_stator_r as f64),
        );
        ring(
            &mut points,
            &mut cells,
            &radii,
            p.n_rotor_t,
            p.layers_rotor,
            p.length,
            0.0,
        );
        n_rotor = cells.len();
    } else {
        let rr: Vec<f64> = (0..=p.n_rotor_r)
            .map(|j| p.r_inner + (p.r_join - p.r_inner) * j as f64 / p.n_rotor_r as f64)
            .collect();
        let rs: Vec<f64> = (0..=p.n_stator_r)
            .map(|j| p.r_join + (p.r_outer - p.r_join) * j as f64 / p.n_stator_r as f64)
            .collect();
        ring(
            &mut points,
            &mut cells,
            &rr,
            p.n_rotor_t,
            p.layers_rotor,
            p.length,
            0.0,
        );
        n_rotor = cells.len();
        ring(
            &mut points,
            &mut cells,
            &rs,
            p.n_stator_t,
            p.layers_stator,
            p.length,
            p.stator_phase,
        );
    }
    let ends = if p.two_d { "empty" } else { "wall" };
    let mut patches = vec![
        PatchSpec {
            name: "inner".into(),
            patch_type: "wall".into(),
            extra: groups("wall"),
        },
        PatchSpec {
            name: "outer".into(),
            patch_type: "wall".into(),
            extra: groups("wall"),
        },
    ];
    if !p.conformal {
        for (n, nb) in [("AMI1", "AMI2"), ("AMI2", "AMI1")] {
            let mut extra = groups("cyclicAMI");
            extra.set_stream("matchTolerance", vec![Item::Scalar(1e-4)]);
            extra.set_stream("transform", vec![Item::Word("noOrdering".into())]);
            extra.set_stream("neighbourPatch", vec![Item::Word(nb.into())]);
            patches.push(PatchSpec {
                name: n.into(),
                patch_type: "cyclicAMI".into(),
                extra,
            });
        }
    }
    let front = patches.len();
    patches.push(PatchSpec {
        name: "front".into(),
        patch_type: ends.into(),
        extra: groups(ends),
    });
    patches.push(PatchSpec {
        name: "back".into(),
        patch_type: ends.into(),
        extra: groups(ends),
    });
    let ztol = 1e-9 * p.length;
    let (r1, rj, r2, len, conformal) = (p.r_inner, p.r_join, p.r_outer, p.length, p.conformal);
    let classify = |cell: usize, _: &[Label], c: Vec3| -> usize {
        let r = c.x.hypot(c.y);
        if (c.z - len).abs() < ztol {
            front
        } else if c.z.abs() < ztol {
            front + 1
        } else if r < 0.5 * (r1 + rj) && (conformal || cell < n_rotor) {
            0
        } else if r > 0.5 * (rj + r2) && (conformal || cell >= n_rotor) {
            1
        } else if cell < n_rotor {
            2
        } else {
            3
        }
    };
    // zones by cell centre radius
    let zone_of = |cell: &CellShape| -> bool {
        let CellShape::Hex(v) = cell else {
            return false;
        };
        let c = v.iter().fold(Vec3::zeros(), |a, &q| a + points[q as usize]) / 8.0;
        c.x.hypot(c.y) < p.r_join
    };
    let rotor: Vec<Label> = (0..cells.len())
        .filter(|&c| zone_of(&cells[c]))
        .map(|c| c as Label)
        .collect();
    let stator: Vec<Label> = (0..cells.len())
        .filter(|&c| !zone_of(&cells[c]))
        .map(|c| c as Label)
        .collect();
    build(
        points,
        &cells,
        patches,
        classify,
        vec![("rotor".into(), rotor), ("stator".into(), stator)],
    )
    .map_err(|e: BuildError| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Geometry;

    #[test]
    fn volumes_and_patches() {
        let m = annulus_mesh(&AnnulusParams::default()).unwrap();
        assert_eq!(m.n_cells, 1600 + 970);
        let names: Vec<_> = m
            .patches
            .iter()
            .map(|p| (p.name.as_str(), p.size))
            .collect();
        assert_eq!(
            names,
            [
                ("inner", 160),
                ("outer", 97),
                ("AMI1", 160),
                ("AMI2", 97),
                ("front", 2570),
                ("back", 2570)
            ]
        );
        let g = Geometry::new(&m);
        let v: f64 = g.cell_volumes.iter().sum();
        let exact = PI * (1.0 - 0.25) * 0.05;
        assert!((v - exact).abs() < 1e-3 * exact);
        let c = annulus_mesh(&AnnulusParams {
            conformal: true,
            ..Default::default()
        })
        .unwrap();
        assert_eq!(c.n_cells, 3200);
        assert_eq!(c.cell_zone("rotor").unwrap().labels.len(), 1600);
        assert_eq!(c.patches.len(), 4);
    }
}
