//! Cell-centred (volume) fields with their boundary fields, read from and written to
//! OpenFOAM's `volScalarField` / `volVectorField` / `volSymmTensorField` files.
//!
//! Boundary entries are kept whole: every keyword of a patch entry round-trips verbatim, so
//! a boundary condition granfoam does not know is written back as it was read. Patch entries
//! are resolved as OpenFOAM resolves them: the exact patch name, then its groups (`inGroups`
//! and the patch type), then regular-expression keys (last first).

use crate::io::foam::{Dict, EntryValue, FoamError, FoamFile, Format, Header, Item, List};
use crate::mesh::{PolyMesh, Vec3};

/// A value type of a field.
pub trait FieldValue: Copy + Clone + PartialEq + std::fmt::Debug + Default + Send + Sync {
    /// Components.
    const N: usize;
    /// OpenFOAM's name (`scalar`, `vector`, `symmTensor`).
    const NAME: &'static str;
    /// From components.
    fn from_components(c: &[f64]) -> Self;
    /// To components.
    fn components(&self, out: &mut Vec<f64>);
    /// Component `k`.
    fn cmpt(&self, k: usize) -> f64;
    /// Set component `k`.
    fn set_cmpt(&mut self, k: usize, x: f64);
    /// Component-wise product.
    fn cmpt_mul(&self, o: &Self) -> Self {
        let mut r = *self;
        for k in 0..Self::N {
            r.set_cmpt(k, self.cmpt(k) * o.cmpt(k));
        }
        r
    }
    /// Scaled by `s`.
    fn scale(&self, s: f64) -> Self {
        let mut r = *self;
        for k in 0..Self::N {
            r.set_cmpt(k, self.cmpt(k) * s);
        }
        r
    }
    /// Sum.
    fn add(&self, o: &Self) -> Self {
        let mut r = *self;
        for k in 0..Self::N {
            r.set_cmpt(k, self.cmpt(k) + o.cmpt(k));
        }
        r
    }
    /// Average of the components.
    fn cmpt_av(&self) -> f64 {
        (0..Self::N).map(|k| self.cmpt(k)).sum::<f64>() / Self::N as f64
    }
}

impl FieldValue for f64 {
    const N: usize = 1;
    const NAME: &'static str = "scalar";
    fn from_components(c: &[f64]) -> Self {
        c[0]
    }
    fn components(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
    fn cmpt(&self, _: usize) -> f64 {
        *self
    }
    fn set_cmpt(&mut self, _: usize, x: f64) {
        *self = x;
    }
}

impl FieldValue for Vec3 {
    const N: usize = 3;
    const NAME: &'static str = "vector";
    fn from_components(c: &[f64]) -> Self {
        Vec3::new(c[0], c[1], c[2])
    }
    fn components(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.x, self.y, self.z]);
    }
    fn cmpt(&self, k: usize) -> f64 {
        self[k]
    }
    fn set_cmpt(&mut self, k: usize, x: f64) {
        self[k] = x;
    }
}

/// A symmetric tensor, components (xx xy xz yy yz zz) as OpenFOAM orders them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SymmTensor(pub [f64; 6]);

impl FieldValue for SymmTensor {
    const N: usize = 6;
    const NAME: &'static str = "symmTensor";
    fn from_components(c: &[f64]) -> Self {
        SymmTensor([c[0], c[1], c[2], c[3], c[4], c[5]])
    }
    fn components(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.0);
    }
    fn cmpt(&self, k: usize) -> f64 {
        self.0[k]
    }
    fn set_cmpt(&mut self, k: usize, x: f64) {
        self.0[k] = x;
    }
}

/// One patch's boundary condition.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchField<T: FieldValue> {
    /// Patch name (as in the mesh).
    pub patch: String,
    /// `type`.
    pub bc_type: String,
    /// All other keywords of the entry, verbatim (`value` excluded).
    pub dict: Dict,
    /// `value`, expanded to the patch size, when present.
    pub value: Option<Vec<T>>,
}

/// A volume field.
#[derive(Debug, Clone, PartialEq)]
pub struct VolField<T: FieldValue> {
    /// Field name (`object`).
    pub name: String,
    /// `dimensions` item (kept verbatim).
    pub dimensions: Item,
    /// Cell values.
    pub internal: Vec<T>,
    /// Boundary conditions, one per mesh patch, in mesh order.
    pub boundary: Vec<PatchField<T>>,
    /// Other top-level entries (e.g. `referenceLevel`), verbatim.
    pub extra: Dict,
}

/// Patch types whose boundary condition is fixed by the patch (OpenFOAM's constraint types).
pub const CONSTRAINT_TYPES: &[&str] = &[
    "empty",
    "symmetry",
    "symmetryPlane",
    "wedge",
    "cyclic",
    "cyclicAMI",
    "cyclicACMI",
    "cyclicSlip",
    "processor",
    "processorCyclic",
    "nonuniformTransformCyclic",
];

/// The OpenFOAM class name of a volume field of `T`.
pub fn vol_class<T: FieldValue>() -> String {
    format!("vol{}{}Field", T::NAME[..1].to_uppercase(), &T::NAME[1..])
}

fn err(loc: String, msg: String) -> FoamError {
    FoamError::content(loc, msg)
}

/// Parse `uniform v` / `nonuniform List<T> N(...)` into `n` values.
pub fn parse_field_values<T: FieldValue>(
    items: &[Item],
    n: usize,
    loc: &str,
    what: &str,
) -> Result<Vec<T>, FoamError> {
    let kind = items.first().and_then(|i| i.as_word()).unwrap_or("");
    let tuple = |i: &Item| -> Option<T> {
        if T::N == 1 {
            return i.as_f64().map(|x| T::from_components(&[x]));
        }
        let l = i.as_list()?;
        let c: Vec<f64> = match l {
            List::Labels(v) => v.iter().map(|&x| x as f64).collect(),
            List::Scalars(v) => v.clone(),
            List::Items(v) => v.iter().map(|x| x.as_f64()).collect::<Option<Vec<_>>>()?,
            _ => return None,
        };
        (c.len() == T::N).then(|| T::from_components(&c))
    };
    match kind {
        "uniform" => {
            let v = items.get(1).and_then(tuple).ok_or_else(|| {
                err(
                    loc.into(),
                    format!(
                        "{what}: 'uniform' must be followed by one {} value",
                        T::NAME
                    ),
                )
            })?;
            Ok(vec![v; n])
        }
        "nonuniform" => {
            let l = items.iter().skip(1).find_map(|i| match i {
                Item::List(l) | Item::Paren(l) => Some(l),
                _ => None,
            });
            let l = l.ok_or_else(|| {
                err(
                    loc.into(),
                    format!(
                        "{what}: 'nonuniform' must be followed by List<{}> N(...)",
                        T::NAME
                    ),
                )
            })?;
            let bad = || {
                err(
                    loc.into(),
                    format!("{what}: expected a list of {} values", T::NAME),
                )
            };
            let vals: Vec<T> = match l {
                List::Scalars(v) if T::N == 1 => {
                    v.iter().map(|&x| T::from_components(&[x])).collect()
                }
                List::Labels(v) if T::N == 1 => {
                    v.iter().map(|&x| T::from_components(&[x as f64])).collect()
                }
                List::Tuples { width, data } if *width == T::N => {
                    data.chunks_exact(T::N).map(T::from_components).collect()
                }
                List::Tuples { width, .. } => {
                    return Err(err(
                        loc.into(),
                        format!(
                            "{what}: values have {width} components, a {} has {}",
                            T::NAME,
                            T::N
                        ),
                    ))
                }
                // check N of N{v} before expanding it: a damaged file may claim anything
                List::Uniform { len, .. } if *len != n => {
                    return Err(err(
                        loc.into(),
                        format!("{what}: {len} values, but {n} expected"),
                    ))
                }
                List::Uniform { len, value } => vec![tuple(value).ok_or_else(bad)?; *len],
                List::Items(v) => v
                    .iter()
                    .map(|i| tuple(i).ok_or_else(bad))
                    .collect::<Result<_, _>>()?,
                _ => return Err(bad()),
            };
            if vals.len() != n {
                return Err(err(
                    loc.into(),
                    format!("{what}: {} values, but {n} expected", vals.len()),
                ));
            }
            Ok(vals)
        }
        _ => {
            // OpenFOAM also accepts a bare value for uniform (old format)
            if let Some(v) = items.first().and_then(tuple) {
                return Ok(vec![v; n]);
            }
            Err(err(
                loc.into(),
                format!("{what}: expected 'uniform' or 'nonuniform'"),
            ))
        }
    }
}

/// Write values as `uniform v` when all equal (OpenFOAM's habit), else `nonuniform List<T>`.
pub fn field_items<T: FieldValue>(vals: &[T]) -> Vec<Item> {
    let one = |v: &T| -> Item {
        let mut c = vec![];
        v.components(&mut c);
        if T::N == 1 {
            Item::Scalar(c[0])
        } else {
            Item::Paren(List::Scalars(c))
        }
    };
    if !vals.is_empty() && vals.iter().all(|v| v == &vals[0]) {
        return vec![Item::Word("uniform".into()), one(&vals[0])];
    }
    let mut data = Vec::with_capacity(vals.len() * T::N);
    for v in vals {
        v.components(&mut data);
    }
    let list = if T::N == 1 {
        List::Scalars(data)
    } else {
        List::Tuples { width: T::N, data }
    };
    vec![
        Item::Word("nonuniform".into()),
        Item::Word(format!("List<{}>", T::NAME)),
        Item::List(list),
    ]
}

/// Find the boundaryField entry for a patch (exact, groups, patterns).
pub fn resolve_patch_entry<'a>(bf: &'a Dict, name: &str, groups: &[String]) -> Option<&'a Dict> {
    let as_dict = |e: &'a crate::io::foam::Entry| match &e.value {
        EntryValue::Dict(d) => Some(d),
        _ => None,
    };
    if let Some(e) = bf.get_exact(name) {
        return as_dict(e);
    }
    for g in groups {
        if let Some(e) = bf.get_exact(g) {
            return as_dict(e);
        }
    }
    for e in bf.entries.iter().rev() {
        if e.pattern && crate::io::foam::pattern::matches(&e.key, name) {
            return as_dict(e);
        }
    }
    None
}

impl<T: FieldValue> VolField<T> {
    /// A uniform field with boundary condition `bc` on every patch (constraint patches get
    /// their constraint type).
    pub fn uniform(name: &str, mesh: &PolyMesh, v: T, bc: &str) -> Self {
        VolField {
            name: name.into(),
            dimensions: Item::Sqr(vec![Item::Label(0); 7]),
            internal: vec![v; mesh.n_cells],
            boundary: mesh
                .patches
                .iter()
                .map(|p| {
                    let constraint = CONSTRAINT_TYPES.contains(&p.patch_type.as_str());
                    PatchField {
                        patch: p.name.clone(),
                        bc_type: if constraint {
                            p.patch_type.clone()
                        } else {
                            bc.into()
                        },
                        dict: Dict::new(),
                        value: if constraint {
                            None
                        } else {
                            Some(vec![v; p.size])
                        },
                    }
                })
                .collect(),
            extra: Dict::new(),
        }
    }

    /// Build from a parsed file for `mesh`.
    pub fn from_file(f: &FoamFile, mesh: &PolyMesh) -> Result<Self, FoamError> {
        let file = f.path.display().to_string();
        let expected = vol_class::<T>();
        if f.header.class != expected {
            return Err(err(
                file,
                format!(
                    "field class is '{}', but a {expected} was expected",
                    f.header.class
                ),
            ));
        }
        let d = &f.dict;
        let dimensions = d
            .stream("dimensions")
            .and_then(|s| s.first().cloned())
            .ok_or_else(|| {
                err(
                    d.location("dimensions"),
                    "missing 'dimensions [...]'".into(),
                )
            })?;
        let internal_items = d
            .stream("internalField")
            .ok_or_else(|| err(file.clone(), "missing 'internalField'".into()))?;
        let internal = parse_field_values::<T>(
            internal_items,
            mesh.n_cells,
            &d.location("internalField"),
            "internalField",
        )?;
        let bf = d.req_dict("boundaryField")?;
        let mut boundary = vec![];
        for p in &mesh.patches {
            let mut groups = p.groups();
            groups.push(p.patch_type.clone());
            let e = resolve_patch_entry(bf, &p.name, &groups).ok_or_else(|| {
                err(
                    bf.location(""),
                    format!(
                        "boundaryField has no entry for patch '{}' (type {})",
                        p.name, p.patch_type
                    ),
                )
            })?;
            let loc = if e.line > 0 {
                format!("{file}:{}", e.line)
            } else {
                file.clone()
            };
            let bc_type = e
                .word("type")
                .ok_or_else(|| err(loc.clone(), format!("patch '{}': missing 'type'", p.name)))?;
            let value = match e.stream("value") {
                Some(items) => Some(parse_field_values::<T>(
                    items,
                    p.size,
                    &e.location("value"),
                    &format!("patch '{}' value", p.name),
                )?),
                None => None,
            };
            let mut dict = e.clone();
            dict.remove("type");
            dict.remove("value");
            dict.file = None;
            boundary.push(PatchField {
                patch: p.name.clone(),
                bc_type,
                dict,
                value,
            });
        }
        let mut extra = d.clone();
        for k in ["dimensions", "internalField", "boundaryField"] {
            extra.remove(k);
        }
        extra.file = None;
        Ok(VolField {
            name: if f.header.object.is_empty() {
                f.path
                    .file_name()
                    .map(|s| s.to_string_lossy().trim_end_matches(".gz").to_string())
                    .unwrap_or_default()
            } else {
                f.header.object.clone()
            },
            dimensions,
            internal,
            boundary,
            extra,
        })
    }

    /// The file's dictionary.
    pub fn to_dict(&self) -> Dict {
        let mut d = Dict::new();
        d.set_stream("dimensions", vec![self.dimensions.clone()]);
        d.set_stream("internalField", field_items(&self.internal));
        for e in &self.extra.entries {
            d.entries.push(e.clone());
        }
        let mut bf = Dict::new();
        for pf in &self.boundary {
            let mut pd = Dict::new();
            pd.set_stream("type", vec![Item::Word(pf.bc_type.clone())]);
            for e in &pf.dict.entries {
                pd.entries.push(e.clone());
            }
            if let Some(v) = &pf.value {
                pd.set_stream("value", field_items(v));
            }
            bf.set(&pf.patch, EntryValue::Dict(pd));
        }
        d.set("boundaryField", EntryValue::Dict(bf));
        d
    }

    /// Header for writing at time `time_name`.
    pub fn header(&self, format: Format, time_name: &str) -> Header {
        Header {
            format,
            class: vol_class::<T>(),
            object: self.name.clone(),
            location: Some(time_name.into()),
            note: None,
        }
    }
}
