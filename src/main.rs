//! The `granfoam` command: a thin front end over `granfoam::app`.

use clap::{Parser, Subcommand};
use granfoam::app::{self, AppError};
use granfoam::io::foam::Format;
use granfoam::meshgen::drum::{DrumParams, EndCaps};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "granfoam",
    version,
    about = "Dense gas-particle flows in rotating equipment, on OpenFOAM cases"
)]
struct Cli {
    /// Case directory (OpenFOAM's -case DIR is accepted too).
    #[arg(long = "case", global = true, default_value = ".")]
    case: PathBuf,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the case's application (controlDict `application`: icoFoam, pimpleFoam).
    Run {
        /// No log output.
        #[arg(long)]
        quiet: bool,
    },
    /// Report mesh statistics and quality as OpenFOAM's checkMesh does (exit 1 if a check fails).
    CheckMesh {
        /// Machine-readable JSON output.
        #[arg(long)]
        json: bool,
    },
    /// Write VTK (.vtu per time, patches, .pvd series) under VTK/ for ParaView.
    ToVtk {
        /// Only this time.
        #[arg(long, conflicts_with = "latest")]
        time: Option<String>,
        /// Only the latest time.
        #[arg(long)]
        latest: bool,
    },
    /// Values of vol fields along a line (OpenFOAM's uniform set, cell values), as CSV.
    Sample(app::sample::SampleArgs),
    /// Rewrite the mesh and all fields in ASCII or binary (like foamFormatConvert).
    Convert {
        /// ascii or binary.
        #[arg(long)]
        format: Format,
    },
    /// Set cell values from system/setFieldsDict (OpenFOAM's setFields: boxToCell,
    /// cylinderToCell, sphereToCell).
    SetFields {
        /// Time directory (default: the first).
        #[arg(long)]
        time: Option<String>,
    },
    /// Mesh generation and import.
    Mesh {
        #[command(subcommand)]
        cmd: MeshCmd,
    },
}

#[derive(Subcommand)]
enum MeshCmd {
    /// The rotating-drum mesh of the V1/V2 cases (rotor crown + stator, non-conformal pair).
    Drum {
        /// Single conformal mesh (sliding-wall variant), no interface patches.
        #[arg(long)]
        conformal: bool,
        /// Drum radius [m].
        #[arg(long, default_value_t = 0.12)]
        radius: f64,
        /// Joining (rotor/stator) radius [m].
        #[arg(long)]
        joining_radius: Option<f64>,
        /// Length along z [m] (thickness of a 2-D drum).
        #[arg(long)]
        length: Option<f64>,
        /// Cell layers along z (more than 1 makes a 3-D drum with wall end caps).
        #[arg(long, default_value_t = 1)]
        layers: usize,
        /// Cells along each side of the core square (stator has 4x this on the interface).
        #[arg(long)]
        n_core: Option<usize>,
        /// Radial cells of the stator ring.
        #[arg(long)]
        n_ring: Option<usize>,
        /// Tangential cells of the crown.
        #[arg(long)]
        n_crown_tangential: Option<usize>,
        /// Radial cells of the crown.
        #[arg(long)]
        n_crown_radial: Option<usize>,
        /// Refinement factor applied to all cell counts (2 = four times the cells in 2-D).
        #[arg(long, default_value_t = 1)]
        refine: usize,
        /// Output format.
        #[arg(long, default_value = "ascii")]
        format: Format,
    },
    /// Annulus between two coaxial cylinders about z (Taylor-Couette), split at a joining
    /// radius into a rotor ring (inside) and a stator ring joined by a cyclicAMI pair.
    Annulus {
        /// Inner radius [m].
        #[arg(long, default_value_t = 0.5)]
        r_inner: f64,
        /// Joining radius [m].
        #[arg(long, default_value_t = 0.75)]
        r_join: f64,
        /// Outer radius [m].
        #[arg(long, default_value_t = 1.0)]
        r_outer: f64,
        /// Tangential cells of the rotor and of the stator ring.
        #[arg(long, default_value = "160,97")]
        tangential: String,
        /// Radial cells of the rotor and of the stator ring.
        #[arg(long, default_value = "10,10")]
        radial: String,
        /// Length along z [m].
        #[arg(long, default_value_t = 0.05)]
        length: f64,
        /// One conformal mesh (no interface; sliding-wall and MRF variants).
        #[arg(long)]
        conformal: bool,
        /// Output format.
        #[arg(long, default_value = "ascii")]
        format: Format,
    },
    /// Merge a rotor mesh and a stator mesh (case or polyMesh directories) into one mesh
    /// with cellZones rotor/stator and a cyclicAMI pair (rotating-mesh cases).
    Merge {
        /// The rotor's case (or polyMesh) directory.
        #[arg(long)]
        rotor: PathBuf,
        /// The stator's case (or polyMesh) directory.
        #[arg(long)]
        stator: PathBuf,
        /// The rotor's interface patch.
        #[arg(long)]
        rotor_patch: String,
        /// The stator's interface patch.
        #[arg(long)]
        stator_patch: String,
        /// Names of the interface pair in the merged mesh.
        #[arg(long, default_value = "AMI1,AMI2")]
        names: String,
        /// Output format.
        #[arg(long, default_value = "ascii")]
        format: Format,
    },
    /// Build a polyMesh from a cell interchange JSON file (converters/granfoam_convert.py).
    Import {
        /// The JSON file.
        file: PathBuf,
        /// Output format.
        #[arg(long, default_value = "ascii")]
        format: Format,
    },
}

/// Accept OpenFOAM's single-dash options.
fn foam_args() -> Vec<String> {
    std::env::args()
        .map(|a| match a.as_str() {
            "-case" => "--case".into(),
            "-latestTime" => "--latest".into(),
            "-time" => "--time".into(),
            "-json" => "--json".into(),
            _ => a,
        })
        .collect()
}

fn run(cli: Cli) -> Result<i32, AppError> {
    let case = cli.case;
    match cli.cmd {
        Cmd::Run { quiet } => {
            let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let s2 = stop.clone();
            let _ = ctrlc::set_handler(move || s2.store(true, std::sync::atomic::Ordering::SeqCst));
            granfoam::solver::run::run(&app::case_dir(&case)?, quiet, stop)?;
            Ok(0)
        }
        Cmd::CheckMesh { json } => app::mesh_cmds::check_mesh(&app::case_dir(&case)?, json),
        Cmd::ToVtk { time, latest } => {
            let sel = match (time, latest) {
                (Some(t), _) => app::to_vtk::TimeSelection::Time(t),
                (None, true) => app::to_vtk::TimeSelection::Latest,
                _ => app::to_vtk::TimeSelection::All,
            };
            app::to_vtk::to_vtk(&app::case_dir(&case)?, &sel)
        }
        Cmd::Sample(a) => app::sample::sample(&app::case_dir(&case)?, &a),
        Cmd::SetFields { time } => {
            app::set_fields::set_fields(&app::case_dir(&case)?, time.as_deref())
        }
        Cmd::Convert { format } => app::convert::convert(&app::case_dir(&case)?, format),
        Cmd::Mesh { cmd } => match cmd {
            MeshCmd::Drum {
                conformal,
                radius,
                joining_radius,
                length,
                layers,
                n_core,
                n_ring,
                n_crown_tangential,
                n_crown_radial,
                refine,
                format,
            } => {
                let mut p = if conformal {
                    DrumParams::conformal()
                } else {
                    DrumParams::default()
                };
                p.radius = radius;
                p.joining_radius = joining_radius.unwrap_or(p.joining_radius * radius / 0.12);
                if let Some(l) = length {
                    p.length = l;
                }
                p.layers = layers;
                if layers > 1 {
                    p.end_caps = EndCaps::Wall;
                }
                let r = refine.max(1);
                p.n_core = n_core.unwrap_or(p.n_core * r);
                p.n_ring = n_ring.unwrap_or(p.n_ring * r);
                p.n_crown_tangential = n_crown_tangential.unwrap_or(p.n_crown_tangential * r);
                p.n_crown_radial = n_crown_radial.unwrap_or(p.n_crown_radial * r);
                app::mesh_cmds::mesh_drum(&case, &p, format)
            }
            MeshCmd::Import { file, format } => app::mesh_cmds::mesh_import(&case, &file, format),
            MeshCmd::Annulus {
                r_inner,
                r_join,
                r_outer,
                tangential,
                radial,
                length,
                conformal,
                format,
            } => {
                let pair = |s: &str, what: &str| -> Result<(usize, usize), AppError> {
                    let v: Vec<usize> =
                        s.split(',').filter_map(|x| x.trim().parse().ok()).collect();
                    match v[..] {
                        [a, b] => Ok((a, b)),
                        _ => Err(AppError::Other(format!(
                            "--{what}: expected two counts 'ROTOR,STATOR' (got '{s}')"
                        ))),
                    }
                };
                let (nt_r, nt_s) = pair(&tangential, "tangential")?;
                let (nr_r, nr_s) = pair(&radial, "radial")?;
                let p = granfoam::meshgen::annulus::AnnulusParams {
                    r_inner,
                    r_join,
                    r_outer,
                    n_rotor_t: nt_r,
                    n_stator_t: nt_s,
                    n_rotor_r: nr_r,
                    n_stator_r: nr_s,
                    length,
                    conformal,
                    ..Default::default()
                };
                app::mesh_cmds::mesh_annulus(&case, &p, format)
            }
            MeshCmd::Merge {
                rotor,
                stator,
                rotor_patch,
                stator_patch,
                names,
                format,
            } => app::mesh_cmds::mesh_merge(
                &case,
                (&rotor, &stator),
                (&rotor_patch, &stator_patch),
                &names,
                format,
            ),
        },
    }
}

/// glibc's malloc gives the free memory at the top of its heap back to the system once it
/// exceeds 128 KiB (`M_TRIM_THRESHOLD`), and a solver that allocates and frees its per-step
/// arrays then takes page faults to get the memory back, step after step; whether it does
/// depended on the order of the allocations (glibc's dynamic thresholds), not on the work:
/// the same V1 static-rotor run took 9.2 s or 10.7 s for 8 s of physical time with two
/// builds that differed only in GAMG code the run never calls (identical iteration counts;
/// 3 % of its samples in page faults). Fixed thresholds make the timings depend on the
/// work: the top of the heap is kept up to 1 GiB, arrays from 32 MiB (glibc's largest
/// threshold) are mapped as their own.
fn fix_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets malloc parameters; called before any other thread exists
    unsafe {
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
    }
}

fn main() {
    fix_allocator();
    let cli = Cli::parse_from(foam_args());
    // the whole command runs on one of rayon's worker threads: a parallel loop then starts
    // on the current thread and the other workers steal from it, instead of the main thread
    // handing every loop to the pool and sleeping until it is done (two thread switches per
    // parallel loop, which on a small mesh cost as much as the loop saves)
    // (with the main thread's stack size, not rayon's default 2 MiB; the thread count is
    // rayon's: RAYON_NUM_THREADS, or one per core)
    let _ = rayon::ThreadPoolBuilder::new()
        .stack_size(8 << 20)
        .build_global();
    match rayon::scope(|_| run(cli)) {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("granfoam: error: {e}");
            std::process::exit(1);
        }
    }
}
