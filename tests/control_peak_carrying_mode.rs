//! Which closed-loop mode carries the calibrated 500 V peak, against the section's own
//! shear cut-off `√(kGA/I3)/2π`, independent of the FE model: for the paper's Timoshenko
//! beam the early peak (about 0.12 ms) sits on a crest of a mode of the shear spectrum,
//! above the cut-off.

mod common;

use common::{paper_model, paper_section, paper_tip_mass};
use smartbeam::analysis::response::{simulate, ResponseOptions};
use smartbeam::control::{ControlLaw, Controller};
use smartbeam::element::Theory;

fn calibrated(theory: Theory) -> smartbeam::analysis::response::Simulation {
    let model = paper_model(theory, 10.0, 10, Some(paper_tip_mass()));
    let law = match theory {
        Theory::Timoshenko => ControlLaw::Timoshenko,
        Theory::EulerBernoulli => ControlLaw::EulerBernoulli,
    };
    let controller = Controller::new(law, None, Some(500.0), false).unwrap();
    let options = ResponseOptions {
        record_history: false,
        ..ResponseOptions::default()
    };
    simulate(&model, &controller, &options).unwrap()
}

#[test]
fn the_timoshenko_peak_sits_on_a_crest_of_the_shear_spectrum() {
    let section = paper_section();
    let cut_off =
        (section.shear_stiffness / section.rotary_inertia).sqrt() / (2.0 * std::f64::consts::PI);
    // the figure for the paper's stack
    assert!((cut_off - 308e3).abs() < 5e3, "cut-off {cut_off:e} Hz");
    let sim = calibrated(Theory::Timoshenko);
    let frequency = sim.peak_voltage_frequency.unwrap();
    assert!(
        (1.0e-4..1.5e-4).contains(&sim.peak_voltage_time),
        "peak at {:e} s",
        sim.peak_voltage_time
    );
    assert!(
        frequency > cut_off,
        "{frequency:e} Hz vs cut-off {cut_off:e} Hz"
    );
    // it is the frequency of one of the loop's eigenvalues
    let matches =
        sim.stability.eigenvalues.iter().any(|l| {
            (l[1].abs() / (2.0 * std::f64::consts::PI) - frequency).abs() <= 1e-9 * frequency
        });
    assert!(matches, "{frequency:e} Hz is no closed-loop frequency");
}
