//! The closed loop of several channels (decentralised collocated rate feedback, the
//! remark on partial patches after eq. 25 applied per patch): against references that do
//! not use the code's modal loop.
//!
//! - Eigenvalues: the first-order form of `M Δ″ + C Δ′ + K Δ = 0` in physical
//!   coordinates, `C = Σ_j G J1_j² D_j r_jᵀ` assembled in the test from the model's own
//!   matrices and rows, solved by faer's dense eigen-decomposition.
//! - The Lyapunov identity per channel (eq. 19 with 21b on each patch), integrated:
//!   `F(t₀) − F(t₁) = ∫ Σ_j G J1_j² (d/dt[φ(x_e,j) − φ(x_s,j)])² dt`, the rotation
//!   differences interpolated from the displacement field.
//! - Mirror symmetry: a clamped–clamped beam and its mirror image (segments reversed) have
//!   the same closed-loop spectrum.
//! - The calibrated peak is the largest over the channels: a brute-force sampling of every
//!   channel's voltage never exceeds it and reaches it on the channel reported.

mod common;

use common::two_channel;

use common::{eigenvalue_match, integrate_panels, PhysicalLoop, PhysicalResponse};
use smartbeam::analysis::closed_loop::{ClosedLoop, Verdict};
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::control::ControlLaw;
use smartbeam::Case;

#[test]
fn eigenvalues_match_the_physical_first_order_form() {
    for law in [ControlLaw::Timoshenko, ControlLaw::EulerBernoulli] {
        let theory = match law {
            ControlLaw::Timoshenko => "timoshenko",
            _ => "euler-bernoulli",
        };
        // Equal gains, and a list of one gain per channel (control.gain = [G1, G2]).
        for gains in [[2500.0f64, 2500.0], [2500.0, 700.0], [0.0, 2500.0]] {
            let list = format!("control.gain=[{},{}]", gains[0], gains[1]);
            let case = two_channel(&[&format!("beam.theory={theory}"), &list]);
            let model = case.model().unwrap();
            assert_eq!(model.channels.len(), 2);
            let gain = gains[0].max(gains[1]);
            let plant = PlantModes::with_shapes(&model).unwrap();
            let closed = ClosedLoop::with_route(&plant, law, gain, Route::Dense).unwrap();
            assert_eq!(closed.channels.len(), 2);
            // C = Σ_j G_j J1_j² D_j r_jᵀ from the model's rows and the listed gains, in the
            // first-order form [Δ; Δ′/σ] (tests/common's PhysicalLoop, balanced by σ).
            let reference = PhysicalLoop::new(&model, law, &gains, None).eigenvalues();
            // The lowest modes (|Im λ| below 50× the first frequency): the physical form's
            // M⁻¹K loses accuracy in the stiff high modes. Each matched to the nearest.
            let first = closed.omegas[0];
            // Also the damping itself (Re λ, ~ζ|λ| with ζ ~ 1e-3), which a channel paired
            // with the wrong J1 or gain would move by a large fraction.
            let (worst, worst_damping, compared) = eigenvalue_match(
                closed
                    .eigenvalues
                    .iter()
                    .filter(|x| x.im.abs() < 50.0 * first),
                &reference,
                0.0,
            );
            eprintln!(
                "{law}, G = {gains:?}: {compared} eigenvalues, worst relative difference \
             {worst:e}, of Re λ {worst_damping:e}"
            );
            assert!(compared >= 6);
            // The reference's own rounding grows with the spread of the stiff spectrum
            // (≈ ε (σ/|λ|)², σ ≈ ω_max): 3e-9 Timoshenko, 8e-8 Euler–Bernoulli measured.
            assert!(worst < 1e-6, "{law}: {worst:e}");
            assert!(worst_damping < 1e-5, "{law}: {worst_damping:e}");
            assert_eq!(closed.stability().verdict, Verdict::AsymptoticallyStable);
        }
    }
}

#[test]
fn energy_lost_is_the_sum_over_channels_of_the_dissipation_integrals() {
    let model = two_channel(&[]).model().unwrap();
    let gain = 2500.0;
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed =
        ClosedLoop::with_route(&plant, ControlLaw::Timoshenko, gain, Route::Dense).unwrap();
    let response = PhysicalResponse::new(&model, &plant, &closed, 0.05);
    let energy_at = |t: f64| response.energy(t);
    let per_channel = |t: f64| -> Vec<f64> {
        let (_, v) = response.state(t);
        model
            .channels
            .iter()
            .map(|ch| {
                let rate =
                    model.state_at(ch.end, &v).rotation - model.state_at(ch.start, &v).rotation;
                gain * ch.actuation_coefficient.powi(2) * rate * rate
            })
            .collect()
    };
    let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
    let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
    let (windows, mut worst) = (4, 0.0f64);
    let mut shares = [0.0; 2];
    for w in 0..windows {
        let (t0, t1) = (
            0.5 * period * w as f64 / windows as f64,
            0.5 * period * (w + 1) as f64 / windows as f64,
        );
        let panels = ((t1 - t0) / (shortest / 3.0)).ceil() as usize;
        let integral = integrate_panels(t0, t1, panels, 2, per_channel);
        let lost = energy_at(t0) - energy_at(t1);
        assert!(lost > 0.0);
        shares[0] += integral[0];
        shares[1] += integral[1];
        worst = worst.max((lost - integral[0] - integral[1]).abs() / lost);
    }
    eprintln!(
        "energy identity over the channels: worst relative misfit {worst:e}; dissipated by \
         channel 1 {:e} J, by channel 2 {:e} J",
        shares[0], shares[1]
    );
    // Both channels dissipate (each identity term is there, not only the sum).
    assert!(shares[0] > 0.01 * shares[1] && shares[1] > 0.01 * shares[0]);
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn a_mirrored_clamped_clamped_beam_has_the_same_spectrum() {
    // Segments of cases/two-channel.toml: patched 0.3 (root), bare 0.2, patched 0.3
    // (outer), bare 0.2. Its mirror image: bare 0.2, patched 0.3, bare 0.2, patched 0.3.
    let base = ["beam.right=clamped", "control.gain=2500"];
    let original = two_channel(&base);
    let mut sets: Vec<&str> = base.to_vec();
    sets.extend([
        "beam.segments[0].laminate=bare",
        "beam.segments[0].patch=none",
        "beam.segments[0].fraction=0.2",
        "beam.segments[0].elements=4",
        "beam.segments[1].laminate=patched",
        "beam.segments[1].patch=outer",
        "beam.segments[1].fraction=0.3",
        "beam.segments[1].elements=6",
        "beam.segments[2].laminate=bare",
        "beam.segments[2].patch=none",
        "beam.segments[2].fraction=0.2",
        "beam.segments[2].elements=4",
        "beam.segments[3].laminate=patched",
        "beam.segments[3].patch=root",
        "beam.segments[3].elements=6",
    ]);
    let mirrored = two_channel(&sets);
    let spectrum = |case: &Case| {
        let run = case.stability().unwrap();
        let mut v = run.stability.eigenvalues.clone();
        v.sort_by(|a, b| (a[1], a[0]).partial_cmp(&(b[1], b[0])).unwrap());
        v
    };
    let (a, b) = (spectrum(&original), spectrum(&mirrored));
    assert_eq!(a.len(), b.len());
    let mut worst: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        let scale = x[0].hypot(x[1]);
        worst = worst.max((x[0] - y[0]).hypot(x[1] - y[1]) / scale);
    }
    eprintln!("mirror: worst relative eigenvalue difference {worst:e}");
    assert!(worst < 1e-9, "{worst:e}");
    assert_eq!(
        original.stability().unwrap().stability.verdict,
        Verdict::AsymptoticallyStable
    );
}

#[test]
fn the_calibrated_peak_is_the_largest_over_the_channels() {
    let case = two_channel(&[]);
    let run = case.simulate_into(None).unwrap();
    let limit = 500.0;
    assert!(
        (run.peak_voltage - limit).abs() < 1e-6 * limit,
        "{}",
        run.peak_voltage
    );
    let channel = run
        .peak_voltage_channel
        .expect("several channels name the channel");
    // Brute force: every channel's V_j(t) sampled densely over the initial transient
    // (where the peak is: the loop settles, the envelope decays).
    let model = case.model().unwrap();
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed =
        ClosedLoop::with_route(&plant, ControlLaw::Timoshenko, run.gain, Route::Dense).unwrap();
    let c = PhysicalResponse::new(&model, &plant, &closed, 0.05).coordinates;
    let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
    let end = 4.0 * run.peak_voltage_time.max(shortest);
    let samples = ((end / (shortest / 40.0)).ceil() as usize).min(400_000);
    let mut maxima = vec![0.0f64; closed.channels.len()];
    for (j, h) in closed.voltage_outputs().iter().enumerate() {
        for i in 0..=samples {
            let t = end * i as f64 / samples as f64;
            let z = closed.state_at(&c, t);
            let v: f64 = h.iter().zip(&z).map(|(a, b)| a * b).sum();
            maxima[j] = maxima[j].max(v.abs());
        }
    }
    eprintln!(
        "sampled channel peaks {maxima:?} V; reported {} V on channel {channel}",
        run.peak_voltage
    );
    for m in &maxima {
        assert!(*m <= run.peak_voltage * (1.0 + 1e-9), "{maxima:?}");
    }
    assert!(maxima[channel - 1] > 0.999 * run.peak_voltage, "{maxima:?}");
}
