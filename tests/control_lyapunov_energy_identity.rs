//! Reference: the paper's Lyapunov argument, eqs. 17–21. With the control laws (21) on their
//! own models the time derivative of the mechanical energy F (eq. 17, tip-mass terms
//! included) is
//!
//!   dF/dt = M^a φ̇(L) = −G J1² (dφ(L)/dt)²  ≤ 0       (eq. 19 with eq. 21, M^a = J1 V)
//!
//! Test goal: along the exact closed-loop response, F computed from the physical state
//! (`½ Δ′ᵀMΔ′ + ½ ΔᵀKΔ` with the assembled M, K) has a numerical time derivative equal to
//! `−G J1² φ̇(L)²`, and F never increases. Paper's beam, L/h = 10, 10 elements, tip sphere.

mod common;

use common::{paper_model, paper_tip_mass, PhysicalResponse};
use smartbeam::analysis::closed_loop::ClosedLoop;
use smartbeam::analysis::plant_modes::PlantModes;
use smartbeam::analysis::response::{initial_state, mechanical_energy};
use smartbeam::control::ControlLaw;
use smartbeam::element::Theory;
use smartbeam::model::dot;

/// Central-difference truncation and round-off: the identity itself is exact.
const IDENTITY_TOLERANCE: f64 = 1e-5;

#[test]
fn energy_rate_equals_minus_g_j1_squared_rotation_rate_squared_along_the_exact_response() {
    for (theory, law) in [
        (Theory::Timoshenko, ControlLaw::Timoshenko),
        (Theory::EulerBernoulli, ControlLaw::EulerBernoulli),
    ] {
        let model = paper_model(theory, 10.0, 10, Some(paper_tip_mass()));
        let gain = 1600.0;
        let plant = PlantModes::with_shapes(&model).unwrap();
        let closed = ClosedLoop::with_plant(&plant, law, gain).unwrap();
        let response = PhysicalResponse::new(&model, &plant, &closed, 0.05);
        let energy_at = |t: f64| response.energy(t);
        let j1 = model.section.actuation_coefficient;
        let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
        let period = 2.0 * std::f64::consts::PI / closed.omegas[0];
        let h = 1e-3 * shortest;
        let mut scale: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for i in 1..400 {
            // Irregular times over two first-mode periods, including the early transient.
            let t = period * 2.0 * (i as f64 / 400.0).powf(1.5);
            let numerical = (energy_at(t + h) - energy_at(t - h)) / (2.0 * h);
            let (_, v) = response.state(t);
            let rotation_rate = dot(&model.tip_rotation_row, &v);
            let identity = -gain * j1 * j1 * rotation_rate * rotation_rate;
            scale = scale.max(identity.abs());
            worst = worst.max((numerical - identity).abs());
            assert!(identity <= 0.0);
        }
        assert!(
            worst <= IDENTITY_TOLERANCE * scale,
            "{theory}: worst {worst:e} vs scale {scale:e}"
        );
    }
}

#[test]
fn energy_never_increases_under_collocated_feedback() {
    let model = paper_model(Theory::Timoshenko, 5.0, 10, Some(paper_tip_mass()));
    let plant = PlantModes::with_shapes(&model).unwrap();
    let closed = ClosedLoop::with_plant(&plant, ControlLaw::Timoshenko, 3000.0).unwrap();
    let (d0, v0) = initial_state(&model, 0.05).unwrap();
    let z0 = plant.modal_state(&model, &d0, &v0).unwrap();
    let (c, _) = closed.initial_coordinates(&z0);
    let f0 = mechanical_energy(&model, &d0, &v0);
    let shortest = 2.0 * std::f64::consts::PI / closed.omegas.last().unwrap();
    let mut previous = f0;
    for i in 1..5000 {
        let t = i as f64 * 0.37 * shortest;
        let (d, v) = plant.physical_state(&closed.state_at(&c, t)).unwrap();
        let f = mechanical_energy(&model, &d, &v);
        assert!(
            f <= previous + 1e-12 * f0,
            "F increased at t = {t:e}: {previous:e} → {f:e}"
        );
        previous = f;
    }
    assert!(previous < f0);
}
