//! The per-channel gain calibration: a gain `G_j` per channel such that each channel's
//! certified peak equals the voltage limit (`control.calibrate = "per-channel"`), Newton's
//! method on `ln G_j` continued from the common calibration ([`super::calibration`]) and
//! checked along its own ray.

use faer::linalg::solvers::Solve;
use faer::Mat;

use super::calibration::{calibrate_on, Calibration, CALIBRATION_TOLERANCE};
use super::exact::{checked_channel_peaks, exact_response_of, windows, ExactResponse};
use super::plant::Plant;
use crate::analysis::options::ResponseOptions;
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;

/// Most Newton (or backtracking) evaluations of a per-channel calibration.
const MAX_PER_CHANNEL_EVALUATIONS: usize = 120;

/// Relative forward-difference step of the per-channel Jacobian (in `ln G_j`).
const JACOBIAN_STEP: f64 = 1e-4;

/// How far (relative) a per-channel gain may move from the common gain before its channel
/// is declared unable to reach the limit.
const PER_CHANNEL_RANGE: f64 = 1e6;

/// A gain per channel, `G_j`, such that each channel's certified peak `|V_j(t)|` equals
/// `voltage_limit` (to [`CALIBRATION_TOLERANCE`]) (`control.calibrate = "per-channel"`); on
/// a beam of one channel the same as [`calibrate_gain`](super::calibration::calibrate_gain). The result has
/// `G = max_j G_j` as [`Calibration::gain`] and `G_j / G` as
/// [`Calibration::channel_gain_ratios`].
///
/// The channels are coupled (every patch feels every other patch's moments), so the gains
/// solve a system of m equations `ln peak_j(G_1 … G_m) = ln limit`:
///
/// 1. the common calibration ([`calibrate_gain`](super::calibration::calibrate_gain)) gives `G₀`, at which the loudest channel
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
///    found ([`calibrate_gain`](super::calibration::calibrate_gain), the smallest multiple of the gains whose peak reaches the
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
///
/// Continued from `common`, the common calibration ([`calibrate_on`]) on the same plant;
/// also returns the exact response at the final gains (on the plant with the ratios found).
pub(crate) fn calibrate_each_from(
    model: &Model,
    plant: &Plant,
    law: ControlLaw,
    voltage_limit: f64,
    options: &ResponseOptions,
    common: (Calibration, Option<ExactResponse>),
) -> Result<(Calibration, Option<ExactResponse>)> {
    let (common, last) = common;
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
    let response = exact_response_of(&on, law, top)?;
    let window = windows(&response, options, false)?.peak;
    let peaks = checked_channel_peaks(&response, window)?;
    if let Some(j) = peaks
        .iter()
        .position(|p| p.value.is_nan() || p.value <= 0.0)
    {
        return Err(Error::invalid(
            crate::Quantity::Calibration,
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
