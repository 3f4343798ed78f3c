//! The real-pole secular solver against independent references: the closed form of one
//! mode and faer's dense nonsymmetric eigen-decomposition of `A = [[0, Ω], [−Ω, −g b cᵀ]]`
//! on random pencils (clustered and repeated frequencies, uncoupled modes, tiny and huge
//! gains, mismatched feedback), and strongly coupled top modes recomputed by Aberth with
//! the others held fixed. (Moved from `tests/closed_loop_structured_against_dense.rs`
//! when the kernel became crate-private.)

use faer::{c64, Mat};

use super::{secular_roots, secular_roots_with, RootMethod, SecularRoots};

/// A reproducible uniform generator (xorshift, as the integration tests' `common::Rng`).
struct Rng(u64);

impl Rng {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Eigenvalues of `A = [[0, Ω], [−Ω, −g b cᵀ]]` by faer's dense solver.
fn dense_eigenvalues(omegas: &[f64], b: &[f64], c: &[f64], g: f64) -> Vec<c64> {
    let n = omegas.len();
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, false) if j - n == i => omegas[i],
        (false, true) if i - n == j => -omegas[j],
        (false, false) => -g * b[i - n] * c[j - n],
        _ => 0.0,
    });
    let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
    (0..2 * n).map(|k| eigen.S()[k]).collect()
}

/// The eigenvalues with their certified radii.
fn with_radii(roots: &SecularRoots) -> Vec<(c64, f64)> {
    roots
        .roots
        .iter()
        .zip(&roots.radii)
        .map(|(r, radius)| (r.value(), *radius))
        .collect()
}

// The greedy eigenvalue matching, shared with the integration tests.
#[path = "../../../tests/common/eigen_match.rs"]
mod eigen_match;
use eigen_match::compare;

#[test]
fn one_mode_has_the_roots_of_its_characteristic_polynomial() {
    // λ² + g b c λ + ω² = 0, under-, critically near- and over-damped, both signs of b c.
    for (omega, b, c, g) in [
        (1.0, 1.0, 1.0, 0.5),
        (1e4, 1e3, 1e3, 8e-5),
        (7.0, 2.0, -3.0, 0.1),
        (2.0, 1.0, 1.0, 3.99),
        (2.0, 1.0, 1.0, 50.0),
        (5.0, -1.0, 2.0, 30.0),
    ] {
        let beta = g * b * c;
        let disc = c64::new(beta * beta - 4.0 * omega * omega, 0.0).sqrt();
        let exact = [(-beta + disc) * 0.5, (-beta - disc) * 0.5];
        let roots = secular_roots(&[omega], &[b], &[c], g).unwrap();
        let found = with_radii(&roots);
        let (worst, outside) = compare(&exact, &found, omega, 0.0);
        assert!(worst < 1e-12, "{omega} {b} {c} {g}: {worst:e}");
        assert!(
            outside <= 0.0,
            "{omega} {b} {c} {g}: outside its disk by {outside:e}"
        );
    }
}

#[test]
fn random_pencils_match_the_dense_eigen_decomposition() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut cases = 0;
    for &n in &[2usize, 5, 12, 40, 90] {
        for variant in 0..8 {
            // Frequencies: spread, clustered pairs, or (variant 3) an exactly repeated pair
            // with one of the pair uncoupled.
            let mut omegas: Vec<f64> = (0..n)
                .map(|k| (1.0 + k as f64).powf(1.5 + rng.next()) * 10.0)
                .collect();
            omegas.sort_by(f64::total_cmp);
            if variant == 2 {
                for k in (1..n).step_by(3) {
                    omegas[k] = omegas[k - 1] * (1.0 + 1e-6 * (1.0 + rng.next()));
                }
                omegas.sort_by(f64::total_cmp);
            }
            let mut b: Vec<f64> = (0..n).map(|_| rng.next() - 0.5).collect();
            let mut c: Vec<f64> = b.clone();
            if variant == 3 && n > 2 {
                omegas[1] = omegas[0];
                b[1] = 0.0;
                c[1] = 0.0;
            }
            if variant == 4 {
                // Uncoupled modes: b = 0 in one, c = 0 in another (mismatched).
                b[0] = 0.0;
                c = (0..n).map(|_| rng.next() - 0.5).collect();
                c[n - 1] = 0.0;
            }
            if variant >= 5 {
                // Mismatched feedback, as the Euler–Bernoulli law on a Timoshenko beam.
                c = b
                    .iter()
                    .map(|x| x * (1.0 + 0.8 * (rng.next() - 0.5)))
                    .collect();
            }
            let scale = omegas[n - 1];
            let b_norm2: f64 = b.iter().map(|x| x * x).sum();
            // Gains: weak (ζ ≈ 1e-3), moderate, tiny, and huge (overdamped, real roots).
            let g = match variant {
                0 | 5 => 1e-3 * omegas[0] / b_norm2,
                1 | 6 => 0.3 * scale / b_norm2,
                7 => 1e-12 * scale / b_norm2,
                _ => 30.0 * scale / b_norm2,
            };
            let roots = secular_roots(&omegas, &b, &c, g).unwrap_or_else(|e| {
                panic!("n = {n}, variant {variant}: {e}");
            });
            let found = with_radii(&roots);
            let dense = dense_eigenvalues(&omegas, &b, &c, g);
            // The dense route is accurate to ≈ ε‖A‖ κ; relative to |λ| with a floor of
            // 1e-6‖A‖ for the eigenvalues far below the largest.
            let floor = 1e-6 * scale.max(g * b_norm2);
            let (worst, outside) = compare(&dense, &found, floor, 1e-9);
            assert!(worst < 1e-9, "n = {n}, variant {variant}: {worst:e}");
            assert!(
                outside <= 0.0,
                "n = {n}, variant {variant}: a dense eigenvalue lies {outside:e} outside \
                 the certified disk"
            );
            // Radii are honest but not vacuous.
            for (l, r) in &found {
                assert!(
                    *r <= 1e-6 * l.norm().max(floor),
                    "n = {n}, variant {variant}"
                );
            }
            cases += 1;
        }
    }
    assert_eq!(cases, 40);
}

/// A few strongly coupled (overdamped) top modes among many weakly coupled ones: Newton
/// from the poles misses the top roots, which Aberth–Ehrlich then finds with the Newton
/// roots held fixed (`RootMethod::Mixed`); certified and uncertified answers both match the
/// dense eigenvalues, collocated and mismatched.
#[test]
fn strongly_coupled_top_modes_are_recomputed_with_the_others_held_fixed() {
    let mut rng = Rng(0x0bad_cafe_f00d_1234);
    for (n, strong, mismatch) in [(60usize, 1usize, 0.0), (60, 3, 0.0), (90, 2, 0.6)] {
        let omegas: Vec<f64> = (0..n).map(|k| 10.0 * (1.0 + k as f64).powi(2)).collect();
        let b: Vec<f64> = (0..n)
            .map(|k| {
                if k + strong >= n {
                    1.0 + rng.next()
                } else {
                    1e-3 * (rng.next() - 0.5)
                }
            })
            .collect();
        let c: Vec<f64> = b
            .iter()
            .map(|x| x * (1.0 + mismatch * (rng.next() - 0.5)))
            .collect();
        // β/ω ≈ 10 on the top modes: their roots leave the poles for the real axis.
        let g = 10.0 * omegas[n - 1] / (b[n - 1] * c[n - 1]);
        let dense = dense_eigenvalues(&omegas, &b, &c, g);
        let scale = omegas[n - 1].max(g * b[n - 1] * c[n - 1]);
        for certified in [true, false] {
            let roots = secular_roots_with(&omegas, &b, &c, g, certified, None)
                .unwrap_or_else(|e| panic!("n = {n}, {strong} strong: {e}"));
            assert_eq!(
                roots.method,
                RootMethod::Mixed,
                "n = {n}, {strong} strong, certified {certified}"
            );
            let found = with_radii(&roots);
            let (worst, outside) = compare(&dense, &found, 1e-6 * scale, 1e-9);
            assert!(worst < 1e-9, "n = {n}, {strong} strong: {worst:e}");
            if certified {
                assert_eq!(roots.clustered, 0);
                assert!(outside <= 0.0, "n = {n}: outside its disk by {outside:e}");
            }
        }
    }
}
