//! The saturated loop: Newmark average-acceleration integration in modal coordinates,
//! with its default time step.

use super::options::{
    check_history, HistorySample, HistorySink, Method, ResponseOptions, Settling, Simulation,
    TimeHistory, DEFAULT_POINTS_PER_PERIOD, SETTLING_BAND,
};
use super::{default_horizon, first_period, Plant};
use crate::analysis::closed_loop::ClosedLoop;
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;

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
pub(super) fn simulate_saturated(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    limit: f64,
    options: &ResponseOptions,
    mut sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    if model.reference_deflection_row != model.tip_deflection_row {
        return Err(Error::invalid(
            "initial.position",
            "the saturated (Newmark) simulation starts from the tip deflection; remove \
             initial.position or the saturation",
        ));
    }
    if model.channels.len() > 1 {
        return Err(Error::invalid(
            "control.saturate",
            "the saturated (Newmark) simulation drives one channel; a beam of several \
             channels runs the linear loop only (remove saturate)",
        ));
    }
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
            channel_voltages: &[],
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
        peak_voltage_channel: None,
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
