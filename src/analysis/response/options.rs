//! Options of a response computation and the types of its result: [`ResponseOptions`],
//! the [`Simulation`] it gives and its sampled histories ([`TimeHistory`], [`HistorySink`]),
//! with the constants that set their defaults and the accuracy a result must reach.

use serde::Serialize;

use crate::analysis::closed_loop::{Route, Stability};
use crate::budget::Limits;
use crate::control::ControlLaw;
use crate::dynamics::LoopDynamics;
use crate::error::{require_positive, Result};
use crate::model::Model;

/// Default `W(L,0)/L` (paper: 5 % of the length).
pub const DEFAULT_TIP_DEFLECTION_RATIO: f64 = 0.05;

/// Settling band: 2 % of the initial tip deflection (paper, Figure 4).
pub const SETTLING_BAND: f64 = 0.02;

/// Default horizon: this many periods of the first plant mode (long enough for every
/// calibrated case of the paper to settle many times over).
pub const DEFAULT_HORIZON_PERIODS: f64 = 5000.0;

/// Window shown when the response does not settle (unstable or marginal loop): this many
/// periods of the first plant mode, or less for a loop so unstable that its response would
/// grow more than 1e100-fold (the history stays finite).
pub const UNSETTLED_WINDOW_PERIODS: f64 = 200.0;

/// Window searched for the peak voltage when the response does not settle: the initial
/// transient, this many periods of the first plant mode. (The voltage of an unstable loop
/// grows without bound, so its "largest |V(t)|" only has a meaning on a stated window; the
/// transient is where the paper's 500 V criterion bites, and the peak of every settling case
/// of the paper lies within its first quarter period.)
pub const TRANSIENT_PERIODS: f64 = 1.0;

/// Default output points per period of the first plant mode.
pub const DEFAULT_POINTS_PER_PERIOD: f64 = 40.0;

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
    /// Sample the time histories (`false`, the default, for runs that need only the
    /// summary numbers: a history can be long; case files and [`crate::Case::simulate`]
    /// turn it on).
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
            record_history: false,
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
    /// `dF/dt` of the actuators (W): the power `Σ_j J1_j V_j (D_j·Δ′)` the applied
    /// voltages put into the beam (eq. 19); with structural damping `F` falls faster, by the
    /// damping's own loss.
    pub energy_rate: Vec<f64>,
    /// Sensor voltages `V_k = q_k/C_s` (V), one series per sensor (eq. 15).
    pub sensor_voltages: Vec<Vec<f64>>,
    /// Sensor currents `i_k = dq_k/dt` (A), one series per sensor (eq. 16).
    pub sensor_currents: Vec<Vec<f64>>,
    /// With several channels, every channel's applied voltage `V_j(t)` (V), one series per
    /// channel in channel order (the first is `voltage`); empty for one channel.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_voltages: Vec<Vec<f64>>,
    /// With several channels, the channel (numbered from 1 at `x = 0`) of each series of
    /// `sensor_voltages` and `sensor_currents`, which then hold every channel's sensors in
    /// channel order; empty for one channel (whose sensors they are).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sensor_channels: Vec<usize>,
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
    /// Actuator voltage `V(t)` (V) (the first channel's when there are several).
    pub voltage: f64,
    /// Lyapunov functional `F(t)` (J).
    pub energy: f64,
    /// `dF/dt` of the actuators (W), as [`TimeHistory::energy_rate`].
    pub energy_rate: f64,
    /// Sensor voltages (V), one per sensor: with several channels every channel's sensors,
    /// in channel order ([`HistoryChannels`]).
    pub sensor_voltages: &'a [f64],
    /// Sensor currents (A), one per sensor, in the order of `sensor_voltages`.
    pub sensor_currents: &'a [f64],
    /// With several channels every channel's applied voltage (V), in channel order (the
    /// first is `voltage`); empty for one channel.
    pub channel_voltages: &'a [f64],
}

/// The per-channel layout of a history: the number of sensors of each channel. A beam of
/// one channel (or none) has the single-channel history (`voltage`, `sensorK_…`); a beam
/// of several has every channel's voltage and every channel's sensors, in channel order.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct HistoryChannels {
    /// Sensors of each channel (one entry for one channel, or for none: the model's
    /// sensor rows).
    pub sensors: Vec<usize>,
}

impl HistoryChannels {
    /// The layout of `model`'s history.
    pub fn of(model: &Model) -> Self {
        if model.channels.len() > 1 {
            HistoryChannels {
                sensors: model
                    .channels
                    .iter()
                    .map(|c| c.sensor_charge_rows.len())
                    .collect(),
            }
        } else {
            HistoryChannels {
                sensors: vec![model.sensor_charge_rows.len()],
            }
        }
    }

    /// The layout of a history of one channel with `sensors` sensors.
    pub fn single(sensors: usize) -> Self {
        HistoryChannels {
            sensors: vec![sensors],
        }
    }

    /// The layout of a recorded history ([`TimeHistory::channel_voltages`],
    /// [`TimeHistory::sensor_channels`]).
    pub fn of_history(history: &TimeHistory) -> Self {
        if history.channel_voltages.len() <= 1 {
            return HistoryChannels::single(history.sensor_voltages.len());
        }
        HistoryChannels {
            sensors: (1..=history.channel_voltages.len())
                .map(|j| history.sensor_channels.iter().filter(|c| **c == j).count())
                .collect(),
        }
    }

    /// Whether there are several channels (and so per-channel columns).
    pub fn several(&self) -> bool {
        self.sensors.len() > 1
    }

    /// Number of channels whose voltages the samples carry in `channel_voltages` (0 for
    /// one channel).
    pub fn voltage_count(&self) -> usize {
        if self.several() {
            self.sensors.len()
        } else {
            0
        }
    }

    /// Total number of sensors (series of `sensor_voltages`).
    pub fn sensor_count(&self) -> usize {
        self.sensors.iter().sum()
    }

    /// The channel (from 1) of each sensor series with several channels; empty for one.
    pub fn sensor_channels(&self) -> Vec<usize> {
        if !self.several() {
            return Vec::new();
        }
        self.sensors
            .iter()
            .enumerate()
            .flat_map(|(j, n)| std::iter::repeat_n(j + 1, *n))
            .collect()
    }

    /// An empty history of this layout.
    pub fn empty_history(&self) -> TimeHistory {
        let sensors = self.sensor_count();
        TimeHistory {
            sensor_voltages: vec![Vec::new(); sensors],
            sensor_currents: vec![Vec::new(); sensors],
            channel_voltages: vec![Vec::new(); self.voltage_count()],
            sensor_channels: self.sensor_channels(),
            ..TimeHistory::default()
        }
    }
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

impl TimeHistory {
    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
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
        self.channel_voltages
            .resize(sample.channel_voltages.len(), Vec::new());
        for (series, v) in self
            .channel_voltages
            .iter_mut()
            .zip(sample.channel_voltages)
        {
            series.push(*v);
        }
        Ok(())
    }
}

/// Values per history row: time, W, φ, V, F, dF/dt, two per sensor (of every channel)
/// and, with several channels, one voltage per channel.
fn history_values(model: &Model) -> usize {
    let layout = HistoryChannels::of(model);
    6 + 2 * layout.sensor_count() + layout.voltage_count()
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
pub(super) fn check_history(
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

pub(super) fn empty_history(model: &Model) -> TimeHistory {
    HistoryChannels::of(model).empty_history()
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
    /// With several channels, the channel (numbered from 1 at `x = 0`) whose voltage
    /// carries the peak: the peak is the largest over all channels' `|V_j(t)|`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_voltage_channel: Option<usize>,
    /// With several channels, every channel's gain `G_j` (in channel order, from `x = 0`):
    /// `G` times the channel's ratio (`control.gain` a list, or a per-channel calibration);
    /// empty for one channel (and then not written).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_gains: Vec<f64>,
    /// With several channels, every channel's peak `|V_j(t)|` (V) on the same window
    /// (certified for the exact method); empty for one channel (and then not written).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_peak_voltages: Vec<f64>,
    /// The peak was searched on `[0, peak_window]` (s): the whole response when it settles,
    /// the initial transient when it does not, `end_time` when given.
    pub peak_window: f64,
    /// Initial tip deflection `W(L,0)` (m); with `initial.position`, the deflection at that
    /// point.
    pub initial_tip_deflection: f64,
    /// With `initial.position`, the point (a fraction of `L`) the response starts from and
    /// whose deflection the settling, `initial_tip_deflection` and the history's
    /// `tip_deflection` refer to (`None`: the tip).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_position: Option<f64>,
    /// 2 % settling time (s): the last time `|W(L,t)| = 0.02 |W(L,0)|`; `None` when the loop
    /// does not settle within `horizon` (unstable, marginal or slow).
    pub settling_time: Option<f64>,
    /// What `settling_time` means, in particular when it is `None`.
    pub settling: Settling,
    /// How far the eigenvalue errors can move the peak voltage (V), first order
    /// ([`ClosedLoop::output_error`]); `None` for Newmark.
    ///
    /// [`ClosedLoop::output_error`]: crate::analysis::closed_loop::ClosedLoop::output_error
    pub peak_voltage_error: Option<f64>,
    /// An estimate (not a bound) of how far rounding-level errors of the model move the
    /// peak voltage (V): [`MODEL_PROBE_SAFETY`] times the change of the peak when every
    /// entry of `K` and `M` is moved by [`MODEL_PROBE_RELATIVE`] with pseudo-random signs
    /// ([`Model::perturbed`]), which covers the errors of the plant modes computed from
    /// them. It is negligible at the paper's gains and dominates at extreme
    /// gains, where the voltage is the small difference of large modal terms; `None` for
    /// Newmark.
    ///
    /// [`MODEL_PROBE_SAFETY`]: super::MODEL_PROBE_SAFETY
    /// [`MODEL_PROBE_RELATIVE`]: super::MODEL_PROBE_RELATIVE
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
    /// [`HistorySink`]; then left out of the JSON).
    #[serde(skip_serializing_if = "TimeHistory::is_empty")]
    pub history: TimeHistory,
}
