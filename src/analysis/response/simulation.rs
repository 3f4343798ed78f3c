//! The result of a simulation ([`Simulation`], [`Settling`], [`Method`]) and the constants
//! that set a response's windows and the accuracy a result must reach.

use serde::Serialize;

use super::history::TimeHistory;
use crate::analysis::closed_loop::Stability;
use crate::control::ControlLaw;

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

/// How a response was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Eigen-decomposition of the linear loop: exact at every time.
    Exact,
    /// Newmark average acceleration (trapezoidal), implicit feedback: saturated loop.
    Newmark,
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
    /// ([`Model::perturbed`](crate::model::Model::perturbed)), which covers the errors of the plant modes computed from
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
    /// [`HistorySink`](super::HistorySink); then left out of the JSON).
    #[serde(skip_serializing_if = "TimeHistory::is_empty")]
    pub history: TimeHistory,
}
