//! Mesh-reading benchmark: granfoam against OpenFOAM's checkMesh on the same meshes.
//!
//! ```text
//! cargo bench --bench mesh_read                     # 100x100x100 hex box (1M cells)
//! cargo bench --bench mesh_read -- --cells 125000   # n x n x n box with n = round(cbrt(cells))
//! cargo bench --bench mesh_read -- --reps 7 --of-reps 3 --no-openfoam --breakdown
//! cargo bench --bench mesh_read -- --read-only      # only the three reads
//! cargo bench --bench mesh_read -- --profile ascii  # only read one copy (ascii|binary|gzip), for perf
//! ```
//!
//! Options: `--cells N` / `--n n` mesh size; `--reps R` repetitions of each granfoam phase
//! (default 5); `--of-reps R` checkMesh runs per copy (default 3, 0 to skip); `--no-openfoam`
//! use granfoam's own mesh generator and skip checkMesh; `--breakdown` also time the parse of
//! each polyMesh file; `--read-only`; `--profile ascii|binary|gzip`.
//!
//! The meshes are generated once into `target/bench-mesh/box<n>-<generator>/{ascii,binary,
//! ascii-gz}` (reused when a stamp file says they have the right size): with OpenFOAM's
//! `blockMesh` (graded, so that point coordinates carry all their digits as in a real mesh),
//! a binary copy by `foamFormatConvert` (`writeFormat binary`) and a gzipped copy of the ASCII
//! files; without OpenFOAM, with granfoam's own builder and writer (then the checkMesh
//! comparison is unavailable). The three copies must read to identical meshes (exit status 1
//! otherwise).
//!
//! Timed (median and minimum of the repetitions, and CPU time): `read_poly_mesh_dir` on the
//! three copies, `Geometry::new`, `mesh::check::check`, and the wall time of `checkMesh`
//! processes on the ASCII and binary copies (median; peak RSS from `/usr/bin/time`), with the
//! ratios granfoam/checkMesh. Peak resident memory is VmHWM, reset before each run through
//! `/proc/self/clear_refs`: the table shows the first run's peak and, in parentheses, the
//! part above what the process already held. The last line is one JSON object.

use granfoam::io::foam::{read_file, Format};
use granfoam::mesh::builder::{build, CellShape, PatchSpec};
use granfoam::mesh::check::check;
use granfoam::mesh::geometry::Geometry;
use granfoam::mesh::io::{read_poly_mesh_dir, write_poly_mesh_dir};
use granfoam::mesh::poly_mesh::{PolyMesh, Vec3};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

struct Args {
    n: usize,
    reps: usize,
    of_reps: usize,
    openfoam: bool,
    breakdown: bool,
    /// Only time reading (skip geometry, check and checkMesh); for profiling.
    read_only: bool,
    /// `--profile ascii|binary|gzip`: only read that copy `reps` times (for perf).
    profile: Option<String>,
}

fn parse_args() -> Args {
    let mut a = Args {
        n: 100,
        reps: 5,
        of_reps: 3,
        openfoam: true,
        breakdown: false,
        read_only: false,
        profile: None,
    };
    let v: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    let num = |i: usize, what: &str| -> usize {
        v.get(i + 1)
            .and_then(|s| s.replace('_', "").parse().ok())
            .unwrap_or_else(|| panic!("{what} expects a number"))
    };
    while i < v.len() {
        match v[i].as_str() {
            "--cells" => {
                let c = num(i, "--cells") as f64;
                a.n = (c.cbrt().round() as usize).max(1);
                i += 1;
            }
            "--n" => {
                a.n = num(i, "--n").max(1);
                i += 1;
            }
            "--reps" => {
                a.reps = num(i, "--reps").max(1);
                i += 1;
            }
            "--of-reps" => {
                a.of_reps = num(i, "--of-reps");
                i += 1;
            }
            "--no-openfoam" => a.openfoam = false,
            "--breakdown" => a.breakdown = true,
            "--read-only" => a.read_only = true,
            "--profile" => {
                a.profile = v.get(i + 1).cloned();
                i += 1;
            }
            // `cargo bench` passes `--bench`; ignore what we do not know.
            _ => {}
        }
        i += 1;
    }
    a
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Peak resident set size of this process in MiB (VmHWM).
fn vm_hwm_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let l = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = l.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Reset VmHWM to the current RSS (Linux >= 4.0); false when not possible.
fn reset_hwm() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

fn openfoam_available() -> bool {
    Command::new("sh")
        .arg("-c")
        .arg("command -v blockMesh && command -v checkMesh && command -v foamFormatConvert")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// Environment for the OpenFOAM utilities (the Debian package needs WM_PROJECT_DIR).
fn of_cmd(exe: &str) -> Command {
    let mut c = Command::new(exe);
    if std::env::var_os("WM_PROJECT_DIR").is_none() {
        c.env("WM_PROJECT_DIR", "/usr/share/openfoam");
    }
    c
}

const HEADER: &str = "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n    object      OBJ;\n}\n";

fn foam_dict(object: &str, body: &str) -> String {
    format!("{}\n{}\n", HEADER.replace("OBJ", object), body)
}

fn write_case_system(case: &Path, n: usize, format: &str, compression: &str) {
    let sys = case.join("system");
    std::fs::create_dir_all(&sys).unwrap();
    let control = format!(
        "application checkMesh;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime 1;\ndeltaT 1;\n\
         writeControl timeStep;\nwriteInterval 1;\npurgeWrite 0;\nwriteFormat {format};\nwritePrecision 6;\n\
         writeCompression {compression};\ntimeFormat general;\ntimePrecision 6;\nrunTimeModifiable false;\n"
    );
    std::fs::write(sys.join("controlDict"), foam_dict("controlDict", &control)).unwrap();
    let block = format!(
        "convertToMeters 1;\n\
         vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));\n\
         blocks (hex (0 1 2 3 4 5 6 7) ({n} {n} {n}) simpleGrading (2 3 0.5));\n\
         edges ();\n\
         boundary\n(\n    walls\n    {{\n        type wall;\n        faces ((0 3 2 1) (0 4 7 3) (0 1 5 4));\n    }}\n\
             outlet\n    {{\n        type patch;\n        faces ((4 5 6 7) (2 6 5 1) (3 7 6 2));\n    }}\n);\n\
         mergePatchPairs ();\n"
    );
    std::fs::write(
        sys.join("blockMeshDict"),
        foam_dict("blockMeshDict", &block),
    )
    .unwrap();
    std::fs::write(
        sys.join("fvSchemes"),
        foam_dict(
            "fvSchemes",
            "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n\
             divSchemes { default none; }\nlaplacianSchemes { default Gauss linear corrected; }\n\
             interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n",
        ),
    )
    .unwrap();
    std::fs::write(sys.join("fvSolution"), foam_dict("fvSolution", "")).unwrap();
}

fn run_quiet(mut c: Command, what: &str, log: &Path) {
    let out = std::fs::File::create(log).unwrap();
    let err = out.try_clone().unwrap();
    let st = c
        .stdout(out)
        .stderr(err)
        .status()
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    if !st.success() {
        panic!("{what} failed; see {}", log.display());
    }
}

/// The hex box built with granfoam's own builder, graded as the blockMesh one.
fn granfoam_box(n: usize) -> PolyMesh {
    let grade = |i: usize, r: f64| -> f64 {
        // blockMesh simpleGrading: geometric spacing with last/first = r
        let t = i as f64 / n as f64;
        if (r - 1.0).abs() < 1e-12 || n == 1 {
            t
        } else {
            let q = r.powf(1.0 / (n as f64 - 1.0));
            (q.powf(i as f64) - 1.0) / (q.powf(n as f64) - 1.0)
        }
    };
    let m = n + 1;
    let mut pts = Vec::with_capacity(m * m * m);
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                pts.push(Vec3::new(grade(i, 2.0), grade(j, 3.0), grade(k, 0.5)));
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| (i + m * (j + m * k)) as u32;
    let mut cells = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                cells.push(CellShape::Hex([
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ]));
            }
        }
    }
    let patches = vec![
        PatchSpec::new("walls", "wall"),
        PatchSpec::new("outlet", "patch"),
    ];
    build(
        pts,
        &cells,
        patches,
        |_, _, c| usize::from(c.x > 1.0 - 1e-9 || c.y > 1.0 - 1e-9 || c.z > 1.0 - 1e-9),
        vec![],
    )
    .expect("build box")
}

/// Make (or reuse) the ASCII, binary and gzip-compressed ASCII meshes; returns the three case
/// directories and the generator used.
fn prepare(root: &Path, n: usize, openfoam: bool) -> (PathBuf, PathBuf, PathBuf, &'static str) {
    let gen = if openfoam { "blockMesh" } else { "granfoam" };
    let dir = root.join(format!("box{n}-{gen}"));
    let ascii = dir.join("ascii");
    let binary = dir.join("binary");
    let ascii_gz = dir.join("ascii-gz");
    let stamp = dir.join("stamp.json");
    let want = json!({"n": n, "cells": n * n * n, "generator": gen, "version": 3}).to_string();
    let pm = |c: &Path| c.join("constant/polyMesh");
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(want.as_str())
        && ["points", "faces", "owner", "neighbour", "boundary"]
            .iter()
            .all(|f| {
                let gz = pm(&ascii_gz).join(f);
                pm(&ascii).join(f).exists()
                    && pm(&binary).join(f).exists()
                    && (gz.exists() || gz.with_extension("gz").exists())
            })
    {
        eprintln!("reusing meshes in {}", dir.display());
        return (ascii, binary, ascii_gz, gen);
    }
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let t = Instant::now();
    if openfoam {
        eprintln!(
            "generating {n}^3 hex box with blockMesh in {} ...",
            ascii.display()
        );
        write_case_system(&ascii, n, "ascii", "off");
        let mut c = of_cmd("blockMesh");
        c.arg("-case").arg(&ascii);
        run_quiet(c, "blockMesh", &dir.join("log.blockMesh"));
        eprintln!(
            "converting to binary with foamFormatConvert in {} ...",
            binary.display()
        );
        for (case, fmt, comp) in [(&binary, "binary", "off")] {
            write_case_system(case, n, fmt, comp);
            std::fs::create_dir_all(pm(case)).unwrap();
            for e in std::fs::read_dir(pm(&ascii)).unwrap() {
                let e = e.unwrap();
                if e.file_type().unwrap().is_file() {
                    std::fs::copy(e.path(), pm(case).join(e.file_name())).unwrap();
                }
            }
            let mut c = of_cmd("foamFormatConvert");
            c.arg("-constant").arg("-case").arg(case);
            run_quiet(
                c,
                "foamFormatConvert",
                &dir.join(format!("log.foamFormatConvert.{fmt}-{comp}")),
            );
        }
    } else {
        eprintln!(
            "generating {n}^3 hex box with granfoam's builder in {} ...",
            dir.display()
        );
        let mesh = granfoam_box(n);
        for (case, fmt) in [(&ascii, Format::Ascii), (&binary, Format::Binary)] {
            std::fs::create_dir_all(pm(case)).unwrap();
            write_poly_mesh_dir(&pm(case), &mesh, fmt, false).expect("write mesh");
        }
    }
    // the compressed copy: the ASCII files gzipped as they are (foamFormatConvert would
    // rewrite the points with 6 digits instead of blockMesh's 10)
    eprintln!("gzipping the ASCII mesh into {} ...", ascii_gz.display());
    write_case_system(&ascii_gz, n, "ascii", "on");
    std::fs::create_dir_all(pm(&ascii_gz)).unwrap();
    for e in std::fs::read_dir(pm(&ascii)).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            use std::io::Write;
            let data = std::fs::read(e.path()).unwrap();
            let name = format!("{}.gz", e.file_name().to_string_lossy());
            let f = std::fs::File::create(pm(&ascii_gz).join(name)).unwrap();
            let mut z = flate2::write::GzEncoder::new(
                std::io::BufWriter::new(f),
                flate2::Compression::default(),
            );
            z.write_all(&data).unwrap();
            z.finish().unwrap().flush().unwrap();
        }
    }
    std::fs::write(&stamp, &want).unwrap();
    eprintln!("meshes ready in {:.1} s", t.elapsed().as_secs_f64());
    (ascii, binary, ascii_gz, gen)
}

fn dir_size(d: &Path) -> u64 {
    std::fs::read_dir(d)
        .map(|r| {
            r.filter_map(|e| e.ok()?.metadata().ok())
                .filter(|m| m.is_file())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0)
}

/// Timings of one phase.
struct Stat {
    median: f64,
    min: f64,
    /// Median CPU time (user + system, all threads) of a run.
    cpu: f64,
    times: Vec<f64>,
    /// VmHWM of the first run (MiB), when it could be reset before the run: the peak of one
    /// read in a fresh process. Later runs may show more (memory the allocator kept).
    peak: Option<f64>,
    /// Largest VmHWM over all runs.
    peak_max: Option<f64>,
    /// VmRSS at the start of the first run (MiB): what was already held.
    base: Option<f64>,
}

/// CPU time (user + system) of this process so far, in seconds (clock-tick resolution).
fn cpu_s() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // fields after the ")" of the command name: state is field 3, utime 14, stime 15
    let rest = s.rsplit_once(')').map_or("", |x| x.1);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn vm_rss_mib() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let l = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: f64 = l.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Time `f` `reps` times (the previous result dropped before each run).
fn timed<T>(reps: usize, mut f: impl FnMut() -> T) -> (Stat, T) {
    let mut times = vec![];
    let mut cpus = vec![];
    let mut last = None;
    let mut peaks: Vec<f64> = vec![];
    let mut base: Option<f64> = None;
    for rep in 0..reps {
        drop(last.take());
        let can = reset_hwm();
        if rep == 0 {
            base = vm_rss_mib();
        }
        let c0 = cpu_s();
        let t = Instant::now();
        let r = f();
        times.push(t.elapsed().as_secs_f64());
        cpus.push(cpu_s() - c0);
        if can {
            if let Some(h) = vm_hwm_mib() {
                peaks.push(h);
            }
        }
        last = Some(r);
    }
    let min = times.iter().cloned().fold(f64::INFINITY, f64::min);
    (
        Stat {
            median: median(times.clone()),
            min,
            cpu: median(cpus),
            times,
            peak: peaks.first().copied(),
            peak_max: peaks.iter().cloned().reduce(f64::max),
            base,
        },
        last.unwrap(),
    )
}

/// Wall time and peak RSS (MiB, from `/usr/bin/time` when present) of a checkMesh run.
fn checkmesh_once(case: &Path, log: &Path) -> (f64, Option<f64>) {
    let time_bin = Path::new("/usr/bin/time");
    let rss_file = log.with_extension("rss");
    let mut c = if time_bin.exists() {
        let mut c = Command::new(time_bin);
        c.arg("-f")
            .arg("%M")
            .arg("-o")
            .arg(&rss_file)
            .arg("checkMesh");
        if std::env::var_os("WM_PROJECT_DIR").is_none() {
            c.env("WM_PROJECT_DIR", "/usr/share/openfoam");
        }
        c
    } else {
        of_cmd("checkMesh")
    };
    c.arg("-case").arg(case);
    let t = Instant::now();
    run_quiet(c, "checkMesh", log);
    let wall = t.elapsed().as_secs_f64();
    let rss = std::fs::read_to_string(&rss_file)
        .ok()
        .and_then(|s| s.lines().last()?.trim().parse::<f64>().ok())
        .map(|kb| kb / 1024.0);
    (wall, rss)
}

fn fmt_s(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x < 1.0 {
        format!("{:.1} ms", x * 1e3)
    } else {
        format!("{x:.3} s")
    }
}

fn fmt_mb(x: Option<f64>) -> String {
    x.map_or("-".into(), |m| format!("{m:.0} MiB"))
}

/// Names of the parts in which two meshes differ.
fn mesh_diff(a: &PolyMesh, b: &PolyMesh) -> Vec<&'static str> {
    let mut d = vec![];
    if a.points != b.points {
        d.push("points");
    }
    if a.face_offsets != b.face_offsets || a.face_points != b.face_points {
        d.push("faces");
    }
    if a.owner != b.owner {
        d.push("owner");
    }
    if a.neighbour != b.neighbour {
        d.push("neighbour");
    }
    if a.patches != b.patches {
        d.push("patches");
    }
    if a.cell_zones != b.cell_zones
        || a.face_zones != b.face_zones
        || a.point_zones != b.point_zones
    {
        d.push("zones");
    }
    d
}

fn fmt_peak(s: &Stat) -> String {
    match (s.peak, s.base) {
        (Some(p), Some(b)) => format!("{p:.0} MiB (+{:.0})", p - b),
        (Some(p), None) => format!("{p:.0} MiB"),
        _ => "-".into(),
    }
}

fn stat_json(s: &Stat) -> serde_json::Value {
    json!({"median_s": s.median, "min_s": s.min, "cpu_s": s.cpu, "times_s": s.times,
           "peak_rss_mib": s.peak, "peak_rss_max_mib": s.peak_max, "rss_before_mib": s.base})
}

fn main() {
    let args = parse_args();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("bench-mesh");
    std::fs::create_dir_all(&root).unwrap();
    let have_of = args.openfoam && openfoam_available();
    let (ascii, binary, ascii_gz, gen) = prepare(&root, args.n, have_of);
    let apm = ascii.join("constant/polyMesh");
    let bpm = binary.join("constant/polyMesh");
    let gpm = ascii_gz.join("constant/polyMesh");
    let threads = rayon::current_num_threads();
    println!(
        "mesh_read: {n}x{n}x{n} hex box ({} cells, generator {gen}), {threads} rayon threads, {} reps",
        args.n.pow(3),
        args.reps,
        n = args.n
    );
    println!(
        "  ASCII polyMesh {:.1} MiB, binary {:.1} MiB, ASCII gzip {:.1} MiB",
        dir_size(&apm) as f64 / 1048576.0,
        dir_size(&bpm) as f64 / 1048576.0,
        dir_size(&gpm) as f64 / 1048576.0
    );
    let rss0 = vm_hwm_mib();

    // ASCII first, with nothing else in memory; the binary read's own memory is the
    // "+N" (peak minus the RSS held before, the ASCII mesh included).
    if let Some(which) = &args.profile {
        let dir = match which.as_str() {
            "binary" => &bpm,
            "gzip" => &gpm,
            _ => &apm,
        };
        let (st, _) = timed(args.reps, || read_poly_mesh_dir(dir).expect("read mesh"));
        println!(
            "profile {which}: median {} min {} peak {}",
            fmt_s(st.median),
            fmt_s(st.min),
            fmt_peak(&st)
        );
        return;
    }
    let (s_ascii, mesh_a) = timed(args.reps, || {
        read_poly_mesh_dir(&apm).expect("read ASCII mesh")
    });
    let (s_bin, mesh_b) = timed(args.reps, || {
        read_poly_mesh_dir(&bpm).expect("read binary mesh")
    });
    let mut same = mesh_a == mesh_b;
    if !same {
        eprintln!(
            "ASCII and binary meshes differ in {:?}",
            mesh_diff(&mesh_a, &mesh_b)
        );
    }
    drop(mesh_b);
    let (s_gz, mesh_g) = timed(args.reps, || {
        read_poly_mesh_dir(&gpm).expect("read gzip ASCII mesh")
    });
    if mesh_a != mesh_g {
        same = false;
        eprintln!(
            "ASCII and gzip meshes differ in {:?}",
            mesh_diff(&mesh_a, &mesh_g)
        );
        for (p, q) in mesh_a.patches.iter().zip(&mesh_g.patches) {
            if p != q {
                eprintln!("  patch {:?}\n  vs    {:?}", p, q);
            }
        }
    }
    drop(mesh_g);
    let mesh = mesh_a;
    let mut stats: Vec<(&str, &Stat)> = vec![
        ("read_poly_mesh_dir ASCII", &s_ascii),
        ("read_poly_mesh_dir binary", &s_bin),
        ("read_poly_mesh_dir ASCII gzip", &s_gz),
    ];
    let geo_check = if args.read_only {
        None
    } else {
        let (s_geom, g) = timed(args.reps, || Geometry::new(&mesh));
        let (s_check, report) = timed(args.reps, || check(&mesh, &g));
        Some((s_geom, s_check, report.total_volume, report.cells))
    };
    if let Some((sg, sc, _, _)) = &geo_check {
        stats.push(("Geometry::new", sg));
        stats.push(("mesh::check::check", sc));
    }

    let mut breakdown = vec![];
    if args.breakdown {
        for (label, dir) in [("ascii", &apm), ("binary", &bpm)] {
            for f in ["points", "faces", "owner", "neighbour", "boundary"] {
                let p = dir.join(f);
                let (st, _) = timed(args.reps, || read_file(&p).expect("parse"));
                breakdown.push((format!("{label}/{f}"), st.median));
            }
        }
    }
    let n_cells = mesh.n_cells;
    drop(mesh);

    // OpenFOAM checkMesh on the same meshes
    /// (median wall time, peak RSS) of checkMesh
    type Run = (f64, Option<f64>);
    let mut of: Option<(Run, Run)> = None;
    if have_of && args.of_reps > 0 && !args.read_only {
        let mut res = vec![];
        for case in [&ascii, &binary] {
            let mut ts = vec![];
            let mut rss: Option<f64> = None;
            for r in 0..args.of_reps {
                let (t, m) = checkmesh_once(case, &case.join(format!("log.checkMesh.{r}")));
                ts.push(t);
                rss = match (rss, m) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                };
            }
            res.push((median(ts), rss));
        }
        of = Some((res[0], res[1]));
    }

    let (t_ascii, t_bin) = (s_ascii.median, s_bin.median);
    println!();
    println!(
        "  {:<34} {:>10} {:>10} {:>10} {:>18}",
        "phase", "median", "min", "CPU", "peak RSS (+own)"
    );
    println!(
        "  {:<34} {:>10} {:>10} {:>10} {:>18}",
        "-".repeat(34),
        "-".repeat(10),
        "-".repeat(10),
        "-".repeat(10),
        "-".repeat(18)
    );
    for (name, s) in &stats {
        println!(
            "  {:<34} {:>10} {:>10} {:>10} {:>18}",
            name,
            fmt_s(s.median),
            fmt_s(s.min),
            fmt_s(s.cpu),
            fmt_peak(s)
        );
    }
    let totals = geo_check.as_ref().map(|(sg, sc, _, _)| {
        (
            t_ascii + sg.median + sc.median,
            t_bin + sg.median + sc.median,
        )
    });
    if let Some((ta, tb)) = totals {
        println!("  {:<34} {:>10}", "read+geometry+check ASCII", fmt_s(ta));
        println!("  {:<34} {:>10}", "read+geometry+check binary", fmt_s(tb));
    }
    for (name, t) in &breakdown {
        println!("  {:<34} {:>10}", format!("  parse {name}"), fmt_s(*t));
    }
    match (&of, totals) {
        (Some(((ta, ma), (tb, mb))), Some((tot_a, tot_b))) => {
            println!(
                "  {:<34} {:>10} {:>10} {:>18}",
                "checkMesh ASCII (process wall)",
                fmt_s(*ta),
                "",
                fmt_mb(*ma)
            );
            println!(
                "  {:<34} {:>10} {:>10} {:>18}",
                "checkMesh binary (process wall)",
                fmt_s(*tb),
                "",
                fmt_mb(*mb)
            );
            println!();
            println!(
                "  ratio granfoam/checkMesh, ASCII : read {:.3}, read+geometry+check {:.3}",
                t_ascii / ta,
                tot_a / ta
            );
            println!(
                "  ratio granfoam/checkMesh, binary: read {:.3}, read+geometry+check {:.3}",
                t_bin / tb,
                tot_b / tb
            );
        }
        _ => {
            println!();
            println!(
                "  OpenFOAM checkMesh ratio unavailable ({})",
                if args.read_only {
                    "--read-only"
                } else if !args.openfoam {
                    "--no-openfoam"
                } else if args.of_reps == 0 {
                    "--of-reps 0"
                } else {
                    "OpenFOAM not installed"
                }
            );
        }
    }
    println!(
        "  ASCII, binary and gzip meshes read identical: {}; {} cells{}; RSS at start {}",
        if same { "yes" } else { "NO" },
        n_cells,
        geo_check
            .as_ref()
            .map_or(String::new(), |g| format!(", total volume {:.17e}", g.2)),
        fmt_mb(rss0)
    );
    for (name, s) in &stats {
        println!(
            "  {name} times: {}",
            s.times
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    let ofj = of.map(|((ta, ma), (tb, mb))| {
        let mut j = json!({
            "checkmesh_ascii_s": ta, "checkmesh_binary_s": tb,
            "checkmesh_ascii_peak_rss_mib": ma, "checkmesh_binary_peak_rss_mib": mb,
            "ratio_read_ascii": t_ascii / ta, "ratio_read_binary": t_bin / tb,
        });
        if let Some((tot_a, tot_b)) = totals {
            j["ratio_total_ascii"] = json!(tot_a / ta);
            j["ratio_total_binary"] = json!(tot_b / tb);
        }
        j
    });
    let j = json!({
        "bench": "mesh_read",
        "n": args.n, "cells": n_cells, "generator": gen, "threads": threads, "reps": args.reps,
        "read_ascii_s": t_ascii, "read_binary_s": t_bin, "read_ascii_gzip_s": s_gz.median,
        "geometry_s": geo_check.as_ref().map(|g| g.0.median),
        "check_s": geo_check.as_ref().map(|g| g.1.median),
        "peak_rss_read_ascii_mib": s_ascii.peak, "peak_rss_read_binary_mib": s_bin.peak,
        "phases": stats.iter().map(|(n, s)| (n.to_string(), stat_json(s))).collect::<serde_json::Map<_, _>>(),
        "ascii_equals_binary": same,
        "breakdown_s": breakdown.iter().map(|(n, t)| (n.clone(), json!(t))).collect::<serde_json::Map<_, _>>(),
        "openfoam": ofj,
    });
    println!("{j}");
    if !same {
        std::process::exit(1);
    }
}
