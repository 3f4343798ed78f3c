//! Gain calibration: the smallest gain whose certified peak voltage equals a limit (the
//! paper's 500 V), a search over the exact linear responses of this module's `exact.rs`,
//! and the hint a failed calibration is given. (It was in `control/`, which imported the
//! response from below: the laws and gains stay there, the search lives beside what it
//! searches.)

use serde::Serialize;

use super::exact::{
    checked_channel_peaks, checked_peak, continued_response_of, exact_response_of, windows,
    ExactResponse,
};
use super::plant::Plant;
use crate::analysis::closed_loop::ClosedLoop;
use crate::analysis::options::ResponseOptions;
use crate::analysis::plant_modes::PlantModes;
use crate::control::ControlLaw;
use crate::error::{require_positive, Error, Result};
use crate::model::Model;

/// Calibration accuracy: `|peak − limit| ≤ this × limit`.
pub const CALIBRATION_TOLERANCE: f64 = 1e-7;

/// Result of a gain calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// The gain `G` (of a per-channel calibration: the largest channel gain).
    pub gain: f64,
    /// The peak voltage it gives (V): the largest over the channels.
    pub peak_voltage: f64,
    /// `G_j / G` of each channel after a per-channel calibration
    /// ([`calibrate_with_modes`](super::calibrate_with_modes) with [`Gain::CalibratedPerChannel`](crate::control::Gain::CalibratedPerChannel)); empty when every channel has the gain `G` (and then
    /// not written).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_gain_ratios: Vec<f64>,
    /// Each channel's certified peak `|V_j|` (V), in channel order, on a beam of several
    /// channels (empty for one, and then not written).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_peak_voltages: Vec<f64>,
    /// Peak evaluations used.
    pub evaluations: usize,
    /// A certified lower bound of every gain whose peak reaches the limit (collocated loops:
    /// `limit / (|J1| ‖s‖ √(2F(0)))`, from `dF/dt ≤ 0`; with a first-order amplifier filter
    /// too); `None` for non-collocated loops and behind a Butterworth filter.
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
///
/// [`ExponentialSum::peak_abs`]: crate::numeric::exponential_sum::ExponentialSum::peak_abs
/// [`ExponentialSum::peak_near`]: crate::numeric::exponential_sum::ExponentialSum::peak_near
pub fn calibrate_gain(
    model: &Model,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let modes = PlantModes::for_route(model, options.route)?;
    let plant = Plant::with_modes(model, std::borrow::Cow::Owned(modes), options)?;
    Ok(calibrate_on(model, &plant, law, voltage_limit, options)?.0)
}

/// [`calibrate_gain`] on precomputed plant modes; also returns the exact response at the
/// final gain when the last global peak search computed it (reused by [`simulate`]).
///
/// [`simulate`]: crate::analysis::response::simulate
pub(crate) fn calibrate_on(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<(Calibration, Option<ExactResponse>)> {
    if law == ControlLaw::None {
        return Err(Error::invalid(
            crate::Quantity::ControlLaw,
            "cannot calibrate the gain of law = \"none\"",
        ));
    }
    require_positive(crate::Quantity::VoltageLimit, voltage_limit)?;
    let evaluations = std::cell::Cell::new(0usize);
    let last_global: std::cell::RefCell<Option<ExactResponse>> = std::cell::RefCell::new(None);
    // Open-loop rate envelope at t = 0 gives a first estimate.
    let open = exact_response_of(plant, law, 0.0)?;
    let rate = open.closed.output(
        &open
            .closed
            .rate_output(&plant.modes.channels[0].feedback(law)),
        &open.coordinates,
    );
    let j1 = model.section.actuation_coefficient.abs();
    let bound = rate.envelope(0.0);
    if !(j1 > 0.0 && bound > 0.0) {
        return Err(Error::invalid(
            crate::Quantity::Controller,
            "the actuators cannot act on this beam (J1 = 0 or no feedback signal)",
        ));
    }
    // V = G J1 φ̇ ⇒ G ≈ V/(|J1| max φ̇), with the open-loop envelope as max φ̇.
    let estimate = voltage_limit / (j1 * bound);
    let lower = collocated_lower_bound(plant, &open.closed, voltage_limit);
    let start = lower.map_or(estimate, |g| g.max(estimate));
    let previous: std::cell::RefCell<Option<ClosedLoop>> = std::cell::RefCell::new(None);
    // The channel whose voltage the last peak was (several channels: the peak is the
    // largest over them).
    let last_channel = std::cell::Cell::new(0usize);
    let global = |g: f64| -> Result<(f64, f64)> {
        evaluations.set(evaluations.get() + 1);
        let response = continued_response_of(plant, law, g, true, previous.borrow().as_ref())?;
        let peak = checked_peak(&response, windows(&response, options, false)?.peak)?;
        last_channel.set(response.peak_channel());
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
        let response = continued_response_of(plant, law, g, false, previous.borrow().as_ref())?;
        let window = windows(&response, options, false)?.peak;
        let peak = if wide.get() {
            let (peak, channel) = response.peak_over_channels(window)?;
            last_channel.set(channel);
            peak
        } else {
            response
                .voltage_of(last_channel.get())
                .peak_near(last_time.get().min(window), follow_width)
        };
        last_time.set(peak.time);
        *previous.borrow_mut() = Some(response.closed);
        Ok((peak.value, peak.time))
    };
    let (p0, _) = local(start).map_err(|e| first_trial_failed(e, start, voltage_limit))?;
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
            let last = last_global.into_inner();
            let peaks = channel_peaks(model, last.as_ref(), options)?;
            let calibration = common_calibration(gain, confirmed, peaks, evaluations.get(), lower);
            return Ok((calibration, last));
        }
        (from, from_peak) = (gain, confirmed);
        last_time.set(time);
    }
    // Still not confirmed (the uncertified roots mislead the search): redo with certified
    // roots throughout, from the certified peak at the first trial gain.
    let (p0, _) = global(start)?;
    let (gain, peak) = solve_for_limit(start, p0, voltage_limit, &global, MAX_CALIBRATION_STEPS)?;
    let last = last_global.into_inner().filter(|r| r.closed.gain == gain);
    let peaks = channel_peaks(model, last.as_ref(), options)?;
    let calibration = common_calibration(gain, peak, peaks, evaluations.get(), lower);
    Ok((calibration, last))
}

/// The error of a first trial gain `start` that failed.
fn first_trial_failed(error: Error, start: f64, voltage_limit: f64) -> Error {
    match error.numerical_detail() {
        Some(detail) => Error::Numerical {
            stage: "gain calibration",
            detail: format!(
                "the first trial gain G = {start:e} (the first-order estimate for \
                 {voltage_limit} V) failed: {detail}. Lower control.voltage_limit or give \
                 control.gain"
            ),
        },
        None => error,
    }
}

/// The result of a common calibration (every channel at the gain `G`).
fn common_calibration(
    gain: f64,
    peak_voltage: f64,
    channel_peak_voltages: Vec<f64>,
    evaluations: usize,
    lower_bound: Option<f64>,
) -> Calibration {
    Calibration {
        gain,
        peak_voltage,
        channel_gain_ratios: Vec::new(),
        channel_peak_voltages,
        evaluations,
        lower_bound,
    }
}

/// A certified lower bound of every gain whose peak reaches `voltage_limit`, for a loop
/// whose channels are all collocated: `F` never increases, so at every gain
/// `|V_j| = G_j |J1_j| |s_j·q′| ≤ G ratio_j |J1_j| ‖s_j‖ √(2F(0))` and
/// `peak(G) ≤ G max_j(ratio_j |J1_j| ‖s_j‖) √(2F(0))`: no gain below
/// `limit / (max_j(…) √(2F(0)))` reaches the limit. A first-order filter keeps the bound:
/// with `s = α b`, `F + x₁²/(2α)` never increases, and its output never exceeds its
/// input's largest value (a positive impulse response of unit area). A Butterworth filter
/// is not passive (F may grow) and overshoots: no bound (`None`), nor for a non-collocated
/// channel.
fn collocated_lower_bound(plant: &Plant, open: &ClosedLoop, voltage_limit: f64) -> Option<f64> {
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let energy2 = plant.z0.iter().map(|x| x * x).sum::<f64>(); // 2 F(0)
    let passive = open.added_states.as_ref().is_none_or(|s| s.passive());
    let collocated = open
        .channels
        .iter()
        .all(|c| crate::analysis::closed_loop::collocated(&c.modal_actuator, &c.modal_feedback));
    let slope = (0..open.channels.len())
        .map(|j| {
            let c = &open.channels[j];
            plant.modes.gain_ratio(j) * c.actuation_coefficient.abs() * norm(&c.modal_feedback)
        })
        .fold(0.0, f64::max);
    (passive && collocated && slope > 0.0).then(|| voltage_limit / (slope * energy2.sqrt()))
}

/// Every channel's certified peak in `response` (its window's, memoised by the peak search
/// that confirmed the calibration); empty for one channel or without a response.
fn channel_peaks(
    model: &Model,
    response: Option<&ExactResponse>,
    options: &ResponseOptions,
) -> Result<Vec<f64>> {
    match response {
        Some(response) if model.channels.len() > 1 => {
            let window = windows(response, options, false)?.peak;
            Ok(checked_channel_peaks(response, window)?
                .iter()
                .map(|p| p.value)
                .collect())
        }
        _ => Ok(Vec::new()),
    }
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
                Err(e) if e.is_numerical() => {
                    let detail = e.numerical_detail().unwrap_or_default();
                    return Err(Error::Numerical {
                        stage: "gain calibration",
                        detail: format!(
                            "no gain up to G = {:e} reaches {voltage_limit} V (peak {:e} V \
                             there); the next trial failed: {detail}. Lower \
                             control.voltage_limit (the peak voltage levels off as the gain \
                             pins the tip rotation) or give control.gain",
                            previous.0, previous.1
                        ),
                    });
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
