//! Boundary conditions: for each type, the four coefficient sets (vic, vbc, gic, gbc) and
//! `evaluate` against hand-computed values on small generated meshes, the solver hooks
//! (flux, time, gradient), the errors for bad entries, and a read → GeoField → write round
//! trip in which unknown keywords and the types survive.

use granfoam::fields::bc::function1::Function1;
use granfoam::fields::bc::{hooks, PatchCtx, VALID_TYPES};
use granfoam::fields::{FieldValue, GeoField, SymmTensor, VolField};
use granfoam::io::foam::{file_bytes, parse_str, Format};
use granfoam::mesh::builder::{build, CellShape, PatchSpec};
use granfoam::mesh::{Geometry, PolyMesh, Vec3};

const TOL: f64 = 1e-12;

/// `nx` unit hexes along x (y, z in [0, 1]); the top is z = 1 + slope·x.
/// Patches: bottom (z = 0), top, sides.
fn mesh(nx: usize, slope: f64) -> (PolyMesh, Geometry) {
    let mut pts = vec![];
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..=nx {
                let x = i as f64;
                let z = if k == 0 { 0.0 } else { 1.0 + slope * x };
                pts.push(Vec3::new(x, j as f64, z));
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + 2 * k)) as u32;
    let cells: Vec<CellShape> = (0..nx)
        .map(|i| {
            CellShape::Hex([
                id(i, 0, 0),
                id(i + 1, 0, 0),
                id(i + 1, 1, 0),
                id(i, 1, 0),
                id(i, 0, 1),
                id(i + 1, 0, 1),
                id(i + 1, 1, 1),
                id(i, 1, 1),
            ])
        })
        .collect();
    let patches = vec![
        PatchSpec::new("bottom", "wall"),
        PatchSpec::new("top", "wall"),
        PatchSpec::new("sides", "wall"),
    ];
    let m = build(
        pts,
        &cells,
        patches,
        |_, _, c| {
            // by face centre: z = 0, on the top surface, else a side
            if c.z.abs() < 1e-12 {
                0
            } else if c.z > 0.999 && (c.z - (1.0 + slope * c.x)).abs() < 1e-9 {
                1
            } else {
                2
            }
        },
        vec![],
    )
    .unwrap();
    let g = Geometry::new(&m);
    (m, g)
}

fn class_of<T: FieldValue>() -> String {
    format!("vol{}{}Field", T::NAME[..1].to_uppercase(), &T::NAME[1..])
}

/// The text of a field file with `entries` (patch name, entry body); other patches get
/// zeroGradient.
fn field_text<T: FieldValue>(internal: &str, entries: &[(&str, &str)]) -> String {
    let mut bf = String::new();
    for p in ["bottom", "top", "sides"] {
        let body = entries
            .iter()
            .find(|(n, _)| *n == p)
            .map(|(_, b)| *b)
            .unwrap_or("type zeroGradient;");
        bf.push_str(&format!("    {p}\n    {{\n        {body}\n    }}\n"));
    }
    format!(
        "FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {};\n    object f;\n}}\n\
         dimensions [0 1 -1 0 0 0 0];\ninternalField {internal};\nboundaryField\n{{\n{bf}}}\n",
        class_of::<T>()
    )
}

fn read<T: FieldValue>(
    m: &PolyMesh,
    g: &Geometry,
    internal: &str,
    entries: &[(&str, &str)],
) -> Result<GeoField<T>, granfoam::io::foam::FoamError> {
    let text = field_text::<T>(internal, entries);
    let f = parse_str(&text, "0/f").unwrap();
    let vf = VolField::<T>::from_file(&f, m)?;
    GeoField::from_vol(vf, m, g, "0/f")
}

fn field<T: FieldValue>(
    m: &PolyMesh,
    g: &Geometry,
    internal: &str,
    entries: &[(&str, &str)],
) -> GeoField<T> {
    read(m, g, internal, entries).unwrap()
}

fn err<T: FieldValue>(
    m: &PolyMesh,
    g: &Geometry,
    internal: &str,
    entries: &[(&str, &str)],
) -> String {
    match read::<T>(m, g, internal, entries) {
        Ok(_) => panic!("expected an error for {entries:?}"),
        Err(e) => e.to_string(),
    }
}

struct Coeffs<T> {
    vic: Vec<T>,
    vbc: Vec<T>,
    gic: Vec<T>,
    gbc: Vec<T>,
}

fn coeffs<T: FieldValue>(f: &GeoField<T>, m: &PolyMesh, g: &Geometry, patch: &str) -> Coeffs<T> {
    let pi = m.patch_index(patch).unwrap();
    let ctx = PatchCtx {
        mesh: m,
        geo: g,
        patch: pi,
    };
    let b = &f.bcs[pi];
    Coeffs {
        vic: b.value_internal_coeffs(&ctx),
        vbc: b.value_boundary_coeffs(&ctx, &f.boundary[pi]),
        gic: b.gradient_internal_coeffs(&ctx),
        gbc: b.gradient_boundary_coeffs(&ctx, &f.boundary[pi]),
    }
}

fn close<T: FieldValue>(a: &T, b: &T, what: &str) {
    for k in 0..T::N {
        assert!(
            (a.cmpt(k) - b.cmpt(k)).abs() < TOL,
            "{what}: {a:?} != {b:?} (component {k})"
        );
    }
}

fn all_close<T: FieldValue>(a: &[T], b: &[T], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (x, y) in a.iter().zip(b) {
        close(x, y, what);
    }
}

fn face_range(m: &PolyMesh, patch: &str) -> std::ops::Range<usize> {
    m.patches[m.patch_index(patch).unwrap()].range()
}

fn v(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The face value and gradient the coefficients give at the cell values `up` agree with
/// the condition's face values: vic⊙φ_P + vbc = φ_b and gic⊙φ_P + gbc = Δ(φ_b − φ_P) (when
/// the gradient is the one-sided difference).
fn consistent<T: FieldValue>(c: &Coeffs<T>, up: &[T], ub: &[T], delta: &[f64], what: &str) {
    for j in 0..up.len() {
        close(&c.vic[j].cmpt_mul(&up[j]).add(&c.vbc[j]), &ub[j], what);
        let sn = ub[j].add(&up[j].scale(-1.0)).scale(delta[j]);
        close(&c.gic[j].cmpt_mul(&up[j]).add(&c.gbc[j]), &sn, what);
    }
}

// ---------------------------------------------------------------------------------------

#[test]
fn fixed_gradient_scalar() {
    let (m, g) = mesh(2, 0.0);
    let f: GeoField<f64> = field(
        &m,
        &g,
        "uniform 3",
        &[(
            "bottom",
            "type fixedGradient; gradient uniform 2; value uniform 0;",
        )],
    );
    let pi = m.patch_index("bottom").unwrap();
    // cell centres at z = 0.5: Δ = 2, so φ_b = 3 + 2/2 = 4 (the value read is recomputed)
    assert_eq!(f.bcs[pi].type_name(), "fixedGradient");
    all_close(&f.boundary[pi], &[4.0, 4.0], "value");
    let c = coeffs(&f, &m, &g, "bottom");
    all_close(&c.vic, &[1.0, 1.0], "vic");
    all_close(&c.vbc, &[1.0, 1.0], "vbc");
    all_close(&c.gic, &[0.0, 0.0], "gic");
    all_close(&c.gbc, &[2.0, 2.0], "gbc");
    assert!(!f.bcs[pi].fixes_value());
}

#[test]
fn fixed_gradient_vector_and_missing_keyword() {
    let (m, g) = mesh(2, 0.0);
    let f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (1 1 1)",
        &[("top", "type fixedGradient; gradient uniform (2 0 -4);")],
    );
    let pi = m.patch_index("top").unwrap();
    all_close(&f.boundary[pi], &[v(2.0, 1.0, -1.0); 2], "value");
    let e = err::<f64>(
        &m,
        &g,
        "uniform 0",
        &[("top", "type fixedGradient;\n        value uniform 0;")],
    );
    assert!(e.contains("'gradient'") && e.contains("0/f:"), "{e}");
    assert!(
        e.contains("patch 'top'") && e.contains("fixedGradient"),
        "{e}"
    );
}

#[test]
fn slip_on_inclined_wall_removes_the_normal_component() {
    let (m, g) = mesh(1, 0.5);
    let f: GeoField<Vec3> = field(&m, &g, "uniform (1 2 3)", &[("top", "type slip;")]);
    let pi = m.patch_index("top").unwrap();
    let fr = face_range(&m, "top");
    let n = v(-1.0, 0.0, 2.0) / 5f64.sqrt();
    let s = g.face_areas[fr.start];
    close(&(s / s.norm()), &n, "top normal");
    // U_P = (1 2 3), n·U = (−1 + 6)/√5 = 5/√5: U_b = U − n (n·U) = (1 2 3) − (−1 0 2) = (2 2 1)
    let ub = v(2.0, 2.0, 1.0);
    close(&f.boundary[pi][0], &ub, "slip value");
    assert!(f.boundary[pi][0].dot(&n).abs() < TOL);
    let c = coeffs(&f, &m, &g, "top");
    let d = g.delta_coeffs[fr.start];
    let diag = v(1.0, 0.0, 2.0) / 5f64.sqrt();
    close(&c.vic[0], &(v(1.0, 1.0, 1.0) - diag), "vic = 1 − |n|");
    close(&c.gic[0], &(-d * diag), "gic = −Δ|n|");
    let up = v(1.0, 2.0, 3.0);
    close(&c.vbc[0], &(ub - c.vic[0].component_mul(&up)), "vbc");
    close(
        &c.gbc[0],
        &(d * (ub - up) + d * diag.component_mul(&up)),
        "gbc",
    );
    consistent(&c, &[up], &[ub], &[d], "slip");
    assert!(!f.bcs[pi].assignable());
    assert!(!f.bcs[pi].fixes_value());
    // scalars: zero gradient
    let p: GeoField<f64> = field(&m, &g, "uniform 7", &[("top", "type slip;")]);
    let c = coeffs(&p, &m, &g, "top");
    assert_eq!(
        (c.vic[0], c.vbc[0], c.gic[0], c.gbc[0]),
        (1.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(p.boundary[pi][0], 7.0);
}

#[test]
fn slip_after_a_solve_follows_the_new_cell_values() {
    let (m, g) = mesh(1, 0.5);
    let mut f: GeoField<Vec3> = field(&m, &g, "uniform (1 2 3)", &[("top", "type slip;")]);
    f.internal[0] = v(0.0, 0.0, 5.0);
    f.correct_bcs(&m, &g);
    let pi = m.patch_index("top").unwrap();
    let n = v(-1.0, 0.0, 2.0) / 5f64.sqrt();
    let up = v(0.0, 0.0, 5.0);
    let ub = up - n * n.dot(&up); // (0 0 5) − (−2 0 4) = (2 0 1)
    close(&f.boundary[pi][0], &v(2.0, 0.0, 1.0), "value");
    let d = g.delta_coeffs[face_range(&m, "top").start];
    consistent(&coeffs(&f, &m, &g, "top"), &[up], &[ub], &[d], "slip");
}

#[test]
fn symmetry_plane_and_symmetry() {
    let (m, g) = mesh(1, 0.5);
    let pi = m.patch_index("top").unwrap();
    for ty in ["symmetryPlane", "symmetry"] {
        let body = format!("type {ty};");
        let f: GeoField<Vec3> = field(&m, &g, "uniform (1 2 3)", &[("top", &body)]);
        assert_eq!(f.bcs[pi].type_name(), ty);
        close(&f.boundary[pi][0], &v(2.0, 2.0, 1.0), ty);
        let d = g.delta_coeffs[face_range(&m, "top").start];
        consistent(
            &coeffs(&f, &m, &g, "top"),
            &[v(1.0, 2.0, 3.0)],
            &[v(2.0, 2.0, 1.0)],
            &[d],
            ty,
        );
        // not written as a value
        let out = f.to_vol();
        assert!(out.boundary[pi].value.is_none(), "{ty} writes no value");
    }
    // the sides (x = 0, x = 1, y = 0, y = 1) are not a plane
    let e = err::<Vec3>(
        &m,
        &g,
        "uniform (0 0 0)",
        &[("sides", "type symmetryPlane;")],
    );
    assert!(e.contains("not planar") && e.contains("symmetry"), "{e}");
    // but are a symmetry: each face mirrors about its own plane
    let f: GeoField<Vec3> = field(&m, &g, "uniform (1 2 3)", &[("sides", "type symmetry;")]);
    let ps = m.patch_index("sides").unwrap();
    for (j, fi) in face_range(&m, "sides").enumerate() {
        let n = g.face_areas[fi] / g.face_areas[fi].norm();
        assert!(f.boundary[ps][j].dot(&n).abs() < TOL);
    }
}

#[test]
fn symmetry_of_a_symmetric_tensor() {
    let (m, g) = mesh(2, 0.0);
    // n = −z: R = diag(1 1 −1), R S R flips xz and yz, so their mean is zero
    let f: GeoField<SymmTensor> = field(
        &m,
        &g,
        "uniform (1 2 3 4 5 6)",
        &[("bottom", "type symmetryPlane;")],
    );
    let pi = m.patch_index("bottom").unwrap();
    close(
        &f.boundary[pi][0],
        &SymmTensor([1.0, 2.0, 0.0, 4.0, 0.0, 6.0]),
        "tensor value",
    );
    let c = coeffs(&f, &m, &g, "bottom");
    // D = d⊗d with d = (0 0 1): only zz
    close(
        &c.vic[0],
        &SymmTensor([1.0, 1.0, 1.0, 1.0, 1.0, 0.0]),
        "tensor vic",
    );
    let up = [SymmTensor([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]); 2];
    consistent(&c, &up, &f.boundary[pi], &[2.0, 2.0], "tensor");
}

#[test]
fn inlet_outlet_switches_with_the_flux_sign() {
    let (m, g) = mesh(2, 0.0);
    let mut f: GeoField<f64> = field(
        &m,
        &g,
        "uniform 5",
        &[(
            "top",
            "type inletOutlet; inletValue uniform 1; value uniform 9;",
        )],
    );
    let pi = m.patch_index("top").unwrap();
    // no flux yet: the value read is kept, zero gradient in the matrix
    all_close(&f.boundary[pi], &[9.0, 9.0], "value as read");
    let c = coeffs(&f, &m, &g, "top");
    all_close(&c.vic, &[1.0, 1.0], "vic before flux");
    let mut phi = vec![0.0; m.n_faces()];
    let fr = face_range(&m, "top");
    phi[fr.start] = -0.5; // inflow
    phi[fr.start + 1] = 0.5; // outflow
    hooks::set_flux(&mut f, &m, &phi);
    f.correct_bcs(&m, &g);
    all_close(
        &f.boundary[pi],
        &[1.0, 5.0],
        "in: inletValue, out: cell value",
    );
    let c = coeffs(&f, &m, &g, "top");
    all_close(&c.vic, &[0.0, 1.0], "vic");
    all_close(&c.vbc, &[1.0, 0.0], "vbc");
    all_close(&c.gic, &[-2.0, 0.0], "gic");
    all_close(&c.gbc, &[2.0, 0.0], "gbc");
    assert!(f.bcs[pi].fixes_value() && f.bcs[pi].assignable());
    // flux reversed
    phi[fr.start] = 0.5;
    phi[fr.start + 1] = -0.5;
    hooks::set_flux(&mut f, &m, &phi);
    f.correct_bcs(&m, &g);
    all_close(&f.boundary[pi], &[5.0, 1.0], "switched");
    // zero flux counts as outflow (pos0)
    phi[fr.start + 1] = 0.0;
    hooks::set_flux(&mut f, &m, &phi);
    f.correct_bcs(&m, &g);
    all_close(&f.boundary[pi], &[5.0, 5.0], "zero flux");
    // value omitted: the inlet value
    let f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[("top", "type inletOutlet; inletValue uniform (1 2 3);")],
    );
    all_close(
        &f.boundary[pi],
        &[v(1.0, 2.0, 3.0); 2],
        "value from inletValue",
    );
    let e = err::<f64>(&m, &g, "uniform 0", &[("top", "type inletOutlet;")]);
    assert!(e.contains("'inletValue'"), "{e}");
}

#[test]
fn pressure_inlet_outlet_velocity() {
    let (m, g) = mesh(2, 0.5);
    let mut f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (1 2 3)",
        &[(
            "top",
            "type pressureInletOutletVelocity; tangentialVelocity uniform (4 5 0);",
        )],
    );
    let pi = m.patch_index("top").unwrap();
    let fr = face_range(&m, "top");
    // value absent: the cell values
    all_close(&f.boundary[pi], &[v(1.0, 2.0, 3.0); 2], "initial");
    let mut phi = vec![0.0; m.n_faces()];
    phi[fr.start] = -1.0;
    phi[fr.start + 1] = 1.0;
    hooks::set_flux(&mut f, &m, &phi);
    f.correct_bcs(&m, &g);
    let n = v(-1.0, 0.0, 2.0) / 5f64.sqrt();
    let up = v(1.0, 2.0, 3.0);
    let t = v(4.0, 5.0, 0.0);
    // inflow: tangential part of t plus the normal part of U_P
    let u_in = (t - n * n.dot(&t)) + n * n.dot(&up);
    close(&f.boundary[pi][0], &u_in, "inflow");
    // by hand: t − n(n·t) = (4 5 0) − (−1 0 2)(−4/5) = (3.2 5 1.6); n(n·U) = (−1 0 2)
    close(&u_in, &v(2.2, 5.0, 3.6), "hand");
    close(&f.boundary[pi][1], &up, "outflow");
    let c = coeffs(&f, &m, &g, "top");
    let d: Vec<f64> = fr.clone().map(|fi| g.delta_coeffs[fi]).collect();
    let diag = v(
        (1.0 - n.x * n.x).sqrt(),
        (1.0 - n.y * n.y).sqrt(),
        (1.0 - n.z * n.z).sqrt(),
    );
    close(&c.vic[0], &(v(1.0, 1.0, 1.0) - diag), "vic inflow");
    close(&c.vic[1], &v(1.0, 1.0, 1.0), "vic outflow");
    close(&c.gic[1], &v(0.0, 0.0, 0.0), "gic outflow");
    consistent(&c, &[up, up], &f.boundary[pi], &d, "pIOV");
    // on a scalar field it is refused
    let e = err::<f64>(
        &m,
        &g,
        "uniform 0",
        &[("top", "type pressureInletOutletVelocity;")],
    );
    assert!(e.contains("vector fields only"), "{e}");
}

#[test]
fn fixed_flux_pressure_gradient_is_set_by_the_solver() {
    let (m, g) = mesh(2, 0.0);
    let mut p: GeoField<f64> = field(
        &m,
        &g,
        "uniform 1",
        &[("bottom", "type fixedFluxPressure;")],
    );
    let u: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[("bottom", "type fixedValue; value uniform (0 0 -0.25);")],
    );
    let pi = m.patch_index("bottom").unwrap();
    // no gradient yet: zero gradient
    all_close(&p.boundary[pi], &[1.0, 1.0], "initial");
    // φ_HbyA = 1 out of each bottom face, φ_U = S·U_b = (0 0 −1)·(0 0 −0.25) = 0.25,
    // rAU_f = 0.5, |S| = 1: snGrad = (1 − 0.25)/(1·0.5) = 1.5
    let mut phi_hbya = vec![0.0; m.n_faces()];
    for fi in face_range(&m, "bottom") {
        phi_hbya[fi] = 1.0;
    }
    let rau_f = vec![0.5; m.n_faces()];
    hooks::constrain_pressure(&mut p, &m, &g, &phi_hbya, &u, &rau_f);
    p.correct_bcs(&m, &g);
    let c = coeffs(&p, &m, &g, "bottom");
    all_close(&c.gbc, &[1.5, 1.5], "gbc = snGrad");
    all_close(&c.vbc, &[0.75, 0.75], "vbc = snGrad/Δ");
    all_close(&c.vic, &[1.0, 1.0], "vic");
    all_close(&c.gic, &[0.0, 0.0], "gic");
    all_close(&p.boundary[pi], &[1.75, 1.75], "value");
    // the corrected flux φ_HbyA − rAU_f |S| snGrad equals φ_U
    assert!((1.0f64 - 0.5 * 1.5 - 0.25).abs() < TOL);
    // the gradient is written
    let w = p.bcs[pi].write_entries();
    assert_eq!(w[0].0, "gradient");
    // a plain fixedGradient is not touched by constrain_pressure
    let mut q: GeoField<f64> = field(
        &m,
        &g,
        "uniform 1",
        &[("bottom", "type fixedGradient; gradient uniform 3;")],
    );
    hooks::constrain_pressure(&mut q, &m, &g, &phi_hbya, &u, &rau_f);
    all_close(
        &coeffs(&q, &m, &g, "bottom").gbc,
        &[3.0, 3.0],
        "fixedGradient kept",
    );
}

#[test]
fn moving_wall_velocity_is_fixed_value_on_a_static_mesh() {
    let (m, g) = mesh(2, 0.0);
    let f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[("top", "type movingWallVelocity; value uniform (1 0 0);")],
    );
    let pi = m.patch_index("top").unwrap();
    assert_eq!(f.bcs[pi].type_name(), "movingWallVelocity");
    let c = coeffs(&f, &m, &g, "top");
    all_close(&c.vic, &[v(0.0, 0.0, 0.0); 2], "vic");
    all_close(&c.vbc, &[v(1.0, 0.0, 0.0); 2], "vbc");
    all_close(&c.gic, &[v(-2.0, -2.0, -2.0); 2], "gic");
    all_close(&c.gbc, &[v(2.0, 0.0, 0.0); 2], "gbc");
    assert!(f.bcs[pi].fixes_value() && !f.bcs[pi].assignable());
    let e = err::<Vec3>(
        &m,
        &g,
        "uniform (0 0 0)",
        &[("top", "type movingWallVelocity;")],
    );
    assert!(e.contains("'value'") && e.contains("0/f:"), "{e}");
}

#[test]
fn rotating_wall_velocity_is_omega_cross_r() {
    let (m, g) = mesh(2, 0.0);
    let mut f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[(
            "sides",
            "type rotatingWallVelocity; origin (1 0.5 0); axis (0 0 2); omega 3;",
        )],
    );
    let pi = m.patch_index("sides").unwrap();
    for (j, fi) in face_range(&m, "sides").enumerate() {
        let c = g.face_centres[fi];
        let r = c - v(1.0, 0.5, 0.0);
        let n = g.face_areas[fi] / g.face_areas[fi].norm();
        // ω ẑ × r = ω (−r_y, r_x, 0), less the normal part
        let u = 3.0 * v(-r.y, r.x, 0.0);
        let u = u - n * n.dot(&u);
        close(&f.boundary[pi][j], &u, "ω × r");
        assert!(f.boundary[pi][j].dot(&n).abs() < TOL);
    }
    // the face x = 2 (centre (2 0.5 0.5)): r = (1 0 0.5), ω ẑ × r = (0 3 0), tangential
    let j = face_range(&m, "sides")
        .position(|fi| (g.face_centres[fi] - v(2.0, 0.5, 0.5)).norm() < 1e-12)
        .unwrap();
    close(&f.boundary[pi][j], &v(0.0, 3.0, 0.0), "hand");
    let c = coeffs(&f, &m, &g, "sides");
    close(&c.vbc[j], &v(0.0, 3.0, 0.0), "vbc");
    close(&c.vic[j], &v(0.0, 0.0, 0.0), "vic");
    // ω from a table, evaluated at the time given
    let mut f2: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[(
            "sides",
            "type rotatingWallVelocity; origin (1 0.5 0); axis (0 0 1); omega table ((0 0) (2 6)); value uniform (0 0 0);",
        )],
    );
    // value given: kept until a time is given
    close(&f2.boundary[pi][j], &v(0.0, 0.0, 0.0), "value read");
    hooks::set_time(&mut f2, 1.0);
    f2.correct_bcs(&m, &g);
    close(&f2.boundary[pi][j], &v(0.0, 3.0, 0.0), "ω(1) = 3");
    hooks::set_time(&mut f, 10.0);
    f.correct_bcs(&m, &g);
    close(&f.boundary[pi][j], &v(0.0, 3.0, 0.0), "constant ω");
    let e = err::<Vec3>(
        &m,
        &g,
        "uniform (0 0 0)",
        &[(
            "sides",
            "type rotatingWallVelocity; origin (0 0 0); omega 1;",
        )],
    );
    assert!(e.contains("'axis'") && e.contains("0/f:"), "{e}");
    let e = err::<Vec3>(
        &m,
        &g,
        "uniform (0 0 0)",
        &[(
            "sides",
            "type rotatingWallVelocity; origin (0 0 0); axis (0 0 1); omega sine 1;",
        )],
    );
    assert!(e.contains("sine") && e.contains("table"), "{e}");
}

#[test]
fn uniform_fixed_value_interpolates_in_time() {
    let (m, g) = mesh(2, 0.0);
    let mut f: GeoField<Vec3> = field(
        &m,
        &g,
        "uniform (0 0 0)",
        &[(
            "bottom",
            "type uniformFixedValue; uniformValue table ((0 (0 0 0)) (1 (2 0 0)) (3 (2 4 0)));",
        )],
    );
    let pi = m.patch_index("bottom").unwrap();
    // value absent: computed at t = 0
    all_close(&f.boundary[pi], &[v(0.0, 0.0, 0.0); 2], "t = 0");
    for (t, want) in [
        (0.5, v(1.0, 0.0, 0.0)),
        (2.0, v(2.0, 2.0, 0.0)),
        (9.0, v(2.0, 4.0, 0.0)),
        (-1.0, v(0.0, 0.0, 0.0)),
    ] {
        hooks::set_time(&mut f, t);
        f.correct_bcs(&m, &g);
        all_close(&f.boundary[pi], &[want; 2], &format!("t = {t}"));
        let c = coeffs(&f, &m, &g, "bottom");
        all_close(&c.vbc, &[want; 2], "vbc");
        all_close(&c.gbc, &[want * 2.0; 2], "gbc");
    }
    let p: GeoField<f64> = field(
        &m,
        &g,
        "uniform 0",
        &[("bottom", "type uniformFixedValue; uniformValue constant 4;")],
    );
    all_close(&p.boundary[pi], &[4.0, 4.0], "constant");
    let e = err::<f64>(
        &m,
        &g,
        "uniform 0",
        &[("bottom", "type uniformFixedValue;")],
    );
    assert!(e.contains("'uniformValue'"), "{e}");
    let e = err::<f64>(
        &m,
        &g,
        "uniform 0",
        &[(
            "bottom",
            "type uniformFixedValue; uniformValue table ((1 0) (0 1));",
        )],
    );
    assert!(e.contains("increase"), "{e}");
}

#[test]
fn function1_forms() {
    let parse = |s: &str, w: usize| {
        let f = parse_str(&format!("x {s};"), "d").unwrap();
        Function1::parse(f.dict.stream("x").unwrap(), w)
    };
    assert_eq!(parse("5", 1).unwrap().scalar(3.0), 5.0);
    assert_eq!(parse("constant 2.5", 1).unwrap().scalar(0.0), 2.5);
    assert_eq!(
        parse("uniform (1 2 3)", 3).unwrap().value(0.0),
        vec![1.0, 2.0, 3.0]
    );
    let t = parse("table ((0 0) (1 10) (2 0))", 1).unwrap();
    assert_eq!(t.scalar(0.25), 2.5);
    assert_eq!(t.scalar(1.5), 5.0);
    assert_eq!(t.scalar(5.0), 0.0);
    assert!(parse("(1 2)", 3).is_err());
    assert!(parse("table ((0 1 2))", 1).is_err());
}

#[test]
fn unknown_type_lists_the_valid_ones() {
    let (m, g) = mesh(1, 0.0);
    let e = err::<f64>(&m, &g, "uniform 0", &[("top", "type stickyWall;")]);
    assert!(e.contains("stickyWall") && e.contains("0/f:"), "{e}");
    for t in [
        "fixedGradient",
        "slip",
        "symmetryPlane",
        "symmetry",
        "inletOutlet",
        "fixedFluxPressure",
        "pressureInletOutletVelocity",
        "movingWallVelocity",
        "rotatingWallVelocity",
        "uniformFixedValue",
    ] {
        assert!(VALID_TYPES.contains(&t), "{t} not in VALID_TYPES");
        assert!(e.contains(t), "{e} lacks {t}");
    }
    for t in granfoam::fields::bc::selection::TYPES {
        assert!(VALID_TYPES.contains(t), "{t} not in VALID_TYPES");
    }
    // the location is the line of the patch entry (line 17 of the file: the brace of `top`)
    assert!(e.starts_with("0/f:17:"), "{e}");
    let e = err::<f64>(
        &m,
        &g,
        "uniform 0",
        &[(
            "top",
            "type rotatingWallVelocity; origin (0 0 0); axis (0 0 1); omega 1;",
        )],
    );
    assert!(e.contains("vector fields only"), "{e}");
}

// ---------------------------------------------------------------------------------------

const U_TEXT: &str = r#"FoamFile
{
    version     2.0;
    format      ascii;
    class       volVectorField;
    object      U;
}
dimensions      [0 1 -1 0 0 0 0];
internalField   uniform (1 0 0);
boundaryField
{
    bottom
    {
        type            rotatingWallVelocity;
        origin          (0 0 0);
        axis            (0 0 1);
        omega           table ((0 0) (1 2));
        myNote          "kept verbatim";
        value           uniform (0 0 0);
    }
    top
    {
        type            pressureInletOutletVelocity;
        phi             phi;
        tangentialVelocity uniform (0 0 0);
        value           uniform (0 0 0);
    }
    sides
    {
        type            slip;
        someSolverHint  42;
    }
}
"#;

const P_TEXT: &str = r#"FoamFile
{
    version     2.0;
    format      ascii;
    class       volScalarField;
    object      p;
}
dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    bottom
    {
        type            fixedFluxPressure;
        rho             rhok;
    }
    top
    {
        type            inletOutlet;
        inletValue      uniform 0;
        value           uniform 0;
    }
    sides
    {
        type            uniformFixedValue;
        uniformValue    constant 3;
    }
}
"#;

fn round_trip<T: FieldValue>(
    m: &PolyMesh,
    g: &Geometry,
    text: &str,
    name: &str,
) -> (VolField<T>, VolField<T>) {
    let dir = std::env::temp_dir().join(format!("gf-bc-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let vf = granfoam::fields::read_vol_field::<T>(&dir, name, m).unwrap();
    let gf = GeoField::from_vol(vf.clone(), m, g, &path.display().to_string()).unwrap();
    let out = gf.to_vol();
    let bytes = file_bytes(&out.header(Format::Ascii, "0"), &out.to_dict(), &[]);
    let back = parse_str(std::str::from_utf8(&bytes).unwrap(), name).unwrap();
    let again = VolField::<T>::from_file(&back, m).unwrap();
    // and the written file builds the same conditions again
    GeoField::from_vol(again.clone(), m, g, name).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (vf, again)
}

#[test]
fn round_trip_keeps_types_and_unknown_keywords() {
    let (m, g) = mesh(2, 0.0);
    let (vf, again) = round_trip::<Vec3>(&m, &g, U_TEXT, "U");
    for (a, b) in vf.boundary.iter().zip(&again.boundary) {
        assert_eq!(a.bc_type, b.bc_type);
        assert_eq!(a.dict, b.dict, "patch {}: keywords changed", a.patch);
    }
    let bottom = &again.boundary[m.patch_index("bottom").unwrap()];
    assert_eq!(bottom.dict.word("myNote").as_deref(), Some("kept verbatim"));
    assert!(bottom.dict.contains("omega") && bottom.dict.contains("origin"));
    let sides = &again.boundary[m.patch_index("sides").unwrap()];
    assert_eq!(sides.dict.scalar("someSolverHint"), Some(42.0));
    assert!(sides.value.is_none(), "slip writes no value");

    let (vf, again) = round_trip::<f64>(&m, &g, P_TEXT, "p");
    for (a, b) in vf.boundary.iter().zip(&again.boundary) {
        assert_eq!(a.bc_type, b.bc_type);
        // fixedFluxPressure writes its current gradient (as OpenFOAM does)
        let mut b = b.dict.clone();
        if a.bc_type == "fixedFluxPressure" && !a.dict.contains("gradient") {
            assert!(
                b.remove("gradient"),
                "fixedFluxPressure writes its gradient"
            );
        }
        assert_eq!(a.dict, b, "patch {}: keywords changed", a.patch);
    }
    let bottom = &again.boundary[m.patch_index("bottom").unwrap()];
    assert_eq!(bottom.dict.word("rho").as_deref(), Some("rhok"));
    let sides = &again.boundary[m.patch_index("sides").unwrap()];
    assert_eq!(
        sides.value.as_deref(),
        Some(&[3.0; 6][..]),
        "computed value written"
    );
}

#[test]
fn function1_table_rows_whose_time_equals_the_value_size() {
    // `(3 (2 4 0))` is also the sized list 3(2 4 0) to a generic parser
    let f = parse_str(
        "x table ((0 (0 0 0)) (3 (2 4 0)) (4 (2.5 4 0)) (1e1 (1 1 1)));",
        "d",
    )
    .unwrap();
    let t = Function1::parse(f.dict.stream("x").unwrap(), 3).unwrap();
    assert_eq!(t.value(3.0), vec![2.0, 4.0, 0.0]);
    assert_eq!(t.value(4.0), vec![2.5, 4.0, 0.0]);
    assert_eq!(t.value(1.5), vec![1.0, 2.0, 0.0]);
    let f = parse_str("x table ((0 0) (1 (7)) (2 8));", "d").unwrap();
    let t = Function1::parse(f.dict.stream("x").unwrap(), 1).unwrap();
    assert_eq!(t.scalar(1.0), 7.0);
}
