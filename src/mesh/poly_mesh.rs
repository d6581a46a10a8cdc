//! polyMesh topology stored as flat arrays, OpenFOAM's conventions:
//!
//! * faces are point lists stored compactly (`face_offsets` has `n_faces + 1` entries,
//!   face `f` is `face_points[face_offsets[f]..face_offsets[f + 1]]`);
//! * internal faces come first, each with `owner < neighbour`, the face normal (right-hand
//!   rule over its points) pointing from owner to neighbour;
//! * boundary faces follow, grouped into patches as contiguous ranges `start..start + size`;
//!   their normal points out of the domain.

use crate::io::foam::Dict;
use nalgebra::Vector3;

/// Label type used for mesh addressing (OpenFOAM's default 32-bit label).
pub type Label = u32;
/// Three-component vector.
pub type Vec3 = Vector3<f64>;

/// One boundary patch: a contiguous range of boundary faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Patch {
    /// Patch name.
    pub name: String,
    /// Patch type (`patch`, `wall`, `empty`, `symmetryPlane`, `cyclicAMI`, ...).
    pub patch_type: String,
    /// First face of the patch.
    pub start: usize,
    /// Number of faces.
    pub size: usize,
    /// Every other entry of the patch dictionary (`inGroups`, `neighbourPatch`, `transform`,
    /// `physicalType`, ...), kept verbatim so that a round trip loses nothing.
    /// `type`, `nFaces` and `startFace` are not stored here.
    pub extra: Dict,
}

impl Patch {
    /// The groups this patch belongs to (`inGroups`), plus its type as OpenFOAM does for
    /// constraint types.
    pub fn groups(&self) -> Vec<String> {
        self.extra.word_list("inGroups").unwrap_or_default()
    }
    /// Face range of the patch.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.size
    }
}

/// A zone: a named set of cells, faces or points.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Zone name.
    pub name: String,
    /// Member labels.
    pub labels: Vec<Label>,
    /// For face zones: the flip map (one per face); empty otherwise.
    pub flip_map: Vec<bool>,
    /// Every other entry of the zone dictionary, kept verbatim.
    pub extra: Dict,
}

/// An unstructured polyhedral mesh in OpenFOAM's polyMesh form.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PolyMesh {
    /// Point coordinates.
    pub points: Vec<Vec3>,
    /// Offsets into `face_points`, `n_faces + 1` entries.
    pub face_offsets: Vec<usize>,
    /// Point labels of all faces, concatenated.
    pub face_points: Vec<Label>,
    /// Owner cell of every face.
    pub owner: Vec<Label>,
    /// Neighbour cell of every internal face (length = number of internal faces).
    pub neighbour: Vec<Label>,
    /// Number of cells.
    pub n_cells: usize,
    /// Boundary patches, in file order.
    pub patches: Vec<Patch>,
    /// cellZones.
    pub cell_zones: Vec<Zone>,
    /// faceZones.
    pub face_zones: Vec<Zone>,
    /// pointZones.
    pub point_zones: Vec<Zone>,
}

impl PolyMesh {
    /// Number of faces.
    pub fn n_faces(&self) -> usize {
        self.face_offsets.len().saturating_sub(1)
    }
    /// Number of internal faces.
    pub fn n_internal_faces(&self) -> usize {
        self.neighbour.len()
    }
    /// Number of points.
    pub fn n_points(&self) -> usize {
        self.points.len()
    }
    /// Point labels of face `f`.
    #[inline]
    pub fn face(&self, f: usize) -> &[Label] {
        &self.face_points[self.face_offsets[f]..self.face_offsets[f + 1]]
    }
    /// Index of the patch named `name`.
    pub fn patch_index(&self, name: &str) -> Option<usize> {
        self.patches.iter().position(|p| p.name == name)
    }
    /// Index of the patch that holds boundary face `f`.
    pub fn which_patch(&self, f: usize) -> Option<usize> {
        self.patches.iter().position(|p| p.range().contains(&f))
    }
    /// The cellZone named `name`.
    pub fn cell_zone(&self, name: &str) -> Option<&Zone> {
        self.cell_zones.iter().find(|z| z.name == name)
    }
}
