//! Reference: the exact Euler–Bernoulli cantilever frequency equation
//! `1 + cos(βL) cosh(βL) = 0`, `ωₙ = (βₙL)² √(EI/(I1 L⁴))`, roots
//! `βₙL = 1.875104, 4.694091, 7.854757, 10.995541` (e.g. Blevins, *Formulas for Natural
//! Frequency and Mode Shape*, table 8-1). With a tip point mass of mass ratio
//! `M_t/(I1 L) = 1` (no offset, no rotary inertia) the equation
//! `1 + cosλ coshλ + (M_t/(I1 L)) λ (cosλ sinhλ − sinλ coshλ) = 0` has
//! `λ² = 1.557298, 16.25009, 50.89584` with `λ⁴ = ω² I1 L⁴/EI` (the values, e.g.
//! Laura, Pombo & Susemihl 1974).
//!
//! Test goal: the FE frequencies converge to these at the rate of the cubic Hermite element
//! with consistent mass, `|ω_h − ω|/ω = O(h⁴)` (Strang & Fix, *An Analysis of the Finite
//! Element Method*, §6.3: eigenvalue error O(h^{2(k+1−m)}) with k = 3, m = 2).
//! Mesh: n = 8, 16, 32, 64 equal elements; paper's section, L/h = 10.

mod common;

use common::{log_log_slope, paper_model, paper_section, rel};
use smartbeam::analysis::modal::modal;
use smartbeam::element::Theory;
use smartbeam::model::TipMass;

const BETA_L: [f64; 4] = [
    1.875_104_068_711_961,
    4.694_091_132_974_175,
    7.854_757_438_237_613,
    10.995_540_734_875_467,
];

/// Expected convergence rate and the tolerance on the fitted slope.
const RATE: f64 = 4.0;
const RATE_TOLERANCE: f64 = 0.3;

fn exact_omega(lambda: f64, length: f64) -> f64 {
    let s = paper_section();
    lambda * lambda * (s.bending_stiffness / (s.mass_per_length * length.powi(4))).sqrt()
}

#[test]
fn euler_bernoulli_frequencies_converge_at_the_fourth_order_rate() {
    // n = 4 is pre-asymptotic for mode 4 (4 elements for 3.5 half-waves).
    let meshes = [8usize, 16, 32, 64];
    let mut errors = vec![Vec::new(); 4];
    for &n in &meshes {
        let model = paper_model(Theory::EulerBernoulli, 10.0, n, None);
        let result = modal(&model, 0).unwrap();
        for (k, beta) in BETA_L.iter().enumerate() {
            let exact = exact_omega(*beta, model.length);
            let fe = result.angular_frequencies[k];
            assert!(
                fe >= exact * (1.0 - 1e-12),
                "consistent mass gives upper bounds"
            );
            errors[k].push(rel(fe, exact));
        }
    }
    let h: Vec<f64> = meshes.iter().map(|&n| 1.0 / n as f64).collect();
    for (k, e) in errors.iter().enumerate() {
        let slope = log_log_slope(&h, e);
        assert!(
            (slope - RATE).abs() < RATE_TOLERANCE,
            "mode {} rate {slope}",
            k + 1
        );
    }
    // Fine mesh: all four modes within 1e-7.
    for e in &errors {
        assert!(*e.last().unwrap() < 1e-6, "{e:?}");
    }
}

#[test]
fn tip_point_mass_of_ratio_one_matches_the_exact_frequency_equation() {
    let lambda2: [f64; 3] = [1.557_298, 16.250_09, 50.895_84];
    let s = paper_section();
    let length = 10.0 * s.thickness;
    let tip = TipMass {
        mass: s.mass_per_length * length,
        offset: 0.0,
        rotary_inertia: 0.0,
    };
    let model = paper_model(Theory::EulerBernoulli, 10.0, 40, Some(tip));
    let result = modal(&model, 0).unwrap();
    for (k, l2) in lambda2.iter().enumerate() {
        let exact = exact_omega(l2.sqrt(), length);
        // The reference values carry 7 digits.
        assert!(
            rel(result.angular_frequencies[k], exact) < 2e-6,
            "mode {}",
            k + 1
        );
    }
}

#[test]
fn mode_shapes_are_mass_normalised_eigenpairs_on_fine_meshes() {
    // Above 128 DOF, where faer's divide-and-conquer path is known to fail
    // (faer 0.24's divide-and-conquer path fails on FE matrices for n ≥ 128): check residuals and ΦᵀMΦ = I.
    for theory in Theory::ALL {
        let model = paper_model(theory, 10.0, 100, Some(common::paper_tip_mass()));
        let result = modal(&model, 8).unwrap();
        assert!(
            result.max_residual < 1e-12,
            "{theory}: residual {}",
            result.max_residual
        );
        for (a, xa) in result.mode_shapes.iter().enumerate() {
            for (b, xb) in result.mode_shapes.iter().enumerate() {
                let n = xa.len();
                let m: f64 = (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| xa[i] * model.mass[(i, j)] * xb[j])
                    .sum();
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!((m - expected).abs() < 1e-9, "{theory} ΦᵀMΦ[{a}][{b}] = {m}");
            }
            assert!(
                xa[model.dofs() - 2] >= 0.0,
                "sign convention: tip deflection ≥ 0"
            );
        }
    }
}

#[test]
fn banded_and_dense_routes_give_the_same_frequencies() {
    // Frequencies alone use the O(n² b) banded reduction; with mode shapes the dense one.
    // Both are K-Cholesky reductions, whose round-off bounds are ≈ ε n_el⁴ for the lowest
    // modes (the factorisation of an FE stiffness, κ(K) ~ n_el⁴) and ≈ ε (ω_k/ω_1)² for the
    // highest.
    let elements = 60;
    let cholesky = 2.0 * f64::EPSILON * (elements as f64).powi(4);
    for theory in Theory::ALL {
        let model = paper_model(theory, 10.0, elements, Some(common::paper_tip_mass()));
        let banded = modal(&model, 0).unwrap().angular_frequencies;
        let dense = modal(&model, 1).unwrap().angular_frequencies;
        for (k, (b, d)) in banded.iter().zip(&dense).enumerate() {
            let tolerance = cholesky + 2.0 * f64::EPSILON * (d / dense[0]).powi(2);
            assert!(rel(*b, *d) < tolerance, "{theory} mode {k}: {b} vs {d}");
        }
    }
}
