//! Fuzz target: the case parser on arbitrary text, with optional overrides.
//!
//! The input is a case file; if it contains a line `%%`, the lines after it are `--set`
//! overrides, applied to an accepted case with `Case::with_set`. Property: `Case::from_toml`
//! and `with_set` return (a case or an error) and never panic; an accepted case gives a
//! resource estimate without panicking, and an error renders.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (case_text, overrides) = match text.split_once("\n%%\n") {
        Some((case, sets)) => (case, sets.lines().map(str::to_string).collect()),
        None => (text, Vec::new()),
    };
    let case = smartbeam::Case::from_toml(case_text, "fuzz.toml");
    let case = match case {
        Ok(case) if !overrides.is_empty() => case.with_set("--set", &overrides),
        other => other,
    };
    match case {
        Ok(case) => {
            let _ = case.check(case.closed_loop_work());
            let _ = case.fingerprint();
        }
        Err(error) => {
            let _ = error.to_string();
        }
    }
});
