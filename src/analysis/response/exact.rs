//! The exact response of the linear loop: its outputs as exponential sums over the
//! closed-loop eigen-decomposition, the certified peak voltage and settling time with
//! their accuracy checks, and the sampled histories.

use super::plant::{default_horizon, first_period, Plant};
use super::simulation::{
    ACCURACY_LIMIT, SETTLING_BAND, TRANSIENT_PERIODS, UNSETTLED_WINDOW_PERIODS,
};
use crate::analysis::closed_loop::{ClosedLoop, ModalCoordinates};
use crate::analysis::options::ResponseOptions;
use crate::analysis::plant_modes::PlantModes;
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::exponential_sum::{ExponentialSum, Peak};

/// Accepted `‖V c − z₀‖/‖z₀‖` of the modal initial coordinates.
const RECONSTRUCTION_TOLERANCE: f64 = 1e-8;

/// The exact linear response: outputs as exponential sums.
pub(crate) struct ExactResponse {
    pub(crate) closed: ClosedLoop,
    /// Every channel's certified peak `|V_j|` (in channel order) and the window they were
    /// searched on, once computed.
    peaks: std::cell::RefCell<Option<(f64, Vec<Peak>)>>,
    pub(crate) coordinates: ModalCoordinates,
    pub(super) tip_deflection: ExponentialSum,
    /// Every channel's applied voltage `V_j`, in channel order (m ≥ 1).
    channel_voltages: Vec<ExponentialSum>,
    pub(super) initial_tip_deflection: f64,
}

fn exact_response(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    options: &ResponseOptions,
) -> Result<ExactResponse> {
    exact_response_of(&Plant::new(model, options)?, law, gain)
}

pub(crate) fn exact_response_of(
    plant: &Plant,
    law: ControlLaw,
    gain: f64,
) -> Result<ExactResponse> {
    continued_response_of(plant, law, gain, true, None)
}

/// [`exact_response_of`] for the calibration's trials ([`ClosedLoop::continued`]):
/// continued from the previous trial's loop, and uncertified (`certified = false`) for
/// its local steps, whose answer is confirmed by a certified global search.
pub(crate) fn continued_response_of(
    plant: &Plant,
    law: ControlLaw,
    gain: f64,
    certified: bool,
    previous: Option<&ClosedLoop>,
) -> Result<ExactResponse> {
    let closed = ClosedLoop::continued(&plant.modes, law, gain, plant.route, certified, previous)?;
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
    // The settling signal: W at the reference point (the tip, unless initial.position).
    let tip = closed.displacement_output(&plant.modes.reference_deflection);
    let initial_tip_deflection = tip.iter().zip(&plant.z0).map(|(h, z)| h * z).sum();
    let rows = closed.voltage_outputs();
    let mut all: Vec<&[f64]> = vec![&tip];
    all.extend(rows.iter().map(|r| r.as_slice()));
    let mut outputs = closed.outputs(&all, &coordinates).into_iter();
    let tip_deflection = outputs.next().expect("tip deflection");
    let channel_voltages: Vec<ExponentialSum> = outputs.collect();
    Ok(ExactResponse {
        closed,
        peaks: std::cell::RefCell::new(None),
        coordinates,
        tip_deflection,
        channel_voltages,
        initial_tip_deflection,
    })
}

impl ExactResponse {
    /// Every channel's applied voltage, in channel order.
    pub(crate) fn voltages(&self) -> &[ExponentialSum] {
        &self.channel_voltages
    }

    /// The voltage of channel `j`.
    pub(crate) fn voltage_of(&self, j: usize) -> &ExponentialSum {
        &self.channel_voltages[j]
    }

    /// The largest `|V_j(t)|` over the channels on `[0, window]` (uncertified roots
    /// allowed: the search of [`ExponentialSum::peak_abs`] on each) and its channel.
    pub(crate) fn peak_over_channels(&self, window: f64) -> Result<(Peak, usize)> {
        let mut best: Option<(Peak, usize)> = None;
        for (j, v) in self.voltages().iter().enumerate() {
            let peak = v.peak_abs(window)?;
            if best.as_ref().is_none_or(|(b, _)| peak.value > b.value) {
                best = Some((peak, j));
            }
        }
        best.ok_or_else(|| Error::Numerical {
            stage: "closed-loop response",
            detail: "no channel voltage to search".into(),
        })
    }

    /// The channel whose voltage the certified peak is ([`checked_peak`]; 0 before).
    pub(crate) fn peak_channel(&self) -> usize {
        self.peaks
            .borrow()
            .as_ref()
            .map_or(0, |(_, peaks)| largest(peaks).0)
    }
}

/// Horizon, settling time, the window shown, and the window searched for the peak voltage:
///
/// - `end_time` if given, for both windows;
/// - else, when the loop settles: shown until 1.25 × the settling time, peak searched over
///   the whole horizon (the envelope stops the search early);
/// - else (unstable or marginal): shown for [`UNSETTLED_WINDOW_PERIODS`], peak searched over
///   the initial transient, [`TRANSIENT_PERIODS`] first-mode periods.
pub(crate) fn windows(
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
        (None, false) => {
            let peak = horizon.min(TRANSIENT_PERIODS * period);
            // A loop that grows fast is shown only while its growth stays below
            // MAX_SHOWN_GROWTH, so that every sample of the history is a finite number.
            let growth = response
                .closed
                .eigenvalues
                .iter()
                .map(|l| l.re)
                .fold(0.0, f64::max);
            let finite = if growth > 0.0 {
                (MAX_SHOWN_GROWTH.ln() / growth).max(peak)
            } else {
                f64::INFINITY
            };
            (
                horizon.min(UNSETTLED_WINDOW_PERIODS * period).min(finite),
                peak,
            )
        }
    };
    Ok(Windows {
        horizon,
        settling,
        shown,
        peak,
    })
}

/// The largest growth `e^{Re λ t}` the history of an unstable loop is shown over (its
/// squares, the energy, stay far below the largest `f64`).
const MAX_SHOWN_GROWTH: f64 = 1e100;

/// See [`windows`].
pub(crate) struct Windows {
    pub(super) horizon: f64,
    pub(super) settling: Option<f64>,
    pub(super) shown: f64,
    pub(crate) peak: f64,
}

/// How far the peak voltage may be off: the eigenvalue errors' effect
/// ([`ClosedLoop::output_error`]) plus the search's own certificate gap.
pub(super) fn peak_error(response: &ExactResponse, peak: &Peak, window: f64) -> f64 {
    let voltage = response.voltage_of(response.peak_channel());
    response.closed.output_error(voltage, window) + (peak.upper_bound - peak.value)
}

/// The frequency `|Im λₖ|/2π` (Hz) of the oscillation whose crest a peak of `|y|` at `t`
/// is: the term with the largest share of the curvature `y″(t) = Re Σ aₖ λₖ² e^{λₖt}` in the
/// direction that makes `t` a maximum of `|y|` (the term's own curvature of the sign
/// opposite to `y(t)`). A slow mode usually carries most of the value; the curvature
/// tells which fast mode's crest decides where the maximum sits.
pub(super) fn carrying_frequency(y: &ExponentialSum, t: f64) -> f64 {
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
/// [`Simulation::peak_voltage_data_error`](super::Simulation::peak_voltage_data_error): the entries of `K`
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
pub(super) fn plant_data_error(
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
    let channel = response.peak_channel();
    let base = response
        .voltage_of(channel)
        .peak_near(peak.time, width)
        .value;
    let moved_model = model.perturbed(MODEL_PROBE_RELATIVE, 1.0);
    // (at the same channel gains: a per-channel calibration's ratios are the plant's)
    let modes = PlantModes::for_route(&moved_model, plant.route)?;
    let modes = if plant.modes.gain_ratios.is_empty() {
        modes
    } else {
        modes.with_gain_ratios(&plant.modes.gain_ratios)?
    };
    let probe = Plant::with_modes(&moved_model, std::borrow::Cow::Owned(modes), options)?;
    let change = |certified: bool| -> Result<f64> {
        let moved =
            continued_response_of(&probe, closed.law, closed.gain, certified, Some(closed))?;
        Ok((moved.voltage_of(channel).peak_near(peak.time, width).value - base).abs())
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
pub(crate) fn checked_peak(response: &ExactResponse, window: f64) -> Result<Peak> {
    let peaks = checked_channel_peaks(response, window)?;
    Ok(largest(&peaks).1)
}

/// Every channel's certified peak `|V_j(t)|` on `[0, window]` ([`checked_peak`]'s checks
/// on each), in channel order; one entry for a beam of one channel.
pub(crate) fn checked_channel_peaks(response: &ExactResponse, window: f64) -> Result<Vec<Peak>> {
    if let Some((searched, peaks)) = response.peaks.borrow().as_ref() {
        if *searched == window {
            return Ok(peaks.clone());
        }
    }
    let peaks = response
        .voltages()
        .iter()
        .map(|voltage| search_peak(response, voltage, window))
        .collect::<Result<Vec<Peak>>>()?;
    *response.peaks.borrow_mut() = Some((window, peaks.clone()));
    Ok(peaks)
}

/// The channel (index) of the largest of `peaks` and its peak (the first of equal ones).
fn largest(peaks: &[Peak]) -> (usize, Peak) {
    let mut best = 0;
    for (j, p) in peaks.iter().enumerate() {
        if p.value > peaks[best].value {
            best = j;
        }
    }
    (best, peaks[best])
}

fn search_peak(response: &ExactResponse, voltage: &ExponentialSum, window: f64) -> Result<Peak> {
    let gain = response.closed.gain;
    let inaccurate = |error: f64, of: f64| Error::Numerical {
        stage: "closed-loop response",
        detail: format!(
            "the peak voltage is not accurate at G = {gain:e}: the eigenvalue errors can move \
             V(t) by {error:e} V against {of:e} V (the closed loop is too ill-conditioned at \
             this gain)"
        ),
    };
    let envelope = voltage.envelope(0.0).max(voltage.envelope(window));
    let a_priori = response.closed.output_error(voltage, window);
    if a_priori.is_nan() || a_priori > ACCURACY_LIMIT * envelope {
        return Err(inaccurate(a_priori, envelope));
    }
    let peak = voltage.peak_abs(window)?;
    let error = response.closed.output_error(voltage, window) + (peak.upper_bound - peak.value);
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
