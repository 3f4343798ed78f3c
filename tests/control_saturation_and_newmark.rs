//! Reference: (1) the exact linear solution (eigen-decomposition) of the same loop, against
//! which the Newmark average-acceleration integrator used for saturated loops must converge
//! at its order 2 (Hughes, *The Finite Element Method*, §9.1: trapezoidal rule, second-order
//! accurate); (2) the definition of saturation: |V(t)| ≤ limit at all times; (3) with a
//! collocated law the clipped feedback still dissipates (`J1 V φ̇ ≤ 0`), so the loop settles.

mod common;

use common::{log_log_slope, paper_model, paper_tip_mass};
use smartbeam::analysis::response::{simulate, Method, ResponseOptions};
use smartbeam::control::{ControlLaw, Controller, Gain};
use smartbeam::element::Theory;

fn first_period(theory: Theory) -> f64 {
    let model = paper_model(theory, 10.0, 10, Some(paper_tip_mass()));
    let w = smartbeam::analysis::modal::modal(&model, 0)
        .unwrap()
        .angular_frequencies[0];
    2.0 * std::f64::consts::PI / w
}

#[test]
fn newmark_converges_to_the_exact_linear_response_at_second_order() {
    let theory = Theory::Timoshenko;
    let model = paper_model(theory, 10.0, 10, Some(paper_tip_mass()));
    let period = first_period(theory);
    let output_step = period / 40.0;
    let exact = simulate(
        &model,
        &Controller {
            law: ControlLaw::Timoshenko,
            gain: Gain::Fixed(1600.0),
            saturation: None,
        },
        &ResponseOptions {
            end_time: Some(3.0 * period),
            output_step: Some(output_step),
            record_history: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(exact.method, Method::Exact);
    let scale = exact
        .history
        .tip_deflection
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    let mut errors = Vec::new();
    let mut steps = Vec::new();
    for substeps in [800.0, 1600.0, 3200.0] {
        let dt = output_step / substeps;
        let newmark = simulate(
            &model,
            // A clip level no voltage reaches: the loop stays linear.
            &Controller {
                law: ControlLaw::Timoshenko,
                gain: Gain::Fixed(1600.0),
                saturation: Some(1e12),
            },
            &ResponseOptions {
                end_time: Some(3.0 * period),
                output_step: Some(output_step),
                time_step: Some(dt),
                record_history: true,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(newmark.method, Method::Newmark);
        assert_eq!(newmark.history.time.len(), exact.history.time.len());
        let error = newmark
            .history
            .tip_deflection
            .iter()
            .zip(&exact.history.tip_deflection)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        errors.push(error / scale);
        steps.push(dt);
    }
    let rate = log_log_slope(&steps, &errors);
    assert!((rate - 2.0).abs() < 0.3, "rate {rate}, errors {errors:?}");
    assert!(errors[2] < 1e-5, "{errors:?}");
}

#[test]
fn saturated_voltage_never_exceeds_the_limit_and_the_loop_settles() {
    let theory = Theory::Timoshenko;
    let model = paper_model(theory, 10.0, 10, Some(paper_tip_mass()));
    let limit = 500.0;
    let controller =
        Controller::new(ControlLaw::Timoshenko, Some(8000.0), Some(limit), true).unwrap();
    let sim = simulate(
        &model,
        &controller,
        &ResponseOptions {
            record_history: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(sim.method, Method::Newmark);
    assert!(sim
        .history
        .voltage
        .iter()
        .all(|v| v.abs() <= limit * (1.0 + 1e-12)));
    assert!(sim.peak_voltage <= limit * (1.0 + 1e-12));
    assert!(
        (sim.peak_voltage - limit).abs() < 1e-9 * limit,
        "a gain this high saturates"
    );
    assert!(
        sim.settling_time.is_some(),
        "collocated clipped feedback still dissipates"
    );
    // Energy never increases (the clipped law is still dissipative).
    let e = &sim.history.energy;
    assert!(e.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)));
}

#[test]
fn the_default_step_for_the_carrying_modes_matches_a_step_that_resolves_every_mode() {
    // The default Newmark step resolves the modes that carry the energy (energy-weighted
    // period error ≤ 1e-4), not the shortest FE period; against a step of 1/20 of the
    // shortest period (the former default) on a saturating loop, 40 elements: the same
    // settling time and tip-deflection history to well within the settling band.
    let model = paper_model(Theory::Timoshenko, 10.0, 40, Some(paper_tip_mass()));
    let controller = Controller {
        law: ControlLaw::Timoshenko,
        gain: Gain::Fixed(3000.0),
        saturation: Some(500.0),
    };
    let omegas = smartbeam::analysis::modal::modal(&model, 0)
        .unwrap()
        .angular_frequencies;
    let shortest = 2.0 * std::f64::consts::PI / omegas.last().unwrap();
    let run = |time_step: Option<f64>| {
        simulate(
            &model,
            &controller,
            &ResponseOptions {
                time_step,
                record_history: true,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (default, fine) = (run(None), run(Some(shortest / 20.0)));
    assert_eq!(default.method, Method::Newmark);
    let (ts, tf) = (default.settling_time.unwrap(), fine.settling_time.unwrap());
    assert!((ts - tf).abs() <= 1e-3 * tf, "settling {ts} vs {tf}");
    assert_eq!(default.peak_voltage, 500.0);
    assert_eq!(fine.peak_voltage, 500.0);
    let w0 = fine.history.tip_deflection[0].abs();
    let n = default.history.time.len().min(fine.history.time.len());
    assert!(n > 100);
    let worst = (0..n)
        .map(|i| (default.history.tip_deflection[i] - fine.history.tip_deflection[i]).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 2e-3 * w0, "W differs by {worst:e} of {w0:e}");
}
