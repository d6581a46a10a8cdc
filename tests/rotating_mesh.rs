//! Rotating mesh with a conservative non-conformal interface (SPEC §5), checked without the
//! flow solver:
//!
//! * geometric conservation: a uniform scalar, fluid at rest, rotor turning, stays uniform to
//!   1e-12 over 1000 steps (implicit ALE transport ∂(Vψ)/∂t + Σ_f ψ_f (φ_f − φ_mesh,f) = 0);
//! * conservation across the interface: a scalar convected by a flow that crosses the
//!   joining circle keeps Σ V ψ to 1e-12 (relative) over a full revolution;
//! * weight sums 1 to 1e-12 on both sides at every step, for 160 rotor-side against 97
//!   stator-side faces (2-D) and for a 3-D annulus with different axial divisions.

use granfoam::discretisation::ConvectionScheme;
use granfoam::fields::bc::function1::Function1;
use granfoam::fields::{GeoField, VolField};
use granfoam::fvm;
use granfoam::io::foam::parse_str;
use granfoam::linear::{Convergence, LinearSolver, PBiCGStab, PBiCGStabParams, PreconditionerKind};
use granfoam::matrix::LduAddressing;
use granfoam::mesh::{PolyMesh, Vec3};
use granfoam::meshgen::annulus::{annulus_mesh, AnnulusParams};
use granfoam::motion::dict::{MotionSpec, RotatingZoneSpec};
use granfoam::motion::MovingMesh;
use granfoam::nonconformal::stitch::stitch;
use std::sync::Arc;

fn spec(omega: f64) -> MotionSpec {
    MotionSpec::Rotating(vec![RotatingZoneSpec {
        cell_zone: "rotor".into(),
        origin: Vec3::zeros(),
        axis: Vec3::z(),
        omega: Function1::Constant(vec![omega]),
        location: "test".into(),
    }])
}

fn scalar(
    mesh: &PolyMesh,
    geo: &granfoam::mesh::Geometry,
    value: f64,
    two_d: bool,
) -> GeoField<f64> {
    let ends = if two_d { "empty" } else { "zeroGradient" };
    let text = format!(
        "FoamFile {{ version 2.0; format ascii; class volScalarField; object T; }}
dimensions [0 0 0 0 0 0 0]; internalField uniform {value};
boundaryField {{ inner {{ type zeroGradient; }} outer {{ type zeroGradient; }}
AMI1 {{ type cyclicAMI; }} AMI2 {{ type cyclicAMI; }}
front {{ type {ends}; }} back {{ type {ends}; }} }}"
    );
    let f = parse_str(&text, "T").unwrap();
    let vf = VolField::<f64>::from_file(&f, mesh).unwrap();
    GeoField::from_vol(vf, mesh, geo, "T").unwrap()
}

fn solver() -> PBiCGStab {
    PBiCGStab::new(
        "T",
        PBiCGStabParams {
            convergence: Convergence {
                tolerance: 1e-14,
                rel_tol: 0.0,
                max_iter: 200,
                min_iter: 0,
            },
            preconditioner: PreconditionerKind::Dilu,
        },
    )
}

/// One implicit Euler ALE step of ψ with absolute face flux `phi` (stitched faces).
fn transport(mm: &MovingMesh, psi: &mut GeoField<f64>, phi: &[f64], dt: f64, s: &mut PBiCGStab) {
    let st = &mm.stitched;
    let addr = Arc::new(LduAddressing::from_mesh(&st.mesh));
    let rel: Vec<f64> = phi.iter().zip(&mm.mesh_phi).map(|(a, b)| a - b).collect();
    psi.store_old();
    let mut m = fvm::ddt(&addr, &st.mesh, &st.geo, psi, dt);
    m.add_scaled(
        &fvm::div(
            &addr,
            &st.mesh,
            &st.geo,
            &rel,
            psi,
            ConvectionScheme::Upwind,
        ),
        1.0,
    );
    let (a, b) = m.component_system(0, &st.mesh);
    s.solve(&a, &mut psi.internal, &b);
    psi.correct_bcs(&st.mesh, &st.geo);
}

/// The 2-D annulus with 160 rotor-side against 97 stator-side interface faces.
fn annulus_160_97() -> AnnulusParams {
    AnnulusParams {
        n_rotor_t: 160,
        n_stator_t: 97,
        n_rotor_r: 2,
        n_stator_r: 2,
        ..Default::default()
    }
}

/// A 3-D annulus whose sides differ in tangential (40 against 29) and axial (4 against 3)
/// divisions.
fn annulus_3d() -> AnnulusParams {
    AnnulusParams {
        n_rotor_t: 40,
        n_stator_t: 29,
        n_rotor_r: 2,
        n_stator_r: 2,
        length: 0.4,
        layers_rotor: 4,
        layers_stator: 3,
        two_d: false,
        stator_phase: 0.1,
        ..Default::default()
    }
}

fn check_sums(mm: &MovingMesh, step: usize) {
    for r in &mm.stitched.reports {
        for (lo, hi) in [r.rotor_sum, r.stator_sum] {
            assert!(
                (lo - 1.0).abs() < 1e-12 && (hi - 1.0).abs() < 1e-12,
                "step {step}: {r}"
            );
        }
        assert!(!r.normalised);
    }
}

#[test]
fn uniform_field_stays_uniform_on_rotating_mesh() {
    let p = annulus_160_97();
    let base = annulus_mesh(&p).unwrap();
    let omega = 2.0;
    let mut mm = MovingMesh::new(base, &spec(omega), 0.0).unwrap().unwrap();
    let mut psi = scalar(&mm.stitched.mesh, &mm.stitched.geo, 1.0, true);
    let mut s = solver();
    let dt = 0.25 * mm.max_dt(0.0);
    let mut worst: f64 = 0.0;
    for step in 1..=1000 {
        mm.move_to(step as f64 * dt).unwrap();
        check_sums(&mm, step);
        let phi = vec![0.0; mm.stitched.mesh.n_faces()];
        transport(&mm, &mut psi, &phi, dt, &mut s);
        let e = psi
            .internal
            .iter()
            .fold(0.0f64, |a, x| a.max((x - 1.0).abs()));
        worst = worst.max(e);
    }
    println!(
        "GCL: max |psi - 1| over 1000 steps = {worst:.3e} (rotor turned {:.1} degrees)",
        (1000.0 * dt * omega).to_degrees()
    );
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn scalar_is_conserved_across_the_interface_over_a_revolution() {
    let p = AnnulusParams {
        n_rotor_t: 80,
        n_stator_t: 53,
        n_rotor_r: 4,
        n_stator_r: 4,
        ..Default::default()
    };
    let base = annulus_mesh(&p).unwrap();
    let omega = 1.0;
    let mut mm = MovingMesh::new(base, &spec(omega), 0.0).unwrap().unwrap();
    // a blob of scalar on the x axis, straddling the joining circle
    let st = &mm.stitched;
    let mut psi = scalar(&st.mesh, &st.geo, 0.0, true);
    for (c, x) in st.geo.cell_centres.iter().enumerate() {
        let d = (x - Vec3::new(0.75, 0.0, 0.0)).norm();
        psi.internal[c] = (-(d / 0.1).powi(2)).exp();
    }
    psi.correct_bcs(&st.mesh, &st.geo);
    let total = |mm: &MovingMesh, psi: &GeoField<f64>| -> f64 {
        psi.internal
            .iter()
            .zip(&mm.stitched.geo.cell_volumes)
            .map(|(a, v)| a * v)
            .sum()
    };
    let t0 = total(&mm, &psi);
    // a flow across the joining circle: u = (1, 0.3, 0) with no flux through the walls
    let u = Vec3::new(1.0, 0.3, 0.0);
    let mut s = solver();
    let n = 400;
    let dt = 2.0 * std::f64::consts::PI / omega / n as f64;
    assert!(dt <= mm.max_dt(0.0));
    let mut worst: f64 = 0.0;
    for step in 1..=n {
        mm.move_to(step as f64 * dt).unwrap();
        check_sums(&mm, step);
        let st = &mm.stitched;
        let ni = st.mesh.n_internal_faces();
        let mut phi: Vec<f64> = st.geo.face_areas.iter().map(|s| s.dot(&u)).collect();
        phi[ni..].iter_mut().for_each(|x| *x = 0.0);
        transport(&mm, &mut psi, &phi, dt, &mut s);
        worst = worst.max(((total(&mm, &psi) - t0) / t0).abs());
    }
    let moved: f64 = psi
        .internal
        .iter()
        .zip(&mm.stitched.geo.cell_centres)
        .map(|(a, c)| a * c.x)
        .sum::<f64>();
    println!("conservation over one revolution: max relative change of the total {worst:.3e} (first moment now {moved:.3e})");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn weight_sums_are_one_in_3d_with_different_axial_divisions() {
    let p = annulus_3d();
    let base = annulus_mesh(&p).unwrap();
    let mut mm = MovingMesh::new(base, &spec(3.0), 0.0).unwrap().unwrap();
    for step in 0..50 {
        mm.move_to(0.013 * step as f64 + 0.001).unwrap();
        check_sums(&mm, step);
    }
    let r = &mm.stitched.reports[0];
    println!("{r}");
    assert_eq!(r.n_faces, (160, 87));
    // GCL in 3-D as well
    let mut psi = scalar(&mm.stitched.mesh, &mm.stitched.geo, 1.0, false);
    let mut s = solver();
    let mut t = mm.time;
    for _ in 0..100 {
        t += 0.01;
        mm.move_to(t).unwrap();
        let phi = vec![0.0; mm.stitched.mesh.n_faces()];
        transport(&mm, &mut psi, &phi, 0.01, &mut s);
    }
    let e = psi
        .internal
        .iter()
        .fold(0.0f64, |a, x| a.max((x - 1.0).abs()));
    assert!(e < 1e-12, "{e}");
}

/// The stitched mesh updated in place every step (base faces kept in their slots, only the
/// rotor's entries, the sub-faces and a shifted boundary block written) is exactly the mesh
/// a fresh stitching of the same position gives: in 2-D (160 against 97 faces), in 3-D, and
/// for 16 against 16 faces whose edges line up every other step (16 and 32 sub-faces: the
/// boundary block moves), with the geometry recycled one step late as the solvers hand it
/// back; and a face field carried over in place equals the same field mapped through the
/// base faces (plain and conservative).
#[test]
fn restitching_in_place_equals_a_fresh_stitch() {
    let two_d = annulus_160_97();
    let three_d = annulus_3d();
    // 16 against 16 faces: the count of sub-faces halves whenever the edges line up
    let aligned = AnnulusParams {
        n_rotor_t: 16,
        n_stator_t: 16,
        n_rotor_r: 2,
        n_stator_r: 2,
        stator_phase: 0.0,
        ..Default::default()
    };
    let cell = 2.0 * std::f64::consts::PI / 16.0;
    for (name, p) in [("2-D", two_d), ("3-D", three_d), ("aligned", aligned)] {
        let base = annulus_mesh(&p).unwrap();
        let omega = if name == "aligned" { 1.0 } else { 3.0 };
        let mut mm = MovingMesh::new(base, &spec(omega), 0.0).unwrap().unwrap();
        // the solvers hold the current stitched mesh and geometry
        let mut held_mesh = std::mem::take(&mut mm.stitched.mesh);
        let mut held = std::mem::take(&mut mm.stitched.geo);
        let mut counts = std::collections::BTreeSet::new();
        for step in 1..=40 {
            // uneven steps: the swept volumes and the sub-faces change every time
            let t = if name == "aligned" {
                // a whole cell, then 0.3 of one, alternately
                cell * (step / 2) as f64 + if step % 2 == 1 { 0.3 * cell } else { 0.0 }
            } else {
                0.011 * step as f64 + 0.0007 * (step % 3) as f64
            };
            // a face field of the last stitching, carried over both ways
            let (prev_subs, phi) = {
                let s = &mm.stitched;
                let g = &held;
                let phi: Vec<f64> = (0..held_mesh.n_faces())
                    .map(|f| {
                        let c = g.face_centres[f];
                        g.face_areas[f].dot(&Vec3::new(-c.y + 0.1, c.x, 0.3))
                    })
                    .collect();
                (s.subs.len(), phi)
            };
            let mut base = vec![];
            mm.stitched.flux_to_base(&phi, &mut base);
            let iv = mm.stitched.interface_values(|f| phi[f]);
            mm.move_to(t).unwrap();
            // the stitching the fields were on is kept until the hand-over
            assert_eq!(mm.previous().subs.len(), prev_subs, "{name}, step {step}");
            assert_eq!(
                mm.previous().interface_values(|f| phi[f]),
                iv,
                "{name}, step {step}"
            );
            for conservative in [false, true] {
                let mut via_base = vec![];
                if conservative {
                    mm.stitched
                        .flux_from_base_conservative(&base, &mut via_base);
                } else {
                    mm.stitched.flux_from_base(&base, &mut via_base);
                }
                let mut carried = phi.clone();
                mm.stitched
                    .carry_in_place(prev_subs, &iv, &mut carried, conservative);
                assert_eq!(carried, via_base, "{name}, step {step}: carried in place");
            }
            let mut at = mm.base.clone();
            at.points.clone_from(&mm.points);
            let fresh = stitch(&at, &mm.geo, mm.pairs()).unwrap();
            let s = &mm.stitched;
            counts.insert(s.subs.len());
            let ctx = format!("{name}, step {step}");
            assert_eq!(s.mesh.points, fresh.mesh.points, "{ctx}");
            assert_eq!(s.mesh.owner, fresh.mesh.owner, "{ctx}");
            assert_eq!(s.mesh.neighbour, fresh.mesh.neighbour, "{ctx}");
            assert_eq!(s.mesh.face_offsets, fresh.mesh.face_offsets, "{ctx}");
            assert_eq!(s.mesh.face_points, fresh.mesh.face_points, "{ctx}");
            let starts = |m: &PolyMesh| m.patches.iter().map(|p| p.start).collect::<Vec<_>>();
            assert_eq!(starts(&s.mesh), starts(&fresh.mesh), "{ctx}");
            let (g, h) = (&s.geo, &fresh.geo);
            assert_eq!(g.face_centres, h.face_centres, "{ctx}");
            assert_eq!(g.face_areas, h.face_areas, "{ctx}");
            assert_eq!(g.weights, h.weights, "{ctx}");
            assert_eq!(g.delta_coeffs, h.delta_coeffs, "{ctx}");
            assert_eq!(g.non_orth_delta_coeffs, h.non_orth_delta_coeffs, "{ctx}");
            assert_eq!(g.non_orth_correction, h.non_orth_correction, "{ctx}");
            assert_eq!(g.cell_centres, h.cell_centres, "{ctx}");
            assert_eq!(g.cell_volumes, h.cell_volumes, "{ctx}");
            assert_eq!(g.closure, h.closure, "{ctx}");
            assert_eq!(
                g.cell_faces(&s.mesh).faces,
                h.cell_faces(&fresh.mesh).faces,
                "{ctx}"
            );
            assert_eq!(s.base_to_stitched, fresh.base_to_stitched, "{ctx}");
            assert_eq!(s.runs, fresh.runs, "{ctx}");
            assert_eq!(s.subs.len(), fresh.subs.len(), "{ctx}");
            for (a, b) in s.subs.iter().zip(&fresh.subs) {
                assert_eq!(
                    (a.face, a.rotor_face, a.stator_face, a.rotor_owns),
                    (b.face, b.rotor_face, b.stator_face, b.rotor_owns),
                    "{ctx}"
                );
                assert_eq!((a.w_rotor, a.w_stator), (b.w_rotor, b.w_stator), "{ctx}");
            }
            // as the solvers do: the new mesh and geometry taken, the ones before handed back
            mm.hand_over(&mut held_mesh, &mut held);
            assert!(mm.stitched.mesh.owner.is_empty() && mm.stitched.geo.face_areas.is_empty());
            assert_eq!(held_mesh.owner, fresh.mesh.owner, "{ctx}");
        }
        println!("{name}: sub-face counts over the steps {counts:?}");
        if name == "aligned" {
            assert!(counts.len() > 1, "the sub-face count should vary");
        }
    }
}

// ------------------------------------------------------------------ bad interfaces

fn err_of(mesh: PolyMesh) -> String {
    match MovingMesh::new(mesh, &spec(1.0), 0.0) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

fn small() -> PolyMesh {
    annulus_mesh(&AnnulusParams {
        n_rotor_t: 20,
        n_stator_t: 13,
        n_rotor_r: 2,
        n_stator_r: 2,
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn rotor_zone_that_does_not_match_the_interface_is_refused() {
    let mut m = small();
    // a stator cell added to the rotor zone
    let stator0 = m.cell_zone("stator").unwrap().labels[0];
    let zi = m.cell_zones.iter().position(|z| z.name == "rotor").unwrap();
    m.cell_zones[zi].labels.push(stator0);
    let e = err_of(m);
    println!("{e}");
    assert!(e.contains("does not match the interface"), "{e}");
    // a zone name that does not exist
    let mut m = small();
    m.cell_zones.retain(|z| z.name != "rotor");
    let e = err_of(m);
    assert!(e.contains("cellZone 'rotor' not found"), "{e}");
}

#[test]
fn empty_interface_side_is_refused() {
    let mut m = small();
    // move AMI2's faces into AMI1 (AMI2 empty, AMI1 on both sides)
    let i1 = m.patch_index("AMI1").unwrap();
    let i2 = m.patch_index("AMI2").unwrap();
    m.patches[i1].size += m.patches[i2].size;
    m.patches[i2].size = 0;
    m.patches[i2].start = m.patches[i1].start + m.patches[i1].size;
    let e = err_of(m);
    println!("{e}");
    assert!(e.contains("empty side"), "{e}");
}

#[test]
fn degenerate_interface_face_is_refused() {
    let mut m = small();
    let i1 = m.patch_index("AMI1").unwrap();
    let f = m.patches[i1].start;
    let pts: Vec<u32> = m.face(f).to_vec();
    // collapse the face onto one point
    let p0 = m.points[pts[0] as usize];
    for &p in &pts {
        m.points[p as usize] = p0;
    }
    let e = err_of(m);
    println!("{e}");
    assert!(e.contains("degenerate") || e.contains("covered"), "{e}");
}

#[test]
fn slightly_non_coincident_surfaces_are_renormalised_and_reported() {
    // 3-D: the stator ring 2 % shorter at the top, so the rotor's top faces are not fully
    // covered
    let p = AnnulusParams {
        n_rotor_t: 24,
        n_stator_t: 17,
        n_rotor_r: 2,
        n_stator_r: 2,
        length: 0.4,
        layers_rotor: 2,
        layers_stator: 3,
        two_d: false,
        ..Default::default()
    };
    let mut m = annulus_mesh(&p).unwrap();
    let n_rotor = m.cell_zone("rotor").unwrap().labels.len();
    let mut stator_pt = vec![false; m.n_points()];
    for f in 0..m.n_faces() {
        if m.owner[f] as usize >= n_rotor {
            for &q in m.face(f) {
                stator_pt[q as usize] = true;
            }
        }
    }
    for (q, s) in m.points.iter_mut().zip(&stator_pt) {
        if *s && q.z > 0.399 {
            q.z = 0.392;
        }
    }
    let mm = MovingMesh::new(m, &spec(1.0), 0.0).unwrap().unwrap();
    let r = &mm.stitched.reports[0];
    println!("{r}");
    assert!(r.normalised);
    assert!(r.rotor_sum.0 < 0.99 && r.rotor_sum.0 > 0.9, "{r}");
    // after renormalisation each rotor face's weights sum to one
    let mut sums = std::collections::HashMap::new();
    for s in &mm.stitched.subs {
        *sums.entry(s.rotor_face).or_insert(0.0) += s.w_rotor;
    }
    for (_, v) in sums {
        assert!((v - 1.0f64).abs() < 1e-12, "{v}");
    }
    // a rotor face mostly uncovered is an error: the stator shifted up by 0.3
    let mut m = annulus_mesh(&p).unwrap();
    for (q, s) in m.points.iter_mut().zip(&stator_pt) {
        if *s {
            q.z += 0.3;
        }
    }
    let e = err_of(m);
    println!("{e}");
    assert!(
        e.contains("do not coincide") || e.contains("degenerate"),
        "{e}"
    );
}

#[test]
fn conservative_flux_remap_keeps_every_cell_balanced() {
    let p = AnnulusParams {
        n_rotor_t: 40,
        n_stator_t: 29,
        n_rotor_r: 2,
        n_stator_r: 2,
        ..Default::default()
    };
    let mut mm = MovingMesh::new(annulus_mesh(&p).unwrap(), &spec(1.0), 0.0)
        .unwrap()
        .unwrap();
    // a divergence-free flux: rotation about an off-centre point has zero divergence, and
    // the walls are closed by zeroing their fluxes (the net is checked per cell below only
    // for the cells next to the interface, which touch no wall)
    let st = &mm.stitched;
    let u = |x: &Vec3| Vec3::new(-(x.y - 0.1), x.x, 0.0);
    let phi: Vec<f64> = (0..st.mesh.n_faces())
        .map(|f| st.geo.face_areas[f].dot(&u(&st.geo.face_centres[f])))
        .collect();
    let div = |mm: &MovingMesh, phi: &[f64]| -> Vec<f64> {
        let m = &mm.stitched.mesh;
        let mut d = vec![0.0; m.n_cells];
        for f in 0..m.n_internal_faces() {
            d[m.owner[f] as usize] += phi[f];
            d[m.neighbour[f] as usize] -= phi[f];
        }
        for f in m.n_internal_faces()..m.n_faces() {
            d[m.owner[f] as usize] += phi[f];
        }
        d
    };
    let d0 = div(&mm, &phi);
    let mut base = vec![];
    mm.stitched.flux_to_base(&phi, &mut base);
    mm.move_to(0.05).unwrap();
    let mut plain = vec![];
    mm.stitched.flux_from_base(&base, &mut plain);
    let mut cons = vec![];
    mm.stitched.flux_from_base_conservative(&base, &mut cons);
    let (d1, d2) = (div(&mm, &plain), div(&mm, &cons));
    let worst = |d: &[f64]| {
        d.iter()
            .zip(&d0)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
    };
    let scale = phi.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    println!("net-flux change per cell after re-matching: plain {:.3e}, conservative {:.3e} (of max face flux {scale:.3e})", worst(&d1), worst(&d2));
    assert!(worst(&d2) < 1e-13 * scale);
    assert!(worst(&d1) > 1e3 * worst(&d2));
}

#[test]
fn conservative_flux_remap_of_a_recorded_v1_drum_state() {
    // A state on which the re-matching's correction once failed: the particle flux on the
    // 160 + 128 interface faces of the V1 drum's rotor/stator mesh at the step to t =
    // 0.10498 s of a two-fluid run (first line of the file: t; then base face, flux).
    // The correction solves a singular system; its CG, not kept off the null space, let
    // round-off along it grow, and the mapped fluxes missed the faces' totals by 4.3e-5
    // m3/s, 290 times the largest flux (alpha_p beside the interface jumped 0.44 -> 0.425 in
    // the run, and the run's outcome hung on round-off).
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/reference/remap/v1-drum-particle-flux-t0.105.txt"),
    )
    .unwrap();
    let mut lines = text.lines();
    let t: f64 = lines.next().unwrap().trim().parse().unwrap();
    let mesh = granfoam::meshgen::drum::drum_mesh(&granfoam::meshgen::drum::DrumParams::default())
        .unwrap();
    let n_base = mesh.n_faces();
    let mut mm = MovingMesh::new(mesh, &spec(1.21), 0.0).unwrap().unwrap();
    mm.move_to(t).unwrap();
    let mut base = vec![0.0f64; n_base];
    for l in lines {
        let mut it = l.split_whitespace();
        let f: usize = it.next().unwrap().parse().unwrap();
        assert!(
            mm.stitched.interface_face[f],
            "face {f} is not an interface face"
        );
        base[f] = it.next().unwrap().parse().unwrap();
    }
    let scale = base.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut phi = vec![];
    mm.stitched.flux_from_base_conservative(&base, &mut phi);
    let mut back = vec![];
    mm.stitched.flux_to_base(&phi, &mut back);
    let worst = back
        .iter()
        .zip(&base)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    println!("largest miss of an interface face's flux: {worst:.3e} of max face flux {scale:.3e}");
    assert!(worst < 1e-10 * scale);
}
