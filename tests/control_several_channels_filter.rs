//! An amplifier filter on a beam of several channels: one low-pass per channel between its
//! commanded and its applied voltage. Checked against the loop assembled in physical
//! coordinates from the model's own matrices and rows (`tests/common`'s `PhysicalLoop`:
//! `M Δ″ + K Δ = Σ D_j J1_j V_j`, each `V_j` the filter's output of
//! `−G_j J1_j (r_j·Δ′)`), which does not use the code's modal loop:
//!
//! - the closed-loop eigenvalues, first order and Butterworth, equal and unequal gains;
//! - the response from the paper's initial state: every channel's applied voltage and the
//!   tip deflection at sampled times, from the reference's own eigen-decomposition;
//! - the energy identity with the applied voltages, `F(t₁) − F(t₀) = ∫ Σ_j J1_j V_j
//!   (D_j·Δ′) dt`, on the code's response;
//! - the calibration's lower bound: proven for the first-order filter (and checked), not
//!   given for the Butterworth filter, whose loop is not passive.

mod common;

use common::two_channel;

use common::{eigenvalue_match, integrate_panels, PhysicalLoop, PhysicalResponse};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{calibrate_gain, peak_voltage};
use smartbeam::control::ControlLaw;
use smartbeam::Case;

const BANDWIDTH: f64 = 2e4; // Hz

/// The case, its dense plant with the filter, and the code's dense loop at `gains`.
fn filtered(order: usize, gains: [f64; 2]) -> (Case, PlantModes, ClosedLoop) {
    let case = two_channel(&[
        &format!("control.bandwidth={BANDWIDTH}"),
        &format!("control.filter_order={order}"),
        &format!("control.gain=[{},{}]", gains[0], gains[1]),
    ]);
    let model = case.model().unwrap();
    let plant = PlantModes::with_shapes(&model)
        .unwrap()
        .with_dynamics(&case.response.dynamics)
        .unwrap();
    let top = gains[0].max(gains[1]);
    let closed = ClosedLoop::with_route(&plant, ControlLaw::Timoshenko, top, Route::Dense).unwrap();
    (case, plant, closed)
}

#[test]
fn eigenvalues_match_the_physical_loop_with_filters() {
    let cutoff = 2.0 * std::f64::consts::PI * BANDWIDTH;
    for order in [1, 2] {
        for gains in [[2500.0, 2500.0], [3000.0, 800.0]] {
            let (case, _, closed) = filtered(order, gains);
            let model = case.model().unwrap();
            assert_eq!(
                closed.eigenvalues.len(),
                2 * closed.modes_count() + 2 * order
            );
            let reference = PhysicalLoop::new(
                &model,
                ControlLaw::Timoshenko,
                &gains,
                Some((order, cutoff)),
            )
            .eigenvalues();
            // Modes below 50× the first frequency and the filters' (|λ| ~ ω_c): the
            // physical form's M⁻¹K loses accuracy in the stiff high modes.
            let limit = (50.0 * closed.omegas[0]).max(3.0 * cutoff);
            let (worst, worst_re, compared) = eigenvalue_match(
                closed.eigenvalues.iter().filter(|x| x.norm() < limit),
                &reference,
                1e-3,
            );
            eprintln!(
                "order {order}, G = {gains:?}: {compared} eigenvalues, worst relative \
                 difference {worst:e}, of Re λ {worst_re:e}; verdict {:?}",
                closed.stability().verdict
            );
            assert!(compared >= 8);
            assert!(worst < 1e-7, "order {order}: {worst:e}");
            assert!(worst_re < 1e-5, "order {order}: {worst_re:e}");
        }
    }
}

#[test]
fn response_matches_the_physical_loop_with_filters() {
    let cutoff = 2.0 * std::f64::consts::PI * BANDWIDTH;
    for order in [1, 2] {
        let gains = [3000.0, 800.0];
        let (case, plant, closed) = filtered(order, gains);
        let model = case.model().unwrap();
        let code = PhysicalResponse::new(&model, &plant, &closed, 0.05);
        // The reference's response: x(t) = U e^{Λt} U⁻¹ x₀ from its own decomposition.
        let reference = PhysicalLoop::new(
            &model,
            ControlLaw::Timoshenko,
            &gains,
            Some((order, cutoff)),
        );
        let (d0, v0) = smartbeam::analysis::response::initial_state(&model, 0.05).unwrap();
        let x0 = reference.state(&d0, &v0);
        let eigen = faer::linalg::solvers::Eigen::new_from_real(reference.a.as_ref()).unwrap();
        let u = eigen.U().to_owned();
        let size = x0.len();
        let rhs = Mat::<c64>::from_fn(size, 1, |i, _| c64::new(x0[i], 0.0));
        let weights = u.partial_piv_lu().solve(&rhs);
        let state_at = |t: f64| -> Vec<f64> {
            let mut x = vec![0.0; size];
            for k in 0..size {
                let e = weights[(k, 0)] * (eigen.S()[k] * t).exp();
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi += (u[(i, k)] * e).re;
                }
            }
            x
        };
        let voltages = closed.voltage_outputs();
        let first_period = 2.0 * std::f64::consts::PI / closed.omegas[0];
        let (mut worst_v, mut scale_v, mut worst_w) = (0.0f64, 0.0f64, 0.0f64);
        for i in 1..=200 {
            let t = 4.0 * first_period * i as f64 / 200.0;
            let z = closed.state_at(&code.coordinates, t);
            let x = state_at(t);
            for (j, h) in voltages.iter().enumerate() {
                let v: f64 = h.iter().zip(&z).map(|(a, b)| a * b).sum();
                let r = reference.voltage(&x, j);
                worst_v = worst_v.max((v - r).abs());
                scale_v = scale_v.max(r.abs());
            }
            let (d, _) = code.state(t);
            let w = smartbeam::model::dot(&model.tip_deflection_row, &d);
            let w_ref = smartbeam::model::dot(&model.tip_deflection_row, &x[..model.dofs()]);
            worst_w = worst_w.max((w - w_ref).abs() / (0.05 * model.length));
        }
        eprintln!(
            "order {order}: applied voltages differ by {worst_v:e} V of {scale_v:e} V; tip \
             deflection by {worst_w:e} of W(L,0)"
        );
        assert!(worst_v < 1e-6 * scale_v, "{worst_v:e} of {scale_v:e}");
        assert!(worst_w < 1e-6, "{worst_w:e}");
    }
}

#[test]
fn energy_identity_with_applied_voltages() {
    for order in [1, 2] {
        let gains = [3000.0, 800.0];
        let (case, plant, closed) = filtered(order, gains);
        let model = case.model().unwrap();
        let code = PhysicalResponse::new(&model, &plant, &closed, 0.05);
        let voltages = closed.voltage_outputs();
        // Σ_j J1_j V_j (D_j·Δ′) with D_j from the model's rows and V_j the loop's output.
        let power = |t: f64| -> Vec<f64> {
            let z = closed.state_at(&code.coordinates, t);
            let (_, rate) = code.state(t);
            vec![model
                .channels
                .iter()
                .zip(&voltages)
                .map(|(c, h)| {
                    let v: f64 = h.iter().zip(&z).map(|(a, b)| a * b).sum();
                    c.actuation_coefficient * v * smartbeam::model::dot(&c.actuator, &rate)
                })
                .sum()]
        };
        let first_period = 2.0 * std::f64::consts::PI / closed.omegas[0];
        let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
        let (t0, t1) = (0.0, 2.0 * first_period);
        let panels = ((t1 - t0) / shortest).ceil() as usize * 2;
        let work = integrate_panels(t0, t1, panels, 1, power)[0];
        let change = code.energy(t1) - code.energy(t0);
        let f0 = code.energy(t0);
        eprintln!(
            "order {order}: F(t1) − F(t0) = {change:e} J, ∫ Σ J1 V (D·Δ′) dt = {work:e} J; \
             difference {:e} of F(0)",
            (change - work).abs() / f0
        );
        assert!(change < 0.0);
        assert!((change - work).abs() < 1e-8 * f0);
    }
}

#[test]
fn lower_bound_only_for_a_passive_filter() {
    for order in [1, 2] {
        let case = two_channel(&[
            &format!("control.bandwidth={BANDWIDTH}"),
            &format!("control.filter_order={order}"),
        ]);
        let model = case.model().unwrap();
        let cal = calibrate_gain(&model, ControlLaw::Timoshenko, 500.0, &case.response).unwrap();
        eprintln!(
            "order {order}: G = {:e}, lower bound {:?}",
            cal.gain, cal.lower_bound
        );
        match order {
            1 => {
                let lower = cal.lower_bound.expect("a first-order filter is passive");
                let (p, _) =
                    peak_voltage(&model, ControlLaw::Timoshenko, lower, &case.response).unwrap();
                assert!(lower < cal.gain && p < 500.0, "{lower}: {p} V");
            }
            _ => assert!(cal.lower_bound.is_none()),
        }
    }
}

#[test]
fn history_energy_rate_is_the_rate_of_the_energy_behind_filters() {
    // dF/dt in the history (the applied voltages' power) against the central difference of
    // its own F(t), which comes from the state, not from the voltages: before this was
    // checked, a filtered loop's history reported the commanded power instead.
    for (case, label) in [
        (
            two_channel(&["control.bandwidth=2e4", "control.gain=[3000,800]"]),
            "two channels",
        ),
        (
            Case::from_toml(
                &std::fs::read_to_string(
                    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper.toml"),
                )
                .unwrap(),
                "paper.toml",
            )
            .unwrap()
            .with_set("test", &["control.bandwidth=2e4".into()])
            .unwrap(),
            "one channel",
        ),
    ] {
        let step = 2e-8;
        let case = case
            .with_set(
                "test",
                &[
                    format!("simulation.output_step={step}"),
                    "simulation.end_time=2e-4".into(),
                ],
            )
            .unwrap();
        let run = case.simulate().unwrap();
        let h = &run.history;
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for i in 1..h.time.len() - 1 {
            let difference = (h.energy[i + 1] - h.energy[i - 1]) / (h.time[i + 1] - h.time[i - 1]);
            worst = worst.max((difference - h.energy_rate[i]).abs());
            scale = scale.max(h.energy_rate[i].abs());
        }
        eprintln!("{label}: dF/dt against the difference of F: {worst:e} W of {scale:e} W");
        assert!(worst < 1e-3 * scale, "{label}: {worst:e} of {scale:e}");
    }
}

#[test]
fn the_history_of_an_explosive_loop_stays_finite() {
    // A Butterworth amplifier at 1 MHz drives the patched beam unstable at its calibrated
    // gain (Re λ ≈ 1.7e4 1/s): over the 200 first-mode periods an unsettled loop is shown for,
    // its response would overflow (e^1000); the window stops where it has grown 1e100-fold.
    let case = common::case_file_with(
        "patched-beam.toml",
        &["control.bandwidth=1e6", "control.filter_order=2"],
    );
    let run = case.simulate().unwrap();
    assert_eq!(
        run.stability.verdict,
        smartbeam::analysis::closed_loop::Verdict::Unstable
    );
    let h = &run.history;
    let growth = run.stability.max_real_part * h.time.last().unwrap();
    eprintln!(
        "shown until {:e} s: growth e^{growth:.1}, largest |W| {:e} m",
        h.time.last().unwrap(),
        h.tip_deflection.iter().fold(0.0f64, |a, w| a.max(w.abs()))
    );
    assert!(growth <= 1e100f64.ln() * (1.0 + 1e-9));
    for series in [
        &h.tip_deflection,
        &h.tip_rotation,
        &h.voltage,
        &h.energy,
        &h.energy_rate,
    ] {
        assert!(series.iter().all(|v| v.is_finite()));
    }
}
