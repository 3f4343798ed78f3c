//! Closed-loop free response from the paper's initial condition: exact for the linear loop,
//! Newmark for the saturated one; peak voltage, gain calibration, 2 % settling time.
//!
//! Initial condition (paper, Numerical simulation): the static deflection under a tip load,
//! scaled so that `W(L, 0) = ratio · L` (ratio 0.05), zero velocity.
//!
//! The result types are in `simulation.rs` and `history.rs` (the options in
//! [`crate::analysis::options`]), the exact (eigen-decomposition) response in `exact.rs`,
//! the Newmark integration of the saturated loop in `newmark.rs` and the gain calibration,
//! a search over exact responses, in [`calibration`] (per channel: [`per_channel`]).

pub mod calibration;
mod exact;
mod exact_history;
mod history;
mod linear;
mod newmark;
pub mod per_channel;
mod plant;
mod simulation;

pub use crate::analysis::options::{ResponseOptions, DEFAULT_TIP_DEFLECTION_RATIO};
pub use calibration::{calibrate_gain, with_calibration_hint, Calibration, CALIBRATION_TOLERANCE};
use exact::{exact_response_of, ExactResponse};
pub use exact::{peak_voltage, MODEL_PROBE_RELATIVE, MODEL_PROBE_SAFETY};
pub use history::{HistoryChannels, HistorySample, HistorySink, TimeHistory};
pub use newmark::{clipped_voltages, ClippedVoltages, PERIOD_ERROR_TOLERANCE};
pub use simulation::{
    Method, Settling, Simulation, ACCURACY_LIMIT, DEFAULT_HORIZON_PERIODS,
    DEFAULT_POINTS_PER_PERIOD, SETTLING_ACCURACY_LIMIT, SETTLING_BAND, TRANSIENT_PERIODS,
    UNSETTLED_WINDOW_PERIODS,
};

pub use plant::{closed_loop, initial_state, plant_modes};
pub(crate) use plant::{require_free_reference, Plant};

use history::empty_history;
use linear::simulate_exact;
use newmark::simulate_saturated;

use crate::analysis::plant_modes::PlantModes;
use crate::control::{ControlLaw, Controller, Gain};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::dense;
use calibration::calibrate_on;
use per_channel::calibrate_each_from;

/// Simulates `model` under `controller` from the paper's initial condition; the histories
/// are kept in [`Simulation::history`] when `options.record_history`.
pub fn simulate(
    model: &Model,
    controller: &Controller,
    options: &ResponseOptions,
) -> Result<Simulation> {
    if !options.record_history {
        return simulate_into(model, controller, options, None);
    }
    let mut history = empty_history(model);
    let mut simulation = simulate_into(model, controller, options, Some(&mut history))?;
    simulation.history = history;
    Ok(simulation)
}

/// [`simulate`], handing the history samples to `sink` as they are computed (none are kept
/// in the result; `None`: no history at all). A history longer than the limits of
/// `options.limits` is refused before it is computed.
pub fn simulate_into(
    model: &Model,
    controller: &Controller,
    options: &ResponseOptions,
    sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    options.validate()?;
    let law = controller.law;
    let hint = |voltage_limit: f64| move |e| with_calibration_hint(e, model, voltage_limit);
    match controller.saturation {
        None => {
            // One set of plant modes; a calibration usually leaves its final response.
            let mut plant = Plant::new(model, options)?;
            let (gain, last) = match controller.gain {
                Gain::Fixed(g) => (g, None),
                Gain::Calibrated { voltage_limit }
                | Gain::CalibratedPerChannel { voltage_limit } => {
                    let (calibration, last) =
                        calibrate_plant(model, &plant, law, controller.gain, options)
                            .map_err(hint(voltage_limit))?;
                    let per_channel = matches!(controller.gain, Gain::CalibratedPerChannel { .. });
                    if per_channel && !calibration.channel_gain_ratios.is_empty() {
                        plant = plant.with_gain_ratios(&calibration.channel_gain_ratios)?;
                    }
                    (calibration.gain, last)
                }
            };
            let response = match last {
                Some(response) if response.closed.gain == gain => response,
                _ => exact_response_of(&plant, law, gain)?,
            };
            simulate_exact(model, &plant, response, options, sink)
        }
        Some(limit) => {
            let gain = match controller.gain {
                Gain::Fixed(g) => g,
                Gain::Calibrated { voltage_limit }
                | Gain::CalibratedPerChannel { voltage_limit } => {
                    // (Controller::new refuses a calibrated gain with a clip.)
                    calibrate_gain(model, law, voltage_limit, options)
                        .map_err(hint(voltage_limit))?
                        .gain
                }
            };
            simulate_saturated(model, law, gain, limit, options, sink)
        }
    }
}

/// The calibration `gain` asks for, on plant modes the caller already has (of `model`, on
/// `options.route`: [`PlantModes::for_route`]): [`Gain::Calibrated`], one common gain whose
/// peak `|V(t)|` over every channel is the limit ([`calibrate_gain`]);
/// [`Gain::CalibratedPerChannel`], a gain per channel, each channel's own peak at the limit
/// (Newton on `ln G_j` from the common calibration, checked along its own ray: the search
/// of `per_channel.rs`). A fixed gain has nothing to calibrate (an error).
pub fn calibrate_with_modes(
    model: &Model,
    modes: &PlantModes,
    law: ControlLaw,
    gain: Gain,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let plant = Plant::with_modes(model, std::borrow::Cow::Borrowed(modes), options)?;
    Ok(calibrate_plant(model, &plant, law, gain, options)?.0)
}

/// [`calibrate_with_modes`] on the plant of a run; also returns the exact response at the
/// final gain when the calibration's last global search computed it (reused by
/// [`simulate`]). The per-channel calibration continues from the common one.
fn calibrate_plant(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    gain: Gain,
    options: &ResponseOptions,
) -> Result<(Calibration, Option<ExactResponse>)> {
    let (voltage_limit, per_channel) = match gain {
        Gain::Fixed(_) => {
            return Err(Error::invalid(
                crate::Quantity::Gain,
                "a fixed gain has nothing to calibrate: give a voltage limit",
            ))
        }
        Gain::Calibrated { voltage_limit } => (voltage_limit, false),
        Gain::CalibratedPerChannel { voltage_limit } => (voltage_limit, true),
    };
    let common = calibrate_on(model, plant, law, voltage_limit, options)?;
    if per_channel {
        calibrate_each_from(model, plant, law, voltage_limit, options, common)
    } else {
        Ok(common)
    }
}

/// `‖x‖²` helper used by tests of the energy identity.
pub fn mechanical_energy(model: &Model, displacement: &[f64], velocity: &[f64]) -> f64 {
    0.5 * dense::quadratic_form(model.mass.as_ref(), velocity, velocity)
        + 0.5 * dense::quadratic_form(model.stiffness.as_ref(), displacement, displacement)
}
