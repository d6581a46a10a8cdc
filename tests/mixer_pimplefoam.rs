//! pimpleFoam's laminar/mixerVesselAMI2D tutorial (foam-cases/mixerVesselAMI2D: the tutorial
//! unmodified, meshed by prepare.sh as its makeMesh does): a 2-D stirred vessel, the rotor
//! cellZone (hub + 4 blades) turning at ω = 6.2832 rad/s inside a baffled tank, joined by
//! the cyclicAMI pair AMI1/AMI2; laminar, ν = 1e-5, PIMPLE with 2 outer correctors,
//! linearUpwind, adjustTimeStep maxCo 0.5, correctPhi yes.
//!
//! granfoam's velocity along a radial line (angle 20°, between a blade and a baffle, z mid
//! plane, one point in the middle of each of the 32 radial cell layers from the hub at
//! r = 0.02 to the tank at r = 0.1; the value of the cell holding the point, on the mesh as
//! it stands at the end time) agrees with pimpleFoam's serial run within 5 % (relative L2 of
//! (Ux, Uy) over the line):
//! * `mixer_short_run_matches_pimplefoam` (always): shortened run to t = 0.5 against the
//!   committed golden sample; where OpenFOAM is installed also against a live pimpleFoam run
//!   (tests/reference/pimplefoam-mixer.sh 0.5), else a printed SKIP.
//! * `mixer_full_run_matches_pimplefoam` (`--ignored`, release): the tutorial's endTime 5.
//!
//! Golden data: tests/reference/golden/mixerVesselAMI2D-pimpleFoam (U_radial_t0.5.csv,
//! U_radial_t5.csv, the gzipped polyMesh granfoam runs on here; regenerate with
//! tests/reference/pimplefoam-mixer.sh 0.5 and ... 5).

mod common;
use common::{copy_dir, repo};

use granfoam::fields::read_vol_field;
use granfoam::mesh::{read_poly_mesh_dir, Geometry, Vec3};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

const TOL: f64 = 0.05;
/// Radius of the AMI interface (rotor inside, stator outside).
const R_AMI: f64 = 0.06;

fn golden() -> PathBuf {
    repo().join("tests/reference/golden/mixerVesselAMI2D-pimpleFoam")
}

fn openfoam_available() -> bool {
    Path::new("/usr/bin/pimpleFoam").exists()
}

/// The tutorial case with the committed mesh and endTime `end`.
fn make_case(end: &str) -> PathBuf {
    let case = std::env::temp_dir().join(format!("gf-mixer-{end}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&case);
    copy_dir(&repo().join("foam-cases/mixerVesselAMI2D"), &case);
    copy_dir(&golden().join("polyMesh"), &case.join("constant/polyMesh"));
    // as prepare.sh CASE END does
    let cd = case.join("system/controlDict");
    let text = std::fs::read_to_string(&cd).unwrap();
    let mut n = 0;
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("endTime") {
                n += 1;
                format!("endTime         {end};")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(n, 1, "controlDict: one endTime line expected");
    std::fs::write(&cd, text + "\n").unwrap();
    case
}

/// OpenFOAM's `sets` csv: x,y,z,U_0,U_1,U_2.
fn read_sample(path: &Path) -> Vec<(Vec3, Vec3)> {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            assert_eq!(v.len(), 6, "{}: bad line {l}", path.display());
            (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]))
        })
        .collect()
}

/// granfoam's U at `points`: the value of the cell holding each point, on the mesh at time
/// `tn` (constant/polyMesh with the points granfoam wrote to `tn`/polyMesh/points).
fn sample(case: &Path, tn: &str, points: &[Vec3]) -> Vec<Vec3> {
    let pm = case.join(format!("sample-mesh-{tn}"));
    let _ = std::fs::remove_dir_all(&pm);
    copy_dir(&case.join("constant/polyMesh"), &pm);
    let moved = case.join(tn).join("polyMesh");
    assert!(
        moved.join("points").exists(),
        "granfoam wrote no {}/polyMesh/points",
        tn
    );
    let _ = std::fs::remove_file(pm.join("points.gz"));
    std::fs::copy(moved.join("points"), pm.join("points")).unwrap();
    let mesh = read_poly_mesh_dir(&pm).unwrap();
    let geo = Geometry::new(&mesh);
    let u = read_vol_field::<Vec3>(&case.join(tn), "U", &mesh).unwrap();
    let cf = geo.cell_faces(&mesh);
    points
        .iter()
        .map(|p| {
            let cell = (0..mesh.n_cells)
                .find(|&c| {
                    cf.faces[cf.offsets[c]..cf.offsets[c + 1]].iter().all(|&f| {
                        let f = f as usize;
                        let s = if mesh.owner[f] as usize == c {
                            geo.face_areas[f]
                        } else {
                            -geo.face_areas[f]
                        };
                        (p - geo.face_centres[f]).dot(&s) <= 1e-12 * s.norm()
                    })
                })
                .unwrap_or_else(|| panic!("no cell holds sample point {p:?}"));
            u.internal[cell]
        })
        .collect()
}

/// Relative L2 difference of the in-plane velocity over the points with `keep(r)`.
fn rel_l2(ours: &[Vec3], theirs: &[(Vec3, Vec3)], keep: impl Fn(f64) -> bool) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, (x, b)) in ours.iter().zip(theirs) {
        if keep(x.x.hypot(x.y)) {
            num += (a.x - b.x).powi(2) + (a.y - b.y).powi(2);
            den += b.x * b.x + b.y * b.y;
        }
    }
    (num / den).sqrt()
}

/// Print the line and the figures; return the relative L2 difference over the whole line.
fn compare(ours: &[Vec3], theirs: &[(Vec3, Vec3)], what: &str) -> f64 {
    eprintln!("{what}:\n      r       Ux(gf)     Ux(OF)     Uy(gf)     Uy(OF)");
    for (a, (x, b)) in ours.iter().zip(theirs) {
        eprintln!(
            "  {:.5} {:10.6} {:10.6} {:10.6} {:10.6}",
            x.x.hypot(x.y),
            a.x,
            b.x,
            a.y,
            b.y
        );
    }
    let all = rel_l2(ours, theirs, |_| true);
    let rotor = rel_l2(ours, theirs, |r| r < R_AMI);
    let stator = rel_l2(ours, theirs, |r| r > R_AMI);
    eprintln!(
        "{what}: relative L2 of (Ux, Uy) over the line {:.4} (rotor part {:.4}, stator part {:.4})",
        all, rotor, stator
    );
    all
}

fn run_and_compare(end: &str, live: bool) {
    let case = make_case(end);
    let t0 = Instant::now();
    let t = granfoam::solver::run::run(&case, true, Arc::new(AtomicBool::new(false))).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let end_v: f64 = end.parse().unwrap();
    assert!((t - end_v).abs() < 1e-9, "ended at {t}");
    eprintln!("granfoam to t = {end}: {wall:.1} s wall");
    let gold = read_sample(&golden().join(format!("U_radial_t{end}.csv")));
    assert_eq!(gold.len(), 32);
    let pts: Vec<Vec3> = gold.iter().map(|(x, _)| *x).collect();
    let ours = sample(&case, end, &pts);
    let e = compare(
        &ours,
        &gold,
        &format!("mixerVesselAMI2D t = {end} vs pimpleFoam golden"),
    );
    assert!(e <= TOL, "t = {end}: relative L2 {e:.4} > {TOL} (golden)");
    if live {
        if openfoam_available() {
            let out = case.join("live");
            let st = Command::new("bash")
                .arg(repo().join("tests/reference/pimplefoam-mixer.sh"))
                .arg(end)
                .arg(&out)
                .status()
                .unwrap();
            assert!(st.success(), "pimplefoam-mixer.sh failed");
            let theirs = read_sample(&out.join(format!("U_radial_t{end}.csv")));
            let e = compare(
                &ours,
                &theirs,
                &format!("mixerVesselAMI2D t = {end} vs pimpleFoam (live run)"),
            );
            assert!(e <= TOL, "t = {end}: relative L2 {e:.4} > {TOL} (live)");
            let drift = rel_l2(
                &theirs.iter().map(|(_, u)| *u).collect::<Vec<_>>(),
                &gold,
                |_| true,
            );
            eprintln!("live pimpleFoam vs committed golden: relative L2 {drift:.2e}");
        } else {
            eprintln!("SKIP live comparison: pimpleFoam not installed");
        }
    }
    let _ = std::fs::remove_dir_all(&case);
}

#[test]
fn mixer_short_run_matches_pimplefoam() {
    run_and_compare("0.5", true);
}

#[test]
#[ignore = "full tutorial run to t = 5 (release: cargo test --release --test mixer_pimplefoam -- --ignored --nocapture)"]
fn mixer_full_run_matches_pimplefoam() {
    run_and_compare("5", false);
}
