//! Closed-loop free response from the paper's initial condition: exact for the linear loop,
//! Newmark for the saturated one; peak voltage, gain calibration, 2 % settling time.
//!
//! Initial condition (paper, Numerical simulation): the static deflection under a tip load,
//! scaled so that `W(L, 0) = ratio · L` (ratio 0.05), zero velocity.
//!
//! The options and result types are in `options.rs`, the exact (eigen-decomposition)
//! response in `exact.rs`, the Newmark integration of the saturated loop in `newmark.rs`
//! and the gain calibration in [`crate::control::calibration`]; all are re-exported here.

mod exact;
mod newmark;
mod options;

pub use crate::control::calibration::{
    calibrate_each_channel, calibrate_each_channel_with_modes, calibrate_gain,
    calibrate_gain_with_modes, with_calibration_hint, Calibration, CALIBRATION_TOLERANCE,
};
pub(crate) use exact::{
    checked_channel_peaks, checked_peak, continued_response_of, exact_response_of, windows,
    ExactResponse,
};
pub use exact::{peak_voltage, MODEL_PROBE_RELATIVE, MODEL_PROBE_SAFETY};
pub use newmark::{clipped_voltages, ClippedVoltages, PERIOD_ERROR_TOLERANCE};
pub use options::{
    HistoryChannels, HistorySample, HistorySink, Method, ResponseOptions, Settling, Simulation,
    TimeHistory, ACCURACY_LIMIT, DEFAULT_HORIZON_PERIODS, DEFAULT_POINTS_PER_PERIOD,
    DEFAULT_TIP_DEFLECTION_RATIO, SETTLING_ACCURACY_LIMIT, SETTLING_BAND, TRANSIENT_PERIODS,
    UNSETTLED_WINDOW_PERIODS,
};

use exact::simulate_exact;
use newmark::simulate_saturated;
use options::empty_history;

use crate::analysis::closed_loop::{ClosedLoop, Route};
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::statics::{solve_static, StaticLoad};
use crate::control::calibration::{calibrate_each_on, calibrate_on};
use crate::control::{ControlLaw, Controller, Gain};
use crate::error::{Error, Result};
use crate::linalg;
use crate::model::Model;

/// The paper's initial state `(Δ₀, Δ′₀ = 0)`: the static shape under a force at the
/// reference point ([`Model::reference_position`], the tip unless moved) with
/// `W(x_r, 0) = ratio · L`.
pub fn initial_state(model: &Model, ratio: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    require_free_reference(model)?;
    let at_tip = model.reference_deflection_row == model.tip_deflection_row;
    let load = if at_tip {
        StaticLoad::TipLoad(1.0)
    } else {
        StaticLoad::PointLoad {
            x: model.reference_position,
            force: 1.0,
        }
    };
    let unit = solve_static(model, load)?;
    let at = crate::model::dot(&model.reference_deflection_row, &unit.displacements);
    let scale = ratio * model.length / if at_tip { unit.tip_deflection } else { at };
    let displacement: Vec<f64> = unit.displacements.iter().map(|d| d * scale).collect();
    Ok((displacement, vec![0.0; model.dofs()]))
}

/// Refuses a response from a reference point a support holds (the paper's tip deflection
/// on a beam whose right end is pinned or clamped, without `initial.position`).
pub(crate) fn require_free_reference(model: &Model) -> Result<()> {
    if model.reference_deflection_row.iter().all(|c| *c == 0.0) {
        return Err(Error::invalid(
            "beam.right",
            format!(
                "the response starts from the paper's initial condition, a tip deflection \
                 W(L, 0) = ratio · L, which right = {} holds at zero: give \
                 initial.position (a fraction of L) to start from the static shape under a \
                 force there and to measure the settling there",
                model.layout.right
            ),
        ));
    }
    Ok(())
}

/// Period of the first plant mode (s).
fn first_period(closed: &ClosedLoop) -> f64 {
    2.0 * std::f64::consts::PI / closed.omegas[0]
}

/// What a response needs that does not depend on the gain: plant modes (owned, or lent by
/// the caller), initial state.
pub(crate) struct Plant<'a> {
    pub(crate) modes: std::borrow::Cow<'a, PlantModes>,
    /// The initial state in scaled modal coordinates `z₀ = [Ω q₀; q₀′]`.
    pub(crate) z0: Vec<f64>,
    route: Route,
}

impl Plant<'static> {
    pub(crate) fn new(model: &Model, options: &ResponseOptions) -> Result<Self> {
        let modes = PlantModes::for_route(model, options.route)?;
        Plant::with_modes(model, std::borrow::Cow::Owned(modes), options)
    }
}

impl<'a> Plant<'a> {
    /// With the loop's regularisations of `options.dynamics` applied to `modes`
    /// ([`PlantModes::with_dynamics`], idempotent).
    pub(crate) fn with_modes(
        model: &Model,
        modes: std::borrow::Cow<'a, PlantModes>,
        options: &ResponseOptions,
    ) -> Result<Self> {
        let modes = if options.dynamics.is_ideal() {
            modes
        } else {
            std::borrow::Cow::Owned(modes.into_owned().with_dynamics(&options.dynamics)?)
        };
        require_free_reference(model)?;
        let z0 = modes.initial_state(options.tip_deflection_ratio, model.length);
        Ok(Plant {
            modes,
            z0,
            route: Route::for_channels(options.route, model.channels.len()),
        })
    }

    /// This plant with channel `j` at `G_j = ratios[j] · G` ([`PlantModes::with_gain_ratios`];
    /// `ratios` empty: as it is).
    pub(crate) fn with_gain_ratios(&self, ratios: &[f64]) -> Result<Plant<'static>> {
        let modes = if ratios.is_empty() {
            self.modes.as_ref().clone()
        } else {
            self.modes.as_ref().clone().with_gain_ratios(ratios)?
        };
        Ok(Plant {
            modes: std::borrow::Cow::Owned(modes),
            z0: self.z0.clone(),
            route: self.route,
        })
    }
}

/// The plant modes of `model` on `options.route` with the regularisations of
/// `options.dynamics` ([`PlantModes::with_dynamics`]).
pub fn plant_modes(model: &Model, options: &ResponseOptions) -> Result<PlantModes> {
    // (`with_dynamics` of the ideal loop changes nothing: zero ratios, all modes kept.)
    PlantModes::for_route(model, options.route)?.with_dynamics(&options.dynamics)
}

/// The linear closed loop of `model` under `law` at `gain`, on `options.route` with the
/// regularisations of `options.dynamics`.
pub fn closed_loop(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    options: &ResponseOptions,
) -> Result<ClosedLoop> {
    let plant = Plant::new(model, options)?;
    ClosedLoop::with_route(model, &plant.modes, law, gain, plant.route)
}

fn default_horizon(closed: &ClosedLoop, options: &ResponseOptions) -> f64 {
    options
        .end_time
        .unwrap_or(DEFAULT_HORIZON_PERIODS * first_period(closed))
}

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
                Gain::Calibrated { voltage_limit } => {
                    let (calibration, last) =
                        calibrate_on(model, &plant, law, voltage_limit, options)
                            .map_err(hint(voltage_limit))?;
                    (calibration.gain, last)
                }
                Gain::CalibratedPerChannel { voltage_limit } => {
                    let (calibration, last) =
                        calibrate_each_on(model, &plant, law, voltage_limit, options)
                            .map_err(hint(voltage_limit))?;
                    if !calibration.channel_gain_ratios.is_empty() {
                        plant = plant.with_gain_ratios(&calibration.channel_gain_ratios)?;
                    }
                    (calibration.gain, last)
                }
            };
            let response = match last {
                Some(response) if response.closed.gain == gain => response,
                _ => exact_response_of(model, &plant, law, gain)?,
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

/// `‖x‖²` helper used by tests of the energy identity.
pub fn mechanical_energy(model: &Model, displacement: &[f64], velocity: &[f64]) -> f64 {
    0.5 * linalg::quadratic_form(model.mass.as_ref(), velocity, velocity)
        + 0.5 * linalg::quadratic_form(model.stiffness.as_ref(), displacement, displacement)
}
