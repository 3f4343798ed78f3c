//! Reference: the exact frequency equation of the uniform Timoshenko cantilever (Huang 1961,
//! J. Appl. Mech. 28:579; generalised to a rigid tip body with offset and rotary inertia),
//! and its Euler–Bernoulli counterpart, implemented in `smartbeam::analytical::Cantilever`
//! and checked there against independent 40-digit mpmath solutions.
//!
//! Test goal: the Friedman–Kosmatka element converges to the exact Timoshenko frequencies at
//! L/h = 5 and 10 at the expected rate. The element's shear strain is constant per element,
//! so the shear energy is approximated to O(h) in the energy norm and the eigenvalues to
//! O(h²) (Strang & Fix §6.3) — unlike the Euler–Bernoulli limit, which converges as h⁴.
//! Mesh: n = 8, 16, 32, 64; paper's section; no tip mass, the paper's sphere, and a heavy
//! explicit body.

mod common;

use common::{log_log_slope, paper_model, paper_section, paper_tip_mass, rel};
use smartbeam::analysis::modal::modal;
use smartbeam::analytical::{Cantilever, TipBody, UniformBeam};
use smartbeam::element::Theory;
use smartbeam::model::TipMass;

const RATE: f64 = 2.0;
const RATE_TOLERANCE: f64 = 0.25;

fn uniform(aspect: f64) -> UniformBeam {
    let s = paper_section();
    UniformBeam {
        mass_per_length: s.mass_per_length,
        rotary_inertia_per_length: s.rotary_inertia,
        bending_stiffness: s.bending_stiffness,
        shear_stiffness: s.shear_stiffness,
        length: aspect * s.thickness,
    }
}

fn body(tip: &TipMass) -> TipBody {
    TipBody {
        mass: tip.mass,
        offset: tip.offset,
        rotary_inertia: tip.rotary_inertia,
    }
}

fn heavy_tip(aspect: f64) -> TipMass {
    let s = paper_section();
    let m = 0.5 * s.mass_per_length * aspect * s.thickness;
    TipMass {
        mass: m,
        offset: 0.5 * s.thickness,
        rotary_inertia: 0.1 * m * s.thickness * s.thickness,
    }
}

fn convergence(
    theory: Theory,
    aspect: f64,
    tip: Option<TipMass>,
    exact: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let meshes = [8usize, 16, 32, 64];
    let mut rates = Vec::new();
    let mut finest = Vec::new();
    let h: Vec<f64> = meshes.iter().map(|&n| 1.0 / n as f64).collect();
    let results: Vec<Vec<f64>> = meshes
        .iter()
        .map(|&n| {
            modal(&paper_model(theory, aspect, n, tip), 0)
                .unwrap()
                .angular_frequencies
        })
        .collect();
    for (k, w) in exact.iter().enumerate() {
        let errors: Vec<f64> = results.iter().map(|r| rel(r[k], *w)).collect();
        rates.push(log_log_slope(&h, &errors));
        finest.push(*errors.last().unwrap());
    }
    (rates, finest)
}

#[test]
fn timoshenko_frequencies_converge_to_the_exact_frequency_equation_at_second_order() {
    for aspect in [5.0, 10.0] {
        for tip in [None, Some(paper_tip_mass()), Some(heavy_tip(aspect))] {
            let exact = Cantilever::new(
                Theory::Timoshenko.into(),
                &uniform(aspect),
                tip.as_ref().map(body).as_ref(),
            )
            .unwrap()
            .frequencies(4)
            .unwrap();
            let (rates, finest) = convergence(Theory::Timoshenko, aspect, tip, &exact);
            for (k, rate) in rates.iter().enumerate() {
                assert!(
                    (rate - RATE).abs() < RATE_TOLERANCE,
                    "L/h={aspect} tip={tip:?} mode {}: rate {rate}",
                    k + 1
                );
            }
            // 64 elements: the fundamental within 2e-6, the fourth mode within 6e-4.
            assert!(
                finest[0] < 2e-6 && finest[3] < 6e-4,
                "L/h={aspect}: {finest:?}"
            );
        }
    }
}

#[test]
fn euler_bernoulli_with_an_offset_tip_body_matches_its_exact_frequency_equation() {
    // Fourth-order convergence as in the bare case (the tip body only adds a rigid block).
    let aspect = 10.0;
    let tip = heavy_tip(aspect);
    let cantilever = Cantilever::new(
        Theory::EulerBernoulli.into(),
        &uniform(aspect),
        Some(&body(&tip)),
    )
    .unwrap();
    let exact = cantilever.frequencies(4).unwrap();
    let (rates, finest) = convergence(Theory::EulerBernoulli, aspect, Some(tip), &exact);
    for rate in &rates[..3] {
        assert!((rate - 4.0).abs() < 0.4, "{rates:?}");
    }
    assert!(finest.iter().all(|e| *e < 1e-6), "{finest:?}");
}

#[test]
fn timoshenko_tends_to_euler_bernoulli_as_the_beam_gets_slender() {
    // Shear and rotary inertia lower the frequency by O((h/L)²) (Huang 1961): the FE ratio
    // 1 − ω_T/ω_EB of the fundamental must fall ~4× for each doubling of L/h.
    let aspects = [5.0, 10.0, 20.0, 40.0, 80.0];
    let mut gaps = Vec::new();
    for aspect in aspects {
        let t = modal(&paper_model(Theory::Timoshenko, aspect, 40, None), 0)
            .unwrap()
            .angular_frequencies[0];
        let e = modal(&paper_model(Theory::EulerBernoulli, aspect, 40, None), 0)
            .unwrap()
            .angular_frequencies[0];
        assert!(t < e, "shear lowers the frequency");
        gaps.push(1.0 - t / e);
    }
    let slope = log_log_slope(&aspects, &gaps);
    assert!((slope + 2.0).abs() < 0.1, "slope {slope}, gaps {gaps:?}");
    assert!(gaps[4] < 1e-3);
}

#[test]
fn static_tip_deflections_match_the_analytical_module() {
    use smartbeam::analysis::statics::{solve_static, StaticLoad};
    let beam = uniform(7.0);
    let exact = |theory: Theory| {
        let cantilever = Cantilever::new(theory.into(), &beam, None).unwrap();
        cantilever.tip_deflection(1.5).unwrap()
    };
    let t = solve_static(
        &paper_model(Theory::Timoshenko, 7.0, 3, None),
        StaticLoad::TipLoad(1.5),
    )
    .unwrap();
    let e = solve_static(
        &paper_model(Theory::EulerBernoulli, 7.0, 3, None),
        StaticLoad::TipLoad(1.5),
    )
    .unwrap();
    assert!(rel(t.tip_deflection, exact(Theory::Timoshenko)) < 1e-12);
    assert!(rel(e.tip_deflection, exact(Theory::EulerBernoulli)) < 1e-12);
}
