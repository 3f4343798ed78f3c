//! Reading a case: the file's bytes as UTF-8 text, its TOML syntax, the layers of
//! overrides applied to the text, and the result read into the schema. Every error is
//! located (the file, the key, line and column, or the override).

use std::path::Path;

use toml::de::DeTable;

use super::locate::{case_error, line_column, locate_key, override_error};
use super::overrides::{apply_layers, OverrideLayer};
use super::schema::{expected_in_words, CaseInput};
use crate::error::{CaseError, Error, Result};

/// The text of the case file at `path`: an error if it cannot be read or is not UTF-8
/// (pointing at the first byte that is not).
pub(super) fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| {
        Error::Case(Box::new(CaseError {
            file: path.to_path_buf(),
            key: None,
            location: None,
            span: None,
            source: String::new(),
            rule: format!("cannot read the case file: {e}"),
            from_override: None,
        }))
    })?;
    String::from_utf8(bytes).map_err(|e| {
        // Point at the first byte that is not UTF-8 (the text before it is).
        let valid = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(&bytes[..valid]).into_owned();
        let (line, column) = line_column(&before, before.len());
        Error::Case(Box::new(CaseError {
            file: path.to_path_buf(),
            key: None,
            location: Some((line, column)),
            span: None,
            source: String::new(),
            rule: format!(
                "the case file is not UTF-8 text: byte 0x{:02x} at line {line}, column {column}",
                bytes[valid]
            ),
            from_override: None,
        }))
    })
}

/// The case's `text` (from `file`, named in messages) with `layers` of overrides applied,
/// read into the schema: syntax errors are reported against the file as written, errors of
/// an override on the override, unknown keys and wrong types at their key.
pub(super) fn read_input(text: &str, file: &Path, layers: &[OverrideLayer]) -> Result<CaseInput> {
    // Syntax errors are reported against the file as written.
    if let Err(e) = DeTable::parse(text) {
        return Err(case_error(
            file,
            text,
            None,
            e.span(),
            e.message().to_string(),
        ));
    }
    let edited = apply_layers(text, layers).map_err(|e| {
        let key = e
            .set
            .split_once('=')
            .map(|(k, _)| k.trim())
            .filter(|k| !k.is_empty())
            .map(str::to_string);
        override_error(file, key, e.rule.to_string(), &e.origin, &e.set, false)
    })?;
    let deserializer = toml::Deserializer::parse(&edited).map_err(|e| {
        // Overrides write valid TOML; an error here is the file's.
        case_error(file, text, None, None, e.message().to_string())
    })?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.into_inner();
        let key = (key != "." && !key.is_empty()).then_some(key);
        let rule = expected_in_words(inner.message());
        // A span in the edited text is the file's only when no override rewrote it.
        let span = inner.span().filter(|_| layers.is_empty());
        locate_key(file, text, layers, key, span, rule)
    })
}
