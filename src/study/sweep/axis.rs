//! Sweep axes: `KEY=start:stop:step` (inclusive of `stop` within round-off), or a list
//! `KEY=a,b,c`; the special axis `tip_mass=off,on` removes or keeps the case's tip mass.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Most points a sweep may have (a typo like `0:1e6:1` should not run for days).
pub const MAX_POINTS: usize = 1_000_000;

/// One value of an axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AxisValue {
    /// A number.
    Number(f64),
    /// A word (`euler-bernoulli`, `on`).
    Word(String),
}

impl AxisValue {
    /// As written into overrides and CSV cells: shortest round-trip form.
    pub fn text(&self) -> String {
        match self {
            AxisValue::Number(v) => format!("{v}"),
            AxisValue::Word(w) => w.clone(),
        }
    }

    /// The number, if it is one.
    pub fn number(&self) -> Option<f64> {
        match self {
            AxisValue::Number(v) => Some(*v),
            AxisValue::Word(_) => None,
        }
    }
}

/// A swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Case key path (`beam.aspect_ratio`) or `tip_mass`.
    pub key: String,
    /// Its values, in sweep order.
    pub values: Vec<AxisValue>,
}

/// The key of the tip-mass axis.
pub const TIP_MASS_AXIS: &str = "tip_mass";

impl Axis {
    /// Parses `KEY=start:stop:step` or `KEY=a,b,c`.
    pub fn parse(spec: &str) -> Result<Axis> {
        let bad = |rule: String| Error::invalid_key(format!("--over {spec}"), rule);
        let (key, values) = spec
            .split_once('=')
            .ok_or_else(|| bad("write KEY=start:stop:step or KEY=a,b,c".into()))?;
        let key = key.trim().to_string();
        if key.is_empty() {
            return Err(bad("empty key".into()));
        }
        let values = values.trim();
        let parsed = if values.contains(':') {
            let parts: Vec<&str> = values.split(':').collect();
            let numbers: Vec<f64> = parts
                .iter()
                .map(|p| p.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| bad("a range is start:stop:step with three numbers".into()))?;
            let [start, stop, step] = numbers[..] else {
                return Err(bad("a range is start:stop:step with three numbers".into()));
            };
            if !(start.is_finite() && stop.is_finite() && step.is_finite())
                || step <= 0.0
                || stop < start
            {
                return Err(bad(
                    "a range needs finite start ≤ stop and a step > 0".into()
                ));
            }
            let count = ((stop - start) / step * (1.0 + 1e-12) + 1e-9).floor() as usize + 1;
            if count > MAX_POINTS {
                return Err(bad(format!("{count} values are more than {MAX_POINTS}")));
            }
            // start + i·step, rounded to 12 significant digits of the range's magnitude so
            // that 5:50:0.5 gives 5.5, not 5.500000000000001, and −0.3:0.3:0.1 gives 0 (the
            // value is also the CSV cell and the override).
            let magnitude = start.abs().max(stop.abs());
            (0..count)
                .map(|i| AxisValue::Number(round_to(start + i as f64 * step, magnitude, 12)))
                .collect()
        } else {
            split_outside_brackets(values)
                .ok_or_else(|| bad("unbalanced brackets: a list value is [a, b]".into()))?
                .into_iter()
                .map(|v| {
                    let v = v.trim();
                    match v.parse::<f64>() {
                        Ok(number) if number.is_finite() => AxisValue::Number(number),
                        _ => AxisValue::Word(v.to_string()),
                    }
                })
                .collect::<Vec<_>>()
        };
        if parsed.is_empty()
            || parsed
                .iter()
                .any(|v| matches!(v, AxisValue::Word(w) if w.is_empty()))
        {
            return Err(bad("empty value".into()));
        }
        if key == TIP_MASS_AXIS
            && parsed
                .iter()
                .any(|v| !matches!(v, AxisValue::Word(w) if w == "on" || w == "off"))
        {
            return Err(bad("the tip_mass axis takes the values off and on".into()));
        }
        Ok(Axis {
            key,
            values: parsed,
        })
    }

    /// The override that sets this axis to `value` (`None`: keep the case as it is).
    pub(super) fn override_for(&self, value: &AxisValue) -> Option<String> {
        if self.key == TIP_MASS_AXIS {
            return match value {
                AxisValue::Word(w) if w == "off" => Some("tip_mass=none".into()),
                _ => None,
            };
        }
        let text = match value {
            AxisValue::Word(w) if w == "true" || w == "false" => w.clone(),
            // A TOML array (`[2500, 1000]`, one gain per channel) as it is.
            AxisValue::Word(w) if w.starts_with('[') && w.ends_with(']') => w.clone(),
            // Quote other words so that `none` stays a value and not a removal.
            AxisValue::Word(w) => format!("\"{w}\""),
            // Large magnitudes in exponent form (plain digits would overflow TOML integers).
            AxisValue::Number(v) if v.abs() >= 1e15 => format!("{v:e}"),
            AxisValue::Number(_) => value.text(),
        };
        Some(format!("{}={text}", self.key))
    }
}

/// `a,b,[c,d]` split at the commas outside brackets: `["a", "b", "[c,d]"]`; `None` when
/// the brackets do not balance.
fn split_outside_brackets(text: &str) -> Option<Vec<&str>> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0usize);
    for (i, c) in text.char_indices() {
        match c {
            '[' => depth += 1,
            ']' if depth == 0 => return None,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    (depth == 0).then_some(parts)
}

/// `value` rounded to `digits` significant digits of `magnitude`.
fn round_to(value: f64, magnitude: f64, digits: i32) -> f64 {
    if magnitude == 0.0 {
        return value;
    }
    let scale = 10f64.powi(digits - 1 - magnitude.log10().floor() as i32);
    let rounded = (value * scale).round() / scale;
    if rounded == 0.0 {
        0.0 // no −0
    } else {
        rounded
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_the_stop_and_round_cleanly() {
        let a = Axis::parse("beam.aspect_ratio=5:50:0.5").unwrap();
        assert_eq!(a.values.len(), 91);
        assert_eq!(a.values[1], AxisValue::Number(5.5));
        assert_eq!(a.values[90], AxisValue::Number(50.0));
        let z = Axis::parse("x=-0.3:0.3:0.1").unwrap();
        assert_eq!(z.values.len(), 7);
        assert_eq!(z.values[3], AxisValue::Number(0.0));
        assert_eq!(z.values[4], AxisValue::Number(0.1));
        assert_eq!(
            Axis::parse("x=1,2.5,three").unwrap().values[2],
            AxisValue::Word("three".into())
        );
        for bad in [
            "x",
            "x=1:2",
            "x=2:1:1",
            "x=1:2:0",
            "tip_mass=yes",
            "=1,2",
            "x=1,,2",
        ] {
            assert!(Axis::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn list_values_keep_their_commas() {
        let a = Axis::parse("control.gain=[2500,1000], [1000,2500],3000").unwrap();
        assert_eq!(
            a.values,
            vec![
                AxisValue::Word("[2500,1000]".into()),
                AxisValue::Word("[1000,2500]".into()),
                AxisValue::Number(3000.0)
            ]
        );
        assert_eq!(
            a.override_for(&a.values[1]).as_deref(),
            Some("control.gain=[1000,2500]")
        );
        for bad in ["x=2500,1000]", "x=[2500,1000", "x=[1,[2]],3]"] {
            assert!(Axis::parse(bad).is_err(), "{bad}");
        }
    }
}
