//! Resolution of the loop: `[control]`, `[damping]`, `[initial]`, `[simulation]` and the
//! modal truncation of `[beam]` → the controller, the response options and the initial
//! position; the warnings about valid but questionable values.

use super::resolve_beam::Structure;
use super::schema::{CaseInput, GainInput};
use crate::analysis::options::{ResponseOptions, DEFAULT_TIP_DEFLECTION_RATIO};
use crate::budget::Limits;
use crate::control::{ControlLaw, Controller};
use crate::dynamics::{Amplifier, Damping, LoopDynamics, Truncation};
use crate::error::{Error, Result};
use crate::model::Layout;

/// Voltage limit when the case gives neither a gain nor a limit (the paper's 500 V).
pub const DEFAULT_VOLTAGE_LIMIT: f64 = 500.0;

/// Below this `L/h` a case is warned about: not a beam.
pub const MIN_BEAM_ASPECT_RATIO: f64 = 2.0;

/// Above this `L/h` a case is warned about: the calibration to a voltage limit may fail
/// (it does from about 1000 on for the paper's stack).
pub const MAX_CALIBRATED_ASPECT_RATIO: f64 = 500.0;

/// Above this `W(L,0)/L` a case is warned about: far outside small-deflection theory.
pub const MAX_LINEAR_TIP_DEFLECTION_RATIO: f64 = 0.2;

/// `[control]` → the controller (default: the law of the beam's theory, calibrated to
/// 500 V) and each channel's `G_j / G` from a `control.gain` list, on the channels of
/// `layout`.
pub(super) fn resolve_controller(
    input: &CaseInput,
    layout: &Layout,
) -> Result<(Controller, Vec<f64>)> {
    let control = &input.control;
    let law = control
        .law
        .unwrap_or(ControlLaw::designed_for(input.beam.theory));
    let voltage_limit = match (control.gain.is_some(), control.voltage_limit, law) {
        (false, None, ControlLaw::Timoshenko | ControlLaw::EulerBernoulli) => {
            Some(DEFAULT_VOLTAGE_LIMIT)
        }
        (_, limit, _) => limit,
    };
    let channel_count = layout.channel_groups()?.len();
    let (gain, channel_gain_ratios) = resolve_gains(control.gain.as_ref(), channel_count)?;
    let controller = Controller::new(law, gain, voltage_limit, control.saturate.unwrap_or(false))?;
    let controller = match control.calibrate.as_deref() {
        None | Some("common") => controller,
        Some("per-channel") => controller.calibrated_per_channel()?,
        Some(other) => {
            return Err(Error::invalid_key(
                "control.calibrate",
                format!("unknown value `{other}`: \"common\" (the default) or \"per-channel\""),
            ))
        }
    };
    let actuated = layout
        .segments
        .iter()
        .any(|s| s.section.actuation_coefficient != 0.0);
    if layout.segments.len() > 1 && !actuated && law != ControlLaw::None {
        return Err(Error::invalid_key(
            "control.law",
            "no segment's laminate has an actuator pair, so there is nothing to control: \
             give a segment a laminate with role = \"actuator\" layers, or law = \"none\"",
        ));
    }
    Ok((controller, channel_gain_ratios))
}

/// `control.gain` → the loop's gain `G` and each channel's `G_j / G` (empty: all at `G`).
/// A list gives one gain per channel (numbered from x = 0); `G` is the largest.
fn resolve_gains(input: Option<&GainInput>, channels: usize) -> Result<(Option<f64>, Vec<f64>)> {
    match input {
        None => Ok((None, Vec::new())),
        Some(GainInput::One(g)) => Ok((Some(*g), Vec::new())),
        Some(GainInput::Each(gains)) => {
            if gains.len() != channels {
                return Err(Error::invalid_key(
                    "control.gain",
                    format!(
                        "gives {} gains; the beam has {channels} actuator channel{} (one gain \
                         per channel from x = 0, or one number for all)",
                        gains.len(),
                        if channels == 1 { "" } else { "s" }
                    ),
                ));
            }
            for (j, g) in gains.iter().enumerate() {
                if !(g.is_finite() && *g >= 0.0) {
                    return Err(Error::invalid_key(
                        format!("control.gain[{j}]"),
                        format!("must be a finite number ≥ 0 (got {g})"),
                    ));
                }
            }
            let largest = gains.iter().copied().fold(0.0, f64::max);
            let ratios = if largest > 0.0 && gains.iter().any(|g| *g != largest) {
                gains.iter().map(|g| g / largest).collect()
            } else {
                Vec::new()
            };
            Ok((Some(largest), ratios))
        }
    }
}

/// `[initial]`, `[simulation]` and the loop's regularisations → the response options of
/// `controller`'s loop and `initial.position` (a fraction of `L`; `None`: the tip).
pub(super) fn resolve_response(
    input: &CaseInput,
    controller: &Controller,
) -> Result<(ResponseOptions, Option<f64>)> {
    let response = ResponseOptions {
        tip_deflection_ratio: input
            .initial
            .tip_deflection_ratio
            .unwrap_or(DEFAULT_TIP_DEFLECTION_RATIO),
        end_time: input.simulation.end_time,
        output_step: input.simulation.output_step,
        time_step: input.simulation.time_step,
        record_history: true,
        history_end: None,
        limits: Limits::default(),
        route: input.simulation.closed_loop.unwrap_or_default(),
        dynamics: resolve_dynamics(input)?,
    };
    response.validate()?;
    if controller.saturation.is_some() && !response.dynamics.is_ideal() {
        return Err(Error::invalid_key(
            "control.saturate",
            "the saturated (Newmark) simulation has neither damping, nor an amplifier filter, \
             nor a modal truncation: remove [damping], control.bandwidth and \
             beam.max_frequency/beam.modes, or the saturation",
        ));
    }
    let initial_position = match input.initial.position {
        Some(p) if !(p.is_finite() && p > 0.0 && p <= 1.0) => {
            return Err(Error::invalid_key(
                "initial.position",
                format!("must be a fraction of L, 0 < position ≤ 1 (got {p})"),
            ))
        }
        other => other,
    };
    Ok((response, initial_position))
}

/// The loop's regularisations: `[damping]`, `control.bandwidth`/`filter_order`,
/// `beam.max_frequency`/`beam.modes` ([`crate::dynamics`]).
fn resolve_dynamics(input: &CaseInput) -> Result<LoopDynamics> {
    let damping = match (input.damping.modal_ratio, input.damping.rayleigh) {
        (None, None) => Damping::None,
        (Some(ratio), None) => Damping::Modal { ratio },
        (None, Some([alpha, beta])) => Damping::Rayleigh { alpha, beta },
        (Some(_), Some(_)) => {
            return Err(Error::invalid_key(
                "damping.modal_ratio",
                "give one of `modal_ratio` (ζ of every mode) and `rayleigh = [α, β]`, not both",
            ))
        }
    };
    let amplifier = match (input.control.bandwidth, input.control.filter_order) {
        (None, None) => None,
        (None, Some(_)) => {
            return Err(Error::invalid_key(
                "control.filter_order",
                "needs control.bandwidth (the amplifier's cut-off frequency, Hz)",
            ))
        }
        (Some(bandwidth), order) => Some(Amplifier {
            bandwidth,
            order: order.unwrap_or(1),
        }),
    };
    let truncation = match (input.beam.max_frequency, input.beam.modes) {
        (None, None) => Truncation::All,
        (Some(hz), None) => Truncation::MaxFrequency(hz),
        (None, Some(n)) => Truncation::Modes(n),
        (Some(_), Some(_)) => {
            return Err(Error::invalid_key(
                "beam.max_frequency",
                "give one of `max_frequency` (Hz) and `modes` (a count), not both",
            ))
        }
    };
    // (Its values are checked with the other response options, `ResponseOptions::validate`.)
    Ok(LoopDynamics {
        damping,
        amplifier,
        truncation,
    })
}

/// Values that are valid but questionable, in words: a beam too short or too slender for
/// its theory or for the calibration, an initial deflection far outside linear theory.
pub(super) fn warnings(
    input: &CaseInput,
    structure: &Structure,
    response: &ResponseOptions,
) -> Vec<String> {
    let aspect_ratio = structure.aspect_ratio;
    let mut warnings = Vec::new();
    let length_key = if input.beam.length.is_some() {
        "beam.length"
    } else {
        "beam.aspect_ratio"
    };
    if aspect_ratio < MIN_BEAM_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is not a beam: beam theories (Timoshenko and \
             Euler–Bernoulli alike) need a length of at least a few thicknesses \
             (L/h ≥ {MIN_BEAM_ASPECT_RATIO}); the results are not physical",
            short_number(aspect_ratio)
        ));
    }
    if aspect_ratio > MAX_CALIBRATED_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is very slender: above L/h ≈ \
             {MAX_CALIBRATED_ASPECT_RATIO} the gain calibration to a voltage limit may find no \
             gain (the peak voltage no longer reaches the limit); give control.gain instead, \
             or a smaller L/h",
            short_number(aspect_ratio)
        ));
    }
    if response.tip_deflection_ratio > MAX_LINEAR_TIP_DEFLECTION_RATIO {
        warnings.push(format!(
            "initial.tip_deflection_ratio: W(L,0)/L = {} is far outside linear \
             (small-deflection) theory, which the model is (valid for W/L ≲ \
             {MAX_LINEAR_TIP_DEFLECTION_RATIO}); the response only scales with it",
            short_number(response.tip_deflection_ratio)
        ));
    }
    warnings
}

/// `value` in plain notation for moderate magnitudes, else in exponent form (`1e300`).
fn short_number(value: f64) -> String {
    if value == 0.0 || (1e-3..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}
