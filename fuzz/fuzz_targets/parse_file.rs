//! Fuzz the OpenFOAM file parser: any input must give Ok or Err, never a panic, a hang or an
//! unbounded allocation. What parses is written again and re-read (writer coverage).
//!
//!     cargo +nightly fuzz run parse_file -- -dict=fuzz/foam.dict -max_len=4096 -rss_limit_mb=1024
#![no_main]

use granfoam::io::foam::file::parse_bytes;
use granfoam::io::foam::{file_bytes, ParseOptions};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let opts = ParseOptions::default();
    if let Ok(f) = parse_bytes(data, Path::new("fuzz-input/file"), &opts) {
        let again = file_bytes(&f.header, &f.dict, &f.body);
        let _ = parse_bytes(&again, Path::new("fuzz-input/file"), &opts);
    }
});
