//! The saturated loop: Newmark average-acceleration integration in modal coordinates,
//! with its default time step.

use super::history::{check_history, HistorySample, HistorySink, TimeHistory};
use super::plant::{default_horizon, first_period, Plant};
use super::simulation::{Method, Settling, Simulation, DEFAULT_POINTS_PER_PERIOD, SETTLING_BAND};
use crate::analysis::closed_loop::ClosedLoop;
use crate::analysis::options::ResponseOptions;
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
/// A beam of several channels clips every channel's own command (`SaturatedRun` with
/// `ImplicitStep::Channels`, an m × m active-set solve per step); one channel runs the
/// rank-one step above (`ImplicitStep::RankOne`).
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
    sink: Option<&mut dyn HistorySink>,
) -> Result<Simulation> {
    if model.reference_deflection_row != model.tip_deflection_row {
        return Err(Error::invalid(
            crate::Quantity::ReferencePosition,
            "the saturated (Newmark) simulation starts from the tip deflection; remove \
             initial.position or the saturation",
        ));
    }
    let plant = Plant::new(model, options)?;
    let closed = ClosedLoop::with_route(&plant.modes, law, gain, plant.route)?;
    let run = SaturatedRun::new(&plant, &closed, limit, options)?;
    run.integrate(model, &plant, &closed, sink)
}

/// The last time `|W(L, t)|` was outside the 2 % band, followed step by step (a crossing
/// inside a step by linear interpolation of `|W|`).
struct BandWatch {
    level: f64,
    previous: f64,
    last_outside: f64,
}

impl BandWatch {
    fn new(level: f64, initial: f64) -> Self {
        BandWatch {
            level,
            previous: initial,
            last_outside: 0.0,
        }
    }

    /// `W(L)` is `w` at the end of the step `[t − dt, t]`.
    fn step(&mut self, t: f64, dt: f64, w: f64) {
        if w.abs() >= self.level {
            self.last_outside = t;
        } else if self.previous.abs() >= self.level {
            let f0 = self.previous.abs() - self.level;
            let f1 = w.abs() - self.level;
            self.last_outside = t - dt + dt * f0 / (f0 - f1);
        }
        self.previous = w;
    }

    /// The settling time of a run that ended at `end`: with the energy bound (`bounded`:
    /// a collocated loop on the default horizon) the time the bound proved, else the last
    /// crossing if the response then stayed in the band for the last fifth of the run.
    fn settling_time(&self, bounded: bool, settled_at: Option<f64>, end: f64) -> Option<f64> {
        if bounded {
            settled_at
        } else {
            (self.last_outside < 0.8 * end).then_some(self.last_outside)
        }
    }
}

/// The refusals before a Newmark run: an explicit horizon against the time limit (the
/// default one is bounded and a collocated loop stops at settling), the history against
/// the output limits.
fn check_run(
    model: &Model,
    options: &ResponseOptions,
    sink: Option<&dyn HistorySink>,
    end: f64,
    dt: f64,
    output_step: f64,
    modes: usize,
) -> Result<()> {
    if options.end_time.is_some() {
        let keys = if options.time_step.is_some() {
            crate::Quantity::TimeStep
        } else {
            crate::Quantity::EndTime
        };
        options.limits.check_steps(end / dt, modes, keys)?;
    }
    if let Some(sink) = sink {
        check_history(model, options, sink, (end / output_step).ceil() + 1.0)?;
    }
    Ok(())
}

/// What a Newmark run found, for its [`Simulation`].
struct NewmarkRun {
    law: ControlLaw,
    gain: f64,
    limit: f64,
    /// Largest `|V|` and its time.
    peak: (f64, f64),
    /// The time the run stopped (s).
    end: f64,
    initial: f64,
    settling_time: Option<f64>,
    stability: crate::analysis::closed_loop::Stability,
}

impl NewmarkRun {
    /// The result of one channel (the channel fields empty).
    fn simulation(self) -> Simulation {
        let settling_time = self.settling_time;
        Simulation {
            peak_voltage_channel: None,
            channel_gains: Vec::new(),
            channel_peak_voltages: Vec::new(),
            law: self.law,
            gain: self.gain,
            saturation: Some(self.limit),
            method: Method::Newmark,
            growing_tip_component: None,
            peak_voltage: self.peak.0,
            peak_voltage_time: self.peak.1,
            peak_voltage_frequency: None,
            peak_window: self.end,
            initial_tip_deflection: self.initial,
            reference_position: None, // (Newmark starts from the tip)
            settling_time,
            settling: if settling_time.is_some() {
                Settling::Settled
            } else {
                Settling::NotWithinHorizon
            },
            peak_voltage_error: None,
            peak_voltage_data_error: None,
            tip_deflection_error: None,
            horizon: self.end,
            stability: self.stability,
            history: TimeHistory::default(),
        }
    }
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

/// The implicit Newmark step of the clipped loop of m ≥ 1 channels, every channel `j`
/// clipping its own command:
///
/// ```text
/// q″ + Ω² q = Σ_j β_j V_j,   V_j = sat_L(−c_j·q′),   β_j = J1_j b_j,   c_j = G_j J1_j s_j
/// ```
///
/// (`G_j = G · gain_ratio_j`, `b_j = Φᵀ D_j`, `s_j` the channel's feedback row). With the
/// predictors `q̃ = q + Δt q′ + Δt²/4 a`, `ṽ = q′ + Δt/2 a` and the diagonal
/// `D = I + Δt²/4 Ω²`, the new acceleration is `a = y₀ + Σ_j u_j V_j` with
/// `y₀ = −D⁻¹Ω² q̃`, `u_j = D⁻¹ β_j`, so every channel's command is affine in the new
/// voltages, `V_cmd = w − H V` with `w_j = −c_j·(ṽ + Δt/2 y₀)` and the fixed m × m
/// `H_jk = Δt/2 c_j·u_k`.
enum ImplicitStep {
    /// One channel: the unsaturated step is a solve with the rank-one matrix
    /// `D + (Δt/2) g β sᵀ` (Sherman–Morrison, `u = (Δt/2) g D⁻¹ β`, `g = G J1`); saturated,
    /// `V = ±L` is known. The unsaturated solution is tried first and the clip applied if it
    /// commands more than the limit.
    RankOne { u: Vec<f64>, su: f64 },
    /// Several channels: `V = sat_L(w − H V)` by [`clipped_voltages`]: unsaturated it is
    /// `(I + H) V = w`, the Woodbury capacitance system of the rank-m update of `D` (an
    /// m × m solve instead of an N × N one); channels beyond ±L are fixed there and the
    /// others re-solved (an active-set loop).
    Channels {
        u: Vec<Vec<f64>>,
        h: Vec<f64>,
        rates: Vec<Vec<f64>>,
    },
}

/// A saturated Newmark run: the loop's constants in modal coordinates and the time grid.
struct SaturatedRun<'a> {
    omegas: &'a [f64],
    /// `β_j = J1_j b_j`, the modal force per volt of each channel.
    forces: Vec<Vec<f64>>,
    /// The rate feedback of each channel: `V_j = −gains_j (s_j·q′)` (`G_j J1_j`).
    gains: Vec<f64>,
    /// `s_j`, each channel's feedback row.
    feedback: Vec<&'a [f64]>,
    /// `D = I + Δt²/4 Ω²`.
    diag: Vec<f64>,
    step: ImplicitStep,
    limit: f64,
    dt: f64,
    substeps: usize,
    output_step: f64,
    end: f64,
    options: &'a ResponseOptions,
}

impl<'a> SaturatedRun<'a> {
    /// The constants of the run and its time step: when `simulation.time_step` is not
    /// given, [`carrying_step`] with the quasi-static energy of every mode under the full
    /// voltage on every channel at once (`Σ_j |β_jk|` per mode).
    fn new(
        plant: &Plant,
        closed: &'a ClosedLoop,
        limit: f64,
        options: &'a ResponseOptions,
    ) -> Result<Self> {
        let n = closed.modes_count();
        let omegas = &closed.omegas[..];
        let channels = &closed.channels;
        let forces: Vec<Vec<f64>> = channels
            .iter()
            .map(|c| {
                c.modal_actuator
                    .iter()
                    .map(|x| x * c.actuation_coefficient)
                    .collect()
            })
            .collect();
        let period = first_period(closed);
        let output_step = options
            .output_step
            .unwrap_or(period / DEFAULT_POINTS_PER_PERIOD);
        let combined: Vec<f64> = (0..n)
            .map(|k| forces.iter().map(|f| f[k].abs()).sum())
            .collect();
        let dt_target = options
            .time_step
            .unwrap_or_else(|| carrying_step(omegas, &plant.z0, &combined, limit, output_step))
            .min(output_step);
        let substeps = (output_step / dt_target).ceil().max(1.0) as usize;
        let dt = output_step / substeps as f64;
        let diag: Vec<f64> = (0..n)
            .map(|k| 1.0 + 0.25 * dt * dt * omegas[k] * omegas[k])
            .collect();
        let gains: Vec<f64> = channels
            .iter()
            .map(|c| c.gain * c.actuation_coefficient)
            .collect();
        let feedback: Vec<&[f64]> = channels.iter().map(|c| &c.modal_feedback[..]).collect();
        let step = if let ([b], [g], [s]) = (&forces[..], &gains[..], &feedback[..]) {
            let u: Vec<f64> = (0..n).map(|k| 0.5 * dt * g * b[k] / diag[k]).collect();
            let su: f64 = (0..n).map(|k| s[k] * u[k]).sum();
            ImplicitStep::RankOne { u, su }
        } else {
            // u_j = D⁻¹ β_j and H_jk = Δt/2 c_j·u_k (row-major), c_j = G_j J1_j s_j.
            let m = channels.len();
            let rates: Vec<Vec<f64>> = channels
                .iter()
                .map(|c| {
                    c.modal_feedback
                        .iter()
                        .map(|x| x * c.gain * c.actuation_coefficient)
                        .collect()
                })
                .collect();
            let u: Vec<Vec<f64>> = forces
                .iter()
                .map(|f| (0..n).map(|k| f[k] / diag[k]).collect())
                .collect();
            let h: Vec<f64> = (0..m * m)
                .map(|i| 0.5 * dt * dot(&rates[i / m], &u[i % m]))
                .collect();
            ImplicitStep::Channels { u, h, rates }
        };
        let end = options.end_time.unwrap_or(default_horizon(closed, options));
        Ok(SaturatedRun {
            omegas,
            forces,
            gains,
            feedback,
            diag,
            step,
            limit,
            dt,
            substeps,
            output_step,
            end,
            options,
        })
    }

    /// Every channel's clipped command at the rates `qd`.
    fn commands(&self, qd: &[f64]) -> Vec<f64> {
        match &self.step {
            ImplicitStep::RankOne { .. } => {
                let s = self.feedback[0];
                let command = -self.gains[0] * (0..qd.len()).map(|k| s[k] * qd[k]).sum::<f64>();
                vec![command.clamp(-self.limit, self.limit)]
            }
            ImplicitStep::Channels { rates, .. } => rates
                .iter()
                .map(|c| (-dot(c, qd)).clamp(-self.limit, self.limit))
                .collect(),
        }
    }

    /// One implicit step from the predictors `qp`, `vp`: the new voltages, and the new
    /// acceleration and rates in `a`, `qd`.
    fn implicit_step(
        &self,
        qp: &[f64],
        vp: &[f64],
        a: &mut [f64],
        qd: &mut [f64],
    ) -> Result<Vec<f64>> {
        let (omegas, diag, dt, n) = (self.omegas, &self.diag, self.dt, qp.len());
        match &self.step {
            ImplicitStep::RankOne { u, su } => {
                let (b, s, g) = (&self.forces[0], self.feedback[0], self.gains[0]);
                // Unsaturated: (D + (dt/2) g b sᵀ) a = −Ω² qp − g b (s·vp).
                let s_vp: f64 = (0..n).map(|k| s[k] * vp[k]).sum();
                let y: Vec<f64> = (0..n)
                    .map(|k| (-omegas[k] * omegas[k] * qp[k] - g * b[k] * s_vp) / diag[k])
                    .collect();
                let sy: f64 = (0..n).map(|k| s[k] * y[k]).sum();
                for k in 0..n {
                    a[k] = y[k] - u[k] * sy / (1.0 + su);
                    qd[k] = vp[k] + 0.5 * dt * a[k];
                }
                let mut v_new = -g * (0..n).map(|k| s[k] * qd[k]).sum::<f64>();
                if v_new.abs() > self.limit {
                    v_new = self.limit.copysign(v_new);
                    for k in 0..n {
                        a[k] = (-omegas[k] * omegas[k] * qp[k] + b[k] * v_new) / diag[k];
                        qd[k] = vp[k] + 0.5 * dt * a[k];
                    }
                }
                Ok(vec![v_new])
            }
            ImplicitStep::Channels { u, h, rates } => {
                let y0: Vec<f64> = (0..n)
                    .map(|k| -omegas[k] * omegas[k] * qp[k] / diag[k])
                    .collect();
                let w: Vec<f64> = rates
                    .iter()
                    .map(|c| {
                        -(0..n)
                            .map(|k| c[k] * (vp[k] + 0.5 * dt * y0[k]))
                            .sum::<f64>()
                    })
                    .collect();
                let voltages = clipped_voltages(&w, h, self.limit)?.voltages;
                for k in 0..n {
                    a[k] = y0[k]
                        + (0..voltages.len())
                            .map(|j| u[j][k] * voltages[j])
                            .sum::<f64>();
                    qd[k] = vp[k] + 0.5 * dt * a[k];
                }
                Ok(voltages)
            }
        }
    }

    /// Integrates from the initial state to the end of the run (or, for a collocated loop
    /// on the default horizon, until the energy bound proves settling), handing every
    /// output-grid sample to `sink`.
    fn integrate(
        &self,
        model: &Model,
        plant: &Plant,
        closed: &ClosedLoop,
        mut sink: Option<&mut dyn HistorySink>,
    ) -> Result<Simulation> {
        let (omegas, dt, options) = (self.omegas, self.dt, self.options);
        let (modes, z0, n, m) = (&plant.modes, &plant.z0, omegas.len(), self.forces.len());
        let mut q: Vec<f64> = (0..n).map(|k| z0[k] / omegas[k]).collect();
        let mut qd: Vec<f64> = z0[n..].to_vec();
        let tip = &modes.tip_deflection;
        let initial: f64 = dot(tip, &q);
        let level = SETTLING_BAND * initial.abs();
        // Energy bound: |W(L)| ≤ sqrt(2 F c_Wᵀ K⁻¹ c_W), c_Wᵀ K⁻¹ c_W = Σ (Φᵀc_W)² / ω².
        let compliance: f64 = (0..n).map(|k| (tip[k] / omegas[k]).powi(2)).sum();
        let collocated = closed.dissipative();
        let forces = &self.forces;
        let mut voltages = self.commands(&qd);
        let mut a: Vec<f64> = (0..n)
            .map(|k| {
                -omegas[k] * omegas[k] * q[k]
                    + (0..m).map(|j| forces[j][k] * voltages[j]).sum::<f64>()
            })
            .collect();
        let energy_of = |q: &[f64], qd: &[f64]| {
            0.5 * (0..n)
                .map(|k| (omegas[k] * q[k]).powi(2) + qd[k] * qd[k])
                .sum::<f64>()
        };
        let (mut peak, mut channel_peaks) = (largest(&voltages), vec![0.0; m]);
        for (p, v) in channel_peaks.iter_mut().zip(&voltages) {
            *p = v.abs();
        }
        let mut band = BandWatch::new(level, initial);
        let mut settled_at = None;
        let (end, output_step, substeps) = (self.end, self.output_step, self.substeps);
        check_run(model, options, sink.as_deref(), end, dt, output_step, n)?;
        let record = sample_recorder(modes, forces);
        let mut t = 0.0;
        if let Some(sink) = sink.as_deref_mut() {
            record(sink, t, &q, &qd, &voltages, energy_of(&q, &qd))?;
        }
        let mut step_index = 0usize;
        let (mut qp, mut vp) = (vec![0.0; n], vec![0.0; n]);
        while t < end - 0.5 * dt {
            for k in 0..n {
                qp[k] = q[k] + dt * qd[k] + 0.25 * dt * dt * a[k];
                vp[k] = qd[k] + 0.5 * dt * a[k];
            }
            voltages = self.implicit_step(&qp, &vp, &mut a, &mut qd)?;
            for k in 0..n {
                q[k] = qp[k] + 0.25 * dt * dt * a[k];
            }
            t += dt;
            step_index += 1;
            let now = largest(&voltages);
            if now.0 > peak.0 {
                peak = (now.0, t, now.2);
            }
            for (p, v) in channel_peaks.iter_mut().zip(&voltages) {
                *p = p.max(v.abs());
            }
            band.step(t, dt, dot(tip, &q));
            if step_index % substeps == 0 {
                if let Some(sink) = sink.as_deref_mut() {
                    // On the output grid exactly (t, a running sum of dt, drifts by rounding).
                    let grid_time = (step_index / substeps) as f64 * output_step;
                    record(sink, grid_time, &q, &qd, &voltages, energy_of(&q, &qd))?;
                }
                if collocated
                    && options.end_time.is_none()
                    && (2.0 * energy_of(&q, &qd) * compliance).sqrt() < level
                {
                    settled_at = Some(band.last_outside);
                    break;
                }
            }
        }
        let bounded = collocated && options.end_time.is_none();
        let run = NewmarkRun {
            law: closed.law,
            gain: closed.gain,
            limit: self.limit,
            peak: (peak.0, peak.1),
            end: t,
            initial,
            settling_time: band.settling_time(bounded, settled_at, t),
            stability: closed.stability(),
        };
        if m == 1 {
            return Ok(run.simulation());
        }
        Ok(Simulation {
            peak_voltage_channel: Some(peak.2 + 1),
            channel_gains: closed.channels.iter().map(|c| c.gain).collect(),
            channel_peak_voltages: channel_peaks,
            ..run.simulation()
        })
    }
}

/// `a · b`.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>()
}

/// The largest `|V_j|` of `voltages`, `(|V_j|, 0, j)` (the first of equal ones; `(0, 0, 0)`
/// when all vanish), the time to be filled in.
fn largest(voltages: &[f64]) -> (f64, f64, usize) {
    voltages
        .iter()
        .enumerate()
        .fold((0.0, 0.0, 0), |best, (j, v)| {
            if v.abs() > best.0 {
                (v.abs(), 0.0, j)
            } else {
                best
            }
        })
}

/// The history sample of a Newmark state: every channel's sensors in channel order, the
/// power `Σ_j V_j (β_j·q′)`; the per-channel voltages written for several channels.
#[allow(clippy::type_complexity)]
fn sample_recorder<'a>(
    modes: &'a crate::analysis::plant_modes::PlantModes,
    forces: &'a [Vec<f64>],
) -> impl Fn(&mut dyn HistorySink, f64, &[f64], &[f64], &[f64], f64) -> Result<()> + 'a {
    // Every channel's sensors, in channel order: (Φᵀ c_q, C_s).
    let sensors: Vec<(&[f64], f64)> = modes
        .channels
        .iter()
        .flat_map(|c| {
            c.sensor_charges
                .iter()
                .map(|p| p.as_slice())
                .zip(c.sensor_capacitances.iter().copied())
        })
        .collect();
    move |sink, t, q, qd, voltages, energy| {
        let sensor_voltages: Vec<f64> = sensors.iter().map(|(p, c)| dot(p, q) / c).collect();
        let sensor_currents: Vec<f64> = sensors.iter().map(|(p, _)| dot(p, qd)).collect();
        let power: f64 = (0..forces.len())
            .map(|j| voltages[j] * dot(&forces[j], qd))
            .sum();
        sink.record(&HistorySample {
            time: t,
            tip_deflection: dot(&modes.tip_deflection, q),
            tip_rotation: dot(&modes.tip_rotation, q),
            voltage: voltages[0],
            energy,
            energy_rate: power,
            sensor_voltages: &sensor_voltages,
            sensor_currents: &sensor_currents,
            // (Every channel's voltage is written for a beam of several channels.)
            channel_voltages: if forces.len() > 1 { voltages } else { &[] },
        })
    }
}

/// The voltages of one implicit step of the clipped loop of several channels
/// ([`clipped_voltages`]) and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct ClippedVoltages {
    /// `V` with `V = sat_L(w − H V)` (V).
    pub voltages: Vec<f64>,
    /// Solves of the active-set loop (1: the unsaturated solve was the answer).
    pub passes: usize,
    /// How many times the loop freed a channel it had fixed at a bound.
    pub releases: usize,
    /// Whether the loop did not settle within `m + 1` passes (it cycled) and the answer
    /// came from the search over every pattern of clipped channels.
    pub exhaustive: bool,
}

/// A channel fixed at a bound stays there while its command is beyond the bound up to this
/// relative margin (so that a command at the bound to rounding cannot flip the channel
/// between clipped and free from one pass to the next).
const RELEASE_MARGIN: f64 = 1e-12;

/// Solves `V = sat_L(w − H V)` for the m voltages of one implicit Newmark step (`H`
/// row-major m × m; see `ImplicitStep::Channels`).
///
/// Active set: all channels free first, `(I + H) V = w` (the unsaturated step); then
/// every free channel whose voltage exceeds ±L is fixed at that bound, every fixed channel
/// whose command `(w − H V)_j` has come back inside the bound (by more than
/// `RELEASE_MARGIN`, 1e-12 relative) is freed, and the free ones are re-solved with the fixed ones as
/// data, `(I + H)_FF V_F = w_F − H_FS V_S`, until nothing changes: then every free
/// channel is within ±L and every fixed one is commanded beyond its bound, which is the
/// definition of the solution. At most `m + 1` passes; should the loop still change (it
/// cycles), every one of the `3^m` patterns (free, +L, −L per channel) is tried and the
/// consistent one taken (the smallest inconsistency; above `1e-9 L` it is an error).
///
/// For collocated channels (`s_j = b_j`, `G_j ≥ 0`) `H = Γ P` with `Γ = diag(G_j) ≥ 0`
/// and `P = Δt/2 Bᵀ D⁻¹ B` (`B` the columns `β_j`) symmetric positive semi-definite. For `G_j > 0`
/// the solution is then the minimiser of the strictly convex
/// `½ VᵀPV + ½ (V − w)ᵀΓ⁻¹(V − w)` over the box `[−L, L]^m` (its KKT conditions are
/// `V = sat(w − ΓPV)`; a channel with `G_j = 0` has `V_j = 0`): it exists and is unique.
/// For one fixed channel the loop's choice is always consistent (its command beyond the
/// bound is the Schur complement of `I + H`, positive, times its excess); with two or more
/// fixed at once a release can be needed, which the loop does.
pub fn clipped_voltages(w: &[f64], h: &[f64], limit: f64) -> Result<ClippedVoltages> {
    let m = w.len();
    // fixed[j]: None (free) or Some(±L).
    let mut fixed: Vec<Option<f64>> = vec![None; m];
    let mut releases = 0;
    for pass in 1..=m + 1 {
        let voltages = solve_pattern(w, h, &fixed)?;
        let mut changed = false;
        for j in 0..m {
            match fixed[j] {
                None if voltages[j].abs() > limit => {
                    fixed[j] = Some(limit.copysign(voltages[j]));
                    changed = true;
                }
                Some(bound) => {
                    let command = w[j] - (0..m).map(|k| h[j * m + k] * voltages[k]).sum::<f64>();
                    if command * bound.signum() < limit * (1.0 - RELEASE_MARGIN) {
                        fixed[j] = None;
                        changed = true;
                        releases += 1;
                    }
                }
                None => {}
            }
        }
        if !changed {
            return Ok(ClippedVoltages {
                voltages,
                passes: pass,
                releases,
                exhaustive: false,
            });
        }
    }
    // The loop cycled: every pattern, the least inconsistent.
    let mut best: Option<(f64, Vec<f64>)> = None;
    for code in 0..3usize.pow(m as u32) {
        let pattern: Vec<Option<f64>> = (0..m)
            .map(|j| match (code / 3usize.pow(j as u32)) % 3 {
                0 => None,
                1 => Some(limit),
                _ => Some(-limit),
            })
            .collect();
        let Ok(voltages) = solve_pattern(w, h, &pattern) else {
            continue;
        };
        let violation = (0..m)
            .map(|j| match pattern[j] {
                None => (voltages[j].abs() - limit).max(0.0),
                Some(bound) => {
                    let command = w[j] - (0..m).map(|k| h[j * m + k] * voltages[k]).sum::<f64>();
                    (limit - command * bound.signum()).max(0.0)
                }
            })
            .fold(0.0, f64::max);
        if best.as_ref().is_none_or(|(v, _)| violation < *v) {
            best = Some((violation, voltages));
        }
    }
    match best {
        Some((violation, voltages)) if violation <= 1e-9 * limit => Ok(ClippedVoltages {
            voltages,
            passes: m + 1,
            releases,
            exhaustive: true,
        }),
        _ => Err(Error::Numerical {
            stage: "saturated Newmark step",
            detail: format!(
                "no set of clipped channels is consistent with V = sat(w − H V) for the {m} \
                 channels (a non-collocated loop whose implicit step has no solution at \
                 this time step; try a smaller simulation.time_step)"
            ),
        }),
    }
}

/// The voltages with the channels of `fixed` at their bounds and the others solved from
/// `(I + H)_FF V_F = w_F − H_FS V_S` (Gaussian elimination with partial pivoting).
fn solve_pattern(w: &[f64], h: &[f64], fixed: &[Option<f64>]) -> Result<Vec<f64>> {
    let m = w.len();
    let free: Vec<usize> = (0..m).filter(|j| fixed[*j].is_none()).collect();
    let mut voltages: Vec<f64> = fixed.iter().map(|f| f.unwrap_or(0.0)).collect();
    let f = free.len();
    if f == 0 {
        return Ok(voltages);
    }
    let mut a = vec![0.0; f * f];
    let mut rhs = vec![0.0; f];
    for (r, &j) in free.iter().enumerate() {
        for (c, &k) in free.iter().enumerate() {
            a[r * f + c] = h[j * m + k] + if j == k { 1.0 } else { 0.0 };
        }
        rhs[r] = w[j]
            - (0..m)
                .filter_map(|k| fixed[k].map(|v| h[j * m + k] * v))
                .sum::<f64>();
    }
    for col in 0..f {
        let pivot = (col..f)
            .max_by(|x, y| a[x * f + col].abs().total_cmp(&a[y * f + col].abs()))
            .expect("a row");
        if a[pivot * f + col] == 0.0 || !a[pivot * f + col].is_finite() {
            return Err(Error::Numerical {
                stage: "saturated Newmark step",
                detail: "the implicit step's channel system I + H is singular".into(),
            });
        }
        if pivot != col {
            for c in 0..f {
                a.swap(col * f + c, pivot * f + c);
            }
            rhs.swap(col, pivot);
        }
        for r in col + 1..f {
            let factor = a[r * f + col] / a[col * f + col];
            for c in col..f {
                a[r * f + c] -= factor * a[col * f + c];
            }
            rhs[r] -= factor * rhs[col];
        }
    }
    let mut x = vec![0.0; f];
    for r in (0..f).rev() {
        let s: f64 = (r + 1..f).map(|c| a[r * f + c] * x[c]).sum();
        x[r] = (rhs[r] - s) / a[r * f + r];
    }
    for (r, &j) in free.iter().enumerate() {
        voltages[j] = x[r];
    }
    Ok(voltages)
}
