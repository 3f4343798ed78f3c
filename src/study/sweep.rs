//! Parameter sweeps: a grid of case overrides, each point simulated (or compared across
//! theories), in parallel, deterministic whatever the thread count, sliceable into shards.
//!
//! An axis is `KEY=start:stop:step` (inclusive of `stop` within round-off), or a list
//! `KEY=a,b,c`. Several axes make a grid, the first axis varying slowest. The special axis
//! `tip_mass=off,on` removes or keeps the case's tip mass.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::closed_loop::Verdict;
use crate::analysis::response::simulate;
use crate::case::Case;
use crate::control::{ControlLaw, Gain};
use crate::element::Theory;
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
        let bad = |rule: String| Error::invalid(format!("--over {spec}"), rule);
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
    fn override_for(&self, value: &AxisValue) -> Option<String> {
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

/// What each point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Compare {
    /// The case as it is.
    Nothing,
    /// Both theories, each with its own law calibrated to the case's voltage limit.
    Theory,
}

/// A sweep: axes and what to compare.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// The axes, slowest first.
    pub axes: Vec<Axis>,
    /// What each point computes.
    pub compare: Compare,
}

/// A slice of a sweep: shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(spec: &str) -> Result<Shard> {
        let bad = || {
            Error::invalid(
                format!("--shard {spec}"),
                "write K/N with 1 ≤ K ≤ N, e.g. 3/8",
            )
        };
        let (k, n) = spec.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The contiguous block of point indices of this shard among `total` points.
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        let start = total * (self.index - 1) / self.count;
        let end = total * self.index / self.count;
        start..end
    }
}

/// The summary of one simulation at a point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Gain used.
    pub gain: f64,
    /// Peak |V| (V).
    pub peak_voltage: f64,
    /// Time of the peak voltage (s).
    #[serde(default)]
    pub peak_time: f64,
    /// Frequency (Hz) of the closed-loop mode that carries the peak voltage
    /// ([`Simulation::peak_voltage_frequency`](crate::analysis::response::Simulation)).
    #[serde(default)]
    pub peak_frequency: Option<f64>,
    /// On a beam of several channels, the channel (from 1 at `x = 0`) whose voltage carries
    /// the peak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_channel: Option<usize>,
    /// 2 % settling time (s), if settled.
    pub settling_time: Option<f64>,
    /// Asymptotically stable.
    pub stable: bool,
    /// The stability verdict (asymptotically stable, marginal, unstable or undecided).
    pub verdict: Verdict,
    /// Largest closed-loop real part (1/s).
    pub max_real_part: f64,
}

/// What a point gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// The case as it is.
    Single(Summary),
    /// Both theories.
    Compared {
        /// Euler–Bernoulli beam, Euler–Bernoulli law.
        euler_bernoulli: Summary,
        /// Timoshenko beam, Timoshenko law.
        timoshenko: Summary,
    },
    /// A numerical failure at this point (reported, not fatal).
    Failed(String),
    /// The point was refused before running: its case is invalid or exceeds a resource
    /// limit (reported, not fatal).
    Refused(String),
}

impl Outcome {
    /// Whether the point gave a result.
    pub fn is_ok(&self) -> bool {
        !matches!(self, Outcome::Failed(_) | Outcome::Refused(_))
    }

    /// The `status` cell: `ok`, `failed: …` or `refused: …`.
    pub fn status(&self) -> String {
        match self {
            Outcome::Failed(reason) => format!("failed: {reason}"),
            Outcome::Refused(reason) => format!("refused: {reason}"),
            _ => "ok".into(),
        }
    }
}

/// One row of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Index of the point in the whole (unsharded) grid.
    pub index: usize,
    /// Axis values, in axis order.
    pub values: Vec<AxisValue>,
    /// Whether the point's case has a tip mass.
    pub tip_mass: bool,
    /// The result.
    pub outcome: Outcome,
}

impl PointResult {
    /// `settling_time_euler_bernoulli / settling_time_timoshenko`, when both settled.
    pub fn settling_ratio(&self) -> Option<f64> {
        match &self.outcome {
            Outcome::Compared {
                euler_bernoulli,
                timoshenko,
            } => Some(euler_bernoulli.settling_time? / timoshenko.settling_time?),
            _ => None,
        }
    }
}

/// The result of a sweep (or of one shard of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// What was swept.
    pub spec: SweepSpec,
    /// Points in the whole grid.
    pub total_points: usize,
    /// The shard computed, if not all.
    pub shard: Option<Shard>,
    /// Rows in grid order.
    pub rows: Vec<PointResult>,
    /// [`Case::fingerprint`] of the base case (with the program version): shards of one
    /// sweep must agree on it to be merged. Empty in files written before it existed.
    #[serde(default)]
    pub base_case: String,
    /// Whether the base case's beam has several channels (then `sweep.csv` has a
    /// `peak_channel` column in every shard, whatever its points gave).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub several_channels: bool,
}

impl SweepResult {
    /// Points that gave no result (failed or refused).
    pub fn failed_points(&self) -> usize {
        self.rows.iter().filter(|r| !r.outcome.is_ok()).count()
    }
}

impl SweepSpec {
    /// Number of grid points.
    pub fn total_points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Axis values of point `index` (first axis slowest).
    pub fn point(&self, index: usize) -> Vec<AxisValue> {
        let mut rest = index;
        let mut values = vec![AxisValue::Number(0.0); self.axes.len()];
        for (i, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            values[i] = axis.values[rest % n].clone();
            rest /= n;
        }
        values
    }

    /// Checks the spec: at least one axis, no key twice, not too many points.
    pub fn validate(&self) -> Result<()> {
        if self.axes.is_empty() {
            return Err(Error::invalid(
                "--over",
                "give at least one axis, e.g. --over beam.aspect_ratio=5:50:0.5",
            ));
        }
        for (i, a) in self.axes.iter().enumerate() {
            if self.axes[..i].iter().any(|b| b.key == a.key) {
                return Err(Error::invalid(
                    format!("--over {}", a.key),
                    "the key is swept twice",
                ));
            }
            if self.compare == Compare::Theory && (a.key == "beam.theory" || a.key == "control.law")
            {
                return Err(Error::invalid(
                    format!("--over {}", a.key),
                    "--compare theory sets the theory and the law itself",
                ));
            }
        }
        let total = self
            .axes
            .iter()
            .try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()))
            .unwrap_or(usize::MAX);
        if total > MAX_POINTS {
            return Err(Error::invalid(
                "--over",
                format!("{total} points are more than {MAX_POINTS}"),
            ));
        }
        Ok(())
    }
}

/// The case at a point: the axis overrides applied to `base`.
pub fn case_at(base: &Case, spec: &SweepSpec, values: &[AxisValue]) -> Result<Case> {
    let mut overrides: Vec<String> = spec
        .axes
        .iter()
        .zip(values)
        .filter_map(|(axis, value)| axis.override_for(value))
        .collect();
    // Removing the tip mass goes last, so that a `tip_mass.*` axis cannot re-create it.
    overrides.sort_by_key(|o| o == "tip_mass=none");
    if spec
        .axes
        .iter()
        .zip(values)
        .any(|(a, v)| a.key == TIP_MASS_AXIS && v.text() == "on")
        && base.tip_mass.is_none()
    {
        return Err(Error::invalid(
            "--over tip_mass",
            "the case has no [tip_mass] to keep for tip_mass=on",
        ));
    }
    base.with_overrides_from("--over", &overrides)
}

/// The case with the beam of `theory` and the law designed for it.
pub fn with_theory(case: &Case, theory: Theory) -> Result<Case> {
    let law = ControlLaw::designed_for(theory);
    case.with_overrides(&[
        format!("beam.theory=\"{}\"", theory.key()),
        format!("control.law=\"{}\"", law.key()),
    ])
}

/// Simulates one case, summary only.
pub fn summarise(case: &Case) -> Result<Summary> {
    case.check(case.closed_loop_work())?;
    let model = case.model()?;
    let mut options = case.response;
    options.record_history = false;
    let sim = simulate(&model, &case.controller, &options)?;
    Ok(Summary {
        gain: sim.gain,
        peak_voltage: sim.peak_voltage,
        peak_time: sim.peak_voltage_time,
        peak_frequency: sim.peak_voltage_frequency,
        peak_channel: sim.peak_voltage_channel,
        settling_time: sim.settling_time,
        stable: sim.stability.stable,
        verdict: sim.stability.verdict,
        max_real_part: sim.stability.max_real_part,
    })
}

fn evaluate(case: &Case, compare: Compare) -> Result<Outcome> {
    let outcome = match compare {
        Compare::Nothing => summarise(case).map(Outcome::Single),
        Compare::Theory => {
            if let Gain::Fixed(_) = case.controller.gain {
                return Err(Error::invalid(
                    "control",
                    "--compare theory calibrates each theory's gain: give voltage_limit, not gain",
                ));
            }
            let eb = with_theory(case, Theory::EulerBernoulli)?;
            let t = with_theory(case, Theory::Timoshenko)?;
            summarise(&eb).and_then(|e| {
                summarise(&t).map(|t| Outcome::Compared {
                    euler_bernoulli: e,
                    timoshenko: t,
                })
            })
        }
    };
    Ok(outcome_of(outcome))
}

/// A point's result or why it has none: numerical trouble is `failed`, an input error (an
/// invalid case, a resource limit) `refused`.
fn outcome_of(result: Result<Outcome>) -> Outcome {
    match result {
        Ok(o) => o,
        Err(e) => match e.numerical_reason() {
            Some(reason) => Outcome::Failed(reason),
            None => Outcome::Refused(point_reason(&e)),
        },
    }
}

/// The status cell of a run that gave no result: `failed: …` (numerical) or `refused: …`
/// (input, resource limit).
pub fn status_of_error(error: &Error) -> String {
    match error.numerical_reason() {
        Some(reason) => format!("failed: {reason}"),
        None => format!("refused: {}", point_reason(error)),
    }
}

/// An input error in one line, without the file's location (the point's row says where).
fn point_reason(error: &Error) -> String {
    match error {
        Error::Case(c) => match &c.key {
            Some(key) => format!("{key}: {}", c.rule),
            None => c.rule.clone(),
        },
        other => other.to_string(),
    }
}

/// Runs `evaluate` on one point, turning a panic into a failed point (so that one point
/// cannot take the others down).
fn evaluate_guarded(case: &Case, compare: Compare) -> Outcome {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| evaluate(case, compare))) {
        Ok(result) => outcome_of(result),
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Outcome::Failed(format!("internal error: {message}"))
        }
    }
}

/// Runs the sweep (or one shard of it) in parallel on rayon's pool; `tick` is called once
/// per finished point (for a progress bar). The rows come out in grid order whatever the
/// number of threads. Sweeps check `interrupted` between points and stop early if it is set.
pub fn run_sweep(
    base: &Case,
    spec: &SweepSpec,
    shard: Option<Shard>,
    tick: &(dyn Fn() + Sync),
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<SweepResult> {
    spec.validate()?;
    let total = spec.total_points();
    let range = shard.map_or(0..total, |s| s.range(total));
    // Resolve every point's case first. A point whose case is invalid is refused (its row
    // says why); when no point at all is valid, the sweep itself is the input error.
    let cases: Vec<(usize, Vec<AxisValue>, Result<Case>)> = range
        .map(|index| {
            let values = spec.point(index);
            let case = case_at(base, spec, &values);
            (index, values, case)
        })
        .collect();
    if !cases.is_empty() && cases.iter().all(|(_, _, c)| c.is_err()) {
        let (_, _, first) = cases.into_iter().next().expect("not empty");
        return Err(first.expect_err("all points failed"));
    }
    let rows: Vec<Result<PointResult>> = cases
        .into_par_iter()
        .map(|(index, values, case)| {
            if interrupted() {
                return Err(Error::Interrupted);
            }
            let (tip_mass, outcome) = match &case {
                Ok(case) => (
                    case.tip_mass.is_some(),
                    evaluate_guarded(case, spec.compare),
                ),
                Err(e) => (base.tip_mass.is_some(), Outcome::Refused(point_reason(e))),
            };
            tick();
            Ok(PointResult {
                index,
                values,
                tip_mass,
                outcome,
            })
        })
        .collect();
    Ok(SweepResult {
        spec: spec.clone(),
        total_points: total,
        shard,
        rows: rows.into_iter().collect::<Result<_>>()?,
        base_case: base.fingerprint(),
        several_channels: base
            .layout
            .channel_groups()
            .is_ok_and(|groups| groups.len() > 1),
    })
}

/// Joins shard results into the whole sweep, checking that they belong together and cover
/// every point exactly once.
pub fn merge(parts: Vec<SweepResult>) -> Result<SweepResult> {
    let several_channels = parts.iter().any(|p| p.several_channels);
    let first = parts
        .first()
        .ok_or_else(|| Error::invalid("merge", "give at least one shard directory"))?;
    let (spec, total) = (first.spec.clone(), first.total_points);
    let base_case = first.base_case.clone();
    let mut rows: Vec<Option<PointResult>> = vec![None; total];
    for (number, part) in parts.iter().enumerate() {
        if part.spec != spec || part.total_points != total {
            return Err(Error::invalid(
                "merge",
                format!(
                    "shard {} of the list comes from a different sweep than shard 1 (axes or \
                     comparison differ)",
                    number + 1
                ),
            ));
        }
        if part.base_case != base_case {
            return Err(Error::invalid(
                "merge",
                format!(
                    "shard {} of the list was made from a different base case or program \
                     version than shard 1 (fingerprint {} against {}): run every shard with \
                     the same case file, the same --set overrides and the same smartbeam",
                    number + 1,
                    fingerprint_text(&part.base_case),
                    fingerprint_text(&base_case)
                ),
            ));
        }
        for row in &part.rows {
            let slot = rows.get_mut(row.index).ok_or_else(|| {
                Error::invalid("merge", format!("point {} is outside the sweep", row.index))
            })?;
            if slot.is_some() {
                return Err(Error::invalid(
                    "merge",
                    format!("point {} appears in two shards", row.index),
                ));
            }
            *slot = Some(row.clone());
        }
    }
    let missing: Vec<usize> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_none())
        .map(|(i, _)| i)
        .collect();
    if !missing.is_empty() {
        return Err(Error::invalid(
            "merge",
            format!(
                "{} of {total} points are missing (first: {}); a shard is absent",
                missing.len(),
                missing[0]
            ),
        ));
    }
    Ok(SweepResult {
        spec,
        total_points: total,
        shard: None,
        rows: rows.into_iter().map(|r| r.expect("checked")).collect(),
        base_case,
        several_channels,
    })
}

fn fingerprint_text(fingerprint: &str) -> &str {
    if fingerprint.is_empty() {
        "none (an older sweep.json)"
    } else {
        fingerprint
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

    #[test]
    fn shards_partition_the_points() {
        for total in [0usize, 1, 7, 91, 182] {
            for count in 1..=9 {
                let mut seen = Vec::new();
                for index in 1..=count {
                    seen.extend(Shard { index, count }.range(total));
                }
                assert_eq!(seen, (0..total).collect::<Vec<_>>());
            }
        }
        assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err());
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
    }

    #[test]
    fn tip_mass_off_stays_off_whatever_the_axis_order() {
        let base = crate::case::parse(
            include_str!("../../cases/paper.toml"),
            std::path::Path::new("p.toml"),
            &[],
        )
        .unwrap();
        let spec = SweepSpec {
            axes: vec![
                Axis::parse("tip_mass=off,on").unwrap(),
                Axis::parse("tip_mass.mass=0.01").unwrap(),
            ],
            compare: Compare::Nothing,
        };
        assert!(case_at(&base, &spec, &spec.point(0))
            .unwrap()
            .tip_mass
            .is_none());
        let on = case_at(&base, &spec, &spec.point(1)).unwrap();
        assert_eq!(on.tip_mass.unwrap().mass, 0.01);
        // Booleans stay booleans.
        let saturate = SweepSpec {
            axes: vec![Axis::parse("control.saturate=false").unwrap()],
            compare: Compare::Nothing,
        };
        assert!(case_at(&base, &saturate, &saturate.point(0)).is_ok());
    }

    #[test]
    fn grid_points_vary_the_first_axis_slowest() {
        let spec = SweepSpec {
            axes: vec![
                Axis::parse("a=1,2").unwrap(),
                Axis::parse("tip_mass=off,on").unwrap(),
            ],
            compare: Compare::Nothing,
        };
        assert_eq!(spec.total_points(), 4);
        assert_eq!(
            spec.point(1),
            vec![AxisValue::Number(1.0), AxisValue::Word("on".into())]
        );
        assert_eq!(
            spec.point(2),
            vec![AxisValue::Number(2.0), AxisValue::Word("off".into())]
        );
    }
}
