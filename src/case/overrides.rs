//! Overrides (`--set key.path=value`, a study's `--over`): applied to the text of a case
//! file, in layers, before it is read.

/// One layer of overrides: applied together, so that their order does not matter (see
/// `apply_layers`); `origin` names where they came from in messages (`--set`, `--over`).
#[derive(Debug, Clone, PartialEq)]
pub struct OverrideLayer {
    /// The flag the overrides came from, e.g. `--set` or `--over`.
    pub origin: String,
    /// The overrides, `key.path=value`.
    pub sets: Vec<String>,
}

/// Why an override cannot be applied; its message is the rule the located error shows.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum OverrideRule {
    /// No `=` in the override.
    #[error("an override is written KEY=VALUE, e.g. beam.aspect_ratio=5")]
    NotKeyValue,
    /// Nothing before the `=`.
    #[error("the key is empty; write KEY=VALUE, e.g. beam.aspect_ratio=5")]
    EmptyKey,
    /// A key path of no step (parsed paths have one at least).
    #[error("empty key")]
    NoSegments,
    /// An index that is not `[digits]`.
    #[error("malformed index in `{part}`")]
    MalformedIndex {
        /// The step of the key path with the index, e.g. `layers[x]`.
        part: String,
    },
    /// A key path with an empty step (`beam..length`, `[0]`).
    #[error("empty key segment in `{path}`")]
    EmptySegment {
        /// The key path.
        path: String,
    },
    /// One key set twice in one layer.
    #[error("`{path}` is given twice ({origin} {first} and {origin} {set}): give each key once")]
    GivenTwice {
        /// The key path.
        path: String,
        /// The layer's flag.
        origin: String,
        /// The first override of the key, as given.
        first: String,
        /// The second one.
        set: String,
    },
    /// A step into a key whose value is not a table.
    #[error("`{key}` is not a table")]
    NotATable {
        /// The key.
        key: String,
    },
    /// An index into a key that is absent.
    #[error("there is no array `{key}` to index")]
    NoArray {
        /// The key.
        key: String,
    },
    /// An index past the end of an array.
    #[error("index {index} is out of range: `{key}` has {len} entries")]
    OutOfRange {
        /// The array's key.
        key: String,
        /// The index given.
        index: usize,
        /// The array's length.
        len: usize,
    },
    /// A value for a whole table of an array of tables.
    #[error("cannot set a whole table `{key}[{index}]`")]
    WholeTable {
        /// The array's key.
        key: String,
        /// The index given.
        index: usize,
    },
    /// A step into an entry of an array that is not an inline table.
    #[error("`{key}[{index}]` is not a table")]
    EntryNotATable {
        /// The array's key.
        key: String,
        /// The index given.
        index: usize,
    },
    /// An index into a key whose value is not an array.
    #[error("`{key}` is not an array")]
    NotAnArray {
        /// The key.
        key: String,
    },
    /// The case's text could not be edited (its TOML does not parse).
    #[error("{message}")]
    Unparsable {
        /// The TOML parser's message.
        message: String,
    },
}

/// Alternatives in the tables of an array (`beam.segments[i].`, ...): setting one key of
/// a pair removes the other from the same table.
const INDEXED_ALTERNATIVES: &[(&str, &[(&str, &str)])] = &[
    (
        "beam.segments[",
        &[("fraction", "length"), ("length", "fraction")],
    ),
    ("masses[", &[("position", "x"), ("x", "position")]),
    ("springs[", &[("position", "x"), ("x", "position")]),
];

/// Alternatives: setting the key on the left removes the keys on the right.
const ALTERNATIVES: &[(&str, &[&str])] = &[
    ("beam.length", &["beam.aspect_ratio"]),
    ("beam.aspect_ratio", &["beam.length"]),
    ("laminate.width", &["laminate.width_ratio"]),
    ("laminate.width_ratio", &["laminate.width"]),
    ("damping.modal_ratio", &["damping.rayleigh"]),
    ("damping.rayleigh", &["damping.modal_ratio"]),
    ("beam.max_frequency", &["beam.modes"]),
    ("beam.modes", &["beam.max_frequency"]),
    (
        "tip_mass.radius",
        &[
            "tip_mass.radius_ratio",
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.radius_ratio",
        &[
            "tip_mass.radius",
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.material",
        &[
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.mass",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
    (
        "tip_mass.offset",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
    (
        "tip_mass.rotary_inertia",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
];

/// Whether `doc` asks for saturation (then `gain` and `voltage_limit` coexist).
fn saturates(doc: &toml_edit::DocumentMut) -> bool {
    doc.get("control")
        .and_then(|c| c.get("saturate"))
        .and_then(|v| v.as_bool())
        .unwrap_or(false)
}

/// One step of a key path: a key and an optional array index (`layers[2]`).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Segment {
    pub(super) key: String,
    pub(super) index: Option<usize>,
}

pub(super) fn parse_path(path: &str) -> std::result::Result<Vec<Segment>, OverrideRule> {
    if path.is_empty() {
        return Err(OverrideRule::EmptyKey);
    }
    path.split('.')
        .map(|part| {
            let (key, index) = match part.split_once('[') {
                Some((key, rest)) => {
                    let malformed = || OverrideRule::MalformedIndex {
                        part: part.to_string(),
                    };
                    let digits = rest.strip_suffix(']').ok_or_else(malformed)?;
                    let index = digits.parse::<usize>().map_err(|_| malformed())?;
                    (key, Some(index))
                }
                None => (part, None),
            };
            if key.is_empty() {
                return Err(OverrideRule::EmptySegment {
                    path: path.to_string(),
                });
            }
            Ok(Segment {
                key: key.to_string(),
                index,
            })
        })
        .collect()
}

/// An override that could not be applied.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OverrideFailure {
    /// Its flag (`--set`).
    pub origin: String,
    /// The override as given.
    pub set: String,
    /// What is wrong (boxed: the failure travels up by `?`).
    pub rule: Box<OverrideRule>,
}

/// One parsed override.
struct Parsed<'a> {
    set: &'a str,
    path: String,
    segments: Vec<Segment>,
    /// `None`: remove the key.
    value: Option<toml_edit::Value>,
}

/// Applies layers of overrides to the text, in layer order. Within a layer the order of
/// the overrides does not matter:
///
/// 1. a key may be given only once per layer;
/// 2. setting one of a pair of alternatives (see `ALTERNATIVES`; `control.gain` ↔
///    `control.voltage_limit` unless saturation is on after the layer) removes the other
///    from the text *below* the layer (the file and earlier layers), never one set in
///    the same layer: giving both in one layer keeps both, and the case rules then say
///    whether that is valid (`gain` with `voltage_limit` needs `saturate = true`);
///    `control.law=none` likewise removes the gain settings below the layer;
/// 3. then values are set, tables before the keys inside them;
/// 4. last, `none` removes keys: `tip_mass=none` wins over `tip_mass.mass=…`.
///
/// A later layer (a sweep's `--over`) overrides an earlier one (`--set`) key by key.
pub(crate) fn apply_layers(
    text: &str,
    layers: &[OverrideLayer],
) -> std::result::Result<String, OverrideFailure> {
    if layers.iter().all(|l| l.sets.is_empty()) {
        return Ok(text.to_string());
    }
    let mut doc: toml_edit::DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| OverrideFailure {
                origin: String::new(),
                set: String::new(),
                rule: Box::new(OverrideRule::Unparsable {
                    message: e.to_string(),
                }),
            })?;
    for layer in layers {
        apply_layer(&mut doc, layer)?;
    }
    Ok(doc.to_string())
}

fn apply_layer(
    doc: &mut toml_edit::DocumentMut,
    layer: &OverrideLayer,
) -> std::result::Result<(), OverrideFailure> {
    let fail = |set: &str, rule: OverrideRule| OverrideFailure {
        origin: layer.origin.clone(),
        set: set.to_string(),
        rule: Box::new(rule),
    };
    let mut parsed: Vec<Parsed> = Vec::with_capacity(layer.sets.len());
    for set in &layer.sets {
        let (path, raw) = set
            .split_once('=')
            .ok_or_else(|| fail(set, OverrideRule::NotKeyValue))?;
        let path = path.trim();
        let raw = raw.trim();
        let segments = parse_path(path).map_err(|rule| fail(set, rule))?;
        if let Some(first) = parsed.iter().find(|p| p.path == path) {
            return Err(fail(
                set,
                OverrideRule::GivenTwice {
                    path: path.to_string(),
                    origin: layer.origin.clone(),
                    first: first.set.to_string(),
                    set: set.clone(),
                },
            ));
        }
        // `none` removes a key, except where it is a value of the key (`control.law`).
        let value = if raw == "none" && path != "control.law" {
            None
        } else {
            Some(
                raw.parse::<toml_edit::Value>()
                    .unwrap_or_else(|_| toml_edit::Value::from(raw)),
            )
        };
        parsed.push(Parsed {
            set,
            path: path.to_string(),
            segments,
            value,
        });
    }
    let in_layer = |key: &str| parsed.iter().any(|p| p.path == key);
    // Saturation after this layer decides whether gain and voltage_limit are alternatives.
    let saturated = match parsed.iter().find(|p| p.path == "control.saturate") {
        Some(p) => p.value.as_ref().and_then(|v| v.as_bool()).unwrap_or(false),
        None => saturates(doc),
    };
    let mut removals: Vec<String> = Vec::new();
    for p in parsed.iter().filter(|p| p.value.is_some()) {
        let is_none_law =
            p.path == "control.law" && p.value.as_ref().and_then(|v| v.as_str()) == Some("none");
        if is_none_law {
            // `control.law=none` takes no gain: drop the gain settings below it.
            removals.extend(
                ["control.gain", "control.voltage_limit", "control.saturate"].map(String::from),
            );
        }
        match p.path.as_str() {
            "control.gain" if !saturated => removals.push("control.voltage_limit".into()),
            "control.voltage_limit" if !saturated => removals.push("control.gain".into()),
            _ => {}
        }
        if let Some((_, others)) = ALTERNATIVES.iter().find(|(k, _)| *k == p.path) {
            removals.extend(others.iter().map(|o| o.to_string()));
        }
        // Alternatives inside array tables: a segment's `fraction` ↔ `length`, a mass's or
        // spring's `position` ↔ `x`.
        for (table, pairs) in INDEXED_ALTERNATIVES {
            let Some(rest) = p.path.strip_prefix(table) else {
                continue;
            };
            let Some((index, key)) = rest.split_once("].") else {
                continue;
            };
            for (a, b) in pairs.iter() {
                if key == *a {
                    removals.push(format!("{table}{index}].{b}"));
                }
            }
        }
    }
    for key in &removals {
        if !in_layer(key) {
            let Ok(segs) = parse_path(key) else { continue };
            // The alternative may be absent: nothing to remove then.
            let _ = set_path(doc.as_table_mut(), &segs, None);
        }
    }
    // Values first, shallow keys before deep ones; removals last.
    let mut order: Vec<&Parsed> = parsed.iter().collect();
    order.sort_by_key(|p| (p.value.is_none(), p.segments.len()));
    for p in order {
        set_path(doc.as_table_mut(), &p.segments, p.value.clone())
            .map_err(|rule| fail(p.set, rule))?;
    }
    Ok(())
}

fn set_path(
    table: &mut dyn toml_edit::TableLike,
    segments: &[Segment],
    value: Option<toml_edit::Value>,
) -> std::result::Result<(), OverrideRule> {
    let (first, rest) = segments.split_first().ok_or(OverrideRule::NoSegments)?;
    match (first.index, rest.is_empty()) {
        (None, true) => {
            match value {
                Some(v) => {
                    table.insert(&first.key, toml_edit::Item::Value(v));
                }
                None => {
                    table.remove(&first.key);
                }
            }
            Ok(())
        }
        (None, false) => {
            if !table.contains_key(&first.key) {
                if value.is_none() {
                    return Ok(());
                }
                let mut child = toml_edit::Table::new();
                child.set_implicit(true);
                table.insert(&first.key, toml_edit::Item::Table(child));
            }
            let child = table
                .get_mut(&first.key)
                .and_then(|item| item.as_table_like_mut())
                .ok_or_else(|| OverrideRule::NotATable {
                    key: first.key.clone(),
                })?;
            set_path(child, rest, value)
        }
        (Some(i), _) => {
            let item = table
                .get_mut(&first.key)
                .ok_or_else(|| OverrideRule::NoArray {
                    key: first.key.clone(),
                })?;
            match item {
                toml_edit::Item::ArrayOfTables(array) => {
                    let len = array.len();
                    let child = array.get_mut(i).ok_or_else(|| OverrideRule::OutOfRange {
                        key: first.key.clone(),
                        index: i,
                        len,
                    })?;
                    if rest.is_empty() {
                        return Err(OverrideRule::WholeTable {
                            key: first.key.clone(),
                            index: i,
                        });
                    }
                    set_path(child, rest, value)
                }
                toml_edit::Item::Value(toml_edit::Value::Array(array)) => {
                    let len = array.len();
                    if i >= len {
                        return Err(OverrideRule::OutOfRange {
                            key: first.key.clone(),
                            index: i,
                            len,
                        });
                    }
                    if rest.is_empty() {
                        match value {
                            Some(v) => {
                                array.replace(i, v);
                            }
                            None => {
                                array.remove(i);
                            }
                        }
                        return Ok(());
                    }
                    let child = array
                        .get_mut(i)
                        .and_then(|v| v.as_inline_table_mut())
                        .ok_or_else(|| OverrideRule::EntryNotATable {
                            key: first.key.clone(),
                            index: i,
                        })?;
                    set_path(child, rest, value)
                }
                _ => Err(OverrideRule::NotAnArray {
                    key: first.key.clone(),
                }),
            }
        }
    }
}

/// The override that set `key` (or a table containing it, or a key inside it) as
/// `(origin, set)`, the latest layer first.
pub(super) fn override_for(layers: &[OverrideLayer], key: &str) -> Option<(String, String)> {
    layers.iter().rev().find_map(|layer| {
        layer
            .sets
            .iter()
            .rev()
            .find(|set| {
                let path = set.split('=').next().unwrap_or("").trim();
                !path.is_empty()
                    && (key == path
                        || key.starts_with(&format!("{path}."))
                        || key.starts_with(&format!("{path}["))
                        || path.starts_with(&format!("{key}."))
                        || path.starts_with(&format!("{key}[")))
            })
            .map(|set| (layer.origin.clone(), set.clone()))
    })
}
