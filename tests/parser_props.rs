//! Property tests of the OpenFOAM file layer.
//!
//! * Robustness: random bytes, and real files (the cavity tutorial's dictionaries, a small
//!   polyMesh in ASCII and binary, generated dictionaries) damaged by random truncations, byte
//!   flips and insertions of `( ) { } ; "` digits and other tokens, never make the parser (or
//!   the polyMesh reader and the mesh check after it) panic, and each parse ends quickly.
//! * Round trip: random dictionaries (nested dictionaries, words, strings with quotes and
//!   backslashes, labels, tricky floats such as 1e-300, -0.0, 5e-324 and
//!   1.7976931348623157e308, lists of labels/scalars/vectors/tensors/faces, uniform lists,
//!   `[...]`, verbatim blocks) and list-file bodies, written by the writer in ASCII and in
//!   binary and read back, are the same, floats bit for bit.
//!
//! The round trip draws values in the form the reader produces (its canonical form): a
//! scalar with an integral value below 1e15 is written `1` and reads back as the label 1, and
//! an untyped `(1 2 3)` reads back as a label list, so the generator makes such numbers labels
//! and such lists typed lists. Labels in binary typed lists are 32-bit (the writer's
//! `label=32`).
//!
//! `PROPTEST_CASES=N` scales every property (defaults keep the whole file under ~20 s in a
//! debug build).

use granfoam::io::foam::file::parse_bytes;
use granfoam::io::foam::{
    file_bytes, Dict, Entry, EntryValue, Format, Header, Item, List, ParseOptions,
};
use granfoam::mesh::check::check;
use granfoam::mesh::{read_poly_mesh_dir, write_poly_mesh_dir, Geometry};
use proptest::prelude::*;
use proptest::sample::select;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The longest one parse of a small input may take (debug build, loaded machine).
const QUICK: Duration = Duration::from_secs(3);

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

// ----- samples -----------------------------------------------------------------------------

/// Valid files to damage: (name, bytes).
fn samples() -> &'static Vec<(String, Vec<u8>)> {
    static S: OnceLock<Vec<(String, Vec<u8>)>> = OnceLock::new();
    S.get_or_init(|| {
        let mut v = vec![];
        let sys = root().join("tests/reference/cases/cavity/system");
        for f in ["controlDict", "fvSchemes", "fvSolution", "blockMeshDict"] {
            v.push((format!("cavity/{f}"), std::fs::read(sys.join(f)).unwrap()));
        }
        for (fmt, dir) in [("ascii", valid_mesh_dir()), ("binary", binary_mesh_dir())] {
            for f in ["points", "faces", "owner", "neighbour", "boundary"] {
                v.push((format!("{fmt}/{f}"), std::fs::read(dir.join(f)).unwrap()));
            }
        }
        v
    })
}

fn valid_mesh_dir() -> PathBuf {
    root().join("tests/bad-input/valid/constant/polyMesh")
}

/// The valid two-cell mesh rewritten by granfoam in binary (faceCompactList).
fn binary_mesh_dir() -> PathBuf {
    static D: OnceLock<PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let mesh = read_poly_mesh_dir(&valid_mesh_dir()).unwrap();
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("parser_props/binary/constant/polyMesh");
        write_poly_mesh_dir(&dir, &mesh, Format::Binary, false).unwrap();
        dir
    })
    .clone()
}

/// Parse `bytes` as if read from `name` (in a directory with nothing to `#include`).
fn parse_timed(bytes: &[u8], name: &str) -> Result<(), TestCaseError> {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("parser_props/nowhere")
        .join(name);
    let t = Instant::now();
    let _ = parse_bytes(bytes, &path, &ParseOptions::default());
    let dt = t.elapsed();
    prop_assert!(dt < QUICK, "parsing {} bytes took {dt:?}", bytes.len());
    Ok(())
}

/// A damage to a file.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    Flip(usize, u8),
    Insert(usize, &'static str),
    Delete(usize, usize),
}

const INSERTS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    ";",
    "\"",
    "[",
    "]",
    "0",
    "7",
    "-1",
    "1000000000000",
    "9999999999999999999999",
    "1e999",
    "#include \"x\"",
    "#include \"controlDict\"",
    "$x",
    "${",
    "#{",
    "#}",
    "/*",
    "//",
    "\0",
    "\u{ff}",
    "\n",
    " ",
    "List<scalar> ",
    "List<vector> ",
    "List<label> ",
    "List<face> ",
    "3{",
    "#remove",
    "#calc",
    "#eval{",
    "$:a.b",
    "..",
    "\\",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<prop::sample::Index>().prop_map(|i| Mutation::Truncate(i.index(usize::MAX))),
        3 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        4 => (any::<usize>(), select(INSERTS)).prop_map(|(i, s)| Mutation::Insert(i, s)),
        1 => (any::<usize>(), 1usize..40).prop_map(|(i, n)| Mutation::Delete(i, n)),
    ]
}

fn apply(mut b: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        let n = b.len();
        match *m {
            Mutation::Truncate(i) => b.truncate(if n == 0 { 0 } else { i % (n + 1) }),
            Mutation::Flip(i, x) if n > 0 => b[i % n] = x,
            Mutation::Flip(..) => {}
            Mutation::Insert(i, s) => {
                let at = if n == 0 { 0 } else { i % (n + 1) };
                b.splice(at..at, s.bytes());
            }
            Mutation::Delete(i, k) if n > 0 => {
                let at = i % n;
                b.drain(at..(at + k).min(n));
            }
            Mutation::Delete(..) => {}
        }
    }
    b
}

// ----- random dictionaries in canonical form -------------------------------------------------

fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => "[a-zA-Z_][a-zA-Z0-9_.]{0,8}",
        1 => "[a-z]{1,4}\\([a-z]{1,3},[a-z]{1,3}\\)",
        1 => select(vec!["div(phi,U)", "Gauss", "linear", "uniform", "nonuniform", "List", "a.b", "_"])
            .prop_map(String::from),
    ]
    .prop_filter("reads as a number", |w| {
        !matches!(w.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity")
    })
}

fn text() -> impl Strategy<Value = String> {
    prop::collection::vec(
        select(vec![
            'a', 'Z', '0', ' ', '"', '\\', '\'', ';', '{', '}', '(', ')', '#', '$', '/', '*', '\n',
            '\t', 'é', '€', '\0',
        ]),
        0..12,
    )
    .prop_map(|v| v.into_iter().collect())
}

fn verbatim() -> impl Strategy<Value = String> {
    text().prop_filter("no #}", |s| !s.contains("#}"))
}

/// Floats that a value (not a typed list) keeps as floats: not integral below 1e15,
/// except -0.0.
fn stream_scalar() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => any::<f64>(),
        2 => select(vec![
            1e-300, -0.0, 1.7976931348623157e308, -1.7976931348623157e308, 5e-324, -5e-324,
            2.2250738585072014e-308, 0.1, 1e15, 1e16, -2.5, 123456.789, 1e-5, 2.5e-7,
        ]),
    ]
    .prop_filter("canonical stream scalar", |&x| {
        x.is_finite() && !(x == x.trunc() && x.abs() < 1e15 && !(x == 0.0 && x.is_sign_negative()))
    })
}

/// Any float of a typed list (NaN only in its canonical form: "nan" reads back as that).
fn list_scalar() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => any::<f64>().prop_map(|x| if x.is_nan() { f64::NAN } else { x }),
        1 => select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 0.0, 1.0, 1e-300, 5e-324]),
    ]
}

fn label32() -> impl Strategy<Value = i64> {
    any::<i32>().prop_map(|x| x as i64)
}

fn label_lists(n: std::ops::Range<usize>) -> impl Strategy<Value = List> {
    prop::collection::vec(prop::collection::vec(label32(), 0..5), n).prop_map(|faces| {
        let mut offsets = vec![0];
        let mut data = vec![];
        for f in faces {
            data.extend(f);
            offsets.push(data.len());
        }
        List::LabelLists { offsets, data }
    })
}

fn tuples(width: usize, n: std::ops::Range<usize>) -> impl Strategy<Value = List> {
    prop::collection::vec(prop::collection::vec(list_scalar(), width), n).prop_map(move |t| {
        List::Tuples {
            width,
            data: t.concat(),
        }
    })
}

/// `List<T>` and a list of that type, as (word, list).
fn typed_list() -> impl Strategy<Value = (String, List)> {
    let t = |name: &str, w: usize| {
        let name = name.to_string();
        tuples(w, 0..4).prop_map(move |l| (name.clone(), l))
    };
    prop_oneof![
        prop::collection::vec(label32(), 0..8).prop_map(|v| ("label".into(), List::Labels(v))),
        prop::collection::vec(list_scalar(), 0..8)
            .prop_map(|v| ("scalar".into(), List::Scalars(v))),
        prop::collection::vec(0i64..2, 0..8).prop_map(|v| ("bool".into(), List::Labels(v))),
        t("vector", 3),
        t("symmTensor", 6),
        t("tensor", 9),
        t("sphericalTensor", 1),
        t("vector2D", 2),
        label_lists(0..4).prop_map(|l| ("face".into(), l)),
        prop::collection::vec(word().prop_map(Item::Word), 0..4)
            .prop_map(|v| ("word".into(), List::Items(v))),
        (
            0usize..2_000_000_000_000,
            stream_scalar().prop_filter("not -0.0", |x| *x != 0.0)
        )
            .prop_map(|(len, x)| (
                "scalar".into(),
                List::Uniform {
                    len,
                    value: Box::new(Item::Scalar(x))
                }
            )),
        (0usize..1000, label32()).prop_map(|(len, x)| (
            "label".into(),
            List::Uniform {
                len,
                value: Box::new(Item::Label(x))
            }
        )),
        (0usize..1000, 0i64..2).prop_map(|(len, x)| (
            "bool".into(),
            List::Uniform {
                len,
                value: Box::new(Item::Label(x))
            }
        )),
        (
            0usize..1000,
            prop::collection::vec(stream_scalar().prop_filter("not -0.0", |x| *x != 0.0), 3)
        )
            .prop_map(|(len, v)| (
                "vector".into(),
                List::Uniform {
                    len,
                    value: Box::new(Item::Paren(List::Scalars(v)))
                }
            )),
    ]
    .prop_map(|(t, l)| (format!("List<{t}>"), l))
}

fn leaf() -> impl Strategy<Value = Item> {
    prop_oneof![
        4 => word().prop_map(Item::Word),
        2 => text().prop_map(Item::Str),
        3 => any::<i64>().prop_map(Item::Label),
        3 => stream_scalar().prop_map(Item::Scalar),
        1 => select(vec![':', ',', '=', '+', '*', '/']).prop_map(Item::Punct),
        1 => verbatim().prop_map(Item::Verbatim),
        1 => prop::collection::vec(
            prop_oneof![
                any::<i64>().prop_map(Item::Label),
                stream_scalar().prop_map(Item::Scalar),
                word().prop_map(Item::Word)
            ],
            0..7
        )
        .prop_map(Item::Sqr),
        1 => prop::collection::vec(any::<i64>(), 1..6).prop_map(|v| Item::Paren(List::Labels(v))),
        1 => prop::collection::vec(stream_scalar(), 1..6).prop_map(|v| Item::Paren(List::Scalars(v))),
        1 => (1usize..10).prop_flat_map(|w| tuples(w, 1..4)).prop_map(Item::Paren),
        1 => label_lists(1..4).prop_map(Item::Paren),
        1 => prop::collection::vec(any::<i64>(), 1..6).prop_map(|v| Item::List(List::Labels(v))),
        1 => prop::collection::vec(stream_scalar(), 1..6).prop_map(|v| Item::List(List::Scalars(v))),
        1 => (1usize..10).prop_flat_map(|w| tuples(w, 1..4)).prop_map(Item::List),
        1 => label_lists(1..4).prop_map(Item::List),
        1 => (
            0usize..2_000_000_000_000,
            prop_oneof![
                any::<i64>().prop_map(Item::Label),
                stream_scalar().prop_map(Item::Scalar),
                word().prop_map(Item::Word),
                text().prop_map(Item::Str)
            ]
        )
            .prop_map(|(len, v)| Item::List(List::Uniform { len, value: Box::new(v) })),
    ]
}

/// Make a token sequence read back as written: a label directly before a '(' list or a
/// '{' dictionary would read as a list size, so a word goes between; a stream does not start
/// with a dictionary (that would be `key { ... }`).
fn fix_up(items: Vec<Item>, stream: bool) -> Vec<Item> {
    let mut out: Vec<Item> = Vec::with_capacity(items.len() + 2);
    for i in items {
        let clash = matches!(out.last(), Some(Item::Label(_)))
            && matches!(i, Item::Paren(_) | Item::Dict(_));
        let first_dict = stream && out.is_empty() && matches!(i, Item::Dict(_));
        if clash || first_dict {
            out.push(Item::Word("w".into()));
        }
        out.push(i);
    }
    out
}

/// A token sequence: leaves, typed `List<T>` pairs, and nested lists/dictionaries.
fn items(depth: u32) -> BoxedStrategy<Vec<Item>> {
    let unit = if depth == 0 {
        prop_oneof![
            6 => leaf().prop_map(|i| vec![i]),
            2 => typed_list().prop_map(|(w, l)| vec![Item::Word(w), Item::List(l)]),
        ]
        .boxed()
    } else {
        prop_oneof![
            6 => leaf().prop_map(|i| vec![i]),
            2 => typed_list().prop_map(|(w, l)| vec![Item::Word(w), Item::List(l)]),
            1 => generic_list(depth - 1).prop_map(|l| vec![Item::Paren(l)]),
            1 => generic_list(depth - 1).prop_map(|l| vec![Item::List(l)]),
            1 => dict(depth - 1).prop_map(|d| vec![Item::Dict(d)]),
        ]
        .boxed()
    };
    prop::collection::vec(unit, 0..5)
        .prop_map(|v| v.concat())
        .boxed()
}

/// A heterogeneous list: it starts with a word or string so that it reads back generically.
fn generic_list(depth: u32) -> BoxedStrategy<List> {
    (
        prop_oneof![word().prop_map(Item::Word), text().prop_map(Item::Str)],
        items(depth),
    )
        .prop_map(|(first, rest)| {
            let mut v = vec![first];
            v.extend(rest);
            List::Items(fix_up(v, false))
        })
        .boxed()
}

fn key() -> impl Strategy<Value = (String, bool)> {
    prop_oneof![
        6 => word().prop_filter("header", |w| w != "FoamFile").prop_map(|w| (w, false)),
        1 => "[a-z.*|()]{1,6}".prop_map(|p| (p, true)),
    ]
}

fn dict(depth: u32) -> BoxedStrategy<Dict> {
    let value = if depth == 0 {
        items(0)
            .prop_map(|v| EntryValue::Stream(fix_up(v, true)))
            .boxed()
    } else {
        prop_oneof![
            3 => items(depth).prop_map(|v| EntryValue::Stream(fix_up(v, true))),
            1 => dict(depth - 1).prop_map(EntryValue::Dict),
        ]
        .boxed()
    };
    prop::collection::vec((key(), value), 0..6)
        .prop_map(|entries| {
            let mut d = Dict::new();
            for ((key, pattern), value) in entries {
                if d.entries
                    .iter()
                    .any(|e| e.key == key && e.pattern == pattern)
                {
                    continue;
                }
                d.entries.push(Entry {
                    key,
                    pattern,
                    value,
                    line: 0,
                });
            }
            d
        })
        .boxed()
}

/// A list file's class and body list.
fn body() -> impl Strategy<Value = (String, Item)> {
    prop_oneof![
        prop::collection::vec(label32(), 0..20)
            .prop_map(|v| ("labelList".to_string(), List::Labels(v))),
        prop::collection::vec(list_scalar(), 0..20)
            .prop_map(|v| ("scalarField".to_string(), List::Scalars(v))),
        tuples(3, 0..10).prop_map(|l| ("vectorField".to_string(), l)),
        tuples(6, 0..5).prop_map(|l| ("symmTensorField".to_string(), l)),
        label_lists(0..10).prop_map(|l| ("faceList".to_string(), l)),
    ]
    .prop_map(|(c, l)| (c, Item::List(l)))
}

// ----- exact comparison ----------------------------------------------------------------------

fn same_f(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

fn same_fs(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same_f(*x, *y))
}

fn same_list(a: &List, b: &List) -> bool {
    match (a, b) {
        (List::Items(x), List::Items(y)) => same_items(x, y),
        (List::Labels(x), List::Labels(y)) => x == y,
        (List::Scalars(x), List::Scalars(y)) => same_fs(x, y),
        (
            List::Tuples {
                width: w1,
                data: d1,
            },
            List::Tuples {
                width: w2,
                data: d2,
            },
        ) => w1 == w2 && same_fs(d1, d2),
        (
            List::LabelLists {
                offsets: o1,
                data: d1,
            },
            List::LabelLists {
                offsets: o2,
                data: d2,
            },
        ) => o1 == o2 && d1 == d2,
        (List::Uniform { len: l1, value: v1 }, List::Uniform { len: l2, value: v2 }) => {
            l1 == l2 && same_item(v1, v2)
        }
        _ => false,
    }
}

fn same_item(a: &Item, b: &Item) -> bool {
    match (a, b) {
        (Item::Scalar(x), Item::Scalar(y)) => same_f(*x, *y),
        (Item::List(x), Item::List(y)) | (Item::Paren(x), Item::Paren(y)) => same_list(x, y),
        (Item::Sqr(x), Item::Sqr(y)) => same_items(x, y),
        (Item::Dict(x), Item::Dict(y)) => same_dict(x, y),
        _ => a == b,
    }
}

fn same_items(a: &[Item], b: &[Item]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same_item(x, y))
}

fn same_dict(a: &Dict, b: &Dict) -> bool {
    a.entries.len() == b.entries.len()
        && a.entries.iter().zip(&b.entries).all(|(x, y)| {
            x.key == y.key
                && x.pattern == y.pattern
                && match (&x.value, &y.value) {
                    (EntryValue::Dict(p), EntryValue::Dict(q)) => same_dict(p, q),
                    (EntryValue::Stream(p), EntryValue::Stream(q)) => same_items(p, q),
                    _ => false,
                }
        })
}

fn header(format: Format, class: &str) -> Header {
    Header {
        format,
        class: class.into(),
        object: "thing".into(),
        location: None,
        note: None,
    }
}

fn round_trip(format: Format, class: &str, d: &Dict, body: &[Item]) -> Result<(), TestCaseError> {
    let h = header(format, class);
    let bytes = file_bytes(&h, d, body);
    let show = || String::from_utf8_lossy(&bytes).into_owned();
    let f = parse_bytes(&bytes, Path::new("roundtrip"), &ParseOptions::default()).map_err(|e| {
        TestCaseError::fail(format!(
            "{format:?} file does not read back: {e}\n{}",
            show()
        ))
    })?;
    prop_assert_eq!(&f.header.class, &h.class);
    prop_assert_eq!(f.header.format, format);
    prop_assert!(
        same_dict(&f.dict, d),
        "{format:?} dictionary differs\nwritten: {d:#?}\nread: {:#?}\nfile:\n{}",
        f.dict,
        show()
    );
    prop_assert!(
        same_items(&f.body, body),
        "{format:?} body differs\nwritten: {body:?}\nread: {:?}",
        f.body
    );
    Ok(())
}

// ----- properties ----------------------------------------------------------------------------

proptest! {
    #![proptest_config(cases(300))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        parse_timed(&bytes, "random")?;
    }

    #[test]
    fn random_token_soup_never_panics(toks in prop::collection::vec(select(INSERTS), 0..80)) {
        let mut b = b"FoamFile { format ascii; class dictionary; }\na ".to_vec();
        for t in toks {
            b.extend_from_slice(t.as_bytes());
            b.push(b' ');
        }
        parse_timed(&b, "soup")?;
    }
}

proptest! {
    #![proptest_config(cases(600))]

    #[test]
    fn damaged_real_files_never_panic(
        k in any::<prop::sample::Index>(),
        muts in prop::collection::vec(mutation(), 1..8),
    ) {
        let (name, bytes) = &samples()[k.index(samples().len())];
        let b = apply(bytes.clone(), &muts);
        parse_timed(&b, name.rsplit('/').next().unwrap())?;
    }
}

proptest! {
    #![proptest_config(cases(150))]

    #[test]
    fn damaged_generated_files_never_panic(
        d in dict(2),
        binary in any::<bool>(),
        muts in prop::collection::vec(mutation(), 1..6),
    ) {
        let fmt = if binary { Format::Binary } else { Format::Ascii };
        let b = apply(file_bytes(&header(fmt, "dictionary"), &d, &[]), &muts);
        parse_timed(&b, "generated")?;
    }

    #[test]
    fn damaged_meshes_never_panic_the_reader_or_the_check(
        binary in any::<bool>(),
        file in select(vec!["points", "faces", "owner", "neighbour", "boundary"]),
        muts in prop::collection::vec(mutation(), 1..5),
    ) {
        static N: AtomicUsize = AtomicUsize::new(0);
        let src = if binary { binary_mesh_dir() } else { valid_mesh_dir() };
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("parser_props/damaged-{}-{}", std::process::id(), N.fetch_add(1, Ordering::Relaxed)));
        std::fs::create_dir_all(&dir).unwrap();
        for f in ["points", "faces", "owner", "neighbour", "boundary"] {
            let b = std::fs::read(src.join(f)).unwrap();
            let b = if f == file { apply(b, &muts) } else { b };
            std::fs::write(dir.join(f), b).unwrap();
        }
        let t = Instant::now();
        if let Ok(mesh) = read_poly_mesh_dir(&dir) {
            let _ = check(&mesh, &Geometry::new(&mesh));
        }
        let dt = t.elapsed();
        let _ = std::fs::remove_dir_all(&dir);
        prop_assert!(dt < QUICK, "took {dt:?}");
    }
}

proptest! {
    #![proptest_config(cases(250))]

    #[test]
    fn dictionaries_round_trip_ascii_and_binary(d in dict(2)) {
        round_trip(Format::Ascii, "dictionary", &d, &[])?;
        round_trip(Format::Binary, "dictionary", &d, &[])?;
    }

    #[test]
    fn list_files_round_trip_ascii_and_binary(d in dict(0), (class, b) in body()) {
        round_trip(Format::Ascii, &class, &d, std::slice::from_ref(&b))?;
        round_trip(Format::Binary, &class, &d, std::slice::from_ref(&b))?;
    }
}

#[test]
fn tricky_floats_round_trip_bit_for_bit() {
    let xs = [
        1e-300,
        -0.0,
        0.0,
        1.7976931348623157e308,
        -1.7976931348623157e308,
        5e-324,
        -5e-324,
        2.2250738585072014e-308,
        0.1,
        1.0 / 3.0,
        1e15,
        123456789012345.6,
    ];
    let mut d = Dict::new();
    for (k, &x) in xs.iter().enumerate() {
        // a value, and a typed list
        d.set_stream(&format!("v{k}"), vec![Item::Scalar(x)]);
        d.set_stream(
            &format!("l{k}"),
            vec![
                Item::Word("List<scalar>".into()),
                Item::List(List::Scalars(vec![x, x])),
            ],
        );
    }
    for fmt in [Format::Ascii, Format::Binary] {
        let bytes = file_bytes(&header(fmt, "dictionary"), &d, &[]);
        let f = parse_bytes(&bytes, Path::new("floats"), &ParseOptions::default()).unwrap();
        for (k, &x) in xs.iter().enumerate() {
            let v = f.dict.stream(&format!("v{k}")).unwrap();
            let got = match &v[0] {
                Item::Scalar(y) => *y,
                Item::Label(i) if x == x.trunc() && !(x == 0.0 && x.is_sign_negative()) => {
                    *i as f64
                }
                other => panic!("{fmt:?} v{k}: {other:?} for {x:e}"),
            };
            assert!(same_f(got, x), "{fmt:?} v{k}: {got:e} != {x:e}");
            match &f.dict.stream(&format!("l{k}")).unwrap()[1] {
                Item::List(List::Scalars(v)) => assert!(same_fs(v, &[x, x]), "{fmt:?} l{k}: {v:?}"),
                other => panic!("{fmt:?} l{k}: {other:?}"),
            }
        }
    }
}
