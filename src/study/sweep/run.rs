//! Running a sweep: the case at each point, its simulation (or both theories'), failures
//! and refusals as rows, the points in parallel on rayon's pool.

use rayon::prelude::*;

use super::axis::{AxisValue, TIP_MASS_AXIS};
use super::result::{Outcome, PointResult, Summary, SweepResult};
use super::spec::{Compare, Shard, SweepSpec};
use crate::analysis::response::simulate;
use crate::case::{Case, STUDY_ORIGIN};
use crate::control::{ControlLaw, Gain};
use crate::element::Theory;
use crate::error::{Error, Result};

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
        return Err(Error::invalid_key(
            "--over tip_mass",
            "the case has no [tip_mass] to keep for tip_mass=on",
        ));
    }
    base.with_set("--over", &overrides)
}

/// The case with the beam of `theory` and the law designed for it.
pub fn with_theory(case: &Case, theory: Theory) -> Result<Case> {
    let law = ControlLaw::designed_for(theory);
    case.with_set(
        STUDY_ORIGIN,
        &[
            format!("beam.theory=\"{}\"", theory.key()),
            format!("control.law=\"{}\"", law.key()),
        ],
    )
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
                return Err(Error::invalid_key(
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
        Error::Invalid { quantity, rule } => format!("{}: {rule}", crate::case::key_of(quantity)),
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

#[cfg(test)]
mod tests {
    use super::super::axis::Axis;
    use super::*;

    #[test]
    fn tip_mass_off_stays_off_whatever_the_axis_order() {
        let base = Case::from_toml(include_str!("../../../cases/paper.toml"), "p.toml").unwrap();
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
}
