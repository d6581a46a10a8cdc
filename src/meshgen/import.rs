//! Import of the "granfoam-cells" interchange format: a JSON file of points, cells (by vertex
//! lists or, for polyhedra, by faces), cellZones and boundary patches (by face point lists),
//! written by `converters/granfoam_convert.py to-cells` from any meshio-readable mesh (gmsh
//! `.msh`, `.vtu`, `.vtk`, MED, ...). See `converters/README.md` for the format.
//!
//! ```text
//! {"format": "granfoam-cells", "version": 1,
//!  "points": [[x, y, z], ...],
//!  "cells": [{"type": "hexahedron", "connectivity": [[p0, ..., p7], ...]},
//!            {"type": "polyhedron", "connectivity": [[[f0p0, f0p1, ...], [f1p0, ...]], ...]}],
//!  "cell_zones": {"fluid": [0, 1, ...]},
//!  "patches": [{"name": "inlet", "type": "patch", "faces": [[p0, p1, p2], ...]}],
//!  "default_patch": {"name": "defaultFaces", "type": "wall"}}
//! ```
//!
//! Cells are numbered in the order of the blocks. Boundary faces are assigned to the patch
//! that lists the same point set (in any order and orientation); the others go to the default
//! patch, which is created (last) only when some face needs it. Points not used by any cell are
//! dropped. Every error names the file and the JSON path of the offending element, e.g.
//! `mesh.json: cells[0].connectivity[12]: expected 8 point labels, found 7`.

use crate::io::foam::{EntryValue, Item, List};
use crate::mesh::builder::{build, BuildError, CellShape, PatchSpec};
use crate::mesh::poly_mesh::{Label, PolyMesh, Vec3};
use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The value of the `format` field.
pub const FORMAT_NAME: &str = "granfoam-cells";
/// The newest interchange version this reader understands.
pub const FORMAT_VERSION: u64 = 1;
/// Cell types accepted in `cells[i].type`.
pub const CELL_TYPES: [&str; 5] = ["hexahedron", "wedge", "pyramid", "tetra", "polyhedron"];

/// Errors while reading or converting a cells file.
#[derive(Debug, Error)]
pub enum ImportError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Io {
        /// the file
        file: PathBuf,
        /// the cause
        source: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("{}: invalid JSON at line {line}, column {column}: {msg}", file.display())]
    Json {
        /// the file
        file: PathBuf,
        /// 1-based line
        line: usize,
        /// 1-based column
        column: usize,
        /// serde_json's message
        msg: String,
    },
    /// Valid JSON, but an element does not follow the format.
    #[error("{}: {at}: {msg}", file.display())]
    Invalid {
        /// the file
        file: PathBuf,
        /// JSON path of the element (`cells[0].connectivity[12]`)
        at: String,
        /// what is wrong
        msg: String,
    },
    /// The cells do not form a valid mesh (e.g. a face shared by three cells).
    #[error("{}: cannot build the mesh: {source}{context}", file.display())]
    Build {
        /// the file
        file: PathBuf,
        /// the cause
        source: BuildError,
        /// where the cells named in `source` are in the file (`; cell 3 is cells[0].connectivity[3]`)
        context: String,
    },
}

/// A boundary patch of a cells file: its faces as point lists.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchFaces {
    /// Patch name (an OpenFOAM word).
    pub name: String,
    /// Patch type (`patch`, `wall`, `symmetryPlane`, `empty`, ...).
    pub patch_type: String,
    /// Optional `inGroups` of the patch (empty: none written).
    pub in_groups: Vec<String>,
    /// Faces, each a list of point labels (any order and orientation).
    pub faces: Vec<Vec<Label>>,
}

/// The contents of a cells file.
#[derive(Debug, Clone, PartialEq)]
pub struct CellsFile {
    /// The file it was read from (used in error messages; `<memory>` for strings).
    pub source: PathBuf,
    /// Point coordinates.
    pub points: Vec<Vec3>,
    /// Cells, numbered in the order of the blocks.
    pub cells: Vec<CellShape>,
    /// For each cell, its JSON path (block, index) for error messages.
    pub cell_origin: Vec<(usize, usize)>,
    /// cellZones: name and cell labels.
    pub cell_zones: Vec<(String, Vec<Label>)>,
    /// Named patches, in file order.
    pub patches: Vec<PatchFaces>,
    /// Name of the patch for boundary faces not listed in any patch.
    pub default_patch_name: String,
    /// Type of that patch.
    pub default_patch_type: String,
}

/// What [`cells_to_mesh_report`] noticed besides the mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportReport {
    /// Points not used by any cell, dropped (points renumbered).
    pub dropped_points: usize,
    /// Boundary faces that went to the default patch.
    pub default_faces: usize,
    /// For each patch (by name): faces listed in it that are not boundary faces of the mesh
    /// (internal faces, or point sets that are no cell face), ignored.
    pub unmatched_patch_faces: Vec<(String, usize)>,
}

impl ImportReport {
    /// Human-readable warnings (empty when there is nothing to say).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        for (name, n) in &self.unmatched_patch_faces {
            w.push(format!(
                "patch '{name}': {n} listed face(s) are not boundary faces of the mesh (internal or not a cell face); ignored"
            ));
        }
        w
    }
}

/// Read and check a cells file.
pub fn read_cells_json(path: &Path) -> Result<CellsFile, ImportError> {
    let text = std::fs::read_to_string(path).map_err(|source| ImportError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse_cells_json(&text, path)
}

/// Parse a cells file from a string; `source` names it in error messages.
pub fn parse_cells_json(text: &str, source: &Path) -> Result<CellsFile, ImportError> {
    let v: Value = serde_json::from_str(text).map_err(|e| ImportError::Json {
        file: source.to_path_buf(),
        line: e.line(),
        column: e.column(),
        msg: e.to_string(),
    })?;
    cells_from_value(&v, source)
}

/// A JSON path being walked, for messages.
#[derive(Clone)]
struct At(String);

impl At {
    fn key(&self, k: &str) -> At {
        if self.0.is_empty() {
            At(k.to_string())
        } else {
            At(format!("{}.{k}", self.0))
        }
    }
    fn idx(&self, i: usize) -> At {
        At(format!("{}[{i}]", self.0))
    }
    fn show(&self) -> String {
        if self.0.is_empty() {
            "(top level)".into()
        } else {
            self.0.clone()
        }
    }
}

struct Ctx<'a> {
    file: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, at: &At, msg: impl Into<String>) -> ImportError {
        ImportError::Invalid {
            file: self.file.to_path_buf(),
            at: at.show(),
            msg: msg.into(),
        }
    }
    fn obj<'v>(
        &self,
        v: &'v Value,
        at: &At,
    ) -> Result<&'v serde_json::Map<String, Value>, ImportError> {
        v.as_object()
            .ok_or_else(|| self.err(at, format!("expected an object, found {}", kind(v))))
    }
    fn arr<'v>(&self, v: &'v Value, at: &At) -> Result<&'v Vec<Value>, ImportError> {
        v.as_array()
            .ok_or_else(|| self.err(at, format!("expected an array, found {}", kind(v))))
    }
    fn str<'v>(&self, v: &'v Value, at: &At) -> Result<&'v str, ImportError> {
        v.as_str()
            .ok_or_else(|| self.err(at, format!("expected a string, found {}", kind(v))))
    }
    fn req<'v>(
        &self,
        o: &'v serde_json::Map<String, Value>,
        k: &str,
        at: &At,
    ) -> Result<&'v Value, ImportError> {
        o.get(k)
            .ok_or_else(|| self.err(at, format!("missing required field \"{k}\"")))
    }
    /// A point label in `0..n_points`.
    fn label(&self, v: &Value, at: &At, n_points: usize) -> Result<Label, ImportError> {
        let i = match v.as_u64() {
            Some(i) => i,
            None => {
                return Err(self.err(
                    at,
                    format!(
                        "expected a point label (non-negative integer), found {}",
                        kind(v)
                    ),
                ))
            }
        };
        if i as usize >= n_points || i > Label::MAX as u64 {
            return Err(self.err(
                at,
                format!(
                    "point {i} out of range: there are {n_points} points (labels 0..{})",
                    n_points.saturating_sub(1)
                ),
            ));
        }
        Ok(i as Label)
    }
    /// A list of point labels, all distinct, of length `want` (any length >= 3 when `None`).
    fn label_list(
        &self,
        v: &Value,
        at: &At,
        n_points: usize,
        want: Option<usize>,
    ) -> Result<Vec<Label>, ImportError> {
        let a = self.arr(v, at)?;
        match want {
            Some(n) if a.len() != n => {
                return Err(self.err(at, format!("expected {n} point labels, found {}", a.len())))
            }
            None if a.len() < 3 => {
                return Err(self.err(
                    at,
                    format!("a face needs at least 3 point labels, found {}", a.len()),
                ))
            }
            _ => {}
        }
        let mut out = Vec::with_capacity(a.len());
        for (k, p) in a.iter().enumerate() {
            out.push(self.label(p, &at.idx(k), n_points)?);
        }
        let mut s = out.clone();
        s.sort_unstable();
        if let Some(w) = s.windows(2).find(|w| w[0] == w[1]) {
            return Err(self.err(
                at,
                format!("point {} appears twice (degenerate element)", w[0]),
            ));
        }
        Ok(out)
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(n) if n.is_u64() || n.is_i64() => "an integer",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// True when `w` is a valid OpenFOAM word (patch and zone names).
fn valid_word(w: &str) -> bool {
    !w.is_empty()
        && w.chars().all(|c| {
            !c.is_whitespace()
                && !c.is_control()
                && !matches!(c, '"' | '\'' | '/' | '\\' | ';' | '{' | '}')
        })
}

/// Check and convert an already-parsed JSON document.
pub fn cells_from_value(v: &Value, source: &Path) -> Result<CellsFile, ImportError> {
    let cx = Ctx { file: source };
    let root = At(String::new());
    let top = cx.obj(v, &root)?;

    // format / version
    let f_at = root.key("format");
    let fmt = cx.str(cx.req(top, "format", &root)?, &f_at)?;
    if fmt != FORMAT_NAME {
        return Err(cx.err(
            &f_at,
            format!("expected \"{FORMAT_NAME}\", found \"{fmt}\""),
        ));
    }
    let v_at = root.key("version");
    let ver_v = cx.req(top, "version", &root)?;
    let ver = ver_v
        .as_u64()
        .ok_or_else(|| cx.err(&v_at, format!("expected an integer, found {}", kind(ver_v))))?;
    if ver == 0 || ver > FORMAT_VERSION {
        return Err(cx.err(
            &v_at,
            format!("unsupported version {ver} (this granfoam reads version {FORMAT_VERSION})"),
        ));
    }

    // points
    let p_at = root.key("points");
    let pts_v = cx.arr(cx.req(top, "points", &root)?, &p_at)?;
    let mut points = Vec::with_capacity(pts_v.len());
    for (i, p) in pts_v.iter().enumerate() {
        let at = p_at.idx(i);
        let a = cx.arr(p, &at)?;
        if a.len() != 3 {
            return Err(cx.err(&at, format!("expected 3 coordinates, found {}", a.len())));
        }
        let mut x = [0.0; 3];
        for k in 0..3 {
            x[k] = a[k].as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                cx.err(
                    &at.idx(k),
                    format!("expected a finite number, found {}", kind(&a[k])),
                )
            })?;
        }
        points.push(Vec3::new(x[0], x[1], x[2]));
    }
    let np = points.len();

    // cells
    let c_at = root.key("cells");
    let blocks = cx.arr(cx.req(top, "cells", &root)?, &c_at)?;
    let mut cells = Vec::new();
    let mut cell_origin = Vec::new();
    for (b, blk) in blocks.iter().enumerate() {
        let b_at = c_at.idx(b);
        let bo = cx.obj(blk, &b_at)?;
        let t_at = b_at.key("type");
        let ty = cx.str(cx.req(bo, "type", &b_at)?, &t_at)?;
        let n_vert = match ty {
            "hexahedron" => Some(8),
            "wedge" => Some(6),
            "pyramid" => Some(5),
            "tetra" => Some(4),
            "polyhedron" => None,
            other => {
                let hint = if other.ends_with(char::is_numeric)
                    && CELL_TYPES.iter().any(|t| other.starts_with(t))
                {
                    " (higher-order cells are not supported: convert to first order, e.g. gmsh -order 1)"
                } else {
                    ""
                };
                return Err(cx.err(
                    &t_at,
                    format!(
                        "unknown cell type \"{other}\"; valid types: {}{hint}",
                        CELL_TYPES.join(", ")
                    ),
                ));
            }
        };
        let k_at = b_at.key("connectivity");
        let conn = cx.arr(cx.req(bo, "connectivity", &b_at)?, &k_at)?;
        for (i, c) in conn.iter().enumerate() {
            let at = k_at.idx(i);
            let shape = match n_vert {
                Some(n) => {
                    let l = cx.label_list(c, &at, np, Some(n))?;
                    match n {
                        8 => CellShape::Hex(l.try_into().unwrap()),
                        6 => CellShape::Prism(l.try_into().unwrap()),
                        5 => CellShape::Pyramid(l.try_into().unwrap()),
                        _ => CellShape::Tet(l.try_into().unwrap()),
                    }
                }
                None => {
                    let fa = cx.arr(c, &at)?;
                    if fa.len() < 4 {
                        return Err(cx.err(
                            &at,
                            format!("a polyhedron needs at least 4 faces, found {}", fa.len()),
                        ));
                    }
                    let mut faces = Vec::with_capacity(fa.len());
                    for (j, f) in fa.iter().enumerate() {
                        faces.push(cx.label_list(f, &at.idx(j), np, None)?);
                    }
                    CellShape::Poly(faces)
                }
            };
            cells.push(shape);
            cell_origin.push((b, i));
        }
    }
    let nc = cells.len();
    if nc == 0 {
        return Err(cx.err(&c_at, "no volume cells (a 2-D mesh must be extruded first)"));
    }

    // cell zones
    let mut cell_zones = Vec::new();
    if let Some(z) = top.get("cell_zones") {
        let z_at = root.key("cell_zones");
        if !z.is_null() {
            for (name, labels) in cx.obj(z, &z_at)? {
                let at = z_at.key(name);
                if !valid_word(name) {
                    return Err(cx.err(&at, format!("\"{name}\" is not a valid OpenFOAM word (no spaces, quotes, / \\ ; {{ }})")));
                }
                let a = cx.arr(labels, &at)?;
                let mut l = Vec::with_capacity(a.len());
                for (k, c) in a.iter().enumerate() {
                    let i = c.as_u64().ok_or_else(|| {
                        cx.err(
                            &at.idx(k),
                            format!("expected a cell label, found {}", kind(c)),
                        )
                    })?;
                    if i as usize >= nc {
                        return Err(cx.err(
                            &at.idx(k),
                            format!("cell {i} out of range: there are {nc} cells"),
                        ));
                    }
                    l.push(i as Label);
                }
                cell_zones.push((name.clone(), l));
            }
        }
    }

    // patches
    let mut patches: Vec<PatchFaces> = Vec::new();
    let patch_head = |o: &serde_json::Map<String, Value>,
                      at: &At|
     -> Result<(String, String, Vec<String>), ImportError> {
        let n_at = at.key("name");
        let name = cx.str(cx.req(o, "name", at)?, &n_at)?;
        if !valid_word(name) {
            return Err(cx.err(
                &n_at,
                format!(
                    "\"{name}\" is not a valid OpenFOAM word (no spaces, quotes, / \\ ; {{ }})"
                ),
            ));
        }
        let ty_at = at.key("type");
        let ty = match o.get("type") {
            Some(t) => cx.str(t, &ty_at)?,
            None => "patch",
        };
        if !valid_word(ty) {
            return Err(cx.err(&ty_at, format!("\"{ty}\" is not a valid patch type")));
        }
        let mut groups = Vec::new();
        if let Some(g) = o.get("in_groups") {
            let g_at = at.key("in_groups");
            for (k, w) in cx.arr(g, &g_at)?.iter().enumerate() {
                let w = cx.str(w, &g_at.idx(k))?;
                if !valid_word(w) {
                    return Err(cx.err(
                        &g_at.idx(k),
                        format!("\"{w}\" is not a valid OpenFOAM word"),
                    ));
                }
                groups.push(w.to_string());
            }
        }
        Ok((name.to_string(), ty.to_string(), groups))
    };
    if let Some(pv) = top.get("patches") {
        let pa_at = root.key("patches");
        if !pv.is_null() {
            for (i, p) in cx.arr(pv, &pa_at)?.iter().enumerate() {
                let at = pa_at.idx(i);
                let o = cx.obj(p, &at)?;
                let (name, patch_type, in_groups) = patch_head(o, &at)?;
                if let Some(j) = patches.iter().position(|q| q.name == name) {
                    return Err(cx.err(
                        &at.key("name"),
                        format!("duplicate patch name \"{name}\" (also patches[{j}])"),
                    ));
                }
                let f_at = at.key("faces");
                let fa = cx.arr(cx.req(o, "faces", &at)?, &f_at)?;
                let mut faces = Vec::with_capacity(fa.len());
                for (k, f) in fa.iter().enumerate() {
                    faces.push(cx.label_list(f, &f_at.idx(k), np, None)?);
                }
                patches.push(PatchFaces {
                    name,
                    patch_type,
                    in_groups,
                    faces,
                });
            }
        }
    }
    let (default_patch_name, default_patch_type) = match top.get("default_patch") {
        None | Some(Value::Null) => ("defaultFaces".to_string(), "wall".to_string()),
        Some(d) => {
            let at = root.key("default_patch");
            let o = cx.obj(d, &at)?;
            let (n, t, _) = patch_head(o, &at)?;
            (n, t)
        }
    };

    // a face may be listed in one patch only
    let mut seen: HashMap<Vec<Label>, (usize, usize)> = HashMap::new();
    for (i, p) in patches.iter().enumerate() {
        for (k, f) in p.faces.iter().enumerate() {
            let mut key = f.clone();
            key.sort_unstable();
            if let Some(&(pi, pk)) = seen.get(&key) {
                if pi != i {
                    return Err(cx.err(
                        &root.key("patches").idx(i).key("faces").idx(k),
                        format!(
                            "face {f:?} is already in patch \"{}\" (patches[{pi}].faces[{pk}]); a face can be in one patch only",
                            patches[pi].name
                        ),
                    ));
                }
            } else {
                seen.insert(key, (i, k));
            }
        }
    }

    Ok(CellsFile {
        source: source.to_path_buf(),
        points,
        cells,
        cell_origin,
        cell_zones,
        patches,
        default_patch_name,
        default_patch_type,
    })
}

/// Build the polyMesh of a cells file.
pub fn cells_to_mesh(c: &CellsFile) -> Result<PolyMesh, ImportError> {
    cells_to_mesh_report(c).map(|(m, _)| m)
}

fn patch_spec(name: &str, ty: &str, groups: &[String]) -> PatchSpec {
    let mut s = PatchSpec::new(name, ty);
    if !groups.is_empty() {
        s.extra.set(
            "inGroups",
            EntryValue::Stream(vec![
                Item::Word("List<word>".into()),
                Item::List(List::Items(
                    groups.iter().map(|g| Item::Word(g.clone())).collect(),
                )),
            ]),
        );
    }
    s
}

/// Build the polyMesh of a cells file, and say what was dropped or defaulted.
pub fn cells_to_mesh_report(c: &CellsFile) -> Result<(PolyMesh, ImportReport), ImportError> {
    let np = c.points.len();
    // drop points no cell uses
    let mut new_id = vec![Label::MAX; np];
    for shape in &c.cells {
        let mut mark = |p: Label| {
            if let Some(x) = new_id.get_mut(p as usize) {
                *x = 0;
            }
        };
        match shape {
            CellShape::Hex(v) => v.iter().for_each(|&p| mark(p)),
            CellShape::Prism(v) => v.iter().for_each(|&p| mark(p)),
            CellShape::Pyramid(v) => v.iter().for_each(|&p| mark(p)),
            CellShape::Tet(v) => v.iter().for_each(|&p| mark(p)),
            CellShape::Poly(f) => f.iter().flatten().for_each(|&p| mark(p)),
        }
    }
    let mut points = Vec::with_capacity(np);
    for (i, id) in new_id.iter_mut().enumerate() {
        if *id == 0 {
            *id = points.len() as Label;
            points.push(c.points[i]);
        }
    }
    let dropped = np - points.len();
    let renum = |p: Label| -> Label { new_id.get(p as usize).copied().unwrap_or(Label::MAX) };
    let cells: Vec<CellShape> = if dropped == 0 {
        c.cells.clone()
    } else {
        c.cells
            .iter()
            .map(|s| match s {
                CellShape::Hex(v) => CellShape::Hex(v.map(renum)),
                CellShape::Prism(v) => CellShape::Prism(v.map(renum)),
                CellShape::Pyramid(v) => CellShape::Pyramid(v.map(renum)),
                CellShape::Tet(v) => CellShape::Tet(v.map(renum)),
                CellShape::Poly(f) => CellShape::Poly(
                    f.iter()
                        .map(|f| f.iter().map(|&p| renum(p)).collect())
                        .collect(),
                ),
            })
            .collect()
    };

    // patch lookup by sorted (renumbered) point set; faces on dropped points can't match
    let mut lookup: HashMap<Vec<Label>, (usize, usize)> = HashMap::new();
    let mut offsets = Vec::with_capacity(c.patches.len() + 1);
    let mut n_listed = 0usize;
    for (pi, p) in c.patches.iter().enumerate() {
        offsets.push(n_listed);
        for f in &p.faces {
            let mut key: Vec<Label> = f.iter().map(|&q| renum(q)).collect();
            if key.contains(&Label::MAX) {
                n_listed += 1;
                continue;
            }
            key.sort_unstable();
            lookup.entry(key).or_insert((pi, n_listed));
            n_listed += 1;
        }
    }
    offsets.push(n_listed);
    let mut matched = vec![false; n_listed];

    let mut specs: Vec<PatchSpec> = c
        .patches
        .iter()
        .map(|p| patch_spec(&p.name, &p.patch_type, &p.in_groups))
        .collect();
    let default_idx = match c
        .patches
        .iter()
        .position(|p| p.name == c.default_patch_name)
    {
        Some(i) => i,
        None => {
            specs.push(PatchSpec::new(&c.default_patch_name, &c.default_patch_type));
            specs.len() - 1
        }
    };
    let default_is_extra = default_idx == c.patches.len();
    let mut n_default = 0usize;
    let mut key = Vec::new();
    let zones = c.cell_zones.clone();
    let mut mesh = build(
        points,
        &cells,
        specs,
        |_cell, f, _c| {
            key.clear();
            key.extend_from_slice(f);
            key.sort_unstable();
            match lookup.get(&key) {
                Some(&(pi, k)) => {
                    matched[k] = true;
                    pi
                }
                None => {
                    n_default += 1;
                    default_idx
                }
            }
        },
        zones,
    )
    .map_err(|source| {
        let cells_named: Vec<usize> = match &source {
            BuildError::PointOutOfRange { cell, .. } | BuildError::DegenerateFace { cell, .. } => {
                vec![*cell]
            }
            BuildError::NonManifold { cells, .. } => cells.clone(),
            _ => vec![],
        };
        let context: String = cells_named
            .iter()
            .filter_map(|&ci| {
                c.cell_origin
                    .get(ci)
                    .map(|&(b, i)| format!("; cell {ci} is cells[{b}].connectivity[{i}]"))
            })
            .collect();
        ImportError::Build {
            file: c.source.clone(),
            source: describe_build_error(source, &new_id),
            context,
        }
    })?;
    if default_is_extra && n_default == 0 {
        let last = mesh.patches.pop().expect("default patch present");
        debug_assert_eq!(last.size, 0);
    }
    let mut unmatched = Vec::new();
    for (pi, p) in c.patches.iter().enumerate() {
        let n = matched[offsets[pi]..offsets[pi + 1]]
            .iter()
            .filter(|&&m| !m)
            .count();
        if n > 0 {
            unmatched.push((p.name.clone(), n));
        }
    }
    Ok((
        mesh,
        ImportReport {
            dropped_points: dropped,
            default_faces: n_default,
            unmatched_patch_faces: unmatched,
        },
    ))
}

/// Map point labels in a build error back to the file's numbering.
fn describe_build_error(e: BuildError, new_id: &[Label]) -> BuildError {
    let mut old = vec![0 as Label; new_id.len()];
    let mut identity = true;
    for (i, &n) in new_id.iter().enumerate() {
        if n != Label::MAX {
            old[n as usize] = i as Label;
            identity &= n as usize == i;
        }
    }
    if identity {
        return e;
    }
    let back = |f: Vec<Label>| {
        f.into_iter()
            .map(|p| old.get(p as usize).copied().unwrap_or(p))
            .collect()
    };
    match e {
        BuildError::NonManifold { face, cells } => BuildError::NonManifold {
            face: back(face),
            cells,
        },
        BuildError::BadPatch {
            face,
            patch,
            n_patches,
        } => BuildError::BadPatch {
            face: back(face),
            patch,
            n_patches,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two unit hexes side by side along x: points 0..12, plus one unused point (12).
    fn two_hex_json() -> String {
        r#"{
          "format": "granfoam-cells", "version": 1,
          "points": [[0,0,0],[1,0,0],[2,0,0],[0,1,0],[1,1,0],[2,1,0],
                     [0,0,1],[1,0,1],[2,0,1],[0,1,1],[1,1,1],[2,1,1],[9,9,9]],
          "cells": [{"type": "hexahedron",
                     "connectivity": [[0,1,4,3,6,7,10,9],[1,2,5,4,7,8,11,10]]}],
          "cell_zones": {"left": [0], "all": [0, 1]},
          "patches": [{"name": "inlet", "type": "patch", "faces": [[0,3,9,6]]},
                      {"name": "outlet", "type": "patch", "faces": [[2,5,11,8]]}],
          "default_patch": {"name": "walls", "type": "wall"}
        }"#
        .to_string()
    }

    fn parse(s: &str) -> Result<CellsFile, ImportError> {
        parse_cells_json(s, Path::new("test.json"))
    }

    fn err_of(s: &str) -> String {
        match parse(s) {
            Ok(_) => panic!("expected an error"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn two_hexes() {
        let c = parse(&two_hex_json()).unwrap();
        assert_eq!(c.points.len(), 13);
        assert_eq!(c.cells.len(), 2);
        let (m, r) = cells_to_mesh_report(&c).unwrap();
        assert_eq!(r.dropped_points, 1);
        assert_eq!(m.n_points(), 12);
        assert_eq!(m.n_cells, 2);
        assert_eq!(m.n_internal_faces(), 1);
        assert_eq!(m.n_faces(), 11);
        let names: Vec<_> = m
            .patches
            .iter()
            .map(|p| (p.name.as_str(), p.patch_type.as_str(), p.size))
            .collect();
        assert_eq!(
            names,
            vec![
                ("inlet", "patch", 1),
                ("outlet", "patch", 1),
                ("walls", "wall", 8)
            ]
        );
        assert_eq!(r.default_faces, 8);
        assert!(r.unmatched_patch_faces.is_empty());
        // patches contiguous after the internal faces
        assert_eq!(m.patches[0].start, 1);
        assert_eq!(m.patches[2].start + m.patches[2].size, m.n_faces());
        // inlet face is at x = 0 and points out of the domain (-x)
        let f = m.face(m.patches[0].start);
        let (a, c0) = crate::mesh::builder::face_area_centre(&m.points, f);
        assert!(c0.x.abs() < 1e-12 && a.x < 0.0, "{a:?} {c0:?}");
        // internal face owner < neighbour, normal +x
        assert_eq!((m.owner[0], m.neighbour[0]), (0, 1));
        let (a, _) = crate::mesh::builder::face_area_centre(&m.points, m.face(0));
        assert!(a.x > 0.0);
        assert_eq!(m.cell_zone("left").unwrap().labels, vec![0]);
        assert_eq!(m.cell_zone("all").unwrap().labels, vec![0, 1]);
    }

    #[test]
    fn default_patch_only_when_used() {
        let s = r#"{"format":"granfoam-cells","version":1,
          "points":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
          "cells":[{"type":"tetra","connectivity":[[0,1,2,3]]}],
          "patches":[{"name":"all","type":"wall","faces":[[0,1,2],[0,1,3],[0,2,3],[3,2,1]]}]}"#;
        let m = cells_to_mesh(&parse(s).unwrap()).unwrap();
        assert_eq!(m.patches.len(), 1);
        assert_eq!(m.patches[0].size, 4);
        // without patches: all faces go to defaultFaces (wall)
        let s = r#"{"format":"granfoam-cells","version":1,
          "points":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
          "cells":[{"type":"tetra","connectivity":[[0,1,2,3]]}]}"#;
        let m = cells_to_mesh(&parse(s).unwrap()).unwrap();
        assert_eq!(m.patches.len(), 1);
        assert_eq!(
            (m.patches[0].name.as_str(), m.patches[0].patch_type.as_str()),
            ("defaultFaces", "wall")
        );
    }

    #[test]
    fn polyhedron_and_mixed_blocks() {
        // the second hex of two_hex_json given as a polyhedron
        let s = r#"{"format":"granfoam-cells","version":1,
          "points": [[0,0,0],[1,0,0],[2,0,0],[0,1,0],[1,1,0],[2,1,0],
                     [0,0,1],[1,0,1],[2,0,1],[0,1,1],[1,1,1],[2,1,1]],
          "cells":[{"type":"hexahedron","connectivity":[[0,1,4,3,6,7,10,9]]},
                   {"type":"polyhedron","connectivity":[[[1,2,5,4],[7,8,11,10],[1,2,8,7],[4,5,11,10],[1,4,10,7],[2,5,11,8]]]}],
          "cell_zones": {"poly": [1]},
          "patches":[{"name":"outlet","faces":[[8,11,5,2]]}]}"#;
        let c = parse(s).unwrap();
        assert!(matches!(c.cells[1], CellShape::Poly(_)));
        let m = cells_to_mesh(&c).unwrap();
        assert_eq!(m.n_internal_faces(), 1);
        assert_eq!(m.patches[0].name, "outlet");
        assert_eq!(m.patches[0].patch_type, "patch");
        assert_eq!(m.patches[0].size, 1);
        assert_eq!(m.patches[1].size, 9);
    }

    #[test]
    fn in_groups_and_default_merged_into_named_patch() {
        let s = two_hex_json().replace(
            r#""name": "outlet", "type": "patch""#,
            r#""name": "walls", "type": "wall", "in_groups": ["wall"]"#,
        );
        let (m, r) = cells_to_mesh_report(&parse(&s).unwrap()).unwrap();
        assert_eq!(m.patches.len(), 2);
        assert_eq!(m.patches[1].name, "walls");
        assert_eq!(m.patches[1].size, 9);
        assert_eq!(r.default_faces, 8);
        assert_eq!(m.patches[1].groups(), vec!["wall".to_string()]);
    }

    #[test]
    fn unmatched_patch_faces_reported() {
        // the internal face 1-4-10-7 listed as a patch face
        let s = two_hex_json().replace("[[2,5,11,8]]", "[[2,5,11,8],[1,4,10,7]]");
        let (m, r) = cells_to_mesh_report(&parse(&s).unwrap()).unwrap();
        assert_eq!(m.patches[1].size, 1);
        assert_eq!(r.unmatched_patch_faces, vec![("outlet".to_string(), 1)]);
        assert_eq!(r.warnings().len(), 1);
    }

    #[test]
    fn wrong_vertex_count() {
        let s = two_hex_json().replace("[1,2,5,4,7,8,11,10]", "[1,2,5,4,7,8,11]");
        let e = err_of(&s);
        assert_eq!(
            e,
            "test.json: cells[0].connectivity[1]: expected 8 point labels, found 7"
        );
    }

    #[test]
    fn point_out_of_range() {
        let s = two_hex_json().replace("[1,2,5,4,7,8,11,10]", "[1,2,5,4,7,8,11,13]");
        let e = err_of(&s);
        assert!(e.starts_with("test.json: cells[0].connectivity[1][7]: point 13 out of range: there are 13 points"), "{e}");
        let s = two_hex_json().replace("[[2,5,11,8]]", "[[2,5,11,80]]");
        let e = err_of(&s);
        assert!(
            e.contains("patches[1].faces[0][3]: point 80 out of range"),
            "{e}"
        );
        let s = two_hex_json().replace("[1,2,5,4,7,8,11,10]", "[1,2,5,4,7,8,11,-1]");
        let e = err_of(&s);
        assert!(e.contains("cells[0].connectivity[1][7]: expected a point label (non-negative integer), found an integer"), "{e}");
    }

    #[test]
    fn unknown_cell_type() {
        let s = two_hex_json().replace(r#""type": "hexahedron""#, r#""type": "hex""#);
        let e = err_of(&s);
        assert_eq!(
            e,
            "test.json: cells[0].type: unknown cell type \"hex\"; valid types: hexahedron, wedge, pyramid, tetra, polyhedron"
        );
        let s = two_hex_json().replace(r#""type": "hexahedron""#, r#""type": "hexahedron27""#);
        assert!(err_of(&s).contains("higher-order cells are not supported"));
    }

    #[test]
    fn bad_header() {
        let s = two_hex_json().replace("granfoam-cells", "something");
        assert_eq!(
            err_of(&s),
            "test.json: format: expected \"granfoam-cells\", found \"something\""
        );
        let s = two_hex_json().replace(r#""version": 1"#, r#""version": 2"#);
        assert!(
            err_of(&s).contains("version: unsupported version 2 (this granfoam reads version 1)")
        );
        let s = two_hex_json().replace(r#""version": 1,"#, "");
        assert!(err_of(&s).contains("(top level): missing required field \"version\""));
        assert!(err_of("[1,2]").contains("(top level): expected an object, found an array"));
        let e = err_of("{\"format\": ");
        assert!(e.starts_with("test.json: invalid JSON at line 1"), "{e}");
    }

    #[test]
    fn bad_points_and_zones() {
        let s = two_hex_json().replace("[9,9,9]", "[9,9]");
        assert_eq!(
            err_of(&s),
            "test.json: points[12]: expected 3 coordinates, found 2"
        );
        let s = two_hex_json().replace("[9,9,9]", "[9,\"a\",9]");
        assert_eq!(
            err_of(&s),
            "test.json: points[12][1]: expected a finite number, found a string"
        );
        let s = two_hex_json().replace(r#""all": [0, 1]"#, r#""all": [0, 2]"#);
        assert_eq!(
            err_of(&s),
            "test.json: cell_zones.all[1]: cell 2 out of range: there are 2 cells"
        );
        let s = two_hex_json().replace(r#""name": "inlet""#, r#""name": "in let""#);
        assert!(err_of(&s).contains("patches[0].name: \"in let\" is not a valid OpenFOAM word"));
    }

    #[test]
    fn bad_patches() {
        let s = two_hex_json().replace(r#""name": "outlet""#, r#""name": "inlet""#);
        assert_eq!(
            err_of(&s),
            "test.json: patches[1].name: duplicate patch name \"inlet\" (also patches[0])"
        );
        let s = two_hex_json().replace("[[2,5,11,8]]", "[[9,6,0,3]]");
        assert!(err_of(&s).contains("patches[1].faces[0]: face [9, 6, 0, 3] is already in patch \"inlet\" (patches[0].faces[0])"));
        let s = two_hex_json().replace("[[2,5,11,8]]", "[[2,5]]");
        assert!(err_of(&s)
            .contains("patches[1].faces[0]: a face needs at least 3 point labels, found 2"));
        let s = two_hex_json().replace("[[2,5,11,8]]", "[[2,5,5,8]]");
        assert!(err_of(&s).contains("patches[1].faces[0]: point 5 appears twice"));
    }

    #[test]
    fn no_cells_and_non_manifold() {
        let s = r#"{"format":"granfoam-cells","version":1,"points":[[0,0,0]],"cells":[]}"#;
        assert!(err_of(s).contains("cells: no volume cells (a 2-D mesh must be extruded first)"));
        // the same tet three times: a face shared by three cells
        let s = r#"{"format":"granfoam-cells","version":1,
          "points":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
          "cells":[{"type":"tetra","connectivity":[[0,1,2,3],[0,1,2,3],[0,1,2,3]]}]}"#;
        let e = cells_to_mesh(&parse(s).unwrap()).unwrap_err().to_string();
        assert!(
            e.starts_with("test.json: cannot build the mesh: face"),
            "{e}"
        );
        assert!(e.contains("cell 2 is cells[0].connectivity[2]"), "{e}");
    }

    #[test]
    fn read_from_file() {
        let dir = std::env::temp_dir().join(format!("granfoam-import-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("m.json");
        std::fs::write(&p, two_hex_json()).unwrap();
        let c = read_cells_json(&p).unwrap();
        assert_eq!(c.source, p);
        let e = read_cells_json(&dir.join("missing.json"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.json: cannot read"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
