//! Reference: the paper's Lyapunov argument (eqs. 17–21) for a patch over part of the span
//! (the remark on partial patches after eq. 25). With the moment `M^a = J1 V` acting at the
//! patch ends `x_s`, `x_e` the generalised force is `D M^a` with `D·Δ = φ(x_e) − φ(x_s)`,
//! so the power of the actuator is `M^a d/dt[φ(x_e) − φ(x_s)]`, and the law
//! `V = −G J1 d/dt[φ(x_e) − φ(x_s)]` (21b on the patch) gives
//!
//!   dF/dt = −G J1² (d/dt[φ(x_e) − φ(x_s)])² ≤ 0,
//!
//! with `J1` of the patch's laminate. Euler–Bernoulli: the same with `φ = −W′` (21a).
//!
//! Test goals, on `cases/patched-beam.toml` (bare 0–0.2 L, patch 0.2–0.7 L, bare):
//! - the identity along the exact response, integrated over windows: F from the physical
//!   state with the assembled M, K, and the rotation difference interpolated from the
//!   displacement field at `x_s`, `x_e` (not the channel's own row);
//! - the structured (secular) route and the dense eigen-decomposition give the same
//!   eigenvalues within their error bounds, and the loop is certified asymptotically
//!   stable (every mode observable through the patch);
//! - the patch's actuation is a pure moment: with 0 V everywhere but the patch, the
//!   channel's `D` vanishes outside the patch's end nodes.

mod common;

use common::{integrate_panels, PhysicalResponse};
use smartbeam::analysis::closed_loop::{ClosedLoop, Verdict};
use smartbeam::analysis::options::Route;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::control::ControlLaw;
use smartbeam::element::Theory;
use smartbeam::Case;

/// Quadrature error and the round-off of F, relative to the energy lost in a window.
const IDENTITY_TOLERANCE: f64 = 1e-8;

fn patched_case(theory: Theory) -> Case {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/patched-beam.toml"),
    )
    .unwrap();
    Case::from_toml(&text, "patched-beam.toml")
        .unwrap()
        .with_set("test", &[format!("beam.theory={}", theory.key())])
        .unwrap()
}

#[test]
fn energy_lost_is_the_integral_of_g_j1_squared_patch_rotation_rate_squared() {
    // The identity integrated, F(t₀) − F(t₁) = ∫ G J1² (Δφ̇)² dt, on consecutive windows
    // over half a first-mode period: 5-point Gauss–Legendre on panels of a third of the
    // shortest plant period (the integrand is smooth and band-limited at 2 ω_max). The
    // integrated form does not amplify the round-off of F (relative 1e-12 here, from the
    // reconstruction of Δ from the modes) as a numerical derivative would.
    for theory in Theory::ALL {
        let law = ControlLaw::designed_for(theory);
        let model = patched_case(theory).model().unwrap();
        let channel = &model.channels[0];
        let (xs, xe) = (channel.start, channel.end);
        assert!((xs - 0.2 * model.length).abs() < 1e-12 * model.length);
        assert!((xe - 0.7 * model.length).abs() < 1e-12 * model.length);
        let j1 = channel.actuation_coefficient;
        assert!(j1 != 0.0 && j1 != model.layout.segments[0].section.actuation_coefficient);
        let gain = 2000.0;
        let plant = PlantModes::with_shapes(&model).unwrap();
        let closed = ClosedLoop::with_plant(&plant, law, gain).unwrap();
        let response = PhysicalResponse::new(&model, &plant, &closed, 0.05);
        let energy_at = |t: f64| response.energy(t);
        let dissipation = |t: f64| {
            let (_, v) = response.state(t);
            let rate = model.state_at(xe, &v).rotation - model.state_at(xs, &v).rotation;
            gain * j1 * j1 * rate * rate
        };
        let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
        let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
        let windows = 4;
        let panels = (0.5 * period / windows as f64 / (shortest / 3.0)).ceil() as usize;
        let (mut worst, mut lost_total) = (0.0f64, 0.0);
        for w in 0..windows {
            let (t0, t1) = (
                0.5 * period * w as f64 / windows as f64,
                0.5 * period * (w + 1) as f64 / windows as f64,
            );
            let integral = integrate_panels(t0, t1, panels, 1, |t| vec![dissipation(t)])[0];
            let lost = energy_at(t0) - energy_at(t1);
            assert!(lost > 0.0, "{theory}: energy must decrease");
            lost_total += lost;
            worst = worst.max((lost - integral).abs() / lost);
        }
        eprintln!(
            "{theory}: {panels} panels per window; energy lost {lost_total:e} J, worst relative \
             misfit of F(t0) − F(t1) against the dissipation integral {worst:e}"
        );
        assert!(worst <= IDENTITY_TOLERANCE, "{theory}: {worst:e}");
    }
}

#[test]
fn structured_and_dense_routes_agree_and_certify_stability() {
    // (a) Both solvers on the same plant modes (dense, with shapes): every dense eigenvalue
    //     within the sum of the two error bounds of a structured one. (b) The whole
    //     structured pipeline (banded plant modes) against the dense one: the plant data
    //     differ by rounding, ≈ ε |λ|/ω₁ relative in the high modes (as in
    //     closed_loop_structured_against_dense.rs).
    for theory in Theory::ALL {
        let law = ControlLaw::designed_for(theory);
        let model = patched_case(theory).model().unwrap();
        let gain = 2000.0;
        let plant = PlantModes::with_shapes(&model).unwrap();
        let dense = ClosedLoop::with_route(&plant, law, gain, Route::Dense).unwrap();
        let same_plant = ClosedLoop::with_plant(&plant, law, gain).unwrap();
        let structured =
            ClosedLoop::with_plant(&PlantModes::new(&model).unwrap(), law, gain).unwrap();
        let omega1 = dense.omegas[0];
        let (mut outside, mut worst): (f64, f64) = (0.0, 0.0);
        for (k, d) in dense.eigenvalues.iter().enumerate() {
            let nearest = |l: &ClosedLoop| {
                l.eigenvalues
                    .iter()
                    .zip(&l.error_bounds)
                    .map(|(s, b)| ((s - d).norm(), *b))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .unwrap()
            };
            let (distance, bound) = nearest(&same_plant);
            outside = outside.max(distance - (bound + dense.error_bounds[k]));
            let (distance, _) = nearest(&structured);
            let allowed = 5e-9 * d.norm() * (1.0 + (d.norm() / omega1).powi(2) * 1e-3);
            worst = worst.max(distance / allowed);
        }
        eprintln!(
            "{theory}: same plant, worst excess over the bounds {outside:e}; pipelines, worst \
             distance / allowed {worst:.3}"
        );
        assert!(outside <= 0.0, "{theory}: {outside:e}");
        assert!(worst <= 1.0, "{theory}: {worst}");
        for l in [&structured, &same_plant, &dense] {
            assert_eq!(
                l.stability().verdict,
                Verdict::AsymptoticallyStable,
                "{theory}"
            );
        }
    }
}

#[test]
fn the_patch_actuates_only_its_end_nodes() {
    let model = patched_case(Theory::Timoshenko).model().unwrap();
    let channel = &model.channels[0];
    let ends: Vec<f64> = [channel.start, channel.end].to_vec();
    let nodes = model.node_positions();
    for (i, [w, p]) in model.node_dofs.iter().enumerate() {
        if let Some(g) = w {
            assert!(channel.actuator[*g].abs() < 1e-14, "W of node {i}");
        }
        if let Some(g) = p {
            let at_end = ends
                .iter()
                .position(|x| (x - nodes[i]).abs() < 1e-12 * model.length);
            let expected = match at_end {
                Some(0) => -1.0,
                Some(_) => 1.0,
                None => 0.0,
            };
            assert!(
                (channel.actuator[*g] - expected).abs() < 1e-12,
                "φ of node {i}"
            );
        }
    }
}
