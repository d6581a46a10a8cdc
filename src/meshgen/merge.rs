//! `granfoam mesh merge`: join a rotor mesh and a stator mesh (two polyMesh directories)
//! into one mesh in the form OpenFOAM's rotating cases use: cellZones for both parts and a
//! `cyclicAMI` patch pair made of the rotor's and the stator's interface patches.
//!
//! * points, cells and internal faces: the rotor's, then the stator's (labels offset), which
//!   keeps OpenFOAM's upper-triangular face order;
//! * patches: every patch of either mesh, same-named patches of the same type joined (e.g.
//!   the `front`/`back` `empty` patches of a 2-D pair); the two interface patches renamed
//!   (default `AMI1` on the rotor, `AMI2` on the stator) and typed `cyclicAMI` with
//!   `neighbourPatch`;
//! * cellZones: those of both meshes (same-named ones joined), and `rotor` (all rotor cells)
//!   and `stator` (all stator cells), which replace any zones of those names; faceZones and
//!   pointZones kept.

use crate::io::foam::{Dict, Item, List};
use crate::mesh::{Patch, PolyMesh, Zone};
use thiserror::Error;

/// Errors of the merge.
#[derive(Debug, Error, PartialEq)]
pub enum MergeError {
    /// The named interface patch is not in the mesh.
    #[error("the {side} mesh has no patch '{name}' (patches: {valid})")]
    NoPatch {
        /// `rotor` or `stator`
        side: &'static str,
        /// requested name
        name: String,
        /// patch names
        valid: String,
    },
    /// Same name, different types.
    #[error("patch '{name}' is of type '{a}' in the rotor mesh and '{b}' in the stator mesh: rename one")]
    TypeClash {
        /// patch name
        name: String,
        /// rotor type
        a: String,
        /// stator type
        b: String,
    },
    /// The interface patch is empty.
    #[error("the {side} interface patch '{name}' has no faces")]
    EmptyInterface {
        /// `rotor` or `stator`
        side: &'static str,
        /// patch name
        name: String,
    },
}

/// What to merge.
#[derive(Debug, Clone)]
pub struct MergeSpec {
    /// Interface patch of the rotor mesh.
    pub rotor_patch: String,
    /// Interface patch of the stator mesh.
    pub stator_patch: String,
    /// Names of the two interface patches in the merged mesh.
    pub names: (String, String),
}

fn ami_extra(neighbour: &str) -> Dict {
    let mut d = Dict::default();
    d.set_stream(
        "inGroups",
        vec![Item::List(List::Items(vec![Item::Word(
            "cyclicAMI".into(),
        )]))],
    );
    d.set_stream("matchTolerance", vec![Item::Scalar(1e-4)]);
    d.set_stream("transform", vec![Item::Word("noOrdering".into())]);
    d.set_stream("neighbourPatch", vec![Item::Word(neighbour.into())]);
    d
}

/// Merge `rotor` and `stator`.
pub fn merge_meshes(
    rotor: &PolyMesh,
    stator: &PolyMesh,
    spec: &MergeSpec,
) -> Result<PolyMesh, MergeError> {
    let find = |m: &PolyMesh, side: &'static str, name: &str| -> Result<usize, MergeError> {
        let i = m.patch_index(name).ok_or_else(|| MergeError::NoPatch {
            side,
            name: name.into(),
            valid: m
                .patches
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
        if m.patches[i].size == 0 {
            return Err(MergeError::EmptyInterface {
                side,
                name: name.into(),
            });
        }
        Ok(i)
    };
    let ri = find(rotor, "rotor", &spec.rotor_patch)?;
    let si = find(stator, "stator", &spec.stator_patch)?;
    let (np, nc) = (rotor.n_points() as u32, rotor.n_cells as u32);
    let mut m = PolyMesh {
        n_cells: rotor.n_cells + stator.n_cells,
        ..Default::default()
    };
    m.points = rotor.points.iter().chain(&stator.points).copied().collect();
    m.face_offsets.push(0);
    let push = |m: &mut PolyMesh, src: &PolyMesh, f: usize, off_p: u32, off_c: u32| {
        m.face_points.extend(src.face(f).iter().map(|&q| q + off_p));
        m.face_offsets.push(m.face_points.len());
        m.owner.push(src.owner[f] + off_c);
    };
    for f in 0..rotor.n_internal_faces() {
        push(&mut m, rotor, f, 0, 0);
        m.neighbour.push(rotor.neighbour[f]);
    }
    for f in 0..stator.n_internal_faces() {
        push(&mut m, stator, f, np, nc);
        m.neighbour.push(stator.neighbour[f] + nc);
    }
    // patch list: (name, type, extra, [(mesh, patch)])
    struct Out {
        name: String,
        ptype: String,
        extra: Dict,
        parts: Vec<(bool, usize)>,
    }
    let mut outs: Vec<Out> = vec![];
    for (is_stator, mesh) in [(false, rotor), (true, stator)] {
        for (pi, p) in mesh.patches.iter().enumerate() {
            let iface = if is_stator { pi == si } else { pi == ri };
            if iface {
                let (name, nb) = if is_stator {
                    (&spec.names.1, &spec.names.0)
                } else {
                    (&spec.names.0, &spec.names.1)
                };
                outs.push(Out {
                    name: name.clone(),
                    ptype: "cyclicAMI".into(),
                    extra: ami_extra(nb),
                    parts: vec![(is_stator, pi)],
                });
                continue;
            }
            if let Some(o) = outs.iter_mut().find(|o| o.name == p.name) {
                if o.ptype != p.patch_type {
                    return Err(MergeError::TypeClash {
                        name: p.name.clone(),
                        a: o.ptype.clone(),
                        b: p.patch_type.clone(),
                    });
                }
                o.parts.push((is_stator, pi));
            } else {
                outs.push(Out {
                    name: p.name.clone(),
                    ptype: p.patch_type.clone(),
                    extra: p.extra.clone(),
                    parts: vec![(is_stator, pi)],
                });
            }
        }
    }
    for o in &outs {
        let start = m.owner.len();
        for &(is_stator, pi) in &o.parts {
            let (src, op, oc) = if is_stator {
                (stator, np, nc)
            } else {
                (rotor, 0, 0)
            };
            for f in src.patches[pi].range() {
                push(&mut m, src, f, op, oc);
            }
        }
        m.patches.push(Patch {
            name: o.name.clone(),
            patch_type: o.ptype.clone(),
            start,
            size: m.owner.len() - start,
            extra: o.extra.clone(),
        });
    }
    // zones
    let offset = |z: &Zone, by: u32| Zone {
        labels: z.labels.iter().map(|l| l + by).collect(),
        ..z.clone()
    };
    // same-named zones joined; `rotor`/`stator` always the whole parts
    let mut zones: Vec<Zone> = vec![];
    for z in rotor
        .cell_zones
        .iter()
        .cloned()
        .chain(stator.cell_zones.iter().map(|z| offset(z, nc)))
    {
        if z.name == "rotor" || z.name == "stator" {
            continue;
        }
        match zones.iter_mut().find(|y| y.name == z.name) {
            Some(y) => y.labels.extend(z.labels),
            None => zones.push(z),
        }
    }
    for (name, range) in [("rotor", 0..nc), ("stator", nc..nc + stator.n_cells as u32)] {
        zones.push(Zone {
            name: name.into(),
            labels: range.collect(),
            flip_map: vec![],
            extra: Dict::default(),
        });
    }
    m.cell_zones = zones;
    // face zones: map old face labels to new ones
    let mut map_r = vec![0u32; rotor.n_faces()];
    let mut map_s = vec![0u32; stator.n_faces()];
    for f in 0..rotor.n_internal_faces() {
        map_r[f] = f as u32;
    }
    for f in 0..stator.n_internal_faces() {
        map_s[f] = (rotor.n_internal_faces() + f) as u32;
    }
    for (o, p) in outs.iter().zip(&m.patches) {
        let mut k = p.start as u32;
        for &(is_stator, pi) in &o.parts {
            let src = if is_stator { stator } else { rotor };
            for f in src.patches[pi].range() {
                if is_stator {
                    map_s[f] = k;
                } else {
                    map_r[f] = k;
                }
                k += 1;
            }
        }
    }
    m.face_zones = rotor
        .face_zones
        .iter()
        .map(|z| Zone {
            labels: z.labels.iter().map(|&l| map_r[l as usize]).collect(),
            ..z.clone()
        })
        .chain(stator.face_zones.iter().map(|z| Zone {
            labels: z.labels.iter().map(|&l| map_s[l as usize]).collect(),
            ..z.clone()
        }))
        .collect();
    m.point_zones = rotor
        .point_zones
        .iter()
        .cloned()
        .chain(stator.point_zones.iter().map(|z| offset(z, np)))
        .collect();
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meshgen::annulus::{annulus_mesh, AnnulusParams};

    fn ring(r0: f64, r1: f64, nt: usize) -> PolyMesh {
        annulus_mesh(&AnnulusParams {
            r_inner: r0,
            r_join: 0.5 * (r0 + r1),
            r_outer: r1,
            n_rotor_t: nt,
            n_rotor_r: 2,
            n_stator_r: 2,
            conformal: true,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn merged_rings_form_a_rotating_case() {
        let rotor = ring(0.5, 0.75, 40);
        let stator = ring(0.75, 1.0, 29);
        let spec = MergeSpec {
            rotor_patch: "outer".into(),
            stator_patch: "inner".into(),
            names: ("AMI1".into(), "AMI2".into()),
        };
        let m = merge_meshes(&rotor, &stator, &spec).unwrap();
        assert_eq!(m.n_cells, rotor.n_cells + stator.n_cells);
        let names: Vec<_> = m
            .patches
            .iter()
            .map(|p| (p.name.as_str(), p.patch_type.as_str(), p.size))
            .collect();
        assert_eq!(
            names,
            [
                ("inner", "wall", 40),
                ("AMI1", "cyclicAMI", 40),
                ("front", "empty", 160 + 116),
                ("back", "empty", 276),
                ("AMI2", "cyclicAMI", 29),
                ("outer", "wall", 29)
            ]
        );
        let g = crate::mesh::Geometry::new(&m);
        let v: f64 = g.cell_volumes.iter().sum();
        let v0: f64 = crate::mesh::Geometry::new(&rotor)
            .cell_volumes
            .iter()
            .sum::<f64>()
            + crate::mesh::Geometry::new(&stator)
                .cell_volumes
                .iter()
                .sum::<f64>();
        assert!((v - v0).abs() < 1e-14);
        let r = crate::mesh::check::check(&m, &g);
        assert!(r.ok(), "{}", r.to_text());
        // the rotating layer accepts it
        let spec = crate::motion::MotionSpec::Rotating(vec![crate::motion::RotatingZoneSpec {
            cell_zone: "rotor".into(),
            origin: crate::mesh::Vec3::zeros(),
            axis: crate::mesh::Vec3::z(),
            omega: crate::fields::bc::function1::Function1::Constant(vec![1.0]),
            location: "test".into(),
        }]);
        let mm = crate::motion::MovingMesh::new(m, &spec, 0.0)
            .unwrap()
            .unwrap();
        let rep = &mm.stitched.reports[0];
        assert!(
            (rep.rotor_sum.0 - 1.0).abs() < 1e-12 && (rep.stator_sum.1 - 1.0).abs() < 1e-12,
            "{rep}"
        );
    }

    #[test]
    fn clear_errors() {
        let rotor = ring(0.5, 0.75, 12);
        let stator = ring(0.75, 1.0, 9);
        let bad = MergeSpec {
            rotor_patch: "nope".into(),
            stator_patch: "inner".into(),
            names: ("AMI1".into(), "AMI2".into()),
        };
        let e = merge_meshes(&rotor, &stator, &bad).unwrap_err().to_string();
        assert!(
            e.contains("no patch 'nope'") && e.contains("inner, outer"),
            "{e}"
        );
        // renaming the interface to a name the other mesh uses with another type
        let clash = MergeSpec {
            rotor_patch: "outer".into(),
            stator_patch: "inner".into(),
            names: ("front".into(), "AMI2".into()),
        };
        let e = merge_meshes(&rotor, &stator, &clash)
            .unwrap_err()
            .to_string();
        assert!(e.contains("type"), "{e}");
    }
}
