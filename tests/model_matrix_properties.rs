//! Reference: structural properties every consistent FE model must have: `M = Mᵀ`,
//! `K = Kᵀ`, `M` positive definite (Cholesky succeeds), `K` positive definite once clamped;
//! the tip-mass block of physics-notes "Tip mass"; and `D` of eq. 28 summing to an end
//! moment.

#![allow(clippy::needless_range_loop)] // index loops mirror the matrix formulas

mod common;

use common::{paper_model, paper_tip_mass};
use smartbeam::element::Theory;

#[test]
fn mass_and_stiffness_are_symmetric_and_positive_definite() {
    for theory in Theory::ALL {
        for tip in [None, Some(paper_tip_mass())] {
            let model = paper_model(theory, 5.0, 10, tip);
            let n = model.dofs();
            for matrix in [&model.mass, &model.stiffness] {
                let scale = (0..n).map(|i| matrix[(i, i)].abs()).fold(0.0, f64::max);
                for i in 0..n {
                    for j in 0..n {
                        assert!((matrix[(i, j)] - matrix[(j, i)]).abs() <= 1e-14 * scale);
                    }
                }
                matrix
                    .as_ref()
                    .llt(faer::Side::Lower)
                    .expect("positive definite");
            }
        }
    }
}

#[test]
fn actuator_vector_is_a_moment_at_the_free_end() {
    let model = paper_model(Theory::Timoshenko, 10.0, 10, None);
    let n = model.dofs();
    for (i, d) in model.channels[0].actuator.iter().enumerate() {
        let expected = if i == n - 1 { 1.0 } else { 0.0 };
        assert!((d - expected).abs() < 1e-14, "D[{i}] = {d}");
    }
}

#[test]
fn tip_mass_adds_its_rigid_body_block_to_the_tip_dofs() {
    let tip = paper_tip_mass();
    let bare = paper_model(Theory::Timoshenko, 10.0, 4, None);
    let with = paper_model(Theory::Timoshenko, 10.0, 4, Some(tip));
    let n = bare.dofs();
    let (m, c, io) = (tip.mass, tip.offset, tip.rotary_inertia);
    // Sphere of aluminium, c = h/4: M = ρ 4/3 π c³, I_o = 2/5 M c².
    let radius: f64 = 3.72e-3 / 4.0;
    assert!((m - 2840.0 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)).abs() < 1e-18);
    assert!((io - 0.4 * m * radius * radius).abs() < 1e-24);
    let expected = [[m, -m * c], [-m * c, m * c * c + io]];
    for a in 0..2 {
        for b in 0..2 {
            let beam = bare.mass[(n - 2 + a, n - 2 + b)];
            let delta = with.mass[(n - 2 + a, n - 2 + b)] - beam;
            // Round-off of adding a small block to the beam's entry.
            let tolerance = 1e-14 * (beam.abs() + expected[a][b].abs());
            assert!((delta - expected[a][b]).abs() < tolerance, "[{a}][{b}]");
        }
    }
}

#[test]
fn euler_bernoulli_slope_row_is_minus_the_rotation() {
    let model = paper_model(Theory::EulerBernoulli, 10.0, 5, None);
    for (s, r) in model.tip_slope_row.iter().zip(&model.tip_rotation_row) {
        assert!((s + r).abs() < 1e-12);
    }
}
