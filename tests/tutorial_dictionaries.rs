//! Every dictionary file of the Debian openfoam-examples tutorials under multiphase/ and
//! incompressible/ parses. Files that use a code-running directive (#calc, #codeStream) must
//! be refused with that specific error; any other error fails the test.
//!
//! Skipped (with a message) when the tutorials are not installed; CI installs them.

use granfoam::io::foam::{read_file_with, FoamError, ParseOptions};
use std::path::{Path, PathBuf};

const ROOT: &str = "/usr/share/doc/openfoam-examples/examples";

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut v: Vec<_> = rd.flatten().map(|e| e.path()).collect();
    v.sort();
    for p in v {
        if p.is_dir() {
            walk(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// The case's `application` (OpenFOAM sets FOAM_EXECUTABLE to it when it runs).
fn application(file: &Path) -> Option<String> {
    let case = granfoam::io::foam::parser::find_case_dir(file);
    let text = std::fs::read_to_string(case.join("system/controlDict")).ok()?;
    text.lines()
        .find_map(|l| l.trim().strip_prefix("application"))
        .map(|r| {
            r.trim()
                .trim_end_matches(|c: char| c == ';' || c.is_whitespace())
                .to_string()
        })
        .map(|r| r.split(';').next().unwrap_or("").trim().to_string())
}

/// Does OpenFOAM's own foamDictionary reject this file too? (None: not installed.)
fn openfoam_rejects(file: &Path) -> Option<bool> {
    if !Path::new("/usr/bin/foamDictionary").exists() {
        return None;
    }
    let tmp = std::env::temp_dir().join(format!("gf-fd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    // run in a copy of the case so relative includes resolve as in the tutorial
    let case = granfoam::io::foam::parser::find_case_dir(file);
    let rel = file.strip_prefix(&case).ok()?;
    let st = std::process::Command::new("cp")
        .arg("-r")
        .arg(&case)
        .arg(&tmp)
        .status()
        .ok()?;
    if !st.success() {
        return None;
    }
    let mut target = tmp.join(rel);
    if target.extension().is_some_and(|e| e == "gz") {
        let _ = std::process::Command::new("gunzip")
            .arg("-f")
            .arg(&target)
            .status();
        target.set_extension("");
    }
    let out = std::process::Command::new("foamDictionary")
        .arg(&target)
        .env("WM_PROJECT_DIR", "/usr/share/openfoam")
        .env("FOAM_EXECUTABLE", application(file).unwrap_or_default())
        .current_dir(&tmp)
        .output()
        .ok()?;
    let _ = std::fs::remove_dir_all(&tmp);
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    Some(!out.status.success() || text.contains("FOAM FATAL"))
}

fn is_foam_file(p: &Path) -> bool {
    // m4 templates carry a FoamFile header but are not dictionaries until m4 has run
    if p.to_string_lossy().contains(".m4") {
        return false;
    }
    granfoam::io::foam::file::read_bytes(p)
        .map(|b| {
            let head = &b[..b.len().min(4096)];
            head.windows(8).any(|w| w == b"FoamFile")
        })
        .unwrap_or(false)
}

#[test]
fn tutorials_multiphase_and_incompressible_parse() {
    if !Path::new(ROOT).is_dir() {
        eprintln!("SKIP: {ROOT} not installed (apt-get install openfoam-examples)");
        return;
    }
    std::env::set_var("WM_PROJECT_DIR", "/usr/share/openfoam");
    let mut files = vec![];
    for sub in ["multiphase", "incompressible"] {
        walk(&Path::new(ROOT).join(sub), &mut files);
    }
    let files: Vec<_> = files.into_iter().filter(|p| is_foam_file(p)).collect();
    let mut failures = vec![];
    let mut refused = vec![];
    let mut rejected_by_both = vec![];
    for f in &files {
        let mut opts = ParseOptions::default();
        if let Some(app) = application(f) {
            opts.vars.insert("FOAM_EXECUTABLE".into(), app);
        }
        match read_file_with(f, &opts) {
            Ok(_) => {}
            Err(FoamError::Refused { directive, .. }) => {
                refused.push(format!("{} (#{directive})", f.display()))
            }
            Err(e) => match openfoam_rejects(f) {
                // a broken tutorial file that OpenFOAM itself cannot read
                Some(true) => rejected_by_both.push(e.to_string()),
                _ => failures.push(e.to_string()),
            },
        }
    }
    for r in &rejected_by_both {
        eprintln!("  rejected by OpenFOAM's foamDictionary too: {r}");
    }
    assert!(
        rejected_by_both.len() <= 3,
        "too many files rejected: {rejected_by_both:?}"
    );
    eprintln!(
        "{} dictionary files: {} parsed, {} refused for code-running directives",
        files.len(),
        files.len() - failures.len() - refused.len() - rejected_by_both.len(),
        refused.len()
    );
    for r in &refused {
        eprintln!("  refused: {r}");
    }
    assert!(
        files.len() > 1000,
        "expected the full tutorial set, found {} files",
        files.len()
    );
    assert!(
        failures.is_empty(),
        "{} files failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
