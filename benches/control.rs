//! One calibrated closed-loop case of the paper (10 elements, L/h = 10, tip sphere):
//! gain calibration to 500 V, exact response, peak voltage, 2 % settling time and stability.
//! Results are recorded in `benches/README.md`.

use divan::Bencher;
use smartbeam::analysis::response::{calibrate_gain, simulate};
use smartbeam::Case;

fn main() {
    divan::main();
}

fn paper_case(theory: &str) -> Case {
    let text = include_str!("../cases/paper.toml");
    Case::from_toml(text, "cases/paper.toml")
        .unwrap()
        .with_set("--set", &[format!("beam.theory={theory}")])
        .unwrap()
}

/// Calibration + response summary (peak, settling time, eigenvalues); no time histories.
#[divan::bench(args = ["timoshenko", "euler-bernoulli"], sample_count = 20)]
fn calibrated_case(bencher: Bencher, theory: &str) {
    let case = paper_case(theory);
    let model = case.model().unwrap();
    let mut options = case.response;
    options.record_history = false;
    bencher.bench(|| simulate(&model, &case.controller, &options).unwrap());
}

/// The same with the sampled time histories of `response.csv` (40 points per period).
#[divan::bench(args = ["timoshenko"], sample_count = 10)]
fn calibrated_case_with_history(bencher: Bencher, theory: &str) {
    let case = paper_case(theory);
    let model = case.model().unwrap();
    bencher.bench(|| simulate(&model, &case.controller, &case.response).unwrap());
}

/// The calibration alone.
#[divan::bench(args = ["timoshenko"], sample_count = 20)]
fn calibration(bencher: Bencher, theory: &str) {
    let case = paper_case(theory);
    let model = case.model().unwrap();
    bencher.bench(|| calibrate_gain(&model, case.controller.law, 500.0, &case.response).unwrap());
}

fn two_channel_case(sets: &[&str]) -> Case {
    let text = include_str!("../cases/two-channel.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::from_toml(text, "cases/two-channel.toml").unwrap();
    if sets.is_empty() {
        return case;
    }
    case.with_set("--set", &sets).unwrap()
}

/// A beam of two channels (`cases/two-channel.toml`, 20 elements, dense route): the common
/// calibration (one G, the louder channel at 500 V) side by side with the per-channel one
/// (every channel at 500 V), each with the response summary.
#[divan::bench(args = ["common", "per-channel"], sample_count = 10)]
fn two_channel_calibration(bencher: Bencher, calibrate: &str) {
    let case = two_channel_case(&[&format!("control.calibrate={calibrate}")]);
    let model = case.model().unwrap();
    let mut options = case.response;
    options.record_history = false;
    bencher.bench(|| simulate(&model, &case.controller, &options).unwrap());
}
