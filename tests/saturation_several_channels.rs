//! The saturated (Newmark) loop of several channels, `V_j = sat_L(−G_j J1_j r_j·Δ′)` on
//! `cases/two-channel.toml`, and the history of every channel. References that are not the
//! saturated integrator's own output:
//!
//! - (a) a clip level far above every command: the loop is linear, and its exact response
//!   (eigen-decomposition, `simulate` without saturation) is the limit of Newmark at order
//!   2 in the time step (Hughes, *The Finite Element Method*, §9.1);
//! - (b) the discrete energy identity of average acceleration. With `q_{n+1} − q_n =
//!   Δt/2 (q′_n + q′_{n+1})`, `q′_{n+1} − q′_n = Δt/2 (a_n + a_{n+1})` and
//!   `a = −Ω² q + Σ_j β_j V_j` at every step,
//!   `F_{n+1} − F_n = Δt/4 (q′_n + q′_{n+1})·(a_n + a_{n+1} + Ω²(q_n + q_{n+1}))
//!   = Σ_j ½ (V_{j,n} + V_{j,n+1}) J1_j (Δφ_{j,n+1} − Δφ_{j,n})`: the work of each channel's
//!   moment `J1_j V_j` on its rotation difference `Δφ_j = φ(x_e) − φ(x_s)`, integrated by
//!   the trapezoidal rule in `Δφ_j`, exactly (to round-off). With the collocated clipped
//!   law each term is `≤ 0` (`sat(−G x)` is odd and non-increasing in `x = J1 Δφ̇`, so
//!   `(V_n + V_{n+1})(x_n + x_{n+1}) ≤ 0`): `F` never increases, step by step. The
//!   rotation differences come from every channel's sensor voltages in the history (eq. 14b:
//!   the charge row is a multiple of the rotation-difference row), not from the integrator's
//!   state;
//! - (c) brute force: an explicit RK4 integration of the physical `M Δ″ + K Δ =
//!   Σ_j D_j J1_j sat_L(−G_j J1_j r_j·Δ′)`, assembled here from `model.mass`,
//!   `model.stiffness` and the channels' rows, at a step of a fraction of the shortest
//!   period;
//! - (d) a case where one channel saturates and the other does not (checked with (b) and
//!   (c));
//! - the active-set solve of one step against the search over all `3^m` clip patterns on
//!   random collocated steps (the solution of the strictly convex box problem is unique);
//! - the history of several channels: every channel's voltage and sensors at sampled times
//!   equal `V_j = −G_j J1_j r_j·Δ′` and `q = c·Δ` of the physical state reconstructed from
//!   the dense closed loop, and `response.csv` has one column per channel and sensor.

mod common;

use common::two_channel;

use common::{log_log_slope, run_smartbeam, scratch_dir, PhysicalResponse, Rng};
use faer::linalg::solvers::Solve;
use faer::Mat;
use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{
    clipped_voltages, initial_state, simulate, Method, ResponseOptions, Simulation,
};
use smartbeam::control::{ControlLaw, Controller, Gain};
use smartbeam::model::Model;

/// The two-channel model with the channel gains `gains` (G = the largest).
fn model_with_gains(gains: [f64; 2]) -> (Model, f64) {
    let list = format!("control.gain=[{},{}]", gains[0], gains[1]);
    let model = two_channel(&[&list]).model().unwrap();
    (model, gains[0].max(gains[1]))
}

fn first_period(model: &Model) -> f64 {
    let w = smartbeam::analysis::modal::modal(model, 0)
        .unwrap()
        .angular_frequencies[0];
    2.0 * std::f64::consts::PI / w
}

fn run(
    model: &Model,
    gain: f64,
    limit: Option<f64>,
    end: f64,
    output_step: f64,
    time_step: Option<f64>,
) -> Simulation {
    simulate(
        model,
        &Controller {
            law: ControlLaw::Timoshenko,
            gain: Gain::Fixed(gain),
            saturation: limit,
        },
        &ResponseOptions {
            end_time: Some(end),
            output_step: Some(output_step),
            time_step,
            record_history: true,
            ..Default::default()
        },
    )
    .unwrap()
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn a_limit_above_every_command_is_the_exact_linear_loop_at_order_two() {
    let (model, gain) = model_with_gains([2500.0, 1200.0]);
    let period = first_period(&model);
    let output_step = period / 40.0;
    // One first-mode period: the partial patches' end moments drive the top FE modes
    // (578 times the first frequency here), whose phase error `ω³ t Δt²/12` must be small
    // for the asymptotic rate: 3200 steps per output step and up.
    let end = period;
    let exact = run(&model, gain, None, end, output_step, None);
    assert_eq!(exact.method, Method::Exact);
    assert_eq!(exact.history.channel_voltages.len(), 2);
    let w_scale = max_abs(&exact.history.tip_deflection);
    let v_scale: Vec<f64> = exact
        .history
        .channel_voltages
        .iter()
        .map(|v| max_abs(v))
        .collect();
    let (mut steps, mut w_errors, mut v_errors) = (Vec::new(), Vec::new(), Vec::new());
    for substeps in [3200.0, 6400.0, 12800.0] {
        let dt = output_step / substeps;
        let newmark = run(&model, gain, Some(1e12), end, output_step, Some(dt));
        assert_eq!(newmark.method, Method::Newmark);
        assert_eq!(newmark.history.time.len(), exact.history.time.len());
        let h = &newmark.history;
        w_errors.push(max_diff(&h.tip_deflection, &exact.history.tip_deflection) / w_scale);
        let v: f64 = (0..2)
            .map(|j| {
                max_diff(&h.channel_voltages[j], &exact.history.channel_voltages[j]) / v_scale[j]
            })
            .fold(0.0, f64::max);
        v_errors.push(v);
        steps.push(dt);
    }
    let (w_rate, v_rate) = (
        log_log_slope(&steps, &w_errors),
        log_log_slope(&steps, &v_errors),
    );
    eprintln!(
        "(a) linear limit, G = [2500, 1200], {:.0} Hz first mode: steps {steps:?} s; tip \
         errors {w_errors:?} (rate {w_rate:.3}); channel voltage errors {v_errors:?} (rate \
         {v_rate:.3}); peaks {v_scale:?} V",
        1.0 / period
    );
    assert!((w_rate - 2.0).abs() < 0.1, "rate {w_rate}, {w_errors:?}");
    assert!((v_rate - 2.0).abs() < 0.1, "rate {v_rate}, {v_errors:?}");
    assert!(
        w_errors[2] < 1e-6 && v_errors[2] < 1e-4,
        "{w_errors:?} {v_errors:?}"
    );
}

/// `κ` with `row = κ · D` (eq. 14b: a sensor's charge row is a multiple of its channel's
/// rotation difference, which is `D_j`), checked.
fn multiple_of(row: &[f64], d: &[f64]) -> f64 {
    let dd: f64 = d.iter().map(|x| x * x).sum();
    let kappa = row.iter().zip(d).map(|(a, b)| a * b).sum::<f64>() / dd;
    let misfit: f64 = row
        .iter()
        .zip(d)
        .map(|(a, b)| (a - kappa * b).powi(2))
        .sum::<f64>()
        .sqrt();
    let norm: f64 = row.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(misfit <= 1e-12 * norm, "{misfit:e} of {norm:e}");
    kappa
}

/// The energy identity step by step on a history recorded at every Newmark step; returns
/// (worst |ΔF − work| / F(0), worst rise of F / F(0), worst |ΔF − trapezoidal power| /
/// F(0), steps at the limit per channel).
fn energy_identity(model: &Model, sim: &Simulation, limit: f64) -> (f64, f64, f64, [usize; 2]) {
    let h = &sim.history;
    assert_eq!(h.channel_voltages.len(), 2);
    assert_eq!(h.sensor_channels.len(), h.sensor_voltages.len());
    // Δφ_j(t) from the first sensor of channel j: q = V_s C_s = κ Δφ_j.
    let rotation_differences: Vec<Vec<f64>> = model
        .channels
        .iter()
        .enumerate()
        .map(|(j, ch)| {
            let series = h
                .sensor_channels
                .iter()
                .position(|c| *c == j + 1)
                .expect("a sensor on every channel");
            let kappa = multiple_of(&ch.sensor_charge_rows[0], &ch.actuator);
            h.sensor_voltages[series]
                .iter()
                .map(|v| v * ch.sensor_capacitances[0] / kappa)
                .collect()
        })
        .collect();
    let f0 = h.energy[0];
    let (mut worst, mut rise, mut trapezoid) = (0.0f64, 0.0f64, 0.0f64);
    let mut clipped = [0usize; 2];
    for n in 0..h.time.len() - 1 {
        let df = h.energy[n + 1] - h.energy[n];
        let mut work = 0.0;
        for (j, ch) in model.channels.iter().enumerate() {
            let v = &h.channel_voltages[j];
            work += 0.5
                * (v[n] + v[n + 1])
                * ch.actuation_coefficient
                * (rotation_differences[j][n + 1] - rotation_differences[j][n]);
            if v[n + 1].abs() >= limit * (1.0 - 1e-12) {
                clipped[j] += 1;
            }
            assert!(v[n + 1].abs() <= limit * (1.0 + 1e-12));
        }
        worst = worst.max((df - work).abs() / f0);
        rise = rise.max(df / f0);
        let dt = h.time[n + 1] - h.time[n];
        trapezoid =
            trapezoid.max((df - 0.5 * dt * (h.energy_rate[n] + h.energy_rate[n + 1])).abs() / f0);
    }
    (worst, rise, trapezoid, clipped)
}

#[test]
fn the_energy_changes_by_the_trapezoidal_work_of_every_channel_and_never_rises() {
    let limit = 500.0;
    // Both channels clip (equal gains, well above the calibrated ~2e3), and (d) one
    // clips while the other does not.
    for gains in [[20000.0, 20000.0], [20000.0, 400.0]] {
        let (model, gain) = model_with_gains(gains);
        let period = first_period(&model);
        let dt = period / 4000.0;
        let sim = run(&model, gain, Some(limit), 1.5 * period, dt, Some(dt));
        let (worst, rise, trapezoid, clipped) = energy_identity(&model, &sim, limit);
        let peaks: Vec<f64> = sim
            .history
            .channel_voltages
            .iter()
            .map(|v| max_abs(v))
            .collect();
        let lost = 1.0 - sim.history.energy.last().unwrap() / sim.history.energy[0];
        eprintln!(
            "(b) G = {gains:?}: {} steps, worst |ΔF − Σ trapezoidal work|/F(0) {worst:e}, \
             largest rise of F/F(0) {rise:e}, |ΔF − trapezoidal power|/F(0) up to \
             {trapezoid:e}; steps at the limit per channel {clipped:?}, peaks {peaks:?} V, \
             energy lost {lost:.4}",
            sim.history.time.len() - 1
        );
        assert!(worst < 1e-12, "{worst:e}");
        assert!(rise <= 1e-13, "{rise:e}");
        assert!(clipped[0] > 10, "{clipped:?}");
        if gains[1] < 1000.0 {
            assert_eq!(clipped[1], 0, "{clipped:?}");
            assert!(peaks[1] < 0.9 * limit, "{peaks:?}");
        } else {
            assert!(clipped[1] > 10, "{clipped:?}");
        }
        assert_eq!(sim.peak_voltage_channel.map(|c| c >= 1), Some(true));
        assert!((sim.peak_voltage - peaks[0].max(peaks[1])).abs() <= 1e-9 * limit);
    }
}

/// RK4 on the physical `M Δ″ + K Δ = Σ_j D_j J1_j sat(−G_j J1_j r_j·Δ′)`; returns at every
/// multiple of `output_step` up to `end`: (W(L), V_1, V_2).
fn rk4_physical(
    model: &Model,
    gains: [f64; 2],
    limit: f64,
    end: f64,
    output_step: f64,
    per_output: usize,
) -> Vec<(f64, [f64; 2])> {
    let n = model.dofs();
    let lu = model.mass.partial_piv_lu();
    let mk = lu.solve(&model.stiffness);
    let md: Vec<Vec<f64>> = model
        .channels
        .iter()
        .map(|ch| {
            let d = Mat::<f64>::from_fn(n, 1, |i, _| ch.actuator[i] * ch.actuation_coefficient);
            let x = lu.solve(&d);
            (0..n).map(|i| x[(i, 0)]).collect()
        })
        .collect();
    let rows: Vec<Vec<f64>> = model
        .channels
        .iter()
        .map(|ch| ControlLaw::Timoshenko.channel_feedback_row(ch).unwrap())
        .collect();
    let voltages = |v: &[f64]| -> [f64; 2] {
        let mut out = [0.0; 2];
        for (j, ch) in model.channels.iter().enumerate() {
            let rate: f64 = rows[j].iter().zip(v).map(|(a, b)| a * b).sum();
            out[j] = (-gains[j] * ch.actuation_coefficient * rate).clamp(-limit, limit);
        }
        out
    };
    let derivative = |d: &[f64], v: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let volts = voltages(v);
        let acc: Vec<f64> = (0..n)
            .map(|i| {
                -(0..n).map(|k| mk[(i, k)] * d[k]).sum::<f64>()
                    + md[0][i] * volts[0]
                    + md[1][i] * volts[1]
            })
            .collect();
        (v.to_vec(), acc)
    };
    let (mut d, mut v) = initial_state(model, 0.05).unwrap();
    let h = output_step / per_output as f64;
    let outputs = (end / output_step).round() as usize;
    let tip = |d: &[f64]| -> f64 {
        model
            .tip_deflection_row
            .iter()
            .zip(d)
            .map(|(a, b)| a * b)
            .sum()
    };
    let mut out = vec![(tip(&d), voltages(&v))];
    let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(x, y)| x + a * y).collect()
    };
    for _ in 0..outputs {
        for _ in 0..per_output {
            let (k1d, k1v) = derivative(&d, &v);
            let (k2d, k2v) = derivative(&axpy(&d, 0.5 * h, &k1d), &axpy(&v, 0.5 * h, &k1v));
            let (k3d, k3v) = derivative(&axpy(&d, 0.5 * h, &k2d), &axpy(&v, 0.5 * h, &k2v));
            let (k4d, k4v) = derivative(&axpy(&d, h, &k3d), &axpy(&v, h, &k3v));
            for i in 0..n {
                d[i] += h / 6.0 * (k1d[i] + 2.0 * k2d[i] + 2.0 * k3d[i] + k4d[i]);
                v[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            }
        }
        out.push((tip(&d), voltages(&v)));
    }
    out
}

#[test]
fn newmark_agrees_with_a_brute_force_rk4_of_the_physical_clipped_loop() {
    let limit = 500.0;
    for gains in [[20000.0, 400.0], [20000.0, 20000.0]] {
        let (model, gain) = model_with_gains(gains);
        let period = first_period(&model);
        let output_step = period / 40.0;
        let end = 1.0 * period;
        let omega_max = *smartbeam::analysis::modal::modal(&model, 0)
            .unwrap()
            .angular_frequencies
            .last()
            .unwrap();
        // RK4 at 1/20 of 1/ω_max (stable below 2.8/ω_max; its phase error in the top mode
        // over the run is about 2e-4 rad).
        let per_output = (output_step * omega_max / 0.05).ceil() as usize;
        let reference = rk4_physical(&model, gains, limit, end, output_step, per_output);
        let w_scale = reference.iter().fold(0.0f64, |m, r| m.max(r.0.abs()));
        let mut peaks = [0.0f64; 2];
        for r in &reference {
            for (peak, v) in peaks.iter_mut().zip(r.1) {
                *peak = peak.max(v.abs());
            }
        }
        let mut differences = Vec::new();
        for substeps in [3200.0, 12800.0] {
            let newmark = run(
                &model,
                gain,
                Some(limit),
                end,
                output_step,
                Some(output_step / substeps),
            );
            let h = &newmark.history;
            assert_eq!(h.time.len(), reference.len());
            let w_error = h
                .tip_deflection
                .iter()
                .zip(&reference)
                .fold(0.0f64, |m, (a, r)| m.max((a - r.0).abs()))
                / w_scale;
            let mut v_error = [0.0f64; 2];
            for (i, r) in reference.iter().enumerate() {
                for (j, error) in v_error.iter_mut().enumerate() {
                    *error = error.max((h.channel_voltages[j][i] - r.1[j]).abs());
                }
            }
            eprintln!(
                "(c) G = {gains:?}: RK4 at {:.3e} s against Newmark at {:.3e} s: tip \
                 {w_error:e} of its peak, voltages {v_error:?} V (RK4 peaks {peaks:?} V)",
                output_step / per_output as f64,
                output_step / substeps
            );
            differences.push((w_error, v_error));
        }
        let (coarse, fine) = (differences[0], differences[1]);
        assert!(fine.0 < 1e-6, "{fine:?}");
        assert!(
            fine.1[0] < 1e-3 * limit && fine.1[1] < 1e-3 * limit,
            "{fine:?}"
        );
        // Newmark approaches the brute force as Δt² (a 4× smaller step: ≥ 8× closer).
        assert!(coarse.0 > 8.0 * fine.0, "{coarse:?} {fine:?}");
    }
}

#[test]
fn the_active_set_step_is_the_unique_solution_of_the_box_problem() {
    // Random collocated steps: H = Γ P, P = Bᵀ B (symmetric positive semi-definite),
    // Γ = diag(G_j) ≥ 0; the answer against every one of the 3^m patterns.
    let mut rng = Rng(0x5eed_cafe);
    let limit = 1.0;
    let (mut cases, mut worst) = (0, 0.0f64);
    // Per m = 1…4: steps, those that needed a release, those that fell back.
    let (mut per_m, mut releases, mut exhaustive) = ([0usize; 5], [0usize; 5], [0usize; 5]);
    let mut most_passes = 0;
    for _ in 0..4000 {
        let m = 1 + (rng.next() * 4.0) as usize;
        let k = 1 + (rng.next() * 5.0) as usize;
        let b: Vec<f64> = (0..k * m).map(|_| rng.between(-1.0, 1.0)).collect();
        let scale = 10f64.powf(rng.between(-2.0, 2.0));
        let gammas: Vec<f64> = (0..m)
            .map(|_| {
                if rng.next() < 0.1 {
                    0.0
                } else {
                    scale * rng.between(0.0, 1.0)
                }
            })
            .collect();
        let h: Vec<f64> = (0..m * m)
            .map(|i| {
                let (r, c) = (i / m, i % m);
                gammas[r] * (0..k).map(|l| b[l * m + r] * b[l * m + c]).sum::<f64>()
            })
            .collect();
        let w: Vec<f64> = (0..m)
            .map(|j| {
                if gammas[j] == 0.0 {
                    0.0
                } else {
                    rng.between(-6.0, 6.0)
                }
            })
            .collect();
        let found = clipped_voltages(&w, &h, limit).unwrap();
        // Brute force: the consistent patterns.
        let mut consistent = Vec::new();
        for code in 0..3usize.pow(m as u32) {
            let pattern: Vec<i32> = (0..m)
                .map(|j| (code / 3usize.pow(j as u32) % 3) as i32)
                .collect();
            // Solve the free channels by Cramer-free Gaussian elimination on (I + H)_FF.
            let free: Vec<usize> = (0..m).filter(|j| pattern[*j] == 0).collect();
            let fixed = |j: usize| match pattern[j] {
                1 => limit,
                2 => -limit,
                _ => 0.0,
            };
            let f = free.len();
            let a = Mat::<f64>::from_fn(f, f, |r, c| {
                h[free[r] * m + free[c]] + f64::from(u8::from(r == c))
            });
            let rhs = Mat::<f64>::from_fn(f, 1, |r, _| {
                w[free[r]] - (0..m).map(|k| h[free[r] * m + k] * fixed(k)).sum::<f64>()
            });
            let x = if f > 0 {
                a.partial_piv_lu().solve(&rhs)
            } else {
                rhs.clone()
            };
            let mut v: Vec<f64> = (0..m).map(fixed).collect();
            for (r, &j) in free.iter().enumerate() {
                v[j] = x[(r, 0)];
            }
            let ok = (0..m).all(|j| {
                let command = w[j] - (0..m).map(|k| h[j * m + k] * v[k]).sum::<f64>();
                match pattern[j] {
                    0 => v[j].abs() <= limit * (1.0 + 1e-12),
                    1 => command >= limit * (1.0 - 1e-10),
                    _ => command <= -limit * (1.0 - 1e-10),
                }
            });
            if ok {
                consistent.push(v);
            }
        }
        assert!(!consistent.is_empty());
        for v in &consistent {
            let d = max_diff(v, &found.voltages);
            worst = worst.max(d);
            assert!(d < 1e-9, "{v:?} against {:?}", found.voltages);
        }
        cases += 1;
        most_passes = most_passes.max(found.passes);
        per_m[m] += 1;
        exhaustive[m] += usize::from(found.exhaustive);
        releases[m] += usize::from(found.releases > 0);
    }
    eprintln!(
        "active set: {cases} random collocated steps, per m = 1…4 {:?}: largest difference \
         from the brute-force solution {worst:e}; at most {most_passes} passes; needed a \
         release {:?}; fell back to the search over all patterns (cycled) {:?}",
        &per_m[1..],
        &releases[1..],
        &exhaustive[1..]
    );
    // One channel never needs more than the clip; two never cycle.
    assert_eq!(releases[1] + exhaustive[1] + exhaustive[2], 0);
}

#[test]
fn the_history_of_two_channels_is_every_channels_voltage_and_sensors() {
    let case = two_channel(&[]);
    let run = case.simulate().unwrap();
    let model = case.model().unwrap();
    let h = &run.history;
    assert_eq!(h.channel_voltages.len(), 2);
    assert_eq!(h.voltage, h.channel_voltages[0]);
    let sensors: Vec<usize> = model
        .channels
        .iter()
        .map(|c| c.sensor_charge_rows.len())
        .collect();
    assert_eq!(h.sensor_voltages.len(), sensors.iter().sum::<usize>());
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed =
        ClosedLoop::with_route(&plant, ControlLaw::Timoshenko, run.gain, Route::Dense).unwrap();
    let response = PhysicalResponse::new(&model, &plant, &closed, 0.05);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let (mut worst_v, mut worst_s, mut worst_i, mut checked) = (0.0f64, 0.0f64, 0.0f64, 0);
    let v_scale: Vec<f64> = h.channel_voltages.iter().map(|v| max_abs(v)).collect();
    let s_scale: Vec<f64> = h.sensor_voltages.iter().map(|v| max_abs(v)).collect();
    let i_scale: Vec<f64> = h.sensor_currents.iter().map(|v| max_abs(v)).collect();
    for i in (0..h.time.len()).step_by(h.time.len() / 60 + 1) {
        let (d, v) = response.state(h.time[i]);
        let mut series = 0;
        for (j, ch) in model.channels.iter().enumerate() {
            let r = ControlLaw::Timoshenko.channel_feedback_row(ch).unwrap();
            let g = run.gain * ch.gain_ratio;
            let expected = -g * ch.actuation_coefficient * dot(&r, &v);
            worst_v = worst_v.max((h.channel_voltages[j][i] - expected).abs() / v_scale[j]);
            for (row, c) in ch.sensor_charge_rows.iter().zip(&ch.sensor_capacitances) {
                assert_eq!(h.sensor_channels[series], j + 1);
                let charge = dot(row, &d);
                worst_s = worst_s
                    .max((h.sensor_voltages[series][i] - charge / c).abs() / s_scale[series]);
                worst_i = worst_i
                    .max((h.sensor_currents[series][i] - dot(row, &v)).abs() / i_scale[series]);
                series += 1;
            }
        }
        checked += 1;
    }
    eprintln!(
        "history of two channels: {checked} sampled times, worst relative difference from \
         the physical state: voltages {worst_v:e}, sensor voltages {worst_s:e}, currents \
         {worst_i:e}; channel peaks {v_scale:?} V"
    );
    assert!(worst_v < 1e-8 && worst_s < 1e-8 && worst_i < 1e-8);
    // Both channels act (channel 2's series is not channel 1's).
    assert!(v_scale[1] > 0.01 * v_scale[0]);

    // response.csv: the columns of every channel, the numbers of the history.
    let dir = scratch_dir("saturation-channels", "csv");
    let out = run_smartbeam(&[
        "simulate",
        "cases/two-channel.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("response.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec![
        "time",
        "tip_deflection",
        "tip_rotation",
        "channel1_voltage",
        "channel2_voltage",
        "energy",
    ];
    let sensor_names: Vec<String> = (1..=2)
        .flat_map(|j| {
            (1..=sensors[j - 1]).flat_map(move |k| {
                [
                    format!("channel{j}_sensor{k}_voltage"),
                    format!("channel{j}_sensor{k}_current"),
                ]
            })
        })
        .collect();
    expected.extend(sensor_names.iter().map(String::as_str));
    expected.push("energy_rate");
    assert_eq!(header, expected);
    eprintln!("response.csv of two channels: {}", header.join(","));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), h.time.len());
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], h.time[i]);
        assert_eq!(row[3], h.channel_voltages[0][i]);
        assert_eq!(row[4], h.channel_voltages[1][i]);
        assert_eq!(row[5], h.energy[i]);
        for k in 0..h.sensor_voltages.len() {
            assert_eq!(row[6 + 2 * k], h.sensor_voltages[k][i]);
            assert_eq!(row[7 + 2 * k], h.sensor_currents[k][i]);
        }
        assert_eq!(*row.last().unwrap(), h.energy_rate[i]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
