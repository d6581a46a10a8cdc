fn main() {
    let p = std::env::args().nth(1).unwrap();
    match granfoam::io::foam::read_file(std::path::Path::new(&p)) {
        Ok(f) => println!(
            "{:#?}",
            f.dict.entries.iter().map(|e| &e.key).collect::<Vec<_>>()
        ),
        Err(e) => println!("ERR {e}"),
    }
}
