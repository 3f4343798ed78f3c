//! Closed-loop free response from the paper's initial condition: exact for the linear loop,
//! Newmark for the saturated one; peak voltage, gain calibration, 2 % settling time.
//!
//! Initial condition (paper, Numerical simulation): the static deflection under a tip load,
//! scaled so that `W(L, 0) = ratio · L` (ratio 0.05), zero velocity.

use faer::{c64, Mat};
use serde::Serialize;

use crate::analysis::closed_loop::{ClosedLoop, Coordinates, Route, Stability, Verdict};
use crate::analysis::exponential::{ExponentialSum, Peak};
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::statics::{solve_static, StaticLoad};
use crate::budget::Limits;
use crate::control::{ControlLaw, Controller, Gain};
use crate::dynamics::LoopDynamics;
use crate::error::{require_positive, Error, Result};
use crate::linalg;
use crate::model::Model;

/// Default `W(L,0)/L` (paper: 5 % of the length).
pub const DEFAULT_TIP_DEFLECTION_RATIO: f64 = 0.05;

/// Settling band: 2 % of the initial tip deflection (paper, Figure 4).
pub const SETTLING_BAND: f64 = 0.02;

/// Default horizon: this many periods of the first plant mode (long enough for every
/// calibrated case of the paper to settle many times over).
pub const DEFAULT_HORIZON_PERIODS: f64 = 5000.0;

/// Window shown when the response does not settle (unstable or marginal loop): this many
/// periods of the first plant mode.
pub const UNSETTLED_WINDOW_PERIODS: f64 = 200.0;

/// Window searched for the peak voltage when the response does not settle: the initial
/// transient, this many periods of the first plant mode. (The voltage of an unstable loop
/// grows without bound, so its "largest |V(t)|" only has a meaning on a stated window; the
/// transient is where the paper's 500 V criterion bites, and the peak of every settling case
/// of the paper lies within its first quarter period.)
pub const TRANSIENT_PERIODS: f64 = 1.0;

/// Default output points per period of the first plant mode.
pub const DEFAULT_POINTS_PER_PERIOD: f64 = 40.0;

/// Calibration accuracy: `|peak − limit| ≤ this × limit`.
pub const CALIBRATION_TOLERANCE: f64 = 1e-7;

/// Accepted `‖V c − z₀‖/‖z₀‖` of the modal initial coordinates.
const RECONSTRUCTION_TOLERANCE: f64 = 1e-8;

/// The largest accepted [`Simulation::peak_voltage_error`], relative to the peak: beyond
/// it the closed loop has lost its accuracy and the result is an error.
pub const ACCURACY_LIMIT: f64 = 1e-3;

/// The largest accepted [`Simulation::tip_deflection_error`], relative to the settling
/// band's half-width (a larger error could move the last crossing by a lobe).
pub const SETTLING_ACCURACY_LIMIT: f64 = 0.1;

/// Whether, and how, a response settles into the 2 % band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Settling {
    /// It does; `settling_time` is the certified last crossing.
    Settled,
    /// A component of `W(L,t)` grows: it never settles.
    Never,
    /// It is not proven to stay in the band from the end of the horizon on (it may settle
    /// later, or not at all for a marginal loop).
    NotWithinHorizon,
    /// Some decay rates are below their error bounds: whether and when it settles is not
    /// decided by the numbers.
    Undecided,
}

/// Options of a response computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponseOptions {
    /// `W(L,0)/L`.
    pub tip_deflection_ratio: f64,
    /// Horizon (s); `None`: until settled, capped at [`DEFAULT_HORIZON_PERIODS`].
    pub end_time: Option<f64>,
    /// Output step of the time history (s); `None`: [`DEFAULT_POINTS_PER_PERIOD`] per
    /// period of the first mode.
    pub output_step: Option<f64>,
    /// Time step of the Newmark integrator for saturated loops (s); `None`: the step for
    /// the modes that carry the response (see `simulate_saturated`'s documentation).
    pub time_step: Option<f64>,
    /// Sample the time histories (`false` for sweeps that need only the summary numbers).
    pub record_history: bool,
    /// End of the sampled histories (s), overriding the automatic window (to show several
    /// runs over a common window); it does not change the horizon or the peak window.
    pub history_end: Option<f64>,
    /// Limits of a run's time steps and of the recorded history (see [`crate::budget`]).
    pub limits: Limits,
    /// How the linear closed loop is solved (the dense route is the check).
    pub route: Route,
    /// The loop's regularisations (damping, amplifier bandwidth, modal truncation); the
    /// default is the paper's ideal loop.
    pub dynamics: LoopDynamics,
}

impl Default for ResponseOptions {
    fn default() -> Self {
        ResponseOptions {
            tip_deflection_ratio: DEFAULT_TIP_DEFLECTION_RATIO,
            end_time: None,
            output_step: None,
            time_step: None,
            record_history: true,
            history_end: None,
            limits: Limits::default(),
            route: Route::Structured,
            dynamics: LoopDynamics::default(),
        }
    }
}

impl ResponseOptions {
    /// Checks the values; key paths are those of the case file.
    pub fn validate(&self) -> Result<()> {
        require_positive("initial.tip_deflection_ratio", self.tip_deflection_ratio)?;
        if let Some(t) = self.end_time {
            require_positive("simulation.end_time", t)?;
        }
        if let Some(t) = self.output_step {
            require_positive("simulation.output_step", t)?;
        }
        if let Some(t) = self.time_step {
            require_positive("simulation.time_step", t)?;
        }
        self.dynamics.validate()
    }
}

/// How a response was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Eigen-decomposition of the linear loop: exact at every time.
    Exact,
    /// Newmark average acceleration (trapezoidal), implicit feedback: saturated loop.
    Newmark,
}

/// Sampled time histories (all the same length).
#[derive(Debug, Clone, Default, Serialize)]
pub struct TimeHistory {
    /// Time `t` (s).
    pub time: Vec<f64>,
    /// `W(L,t)` (m).
    pub tip_deflection: Vec<f64>,
    /// `φ(L,t)` (rad).
    pub tip_rotation: Vec<f64>,
    /// Actuator voltage `V(t)` (V).
    pub voltage: Vec<f64>,
    /// Lyapunov functional `F(t)`, eq. 17 with the tip-mass terms (J).
    pub energy: Vec<f64>,
    /// `dF/dt` (W).
    pub energy_rate: Vec<f64>,
    /// Sensor voltages `V_k = q_k/C_s` (V), one series per sensor (eq. 15).
    pub sensor_voltages: Vec<Vec<f64>>,
    /// Sensor currents `i_k = dq_k/dt` (A), one series per sensor (eq. 16).
    pub sensor_currents: Vec<Vec<f64>>,
}

/// One sample of the time histories, as it is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample<'a> {
    /// Time `t` (s).
    pub time: f64,
    /// `W(L,t)` (m).
    pub tip_deflection: f64,
    /// `φ(L,t)` (rad).
    pub tip_rotation: f64,
    /// Actuator voltage `V(t)` (V).
    pub voltage: f64,
    /// Lyapunov functional `F(t)` (J).
    pub energy: f64,
    /// `dF/dt` (W).
    pub energy_rate: f64,
    /// Sensor voltages (V), one per sensor.
    pub sensor_voltages: &'a [f64],
    /// Sensor currents (A), one per sensor.
    pub sensor_currents: &'a [f64],
}

/// Receives the samples of a history as they are computed, so that a long history can be
/// streamed to a file in constant memory ([`TimeHistory`] keeps them all in memory).
pub trait HistorySink {
    /// Takes one sample (in time order).
    fn record(&mut self, sample: &HistorySample) -> Result<()>;

    /// Whether the samples go to a file (checked against the output limit) rather than
    /// memory (checked against the memory limit).
    fn to_file(&self) -> bool {
        false
    }
}

impl HistorySink for TimeHistory {
    fn record(&mut self, sample: &HistorySample) -> Result<()> {
        self.time.push(sample.time);
        self.tip_deflection.push(sample.tip_deflection);
        self.tip_rotation.push(sample.tip_rotation);
        self.voltage.push(sample.voltage);
        self.energy.push(sample.energy);
        self.energy_rate.push(sample.energy_rate);
        self.sensor_voltages
            .resize(sample.sensor_voltages.len(), Vec::new());
        self.sensor_currents
            .resize(sample.sensor_currents.len(), Vec::new());
        for (series, v) in self.sensor_voltages.iter_mut().zip(sample.sensor_voltages) {
            series.push(*v);
        }
        for (series, i) in self.sensor_currents.iter_mut().zip(sample.sensor_currents) {
            series.push(*i);
        }
        Ok(())
    }
}

/// Values per history row: time, W, φ, V, F, dF/dt and two per sensor.
fn history_values(model: &Model) -> usize {
    6 + 2 * model.sensor_charge_rows.len()
}

/// The case keys that set the length of a history, for messages.
fn history_keys(options: &ResponseOptions) -> &'static str {
    match (options.end_time, options.output_step) {
        (Some(_), _) => "simulation.end_time",
        (None, Some(_)) => "simulation.output_step",
        (None, None) => "simulation",
    }
}

/// Refuses a history of `rows` rows that exceeds the limits (before any is computed).
fn check_history(
    model: &Model,
    options: &ResponseOptions,
    sink: &dyn HistorySink,
    rows: f64,
) -> Result<()> {
    options.limits.check_history(
        rows,
        history_values(model),
        sink.to_file(),
        history_keys(options),
    )
}

/// The result of a closed-loop simulation.
#[derive(Debug, Clone, Serialize)]
pub struct Simulation {
    /// The law.
    pub law: ControlLaw,
    /// The gain used (calibrated or given).
    pub gain: f64,
    /// Voltage clip level, if saturated.
    pub saturation: Option<f64>,
    /// How the response was computed.
    pub method: Method,
    /// Largest `|V(t)|` (V), found on the continuous signal for the exact method: over the
    /// whole response when it settles, over the initial transient when it does not (see
    /// [`TRANSIENT_PERIODS`]); over the integrated horizon for Newmark.
    pub peak_voltage: f64,
    /// Time of the peak voltage (s).
    pub peak_voltage_time: f64,
    /// Frequency `|Im λ|/2π` (Hz) of the closed-loop mode whose crest is the peak voltage:
    /// the term with the largest share of the curvature `V″` at `peak_voltage_time` (the
    /// first mode carries most of the value of the early peak; a fast mode's crest decides
    /// where it sits). `None` for Newmark. The calibrated gain jumps between neighbouring
    /// cases when the peak moves to another crest or another mode.
    pub peak_voltage_frequency: Option<f64>,
    /// The peak was searched on `[0, peak_window]` (s): the whole response when it settles,
    /// the initial transient when it does not, `end_time` when given.
    pub peak_window: f64,
    /// Initial tip deflection `W(L,0)` (m).
    pub initial_tip_deflection: f64,
    /// 2 % settling time (s): the last time `|W(L,t)| = 0.02 |W(L,0)|`; `None` when the loop
    /// does not settle within `horizon` (unstable, marginal or slow).
    pub settling_time: Option<f64>,
    /// What `settling_time` means, in particular when it is `None`.
    pub settling: Settling,
    /// How far the eigenvalue errors can move the peak voltage (V), first order
    /// ([`ClosedLoop::output_error`]); `None` for Newmark.
    pub peak_voltage_error: Option<f64>,
    /// An estimate (not a bound) of how far rounding-level errors of the model move the
    /// peak voltage (V): [`MODEL_PROBE_SAFETY`] times the change of the peak when every
    /// entry of `K` and `M` is moved by [`MODEL_PROBE_RELATIVE`] with pseudo-random signs
    /// ([`Model::perturbed`]), which covers the errors of the plant modes computed from
    /// them. It is negligible at the paper's gains and dominates at extreme
    /// gains, where the voltage is the small difference of large modal terms; `None` for
    /// Newmark.
    pub peak_voltage_data_error: Option<f64>,
    /// ... and `W(L,t)` up to the settling time (m), when it settles.
    pub tip_deflection_error: Option<f64>,
    /// The horizon searched (s).
    pub horizon: f64,
    /// The fastest-growing component of `W(L, t)` of an unstable loop,
    /// `[Re λ (1/s), |Im λ|/2π (Hz), |a| (m)]` with `Re(a e^{λt})` its term: what the
    /// instability looks like at the tip, however small. `None` when nothing grows (and for
    /// Newmark).
    pub growing_tip_component: Option<[f64; 3]>,
    /// Closed-loop eigenvalues of the linear loop (the unsaturated loop for `Newmark`).
    pub stability: Stability,
    /// Sampled histories (empty when none was recorded or they were streamed to a
    /// [`HistorySink`]).
    pub history: TimeHistory,
}

/// The paper's initial state `(Δ₀, Δ′₀ = 0)`: the tip-load static shape with
/// `W(L,0) = ratio · L`.
pub fn initial_state(model: &Model, ratio: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let unit = solve_static(model, StaticLoad::TipLoad(1.0))?;
    let scale = ratio * model.length / unit.tip_deflection;
    let displacement: Vec<f64> = unit.displacements.iter().map(|d| d * scale).collect();
    Ok((displacement, vec![0.0; model.dofs()]))
}

/// Period of the first plant mode (s).
fn first_period(closed: &ClosedLoop) -> f64 {
    2.0 * std::f64::consts::PI / closed.omegas[0]
}

/// The exact linear response: outputs as exponential sums.
struct ExactResponse {
    closed: ClosedLoop,
    /// The certified peak `|V|` and the window it was searched on, once computed.
    peak: std::cell::Cell<Option<(f64, Peak)>>,
    coordinates: Coordinates,
    tip_deflection: ExponentialSum,
    voltage: ExponentialSum,
    initial_tip_deflection: f64,
}

/// What a response needs that does not depend on the gain: plant modes (owned, or lent by
/// the caller), initial state.
struct Plant<'a> {
    modes: std::borrow::Cow<'a, PlantModes>,
    /// The initial state in scaled modal coordinates `z₀ = [Ω q₀; q₀′]`.
    z0: Vec<f64>,
    route: Route,
}

impl Plant<'static> {
    fn new(model: &Model, options: &ResponseOptions) -> Result<Self> {
        let modes = PlantModes::for_route(model, options.route)?;
        Plant::with_modes(model, std::borrow::Cow::Owned(modes), options)
    }
}

impl<'a> Plant<'a> {
    /// With the loop's regularisations of `options.dynamics` applied to `modes`
    /// ([`PlantModes::with_dynamics`], idempotent).
    fn with_modes(
        model: &Model,
        modes: std::borrow::Cow<'a, PlantModes>,
        options: &ResponseOptions,
    ) -> Result<Self> {
        let modes = if options.dynamics.is_ideal() {
            modes
        } else {
            std::borrow::Cow::Owned(modes.into_owned().with_dynamics(&options.dynamics)?)
        };
        let z0 = modes.initial_state(options.tip_deflection_ratio, model.length);
        Ok(Plant {
            modes,
            z0,
            route: options.route,
        })
    }
}

/// The plant modes of `model` on `options.route` with the regularisations of
/// `options.dynamics` ([`PlantModes::with_dynamics`]).
pub fn plant_modes(model: &Model, options: &ResponseOptions) -> Result<PlantModes> {
    Ok(Plant::new(model, options)?.modes.into_owned())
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

fn exact_response(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    options: &ResponseOptions,
) -> Result<ExactResponse> {
    exact_response_of(model, &Plant::new(model, options)?, law, gain)
}

fn exact_response_of(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    gain: f64,
) -> Result<ExactResponse> {
    continued_response_of(model, plant, law, gain, true, None)
}

/// [`exact_response_of`] for the calibration's trials ([`ClosedLoop::continued`]):
/// continued from the previous trial's loop, and uncertified (`certified = false`) for
/// its local steps, whose answer is confirmed by a certified global search.
fn continued_response_of(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    gain: f64,
    certified: bool,
    previous: Option<&ClosedLoop>,
) -> Result<ExactResponse> {
    let closed = ClosedLoop::continued(
        model,
        &plant.modes,
        law,
        gain,
        plant.route,
        certified,
        previous,
    )?;
    response_of(plant, closed)
}

fn response_of(plant: &Plant, closed: ClosedLoop) -> Result<ExactResponse> {
    let gain = closed.gain;
    let (coordinates, error) = closed.initial_coordinates(&plant.z0);
    if error.is_nan() || error > RECONSTRUCTION_TOLERANCE {
        return Err(Error::Numerical {
            stage: "closed-loop response",
            detail: format!(
                "the closed-loop state matrix is (nearly) defective at G = {gain:e}: modal \
                 reconstruction error {error:.1e}"
            ),
        });
    }
    let tip = closed.displacement_output(&plant.modes.tip_deflection);
    let initial_tip_deflection = tip.iter().zip(&plant.z0).map(|(h, z)| h * z).sum();
    let mut outputs = closed.outputs(&[&tip, &closed.voltage_output()], &coordinates);
    let voltage = outputs.pop().expect("two outputs");
    let tip_deflection = outputs.pop().expect("two outputs");
    Ok(ExactResponse {
        closed,
        peak: std::cell::Cell::new(None),
        coordinates,
        tip_deflection,
        voltage,
        initial_tip_deflection,
    })
}

fn default_horizon(closed: &ClosedLoop, options: &ResponseOptions) -> f64 {
    options
        .end_time
        .unwrap_or(DEFAULT_HORIZON_PERIODS * first_period(closed))
}

/// Horizon, settling time, the window shown, and the window searched for the peak voltage:
///
/// - `end_time` if given, for both windows;
/// - else, when the loop settles: shown until 1.25 × the settling time, peak searched over
///   the whole horizon (the envelope stops the search early);
/// - else (unstable or marginal): shown for [`UNSETTLED_WINDOW_PERIODS`], peak searched over
///   the initial transient, [`TRANSIENT_PERIODS`] first-mode periods.
fn windows(
    response: &ExactResponse,
    options: &ResponseOptions,
    locate_settling: bool,
) -> Result<Windows> {
    let horizon = default_horizon(&response.closed, options);
    let level = SETTLING_BAND * response.initial_tip_deflection.abs();
    let period = first_period(&response.closed);
    // Whether it settles is cheap (envelope); where, only when asked (a backward search).
    let settles = response.tip_deflection.settles_by(level, horizon);
    let settling = if settles && locate_settling {
        response.tip_deflection.last_crossing(level, horizon)?
    } else {
        None
    };
    let (shown, peak) = match (options.end_time, settles) {
        (Some(t), _) => (t, t),
        (None, true) => (
            (1.25 * settling.unwrap_or(horizon)).max(4.0 * period),
            horizon,
        ),
        (None, false) => (
            horizon.min(UNSETTLED_WINDOW_PERIODS * period),
            horizon.min(TRANSIENT_PERIODS * period),
        ),
    };
    Ok(Windows {
        horizon,
        settling,
        shown,
        peak,
    })
}

/// See [`windows`].
struct Windows {
    horizon: f64,
    settling: Option<f64>,
    shown: f64,
    peak: f64,
}

/// How far the peak voltage may be off: the eigenvalue errors' effect
/// ([`ClosedLoop::output_error`]) plus the search's own certificate gap.
fn peak_error(response: &ExactResponse, peak: &Peak, window: f64) -> f64 {
    response.closed.output_error(&response.voltage, window) + (peak.upper_bound - peak.value)
}

/// The frequency `|Im λₖ|/2π` (Hz) of the oscillation whose crest a peak of `|y|` at `t`
/// is: the term with the largest share of the curvature `y″(t) = Re Σ aₖ λₖ² e^{λₖt}` in the
/// direction that makes `t` a maximum of `|y|` (the term's own curvature of the sign
/// opposite to `y(t)`). A slow mode usually carries most of the value; the curvature
/// tells which fast mode's crest decides where the maximum sits.
fn carrying_frequency(y: &ExponentialSum, t: f64) -> f64 {
    let direction = -y.value(t).signum();
    let mut best = (f64::NEG_INFINITY, 0.0);
    for (a, l) in y.amplitudes.iter().zip(&y.rates) {
        let curvature = (a * l * l * (l * t).exp()).re * direction;
        if curvature > best.0 {
            best = (curvature, l.im.abs() / (2.0 * std::f64::consts::PI));
        }
    }
    best.1
}

/// Relative size of the perturbations of the probe of
/// [`Simulation::peak_voltage_data_error`]: the entries of `K`
/// and `M` moved by a few rounding errors (each entry is a sum of a few rounded element
/// terms; the backward errors of the factorisations that follow are of the same order).
pub const MODEL_PROBE_RELATIVE: f64 = 4.0 * f64::EPSILON;

/// Safety factor of the probe. Its perturbation has pseudo-random signs, so its effect is
/// one draw of a sum of many small independent contributions, roughly normal with the
/// root-sum-square σ of the sensitivities as standard deviation; so is the effect of the
/// computation's own rounding errors. The probe's change times 10 falls short of another
/// draw's in `(2/π) atan(1/10) ≈ 6 %` of cases.
pub const MODEL_PROBE_SAFETY: f64 = 10.0;

/// Relative change of the probe's peak below which its uncertified roots are accepted.
const PROBE_RECHECK: f64 = 1e-8;

/// [`Simulation::peak_voltage_data_error`]: the loop at the same gain on the model
/// [`Model::perturbed`]`(MODEL_PROBE_RELATIVE, 1)` (plant modes recomputed, roots continued
/// from this loop's), its peak followed from this peak's time; an estimate.
fn plant_data_error(
    model: &Model,
    plant: &Plant,
    response: &ExactResponse,
    peak: &Peak,
    options: &ResponseOptions,
) -> Result<f64> {
    let closed = &response.closed;
    let width = 4.0 * std::f64::consts::PI / closed.omegas.last().copied().unwrap_or(1.0);
    // The moved peaks are compared with this loop's peak found the same way (the follower's
    // maximum and the certified search's differ within their tolerances).
    let base = response.voltage.peak_near(peak.time, width).value;
    let moved_model = model.perturbed(MODEL_PROBE_RELATIVE, 1.0);
    let modes = PlantModes::for_route(&moved_model, plant.route)?;
    let probe = Plant::with_modes(&moved_model, std::borrow::Cow::Owned(modes), options)?;
    let change = |certified: bool| -> Result<f64> {
        let moved = continued_response_of(
            &moved_model,
            &probe,
            closed.law,
            closed.gain,
            certified,
            Some(closed),
        )?;
        Ok((moved.voltage.peak_near(peak.time, width).value - base).abs())
    };
    // Uncertified roots continued from this loop's first; a change that is not negligible
    // (or a failure) is recomputed on certified roots, since a wrong root set shows up as a
    // large change (seen once, at G = 1e12: 5.6e4 V instead of 2e-5 V).
    let quick = change(false).unwrap_or(f64::INFINITY);
    let change = if quick <= PROBE_RECHECK * base {
        quick
    } else {
        change(true)?
    };
    Ok(MODEL_PROBE_SAFETY * change)
}

/// The certified peak `|V(t)|` on `[0, window]`, refused when the closed loop is too
/// ill-conditioned for it to mean anything: before the search when the eigenvalue errors
/// can move `V` by more than [`ACCURACY_LIMIT`] of its envelope `max(E(0), E(window))`
/// (an upper bound of the peak), after it when they can move the peak by more than that fraction of it.
fn checked_peak(response: &ExactResponse, window: f64) -> Result<Peak> {
    if let Some((searched, peak)) = response.peak.get() {
        if searched == window {
            return Ok(peak);
        }
    }
    let peak = search_peak(response, window)?;
    response.peak.set(Some((window, peak)));
    Ok(peak)
}

fn search_peak(response: &ExactResponse, window: f64) -> Result<Peak> {
    let gain = response.closed.gain;
    let inaccurate = |error: f64, of: f64| Error::Numerical {
        stage: "closed-loop response",
        detail: format!(
            "the peak voltage is not accurate at G = {gain:e}: the eigenvalue errors can move \
             V(t) by {error:e} V against {of:e} V (the closed loop is too ill-conditioned at \
             this gain)"
        ),
    };
    let envelope = response
        .voltage
        .envelope(0.0)
        .max(response.voltage.envelope(window));
    let a_priori = response.closed.output_error(&response.voltage, window);
    if a_priori.is_nan() || a_priori > ACCURACY_LIMIT * envelope {
        return Err(inaccurate(a_priori, envelope));
    }
    let peak = response.voltage.peak_abs(window)?;
    let error = peak_error(response, &peak, window);
    if error.is_nan() || error > ACCURACY_LIMIT * peak.value {
        return Err(inaccurate(error, peak.value));
    }
    Ok(peak)
}

/// Peak `|V(t)|` of the exact linear response at gain `gain`: `(peak, time)`, over the
/// window described at `windows`.
pub fn peak_voltage(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    options: &ResponseOptions,
) -> Result<(f64, f64)> {
    let response = exact_response(model, law, gain, options)?;
    let peak = checked_peak(&response, windows(&response, options, false)?.peak)?;
    Ok((peak.value, peak.time))
}

/// Result of a gain calibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Calibration {
    /// The gain `G`.
    pub gain: f64,
    /// The peak voltage it gives (V).
    pub peak_voltage: f64,
    /// Peak evaluations used.
    pub evaluations: usize,
    /// A certified lower bound of every gain whose peak reaches the limit (collocated loops:
    /// `limit / (|J1| ‖s‖ √(2F(0)))`, from `dF/dt ≤ 0`); `None` for non-collocated loops.
    pub lower_bound: Option<f64>,
}

/// The smallest gain whose peak `|V(t)|` equals `voltage_limit` (to
/// [`CALIBRATION_TOLERANCE`]).
///
/// What "smallest" means and how far it is guaranteed: `peak(G)` is the certified maximum
/// of `|V|` ([`ExponentialSum::peak_abs`]) over the window of `windows`, a continuous
/// function of `G` with `peak(0) = 0`. The answer `G*` is the first crossing of the limit
/// met by a walk up from a gain below which no gain can reach it:
///
/// - collocated laws: no gain below `G_low = limit / (|J1| ‖s‖ √(2F(0)))` reaches the limit,
///   a proof (`F` never increases, so `|V| = G |J1| |s·q′| ≤ G |J1| ‖s‖ √(2F(0))` at every
///   gain; reported as [`Calibration::lower_bound`], typically 30–40× below `G*`);
///   non-collocated laws have no such bound;
/// - the walk starts at the estimate `limit / (|J1| E)` (`E` the open-loop rate's
///   envelope, the first-order peak bound for small gains; never below `G_low`) and
///   multiplies the gain by at most ×3 per step (the secant in log–log, clamped); each
///   trial's peak is certified, so a crossing can only be missed below the start or
///   between two trials less than ×3 apart, by a `peak(G)` that rises above the limit and
///   falls back;
/// - that is excluded by brute force, not by a bound: a geometric scan with ratio 1.02 from
///   `G_low` to `G*` on short and long, bare and tip-mass beams of both theories finds no
///   gain below `G*` reaching the limit
///   (`tests/control_certified_stability_and_calibration.rs`).
///
/// After the bracket, the Illinois regula falsi on `ln peak − ln limit` refines to
/// [`CALIBRATION_TOLERANCE`]. Every search is bounded (`MAX_CALIBRATION_STEPS`).
///
/// Speed: the plant modes and the initial state are computed once. The first trial and
/// the search steps run on an uncertified estimate of the loop ([`ClosedLoop::continued`],
/// its Newton iteration continued from the previous trial's roots); the trials follow the
/// last peak locally ([`ExponentialSum::peak_near`]), and each round's gain is confirmed by
/// a certified global search. An unconfirmed gain starts another round from the confirmed
/// peak; after a round whose following did not converge, and in the last round, the trials
/// search the whole window on the estimate. After `FOLLOWING_ROUNDS` (3) unconfirmed
/// rounds the whole iteration is redone with certified roots and global searches.
pub fn calibrate_gain(
    model: &Model,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let plant = Plant::new(model, options)?;
    Ok(calibrate_on(model, &plant, law, voltage_limit, options)?.0)
}

/// [`calibrate_gain`] on plant modes the caller already has (of `model`, on
/// `options.route`: [`PlantModes::for_route`]).
pub fn calibrate_gain_with_modes(
    model: &Model,
    modes: &PlantModes,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let plant = Plant::with_modes(model, std::borrow::Cow::Borrowed(modes), options)?;
    Ok(calibrate_on(model, &plant, law, voltage_limit, options)?.0)
}

/// [`calibrate_gain`] on precomputed plant modes; also returns the exact response at the
/// final gain when the last global peak search computed it (reused by [`simulate`]).
fn calibrate_on(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<(Calibration, Option<ExactResponse>)> {
    if law == ControlLaw::None {
        return Err(Error::invalid(
            "control.law",
            "cannot calibrate the gain of law = \"none\"",
        ));
    }
    require_positive("control.voltage_limit", voltage_limit)?;
    let evaluations = std::cell::Cell::new(0usize);
    let last_global: std::cell::RefCell<Option<ExactResponse>> = std::cell::RefCell::new(None);
    // Open-loop rate envelope at t = 0 gives a first estimate.
    let open = exact_response_of(model, plant, law, 0.0)?;
    let rate = open.closed.output(
        &open.closed.rate_output(&plant.modes.feedback(law)),
        &open.coordinates,
    );
    let j1 = model.section.actuation_coefficient.abs();
    let bound = rate.envelope(0.0);
    if !(j1 > 0.0 && bound > 0.0) {
        return Err(Error::invalid(
            "control",
            "the actuators cannot act on this beam (J1 = 0 or no feedback signal)",
        ));
    }
    // V = G J1 φ̇ ⇒ G ≈ V/(|J1| max φ̇), with the open-loop envelope as max φ̇.
    let estimate = voltage_limit / (j1 * bound);
    // For a collocated (dissipative) loop F never increases, so at every gain
    // |φ̇| = |s·q′| ≤ ‖s‖ ‖q′‖ ≤ ‖s‖ √(2F(0)) and peak(G) ≤ G |J1| ‖s‖ √(2F(0)):
    // no gain below `lower` reaches the limit.
    let lower = if crate::analysis::closed_loop::collocated(
        &open.closed.modal_actuator,
        &open.closed.modal_feedback,
    ) {
        let energy2 = plant.z0.iter().map(|x| x * x).sum::<f64>(); // 2 F(0)
        let s_norm = open
            .closed
            .modal_feedback
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        Some(voltage_limit / (j1 * s_norm * energy2.sqrt()))
    } else {
        None
    };
    let start = lower.map_or(estimate, |g| g.max(estimate));
    let previous: std::cell::RefCell<Option<ClosedLoop>> = std::cell::RefCell::new(None);
    let global = |g: f64| -> Result<(f64, f64)> {
        evaluations.set(evaluations.get() + 1);
        let response =
            continued_response_of(model, plant, law, g, true, previous.borrow().as_ref())?;
        let peak = checked_peak(&response, windows(&response, options, false)?.peak)?;
        *last_global.borrow_mut() = Some(response);
        Ok((peak.value, peak.time))
    };
    // The trials run on uncertified roots (their answer is confirmed by `global`). They
    // follow the peak locally from where it was last seen (the window is a few periods of
    // the fastest mode around it), or, when `wide`, search the whole window: the first
    // trial (which only proposes where the peak is) and the trials after a failed round.
    let last_time = std::cell::Cell::new(f64::NAN);
    let wide = std::cell::Cell::new(true);
    let follow_width =
        4.0 * std::f64::consts::PI / open.closed.omegas.last().copied().unwrap_or(1.0);
    let local = |g: f64| -> Result<(f64, f64)> {
        evaluations.set(evaluations.get() + 1);
        let response =
            continued_response_of(model, plant, law, g, false, previous.borrow().as_ref())?;
        let window = windows(&response, options, false)?.peak;
        let peak = if wide.get() {
            response.voltage.peak_abs(window)?
        } else {
            response
                .voltage
                .peak_near(last_time.get().min(window), follow_width)
        };
        last_time.set(peak.time);
        *previous.borrow_mut() = Some(response.closed);
        Ok((peak.value, peak.time))
    };
    let (p0, _) = local(start).map_err(|e| match e {
        Error::Numerical { detail, .. } => Error::Numerical {
            stage: "gain calibration",
            detail: format!(
                "the first trial gain G = {start:e} (the first-order estimate for \
                 {voltage_limit} V) failed: {detail}. Lower control.voltage_limit or give \
                 control.gain"
            ),
        },
        other => other,
    })?;
    wide.set(false);
    // Follow, confirm globally; when the global maximum has moved to another oscillation,
    // follow again from the confirmed gain and the new maximum. When following does not
    // converge (a lobe wider than the window, or two lobes of nearly equal height that the
    // follower alternates between), and in the last round, the trials search the whole
    // window on uncertified roots instead.
    let (mut from, mut from_peak) = (start, p0);
    for round in 0..FOLLOWING_ROUNDS {
        if round + 1 == FOLLOWING_ROUNDS {
            wide.set(true);
        }
        let steps = if wide.get() {
            MAX_CALIBRATION_STEPS
        } else {
            MAX_FOLLOWING_STEPS
        };
        let followed = solve_for_limit(from, from_peak, voltage_limit, &local, steps);
        let Ok((gain, peak)) = followed else {
            if wide.replace(true) {
                break;
            }
            continue;
        };
        // (A failed confirmation falls through to the global iteration, which says why.)
        let Ok((confirmed, time)) = global(gain) else {
            break;
        };
        if (confirmed - peak).abs() <= CALIBRATION_TOLERANCE * voltage_limit {
            let calibration = Calibration {
                gain,
                peak_voltage: confirmed,
                evaluations: evaluations.get(),
                lower_bound: lower,
            };
            return Ok((calibration, last_global.into_inner()));
        }
        (from, from_peak) = (gain, confirmed);
        last_time.set(time);
    }
    // Still not confirmed (the uncertified roots mislead the search): redo with certified
    // roots throughout, from the certified peak at the first trial gain.
    let (p0, _) = global(start)?;
    let (gain, peak) = solve_for_limit(start, p0, voltage_limit, &global, MAX_CALIBRATION_STEPS)?;
    let calibration = Calibration {
        gain,
        peak_voltage: peak,
        evaluations: evaluations.get(),
        lower_bound: lower,
    };
    Ok((calibration, last_global.into_inner()))
}

/// Rounds of following and global confirmation before the calibration iterates globally.
const FOLLOWING_ROUNDS: usize = 3;

/// Most peak evaluations one bracketing + regula falsi may use with the global peak.
const MAX_CALIBRATION_STEPS: usize = 200;

/// ... and while following the peak locally (it normally needs 4–8; more means the
/// followed maximum is not the global one, and the global search takes over).
const MAX_FOLLOWING_STEPS: usize = 16;

/// Bracket from below and regula falsi (Illinois) on `ln peak(G) = ln limit`. The walk up
/// grows the gain by at most ×3 per step, so that a pair of roots close together is not
/// jumped over on the way to the smallest one.
fn solve_for_limit(
    start: f64,
    start_peak: f64,
    voltage_limit: f64,
    peak_at: &dyn Fn(f64) -> Result<(f64, f64)>,
    max_steps: usize,
) -> Result<(f64, f64)> {
    let target = voltage_limit.ln();
    let mut steps = 0usize;
    let mut count = || {
        steps += 1;
        if steps > max_steps {
            Err(Error::Numerical {
                stage: "gain calibration",
                detail: format!("no gain found with peak {voltage_limit} V in {max_steps} steps"),
            })
        } else {
            Ok(())
        }
    };
    let (mut g, mut p) = (start, start_peak);
    let (mut lo, mut p_lo, mut hi, mut p_hi);
    if p < voltage_limit {
        lo = g;
        p_lo = p;
        loop {
            count()?;
            let previous = (g, p);
            g *= (voltage_limit / p.max(f64::MIN_POSITIVE)).clamp(1.05, 3.0);
            p = match peak_at(g) {
                Ok((peak, _)) => peak,
                Err(Error::Numerical { detail, .. }) => {
                    return Err(Error::Numerical {
                        stage: "gain calibration",
                        detail: format!(
                            "no gain up to G = {:e} reaches {voltage_limit} V (peak {:e} V \
                             there); the next trial failed: {detail}. Lower \
                             control.voltage_limit (the peak voltage levels off as the gain \
                             pins the tip rotation) or give control.gain",
                            previous.0, previous.1
                        ),
                    })
                }
                Err(e) => return Err(e),
            };
            if p >= voltage_limit {
                hi = g;
                p_hi = p;
                break;
            }
            lo = g;
            p_lo = p;
        }
    } else {
        hi = g;
        p_hi = p;
        loop {
            count()?;
            g *= (voltage_limit / p).clamp(0.1, 0.95);
            p = peak_at(g)?.0;
            if p < voltage_limit {
                lo = g;
                p_lo = p;
                break;
            }
            hi = g;
            p_hi = p;
        }
    }
    if p_lo.is_nan() || p_lo <= 0.0 {
        // A zero peak at the lower end: keep ln finite (the update falls back to bisection).
        p_lo = f64::MIN_POSITIVE;
    }
    let (mut x_lo, mut f_lo) = (lo.ln(), p_lo.ln() - target);
    let (mut x_hi, mut f_hi) = (hi.ln(), p_hi.ln() - target);
    let mut best = (hi, p_hi);
    let mut side = 0;
    while (best.1 - voltage_limit).abs() > CALIBRATION_TOLERANCE * voltage_limit {
        count()?;
        let mut x = (x_lo * f_hi - x_hi * f_lo) / (f_hi - f_lo);
        if !x.is_finite() || x <= x_lo.min(x_hi) || x >= x_lo.max(x_hi) {
            x = 0.5 * (x_lo + x_hi);
        }
        let gain = x.exp();
        let peak = peak_at(gain)?.0;
        let f = peak.ln() - target;
        if (peak - voltage_limit).abs() < (best.1 - voltage_limit).abs() {
            best = (gain, peak);
        }
        if f >= 0.0 {
            x_hi = x;
            f_hi = f;
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        } else {
            x_lo = x;
            f_lo = f;
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        }
    }
    Ok(best)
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
            let plant = Plant::new(model, options)?;
            let (gain, last) = match controller.gain {
                Gain::Fixed(g) => (g, None),
                Gain::Calibrated { voltage_limit } => {
                    let (calibration, last) =
                        calibrate_on(model, &plant, law, voltage_limit, options)
                            .map_err(hint(voltage_limit))?;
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
                Gain::Calibrated { voltage_limit } => {
                    calibrate_gain(model, law, voltage_limit, options)
                        .map_err(hint(voltage_limit))?
                        .gain
                }
            };
            simulate_saturated(model, law, gain, limit, options, sink)
        }
    }
}

/// Above this `L/h` a failed calibration always suggests a shorter beam.
const SLENDER_HINT_ASPECT_RATIO: f64 = 500.0;

/// A failed gain calibration, with what to change.
pub fn with_calibration_hint(error: Error, model: &Model, voltage_limit: f64) -> Error {
    match error {
        Error::Numerical {
            stage: "gain calibration",
            detail,
        } if !detail.contains("control.voltage_limit")
            || model.length > SLENDER_HINT_ASPECT_RATIO * model.section.thickness =>
        {
            Error::Numerical {
                stage: "gain calibration",
                detail: format!(
                "{detail}; at L/h = {:.4e} no gain may make the peak voltage {voltage_limit} V: \
                 lower beam.aspect_ratio (the calibration works up to L/h of a few hundred \
                 for the paper's stack), change control.voltage_limit, or give a fixed \
                 control.gain instead",
                model.length / model.section.thickness
            ),
            }
        }
        other => other,
    }
}

/// Number of output intervals of `[0, end]` at `step` (the times are `i·step`, the last
/// clipped to `end`).
fn output_intervals(end: f64, step: f64) -> f64 {
    (end / step).ceil()
}

fn simulate_exact(
    model: &Model,
    plant: &Plant,
    response: ExactResponse,
    options: &ResponseOptions,
    sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    let closed = &response.closed;
    let (law, gain) = (closed.law, closed.gain);
    let stability = closed.stability();
    let Windows {
        horizon,
        settling: settling_time,
        shown,
        peak: peak_window,
    } = windows(&response, options, true)?;
    let end = options.history_end.unwrap_or(shown);
    let peak = checked_peak(&response, peak_window)?;
    let peak_voltage_error = peak_error(&response, &peak, peak_window);
    let peak_voltage_data_error = plant_data_error(model, plant, &response, &peak, options)?;
    if peak_voltage_data_error.is_nan()
        || peak_voltage_error + peak_voltage_data_error > ACCURACY_LIMIT * peak.value
    {
        return Err(Error::Numerical {
            stage: "closed-loop response",
            detail: format!(
                "the peak voltage is not accurate at G = {gain:e}: rounding-level errors of \
                 K and M move it by about {peak_voltage_data_error:e} V of {:e} V (the closed \
                 loop is too ill-conditioned at this gain)",
                peak.value
            ),
        });
    }
    let level = SETTLING_BAND * response.initial_tip_deflection.abs();
    let tip_deflection_error = match settling_time {
        Some(t) => {
            let error = closed.output_error(&response.tip_deflection, t.max(first_period(closed)));
            if error.is_nan() || error > SETTLING_ACCURACY_LIMIT * level {
                return Err(Error::Numerical {
                    stage: "closed-loop response",
                    detail: format!(
                        "the settling time is not accurate at G = {gain:e}: the eigenvalue \
                         errors can move W(L,t) by {error:e} m against a band of {level:e} m"
                    ),
                });
            }
            Some(error)
        }
        None => None,
    };
    let settling = settling_status(settling_time, &stability, &response.tip_deflection);
    let period = first_period(closed);
    let step = options
        .output_step
        .unwrap_or(period / DEFAULT_POINTS_PER_PERIOD);
    if let Some(sink) = sink {
        check_history(model, options, sink, output_intervals(end, step) + 1.0)?;
        exact_history(model, plant, &response, end, step, sink)?;
    }
    let history = TimeHistory::default();
    let growing_tip_component = (stability.verdict == Verdict::Unstable)
        .then(|| {
            let y = &response.tip_deflection;
            y.amplitudes
                .iter()
                .zip(&y.rates)
                .filter(|(a, l)| l.re > 0.0 && a.norm() > 0.0)
                .max_by(|x, y| x.1.re.total_cmp(&y.1.re))
                .map(|(a, l)| [l.re, l.im.abs() / (2.0 * std::f64::consts::PI), a.norm()])
        })
        .flatten();
    Ok(Simulation {
        law,
        gain,
        saturation: None,
        method: Method::Exact,
        growing_tip_component,
        peak_voltage: peak.value,
        peak_voltage_time: peak.time,
        peak_voltage_frequency: Some(carrying_frequency(&response.voltage, peak.time)),
        peak_window,
        initial_tip_deflection: response.initial_tip_deflection,
        settling_time,
        settling,
        peak_voltage_error: Some(peak_voltage_error),
        peak_voltage_data_error: Some(peak_voltage_data_error),
        tip_deflection_error,
        horizon,
        stability,
        history,
    })
}

/// What a missing settling time means.
fn settling_status(
    settling_time: Option<f64>,
    stability: &Stability,
    tip_deflection: &ExponentialSum,
) -> Settling {
    if settling_time.is_some() {
        Settling::Settled
    } else if tip_deflection.grows() && stability.verdict == Verdict::Unstable {
        Settling::Never
    } else if stability.undecided_modes > 0 {
        Settling::Undecided
    } else {
        Settling::NotWithinHorizon
    }
}

/// Samples every history of the exact response on the output times: linear outputs from
/// their exponential sums (all share the exponents, advanced by the recurrence
/// `e^{λ(t+Δt)} = e^{λt} e^{λΔt}` and re-seeded every 256 steps), `F = ½‖z‖²` from the
/// state, `dF/dt = −G J1² (D·Δ′)(r·Δ′)`.
fn exact_history(
    model: &Model,
    plant: &Plant,
    response: &ExactResponse,
    end: f64,
    step: f64,
    sink: &mut dyn HistorySink,
) -> Result<()> {
    let closed = &response.closed;
    let c = &response.coordinates;
    let modes = &plant.modes;
    // Outputs in a fixed order: W, φ, V, D·Δ′, r·Δ′, then (charge, current) per sensor.
    let mut rows = vec![
        closed.displacement_output(&modes.tip_rotation),
        closed.rate_output(&modes.actuator),
        closed.rate_output(&modes.feedback(closed.law)),
    ];
    for charge in &modes.sensor_charges {
        rows.push(closed.displacement_output(charge));
        rows.push(closed.rate_output(charge));
    }
    let row_refs: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
    let mut computed = closed.outputs(&row_refs, c).into_iter();
    let mut outputs = vec![response.tip_deflection.clone()];
    outputs.push(computed.next().expect("tip rotation"));
    outputs.push(response.voltage.clone());
    outputs.extend(computed);
    let rates = outputs[0].rates.clone();
    // The state's residue vectors rₖ (×2 for a conjugate pair) as the columns of R, so that
    // z(t) = Re R e(t), e(t) = (e^{λₖt})ₖ: a chunk of samples at once is one product R E.
    let size = 2 * closed.modes_count();
    let reps = rates.len();
    let state_bytes = (size * reps * std::mem::size_of::<c64>()) as f64;
    if state_bytes > MAX_STATE_BYTES {
        return Err(Error::invalid(
            "simulation",
            format!(
                "the energy history F(t) of {} modes needs the {size} × {reps} closed-loop \
                 state modes ({}): above {}; refine less, or run without the history \
                 (--json summary)",
                closed.modes_count(),
                crate::budget::bytes_text(state_bytes),
                crate::budget::bytes_text(MAX_STATE_BYTES)
            ),
        ));
    }
    let state_modes = closed.state_modes(c);
    // Re z = Re R Re e − Im R Im e: two real products instead of one complex one.
    let residues_re = Mat::<f64>::from_fn(size, reps, |i, k| state_modes[k][i].re);
    let residues_im = Mat::<f64>::from_fn(size, reps, |i, k| -state_modes[k][i].im);
    drop(state_modes);
    let j1 = closed.actuation_coefficient;
    let damping = closed.gain * j1 * j1;
    let sensors = model.sensor_capacitances.len();
    let mut sensor_voltages = vec![0.0; sensors];
    let mut sensor_currents = vec![0.0; sensors];
    let mut exps: Vec<c64> = Vec::new();
    // Times i·step, the last clipped to `end`, without repeats; the first gap is the
    // uniform step of the recurrence.
    let intervals = output_intervals(end, step) as usize;
    let uniform_step = if intervals >= 1 { step.min(end) } else { 0.0 };
    let factors: Vec<c64> = rates.iter().map(|l| (l * uniform_step).exp()).collect();
    let mut previous: Option<f64> = None;
    let mut n = 0usize;
    let mut times: Vec<f64> = Vec::with_capacity(HISTORY_CHUNK);
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(HISTORY_CHUNK);
    let mut chunk = Mat::<c64>::zeros(reps, HISTORY_CHUNK);
    // F = ½ ‖Re R e‖² of every column of a chunk, the columns split over rayon's threads.
    let energies = |chunk: &Mat<c64>, columns: usize| -> Vec<f64> {
        use rayon::prelude::*;
        let block = columns.div_ceil(2 * rayon::current_num_threads()).max(1);
        (0..columns)
            .step_by(block)
            .collect::<Vec<usize>>()
            .into_par_iter()
            .flat_map_iter(|first| {
                let width = block.min(columns - first);
                let part = chunk.subcols(first, width);
                let (re, im) = (
                    Mat::<f64>::from_fn(reps, width, |k, s| part[(k, s)].re),
                    Mat::<f64>::from_fn(reps, width, |k, s| part[(k, s)].im),
                );
                let mut z = Mat::<f64>::zeros(size, width);
                let product = |z: &mut Mat<f64>, a: &Mat<f64>, b: &Mat<f64>, accum| {
                    faer::linalg::matmul::matmul(
                        z.as_mut(),
                        accum,
                        a.as_ref(),
                        b.as_ref(),
                        1.0,
                        faer::Par::Seq,
                    )
                };
                product(&mut z, &residues_re, &re, faer::Accum::Replace);
                product(&mut z, &residues_im, &im, faer::Accum::Add);
                (0..width)
                    .map(|s| 0.5 * (0..size).map(|i| z[(i, s)].powi(2)).sum::<f64>())
                    .collect::<Vec<f64>>()
            })
            .collect()
    };
    let mut flush =
        |times: &mut Vec<f64>, values: &mut Vec<Vec<f64>>, chunk: &Mat<c64>| -> Result<()> {
            let columns = times.len();
            let energy_of = energies(chunk, columns);
            for (s, (t, values)) in times.iter().zip(values.iter()).enumerate() {
                let energy = energy_of[s];
                // Outputs: W, φ, V, D·Δ′, r·Δ′, then (charge, current) per sensor.
                for (k, capacitance) in model.sensor_capacitances.iter().enumerate() {
                    sensor_voltages[k] = values[5 + 2 * k] / capacitance;
                    sensor_currents[k] = values[6 + 2 * k];
                }
                sink.record(&HistorySample {
                    time: *t,
                    tip_deflection: values[0],
                    tip_rotation: values[1],
                    voltage: values[2],
                    energy,
                    energy_rate: -damping * values[3] * values[4],
                    sensor_voltages: &sensor_voltages,
                    sensor_currents: &sensor_currents,
                })?;
            }
            times.clear();
            values.clear();
            Ok(())
        };
    for i in 0..=intervals {
        let t = (i as f64 * step).min(end);
        if previous == Some(t) {
            continue;
        }
        let uniform =
            previous.is_some_and(|p| n % 256 != 0 && (t - p - uniform_step).abs() < 1e-9 * t);
        if uniform {
            for (e, f) in exps.iter_mut().zip(&factors) {
                *e *= f;
            }
        } else {
            exps = rates.iter().map(|l| (l * t).exp()).collect();
        }
        let column = times.len();
        for (k, e) in exps.iter().enumerate() {
            chunk[(k, column)] = *e;
        }
        values.push(
            outputs
                .iter()
                .map(|y| {
                    y.amplitudes
                        .iter()
                        .zip(&exps)
                        .map(|(a, e)| (a * e).re)
                        .sum()
                })
                .collect(),
        );
        times.push(t);
        if times.len() == HISTORY_CHUNK {
            flush(&mut times, &mut values, &chunk)?;
        }
        previous = Some(t);
        n += 1;
    }
    if !times.is_empty() {
        flush(&mut times, &mut values, &chunk)?;
    }
    Ok(())
}

/// Samples per product `R E` of [`exact_history`].
const HISTORY_CHUNK: usize = 256;

/// The largest matrix of closed-loop state modes [`exact_history`] holds for `F(t)` (B).
const MAX_STATE_BYTES: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;

fn empty_history(model: &Model) -> TimeHistory {
    let sensors = model.sensor_charge_rows.len();
    TimeHistory {
        sensor_voltages: vec![Vec::new(); sensors],
        sensor_currents: vec![Vec::new(); sensors],
        ..TimeHistory::default()
    }
}

/// Newmark average-acceleration integration of the saturated loop in modal coordinates:
///
/// ```text
/// q″ + Ω² q = b J1 V,   V = sat_L(−G J1 s·q′)
/// q_{n+1} = q_n + Δt q′_n + Δt²/4 (a_n + a_{n+1}),   q′_{n+1} = q′_n + Δt/2 (a_n + a_{n+1})
/// ```
///
/// The feedback is implicit: `V_{n+1}` uses `q′_{n+1}`. Unsaturated, the step is a linear
/// solve with the rank-one matrix `I + Δt²/4 Ω² + (Δt/2) G J1² b sᵀ` (Sherman–Morrison);
/// saturated, `V_{n+1} = ±L` is known. The unsaturated solution is tried first and the clip
/// applied if it commands more than the limit.
///
/// The scheme is invariant under the change of variables `Δ = Φ q`: this is Newmark on
/// `M Δ″ + K Δ = D J1 V` itself, with the effective matrix `M + Δt²/4 K` diagonalised once
/// by the plant modes instead of factored, every step O(N), and every output a projection
/// (the structured plant modes suffice).
///
/// Time step (when `simulation.time_step` is not given): average acceleration is
/// unconditionally stable, so the step is chosen for accuracy in the modes that carry the
/// response, not for the shortest FE period: the energy-weighted period error is kept
/// below [`PERIOD_ERROR_TOLERANCE`] ([`carrying_step`]); the modes above respond
/// quasi-statically to the actuator and are integrated stably, with bounded phase. The
/// step is never above the output step.
fn simulate_saturated(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    limit: f64,
    options: &ResponseOptions,
    mut sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    let plant = Plant::new(model, options)?;
    let closed = ClosedLoop::with_route(model, &plant.modes, law, gain, plant.route)?;
    let stability = closed.stability();
    let modes = &plant.modes;
    let n = closed.modes_count();
    let omegas = &closed.omegas;
    let z0 = &plant.z0;
    let mut q: Vec<f64> = (0..n).map(|k| z0[k] / omegas[k]).collect();
    let mut qd: Vec<f64> = z0[n..].to_vec();
    let j1 = closed.actuation_coefficient;
    let b: Vec<f64> = closed.modal_actuator.iter().map(|x| x * j1).collect(); // force per volt
    let s = &closed.modal_feedback;
    let g = gain * j1; // V = −g s·q′
    let clip = |v: f64| v.clamp(-limit, limit);
    let period = first_period(&closed);
    let output_step = options
        .output_step
        .unwrap_or(period / DEFAULT_POINTS_PER_PERIOD);
    let dt_target = options
        .time_step
        .unwrap_or_else(|| carrying_step(omegas, z0, &b, limit, output_step))
        .min(output_step);
    let substeps = (output_step / dt_target).ceil().max(1.0) as usize;
    let dt = output_step / substeps as f64;
    let horizon = default_horizon(&closed, options);
    let tip = &modes.tip_deflection;
    let initial: f64 = (0..n).map(|k| tip[k] * q[k]).sum();
    let level = SETTLING_BAND * initial.abs();
    // Energy bound: |W(L)| ≤ sqrt(2 F c_Wᵀ K⁻¹ c_W), c_Wᵀ K⁻¹ c_W = Σ (Φᵀc_W)² / ω².
    let compliance: f64 = (0..n).map(|k| (tip[k] / omegas[k]).powi(2)).sum();
    let collocated = closed.dissipative();
    let accel = |q: &[f64], v: f64| -> Vec<f64> {
        (0..n)
            .map(|k| -omegas[k] * omegas[k] * q[k] + b[k] * v)
            .collect()
    };
    let command = |qd: &[f64]| -g * (0..n).map(|k| s[k] * qd[k]).sum::<f64>();
    let mut voltage = clip(command(&qd));
    let mut a = accel(&q, voltage);
    let diag: Vec<f64> = (0..n)
        .map(|k| 1.0 + 0.25 * dt * dt * omegas[k] * omegas[k])
        .collect();
    let energy_of = |q: &[f64], qd: &[f64]| {
        0.5 * (0..n)
            .map(|k| (omegas[k] * q[k]).powi(2) + qd[k] * qd[k])
            .sum::<f64>()
    };
    let mut t = 0.0;
    let mut peak = (voltage.abs(), 0.0);
    let mut last_outside = 0.0;
    let mut previous_w = initial;
    let mut settled_at = None;
    let end = options.end_time.unwrap_or(horizon);
    // An explicit horizon is checked against the time limit (the default one is bounded
    // and a collocated loop stops at settling); the history against the output limits.
    if options.end_time.is_some() {
        let keys = if options.time_step.is_some() {
            "simulation.time_step"
        } else {
            "simulation.end_time"
        };
        options.limits.check_steps(end / dt, n, keys)?;
    }
    if let Some(sink) = sink.as_deref() {
        check_history(model, options, sink, (end / output_step).ceil() + 1.0)?;
    }
    let record = |sink: &mut dyn HistorySink, t: f64, q: &[f64], qd: &[f64], voltage: f64| {
        let project = |p: &[f64], x: &[f64]| (0..n).map(|k| p[k] * x[k]).sum::<f64>();
        let sensor_voltages: Vec<f64> = modes
            .sensor_charges
            .iter()
            .zip(&model.sensor_capacitances)
            .map(|(p, c)| project(p, q) / c)
            .collect();
        let sensor_currents: Vec<f64> = modes
            .sensor_charges
            .iter()
            .map(|p| project(p, qd))
            .collect();
        sink.record(&HistorySample {
            time: t,
            tip_deflection: project(tip, q),
            tip_rotation: project(&modes.tip_rotation, q),
            voltage,
            energy: energy_of(q, qd),
            energy_rate: voltage * project(&b, qd),
            sensor_voltages: &sensor_voltages,
            sensor_currents: &sensor_currents,
        })
    };
    if let Some(sink) = sink.as_deref_mut() {
        record(sink, t, &q, &qd, voltage)?;
    }
    let mut step_index = 0usize;
    // Sherman–Morrison data of (diag + (dt/2) g b sᵀ), fixed for the run.
    let u: Vec<f64> = (0..n).map(|k| 0.5 * dt * g * b[k] / diag[k]).collect();
    let su: f64 = (0..n).map(|k| s[k] * u[k]).sum();
    let mut qp = vec![0.0; n];
    let mut vp = vec![0.0; n];
    let mut y = vec![0.0; n];
    while t < end - 0.5 * dt {
        // Predictors.
        for k in 0..n {
            qp[k] = q[k] + dt * qd[k] + 0.25 * dt * dt * a[k];
            vp[k] = qd[k] + 0.5 * dt * a[k];
        }
        // Unsaturated: (diag + (dt/2) g b sᵀ) a = −Ω² qp − g b (s·vp).
        let s_vp: f64 = (0..n).map(|k| s[k] * vp[k]).sum();
        for k in 0..n {
            y[k] = (-omegas[k] * omegas[k] * qp[k] - g * b[k] * s_vp) / diag[k];
        }
        let sy: f64 = (0..n).map(|k| s[k] * y[k]).sum();
        for k in 0..n {
            a[k] = y[k] - u[k] * sy / (1.0 + su);
            qd[k] = vp[k] + 0.5 * dt * a[k];
        }
        let mut v_new = command(&qd);
        if v_new.abs() > limit {
            v_new = limit.copysign(v_new);
            for k in 0..n {
                a[k] = (-omegas[k] * omegas[k] * qp[k] + b[k] * v_new) / diag[k];
                qd[k] = vp[k] + 0.5 * dt * a[k];
            }
        }
        for k in 0..n {
            q[k] = qp[k] + 0.25 * dt * dt * a[k];
        }
        voltage = v_new;
        t += dt;
        step_index += 1;
        if voltage.abs() > peak.0 {
            peak = (voltage.abs(), t);
        }
        let w: f64 = (0..n).map(|k| tip[k] * q[k]).sum();
        if w.abs() >= level {
            last_outside = t;
        } else if previous_w.abs() >= level {
            // Crossing inside this step: linear interpolation of |W|.
            let f0 = previous_w.abs() - level;
            let f1 = w.abs() - level;
            last_outside = t - dt + dt * f0 / (f0 - f1);
        }
        previous_w = w;
        if step_index % substeps == 0 {
            if let Some(sink) = sink.as_deref_mut() {
                record(sink, t, &q, &qd, voltage)?;
            }
            if collocated
                && options.end_time.is_none()
                && (2.0 * energy_of(&q, &qd) * compliance).sqrt() < level
            {
                settled_at = Some(last_outside);
                break;
            }
        }
    }
    let settling_time = if collocated && options.end_time.is_none() {
        settled_at
    } else {
        // Without the energy bound, accept the last crossing only if the response then
        // stayed in the band for the last fifth of the horizon.
        (last_outside < 0.8 * t).then_some(last_outside)
    };
    Ok(Simulation {
        law,
        gain,
        saturation: Some(limit),
        method: Method::Newmark,
        growing_tip_component: None,
        peak_voltage: peak.0,
        peak_voltage_time: peak.1,
        peak_voltage_frequency: None,
        peak_window: t,
        initial_tip_deflection: initial,
        settling_time,
        settling: if settling_time.is_some() {
            Settling::Settled
        } else {
            Settling::NotWithinHorizon
        },
        peak_voltage_error: None,
        peak_voltage_data_error: None,
        tip_deflection_error: None,
        horizon: t,
        stability,
        history: TimeHistory::default(),
    })
}

/// The default Newmark step keeps the energy-weighted period error of the trapezoidal rule
/// below this fraction (see `carrying_step`).
pub const PERIOD_ERROR_TOLERANCE: f64 = 1e-4;

/// The default Newmark step of [`simulate_saturated`]. Average acceleration has no
/// amplitude error and the relative period error `(ωΔt)²/12` in a mode of frequency ω;
/// weighting each mode by its energy `eₖ = max(initial, quasi-static under the full
/// actuator voltage ½ (J1 L bₖ / ωₖ)²)`, the step is the largest (up to `largest`) with
///
/// ```text
/// Σₖ eₖ min(1, (ωₖ Δt)²/12) / Σₖ eₖ ≤ PERIOD_ERROR_TOLERANCE
/// ```
///
/// (a mode whose period is not resolved counts with its whole energy). `b` is the modal
/// force per volt, `z0` the scaled initial state.
fn carrying_step(omegas: &[f64], z0: &[f64], b: &[f64], limit: f64, largest: f64) -> f64 {
    let n = omegas.len();
    let energies: Vec<f64> = (0..n)
        .map(|k| {
            let initial = 0.5 * (z0[k] * z0[k] + z0[n + k] * z0[n + k]);
            let forced = 0.5 * (b[k] * limit / omegas[k]).powi(2);
            initial.max(forced)
        })
        .collect();
    let total: f64 = energies.iter().sum();
    let error = |dt: f64| {
        energies
            .iter()
            .zip(omegas)
            .map(|(e, w)| e * ((w * dt).powi(2) / 12.0).min(1.0))
            .sum::<f64>()
            / total
    };
    if total.is_nan() || total <= 0.0 || error(largest) <= PERIOD_ERROR_TOLERANCE {
        return largest;
    }
    // Bisection in log Δt between the step that resolves every mode and `largest`.
    let (mut lo, mut hi) = (
        (2.0 * std::f64::consts::PI / omegas[n - 1] / 20.0).min(largest),
        largest,
    );
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if error(mid) <= PERIOD_ERROR_TOLERANCE {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// `‖x‖²` helper used by tests of the energy identity.
pub fn mechanical_energy(model: &Model, displacement: &[f64], velocity: &[f64]) -> f64 {
    0.5 * linalg::quadratic_form(model.mass.as_ref(), velocity, velocity)
        + 0.5 * linalg::quadratic_form(model.stiffness.as_ref(), displacement, displacement)
}
