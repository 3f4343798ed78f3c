//! `control.calibrate = "per-channel"`: a gain per channel such that every channel's own
//! peak voltage equals the limit. Checked against references that do not use the
//! calibration's search:
//!
//! - every channel's voltage `V_j = −G_j J1_j (r_j · Δ′)` sampled densely from the
//!   physical displacement rate (the model's own rows, not the loop's modal outputs) reaches
//!   the limit and never exceeds it;
//! - along the ray of the gains found, a geometric scan (ratio 1.02) from the calibration's
//!   proven lower bound up finds no smaller multiple of the gains whose largest peak
//!   reaches the limit (what "the first crossing" means here);
//! - the gains differ from the common calibration's (the quieter channel gets more), the
//!   loop stays certified asymptotically stable, and a beam of one channel gets the common
//!   calibration bit for bit.

mod common;

use common::two_channel;

use common::{run_smartbeam, PhysicalResponse};
use smartbeam::analysis::closed_loop::{ClosedLoop, Verdict};
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{peak_voltage, CALIBRATION_TOLERANCE};
use smartbeam::control::ControlLaw;
use smartbeam::Case;

fn case_file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

const LIMIT: f64 = 500.0;

/// The per-channel run of the two-channel case (of `theory`, under the law designed for
/// it), checked against sampling and the ray scan.
fn check(theory: &str) {
    let law = if theory == "timoshenko" {
        ControlLaw::Timoshenko
    } else {
        ControlLaw::EulerBernoulli
    };
    let theory_set = format!("beam.theory={theory}");
    let law_set = format!("control.law={}", law.key());
    let common_case = two_channel(&[&theory_set, &law_set]);
    let case = two_channel(&[&theory_set, &law_set, "control.calibrate=per-channel"]);
    let common = common_case.simulate_into(None).unwrap();
    let run = case.simulate_into(None).unwrap();
    let gains = run.channel_gains.clone();
    assert_eq!(gains.len(), 2);
    eprintln!(
        "{theory}: common G = {:.6e} (peaks {:?} V); per channel G_j = {gains:?} (peaks {:?} V)",
        common.gain, common.channel_peak_voltages, run.channel_peak_voltages
    );
    // Every channel at the limit, to the calibration's tolerance, and the gains moved: the
    // common calibration leaves one channel below the limit.
    for p in &run.channel_peak_voltages {
        assert!((p - LIMIT).abs() <= CALIBRATION_TOLERANCE * LIMIT, "{p}");
    }
    let quiet = common
        .channel_peak_voltages
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert!(common.channel_peak_voltages[quiet] < 0.99 * LIMIT);
    assert!(gains[quiet] > 1.01 * common.gain, "{gains:?}");
    assert_eq!(run.stability.verdict, Verdict::AsymptoticallyStable);

    // Brute force: V_j(t) = −G_j J1_j r_j·Δ′(t) from the physical rates, sampled at 1/64 of
    // the shortest period over four first-mode periods past the peak.
    let mut model = case.model().unwrap();
    let top = gains.iter().copied().fold(0.0, f64::max);
    for (c, g) in model.channels.iter_mut().zip(&gains) {
        c.gain_ratio = g / top;
    }
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed = ClosedLoop::with_route(&plant, law, top, Route::Dense).unwrap();
    let physical = PhysicalResponse::new(&model, &plant, &closed, 0.05);
    let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
    let first = 2.0 * std::f64::consts::PI / closed.omegas[0];
    let end = run.peak_voltage_time + 4.0 * first;
    let samples = (end / (shortest / 64.0)).ceil() as usize;
    let rows: Vec<Vec<f64>> = model
        .channels
        .iter()
        .map(|c| law.channel_feedback_row(c).unwrap())
        .collect();
    let mut maxima = [0.0f64; 2];
    for i in 0..=samples {
        let t = end * i as f64 / samples as f64;
        let (_, rate) = physical.state(t);
        for j in 0..2 {
            let c = &model.channels[j];
            let v = -gains[j]
                * c.actuation_coefficient
                * rows[j].iter().zip(&rate).map(|(a, b)| a * b).sum::<f64>();
            maxima[j] = maxima[j].max(v.abs());
        }
    }
    eprintln!(
        "{theory}: sampled channel peaks {maxima:?} V over [0, {end:.3e}] s ({samples} samples)"
    );
    for (m, p) in maxima.iter().zip(&run.channel_peak_voltages) {
        assert!(*m <= p * (1.0 + 1e-8), "{maxima:?}");
        assert!(*m >= 0.999 * p, "{maxima:?}");
    }

    // The ray: no smaller multiple t·G_j (t < 1) reaches the limit on any channel.
    let lower = case
        .stability()
        .unwrap()
        .gain
        .calibration
        .as_ref()
        .and_then(|c| c.lower_bound);
    let start = lower.expect("collocated channels have the energy bound") / top;
    let (mut t, mut scanned, mut worst) = (start, 0, 0.0f64);
    while t < 1.0 / 1.02 {
        let (peak, _) = peak_voltage(&model, law, t * top, &case.response).unwrap();
        worst = worst.max(peak / LIMIT);
        assert!(peak < LIMIT, "t = {t}: {peak} V");
        t *= 1.02;
        scanned += 1;
    }
    eprintln!("{theory}: ray scan of {scanned} gains from {start:.3e} × G: largest peak {worst:.6} × limit");
}

#[test]
fn timoshenko_channels_each_reach_the_limit() {
    check("timoshenko");
}

#[test]
fn euler_bernoulli_channels_each_reach_the_limit() {
    check("euler-bernoulli");
}

#[test]
fn one_channel_is_the_common_calibration() {
    let text = std::fs::read_to_string(case_file("paper.toml")).unwrap();
    let common = Case::from_toml(&text, "paper.toml").unwrap();
    let each = common
        .with_set("test", &["control.calibrate=per-channel".into()])
        .unwrap();
    let (a, b) = (
        common.simulate_into(None).unwrap(),
        each.simulate_into(None).unwrap(),
    );
    assert_eq!(a.gain.to_bits(), b.gain.to_bits());
    assert_eq!(a.peak_voltage.to_bits(), b.peak_voltage.to_bits());
    assert!(b.channel_gains.is_empty());
}

#[test]
fn per_channel_needs_a_voltage_limit() {
    let text = std::fs::read_to_string(case_file("two-channel.toml"))
        .unwrap()
        .replace(
            "voltage_limit = 500.0",
            "gain = 2000.0\ncalibrate = \"per-channel\"",
        );
    let dir = common::scratch_dir("per-channel", "fixed-gain");
    let path = dir.join("fixed.toml");
    std::fs::write(&path, &text).unwrap();
    let out = run_smartbeam(&["simulate", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("{stderr}");
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("control.calibrate"), "{stderr}");
    assert!(stderr.contains("fixed.toml"), "{stderr}");
}
