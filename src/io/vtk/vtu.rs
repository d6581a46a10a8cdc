//! `.vtu` (VTK XML unstructured grid) files: the whole mesh, or one boundary patch.

use super::cells::{self, VtkCells, VTK_POLYGON, VTK_QUAD, VTK_TRIANGLE};
use super::encode::{write_data_array, ArrayHead, Format};
use super::{write_atomic, xml_escape, CellData, Encoding, VtkError, VtuOptions};
use crate::mesh::poly_mesh::{PolyMesh, Vec3};
use std::io::{self, Write};
use std::path::Path;

/// Write the cells of `mesh` with cell data `cell_data` (name, values; one value per
/// cell) to `path`, uncompressed binary. See [`write_vtu_with`].
pub fn write_vtu(
    path: &Path,
    mesh: &PolyMesh,
    cell_data: &[(&str, CellData)],
) -> Result<(), VtkError> {
    write_vtu_with(path, mesh, cell_data, &VtuOptions::default())
}

/// Write the cells of `mesh` with cell data `cell_data` (name, values; one value per
/// cell) to `path` with options `opts`.
///
/// Hexahedra, wedges, pyramids and tetrahedra get their VTK types (vertex order derived
/// from the faces and verified, see [`cells`]); every other cell is a VTK
/// polyhedron with its outward faces. The file is written atomically.
pub fn write_vtu_with(
    path: &Path,
    mesh: &PolyMesh,
    cell_data: &[(&str, CellData)],
    opts: &VtuOptions,
) -> Result<(), VtkError> {
    check_lengths(path, cell_data, mesh.n_cells)?;
    let cells =
        cells::vtk_cells(mesh, opts.polyhedra_only).map_err(|msg| VtkError::InvalidMesh {
            path: path.to_path_buf(),
            msg,
        })?;
    write_atomic(path, |w| {
        write_grid(
            w,
            opts,
            mesh.points.len(),
            mesh.points.iter(),
            &cells,
            cell_data,
        )
    })
}

/// Write boundary patch `patch_index` of `mesh` to `path` as polygons, uncompressed
/// binary, with face data `face_data` (one value per patch face). See
/// [`write_patch_vtu_with`].
pub fn write_patch_vtu(
    path: &Path,
    mesh: &PolyMesh,
    patch_index: usize,
    face_data: &[(&str, CellData)],
) -> Result<(), VtkError> {
    write_patch_vtu_with(path, mesh, patch_index, face_data, &VtuOptions::default())
}

/// Write boundary patch `patch_index` of `mesh` to `path` with options `opts`.
///
/// Each patch face is a VTK cell (triangle, quad or polygon) with its points in the mesh's
/// order, so that its normal points out of the domain. Only the points the patch uses are
/// written, in increasing order of their mesh label. `face_data` holds one value per patch
/// face. `opts.polyhedra_only` has no effect here.
pub fn write_patch_vtu_with(
    path: &Path,
    mesh: &PolyMesh,
    patch_index: usize,
    face_data: &[(&str, CellData)],
    opts: &VtuOptions,
) -> Result<(), VtkError> {
    let patch = mesh
        .patches
        .get(patch_index)
        .ok_or_else(|| VtkError::PatchIndex {
            path: path.to_path_buf(),
            index: patch_index,
            n_patches: mesh.patches.len(),
        })?;
    cells::check_addressing(mesh).map_err(|msg| VtkError::InvalidMesh {
        path: path.to_path_buf(),
        msg,
    })?;
    check_lengths(path, face_data, patch.size)?;
    let range = patch.range();
    let mut local = vec![u32::MAX; mesh.n_points()];
    for f in range.clone() {
        for &p in mesh.face(f) {
            local[p as usize] = 0;
        }
    }
    let mut used = Vec::new();
    for (p, l) in local.iter_mut().enumerate() {
        if *l == 0 {
            *l = used.len() as u32;
            used.push(p as u32);
        }
    }
    let mut cells = VtkCells {
        connectivity: Vec::with_capacity(range.clone().map(|f| mesh.face(f).len()).sum()),
        offsets: Vec::with_capacity(patch.size),
        types: Vec::with_capacity(patch.size),
        faces: Vec::new(),
        face_offsets: Vec::new(),
    };
    for f in range {
        let pts = mesh.face(f);
        cells
            .connectivity
            .extend(pts.iter().map(|&p| local[p as usize]));
        cells.offsets.push(cells.connectivity.len() as i64);
        cells.types.push(match pts.len() {
            3 => VTK_TRIANGLE,
            4 => VTK_QUAD,
            _ => VTK_POLYGON,
        });
    }
    let points = used.iter().map(|&p| &mesh.points[p as usize]);
    write_atomic(path, |w| {
        write_grid(w, opts, used.len(), points, &cells, face_data)
    })
}

fn check_lengths(path: &Path, data: &[(&str, CellData)], expected: usize) -> Result<(), VtkError> {
    for (name, d) in data {
        if d.len() != expected {
            return Err(VtkError::DataLength {
                path: path.to_path_buf(),
                name: name.to_string(),
                got: d.len(),
                expected,
            });
        }
    }
    Ok(())
}

const SYMM_NAMES: &str = r#" ComponentName0="XX" ComponentName1="YY" ComponentName2="ZZ" ComponentName3="XY" ComponentName4="YZ" ComponentName5="XZ""#;
const TENSOR_NAMES: &str = r#" ComponentName0="XX" ComponentName1="XY" ComponentName2="XZ" ComponentName3="YX" ComponentName4="YY" ComponentName5="YZ" ComponentName6="ZX" ComponentName7="ZY" ComponentName8="ZZ""#;

/// The whole XML document of one unstructured-grid piece.
fn write_grid<'p, W: Write>(
    w: &mut W,
    opts: &VtuOptions,
    n_points: usize,
    points: impl Iterator<Item = &'p Vec3>,
    cells: &VtkCells,
    data: &[(&str, CellData)],
) -> io::Result<()> {
    let fmt = Format {
        encoding: opts.encoding,
        zlib_level: opts.zlib_level,
    };
    let head = |name, n_components| ArrayHead {
        name,
        n_components,
        extra: "",
    };
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    write!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\""
    )?;
    if opts.encoding == Encoding::Zlib {
        write!(w, " compressor=\"vtkZLibDataCompressor\"")?;
    }
    writeln!(w, ">")?;
    writeln!(w, "  <UnstructuredGrid>")?;
    if let Some(t) = opts.time {
        writeln!(w, "    <FieldData>")?;
        let ascii = Format {
            encoding: Encoding::Ascii,
            zlib_level: 0,
        };
        let h = ArrayHead {
            name: "TimeValue",
            n_components: 1,
            extra: " NumberOfTuples=\"1\"",
        };
        write_data_array(w, ascii, "      ", &h, 1, [t])?;
        writeln!(w, "    </FieldData>")?;
    }
    writeln!(
        w,
        "    <Piece NumberOfPoints=\"{n_points}\" NumberOfCells=\"{}\">",
        cells.len()
    )?;
    let ind = "        ";
    writeln!(w, "      <Points>")?;
    write_data_array(
        w,
        fmt,
        ind,
        &head("Points", 3),
        3 * n_points,
        points.flat_map(|p| [p.x, p.y, p.z]),
    )?;
    writeln!(w, "      </Points>")?;
    writeln!(w, "      <Cells>")?;
    let conn = cells.connectivity.iter().map(|&p| p as i64);
    write_data_array(
        w,
        fmt,
        ind,
        &head("connectivity", 1),
        cells.connectivity.len(),
        conn,
    )?;
    let offsets = cells.offsets.iter().copied();
    write_data_array(
        w,
        fmt,
        ind,
        &head("offsets", 1),
        cells.offsets.len(),
        offsets,
    )?;
    let types = cells.types.iter().copied();
    write_data_array(w, fmt, ind, &head("types", 1), cells.types.len(), types)?;
    if !cells.face_offsets.is_empty() {
        let faces = cells.faces.iter().map(|&p| p as i64);
        write_data_array(w, fmt, ind, &head("faces", 1), cells.faces.len(), faces)?;
        let fo = cells.face_offsets.iter().copied();
        write_data_array(
            w,
            fmt,
            ind,
            &head("faceoffsets", 1),
            cells.face_offsets.len(),
            fo,
        )?;
    }
    writeln!(w, "      </Cells>")?;
    if !data.is_empty() {
        write!(w, "      <CellData")?;
        if let Some((name, _)) = data.iter().find(|(_, d)| matches!(d, CellData::Scalar(_))) {
            write!(w, " Scalars=\"{}\"", xml_escape(name))?;
        }
        if let Some((name, _)) = data.iter().find(|(_, d)| matches!(d, CellData::Vector(_))) {
            write!(w, " Vectors=\"{}\"", xml_escape(name))?;
        }
        writeln!(w, ">")?;
        for (name, d) in data {
            let name = xml_escape(name);
            let extra = match d {
                CellData::SymmTensor(_) => SYMM_NAMES,
                CellData::Tensor(_) => TENSOR_NAMES,
                _ => "",
            };
            let h = ArrayHead {
                name: &name,
                n_components: d.n_components(),
                extra,
            };
            let n = d.len() * d.n_components();
            match d {
                CellData::Scalar(v) => write_data_array(w, fmt, ind, &h, n, v.iter().copied())?,
                CellData::Vector(v) => {
                    write_data_array(w, fmt, ind, &h, n, v.iter().flat_map(|u| [u.x, u.y, u.z]))?
                }
                CellData::SymmTensor(v) => write_data_array(
                    w,
                    fmt,
                    ind,
                    &h,
                    n,
                    v.iter().flat_map(|t| [t[0], t[3], t[5], t[1], t[4], t[2]]),
                )?,
                CellData::Tensor(v) => {
                    write_data_array(w, fmt, ind, &h, n, v.iter().flatten().copied())?
                }
                CellData::Label(v) => write_data_array(w, fmt, ind, &h, n, v.iter().copied())?,
            }
        }
        writeln!(w, "      </CellData>")?;
    }
    writeln!(w, "    </Piece>")?;
    writeln!(w, "  </UnstructuredGrid>")?;
    writeln!(w, "</VTKFile>")
}

#[cfg(test)]
mod tests {
    use super::super::cells::tests::{
        affine, hex_block, honeycomb, mesh_from_cells, mixed_mesh, polymesh_cell_volume,
        split_block, Split,
    };
    use super::super::cells::{VTK_HEXAHEDRON, VTK_POLYHEDRON};
    use super::super::encode::tests::base64_decode;
    use super::super::pvd::{write_pvd, PvdEntry};
    use super::*;
    use std::collections::HashMap;
    use std::path::PathBuf;

    fn tmp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("granfoam_vtu_{name}_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A minimal reader of our own files for round-trip tests: arrays by name, decoded to
    /// f64 (all our types fit).
    fn read_arrays(text: &str) -> HashMap<String, Vec<f64>> {
        let zlib = text.contains("vtkZLibDataCompressor");
        let mut out = HashMap::new();
        let mut rest = text;
        while let Some(i) = rest.find("<DataArray ") {
            rest = &rest[i..];
            let tag_end = rest.find('>').unwrap();
            let tag = &rest[..tag_end];
            let attr = |k: &str| {
                let key = format!(" {k}=\"");
                tag.find(&key).map(|s| {
                    let v = &tag[s + key.len()..];
                    v[..v.find('"').unwrap()].to_string()
                })
            };
            let body_end = rest.find("</DataArray>").unwrap();
            let body = rest[tag_end + 1..body_end].trim();
            let ty = attr("type").unwrap();
            let values: Vec<f64> = if attr("format").unwrap() == "ascii" {
                body.split_whitespace()
                    .map(|s| s.parse().unwrap())
                    .collect()
            } else {
                let raw = if zlib {
                    let nb = u64::from_le_bytes(
                        base64_decode(&body.as_bytes()[..12])[..8]
                            .try_into()
                            .unwrap(),
                    ) as usize;
                    let hc = ((3 + nb) * 8).div_ceil(3) * 4;
                    let h = base64_decode(&body.as_bytes()[..hc]);
                    let data = base64_decode(&body.as_bytes()[hc..]);
                    let mut raw = Vec::new();
                    let mut at = 0;
                    for b in 0..nb {
                        let cs = u64::from_le_bytes(h[24 + 8 * b..32 + 8 * b].try_into().unwrap())
                            as usize;
                        let mut d = flate2::read::ZlibDecoder::new(&data[at..at + cs]);
                        std::io::Read::read_to_end(&mut d, &mut raw).unwrap();
                        at += cs;
                    }
                    raw
                } else {
                    let all = base64_decode(body.as_bytes());
                    let n = u64::from_le_bytes(all[..8].try_into().unwrap()) as usize;
                    assert_eq!(all.len(), 8 + n);
                    all[8..].to_vec()
                };
                match ty.as_str() {
                    "Float64" => raw
                        .chunks(8)
                        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                        .collect(),
                    "Int64" => raw
                        .chunks(8)
                        .map(|c| i64::from_le_bytes(c.try_into().unwrap()) as f64)
                        .collect(),
                    "UInt8" => raw.iter().map(|&b| b as f64).collect(),
                    t => panic!("type {t}"),
                }
            };
            out.insert(attr("Name").unwrap(), values);
            rest = &rest[body_end..];
        }
        out
    }

    #[test]
    fn hex_block_round_trip_all_encodings() {
        let m = hex_block([2, 2, 1], 0.5, |p| p);
        let p: Vec<f64> = (0..4).map(|c| c as f64 * 0.5).collect();
        let u: Vec<Vec3> = (0..4).map(|c| Vec3::new(c as f64, 1.0, -2.0)).collect();
        let s: Vec<[f64; 6]> = (0..4).map(|c| [1., 2., 3., 4., 5., c as f64]).collect();
        let data = [
            ("p", CellData::Scalar(&p)),
            ("U", CellData::Vector(&u)),
            ("R", CellData::SymmTensor(&s)),
        ];
        let dir = tmp_dir("roundtrip");
        for enc in [Encoding::Ascii, Encoding::Binary, Encoding::Zlib] {
            let path = dir.join(format!("{enc:?}.vtu"));
            let opts = VtuOptions {
                encoding: enc,
                time: Some(0.25),
                ..Default::default()
            };
            write_vtu_with(&path, &m, &data, &opts).unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.starts_with(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\""
            ));
            assert!(text.contains("header_type=\"UInt64\""));
            assert_eq!(text.contains("compressor="), enc == Encoding::Zlib);
            assert!(text.contains("<Piece NumberOfPoints=\"18\" NumberOfCells=\"4\">"));
            let a = read_arrays(&text);
            assert_eq!(a["TimeValue"], vec![0.25]);
            assert_eq!(a["types"], vec![VTK_HEXAHEDRON as f64; 4]);
            assert_eq!(a["offsets"], vec![8., 16., 24., 32.]);
            assert_eq!(a["connectivity"].len(), 32);
            assert!(!a.contains_key("faces"));
            let pts: Vec<f64> = m.points.iter().flat_map(|q| [q.x, q.y, q.z]).collect();
            assert_eq!(a["Points"], pts);
            assert_eq!(a["p"], p);
            assert_eq!(&a["U"][3..6], &[1.0, 1.0, -2.0]);
            assert_eq!(&a["R"][..6], &[1., 4., 0., 2., 5., 3.]);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn polyhedra_arrays() {
        let m = hex_block([2, 1, 1], 1.0, |p| p);
        let dir = tmp_dir("poly");
        let path = dir.join("poly.vtu");
        let opts = VtuOptions {
            polyhedra_only: true,
            ..Default::default()
        };
        write_vtu_with(&path, &m, &[], &opts).unwrap();
        let a = read_arrays(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(a["types"], vec![VTK_POLYHEDRON as f64; 2]);
        assert_eq!(a["faceoffsets"], vec![31.0, 62.0]);
        assert_eq!(a["faces"][0], 6.0);
        assert_eq!(a["faces"][1], 4.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn patch_file() {
        let m = hex_block([2, 1, 1], 1.0, |p| p);
        let dir = tmp_dir("patch");
        let path = dir.join("walls.vtu");
        let n = m.patches[0].size;
        assert_eq!(n, 10);
        let q: Vec<f64> = (0..n).map(|i| i as f64).collect();
        write_patch_vtu(&path, &m, 0, &[("q", CellData::Scalar(&q))]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("NumberOfPoints=\"12\" NumberOfCells=\"10\""));
        let a = read_arrays(&text);
        assert_eq!(a["types"], vec![VTK_QUAD as f64; 10]);
        assert_eq!(a["q"], q);
        // The local points are the used mesh points in order (all 12 here).
        let pts: Vec<f64> = m.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        assert_eq!(a["Points"], pts);
        assert_eq!(
            a["connectivity"][..4],
            m.face(m.patches[0].start)
                .iter()
                .map(|&p| p as f64)
                .collect::<Vec<_>>()[..]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn patch_subset_of_points_and_polygons() {
        // A pentagonal prism: its patch is the cap and the sides; split into two patches.
        let mut pts = Vec::new();
        for z in [0.0, 1.0] {
            for i in 0..5 {
                let a = i as f64 * std::f64::consts::TAU / 5.0;
                pts.push(Vec3::new(a.cos(), a.sin(), z));
            }
        }
        let mut faces = vec![vec![5, 6, 7, 8, 9], vec![0, 4, 3, 2, 1]];
        for i in 0..5u32 {
            let j = (i + 1) % 5;
            faces.push(vec![i, j, j + 5, i + 5]);
        }
        let mut m = mesh_from_cells(pts, &[faces]);
        // Move the cap [0 4 3 2 1] to the front and make it a patch of its own.
        let cap_face = (0..7)
            .find(|&f| m.face(f).len() == 5 && m.face(f)[1] == 4)
            .unwrap();
        let mut order: Vec<usize> = (0..7).collect();
        order.retain(|&f| f != cap_face);
        order.insert(0, cap_face);
        let mut fp = Vec::new();
        let mut fo = vec![0];
        for &f in &order {
            fp.extend_from_slice(m.face(f));
            fo.push(fp.len());
        }
        m.face_points = fp;
        m.face_offsets = fo;
        m.patches[0].start = 1;
        m.patches[0].size = 6;
        let mut cap = m.patches[0].clone();
        cap.name = "cap".into();
        cap.start = 0;
        cap.size = 1;
        m.patches.insert(0, cap);
        let dir = tmp_dir("patch2");
        let path = dir.join("cap.vtu");
        write_patch_vtu(&path, &m, 0, &[]).unwrap();
        let a = read_arrays(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(a["types"], vec![VTK_POLYGON as f64]);
        assert_eq!(a["connectivity"], vec![0., 4., 3., 2., 1.]);
        assert_eq!(a["Points"].len(), 15);
        let err = write_patch_vtu(&path, &m, 2, &[]).unwrap_err();
        assert!(matches!(
            err,
            VtkError::PatchIndex {
                index: 2,
                n_patches: 2,
                ..
            }
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn errors_name_the_file() {
        let m = hex_block([1, 1, 1], 1.0, |p| p);
        let p = [1.0, 2.0];
        let err = write_vtu(
            Path::new("/tmp/x/never.vtu"),
            &m,
            &[("p", CellData::Scalar(&p))],
        )
        .unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("never.vtu") && msg.contains("'p'") && msg.contains("expected 1"),
            "{msg}"
        );
        let err = write_vtu(Path::new("/proc/definitely/not/here.vtu"), &m, &[]).unwrap_err();
        assert!(matches!(err, VtkError::Io { .. }));
        assert!(
            err.to_string().contains("/proc/definitely/not/here.vtu"),
            "{err}"
        );
    }

    #[test]
    fn empty_mesh_and_empty_patch() {
        let mut m = PolyMesh::default();
        m.patches
            .push(super::super::cells::tests::hex_block([1, 1, 1], 1.0, |p| p).patches[0].clone());
        m.patches[0].start = 0;
        m.patches[0].size = 0;
        let dir = tmp_dir("empty");
        for enc in [Encoding::Ascii, Encoding::Binary, Encoding::Zlib] {
            let opts = VtuOptions {
                encoding: enc,
                ..Default::default()
            };
            let path = dir.join(format!("empty_{enc:?}.vtu"));
            write_vtu_with(&path, &m, &[], &opts).unwrap();
            let a = read_arrays(&std::fs::read_to_string(&path).unwrap());
            assert!(a["types"].is_empty() && a["Points"].is_empty());
            let path = dir.join(format!("empty_patch_{enc:?}.vtu"));
            write_patch_vtu_with(&path, &m, 0, &[], &opts).unwrap();
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn names_are_escaped() {
        let m = hex_block([1, 1, 1], 1.0, |p| p);
        let dir = tmp_dir("esc");
        let path = dir.join("e.vtu");
        let p = [1.0];
        write_vtu(&path, &m, &[("a<b>\"c\"", CellData::Scalar(&p))]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("Name=\"a&lt;b&gt;&quot;c&quot;\""));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Interior points of an `n` block of spacing `h` moved by up to `0.1 h` (deterministic),
    /// then `affine`.
    fn jitter(n: [usize; 3], h: f64) -> impl Fn(Vec3) -> Vec3 {
        move |p: Vec3| {
            let l = p / h;
            let idx = [
                l.x.round() as usize,
                l.y.round() as usize,
                l.z.round() as usize,
            ];
            let interior = (0..3).all(|d| idx[d] > 0 && idx[d] < n[d]);
            let mut q = p;
            if interior {
                let mut seed =
                    (idx[0] * 73_856_093) ^ (idx[1] * 19_349_663) ^ (idx[2] * 83_492_791);
                for d in 0..3 {
                    seed = seed
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    let u = ((seed >> 33) % 10_000) as f64 / 10_000.0 - 0.5;
                    q[d] += 0.2 * h * u;
                }
            }
            affine(q)
        }
    }

    /// Writes the sample files that `converters/tests/check_vtu.py --manifest` checks with
    /// independent readers: `GRANFOAM_VTK_SAMPLES=dir cargo test write_validation_samples
    /// -- --ignored`.
    #[test]
    #[ignore = "writes sample files for converters/tests/check_vtu.py"]
    fn write_validation_samples() {
        let dir = PathBuf::from(
            std::env::var("GRANFOAM_VTK_SAMPLES").unwrap_or_else(|_| "target/vtk_samples".into()),
        );
        std::fs::create_dir_all(&dir).unwrap();
        let mut manifest = Vec::new();
        let mut pvd = Vec::new();
        let mut volume_sample = |name: &str,
                                 m: &PolyMesh,
                                 opts: VtuOptions,
                                 types: &str,
                                 tol: f64| {
            let n = m.n_cells;
            let p: Vec<f64> = (0..n).map(|c| c as f64).collect();
            let u: Vec<Vec3> = (0..n).map(|c| Vec3::new(c as f64, 0.5, -1.0)).collect();
            let r: Vec<[f64; 6]> = (0..n).map(|c| [c as f64, 1., 2., 3., 4., 5.]).collect();
            let data = [
                ("p", CellData::Scalar(&p)),
                ("U", CellData::Vector(&u)),
                ("R", CellData::SymmTensor(&r)),
            ];
            write_vtu_with(&dir.join(name), m, &data, &opts).unwrap();
            let vol: f64 = (0..n).map(|c| polymesh_cell_volume(m, c)).sum();
            let min = (0..n)
                .map(|c| polymesh_cell_volume(m, c))
                .fold(f64::INFINITY, f64::min);
            manifest.push(format!(
                "{{\"file\": \"{name}\", \"kind\": \"volume\", \"n_cells\": {n}, \"n_points\": {}, \"cell_types\": {{{types}}}, \"total_volume\": {vol:e}, \"min_cell_volume\": {min:e}, \"rel_tol\": {tol:e}}}",
                m.n_points()
            ));
            pvd.push(PvdEntry::new(manifest.len() as f64, name));
        };
        let bin = VtuOptions::default();
        let zlib = VtuOptions {
            encoding: Encoding::Zlib,
            time: Some(1.5),
            ..Default::default()
        };
        let ascii = VtuOptions {
            encoding: Encoding::Ascii,
            ..Default::default()
        };
        let n = [6, 5, 4];
        let h = 0.25;
        let hexes = split_block(n, h, Split::Hex, jitter(n, h));
        volume_sample(
            "hex_binary.vtu",
            &hexes,
            bin.clone(),
            "\"hexahedron\": 120",
            1e-2,
        );
        volume_sample(
            "hex_zlib.vtu",
            &hexes,
            zlib.clone(),
            "\"hexahedron\": 120",
            1e-2,
        );
        volume_sample(
            "hex_ascii.vtu",
            &hexes,
            ascii.clone(),
            "\"hexahedron\": 120",
            1e-2,
        );
        let n = [3, 3, 3];
        let tets = split_block(n, h, Split::Tet, jitter(n, h));
        volume_sample("tet.vtu", &tets, bin.clone(), "\"tetra\": 162", 1e-9);
        let n = [4, 3, 2];
        let wedges = split_block(n, h, Split::Wedge, jitter(n, h));
        volume_sample("wedge.vtu", &wedges, zlib.clone(), "\"wedge\": 48", 1e-2);
        let n = [3, 3, 2];
        let pyramids = split_block(n, h, Split::Pyramid, jitter(n, h));
        volume_sample(
            "pyramid.vtu",
            &pyramids,
            bin.clone(),
            "\"pyramid\": 108",
            1e-2,
        );
        let mixed = mixed_mesh();
        let mixed_types = "\"wedge\": 2, \"pyramid\": 6, \"polyhedron\": 1";
        volume_sample("mixed.vtu", &mixed, bin.clone(), mixed_types, 1e-9);
        volume_sample("mixed_ascii.vtu", &mixed, ascii, mixed_types, 1e-9);
        let poly_only = VtuOptions {
            polyhedra_only: true,
            ..zlib.clone()
        };
        volume_sample(
            "mixed_polyhedra.vtu",
            &mixed,
            poly_only.clone(),
            "\"polyhedron\": 9",
            1e-9,
        );
        // VTK's polyhedron volume is exact only for convex cells: no jitter here.
        let sheared = split_block([6, 5, 4], h, Split::Hex, affine);
        volume_sample(
            "hex_polyhedra.vtu",
            &sheared,
            poly_only,
            "\"polyhedron\": 120",
            1e-9,
        );
        let comb = honeycomb(4, 3);
        volume_sample(
            "honeycomb.vtu",
            &comb,
            bin.clone(),
            "\"polyhedron\": 48",
            1e-9,
        );
        // A patch: the boundary of the hexahedron block, face data.
        let patch = &hexes.patches[0];
        let area: f64 = patch
            .range()
            .map(|f| {
                let q: Vec<Vec3> = hexes
                    .face(f)
                    .iter()
                    .map(|&p| hexes.points[p as usize])
                    .collect();
                let mut a = Vec3::zeros();
                for k in 0..q.len() {
                    a += q[k].cross(&q[(k + 1) % q.len()]);
                }
                a.norm() / 2.0
            })
            .sum();
        let fd: Vec<f64> = patch.range().map(|f| f as f64).collect();
        let fv: Vec<Vec3> = patch
            .range()
            .map(|f| Vec3::new(f as f64, 0.0, 1.0))
            .collect();
        let data = [
            ("faceId", CellData::Scalar(&fd)),
            ("n", CellData::Vector(&fv)),
        ];
        write_patch_vtu_with(&dir.join("walls.vtu"), &hexes, 0, &data, &zlib).unwrap();
        manifest.push(format!(
            "{{\"file\": \"walls.vtu\", \"kind\": \"surface\", \"n_cells\": {}, \"cell_types\": {{\"quad\": {}}}, \"total_area\": {area:e}, \"rel_tol\": 1e-9}}",
            patch.size, patch.size
        ));
        pvd.push(
            PvdEntry::new(0.0, "walls.vtu")
                .with_part(1)
                .with_name("walls"),
        );
        write_pvd(&dir.join("samples.pvd"), &pvd).unwrap();
        let text = format!(
            "{{\"pvd\": \"samples.pvd\", \"samples\": [\n  {}\n]}}\n",
            manifest.join(",\n  ")
        );
        std::fs::write(dir.join("manifest.json"), text).unwrap();
    }
}
