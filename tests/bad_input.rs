//! The bad-input corpus of `tests/bad-input/` (written by `tests/bad-input/generate.py`):
//! every malformed file or mesh gives an error that names the file and the line and says what
//! is wrong, never a panic, a hang or an unbounded allocation, both through the library
//! (`read_file`, `read_poly_mesh_dir`, `read_vol_field`) and through the binary
//! (`granfoam check-mesh -case DIR`, non-zero exit, message on stderr).
//!
//! The expected file, line and phrase of each case are in the tables below; `corpus_matches_tables`
//! keeps the tables and the corpus in step. Lines of the corpus files: see generate.py (polyMesh
//! files: count on line 11, '(' on 12, element i on 13 + i; dictionaries: content from line 8).

use granfoam::fields::read_vol_field;
use granfoam::io::foam::read_file;
use granfoam::mesh::check::check;
use granfoam::mesh::{read_poly_mesh, read_poly_mesh_dir, Geometry};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// One corpus case: the error must name `file` (the last path component) at `line`
/// (`None`: an error with no line, e.g. a missing file or corrupt gzip data) and contain
/// `phrase`.
struct Case {
    name: &'static str,
    file: &'static str,
    line: Option<usize>,
    phrase: &'static str,
}

const fn c(name: &'static str, file: &'static str, line: usize, phrase: &'static str) -> Case {
    Case {
        name,
        file,
        line: Some(line),
        phrase,
    }
}

const fn no_line(name: &'static str, file: &'static str, phrase: &'static str) -> Case {
    Case {
        name,
        file,
        line: None,
        phrase,
    }
}

/// `mesh/<name>/constant/polyMesh`, read with `read_poly_mesh_dir` and `granfoam check-mesh`.
/// `open_cell` is not here: the reader accepts it and check-mesh fails it (its own tests).
const MESH: &[Case] = &[
    // syntax and counts
    c(
        "points_truncated_list",
        "points",
        12,
        "list opened here is not closed",
    ),
    c(
        "points_truncated_mid_element",
        "points",
        19,
        "list opened here is not closed",
    ),
    c("points_extra_close_paren", "points", 26, "unexpected ')'"),
    c(
        "points_count_too_small",
        "points",
        12,
        "list declares 11 elements but contains 12",
    ),
    c(
        "points_count_too_large",
        "points",
        12,
        "list declares 13 elements but contains 12",
    ),
    c(
        "points_wrong_width",
        "points",
        16,
        "point 3: expected (x y z)",
    ),
    c(
        "points_empty_file",
        "points",
        1,
        "expected a list of points after the header, found none",
    ),
    c(
        "owner_header_only",
        "owner",
        10,
        "expected a list of owner cells after the header, found none",
    ),
    c(
        "points_nul_bytes",
        "points",
        11,
        "invalid control character",
    ),
    c(
        "owner_absurd_count_ascii",
        "owner",
        11,
        "list size 1000000000000 is larger than the rest of the file",
    ),
    c(
        "owner_uniform_absurd_count",
        "owner",
        11,
        "uniform list of 1000000000000 entries",
    ),
    c(
        "owner_negative_count",
        "owner",
        11,
        "negative list size -11",
    ),
    c(
        "owner_label_overflow",
        "owner",
        17,
        "owner 4: expected an integer label",
    ),
    c(
        "boundary_count_too_large",
        "boundary",
        11,
        "list declares 4 elements but contains 3",
    ),
    // binary and gzip
    c(
        "points_binary_absurd_count",
        "points",
        11,
        "list size 1000000000000 is larger than the rest of the file",
    ),
    c(
        "faces_binary_absurd_count",
        "faces",
        11,
        "list size 1000000000000 is larger than the rest of the file",
    ),
    c(
        "points_binary_truncated",
        "points",
        12,
        "needs 288 bytes but only 200 remain",
    ),
    c(
        "owner_binary_wrong_label_size",
        "owner",
        12,
        "not followed by ')': wrong count or wrong element size (header arch: label=64",
    ),
    c(
        "neighbour_binary_wrong_label_size",
        "neighbour",
        12,
        "not followed by ')': wrong count or wrong element size (header arch: label=64",
    ),
    c(
        "points_binary_unsupported_arch",
        "points",
        5,
        "unsupported scalar size '16'",
    ),
    c(
        "points_binary_big_endian",
        "points",
        5,
        "big-endian (MSB) binary files are not supported",
    ),
    c(
        "points_binary_data_ascii_header",
        "points",
        12,
        "binary data needs 'format binary'",
    ),
    no_line(
        "points_gz_truncated",
        "points.gz",
        "gzip data is truncated or corrupt",
    ),
    no_line(
        "points_gz_corrupt",
        "points.gz",
        "gzip data is truncated or corrupt",
    ),
    // topology
    c(
        "faces_point_out_of_range",
        "faces",
        17,
        "face 4 refers to point 12, but the mesh has only 12 points",
    ),
    c(
        "faces_two_points",
        "faces",
        16,
        "face 3 has 2 points (at least 3 needed)",
    ),
    c(
        "faces_negative_point",
        "faces",
        19,
        "face 6: invalid point label -1",
    ),
    c(
        "faces_compact_offsets_mismatch",
        "faces",
        24,
        "last face offset 43 does not match the 44 point labels",
    ),
    c(
        "owner_length_mismatch",
        "owner",
        11,
        "owner has 10 entries but there are 11 faces",
    ),
    c(
        "owner_negative_label",
        "owner",
        18,
        "owner 5: invalid label -1",
    ),
    c(
        "owner_cell_numbering_gap",
        "owner",
        11,
        "cell 1 has 0 faces",
    ),
    c(
        "owner_huge_cell_label",
        "owner",
        20,
        "refer to cell 4000000000",
    ),
    c(
        "neighbour_not_greater_than_owner",
        "neighbour",
        13,
        "neighbour 0 is not greater than owner 0",
    ),
    c(
        "neighbour_longer_than_faces",
        "neighbour",
        11,
        "neighbour has 12 entries but there are only 11 faces",
    ),
    // boundary and zones
    c(
        "boundary_patches_not_contiguous",
        "boundary",
        23,
        "startFace 3 but the previous patch ends at face 2",
    ),
    c(
        "boundary_patch_past_faces",
        "boundary",
        28,
        "faces 3..12 run past the 11 faces",
    ),
    no_line(
        "boundary_missing",
        "polyMesh",
        "polyMesh file 'boundary' not found",
    ),
    c(
        "boundary_patch_missing_type",
        "boundary",
        20,
        "patch 'top' has no 'type'",
    ),
    c(
        "boundary_missing_semicolon",
        "boundary",
        23,
        "entry 'startFace' is not terminated: expected ';' before '}'",
    ),
    c(
        "boundary_unclosed_brace",
        "boundary",
        30,
        "found ')' inside the dictionary opened at line 26",
    ),
    c(
        "boundary_extra_close_brace",
        "boundary",
        25,
        "unexpected '}': the list opened at line 12",
    ),
    c(
        "boundary_unknown_directive",
        "boundary",
        27,
        "unknown directive '#frobnicate'",
    ),
    c("boundary_non_utf8", "boundary", 21, "not valid UTF-8"),
    c(
        "boundary_include_missing",
        "boundary",
        27,
        "#include \"wallDefaults\": file",
    ),
    c(
        "cellzones_label_out_of_range",
        "cellZones",
        16,
        "zone 'lower': label 5 is out of range",
    ),
];

/// `dict/<name>`, read with `read_file`.
const DICT: &[Case] = &[
    c(
        "unterminated_string",
        "unterminated_string",
        8,
        "unterminated quoted string",
    ),
    c(
        "unterminated_comment",
        "unterminated_comment",
        9,
        "unterminated comment '/*'",
    ),
    c(
        "unterminated_verbatim",
        "unterminated_verbatim",
        9,
        "unterminated verbatim block '#{'",
    ),
    c(
        "missing_semicolon_eof",
        "missing_semicolon_eof",
        9,
        "entry 'b' is not terminated: expected ';' before end of file",
    ),
    c(
        "missing_semicolon_before_brace",
        "missing_semicolon_before_brace",
        11,
        "entry 'c' is not terminated: expected ';' before '}'",
    ),
    c(
        "unclosed_brace",
        "unclosed_brace",
        10,
        "dictionary opened here is not closed",
    ),
    c(
        "extra_close_brace",
        "extra_close_brace",
        9,
        "unexpected '}'",
    ),
    c(
        "unclosed_paren",
        "unclosed_paren",
        9,
        "list opened here is not closed: found ';' on line 10",
    ),
    c(
        "extra_close_paren",
        "extra_close_paren",
        9,
        "unexpected ')'",
    ),
    c(
        "list_count_too_small",
        "list_count_too_small",
        8,
        "list declares 2 elements but contains 3",
    ),
    c(
        "list_count_too_large",
        "list_count_too_large",
        9,
        "list declares 4 elements but contains 3",
    ),
    c(
        "list_negative_count",
        "list_negative_count",
        8,
        "negative list size -2",
    ),
    c(
        "list_absurd_count",
        "list_absurd_count",
        9,
        "list size 1000000000000 is larger than the rest of the file",
    ),
    c(
        "uniform_list_unclosed",
        "uniform_list_unclosed",
        8,
        "uniform list 'N{value}' is not closed",
    ),
    c(
        "unclosed_dimensions",
        "unclosed_dimensions",
        9,
        "'[' is not closed by ']'",
    ),
    c(
        "calc_refused",
        "calc_refused",
        9,
        "directive '#calc' is refused",
    ),
    c(
        "calc_at_keyword_refused",
        "calc_at_keyword_refused",
        9,
        "directive '#calc' is refused",
    ),
    c(
        "codestream_refused",
        "codestream_refused",
        9,
        "directive '#codeStream' is refused",
    ),
    c(
        "eval_syntax_error",
        "eval_syntax_error",
        9,
        "#eval: expression ends early",
    ),
    c(
        "eval_unclosed",
        "eval_unclosed",
        9,
        "#eval{ is not closed by '}'",
    ),
    c(
        "eval_deep_nesting",
        "eval_deep_nesting",
        9,
        "#eval: expression nested too deeply",
    ),
    c(
        "eval_deep_signs",
        "eval_deep_signs",
        9,
        "#eval: expression nested too deeply",
    ),
    c(
        "eval_at_keyword_position",
        "eval_at_keyword_position",
        9,
        "#eval gives a value",
    ),
    c(
        "unknown_directive",
        "unknown_directive",
        9,
        "unknown directive '#frobnicate'",
    ),
    c(
        "directive_in_value",
        "directive_in_value",
        9,
        "directive '#include' is not allowed inside a value",
    ),
    c(
        "include_missing",
        "include_missing",
        9,
        "#include \"doesNotExist\": file",
    ),
    c(
        "include_no_name",
        "include_no_name",
        9,
        "#include expects a file name",
    ),
    c(
        "include_recursive",
        "include_recursive",
        9,
        "#include nested too deeply (recursive include?)",
    ),
    c(
        "include_mutual_a",
        "include_mutual_a",
        9,
        "#include nested too deeply (recursive include?)",
    ),
    c(
        "include_mutual_b",
        "include_mutual_b",
        10,
        "#include nested too deeply (recursive include?)",
    ),
    c(
        "undefined_variable",
        "undefined_variable",
        9,
        "undefined variable '$granfoamUndefinedVariable'",
    ),
    c(
        "variable_at_keyword_is_value",
        "variable_at_keyword_is_value",
        9,
        "'$a' at keyword position must name a dictionary",
    ),
    c(
        "variable_deep_nesting",
        "variable_deep_nesting",
        9,
        "variable name nested too deeply",
    ),
    c(
        "inputmode_error_duplicate",
        "inputmode_error_duplicate",
        11,
        "duplicate keyword 'a'",
    ),
    c(
        "inputmode_unknown",
        "inputmode_unknown",
        8,
        "unknown #inputMode 'sometimes'",
    ),
    c("non_utf8_keyword", "non_utf8_keyword", 9, "not valid UTF-8"),
    c("non_utf8_value", "non_utf8_value", 9, "not valid UTF-8"),
    c("nul_bytes", "nul_bytes", 10, "invalid control character"),
    c(
        "list_at_keyword_position",
        "list_at_keyword_position",
        11,
        "expected a keyword, found '('",
    ),
    c(
        "deep_nesting_paren",
        "deep_nesting_paren",
        9,
        "list nested too deeply",
    ),
    c(
        "deep_nesting_brace",
        "deep_nesting_brace",
        9,
        "dictionary nested too deeply",
    ),
    c(
        "deep_nesting_square",
        "deep_nesting_square",
        9,
        "'[' nested too deeply",
    ),
    c(
        "deep_nesting_mixed",
        "deep_nesting_mixed",
        9,
        "nested too deeply",
    ),
    c(
        "header_unknown_format",
        "header_unknown_format",
        4,
        "unknown format 'binery'",
    ),
];

/// `field/<name>/0/p` on the valid mesh of `field/<name>/constant/polyMesh`, read as a
/// volScalarField.
const FIELD: &[Case] = &[
    c(
        "scalar_field_with_vectors",
        "p",
        11,
        "values have 3 components, a scalar has 1",
    ),
    c(
        "scalar_field_wrong_size",
        "p",
        11,
        "3 values, but 2 expected",
    ),
    c(
        "scalar_field_uniform_absurd_count",
        "p",
        11,
        "1000000000000 values, but 2 expected",
    ),
    c(
        "field_missing_patch",
        "p",
        14,
        "boundaryField has no entry for patch 'walls'",
    ),
    // the header's line is not kept by the file layer (FoamFile::header has no location)
    no_line(
        "field_unknown_class",
        "p",
        "field class is 'volBananaField', but a volScalarField was expected",
    ),
];

/// Cases whose defect is a huge count: run again under a 1 GiB address-space limit.
const ABSURD: &[&str] = &[
    "owner_absurd_count_ascii",
    "owner_uniform_absurd_count",
    "owner_huge_cell_label",
    "points_binary_absurd_count",
    "faces_binary_absurd_count",
];

/// The slowest a case may take (debug build, loaded machine): far more than any needs.
const QUICK: Duration = Duration::from_secs(10);

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-input")
}

/// Check `msg` against `case`; `Err` says what is wrong.
fn check_message(case: &Case, msg: &str) -> Result<(), String> {
    if msg.contains("panicked") {
        return Err("message mentions a panic".into());
    }
    if !msg.contains(case.phrase) {
        return Err(format!("message lacks '{}'", case.phrase));
    }
    // `.../FILE:LINE:COL: msg` (syntax), `.../FILE:LINE: msg` (content), `.../FILE: msg`
    let needle = format!("/{}", case.file);
    let mut found_line = None;
    let mut found_file = false;
    for (i, _) in msg.match_indices(&needle) {
        let rest = &msg[i + needle.len()..];
        if !(rest.starts_with(':')
            || rest.starts_with(' ')
            || rest.starts_with('\'')
            || rest.is_empty())
        {
            continue; // a longer name (points.gz for points)
        }
        found_file = true;
        if let Some(r) = rest.strip_prefix(':') {
            let digits: String = r.chars().take_while(|c| c.is_ascii_digit()).collect();
            if let Ok(l) = digits.parse::<usize>() {
                found_line = Some(l);
                break;
            }
        }
    }
    if !found_file {
        return Err(format!("message does not name the file '{}'", case.file));
    }
    if found_line != case.line {
        return Err(format!("line {:?}, expected {:?}", found_line, case.line));
    }
    Ok(())
}

/// Run `f` catching panics and timing it; the error message, or a description of what went
/// wrong instead.
fn library_error<T>(f: impl FnOnce() -> Result<T, String>) -> Result<String, String> {
    let t = Instant::now();
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    let dt = t.elapsed();
    if dt > QUICK {
        return Err(format!("took {dt:?}"));
    }
    match r {
        Err(_) => Err("panicked".into()),
        Ok(Ok(_)) => Err("was accepted".into()),
        Ok(Err(m)) => Ok(m),
    }
}

fn mesh_error(name: &str) -> Result<String, String> {
    let dir = corpus().join("mesh").join(name).join("constant/polyMesh");
    library_error(|| read_poly_mesh_dir(&dir).map_err(|e| e.to_string()))
}

fn dict_error(name: &str) -> Result<String, String> {
    let path = corpus().join("dict").join(name);
    library_error(|| read_file(&path).map_err(|e| e.to_string()))
}

fn field_error(name: &str) -> Result<String, String> {
    let case = corpus().join("field").join(name);
    let mesh = read_poly_mesh(&case).map_err(|e| format!("the mesh of a field case: {e}"))?;
    library_error(|| read_vol_field::<f64>(&case.join("0"), "p", &mesh).map_err(|e| e.to_string()))
}

/// Run every case of `table` through `get`; panic with the list of failures.
fn run_table(table: &[Case], what: &str, get: impl Fn(&str) -> Result<String, String>) {
    let mut failures = vec![];
    for case in table {
        match get(case.name) {
            Ok(msg) => {
                if let Err(why) = check_message(case, &msg) {
                    failures.push(format!("{}: {why}\n    message: {msg}", case.name));
                }
            }
            Err(why) => failures.push(format!("{}: {why}", case.name)),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} {what} cases fail:\n{}",
        failures.len(),
        table.len(),
        failures.join("\n")
    );
}

#[test]
fn corpus_matches_tables() {
    for (sub, table, extra) in [
        ("mesh", MESH, &["open_cell"][..]),
        ("dict", DICT, &[][..]),
        ("field", FIELD, &[][..]),
    ] {
        let mut on_disk: Vec<String> = std::fs::read_dir(corpus().join(sub))
            .unwrap_or_else(|e| {
                panic!("tests/bad-input/{sub}: {e} (run tests/bad-input/generate.py)")
            })
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        on_disk.sort();
        let mut listed: Vec<String> = table
            .iter()
            .map(|c| c.name.to_string())
            .chain(extra.iter().map(|s| s.to_string()))
            .collect();
        listed.sort();
        assert_eq!(
            on_disk, listed,
            "tests/bad-input/{sub} and the {sub} table differ"
        );
    }
    let total = MESH.len() + 1 + DICT.len() + FIELD.len();
    assert!(total >= 35, "only {total} cases");
}

#[test]
fn valid_control_mesh_reads_and_passes_check() {
    let mesh = read_poly_mesh_dir(&corpus().join("valid/constant/polyMesh")).unwrap();
    assert_eq!(
        (mesh.points.len(), mesh.n_faces(), mesh.n_cells),
        (12, 11, 2)
    );
    let r = check(&mesh, &Geometry::new(&mesh));
    assert!(r.ok(), "{:?}", r.failed);
}

#[test]
fn bad_meshes_give_located_errors() {
    run_table(MESH, "mesh", mesh_error);
}

#[test]
fn bad_dictionaries_give_located_errors() {
    run_table(DICT, "dictionary", dict_error);
}

#[test]
fn bad_fields_give_located_errors() {
    run_table(FIELD, "field", field_error);
}

#[test]
fn open_cell_is_read_but_fails_the_mesh_check() {
    let mesh = read_poly_mesh_dir(&corpus().join("mesh/open_cell/constant/polyMesh")).unwrap();
    let r = check(&mesh, &Geometry::new(&mesh));
    assert_eq!(r.open_cells, 1);
    assert!(!r.ok());
    assert!(
        r.failed.iter().any(|f| f.contains("open cells")),
        "{:?}",
        r.failed
    );
}

// ----- the same under a memory cap ----------------------------------------------------------

/// Re-run this test binary's `absurd_counts_child` under `ulimit -v` (1 GiB): the absurd
/// counts must be refused before anything near their size is allocated.
#[test]
fn absurd_counts_are_refused_under_a_memory_cap() {
    let exe = std::env::current_exe().unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 1048576 && exec \"$0\" --exact absurd_counts_child --ignored --test-threads=1 --nocapture")
        .arg(&exe)
        .env("GRANFOAM_BAD_INPUT_CHILD", "1")
        .output()
        .expect("run sh");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && text.contains("1 passed"),
        "child under a 1 GiB address-space limit failed ({}):\n{text}",
        out.status
    );
}

#[test]
#[ignore = "run by absurd_counts_are_refused_under_a_memory_cap under ulimit -v"]
fn absurd_counts_child() {
    if std::env::var("GRANFOAM_BAD_INPUT_CHILD").is_err() {
        return;
    }
    let table: Vec<&Case> = MESH.iter().filter(|c| ABSURD.contains(&c.name)).collect();
    assert_eq!(table.len(), ABSURD.len());
    for case in table {
        let msg = mesh_error(case.name).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        check_message(case, &msg).unwrap_or_else(|e| panic!("{}: {e}\n{msg}", case.name));
    }
    let msg = field_error("scalar_field_uniform_absurd_count").unwrap();
    assert!(msg.contains("1000000000000 values"), "{msg}");
    let msg = dict_error("list_absurd_count").unwrap();
    assert!(msg.contains("1000000000000"), "{msg}");
}

// ----- the binary --------------------------------------------------------------------------

/// `granfoam check-mesh -case DIR` under a 2 GiB address-space limit: (exit status, stdout,
/// stderr, seconds).
fn check_mesh(case: &Path) -> (Option<i32>, String, String, Duration) {
    let t = Instant::now();
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152 && exec \"$0\" check-mesh -case \"$1\"")
        .arg(env!("CARGO_BIN_EXE_granfoam"))
        .arg(case)
        .output()
        .expect("run granfoam");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        t.elapsed(),
    )
}

#[test]
fn check_mesh_command_rejects_bad_meshes() {
    let (code, out, err, _) = check_mesh(&corpus().join("valid"));
    assert_eq!(code, Some(0), "valid mesh: {out}{err}");

    let mut failures = vec![];
    for case in MESH {
        let (code, _out, err, dt) = check_mesh(&corpus().join("mesh").join(case.name));
        let problem = if code.is_none() {
            Some("killed by a signal (abort, stack overflow, out of memory?)".to_string())
        } else if code == Some(0) {
            Some("exit status 0".into())
        } else if err.contains("panicked") {
            Some("panicked".into())
        } else if dt > QUICK {
            Some(format!("took {dt:?}"))
        } else {
            check_message(case, &err).err()
        };
        if let Some(p) = problem {
            failures.push(format!(
                "{}: {p} (exit {code:?})\n    stderr: {}",
                case.name,
                err.trim()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} meshes: granfoam check-mesh does not fail cleanly:\n{}",
        failures.len(),
        MESH.len(),
        failures.join("\n")
    );
}

#[test]
fn check_mesh_command_fails_an_open_cell() {
    let (code, out, err, _) = check_mesh(&corpus().join("mesh/open_cell"));
    assert_eq!(code, Some(1), "{out}{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.contains("open cells"), "{out}");
}
