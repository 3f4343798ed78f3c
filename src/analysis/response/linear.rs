//! The linear loop's simulation: from its exact response, the certified peak and settling
//! time with their accuracy checks, the settling status, and the sampled histories
//! ([`super::exact_history`]).

use super::exact::{
    carrying_frequency, checked_channel_peaks, checked_peak, peak_error, plant_data_error, windows,
    ExactResponse, Windows,
};
use super::exact_history::{exact_history, output_intervals};
use super::history::{check_history, HistorySink, TimeHistory};
use super::plant::{first_period, Plant};
use super::simulation::{
    Method, Settling, Simulation, ACCURACY_LIMIT, DEFAULT_POINTS_PER_PERIOD,
    SETTLING_ACCURACY_LIMIT, SETTLING_BAND,
};
use crate::analysis::closed_loop::{Stability, Verdict};
use crate::analysis::options::ResponseOptions;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::exponential_sum::ExponentialSum;

pub(super) fn simulate_exact(
    model: &Model,
    plant: &Plant,
    response: ExactResponse,
    options: &ResponseOptions,
    sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    let closed = &response.closed;
    // The per-channel fields of the result are written for a beam of several channels.
    let several = closed.channels.len() > 1;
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
        exact_history(plant, &response, end, step, sink)?;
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
        peak_voltage_frequency: Some(carrying_frequency(
            response.voltage_of(response.peak_channel()),
            peak.time,
        )),
        peak_voltage_channel: several.then(|| response.peak_channel() + 1),
        channel_gains: if several {
            closed.channels.iter().map(|c| c.gain).collect()
        } else {
            Vec::new()
        },
        channel_peak_voltages: if several {
            checked_channel_peaks(&response, peak_window)?
                .iter()
                .map(|p| p.value)
                .collect()
        } else {
            Vec::new()
        },
        peak_window,
        initial_tip_deflection: response.initial_tip_deflection,
        reference_position: (model.reference_deflection_row != model.tip_deflection_row)
            .then(|| model.reference_position / model.length),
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
