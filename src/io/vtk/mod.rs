//! VTK XML output for ParaView and other VTK readers.
//!
//! * [`vtu`]: `.vtu` unstructured grids: the whole mesh ([`write_vtu`]), each cell
//!   classified as a VTK hexahedron, wedge, pyramid or tetrahedron where its faces allow a
//!   verified vertex ordering, and written as a VTK polyhedron otherwise; a boundary patch as
//!   polygons ([`write_patch_vtu`]).
//! * [`pvd`]: `.pvd` collections tying the files of many times (and several parts per time:
//!   internal mesh, patches) together ([`write_pvd`]).
//! * [`cells`]: the cell classification itself, reusable on its own.
//!
//! Files are VTK XML version 1.0 with `header_type="UInt64"`, little-endian. Data are
//! inline base64 `binary` by default ([`Encoding::Binary`]), optionally zlib-compressed
//! ([`Encoding::Zlib`], `compressor="vtkZLibDataCompressor"`) or plain text
//! ([`Encoding::Ascii`], for debugging). Points and field data are `Float64`,
//! connectivity and offsets `Int64`, cell types `UInt8`.
//!
//! Every file is written to a temporary name in the target directory and renamed into
//! place, so a reader never sees a half-written file.

pub mod cells;
mod encode;
pub mod pvd;
pub mod vtu;

pub use cells::{vtk_cells, VtkCells};
pub use pvd::{read_pvd, write_pvd, PvdEntry};
pub use vtu::{write_patch_vtu, write_patch_vtu_with, write_vtu, write_vtu_with};

use crate::mesh::poly_mesh::Vec3;
use std::fs::File;
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Errors of the VTK writers. Each names the file being written.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// Creating, writing or renaming the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: io::Error,
    },
    /// A data field does not have one value per cell (or per patch face).
    #[error("{}: field '{name}' has {got} values, expected {expected}", path.display())]
    DataLength {
        /// The file.
        path: PathBuf,
        /// Field name.
        name: String,
        /// Number of values given.
        got: usize,
        /// Number of cells (or faces) of the output.
        expected: usize,
    },
    /// The patch index is not one of the mesh's patches.
    #[error("{}: patch index {index} out of range (the mesh has {n_patches} patches)", path.display())]
    PatchIndex {
        /// The file.
        path: PathBuf,
        /// Requested patch index.
        index: usize,
        /// Number of patches of the mesh.
        n_patches: usize,
    },
    /// The mesh addressing is inconsistent (labels out of range, wrong array lengths).
    #[error("{}: invalid mesh: {msg}", path.display())]
    InvalidMesh {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        msg: String,
    },
    /// A file read back (a `.pvd` collection) is not in the expected form.
    #[error("{}: {msg}", path.display())]
    InvalidFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        msg: String,
    },
}

/// How data arrays are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// `format="ascii"`: human-readable numbers (shortest round-trip form). For debugging:
    /// large and slow.
    Ascii,
    /// `format="binary"`: base64 inline, uncompressed.
    #[default]
    Binary,
    /// `format="binary"` with `compressor="vtkZLibDataCompressor"`: zlib-compressed blocks
    /// of 32 KiB, base64 inline.
    Zlib,
}

/// Options of the `.vtu` writers.
#[derive(Debug, Clone, PartialEq)]
pub struct VtuOptions {
    /// Data encoding (default: uncompressed binary).
    pub encoding: Encoding,
    /// zlib level 0..=9 for [`Encoding::Zlib`] (default 1: on mesh data it compresses
    /// almost as well as 6, several times faster).
    pub zlib_level: u32,
    /// When set, written as the `TimeValue` field-data array that ParaView shows as the
    /// dataset's time.
    pub time: Option<f64>,
    /// Write every cell as a VTK polyhedron (type 42), even those that have a standard
    /// shape. Some readers (meshio) cannot read files mixing polyhedra with other cells.
    pub polyhedra_only: bool,
}

impl Default for VtuOptions {
    fn default() -> Self {
        Self {
            encoding: Encoding::Binary,
            zlib_level: 1,
            time: None,
            polyhedra_only: false,
        }
    }
}

/// Values of one field, one per cell (per face for a patch file).
///
/// Tensors are taken in OpenFOAM's component order and written in VTK's:
/// a symmetric tensor `(xx xy xz yy yz zz)` becomes VTK's `(XX YY ZZ XY YZ XZ)`, a full
/// tensor is written row by row `(xx xy xz yx yy yz zx zy zz)` as OpenFOAM stores it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CellData<'a> {
    /// One number per cell (`Float64`, 1 component).
    Scalar(&'a [f64]),
    /// A vector per cell (`Float64`, 3 components).
    Vector(&'a [Vec3]),
    /// A symmetric tensor per cell, OpenFOAM order `xx xy xz yy yz zz` (`Float64`, 6
    /// components, written in VTK order).
    SymmTensor(&'a [[f64; 6]]),
    /// A full tensor per cell, OpenFOAM order (`Float64`, 9 components).
    Tensor(&'a [[f64; 9]]),
    /// An integer per cell (`Int64`, 1 component): zone, processor or region ids.
    Label(&'a [i64]),
}

impl CellData<'_> {
    /// Number of cells (tuples) the field holds.
    pub fn len(&self) -> usize {
        match self {
            CellData::Scalar(v) => v.len(),
            CellData::Vector(v) => v.len(),
            CellData::SymmTensor(v) => v.len(),
            CellData::Tensor(v) => v.len(),
            CellData::Label(v) => v.len(),
        }
    }
    /// True when the field holds no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of components per tuple in the file.
    pub fn n_components(&self) -> usize {
        match self {
            CellData::Scalar(_) | CellData::Label(_) => 1,
            CellData::Vector(_) => 3,
            CellData::SymmTensor(_) => 6,
            CellData::Tensor(_) => 9,
        }
    }
}

/// `s` with the five XML special characters escaped, for attribute values.
pub(crate) fn xml_escape(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.contains(['&', '<', '>', '"', '\'']) {
        return s.into();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out.into()
}

/// Write `path` atomically: `body` writes into a temporary file beside it (a hidden name
/// in the same directory), which is renamed onto `path` once complete. Missing parent
/// directories are created. On failure the temporary file is removed.
pub(crate) fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), VtkError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let io_err = |source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path.file_name().ok_or_else(|| {
        io_err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).map_err(io_err)?;
    }
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(
        ".tmp{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let tmp = match dir {
        Some(d) => d.join(&tmp_name),
        None => PathBuf::from(&tmp_name),
    };
    let result = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, File::create(&tmp)?);
        body(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn escape() {
        assert_eq!(xml_escape("p_rgh"), "p_rgh");
        assert_eq!(xml_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
    }

    #[test]
    fn atomic_write_replaces_and_cleans_up() {
        let dir = std::env::temp_dir().join(format!("granfoam_vtk_atomic_{}", std::process::id()));
        let path = dir.join("sub").join("a.txt");
        write_atomic(&path, |w| w.write_all(b"one")).unwrap();
        write_atomic(&path, |w| w.write_all(b"two")).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        let err = write_atomic(&path, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("boom"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("a.txt"), "{err}");
        assert!(err.to_string().contains("boom"), "{err}");
        // The old content survives, no temporary is left behind.
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        let n = std::fs::read_dir(path.parent().unwrap()).unwrap().count();
        assert_eq!(n, 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
