//! The structured closed-loop route (secular equation, certified disks, residues) against
//! independent references: the dense route on the paper's cases (eigenvalues, calibrated
//! gain, settling time, the whole sampled history), and first-order perturbation theory for
//! the growing modes of the mismatched law on fine meshes. (The secular kernel's own checks
//! against faer's dense eigenvalues on random pencils are its unit tests,
//! `src/numeric/secular/against_dense.rs`.)

mod common;
#[path = "common/eigen_match.rs"]
mod eigen_match;

use common::{paper_model, paper_tip_mass};
use eigen_match::compare;
use faer::c64;
use smartbeam::analysis::closed_loop::{ClosedLoop, Sign, Verdict};
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{simulate, ResponseOptions};
use smartbeam::control::{ControlLaw, Controller};
use smartbeam::element::Theory;

fn eigenvalues_with_radii(closed: &ClosedLoop) -> Vec<(c64, f64)> {
    closed
        .eigenvalues
        .iter()
        .copied()
        .zip(closed.error_bounds.iter().copied())
        .collect()
}

#[test]
fn paper_loops_match_the_dense_route_to_1e_9() {
    // (a) The two solvers on the same plant modes (dense, with shapes): to 1e-9 by |λ|.
    // (b) The whole structured pipeline (banded plant modes, refined by Rayleigh quotients
    //     where that is more accurate) against the whole dense one: the dense route's own
    //     plant frequencies carry ≈ ε λₖ/λ₁ relative error in the high modes, so the
    //     tolerance grows with (|λ|/ω₁)²; the lowest modes of both plant routes agree to
    //     ≈ 2e-9 at 200 Euler–Bernoulli elements (their conditioning, ≈ ε n⁴), so it starts
    //     at 5e-9.
    for elements in [10, 50, 200] {
        for (theory, law, gain) in [
            (Theory::Timoshenko, ControlLaw::Timoshenko, 1633.0),
            (Theory::Timoshenko, ControlLaw::EulerBernoulli, 1726.0),
            (Theory::EulerBernoulli, ControlLaw::EulerBernoulli, 1726.0),
        ] {
            let model = paper_model(theory, 10.0, elements, Some(paper_tip_mass()));
            let what = format!("{elements} elements, {theory}, {law}");
            let shapes = PlantModes::with_shapes(&model).unwrap();
            let dense = ClosedLoop::with_route(&shapes, law, gain, Route::Dense).unwrap();
            let same_plant = ClosedLoop::with_plant(&shapes, law, gain).unwrap();
            let (worst, outside) = compare(
                &dense.eigenvalues,
                &eigenvalues_with_radii(&same_plant),
                0.0,
                1e-9,
            );
            assert!(worst < 1e-9, "{what}, same plant modes: {worst:e}");
            assert!(outside <= 0.0, "{what}, same plant modes: {outside:e}");
            let structured = ClosedLoop::new(&model, law, gain).unwrap();
            let omega1 = dense.omegas[0];
            let mut used = vec![false; structured.eigenvalues.len()];
            for d in &dense.eigenvalues {
                let (k, distance) = structured
                    .eigenvalues
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !used[*k])
                    .map(|(k, s)| (k, (s - d).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                used[k] = true;
                let allowed = 5e-9 * d.norm() * (1.0 + (d.norm() / omega1).powi(2) * 1e-3);
                assert!(
                    distance <= allowed,
                    "{what}: λ = {d} moved {distance:e} > {allowed:e}"
                );
            }
            for (a, b) in [(&structured, &dense), (&same_plant, &dense)] {
                let (s, d) = (a.stability(), b.stability());
                assert_eq!(s.verdict, d.verdict, "{what}");
                assert_eq!(s.growing_modes.len(), d.growing_modes.len(), "{what}");
            }
        }
    }
}

fn calibrated(
    theory: Theory,
    law: ControlLaw,
    elements: usize,
    route: Route,
    history: bool,
) -> smartbeam::analysis::response::Simulation {
    let model = paper_model(theory, 10.0, elements, Some(paper_tip_mass()));
    let controller = Controller::new(law, None, Some(500.0), false).unwrap();
    let options = ResponseOptions {
        record_history: history,
        route,
        ..ResponseOptions::default()
    };
    simulate(&model, &controller, &options).unwrap()
}

#[test]
fn calibrated_gain_settling_time_and_history_match_the_dense_route() {
    for (theory, law, elements) in [
        (Theory::Timoshenko, ControlLaw::Timoshenko, 10),
        (Theory::EulerBernoulli, ControlLaw::EulerBernoulli, 10),
        (Theory::Timoshenko, ControlLaw::Timoshenko, 40),
    ] {
        let what = format!("{theory}, {law}, {elements} elements");
        let s = calibrated(theory, law, elements, Route::Structured, true);
        let d = calibrated(theory, law, elements, Route::Dense, true);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(s.gain, d.gain) < 1e-8,
            "{what}: gain {} vs {}",
            s.gain,
            d.gain
        );
        let (ts, td) = (s.settling_time.unwrap(), d.settling_time.unwrap());
        assert!(rel(ts, td) < 1e-8, "{what}: settling {ts} vs {td}");
        assert!(rel(s.peak_voltage, d.peak_voltage) < 1e-8, "{what}");
        // The whole history, sample by sample.
        let (hs, hd) = (&s.history, &d.history);
        assert_eq!(hs.time.len(), hd.time.len(), "{what}");
        assert!(hs.time.len() > 1000, "{what}");
        let w0 = hd.tip_deflection[0].abs();
        let v_peak = d.peak_voltage;
        let f0 = hd.energy[0];
        let worst = |a: &[f64], b: &[f64], scale: f64| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs() / scale)
                .fold(0.0, f64::max)
        };
        assert!(
            worst(&hs.tip_deflection, &hd.tip_deflection, w0) < 1e-9,
            "{what}: W"
        );
        assert!(
            worst(&hs.tip_rotation, &hd.tip_rotation, w0 / 1e-2) < 1e-9,
            "{what}: φ"
        );
        assert!(worst(&hs.voltage, &hd.voltage, v_peak) < 1e-8, "{what}: V");
        assert!(worst(&hs.energy, &hd.energy, f0) < 1e-9, "{what}: F");
    }
}

#[test]
fn fine_mesh_verdicts_and_the_mismatched_laws_growing_modes() {
    // 500 and 1000 elements: the collocated loop is asymptotically stable; under the
    // Euler–Bernoulli law the Timoshenko beam has growing modes, and each one's rate is the
    // first-order perturbation of a mode with βₖ = g bₖ cₖ < 0 (weak coupling):
    // Re λₖ ≈ −½ βₖ / (1 + xₖ²), xₖ = ωₖ Σ_{j≠k} βⱼ/(ωⱼ² − ωₖ²) (the other modes' shift).
    for elements in [500, 1000] {
        let model = paper_model(Theory::Timoshenko, 10.0, elements, Some(paper_tip_mass()));
        let collocated = ClosedLoop::new(&model, ControlLaw::Timoshenko, 1633.0).unwrap();
        let s = collocated.stability();
        assert_eq!(
            s.verdict,
            Verdict::AsymptoticallyStable,
            "{elements}: {}",
            s.describe()
        );
        assert!(
            collocated.signs.iter().all(|s| *s == Sign::Negative),
            "{elements}"
        );
        let gain = 1726.0;
        let mismatched = ClosedLoop::new(&model, ControlLaw::EulerBernoulli, gain).unwrap();
        let s = mismatched.stability();
        assert_eq!(s.verdict, Verdict::Unstable, "{elements}");
        let j1 = model.section.actuation_coefficient;
        let g = gain * j1 * j1;
        let (b, c, omegas) = (
            &mismatched.channels[0].modal_actuator,
            &mismatched.channels[0].modal_feedback,
            &mismatched.omegas,
        );
        let predicted: Vec<usize> = (0..omegas.len()).filter(|&k| b[k] * c[k] < 0.0).collect();
        // (Coupled neighbours may trade a growing mode: the count agrees to 1 %.)
        let excess = s.growing_modes.len().abs_diff(predicted.len());
        assert!(
            excess * 100 <= predicted.len(),
            "{elements}: {} growing, {} with βₖ < 0",
            s.growing_modes.len(),
            predicted.len()
        );
        let beta = |k: usize| g * b[k] * c[k];
        let mut checked = 0;
        for &k in &predicted {
            // The growing mode that left iωₖ.
            let mode = s
                .growing_modes
                .iter()
                .min_by(|x, y| {
                    (x[1] - omegas[k])
                        .abs()
                        .total_cmp(&(y[1] - omegas[k]).abs())
                })
                .unwrap();
            assert!(
                (mode[1] - omegas[k]).abs() <= 1e-2 * omegas[k],
                "{elements}: mode {k} at {} rad/s, nearest growing mode {mode:?}",
                omegas[k]
            );
            // First order only where the mode is isolated from its neighbours.
            let gap = |j: Option<usize>| {
                j.map_or(f64::INFINITY, |j: usize| (omegas[j] - omegas[k]).abs())
            };
            let isolation =
                gap(k.checked_sub(1)).min(gap(Some(k + 1).filter(|&j| j < omegas.len())));
            if isolation < 100.0 * beta(k).abs() {
                continue;
            }
            let x: f64 = omegas[k]
                * (0..omegas.len())
                    .filter(|&j| j != k)
                    .map(|j| beta(j) / ((omegas[j] - omegas[k]) * (omegas[j] + omegas[k])))
                    .sum::<f64>();
            let rate = -0.5 * beta(k) / (1.0 + x * x);
            assert!(
                (mode[0] - rate).abs() <= 0.02 * rate,
                "{elements}: mode {k}: Re λ = {} vs first order {rate}",
                mode[0]
            );
            checked += 1;
        }
        // (The high modes crowd together: only the lowest growing ones are isolated.)
        assert!(checked >= 5, "{elements}: {checked} of {}", predicted.len());
        // Exact: Σ λ = trace A = −g cᵀb.
        let trace: f64 = -(0..omegas.len()).map(beta).sum::<f64>();
        let sum: f64 = mismatched.eigenvalues.iter().map(|l| l.re).sum();
        let size: f64 = mismatched.eigenvalues.iter().map(|l| l.re.abs()).sum();
        assert!(
            (sum - trace).abs() <= 1e-9 * size,
            "{elements}: Σλ {sum} vs trace {trace}"
        );
    }
}
