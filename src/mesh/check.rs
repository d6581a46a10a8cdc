//! Mesh quality report: the figures OpenFOAM's checkMesh prints, computed its way.
//!
//! * non-orthogonality: θ_f = acos(d·S / (|d||S|)) over internal faces (boundary faces of
//!   non-coupled patches excluded); reported max θ and the angle of the mean cosine;
//! * skewness: |s| / f_d with s the vector from where the line between the cell centres
//!   crosses the face to the face centre, f_d = max(0.2|d|, max_v |ŝ·(p_v − C_f)|) on internal
//!   faces; on boundary faces d is the normal projection of C_f − C_P and 0.4|d| is used;
//! * cell openness: max over components of |Σ S| / Σ |S| per cell (a closed cell has 0);
//! * aspect ratio: max of the component aspect ratio of Σ|S| over the solution directions
//!   and (in 3-D) Σ|S| / (6 V^(2/3)).

use super::geometry::Geometry;
use super::poly_mesh::{PolyMesh, Vec3};
use serde_json::json;

const ROOTVSMALL: f64 = 1.0e-150;

/// Counts of cell shapes, as checkMesh classifies them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellTypes {
    /// Hexahedra.
    pub hexahedra: usize,
    /// Prisms.
    pub prisms: usize,
    /// Wedges.
    pub wedges: usize,
    /// Pyramids.
    pub pyramids: usize,
    /// Tet-wedges.
    pub tet_wedges: usize,
    /// Tetrahedra.
    pub tetrahedra: usize,
    /// Anything else.
    pub polyhedra: usize,
}

/// Mesh report.
#[derive(Debug, Clone, Default)]
pub struct MeshReport {
    /// Number of points.
    pub points: usize,
    /// Number of faces.
    pub faces: usize,
    /// Number of internal faces.
    pub internal_faces: usize,
    /// Number of cells.
    pub cells: usize,
    /// Cell types.
    pub cell_types: CellTypes,
    /// (name, type, faces) of every patch.
    pub patches: Vec<(String, String, usize)>,
    /// (name, cells) of every cellZone.
    pub cell_zones: Vec<(String, usize)>,
    /// (name, faces) of every faceZone.
    pub face_zones: Vec<(String, usize)>,
    /// Bounding box.
    pub bounding_box: (Vec3, Vec3),
    /// Solution directions (1 solved, -1 empty).
    pub solution_directions: [i32; 3],
    /// Σ of boundary face areas (should be 0).
    pub boundary_openness: Vec3,
    /// Largest cell openness.
    pub max_cell_openness: f64,
    /// Largest aspect ratio.
    pub max_aspect_ratio: f64,
    /// Smallest face area.
    pub min_face_area: f64,
    /// Largest face area.
    pub max_face_area: f64,
    /// Smallest cell volume.
    pub min_volume: f64,
    /// Largest cell volume.
    pub max_volume: f64,
    /// Total volume.
    pub total_volume: f64,
    /// Cells with volume ≤ 0.
    pub negative_volumes: usize,
    /// Max non-orthogonality (degrees).
    pub max_non_orthogonality: f64,
    /// Average non-orthogonality (degrees).
    pub average_non_orthogonality: f64,
    /// Faces above 70 degrees.
    pub severely_non_orthogonal: usize,
    /// Max skewness.
    pub max_skewness: f64,
    /// Faces with skewness above 4.
    pub highly_skew_faces: usize,
    /// Cells that are open (openness > 1e-6).
    pub open_cells: usize,
    /// Failed checks, in words.
    pub failed: Vec<String>,
}

fn classify(mesh: &PolyMesh, g: &Geometry, c: usize, pts: &mut Vec<u32>) -> usize {
    // 0 hex, 1 prism, 2 wedge, 3 pyramid, 4 tetWedge, 5 tet, 6 poly
    let fs = g.cell_faces(mesh).of(c);
    let (mut tri, mut quad, mut other) = (0, 0, 0);
    pts.clear();
    for &f in fs {
        let fp = mesh.face(f as usize);
        match fp.len() {
            3 => tri += 1,
            4 => quad += 1,
            _ => other += 1,
        }
        pts.extend_from_slice(fp);
    }
    pts.sort_unstable();
    pts.dedup();
    let np = pts.len();
    match (fs.len(), tri, quad, other, np) {
        (6, 0, 6, 0, 8) => 0,
        (5, 2, 3, 0, 6) => 1,
        (7, 2, 5, 0, 7) => 2,
        (5, 4, 1, 0, 5) => 3,
        (4, 4, 0, 0, 4) => 5,
        (4, 2, 2, 0, 5) => 4,
        _ => 6,
    }
}

/// Solution directions of a mesh (1 solved, −1 normal to its `empty` patches), as
/// OpenFOAM's `polyMesh::solutionD`.
pub fn solution_directions(mesh: &PolyMesh, g: &Geometry) -> [i32; 3] {
    let mut empty_dir = Vec3::zeros();
    let mut n_empty = 0;
    for p in &mesh.patches {
        if p.patch_type == "empty" {
            for f in p.range() {
                let a = g.face_areas[f];
                let n = a / (a.norm() + ROOTVSMALL);
                empty_dir += n.component_mul(&n);
                n_empty += 1;
            }
        }
    }
    let mut d = [1, 1, 1];
    if n_empty > 0 {
        let e = empty_dir / (empty_dir.norm() + ROOTVSMALL);
        for k in 0..3 {
            if e[k] > 1e-6 {
                d[k] = -1;
            }
        }
    }
    d
}

/// Build the report.
pub fn check(mesh: &PolyMesh, g: &Geometry) -> MeshReport {
    let mut r = MeshReport {
        points: mesh.n_points(),
        faces: mesh.n_faces(),
        internal_faces: mesh.n_internal_faces(),
        cells: mesh.n_cells,
        ..Default::default()
    };
    let mut pts = vec![];
    for c in 0..mesh.n_cells {
        match classify(mesh, g, c, &mut pts) {
            0 => r.cell_types.hexahedra += 1,
            1 => r.cell_types.prisms += 1,
            2 => r.cell_types.wedges += 1,
            3 => r.cell_types.pyramids += 1,
            4 => r.cell_types.tet_wedges += 1,
            5 => r.cell_types.tetrahedra += 1,
            _ => r.cell_types.polyhedra += 1,
        }
    }
    r.patches = mesh
        .patches
        .iter()
        .map(|p| (p.name.clone(), p.patch_type.clone(), p.size))
        .collect();
    r.cell_zones = mesh
        .cell_zones
        .iter()
        .map(|z| (z.name.clone(), z.labels.len()))
        .collect();
    r.face_zones = mesh
        .face_zones
        .iter()
        .map(|z| (z.name.clone(), z.labels.len()))
        .collect();
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for p in &mesh.points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if mesh.points.is_empty() {
        lo = Vec3::zeros();
        hi = Vec3::zeros();
    }
    r.bounding_box = (lo, hi);
    r.solution_directions = solution_directions(mesh, g);
    let n_dims = r.solution_directions.iter().filter(|&&d| d == 1).count();
    // boundary openness
    let mut bo = Vec3::zeros();
    for f in mesh.n_internal_faces()..mesh.n_faces() {
        bo += g.face_areas[f];
    }
    let mut sum_mag_b = 0.0;
    for f in mesh.n_internal_faces()..mesh.n_faces() {
        sum_mag_b += g.face_areas[f].norm();
    }
    r.boundary_openness = bo / (sum_mag_b + ROOTVSMALL);
    // cell openness and aspect ratio
    let mut sum_closed = vec![Vec3::zeros(); mesh.n_cells];
    let mut sum_mag = vec![Vec3::zeros(); mesh.n_cells];
    for (f, &o) in mesh.owner.iter().enumerate() {
        sum_closed[o as usize] += g.face_areas[f];
        sum_mag[o as usize] += g.face_areas[f].abs();
    }
    for (f, &n) in mesh.neighbour.iter().enumerate() {
        sum_closed[n as usize] -= g.face_areas[f];
        sum_mag[n as usize] += g.face_areas[f].abs();
    }
    for c in 0..mesh.n_cells {
        let mut open: f64 = 0.0;
        for k in 0..3 {
            open = open.max(sum_closed[c][k].abs() / (sum_mag[c][k] + ROOTVSMALL));
        }
        if open > 1e-6 {
            r.open_cells += 1;
        }
        r.max_cell_openness = r.max_cell_openness.max(open);
        let (mut mn, mut mx) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3 {
            if r.solution_directions[k] == 1 {
                mn = mn.min(sum_mag[c][k]);
                mx = mx.max(sum_mag[c][k]);
            }
        }
        let mut ar = mx / (mn + ROOTVSMALL);
        if n_dims == 3 {
            let v = g.cell_volumes[c].max(ROOTVSMALL);
            ar = ar
                .max(1.0 / 6.0 * (sum_mag[c].x + sum_mag[c].y + sum_mag[c].z) / v.powf(2.0 / 3.0));
        }
        r.max_aspect_ratio = r.max_aspect_ratio.max(ar);
    }
    let mags = g.mag_face_areas();
    r.min_face_area = mags.iter().cloned().fold(f64::INFINITY, f64::min);
    r.max_face_area = mags.iter().cloned().fold(0.0, f64::max);
    r.min_volume = g.cell_volumes.iter().cloned().fold(f64::INFINITY, f64::min);
    r.max_volume = g
        .cell_volumes
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    r.total_volume = g.cell_volumes.iter().sum();
    r.negative_volumes = g.cell_volumes.iter().filter(|&&v| v <= 0.0).count();
    // non-orthogonality
    let ni = mesh.n_internal_faces();
    let mut min_cos: f64 = 1.0;
    let mut sum_cos = 0.0;
    for f in 0..ni {
        let d = g.cell_centres[mesh.neighbour[f] as usize] - g.cell_centres[mesh.owner[f] as usize];
        let s = &g.face_areas[f];
        let cos = d.dot(s) / (d.norm() * s.norm() + ROOTVSMALL);
        if cos < (70f64).to_radians().cos() {
            r.severely_non_orthogonal += 1;
        }
        min_cos = min_cos.min(cos);
        sum_cos += cos;
    }
    if ni > 0 {
        r.max_non_orthogonality = min_cos.clamp(-1.0, 1.0).acos().to_degrees();
        r.average_non_orthogonality = (sum_cos / ni as f64).clamp(-1.0, 1.0).acos().to_degrees();
    }
    // skewness
    for f in 0..mesh.n_faces() {
        let cf = g.face_centres[f];
        let s = g.face_areas[f];
        let co = g.cell_centres[mesh.owner[f] as usize];
        let cpf = cf - co;
        let (d, k) = if f < ni {
            (g.cell_centres[mesh.neighbour[f] as usize] - co, 0.2)
        } else {
            let n = s / (s.norm() + ROOTVSMALL);
            (n * n.dot(&cpf), 0.4)
        };
        let sv = cpf - (s.dot(&cpf) / (s.dot(&d) + ROOTVSMALL)) * d;
        let sv_hat = sv / (sv.norm() + ROOTVSMALL);
        let mut fd = k * d.norm() + ROOTVSMALL;
        for &p in mesh.face(f) {
            fd = fd.max(sv_hat.dot(&(mesh.points[p as usize] - cf)).abs());
        }
        let skew = sv.norm() / fd;
        if skew > 4.0 {
            r.highly_skew_faces += 1;
        }
        r.max_skewness = r.max_skewness.max(skew);
    }
    if r.open_cells > 0 {
        r.failed.push(format!(
            "{} open cells (max openness {:e} > 1e-6)",
            r.open_cells, r.max_cell_openness
        ));
    }
    let bnorm = r.boundary_openness.norm();
    if bnorm > 1e-6 {
        r.failed
            .push(format!("boundary not closed (openness {bnorm:e} > 1e-6)"));
    }
    if r.negative_volumes > 0 {
        r.failed.push(format!(
            "{} cells with zero or negative volume",
            r.negative_volumes
        ));
    }
    if min_cos <= 1e-15 && ni > 0 {
        r.failed
            .push("faces with non-orthogonality of 90 degrees or more".into());
    }
    if r.highly_skew_faces > 0 {
        r.failed
            .push(format!("{} highly skew faces (> 4)", r.highly_skew_faces));
    }
    r
}

impl MeshReport {
    /// True when no check failed.
    pub fn ok(&self) -> bool {
        self.failed.is_empty()
    }

    /// JSON form (field names as in tests/reference/parse_checkmesh.py).
    pub fn to_json(&self) -> serde_json::Value {
        let v3 = |v: &Vec3| json!([v.x, v.y, v.z]);
        json!({
            "mesh_stats": {
                "points": self.points, "faces": self.faces, "internal_faces": self.internal_faces,
                "cells": self.cells,
                "boundary_patches": self.patches.len(),
                "cell_zones": self.cell_zones.len(), "face_zones": self.face_zones.len(),
            },
            "cell_types": {
                "hexahedra": self.cell_types.hexahedra, "prisms": self.cell_types.prisms,
                "wedges": self.cell_types.wedges, "pyramids": self.cell_types.pyramids,
                "tet_wedges": self.cell_types.tet_wedges, "tetrahedra": self.cell_types.tetrahedra,
                "polyhedra": self.cell_types.polyhedra,
            },
            "patches": self.patches.iter().map(|(n, t, f)| json!({"name": n, "type": t, "faces": f})).collect::<Vec<_>>(),
            "cell_zones": self.cell_zones.iter().map(|(n, c)| json!({"name": n, "cells": c})).collect::<Vec<_>>(),
            "face_zones": self.face_zones.iter().map(|(n, c)| json!({"name": n, "faces": c})).collect::<Vec<_>>(),
            "geometry": {
                "bounding_box": [v3(&self.bounding_box.0), v3(&self.bounding_box.1)],
                "solution_directions": self.solution_directions,
                "boundary_openness": v3(&self.boundary_openness),
                "max_cell_openness": self.max_cell_openness,
                "max_aspect_ratio": self.max_aspect_ratio,
                "min_face_area": self.min_face_area, "max_face_area": self.max_face_area,
                "min_volume": self.min_volume, "max_volume": self.max_volume,
                "total_volume": self.total_volume,
                "max_non_orthogonality": self.max_non_orthogonality,
                "average_non_orthogonality": self.average_non_orthogonality,
                "severely_non_orthogonal_faces": self.severely_non_orthogonal,
                "max_skewness": self.max_skewness,
                "highly_skew_faces": self.highly_skew_faces,
            },
            "failed_checks": self.failed,
            "mesh_ok": self.ok(),
        })
    }

    /// checkMesh-style text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let (lo, hi) = &self.bounding_box;
        s += "Mesh stats\n";
        s += &format!("    points:           {}\n", self.points);
        s += &format!("    faces:            {}\n", self.faces);
        s += &format!("    internal faces:   {}\n", self.internal_faces);
        s += &format!("    cells:            {}\n", self.cells);
        s += &format!("    boundary patches: {}\n", self.patches.len());
        s += &format!("    cell zones:       {}\n", self.cell_zones.len());
        s += &format!("    face zones:       {}\n\n", self.face_zones.len());
        let t = &self.cell_types;
        s += "Overall number of cells of each type:\n";
        s += &format!("    hexahedra:     {}\n    prisms:        {}\n    wedges:        {}\n    pyramids:      {}\n    tet wedges:    {}\n    tetrahedra:    {}\n    polyhedra:     {}\n\n",
            t.hexahedra, t.prisms, t.wedges, t.pyramids, t.tet_wedges, t.tetrahedra, t.polyhedra);
        s += "Patches\n    Patch                 Faces      Type\n";
        for (n, ty, f) in &self.patches {
            s += &format!("    {n:<20} {f:>7}      {ty}\n");
        }
        for (n, c) in &self.cell_zones {
            s += &format!("    cellZone {n:<20} {c:>7} cells\n");
        }
        s += "\nChecking geometry...\n";
        s += &format!(
            "    Overall domain bounding box ({} {} {}) ({} {} {})\n",
            lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
        );
        s += &format!(
            "    Mesh has {} solution (non-empty) directions ({} {} {})\n",
            self.solution_directions.iter().filter(|&&d| d == 1).count(),
            self.solution_directions[0],
            self.solution_directions[1],
            self.solution_directions[2]
        );
        let bo = &self.boundary_openness;
        s += &format!("    Boundary openness ({:e} {:e} {:e})\n", bo.x, bo.y, bo.z);
        s += &format!("    Max cell openness = {:e}\n", self.max_cell_openness);
        s += &format!("    Max aspect ratio = {}\n", self.max_aspect_ratio);
        s += &format!(
            "    Minimum face area = {:e}. Maximum face area = {:e}.\n",
            self.min_face_area, self.max_face_area
        );
        s += &format!(
            "    Min volume = {:e}. Max volume = {:e}.  Total volume = {:.17e}.\n",
            self.min_volume, self.max_volume, self.total_volume
        );
        s += &format!(
            "    Mesh non-orthogonality Max: {} average: {}\n",
            self.max_non_orthogonality, self.average_non_orthogonality
        );
        s += &format!("    Max skewness = {}\n\n", self.max_skewness);
        if self.ok() {
            s += "Mesh OK.\n";
        } else {
            s += &format!("Failed {} mesh checks:\n", self.failed.len());
            for f in &self.failed {
                s += &format!("    ***{f}\n");
            }
        }
        s
    }
}
