//! Fuzz target: the case parser on arbitrary text, with optional overrides.
//!
//! The input is a case file; if it contains a line `%%`, the lines after it are `--set`
//! overrides. Property: `case::parse` returns (a case or an error) and never panics; an
//! accepted case gives a resource estimate without panicking, and an error renders.

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (case_text, overrides) = match text.split_once("\n%%\n") {
        Some((case, sets)) => (case, sets.lines().map(str::to_string).collect()),
        None => (text, Vec::new()),
    };
    match smartbeam::case::parse(case_text, Path::new("fuzz.toml"), &overrides) {
        Ok(case) => {
            let _ = case.check(case.closed_loop_work());
            let _ = case.fingerprint();
        }
        Err(error) => {
            let _ = error.to_string();
        }
    }
});
