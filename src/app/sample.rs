//! `granfoam sample`: values of vol fields along a straight line, as OpenFOAM's `sets`
//! function object samples a `uniform` set with the `cell` interpolation scheme:
//!
//! ```text
//! granfoam sample -case CASE --field U [--field p] --start "(0 0 0.005)" --end "(0.12 0 0.005)" \
//!     --points 121 [--time 30 | -latestTime] [--cell-centres] [-o FILE]
//! ```
//!
//! * The set: `--points` points equally spaced from `--start` to `--end`, both included
//!   (OpenFOAM's `uniform` set with `nPoints`); `distance` is measured from `--start`.
//! * Each point takes the value of the cell that contains it (no interpolation). A point
//!   lies in a cell when it lies in one of the tetrahedra (cell centre, face centre, edge) the
//!   cell decomposes into, within a relative tolerance, so a point on a face or on the boundary
//!   is found; where several cells hold it (a point on a shared face), the one with the lowest
//!   label is taken. Points outside the mesh are reported (stderr) and left out of the output,
//!   as OpenFOAM leaves them out of a set; none inside is an error.
//! * Mesh at the sampled time: as OpenFOAM finds a moving mesh's points, the `polyMesh/points`
//!   of the latest time directory not after the sampled one, else `constant/polyMesh`
//!   (a time directory with a whole `polyMesh` — `faces` too — replaces the mesh).
//! * Output: CSV (header line, comma-separated), columns `distance,x,y,z`, then each field's
//!   components as OpenFOAM's csv set writer names them (`p`; `U_0,U_1,U_2`; a symmTensor's
//!   `_0`..`_5` in xx xy xz yy yz zz order); with `--cell-centres` also `cell,Cx,Cy,Cz` (the
//!   containing cell and its centre: a cell value is a second-order estimate of the field at the
//!   centre, not at the sample point).

use super::AppError;
use crate::case::{list_times, TimeDir};
use crate::fields::{FieldValue, SymmTensor, VolField};
use crate::io::foam::read_file;
use crate::mesh::{read_poly_mesh, read_poly_mesh_dir, Geometry, PolyMesh, Vec3};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Command-line arguments of `granfoam sample`.
#[derive(Debug, Clone, clap::Args)]
pub struct SampleArgs {
    /// Field to sample (repeat for several): a volScalarField, volVectorField or
    /// volSymmTensorField of the time directory.
    #[arg(long = "field", short = 'f', required = true)]
    pub fields: Vec<String>,
    /// First point of the line, "(x y z)" or "x y z" or "x,y,z".
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// Last point of the line.
    #[arg(long, allow_hyphen_values = true)]
    pub end: String,
    /// Number of points, equally spaced, both ends included (OpenFOAM's nPoints).
    #[arg(long = "points", default_value_t = 100)]
    pub n_points: usize,
    /// Time to sample (default: the latest time directory).
    #[arg(long, conflicts_with = "latest")]
    pub time: Option<String>,
    /// The latest time directory (the default).
    #[arg(long)]
    pub latest: bool,
    /// Add the containing cell and its centre (columns cell,Cx,Cy,Cz).
    #[arg(long)]
    pub cell_centres: bool,
    /// Write the CSV to this file instead of standard output.
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
}

/// A straight line sampled at `n` equally spaced points (OpenFOAM's `uniform` set).
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// First point.
    pub start: Vec3,
    /// Last point.
    pub end: Vec3,
    /// Number of points (at least 1; 1 gives `start`).
    pub n: usize,
}

impl Line {
    /// The sample points.
    pub fn points(&self) -> Vec<Vec3> {
        if self.n <= 1 {
            return vec![self.start];
        }
        let d = self.end - self.start;
        (0..self.n)
            .map(|i| {
                if i + 1 == self.n {
                    self.end
                } else {
                    self.start + d * (i as f64 / (self.n - 1) as f64)
                }
            })
            .collect()
    }
}

/// Parse a point given as `(x y z)`, `x y z` or `x,y,z`.
pub fn parse_point(s: &str, what: &str) -> Result<Vec3, AppError> {
    let t = s.trim().trim_start_matches('(').trim_end_matches(')');
    let v: Result<Vec<f64>, _> = t
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|x| !x.is_empty())
        .map(|x| x.parse::<f64>())
        .collect();
    match v {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => Ok(Vec3::new(v[0], v[1], v[2])),
        _ => Err(AppError::Other(format!(
            "{what}: '{s}' is not a point: give three numbers, \"(x y z)\", \"x y z\" or \"x,y,z\""
        ))),
    }
}

/// Finds the cell that contains a point: cells bucketed by bounding box on a uniform grid,
/// each candidate tested by its decomposition into tetrahedra (centre, face centre, edge).
pub struct CellLocator<'a> {
    mesh: &'a PolyMesh,
    geo: &'a Geometry,
    lo: Vec3,
    h: Vec3,
    dims: [usize; 3],
    offsets: Vec<usize>,
    cells: Vec<u32>,
    /// Absolute tolerance on the bounding-box tests.
    tol: f64,
}

/// Relative tolerance of the barycentric inside test.
const BARY_TOL: f64 = 1e-9;

impl<'a> CellLocator<'a> {
    /// Build for `mesh` with its geometry `geo` (computed from the same points).
    pub fn new(mesh: &'a PolyMesh, geo: &'a Geometry) -> Self {
        let nc = mesh.n_cells;
        let mut lo = Vec3::repeat(f64::MAX);
        let mut hi = Vec3::repeat(f64::MIN);
        for p in &mesh.points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if mesh.points.is_empty() || nc == 0 {
            return CellLocator {
                mesh,
                geo,
                lo: Vec3::zeros(),
                h: Vec3::repeat(1.0),
                dims: [1, 1, 1],
                offsets: vec![0, 0],
                cells: vec![],
                tol: 0.0,
            };
        }
        let ext = hi - lo;
        let emax = ext.max().max(f64::MIN_POSITIVE);
        let tol = 1e-9 * emax;
        let e = ext.map(|x| x.max(1e-6 * emax));
        // about one cell per bucket
        let mut h = (e.x * e.y * e.z / nc as f64).cbrt();
        let dims_for = |h: f64| -> [usize; 3] {
            [0, 1, 2].map(|k| ((e[k] / h).ceil() as usize).clamp(1, 4096))
        };
        let mut dims = dims_for(h);
        while dims.iter().product::<usize>() > 8 * nc + 64 {
            h *= 1.5;
            dims = dims_for(h);
        }
        let hv = Vec3::new(
            e.x / dims[0] as f64,
            e.y / dims[1] as f64,
            e.z / dims[2] as f64,
        );
        // bounding boxes of the cells
        let mut bb = vec![(Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN)); nc];
        for f in 0..mesh.n_faces() {
            let (mut a, mut b) = (Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN));
            for &p in mesh.face(f) {
                let x = &mesh.points[p as usize];
                a = a.inf(x);
                b = b.sup(x);
            }
            let mut add = |c: usize| {
                bb[c].0 = bb[c].0.inf(&a);
                bb[c].1 = bb[c].1.sup(&b);
            };
            add(mesh.owner[f] as usize);
            if f < mesh.n_internal_faces() {
                add(mesh.neighbour[f] as usize);
            }
        }
        let index = |x: f64, k: usize| -> usize {
            (((x - lo[k]) / hv[k]).floor().max(0.0) as usize).min(dims[k] - 1)
        };
        let range = |c: usize| {
            let (a, b) = bb[c];
            [0, 1, 2].map(|k| (index(a[k] - tol, k), index(b[k] + tol, k)))
        };
        let nb = dims[0] * dims[1] * dims[2];
        let mut count = vec![0usize; nb + 1];
        let each = |c: usize, f: &mut dyn FnMut(usize)| {
            let r = range(c);
            for k in r[2].0..=r[2].1 {
                for j in r[1].0..=r[1].1 {
                    for i in r[0].0..=r[0].1 {
                        f(i + dims[0] * (j + dims[1] * k));
                    }
                }
            }
        };
        for c in 0..nc {
            each(c, &mut |b| count[b + 1] += 1);
        }
        for b in 0..nb {
            count[b + 1] += count[b];
        }
        let mut fill = count[..nb].to_vec();
        let mut cells = vec![0u32; count[nb]];
        for c in 0..nc {
            each(c, &mut |b| {
                cells[fill[b]] = c as u32;
                fill[b] += 1;
            });
        }
        CellLocator {
            mesh,
            geo,
            lo,
            h: hv,
            dims,
            offsets: count,
            cells,
            tol,
        }
    }

    /// The cell containing `p` (the lowest label where several do), `None` outside the mesh.
    pub fn find(&self, p: &Vec3) -> Option<usize> {
        if self.cells.is_empty() {
            return None;
        }
        let mut idx = [0usize; 3];
        for k in 0..3 {
            let s = (p[k] - self.lo[k]) / self.h[k];
            let tol = self.tol / self.h[k];
            if !s.is_finite() || s < -tol || s > self.dims[k] as f64 + tol {
                return None;
            }
            idx[k] = (s.floor().max(0.0) as usize).min(self.dims[k] - 1);
        }
        let b = idx[0] + self.dims[0] * (idx[1] + self.dims[1] * idx[2]);
        // candidates are stored in ascending label order
        self.cells[self.offsets[b]..self.offsets[b + 1]]
            .iter()
            .map(|&c| c as usize)
            .find(|&c| self.in_cell(c, p))
    }

    /// Whether `p` lies in cell `c` (within the tolerance).
    pub fn in_cell(&self, c: usize, p: &Vec3) -> bool {
        let cc = self.geo.cell_centres[c];
        let pts = &self.mesh.points;
        for &f in self.geo.cell_faces(self.mesh).of(c) {
            let f = f as usize;
            let fp = self.mesh.face(f);
            let cf = self.geo.face_centres[f];
            for k in 0..fp.len() {
                let a = pts[fp[k] as usize];
                let b = pts[fp[(k + 1) % fp.len()] as usize];
                if in_tet(p, &cc, &cf, &a, &b) {
                    return true;
                }
            }
        }
        false
    }
}

fn det(a: &Vec3, b: &Vec3, c: &Vec3) -> f64 {
    a.dot(&b.cross(c))
}

/// Barycentric inside test of the tetrahedron (v0, v1, v2, v3), orientation-free.
fn in_tet(p: &Vec3, v0: &Vec3, v1: &Vec3, v2: &Vec3, v3: &Vec3) -> bool {
    let vol = det(&(v1 - v0), &(v2 - v0), &(v3 - v0));
    let scale = (v1 - v0).norm() * (v2 - v0).norm() * (v3 - v0).norm();
    if vol.abs() <= 1e-14 * scale || scale == 0.0 {
        return false;
    }
    let l1 = det(&(p - v0), &(v2 - v0), &(v3 - v0)) / vol;
    let l2 = det(&(v1 - v0), &(p - v0), &(v3 - v0)) / vol;
    let l3 = det(&(v1 - v0), &(v2 - v0), &(p - v0)) / vol;
    let l0 = 1.0 - l1 - l2 - l3;
    [l0, l1, l2, l3].iter().all(|&l| l >= -BARY_TOL)
}

/// The mesh of `case` at time directory `t` (see the module documentation), and the file its
/// points came from when not `constant/polyMesh`.
pub fn mesh_at_time(case: &Path, t: &TimeDir) -> Result<(PolyMesh, Option<PathBuf>), AppError> {
    let exists = |p: &Path| crate::io::foam::file::resolve(p).exists();
    let times = list_times(case);
    let inst = times
        .iter()
        .filter(|d| d.value <= t.value)
        .rev()
        .find(|d| exists(&case.join(&d.name).join("polyMesh/points")));
    let Some(inst) = inst else {
        return Ok((read_poly_mesh(case)?, None));
    };
    let dir = case.join(&inst.name).join("polyMesh");
    if exists(&dir.join("faces")) {
        return Ok((read_poly_mesh_dir(&dir)?, Some(dir)));
    }
    let mut mesh = read_poly_mesh(case)?;
    let file = dir.join("points");
    let pts = crate::mesh::io::read_points_file(&file)?;
    if pts.len() != mesh.n_points() {
        return Err(AppError::Other(format!(
            "{}: {} points, but constant/polyMesh has {}",
            file.display(),
            pts.len(),
            mesh.n_points()
        )));
    }
    mesh.points = pts;
    Ok((mesh, Some(file)))
}

/// Cell values of one field, as rows of components.
struct Sampled {
    columns: Vec<String>,
    values: Vec<Vec<f64>>,
}

fn field_class(file: &Path) -> Result<String, AppError> {
    Ok(read_file(file)?.header.class)
}

fn cells_of<T: FieldValue>(f: &VolField<T>, cols: Vec<String>) -> Sampled {
    let mut v = vec![];
    let values = f
        .internal
        .iter()
        .map(|x| {
            v.clear();
            x.components(&mut v);
            v.clone()
        })
        .collect();
    Sampled {
        columns: cols,
        values,
    }
}

fn read_field(dir: &Path, name: &str, mesh: &PolyMesh) -> Result<Sampled, AppError> {
    let file = dir.join(name);
    if !crate::io::foam::file::resolve(&file).is_file() {
        let mut have: Vec<String> = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .filter(|e| e.path().is_file())
            .map(|e| {
                e.file_name()
                    .to_string_lossy()
                    .trim_end_matches(".gz")
                    .to_string()
            })
            .filter(|n| !n.starts_with('.'))
            .filter(|n| {
                field_class(&dir.join(n))
                    .map(|c| c.starts_with("vol"))
                    .unwrap_or(false)
            })
            .collect();
        have.sort();
        have.dedup();
        return Err(AppError::Other(format!(
            "no field '{name}' in {} (vol fields there: {})",
            dir.display(),
            if have.is_empty() {
                "none".to_string()
            } else {
                have.join(", ")
            }
        )));
    }
    let f = read_file(&file)?;
    let comp = |n: usize| -> Vec<String> {
        if n == 1 {
            vec![name.to_string()]
        } else {
            (0..n).map(|k| format!("{name}_{k}")).collect()
        }
    };
    Ok(match f.header.class.as_str() {
        "volScalarField" => cells_of(&VolField::<f64>::from_file(&f, mesh)?, comp(1)),
        "volVectorField" => cells_of(&VolField::<Vec3>::from_file(&f, mesh)?, comp(3)),
        "volSymmTensorField" => cells_of(&VolField::<SymmTensor>::from_file(&f, mesh)?, comp(6)),
        other => {
            return Err(AppError::Other(format!(
                "{}: field class '{other}' cannot be sampled (volScalarField, volVectorField, volSymmTensorField can)",
                file.display()
            )))
        }
    })
}

/// A sampled line.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledSet {
    /// The time directory sampled.
    pub time: TimeDir,
    /// Where the mesh points came from, when not `constant/polyMesh`.
    pub points_from: Option<PathBuf>,
    /// Column names after `distance,x,y,z` (the fields' components).
    pub columns: Vec<String>,
    /// For each point inside the mesh: its index on the line, distance from the start, the
    /// point, the containing cell, its centre, and the values.
    pub rows: Vec<SampleRow>,
    /// Points outside the mesh: index on the line and the point.
    pub outside: Vec<(usize, Vec3)>,
}

/// One sampled point.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRow {
    /// Index on the line.
    pub index: usize,
    /// Distance from the line's start.
    pub distance: f64,
    /// The point.
    pub point: Vec3,
    /// The containing cell.
    pub cell: usize,
    /// Its centre.
    pub centre: Vec3,
    /// Field components.
    pub values: Vec<f64>,
}

/// The time directory `time` of `case` (`None`: the latest).
pub fn select_time(case: &Path, time: Option<&str>) -> Result<TimeDir, AppError> {
    let times = list_times(case);
    let names = || {
        if times.is_empty() {
            "none".to_string()
        } else if times.len() <= 12 {
            times
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        } else {
            format!(
                "{} times from {} to {}",
                times.len(),
                times[0].name,
                times[times.len() - 1].name
            )
        }
    };
    match time {
        None => times.last().cloned().ok_or_else(|| {
            AppError::Other(format!("{}: no time directory to sample", case.display()))
        }),
        Some(t) => crate::case::time_dirs::find_time(case, t).ok_or_else(|| {
            AppError::Other(format!(
                "{}: no time directory '{t}' (times: {})",
                case.display(),
                names()
            ))
        }),
    }
}

/// Sample `fields` of `case` at `time` (`None`: latest) along `line`.
pub fn sample_line(
    case: &Path,
    time: Option<&str>,
    fields: &[String],
    line: &Line,
) -> Result<SampledSet, AppError> {
    if fields.is_empty() {
        return Err(AppError::Other("no field to sample".into()));
    }
    let t = select_time(case, time)?;
    let (mesh, points_from) = mesh_at_time(case, &t)?;
    let geo = Geometry::new(&mesh);
    let dir = case.join(&t.name);
    let sampled: Vec<Sampled> = fields
        .iter()
        .map(|f| read_field(&dir, f, &mesh))
        .collect::<Result<_, _>>()?;
    let loc = CellLocator::new(&mesh, &geo);
    let mut rows = vec![];
    let mut outside = vec![];
    for (i, p) in line.points().into_iter().enumerate() {
        match loc.find(&p) {
            Some(c) => rows.push(SampleRow {
                index: i,
                distance: (p - line.start).norm(),
                point: p,
                cell: c,
                centre: geo.cell_centres[c],
                values: sampled
                    .iter()
                    .flat_map(|s| s.values[c].iter().copied())
                    .collect(),
            }),
            None => outside.push((i, p)),
        }
    }
    Ok(SampledSet {
        time: t,
        points_from,
        columns: sampled.into_iter().flat_map(|s| s.columns).collect(),
        rows,
        outside,
    })
}

fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let mut b = ryu::Buffer::new();
    b.format(x).trim_end_matches(".0").to_string()
}

/// Write the set as CSV.
pub fn write_csv(set: &SampledSet, cell_centres: bool, out: &mut dyn Write) -> std::io::Result<()> {
    let mut head = vec!["distance", "x", "y", "z"];
    head.extend(set.columns.iter().map(|s| s.as_str()));
    if cell_centres {
        head.extend(["cell", "Cx", "Cy", "Cz"]);
    }
    writeln!(out, "{}", head.join(","))?;
    for r in &set.rows {
        let mut v: Vec<String> = [r.distance, r.point.x, r.point.y, r.point.z]
            .iter()
            .chain(&r.values)
            .map(|&x| num(x))
            .collect();
        if cell_centres {
            v.push(r.cell.to_string());
            v.extend([r.centre.x, r.centre.y, r.centre.z].map(num));
        }
        writeln!(out, "{}", v.join(","))?;
    }
    Ok(())
}

fn fmt_point(p: &Vec3) -> String {
    format!("({} {} {})", num(p.x), num(p.y), num(p.z))
}

/// `granfoam sample`.
pub fn sample(case: &Path, a: &SampleArgs) -> Result<i32, AppError> {
    let line = Line {
        start: parse_point(&a.start, "--start")?,
        end: parse_point(&a.end, "--end")?,
        n: a.n_points,
    };
    if a.n_points == 0 {
        return Err(AppError::Other("--points must be at least 1".into()));
    }
    let time = if a.latest { None } else { a.time.as_deref() };
    let set = sample_line(case, time, &a.fields, &line)?;
    if let Some(p) = &set.points_from {
        eprintln!(
            "sample: time {}, mesh points from {}",
            set.time.name,
            p.display()
        );
    }
    if !set.outside.is_empty() {
        let shown: Vec<String> = set
            .outside
            .iter()
            .take(5)
            .map(|(i, p)| format!("#{i} {}", fmt_point(p)))
            .collect();
        let msg = format!(
            "{} of {} points lie outside the mesh: {}{}",
            set.outside.len(),
            line.n,
            shown.join(", "),
            if set.outside.len() > 5 { ", ..." } else { "" }
        );
        if set.rows.is_empty() {
            return Err(AppError::Other(format!(
                "{}: no point of the line {} -> {} lies inside the mesh ({msg})",
                case.display(),
                fmt_point(&line.start),
                fmt_point(&line.end)
            )));
        }
        eprintln!("sample: warning: {msg} (left out)");
    }
    let io = |e: std::io::Error, what: &str| AppError::Other(format!("{what}: {e}"));
    match &a.output {
        Some(file) => {
            let mut buf = vec![];
            write_csv(&set, a.cell_centres, &mut buf).map_err(|e| io(e, "output"))?;
            std::fs::write(file, buf).map_err(|e| io(e, &file.display().to_string()))?;
            eprintln!(
                "sample: {} points of {} at time {} -> {}",
                set.rows.len(),
                a.fields.join(", "),
                set.time.name,
                file.display()
            );
        }
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            write_csv(&set, a.cell_centres, &mut lock).map_err(|e| io(e, "stdout"))?;
        }
    }
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::box_mesh;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("granfoam-sample-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A case on the 4x3x2 box with U = (x_c, y_c, 7) and T = c (the cell label) at time 1.
    fn make_case(dir: &Path) -> PolyMesh {
        let mesh = box_mesh(4, 3, 2);
        crate::mesh::write_poly_mesh(dir, &mesh, crate::io::foam::Format::Ascii).unwrap();
        let geo = Geometry::new(&mesh);
        let mut u = VolField::<Vec3>::uniform("U", &mesh, Vec3::zeros(), "zeroGradient");
        for (c, x) in geo.cell_centres.iter().enumerate() {
            u.internal[c] = Vec3::new(x.x, x.y, 7.0);
        }
        let mut t = VolField::<f64>::uniform("T", &mesh, 0.0, "zeroGradient");
        for c in 0..mesh.n_cells {
            t.internal[c] = c as f64;
        }
        let d1 = dir.join("1");
        std::fs::create_dir_all(&d1).unwrap();
        let fmt = crate::io::foam::Format::Ascii;
        crate::fields::write_vol_field(&d1, &u, fmt, "1").unwrap();
        crate::fields::write_vol_field(&d1, &t, fmt, "1").unwrap();
        mesh
    }

    #[test]
    fn line_points_and_parse() {
        let l = Line {
            start: Vec3::zeros(),
            end: Vec3::new(1.0, 0.0, 0.0),
            n: 5,
        };
        let p = l.points();
        assert_eq!(p.len(), 5);
        assert_eq!(p[4], l.end);
        assert!((p[1].x - 0.25).abs() < 1e-15);
        assert_eq!(
            parse_point("(0 -1e-3 2)", "s").unwrap(),
            Vec3::new(0.0, -1e-3, 2.0)
        );
        assert_eq!(parse_point("1,2,3", "s").unwrap(), Vec3::new(1.0, 2.0, 3.0));
        assert!(parse_point("(1 2)", "s").is_err());
        assert!(parse_point("a b c", "s").is_err());
    }

    #[test]
    fn locator_finds_every_centre_and_rejects_outside() {
        let mesh = box_mesh(5, 4, 3);
        let geo = Geometry::new(&mesh);
        let loc = CellLocator::new(&mesh, &geo);
        for (c, x) in geo.cell_centres.iter().enumerate() {
            assert_eq!(loc.find(x), Some(c));
        }
        // corners and faces of the domain are inside; just outside is not
        assert!(loc.find(&Vec3::zeros()).is_some());
        assert!(loc.find(&Vec3::new(1.0, 1.0, 1.0)).is_some());
        assert!(loc.find(&Vec3::new(0.5, 0.5, 1.0 + 1e-6)).is_none());
        assert!(loc.find(&Vec3::new(-1e-6, 0.5, 0.5)).is_none());
        assert!(loc.find(&Vec3::new(f64::NAN, 0.5, 0.5)).is_none());
        // a point on a shared face goes to the lower label
        let f = 0;
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        assert_eq!(loc.find(&geo.face_centres[f]), Some(o.min(n)));
    }

    #[test]
    fn sample_static_and_moved_mesh() {
        let dir = tmp("case");
        let mesh = make_case(&dir);
        let geo = Geometry::new(&mesh);
        let line = Line {
            start: Vec3::new(-0.5, 0.5, 0.5),
            end: Vec3::new(1.0, 0.5, 0.5),
            n: 16,
        };
        let set = sample_line(&dir, Some("1"), &["U".into(), "T".into()], &line).unwrap();
        assert_eq!(set.columns, ["U_0", "U_1", "U_2", "T"]);
        assert!(set.points_from.is_none());
        // x < 0 is outside: points 0..4 (x = -0.5 .. -0.1)
        assert_eq!(
            set.outside.iter().map(|o| o.0).collect::<Vec<_>>(),
            vec![0, 1, 2, 3, 4]
        );
        assert_eq!(set.rows.len(), 11);
        for r in &set.rows {
            let c = r.cell;
            assert!(CellLocator::new(&mesh, &geo).in_cell(c, &r.point));
            assert_eq!(r.values[3], c as f64);
            assert_eq!(r.values[0], geo.cell_centres[c].x);
            assert_eq!(r.values[2], 7.0);
            assert_eq!(r.centre, geo.cell_centres[c]);
        }
        let mut csv = vec![];
        write_csv(&set, true, &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "distance,x,y,z,U_0,U_1,U_2,T,cell,Cx,Cy,Cz"
        );
        let first: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(first.len(), 12);
        assert!((first[0] - 0.5).abs() < 1e-12 && first[1].abs() < 1e-12);

        // a moved mesh at time 1: every point shifted by +0.5 in x
        let moved: Vec<Vec3> = mesh
            .points
            .iter()
            .map(|p| p + Vec3::new(0.5, 0.0, 0.0))
            .collect();
        let pm = dir.join("1/polyMesh");
        std::fs::create_dir_all(&pm).unwrap();
        crate::mesh::io::write_points(&pm, &moved, crate::io::foam::Format::Ascii).unwrap();
        let set2 = sample_line(&dir, None, &["T".into()], &line).unwrap();
        assert!(set2.points_from.is_some());
        // now x in [0.5, 1.5] is the mesh: points x = -0.5 .. 0.4 (0..9) are outside
        assert_eq!(set2.outside.len(), 10);
        let mut moved_mesh = mesh.clone();
        moved_mesh.points = moved;
        let g2 = Geometry::new(&moved_mesh);
        for r in &set2.rows {
            assert!(CellLocator::new(&moved_mesh, &g2).in_cell(r.cell, &r.point));
            assert_eq!(r.values[0], r.cell as f64);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn clear_errors() {
        let dir = tmp("errors");
        make_case(&dir);
        let line = Line {
            start: Vec3::new(0.1, 0.5, 0.5),
            end: Vec3::new(0.9, 0.5, 0.5),
            n: 3,
        };
        let e = sample_line(&dir, Some("2"), &["U".into()], &line)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no time directory '2'") && e.contains("times: 1"),
            "{e}"
        );
        let e = sample_line(&dir, Some("1"), &["V".into()], &line)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no field 'V'") && e.contains("T, U"), "{e}");
        let far = Line {
            start: Vec3::new(5.0, 5.0, 5.0),
            end: Vec3::new(6.0, 5.0, 5.0),
            n: 3,
        };
        let a = SampleArgs {
            fields: vec!["U".into()],
            start: "(5 5 5)".into(),
            end: "(6 5 5)".into(),
            n_points: far.n,
            time: None,
            latest: true,
            cell_centres: false,
            output: None,
        };
        let e = sample(&dir, &a).unwrap_err().to_string();
        assert!(
            e.contains("no point of the line") && e.contains("3 of 3 points"),
            "{e}"
        );
        // a surface field is refused with its class named
        std::fs::write(
            dir.join("1/phi"),
            "FoamFile { version 2.0; format ascii; class surfaceScalarField; object phi; }\ndimensions [0 3 -1 0 0 0 0];\ninternalField uniform 0;\nboundaryField {}\n",
        )
        .unwrap();
        let e = sample_line(&dir, Some("1"), &["phi".into()], &line)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("surfaceScalarField") && e.contains("cannot be sampled"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
