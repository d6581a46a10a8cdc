//! `.pvd` collection files: a list of data files, each with its time and part number.
//!
//! ParaView opens a `.pvd` as one time-dependent dataset; entries sharing a time with
//! different `part` numbers are the blocks of that time (internal mesh, patches).

use super::{write_atomic, xml_escape, VtkError};
use std::io::Write;
use std::path::Path;

/// One data file of a collection.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// Simulation time (`timestep` attribute).
    pub time: f64,
    /// Part number within the time (`part` attribute): 0 for the internal mesh, 1.. for
    /// patches, by convention of the caller.
    pub part: u32,
    /// The file, relative to the directory of the `.pvd` (written with `/` as given).
    pub file: String,
    /// Optional block name (`name` attribute; readers that do not know it ignore it).
    pub name: Option<String>,
}

impl PvdEntry {
    /// Entry for `file` at `time`, part 0, unnamed.
    pub fn new(time: f64, file: impl Into<String>) -> Self {
        Self {
            time,
            part: 0,
            file: file.into(),
            name: None,
        }
    }
    /// The same entry with part number `part`.
    pub fn with_part(mut self, part: u32) -> Self {
        self.part = part;
        self
    }
    /// The same entry with block name `name`.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }
}

impl<S: Into<String>> From<(f64, S)> for PvdEntry {
    fn from((time, file): (f64, S)) -> Self {
        PvdEntry::new(time, file)
    }
}

fn format_time(t: f64) -> String {
    if t.is_finite() {
        ryu::Buffer::new().format_finite(t).to_string()
    } else {
        t.to_string()
    }
}

/// Write the collection `entries` (in the order given) to `path`, atomically.
pub fn write_pvd(path: &Path, entries: &[PvdEntry]) -> Result<(), VtkError> {
    write_atomic(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <Collection>")?;
        for e in entries {
            write!(
                w,
                "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\"",
                format_time(e.time),
                e.part
            )?;
            if let Some(name) = &e.name {
                write!(w, " name=\"{}\"", xml_escape(name))?;
            }
            writeln!(w, " file=\"{}\"/>", xml_escape(&e.file))?;
        }
        writeln!(w, "  </Collection>")?;
        writeln!(w, "</VTKFile>")
    })
}

fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// Read the entries of a `.pvd` collection (as written by [`write_pvd`], or any with
/// `<DataSet timestep=... part=... file=.../>` elements), e.g. to append to it on a restart.
/// A missing `part` is 0, a missing `timestep` is an error.
pub fn read_pvd(path: &Path) -> Result<Vec<PvdEntry>, VtkError> {
    let text = std::fs::read_to_string(path).map_err(|source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |msg: String| VtkError::InvalidFile {
        path: path.to_path_buf(),
        msg,
    };
    if !text.contains("type=\"Collection\"") {
        return Err(bad(
            "not a VTK collection (type=\"Collection\" missing)".into()
        ));
    }
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find("<DataSet") {
        rest = &rest[i + "<DataSet".len()..];
        let end = rest
            .find('>')
            .ok_or_else(|| bad("unterminated <DataSet".into()))?;
        let tag = &rest[..end];
        rest = &rest[end..];
        let attr = |k: &str| -> Option<String> {
            let mut t = tag;
            while let Some(s) = t.find(k) {
                let before_ok = s == 0 || tag_char_is_space(&t[..s]);
                let after = t[s + k.len()..].trim_start();
                if before_ok && after.starts_with('=') {
                    let v = after[1..].trim_start();
                    let q = v.chars().next()?;
                    if q != '"' && q != '\'' {
                        return None;
                    }
                    let v = &v[1..];
                    return Some(xml_unescape(&v[..v.find(q)?]));
                }
                t = &t[s + k.len()..];
            }
            None
        };
        let time = attr("timestep").ok_or_else(|| bad("<DataSet> without timestep".into()))?;
        let time: f64 = time
            .trim()
            .parse()
            .map_err(|_| bad(format!("timestep \"{time}\" is not a number")))?;
        let part = match attr("part") {
            Some(p) => p
                .trim()
                .parse()
                .map_err(|_| bad(format!("part \"{p}\" is not a number")))?,
            None => 0,
        };
        let file = attr("file").ok_or_else(|| bad("<DataSet> without file".into()))?;
        out.push(PvdEntry {
            time,
            part,
            file,
            name: attr("name"),
        });
    }
    Ok(out)
}

fn tag_char_is_space(before: &str) -> bool {
    before.ends_with(|c: char| c.is_ascii_whitespace())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_and_read_back() {
        let dir = std::env::temp_dir().join(format!("granfoam_pvd_{}", std::process::id()));
        let path = dir.join("case.pvd");
        let entries = vec![
            PvdEntry::new(0.0, "0/internal.vtu").with_name("internalMesh"),
            PvdEntry::new(0.0, "0/walls.vtu")
                .with_part(1)
                .with_name("walls"),
            PvdEntry::new(0.1, "0.1/internal.vtu"),
            PvdEntry::new(0.1, "0.1/a&b.vtu").with_part(1),
            (1e-7, "x.vtu").into(),
        ];
        write_pvd(&path, &entries).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(
            "<DataSet timestep=\"0.1\" group=\"\" part=\"1\" file=\"0.1/a&amp;b.vtu\"/>"
        ));
        assert!(text.contains("<DataSet timestep=\"1e-7\""));
        assert!(text.contains("name=\"walls\""));
        assert_eq!(read_pvd(&path).unwrap(), entries);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn read_errors() {
        let dir = std::env::temp_dir().join(format!("granfoam_pvd_err_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.pvd");
        std::fs::write(&path, "<VTKFile type=\"Collection\"><DataSet file=\"a\"/>").unwrap();
        let e = read_pvd(&path).unwrap_err();
        assert!(
            e.to_string().contains("bad.pvd") && e.to_string().contains("timestep"),
            "{e}"
        );
        assert!(matches!(
            read_pvd(&dir.join("none.pvd")),
            Err(VtkError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
