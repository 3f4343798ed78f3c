//! Reference: the paper's gain rule (Numerical simulation): G such that the largest actuator
//! voltage during the response is 500 V. Test goal: the calibrated peak equals the limit to
//! 1e-4, the peak is the true maximum of the continuous signal (checked against an
//! independent brute-force sampling at 64 points per period of the fastest plant mode), and
//! the gain is the smallest one reaching the limit.

mod common;

use common::{paper_model, paper_tip_mass};
use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{calibrate_gain, initial_state, peak_voltage, ResponseOptions};
use smartbeam::control::ControlLaw;
use smartbeam::element::Theory;
use smartbeam::model::dot;

#[test]
fn calibration_hits_the_voltage_limit_on_the_continuous_response() {
    let options = ResponseOptions::default();
    for (theory, tip) in [
        (Theory::Timoshenko, Some(paper_tip_mass())),
        (Theory::EulerBernoulli, None),
        (Theory::Timoshenko, None),
    ] {
        let model = paper_model(theory, 10.0, 10, tip);
        let law = ControlLaw::designed_for(theory);
        let cal = calibrate_gain(&model, law, 500.0, &options).unwrap();
        assert!(
            (cal.peak_voltage - 500.0).abs() <= 1e-4 * 500.0,
            "{theory}: {}",
            cal.peak_voltage
        );
        // Independent check: brute-force samples of V = −G J1 φ̇(L) from the physical state.
        let plant = PlantModes::with_shapes(&model).unwrap();
        let closed = ClosedLoop::with_plant(&plant, law, cal.gain).unwrap();
        let (d0, v0) = initial_state(&model, 0.05).unwrap();
        let (c, _) = closed.initial_coordinates(&plant.modal_state(&model, &d0, &v0).unwrap());
        let row = law.feedback_row(&model).unwrap();
        let j1 = model.section.actuation_coefficient;
        let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
        let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
        let step = shortest / 64.0;
        let mut sampled: f64 = 0.0;
        let mut t = 0.0;
        while t < 1.5 * period {
            let (_, v) = plant.physical_state(&closed.state_at(&c, t)).unwrap();
            sampled = sampled.max((-cal.gain * j1 * dot(&row, &v)).abs());
            t += step;
        }
        let (peak, _) = peak_voltage(&model, law, cal.gain, &options).unwrap();
        assert!(
            sampled <= peak * (1.0 + 1e-9),
            "{theory}: a sample {sampled} exceeds the peak {peak}"
        );
        assert!(
            sampled >= peak * (1.0 - 2e-3),
            "{theory}: samples {sampled} far below the peak {peak}"
        );
        // Smallest gain: just below it the peak is below the limit.
        let (below, _) = peak_voltage(&model, law, 0.999 * cal.gain, &options).unwrap();
        assert!(below < 500.0);
    }
}
