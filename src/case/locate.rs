//! Locating errors: a rule broken by a case, shown at its key in the file (line, column
//! and span) or on the override that set it.

use std::ops::Range;
use std::path::Path;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::keys::key_of;
use super::overrides::{override_for, parse_path, OverrideLayer};
use crate::error::{CaseError, Error, LayerField, Quantity};

pub(super) fn locate_error(
    error: Error,
    file: &Path,
    text: &str,
    layers: &[OverrideLayer],
) -> Error {
    match error {
        Error::Invalid { quantity, rule } => {
            locate_key(file, text, layers, Some(key_of(&quantity)), None, rule)
        }
        other => other,
    }
}

/// An error about `key`: shown on the override that set it, if one did; else at the key in
/// the file as written (`span` when the caller has it), or unlocated.
pub(super) fn locate_key(
    file: &Path,
    text: &str,
    layers: &[OverrideLayer],
    key: Option<String>,
    span: Option<Range<usize>>,
    rule: String,
) -> Error {
    if let Some((origin, set)) = key.as_deref().and_then(|k| override_for(layers, k)) {
        return override_error(file, key, rule, &origin, &set, true);
    }
    let span = span.or_else(|| key.as_deref().and_then(|k| find_span(text, k)));
    case_error(file, text, key, span, rule)
}

/// An error shown on the override itself (`--set beam.elements=0`), not on a rewritten file.
pub(super) fn override_error(
    file: &Path,
    key: Option<String>,
    rule: String,
    origin: &str,
    set: &str,
    on_value: bool,
) -> Error {
    let source = format!("{origin} {set}");
    let start = origin.len() + 1;
    let span = match set.find('=') {
        Some(eq) if on_value && eq + 1 < set.len() => start + eq + 1..source.len(),
        _ => start..source.len().max(start + 1),
    };
    Error::Case(Box::new(CaseError {
        file: file.to_path_buf(),
        key,
        location: None,
        span: Some(span),
        source: source.clone(),
        rule,
        from_override: Some(source),
    }))
}

/// An asymmetric stack is reported on the upper layer of a mirrored pair; if an override
/// changed only the lower one, blame that one instead (the rule names both).
pub(super) fn blame_changed_mirror(error: Error, count: usize, layers: &[OverrideLayer]) -> Error {
    let Error::Invalid { quantity, rule } = &error else {
        return error;
    };
    let &Quantity::Layer {
        index: j,
        field: LayerField::Whole,
    } = quantity
    else {
        return error;
    };
    if rule.contains("symmetric") && j < count {
        let mirror = Quantity::Layer {
            index: count - 1 - j,
            field: LayerField::Whole,
        };
        if override_for(layers, &key_of(quantity)).is_none()
            && override_for(layers, &key_of(&mirror)).is_some()
        {
            return Error::invalid(mirror, rule.clone());
        }
    }
    error
}

pub(super) fn case_error(
    file: &Path,
    text: &str,
    key: Option<String>,
    span: Option<Range<usize>>,
    rule: String,
) -> Error {
    let location = span.as_ref().map(|s| line_column(text, s.start));
    Error::Case(Box::new(CaseError {
        file: file.to_path_buf(),
        key,
        location,
        span,
        source: text.to_string(),
        rule,
        from_override: None,
    }))
}

/// 1-based line and column (in characters) of byte offset `offset`.
pub(super) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The span of the value at `key` (or of its longest existing prefix).
fn find_span(text: &str, key: &str) -> Option<Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let segments = parse_path(key).ok()?;
    let mut best: Option<Range<usize>> = None;
    let mut table: &DeTable = root.get_ref();
    for (n, segment) in segments.iter().enumerate() {
        let Some((name, value)) = lookup(table, &segment.key) else {
            break;
        };
        let mut value: &Spanned<DeValue> = value;
        best = Some(if n + 1 == segments.len() && segment.index.is_none() {
            value.span()
        } else {
            name.span()
        });
        if let Some(i) = segment.index {
            let Some(item) = value.get_ref().as_array().and_then(|a| a.get(i)) else {
                break;
            };
            value = item;
            best = Some(value.span());
        }
        match value.get_ref().as_table() {
            Some(t) => table = t,
            None => break,
        }
    }
    best.filter(|s| s.end > s.start || s.start > 0)
}

fn lookup<'a, 'i>(
    table: &'a DeTable<'i>,
    key: &str,
) -> Option<(
    &'a Spanned<toml::de::DeString<'i>>,
    &'a Spanned<DeValue<'i>>,
)> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key)
}
