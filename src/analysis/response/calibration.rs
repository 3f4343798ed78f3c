//! Gain calibration: the smallest gain whose certified peak voltage equals a limit (the
//! paper's 500 V), a search over the exact linear responses of this module's `exact.rs`,
//! and the hint a failed calibration is given. (It was in `control/`, which imported the
//! response from below: the laws and gains stay there, the search lives beside what it
//! searches.)

use faer::linalg::solvers::Solve;
use faer::Mat;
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
    /// ([`calibrate_each_channel`]); empty when every channel has the gain `G` (and then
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
    let lower = collocated_lower_bound(plant, &open.closed, voltage_limit);
    let start = lower.map_or(estimate, |g| g.max(estimate));
    let previous: std::cell::RefCell<Option<ClosedLoop>> = std::cell::RefCell::new(None);
    // The channel whose voltage the last peak was (several channels: the peak is the
    // largest over them).
    let last_channel = std::cell::Cell::new(0usize);
    let global = |g: f64| -> Result<(f64, f64)> {
        evaluations.set(evaluations.get() + 1);
        let response =
            continued_response_of(model, plant, law, g, true, previous.borrow().as_ref())?;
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
        let response =
            continued_response_of(model, plant, law, g, false, previous.borrow().as_ref())?;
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
    let passive = plant.modes.amplifier.is_none_or(|a| a.order == 1);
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

/// A gain per channel, `G_j`, such that each channel's certified peak `|V_j(t)|` equals
/// `voltage_limit` (to [`CALIBRATION_TOLERANCE`]) (`control.calibrate = "per-channel"`); on
/// a beam of one channel the same as [`calibrate_gain`]. The result has
/// `G = max_j G_j` as [`Calibration::gain`] and `G_j / G` as
/// [`Calibration::channel_gain_ratios`].
///
/// The channels are coupled (every patch feels every other patch's moments), so the gains
/// solve a system of m equations `ln peak_j(G_1 … G_m) = ln limit`:
///
/// 1. the common calibration ([`calibrate_gain`]) gives `G₀`, at which the loudest channel
///    is at the limit and the others below;
/// 2. a fixed-point step `G_j ← G_j · limit / peak_j` (each peak is nearly proportional to
///    its own gain);
/// 3. Newton's method on `ln G`, its Jacobian by forward differences and Broyden updates,
///    each step at most ×3 per gain and backtracked (halved) until the largest residual
///    `max_j |ln(peak_j/limit)|` decreases; a step that cannot be backtracked recomputes the
///    Jacobian, and a fresh Jacobian that fails ends the search with an error. A channel
///    whose gain leaves `[10⁻⁶, 10⁶] × G₀` cannot reach the limit (its peak levels off), an
///    error naming it;
/// 4. the answer is checked along its own ray: the common calibration with the ratios
///    found ([`calibrate_gain`], the smallest multiple of the gains whose peak reaches the
///    limit) must give `G` again (to 10⁻³), so that no multiple of these gains below 0.999
///    reaches the limit first.
///
/// Every peak is certified ([`ExponentialSum::peak_abs`] with its accuracy checks); what is
/// not guaranteed is uniqueness: other gain vectors may put every channel at the limit too
/// (this one is continued from the common calibration). Checked against brute-force
/// sampling of every channel and a scan along the ray in
/// `tests/control_per_channel_calibration.rs`.
///
/// [`ExponentialSum::peak_abs`]: crate::numeric::exponential_sum::ExponentialSum::peak_abs
pub fn calibrate_each_channel(
    model: &Model,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let plant = Plant::new(model, options)?;
    Ok(calibrate_each_on(model, &plant, law, voltage_limit, options)?.0)
}

/// [`calibrate_each_channel`] on plant modes the caller already has (of `model`, on
/// `options.route`).
pub fn calibrate_each_channel_with_modes(
    model: &Model,
    modes: &PlantModes,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<Calibration> {
    let plant = Plant::with_modes(model, std::borrow::Cow::Borrowed(modes), options)?;
    Ok(calibrate_each_on(model, &plant, law, voltage_limit, options)?.0)
}

/// Most Newton (or backtracking) evaluations of a per-channel calibration.
const MAX_PER_CHANNEL_EVALUATIONS: usize = 120;

/// Relative forward-difference step of the per-channel Jacobian (in `ln G_j`).
const JACOBIAN_STEP: f64 = 1e-4;

/// How far (relative) a per-channel gain may move from the common gain before its channel
/// is declared unable to reach the limit.
const PER_CHANNEL_RANGE: f64 = 1e6;

/// [`calibrate_each_channel`] on precomputed plant modes; also returns the exact response
/// at the final gains (on the plant with the ratios found).
pub(crate) fn calibrate_each_on(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
) -> Result<(Calibration, Option<ExactResponse>)> {
    let (common, last) = calibrate_on(model, plant, law, voltage_limit, options)?;
    let m = model.channels.len();
    if m < 2 {
        return Ok((common, last));
    }
    let name = |j: usize| channel_name(model, j);
    let evaluations = std::cell::Cell::new(common.evaluations);
    let target = voltage_limit.ln();
    // Residuals ln(peak_j / limit) at absolute channel gains, with the response.
    let residuals = |gains: &[f64]| -> Result<(Vec<f64>, ExactResponse)> {
        if evaluations.get() >= common.evaluations + MAX_PER_CHANNEL_EVALUATIONS {
            return Err(Error::Numerical {
                stage: "gain calibration",
                detail: format!(
                    "no per-channel gains with every peak at {voltage_limit} V found in \
                     {MAX_PER_CHANNEL_EVALUATIONS} evaluations; calibrate \"common\", lower \
                     control.voltage_limit or give control.gain"
                ),
            });
        }
        evaluations.set(evaluations.get() + 1);
        channel_residuals(model, plant, law, options, gains, target)
    };
    let worst = |f: &[f64]| f.iter().fold(0.0, |a: f64, x| a.max(x.abs()));
    // ln(1 ± CALIBRATION_TOLERANCE): every channel within the calibration's tolerance.
    let done = |f: &[f64]| {
        f.iter()
            .all(|x| (x.exp() - 1.0).abs() <= CALIBRATION_TOLERANCE)
    };
    let ratios0: Vec<f64> = (0..m).map(|j| plant.modes.gain_ratio(j)).collect();
    let mut x: Vec<f64> = ratios0.iter().map(|r| (common.gain * r).ln()).collect();
    let x_common = x.clone();
    let gains_of = |x: &[f64]| x.iter().map(|v| v.exp()).collect::<Vec<f64>>();
    let (mut f, mut response) = residuals(&gains_of(&x))?;
    let step_limit = 3f64.ln();
    // The fixed-point step first (a Jacobian of the identity).
    let mut jacobian: Option<(Mat<f64>, bool)> = None; // (J, fresh)
    while !done(&f) {
        let direction = newton_direction(jacobian.as_ref().map(|(j, _)| j), &f, step_limit);
        let mut accepted = None;
        let mut alpha = 1.0;
        let mut failure = None;
        for _ in 0..6 {
            let trial: Vec<f64> = x
                .iter()
                .zip(&direction)
                .map(|(x, d)| x + alpha * d)
                .collect();
            if let Some(j) =
                (0..m).find(|&j| (trial[j] - x_common[j]).abs() > PER_CHANNEL_RANGE.ln())
            {
                return Err(levels_off(
                    &name(j),
                    j,
                    voltage_limit * f[j].exp(),
                    x[j].exp(),
                    voltage_limit,
                ));
            }
            match residuals(&gains_of(&trial)) {
                Ok((ft, rt)) if worst(&ft) < worst(&f) => {
                    accepted = Some((trial, ft, rt));
                    break;
                }
                Ok(_) => {}
                Err(e) if e.is_numerical() => failure = Some(e),
                Err(e) => return Err(e),
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((trial, ft, rt)) => {
                let dx: Vec<f64> = trial.iter().zip(&x).map(|(a, b)| a - b).collect();
                let df: Vec<f64> = ft.iter().zip(&f).map(|(a, b)| a - b).collect();
                if let Some((j, fresh)) = &mut jacobian {
                    broyden_update(j, &dx, &df);
                    *fresh = false;
                }
                (x, f, response) = (trial, ft, rt);
                if jacobian.is_none() {
                    jacobian = Some((forward_jacobian(&x, &f, &residuals, &gains_of)?, true));
                }
            }
            None => match &jacobian {
                Some((_, true)) => {
                    let detail = match failure {
                        Some(e) => e.numerical_detail().unwrap_or_default(),
                        None => "Newton's steps on the channel gains stall".into(),
                    };
                    // The channel furthest from the limit is the one that cannot get there.
                    let far = (0..m)
                        .max_by(|&a, &b| f[a].abs().total_cmp(&f[b].abs()))
                        .unwrap_or(0);
                    let stays = voltage_limit * f[far].exp();
                    return Err(stalled(
                        &name(far),
                        stays,
                        &gains_of(&x),
                        &detail,
                        voltage_limit,
                    ));
                }
                _ => jacobian = Some((forward_jacobian(&x, &f, &residuals, &gains_of)?, true)),
            },
        }
    }
    let gains = gains_of(&x);
    let (mut calibration, response) =
        checked_on_its_ray(model, plant, law, voltage_limit, options, &gains, response)?;
    calibration.evaluations += evaluations.get();
    Ok((calibration, response))
}

/// A channel whose own gain left the range around the common gain: its peak levels off
/// below the limit (`peak` V at `G_j = gain`).
fn levels_off(name: &str, j: usize, peak: f64, gain: f64, voltage_limit: f64) -> Error {
    Error::Numerical {
        stage: "gain calibration",
        detail: format!(
            "{name} cannot reach {voltage_limit} V on its own gain: its peak is {peak:e} \
             V at G_{} = {gain:e} and levels off: lower control.voltage_limit, or \
             calibrate \"common\" (the loudest channel at the limit)",
            j + 1,
        ),
    }
}

/// Newton's steps on the channel gains stalled, with a fresh Jacobian: the channel `name`
/// furthest from the limit stays at `stays` V.
fn stalled(name: &str, stays: f64, gains: &[f64], detail: &str, voltage_limit: f64) -> Error {
    let gains = gains.iter().map(|g| format!("{g:e}")).collect::<Vec<_>>();
    Error::Numerical {
        stage: "gain calibration",
        detail: format!(
            "no per-channel gains with every peak at {voltage_limit} V found: \
             {name} stays at {stays:e} V (G_j = {}): {detail}; calibrate \"common\", \
             lower control.voltage_limit or give control.gain",
            gains.join(", ")
        ),
    }
}

/// `channel j (name)`, as errors name a channel.
fn channel_name(model: &Model, j: usize) -> String {
    format!("channel {} ({})", j + 1, model.channels[j].name)
}

/// The per-channel residuals `ln(peak_j / limit)` (`target = ln limit`) at the absolute
/// channel gains `gains`, with the response they were found on; a channel without voltage
/// (its patch does not move) is an error.
fn channel_residuals(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    options: &ResponseOptions,
    gains: &[f64],
    target: f64,
) -> Result<(Vec<f64>, ExactResponse)> {
    let top = gains.iter().copied().fold(0.0, f64::max);
    let ratios: Vec<f64> = gains.iter().map(|g| g / top).collect();
    let on = plant.with_gain_ratios(&ratios)?;
    let response = exact_response_of(model, &on, law, top)?;
    let window = windows(&response, options, false)?.peak;
    let peaks = checked_channel_peaks(&response, window)?;
    if let Some(j) = peaks
        .iter()
        .position(|p| p.value.is_nan() || p.value <= 0.0)
    {
        return Err(Error::invalid(
            "control.calibrate",
            format!(
                "{} has no voltage at G = {:e}: the initial state does not move its \
                 patch, so no gain of its own reaches the limit; calibrate \"common\" or \
                 give control.gain",
                channel_name(model, j),
                gains[j]
            ),
        ));
    }
    Ok((
        peaks.iter().map(|p| p.value.ln() - target).collect(),
        response,
    ))
}

/// The per-channel calibration's answer `gains`, checked along its own ray: the common
/// calibration with the same ratios must stop at the largest gain again (to
/// [`RAY_TOLERANCE`]), so that no smaller multiple of the gains reaches the limit first.
/// The result counts the ray's evaluations only (the caller adds its own).
fn checked_on_its_ray(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
    gains: &[f64],
    response: ExactResponse,
) -> Result<(Calibration, Option<ExactResponse>)> {
    let top = gains.iter().copied().fold(0.0, f64::max);
    let ratios: Vec<f64> = gains.iter().map(|g| g / top).collect();
    // Along its own ray no smaller multiple of the gains may reach the limit.
    let ray = calibrate_on(
        model,
        &plant.with_gain_ratios(&ratios)?,
        law,
        voltage_limit,
        options,
    )?
    .0;
    if (ray.gain / top - 1.0).abs() > RAY_TOLERANCE {
        return Err(Error::Numerical {
            stage: "gain calibration",
            detail: format!(
                "the per-channel gains found (largest G = {top:e}) are not the first to reach \
                 {voltage_limit} V along their own ratios: the common calibration with the \
                 same ratios stops at G = {:e}; calibrate \"common\", lower \
                 control.voltage_limit or give control.gain",
                ray.gain
            ),
        });
    }
    let window = windows(&response, options, false)?.peak;
    let peaks: Vec<f64> = checked_channel_peaks(&response, window)?
        .iter()
        .map(|p| p.value)
        .collect();
    let calibration = Calibration {
        gain: top,
        peak_voltage: peaks.iter().copied().fold(0.0, f64::max),
        channel_gain_ratios: ratios,
        channel_peak_voltages: peaks,
        evaluations: ray.evaluations,
        lower_bound: ray.lower_bound,
    };
    Ok((calibration, Some(response)))
}

/// How far (relative) the common calibration along the per-channel gains' ratios may land
/// from their largest gain.
const RAY_TOLERANCE: f64 = 1e-3;

/// The per-channel residuals `ln(peak_j / limit)` at absolute channel gains, and the
/// response they were found on.
type Residuals<'a> = dyn Fn(&[f64]) -> Result<(Vec<f64>, ExactResponse)> + 'a;

/// The step in `ln G` of a per-channel calibration: the fixed-point step `−f` without a
/// Jacobian (or when Newton's is not finite), else Newton's `−J⁻¹ f`, each scaled so that
/// no gain moves by more than `step_limit` (in `ln G`).
fn newton_direction(jacobian: Option<&Mat<f64>>, f: &[f64], step_limit: f64) -> Vec<f64> {
    let m = f.len();
    let clamp = |d: f64| d.clamp(-step_limit, step_limit);
    let fixed_point = || f.iter().map(|v| clamp(-v)).collect();
    let Some(j) = jacobian else {
        return fixed_point();
    };
    let rhs = Mat::<f64>::from_fn(m, 1, |i, _| -f[i]);
    let d = j.partial_piv_lu().solve(&rhs);
    let d: Vec<f64> = (0..m).map(|i| d[(i, 0)]).collect();
    if d.iter().all(|v| v.is_finite()) {
        let scale = d.iter().fold(1.0, |s: f64, v| s.max(v.abs() / step_limit));
        d.iter().map(|v| v / scale).collect()
    } else {
        fixed_point()
    }
}

/// Broyden's update of the Jacobian after the step `dx` changed the residuals by `df`:
/// `J += (Δf − J Δx) Δxᵀ / (Δxᵀ Δx)`.
fn broyden_update(j: &mut Mat<f64>, dx: &[f64], df: &[f64]) {
    let m = dx.len();
    let dd: f64 = dx.iter().map(|v| v * v).sum();
    for r in 0..m {
        let jdx: f64 = (0..m).map(|c| j[(r, c)] * dx[c]).sum();
        for c in 0..m {
            j[(r, c)] += (df[r] - jdx) * dx[c] / dd;
        }
    }
}

/// The Jacobian `∂ ln peak_i / ∂ ln G_j` by forward differences at `x` (residuals `f`).
fn forward_jacobian(
    x: &[f64],
    f: &[f64],
    residuals: &Residuals,
    gains_of: &dyn Fn(&[f64]) -> Vec<f64>,
) -> Result<Mat<f64>> {
    let m = x.len();
    let mut j = Mat::<f64>::zeros(m, m);
    for c in 0..m {
        let mut moved = x.to_vec();
        moved[c] += JACOBIAN_STEP;
        let (fc, _) = residuals(&gains_of(&moved))?;
        for r in 0..m {
            j[(r, c)] = (fc[r] - f[r]) / JACOBIAN_STEP;
        }
    }
    Ok(j)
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
