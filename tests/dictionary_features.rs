//! Dictionary features: macros, includes, #remove, #inputMode, #eval, patterns, refusals.

use granfoam::io::foam::{parse_str, read_file, EntryValue, FoamError, Item};

fn num(d: &granfoam::io::foam::Dict, k: &str) -> f64 {
    d.scalar(k)
        .unwrap_or_else(|| panic!("{k} missing or not a number: {:?}", d.get(k)))
}

#[test]
fn macros_and_scopes() {
    let f = parse_str(
        "a 1; sub { b 2; c $a; deep { x $..b; y $:sub.b; z ${a}; } } d $sub.b; e $:sub.deep.x;\n\
         solvers { p { solver PCG; tol 1e-6; } pFinal { $p; tol 0; } }",
        "t",
    )
    .unwrap();
    let d = &f.dict;
    assert_eq!(num(d.sub_dict("sub").unwrap(), "c"), 1.0);
    let deep = d.sub_dict("sub").unwrap().sub_dict("deep").unwrap();
    assert_eq!(
        (num(deep, "x"), num(deep, "y"), num(deep, "z")),
        (2.0, 2.0, 1.0)
    );
    assert_eq!((num(d, "d"), num(d, "e")), (2.0, 2.0));
    let pf = d.sub_dict("solvers").unwrap().sub_dict("pFinal").unwrap();
    assert_eq!(pf.word("solver").as_deref(), Some("PCG"));
    assert_eq!(num(pf, "tol"), 0.0);
}

#[test]
fn patterns_remove_and_input_modes() {
    let f = parse_str(
        "\".*\" { r 9; } \"(U|k)Final\" { r 0; } UFinal { r 1; }\n\
         x 1; y 2; #remove x\n\
         m { a 1; } m { b 2; }\n\
         #inputMode overwrite\n o { a 1; } o { b 2; }\n\
         #inputMode protect\n q 1; q 2;\n\
         #inputMode merge\n w 1; w 2;",
        "t",
    )
    .unwrap();
    let d = &f.dict;
    assert_eq!(num(d.sub_dict("UFinal").unwrap(), "r"), 1.0);
    assert_eq!(num(d.sub_dict("kFinal").unwrap(), "r"), 0.0);
    assert_eq!(num(d.sub_dict("p").unwrap(), "r"), 9.0);
    assert!(d.get_exact("x").is_none() && d.get_exact("y").is_some());
    let m = d.sub_dict("m").unwrap();
    assert!(
        m.contains("a") && m.contains("b"),
        "merge mode merges dictionaries"
    );
    let o = d.sub_dict("o").unwrap();
    assert!(!o.contains("a") && o.contains("b"), "overwrite replaces");
    assert_eq!((num(d, "q"), num(d, "w")), (1.0, 2.0));
    let e = parse_str("#inputMode error\n a 1; a 2;", "t").unwrap_err();
    assert!(e.to_string().contains("duplicate keyword 'a'"), "{e}");
}

#[test]
fn eval_expressions() {
    let f = parse_str(
        "L 2; r #eval{ -1.0*$L*cos(degToRad(60)) }; s #eval \"2*pi()\";",
        "t",
    )
    .unwrap();
    assert!((num(&f.dict, "r") + 1.0).abs() < 1e-12);
    assert!((num(&f.dict, "s") - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    let e = parse_str("a #eval{ $nope + 1 };", "t").unwrap_err();
    assert!(e.to_string().contains("'$nope' is undefined"), "{e}");
}

#[test]
fn code_directives_refused_with_line() {
    for (src, d) in [
        ("a 1;\nb #calc \"$a*2\";", "calc"),
        ("a 1;\n\nc #codeStream { code #{ #}; };", "codeStream"),
    ] {
        match parse_str(src, "dict") {
            Err(FoamError::Refused {
                directive, line, ..
            }) => {
                assert_eq!(directive, d);
                assert!(line >= 2);
            }
            other => panic!("expected refusal, got {other:?}"),
        }
    }
    let e = parse_str("#frobnicate x;", "f").unwrap_err().to_string();
    assert!(
        e.contains("unknown directive '#frobnicate'") && e.contains("#include"),
        "{e}"
    );
}

#[test]
fn includes_relative_and_missing() {
    let dir = std::env::temp_dir().join(format!("gf-inc-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("system/include")).unwrap();
    std::fs::write(dir.join("system/include/vals"), "speed 3;\nsub { k 4; }\n").unwrap();
    std::fs::write(
        dir.join("system/main"),
        "#include \"include/vals\"\nv $speed; w $sub.k;\n#includeIfPresent \"nothere\"\n",
    )
    .unwrap();
    let f = read_file(&dir.join("system/main")).unwrap();
    assert_eq!((num(&f.dict, "v"), num(&f.dict, "w")), (3.0, 4.0));
    std::fs::write(dir.join("system/bad"), "a 1;\n#include \"missing\"\n").unwrap();
    let e = read_file(&dir.join("system/bad")).unwrap_err().to_string();
    assert!(e.contains("bad:2") && e.contains("not found"), "{e}");
    std::fs::write(dir.join("system/self"), "#include \"self\"\n").unwrap();
    let e = read_file(&dir.join("system/self")).unwrap_err().to_string();
    assert!(e.contains("too deeply"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn lists_and_values() {
    let f = parse_str(
        "v (1 2.5 -3); l 3(1 2 3); u 4{0.5}; w List<word> 2(a b); t table ((0 (1 2 3)) (1 (4 5 6)));\n\
         dims [0 1 -1 0 0 0 0]; arc 0 5 (0.1 0.2 0);",
        "t",
    )
    .unwrap();
    let d = &f.dict;
    assert_eq!(d.word_list("w").unwrap(), vec!["a", "b"]);
    match &d.stream("u").unwrap()[0] {
        Item::List(granfoam::io::foam::List::Uniform { len: 4, .. }) => {}
        other => panic!("{other:?}"),
    }
    let arc = d.stream("arc").unwrap();
    assert_eq!(
        arc.len(),
        3,
        "a number before an unsized list stays a number: {arc:?}"
    );
    assert!(
        matches!(d.get("dims").unwrap().value, EntryValue::Stream(ref s) if matches!(s[0], Item::Sqr(_)))
    );
}

#[test]
fn symm_tensor_field_round_trip() {
    use granfoam::fields::{SymmTensor, VolField};
    use granfoam::io::foam::{file_bytes, Format};
    let mesh = granfoam::mesh::read_poly_mesh_dir(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("tests/reference/golden/cavity/polyMesh"),
    )
    .unwrap();
    let mut f = VolField::<SymmTensor>::uniform(
        "sigma",
        &mesh,
        SymmTensor([1.0, 0.5, 0.0, 2.0, 0.0, 3.0]),
        "zeroGradient",
    );
    f.internal[7] = SymmTensor([0.1, -0.2, 0.3, 1e-300, -0.0, 7.5]);
    for format in [Format::Ascii, Format::Binary] {
        let bytes = file_bytes(&f.header(format, "0"), &f.to_dict(), &[]);
        let back = granfoam::io::foam::file::parse_bytes(
            &bytes,
            std::path::Path::new("sigma"),
            &Default::default(),
        )
        .unwrap();
        assert_eq!(back.header.class, "volSymmTensorField");
        let g = VolField::<SymmTensor>::from_file(&back, &mesh).unwrap();
        assert!(g == f, "volSymmTensorField round trip ({format:?})");
    }
}
