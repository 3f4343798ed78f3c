//! Adversarial tests of `smartbeam::analysis::regularised` (the general-pole secular
//! equation of the damped, optionally filtered rank-one loop), checked against two
//! independent references (`regularised_harness`): faer's dense eigenvalues of
//! `regularised_state_matrix`, every one matched to a distinct root within its
//! `error_bound` plus the dense solver's own error, and a direct evaluation of
//! `f(λ) = 1 + H(λ) λ Σ βₖ/dₖ(λ)` (the Newton distance within the bound) at the roots away
//! from the poles; plus the root count, finiteness, conjugate symmetry, no `Err` or panic,
//! `solve` under 10 s and radii ≤ `1e-6 |λ|` on well-conditioned roots.
//!
//! The tests after "Defects found, now fixed" reproduce defects found by this file and
//! check their fixes (their docs keep what was found); one of them,
//! `two_hundred_modes_spaced_1e_12`, is fixed by the deflation of nearly equal poles,
//! whose adversarial variants are `regularised_deflation.rs`.
//! `explore_random_sweep_manually` is a seeded random sweep for further search (`SEED`,
//! `COUNT`, `MAXN`).

// `!(x <= y)` is meant: it is true for NaN as well (a non-finite result is a failure).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

mod regularised_harness;

use faer::c64;
use regularised_harness::*;
use smartbeam::analysis::regularised::solve;

// ---------------------------------------------------------------------------------------
// Regression tests (pass today).

#[test]
fn one_mode_every_damping_gain_and_filter() {
    let mut cases = Vec::new();
    let zetas = [
        0.0,
        1e-4,
        0.01,
        0.3,
        SQRT_HALF,
        0.999,
        1.0 - 1.1e-9,
        1.0 + 1.1e-9,
        1.0 - 1e-6,
        1.0 + 1e-6,
        1.001,
        2.0,
        5.0,
    ];
    for &w in &[1e2, 1e5, 1e9] {
        for &z in &zetas {
            for &sign in &[1.0, -1.0] {
                for &gamma in &[0.0, 1e-12, 1e-6, 1e-3, 0.1, 1.0, 2.0, 10.0, 1e3] {
                    for filter in [
                        None,
                        Some((1e-2, 1u8)),
                        Some((1.0, 1)),
                        Some((1e2, 1)),
                        Some((1e-2, 2)),
                        Some((1.0, 2)),
                        Some((1e2, 2)),
                    ] {
                        let filter = filter.map(|(r, o)| (r * w, o));
                        cases.push(Case::new(
                            &[w],
                            &[z],
                            &[1.3],
                            &[1.3 * sign],
                            gamma * w,
                            filter,
                        ));
                    }
                }
            }
        }
    }
    assert_all_clean("one mode", &cases);
}

#[test]
fn random_sweep_small_n() {
    // N ≤ 40: spreads 1e2..1e9, clustered, nearly repeated (gaps ≥ 1e-8); every damping,
    // Rayleigh crossing 1; collocated or not; decoupled modes; γ from 0 to 1e6; filters
    // below, among and above the modes.
    let cases = random_cases(1, 1500, 1, 40, &GAMMAS, &SAFE_GAPS);
    assert_all_clean("random N ≤ 40", &cases);
}

#[test]
fn random_sweep_large_n() {
    let cases = random_cases(2, 14, 100, 300, &GAMMAS, &SAFE_GAPS);
    let stats = assert_all_clean("random 100 ≤ N ≤ 300", &cases);
    assert!(stats.slowest < 10.0);
}

#[test]
fn two_close_modes_without_filter() {
    // Relative gaps down to 1e-14 are solved without a filter for these dampings (with a
    // filter, or ζ = 0.3/0.5 at γ = 1e-16: nearly_repeated_frequencies_are_solved).
    let mut cases = Vec::new();
    for &zeta in &[0.0, 0.01, 0.1, 0.9, 0.999] {
        for &s2 in &[0.7, -0.7] {
            for &gap in &[1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 3e-9, 1e-8, 1e-6] {
                for e in (-16..=-2).step_by(2) {
                    let w = 1e6;
                    cases.push(Case::new(
                        &[w, w * (1.0 + gap)],
                        &[zeta; 2],
                        &[1.0, 0.7],
                        &[1.0, s2],
                        10f64.powi(e) * w,
                        None,
                    ));
                }
            }
        }
    }
    for &gap in &[1e-10, 1e-8, 1e-6] {
        for filter in [Some((1e6, 1u8)), Some((1e3, 2)), Some((1e9, 2))] {
            for &g in &[1e-2, 1.0, 1e2, 1e4] {
                cases.push(Case::new(
                    &[1e6, 1e6 * (1.0 + gap)],
                    &[1e-4; 2],
                    &[1.0, 0.7],
                    &[1.0, -0.7],
                    g * 1e6,
                    filter,
                ));
            }
        }
    }
    assert_all_clean("two close modes", &cases);
}

#[test]
fn same_frequency_different_damping_and_coincident_filter_poles() {
    let mut cases = Vec::new();
    // Same ω, different ζ (distinct poles).
    for &gap in &[0.0, 1e-15, 1e-11, 1e-8] {
        for &g in &[1e-6, 1.0, 1e3] {
            cases.push(Case::new(
                &[1e3, 1e3 * (1.0 + gap)],
                &[2.0, 3.0],
                &[1.0, 1.0],
                &[1.0, 1.0],
                g,
                None,
            ));
            cases.push(Case::new(
                &[1e3, 1e3 * (1.0 + gap)],
                &[0.01, 0.3],
                &[1.0, 1.0],
                &[1.0, -1.0],
                g,
                Some((2e3, 2)),
            ));
        }
    }
    // A mode with the Butterworth filter's poles (ζ = 1/√2, ω = ω_c) and an overdamped
    // mode with a real pole at the first-order filter's pole.
    for &g in &[1e-12, 1e-6, 1e-2, 1.0, 1e2, 1e4] {
        for &wc in &[1e3, 1e3 * (1.0 + 1e-12), 1e3 * (1.0 + 1e-8), 2e3] {
            cases.push(Case::new(
                &[1e3],
                &[SQRT_HALF],
                &[1.0],
                &[1.0],
                g,
                Some((wc, 2)),
            ));
            cases.push(Case::new(
                &[1e3],
                &[SQRT_HALF],
                &[1.0],
                &[-1.0],
                g,
                Some((wc, 2)),
            ));
        }
        let (w, z) = (1e3, 2.0f64);
        let r = z + (z * z - 1.0).sqrt();
        for wc in [w / r, w * r, w / r * (1.0 + 1e-10)] {
            cases.push(Case::new(&[w], &[z], &[1.0], &[1.0], g, Some((wc, 1))));
            cases.push(Case::new(&[w], &[z], &[1.0], &[-1.0], g, Some((wc, 1))));
        }
    }
    // The fast pole of one overdamped mode a few ulps from the slow pole of another.
    let r = 2.0 + 3f64.sqrt();
    for &rel in &[1e-15, 1e-13, 1e-11, 1e-9, 1e-6] {
        for &g in &[1e-6, 1.0, 1e2] {
            cases.push(Case::new(
                &[1e3, 1e3 * r * r * (1.0 + rel)],
                &[2.0, 2.0],
                &[1.0, 1.0],
                &[1.0, 1.0],
                g,
                None,
            ));
        }
    }
    assert_all_clean("coincident-looking poles", &cases);
}

#[test]
fn decoupled_modes_zero_gain_and_all_decoupled() {
    let mut cases = Vec::new();
    for &g in &[0.0, 1e-12, 1e-3, 1.0, 1e3] {
        // A decoupled mode at exactly the frequency and damping of a coupled one.
        cases.push(Case::new(
            &[1e3, 1e3],
            &[0.01, 0.01],
            &[1.0, 0.0],
            &[1.0, 0.0],
            g,
            None,
        ));
        cases.push(Case::new(
            &[1e3, 1e3],
            &[0.01, 0.01],
            &[0.0, 1.0],
            &[0.0, 1.0],
            g,
            Some((1e3, 2)),
        ));
        cases.push(Case::new(
            &[1e3, 1e3, 2e3],
            &[5.0, 5.0, 0.0],
            &[0.0, 2.0, 0.0],
            &[0.0, -1.0, 0.0],
            g,
            Some((1e2, 1)),
        ));
    }
    for f in [None, Some((1e3, 1u8)), Some((1e3, 2u8))] {
        // Nothing in the loop at g > 0 (the filter alone) and g = 0 with coupled modes.
        cases.push(Case::new(
            &[1e3, 2e3],
            &[0.01, 5.0],
            &[0.0, 0.0],
            &[0.0, 0.0],
            1.0,
            f,
        ));
        cases.push(Case::new(
            &[1e3, 2e3],
            &[0.0, 5.0],
            &[1.0, 2.0],
            &[1.0, -2.0],
            0.0,
            f,
        ));
    }
    assert_all_clean("decoupled / g = 0", &cases);
}

#[test]
fn rayleigh_damping_crossing_one_and_high_gains() {
    // 60 modes 1e2..1e9 with ζ = a/(2ω) + bω/2 equal to 1 at 1e3 and 1e8 (overdamped at
    // both ends), gains sending several closed-loop roots far onto the real axis.
    let n = 60;
    let omegas: Vec<f64> = (0..n)
        .map(|k| 1e2 * 10f64.powf(7.0 * k as f64 / (n - 1) as f64))
        .collect();
    let (w1, w2) = (1e3, 1e8);
    let bb = 2.0 / (w1 + w2);
    let aa = bb * w1 * w2;
    let zetas: Vec<f64> = omegas
        .iter()
        .map(|w| aa / (2.0 * w) + bb * w / 2.0)
        .collect();
    let mut rng = Rng(3);
    let b: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let s_non: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let mut cases = Vec::new();
    for &g in &[1e-6, 1e-2, 1.0, 1e2, 1e4, 1e6, 1e8] {
        for filter in [None, Some((3e2, 1u8)), Some((1e5, 2)), Some((1e10, 1))] {
            cases.push(Case::new(&omegas, &zetas, &b, &b, g, filter));
            cases.push(Case::new(&omegas, &zetas, &b, &s_non, g, filter));
        }
    }
    assert_all_clean("Rayleigh crossing 1", &cases);
}

#[test]
fn three_hundred_modes_in_a_tight_cluster_within_ten_seconds() {
    // All 300 modes within 3e-8 relative (spacing 1e-10): Newton's roots coincide to 1e-9
    // and the Aberth–Ehrlich path runs on all 600 roots.
    let n = 300;
    let mut rng = Rng(5);
    let omegas: Vec<f64> = (0..n).map(|k| 1e6 * (1.0 + 1e-10 * k as f64)).collect();
    let b: Vec<f64> = (0..n).map(|_| rng.range(0.5, 2.0)).collect();
    let cases = vec![
        Case::new(&omegas, &vec![0.01; n], &b, &b, 1e-3 * 1e6 / n as f64, None),
        Case::new(
            &omegas,
            &vec![0.01; n],
            &b,
            &b,
            1e-3 * 1e6 / n as f64,
            Some((1e6, 2)),
        ),
    ];
    let stats = assert_all_clean("N = 300 cluster", &cases);
    assert!(stats.slowest < 10.0, "slowest solve {:.1} s", stats.slowest);
}

// ---------------------------------------------------------------------------------------
// Defects found, now fixed (the docs say what was found and what is checked now).

/// Two coupled modes with bitwise-identical poles (same ω and ζ; or the fast pole of one
/// overdamped mode equal to the slow pole of another) are always refused: Err "the Aberth
/// iteration produced a non-finite step" or "an eigenvalue enclosure is not finite
/// (coincident roots)". 149 of 168 (ζ, b, s, g, filter) combinations of the exactly
/// repeated pair fail. The loop is diagonalisable with well-separated eigenvalues (the pole
/// is an exact eigenvalue of the combination orthogonal to the loop) and the dense
/// eigenvalues are fine. Expected: Ok, matching the dense eigenvalues.
///
/// Fixed by deflation (`regularised/deflation.rs`, after dlaed2): the twin pole is an exact
/// eigenvalue (radius 0, explicit eigenvectors), the kept copy's `Fᵢ` takes the twin's
/// term. Now: Ok, worst dense ratio 2.3e-6, radius ≤ 1.5e-14 |λ|.
#[test]
fn exactly_repeated_coupled_poles_are_deflated() {
    let r = 2.0 + 3f64.sqrt();
    let cases = vec![
        Case::new(
            &[1e3, 1e3],
            &[0.01, 0.01],
            &[1.0, 1.0],
            &[1.0, 1.0],
            1.0,
            None,
        ),
        Case::new(
            &[1e3, 1e3],
            &[0.01, 0.01],
            &[1.0, 2.0],
            &[1.0, -1.0],
            10.0,
            Some((1e3, 2)),
        ),
        Case::new(
            &[1e3, 1e3 * r * r],
            &[2.0, 2.0],
            &[1.0, 1.0],
            &[1.0, 1.0],
            1.0,
            None,
        ),
    ];
    assert_all_clean("exactly repeated poles", &cases);
}

/// With any filter, two coupled modes whose frequencies differ by a relative 1e-13..1e-10
/// (well above rounding: 1e-10 × 1e6 = 1e-4 rad/s, about 8·10⁵ ulps) are refused when the
/// loop moves their roots little: Err "the Aberth iteration produced a non-finite step".
/// Without a filter the same pairs are solved for ζ = 0, 0.01, 0.1, 0.9 (two_close_modes_
/// without_filter) but not for ζ = 0.3 or 0.5 at βₖ/ω = 1e-16 (ω = [1e6, 1e6(1 + 1e-12)],
/// ζ = 0.3, b = s = [1, 0.7], g = 1e-10: same Err). Newton's two
/// roots agree to the 1e-9 relative coincidence tolerance, so they go to Aberth–Ehrlich,
/// which works on absolute values and lands a few ulps from (or on) a pole. The failing
/// region grows as the filter moves below the modes: ω_c = 1e-9 ω fails up to βₖ/ω = 1e-2.
/// Also: N ≥ 200 modes spaced 1e-12·ω (300 spaced 1e-11·ω) → "the Aberth iteration did not
/// converge in 600 sweeps", with or without a filter. Expected: Ok.
///
/// Fixed for the pairs: the coincidence of two Newton roots is now judged on their offsets
/// (`1e-9 max|δ| + 64 ε |λ|`, not `1e-9 |λ|`), so roots near two poles 1e-10 apart stay
/// Newton's. Now: Ok, worst dense ratio 1.9e-6. The N = 200 cluster was still refused
/// until the deflation of nearly equal poles (`two_hundred_modes_spaced_1e_12`).
#[test]
fn nearly_repeated_frequencies_are_solved() {
    let w = 1e6;
    let cases = vec![
        Case::new(
            &[w, w * (1.0 + 1e-10)],
            &[0.01, 0.01],
            &[1.0, 1.0],
            &[1.0, 1.0],
            1e-6,
            Some((1e3, 2)),
        ),
        Case::new(
            &[w, w * (1.0 + 1e-10)],
            &[0.01, 0.01],
            &[1.0, 1.0],
            &[1.0, 1.0],
            1e-10,
            Some((1e6, 2)),
        ),
        Case::new(
            &[w, w * (1.0 + 1e-11)],
            &[1e-4, 1e-4],
            &[1.0, 0.7],
            &[1.0, -0.7],
            1e-6,
            Some((1e-5 * w, 2)),
        ),
        Case::new(
            &[w, w * (1.0 + 1e-12)],
            &[0.3, 0.3],
            &[1.0, 0.7],
            &[1.0, 0.7],
            1e-10,
            None,
        ),
        // From the random sweep (non-collocated, first-order filter far below).
        Case::new(
            &[361797082.31054, 361797082.31415796],
            &[1e-4, 1e-4],
            &[-0.14678314890723193, -0.942624057515135],
            &[-0.16540063957980772, 0.4858648527077496],
            1.5049318812194639,
            Some((40.40939654601623, 1)),
        ),
    ];
    assert_all_clean("near-repeated frequencies", &cases);
}

/// Found by this file: N = 200 modes spaced 1e-12·ω (ω = 1e6, ζ = 0.01, collocated,
/// g = 5e6, so every βₖ/ω ≈ 5e6 ≫ the spacing 1e-6 rad/s) were refused: Err "the Aberth
/// iteration did not converge in 600 sweeps" (dense κ = 1.1). Newton's roots from
/// neighbouring poles met, and the Aberth–Ehrlich iteration on 400 roots within 2e-4 rad/s
/// did not converge. Expected: Ok.
///
/// Fixed by the deflation of nearly equal poles: the 200 upper poles are one cluster, its
/// 199 inner roots are the eigenvalues of its compression (dlaed2's rotated entries for a
/// pair), Newton polishes them on the undeflated `Fⱼ` and the Weierstrass–Gerschgorin
/// certificate of the undeflated determinant encloses them. Now: Ok, 398 deflated roots,
/// none clustered, inner radii ≤ 3.1e-15 rad/s (3e-9 of the spacing), the two real roots
/// (−1.59e9, −627.5) to 2.4e-9 |λ|; 0.07 s (0.13 s with a filter).
#[test]
fn two_hundred_modes_spaced_1e_12() {
    let n = 200;
    let omegas: Vec<f64> = (0..n).map(|k| 1e6 * (1.0 + 1e-12 * k as f64)).collect();
    let b: Vec<f64> = (0..n)
        .map(|k| 0.5 + 1.5 * ((k * 7919) % 13) as f64 / 13.0)
        .collect();
    let g = 1e3 * 1e6 / n as f64;
    let mut cases = vec![Case::new(&omegas, &vec![0.01; n], &b, &b, g, None)];
    for filter in [Some((1e6, 1u8)), Some((1e6, 2)), Some((1e3, 2))] {
        cases.push(Case::new(&omegas, &vec![0.01; n], &b, &b, g, filter));
    }
    let stats = assert_all_clean("200 modes spaced 1e-12", &cases);
    assert_eq!(stats.deflated_cases, cases.len(), "{stats:?}");
    assert_eq!(stats.clustered_cases, 0, "{stats:?}");
    assert!(stats.slowest < 10.0, "slowest solve {:.1} s", stats.slowest);
    // The inner roots are resolved far below their spacing (1e-6 rad/s).
    let solved = solve(cases[0].data().unwrap(), true, None).unwrap();
    assert_eq!(solved.deflated, 2 * (n - 1));
    // (`radii` about the exact `π + δ`; `error_bound` adds the rounding of `fl(π + δ)`,
    // 2ε|λ| = 4e-10 rad/s, which a user comparing values meets.)
    let inner: Vec<usize> = (0..solved.roots.len())
        .filter(|&k| (solved.eigenvalue(k).norm() - 1e6).abs() < 1.0)
        .collect();
    let worst = inner.iter().map(|&k| solved.radii[k]).fold(0.0, f64::max);
    eprintln!(
        "200 modes spaced 1e-12: {} inner roots, largest radius {worst:.2e} rad/s",
        inner.len()
    );
    assert_eq!(inner.len(), 2 * (n - 1));
    assert!(worst < 1e-3 * 1e-6, "inner radius {worst:e}");
}

/// A closed-loop root near 0 is stored as `π + δ` with `π` a far pole (here the
/// first-order filter's, −8.6e9 rad/s), so its value is quantised to ulp(8.6e9) ≈ 1.9e-6
/// and its radius is of that size. Inputs: ω = [1e-4, 200, 700, 2e7] rad/s, ζ = [0.1,
/// 0.999, 0.3, 0.01], b = s = [1e-6, −1.5, −0.1, 0.2], g = 1e9, first order ω_c = 8.6e9.
/// Observed: root −5.7220458984375e-6 (= −6 × 2⁻²⁰), radius 3.15e-5 = 5.5|λ| (the disk
/// contains 0: the sign of a stable real root is undecided), κ = 1.0; the direct
/// evaluation of f puts the true root 6.4e-7 away (11 % error) with an evaluation error of
/// 5e-20. Without the first mode (3 modes): −1.7166e-5, radius 0.99|λ|, 3.5 % error.
/// Expected: radius ≲ 1e-12 |λ| (the root is perfectly conditioned; the dense solver
/// cannot check it: ε‖A‖ ≈ 1e-6). Milder everywhere else: near-zero roots at high gain
/// (|λ| ≲ 1e-8 × the pole scale) get radii 1e-6..1e-1 |λ|.
///
/// Fixed: a root with `|λ| ≤ 1e-6 |π|` is stored from 0 (`PoleRoot::origin`, Newton
/// continued from 0). Now: −6.3635e-6 with radius 3.1e-12 |λ| (N = 4) and −1.7771e-5 with
/// 2.2e-12 |λ| (N = 3), the direct Newton step 0 in both; checked to 1e-10 / 1e-12 below.
#[test]
fn near_zero_root_is_stored_from_zero() {
    let cases = [
        Case::new(
            &[1e-4, 200.0, 700.0, 2e7],
            &[0.1, 0.999, 0.3, 0.01],
            &[1e-6, -1.5, -0.1, 0.2],
            &[1e-6, -1.5, -0.1, 0.2],
            1e9,
            Some((8.6e9, 1)),
        ),
        Case::new(
            &[200.0, 700.0, 2e7],
            &[0.999, 0.3, 0.01],
            &[-1.5, -0.1, 0.2],
            &[-1.5, -0.1, 0.2],
            1e9,
            Some((8.6e9, 1)),
        ),
    ];
    let mut msg = String::new();
    for case in &cases {
        let data = case.data().unwrap();
        let solved = solve(data.clone(), true, None).unwrap();
        for k in 0..solved.roots.len() {
            let l = solved.eigenvalue(k);
            if solved.roots[k].exact {
                continue;
            }
            let (f, fp, rounding) = direct_f(&data, l);
            let truth = l - f / fp;
            let well_conditioned = rounding / fp.norm() < 1e-12 * l.norm();
            if l.norm() < 1e-3 {
                eprintln!(
                    "N = {}: root {k} = {l:?} (pole {}, origin {}): radius {:.2e} |λ|, error {:.2e} |λ|",
                    case.omegas.len(),
                    solved.roots[k].pole,
                    solved.roots[k].origin,
                    solved.radii[k] / l.norm(),
                    (truth - l).norm() / l.norm()
                );
            }
            if well_conditioned
                && (solved.radii[k] > 1e-10 * l.norm() || (truth - l).norm() > 1e-12 * l.norm())
            {
                msg.push_str(&format!(
                    "N = {}: root {k} = {l:?} on pole {} = {:?}: radius {:.2e} = {:.2}|λ|, the direct Newton step gives {truth:?} ({:.1e} relative error)\n",
                    case.omegas.len(), solved.roots[k].pole, data.pole(solved.roots[k].pole), solved.radii[k],
                    solved.radii[k] / l.norm(), (truth - l).norm() / l.norm()
                ));
            }
        }
    }
    assert!(msg.is_empty(), "{msg}");
}

/// The same quantisation makes a near-zero root coincide (in `π + δ` arithmetic) with the
/// root of a weakly coupled overdamped mode whose slow pole is 1 % away: Err "an eigenvalue
/// enclosure is not finite (coincident roots)". Inputs: the 3-mode case above plus a first
/// mode ω = 1.7e-4, ζ = 5 (slow pole −1.717e-5), b = s = 1e-10. The two roots are 2e-7
/// apart and well conditioned. Expected: Ok. (ω = 1e-4 or 3e-4 instead: Ok.)
///
/// Fixed by the storage from 0. Now: Ok, worst radius 6.0e-12 |λ|, dense ratio 7.3e-4.
#[test]
fn near_zero_root_next_to_a_weak_overdamped_mode() {
    let case = Case::new(
        &[1.7e-4, 200.0, 700.0, 2e7],
        &[5.0, 0.999, 0.3, 0.01],
        &[1e-10, -1.5, -0.1, 0.2],
        &[1e-10, -1.5, -0.1, 0.2],
        1e9,
        Some((8.6e9, 1)),
    );
    assert_all_clean("near-zero root next to a weak overdamped mode", &[case]);
}

/// The root set is not exactly conjugate-symmetric, contrary to the docs of `roots`
/// ("conjugate pairs adjacent") and of `attach` ("conjugate roots with conjugate poles"):
/// after the Aberth–Ehrlich path a pair can be attached to non-conjugate poles (even an
/// `Im > 0` root to an `Im < 0` pole, or to two real poles of different modes), and
/// `π + δ` rounds differently for the two. Inputs: N = 1, ω = 5e4, ζ = 0.999, b = s = 10,
/// g = 6.8e10, Butterworth ω_c = 3 rad/s. Observed: −11006.172563503802 + 25781.87i on
/// pole 1 (the mode's lower pole), −11006.172563503806 − 25781.87i on pole 3 (the filter's
/// lower pole); the real root −77891.9 is on pole 0. Harmless in size (1e-16..5e-14
/// relative, within the radii) but exact pairing by equality fails. Also the order: after
/// Newton from an upper pole lands in the lower half-plane, the pair is stored `Im < 0`
/// first (ω = [680, 2.6e4, 6.5e4, 6.1e5, 2.2e7], ζ = [18, 0.48, 0.21, 0.25, 8], b = [−1,
/// 0.8, 2, 0.4, 0.76], s = [0.4, 2.96, 0.32, 0.08, −7], g = 1.5e7, Butterworth 2e8: roots 2,
/// 3 = −5.917e7 ∓ 6.688e7i, root 2 on the upper pole 2). Expected: λ, then λ̄ exactly.
///
/// Fixed (`roots::exactly_symmetric`, before the certificate): each pair `Im > 0` first; on
/// conjugate poles the offsets are conjugate; otherwise the second root is stored from 0
/// as the exact conjugate (or, near its pole, its offset is corrected to hit it).
#[test]
fn conjugate_pairs_are_exactly_symmetric() {
    let cases = [
        Case::new(&[5e4], &[0.999], &[10.0], &[10.0], 6.8e10, Some((3.0, 2))),
        Case::new(
            &[2000.0, 70000.0],
            &[2.0, 0.999],
            &[-0.68, 10.0],
            &[-0.7, 10.0],
            3e4,
            None,
        ),
        Case::new(
            &[680.0, 26000.0, 65000.0, 610000.0, 22000000.0],
            &[18.0, 0.48, 0.21, 0.25, 8.0],
            &[-1.0, 0.8, 2.0, 0.4, 0.76],
            &[0.4, 2.96, 0.32, 0.08, -7.0],
            1.5e7,
            Some((2e8, 2)),
        ),
    ];
    let mut msg = String::new();
    for case in &cases {
        let solved = solve(case.data().unwrap(), true, None).unwrap();
        let l: Vec<c64> = (0..solved.roots.len())
            .map(|k| solved.eigenvalue(k))
            .collect();
        let mut k = 0;
        while k < l.len() {
            if l[k].im == 0.0 {
                k += 1;
                continue;
            }
            if l[k].im > 0.0 && k + 1 < l.len() && l[k + 1] == l[k].conj() {
                k += 2;
                continue;
            }
            msg.push_str(&format!(
                "{:?}: root {k} = {:?} (pole {}), next {:?} (pole {:?})\n",
                case.omegas,
                l[k],
                solved.roots[k].pole,
                l.get(k + 1),
                solved.roots.get(k + 1).map(|r| r.pole)
            ));
            k += 2;
        }
    }
    assert!(msg.is_empty(), "{msg}");
}

/// A genuinely complex, well-conditioned pair with |Im λ| < 1e-9 |λ| is forced onto the
/// real axis (`secular::symmetrise` treats |Im| ≤ 1e-9 |λ| as real), which duplicates a
/// real root: Err "an eigenvalue enclosure is not finite (coincident roots)". It arises
/// when two overdamped modes have nearly equal real poles and opposite-sign weights.
/// Inputs: ω = [1e4, 1e4(1 + 1e-10)], ζ = [1.001, 1.001], b = [1.9, 1.3], s = [−1.7, 1.9],
/// g = 1e-7, no filter. Dense: −9562.674615957443 ± 1.5873e-6i (Im/|λ| = 1.7e-10, every
/// dense κ ≤ 44, dense error ≈ 6e-9); `solve(.., false, ..)` returns the real double root
/// −9562.674615957429 twice. Same at gap 1e-12 (g 9e-10..9e-9) and 1e-9 (g 3e-7); with
/// Im/|λ| ≥ 1.7e-9 it is solved. Seen in the random sweep with ζ ≈ 6.8 modes 1e-7 apart.
/// Expected: Ok with the complex pair (or a clustered disk).
///
/// Fixed (`roots::pair_conjugates` instead of `secular::symmetrise`): roots off the axis by
/// more than 64 ε |λ| are paired with a conjugate partner within half their imaginary
/// parts, the unpaired near-real ones are real. Now: Ok, isolated, radius ≤ 1.9e-15 |λ|,
/// dense ratio 3.1e-3.
#[test]
fn complex_pair_with_tiny_imaginary_part_is_kept_complex() {
    let cases = [
        Case::new(
            &[1e4, 1e4 * (1.0 + 1e-10)],
            &[1.001, 1.001],
            &[1.9, 1.3],
            &[-1.7, 1.9],
            1e-7,
            None,
        ),
        Case::new(
            &[935902618.1094184, 935902711.6996802],
            &[6.803728846937718, 6.8037295267961175],
            &[0.9062557390419983, 0.003934617794479768],
            &[0.22556111526180822, -1.6631484821441291],
            15672283.8669266,
            Some((121879.54443590235, 2)),
        ),
    ];
    assert_all_clean("complex pair with tiny Im", &cases);
}

/// Minor: `bₖsₖ` underflowing to 0 with both nonzero makes the mode "decoupled", then the
/// data are refused with a wrong message ("mode 1 is actuated but not sensed ...").
/// Inputs: ω = [1e2, 1e3], ζ = 0.01, b = s = [1, 1e-170], g = 1. Expected: Ok (the mode is
/// decoupled to rounding) or a message that says what is wrong.
///
/// Fixed: both nonzero with an underflowing product is decoupled to rounding (radius the
/// first-order shift, here 0); exactly one zero is refused with its own message. Now: Ok.
#[test]
fn underflowing_weight_is_decoupled_to_rounding() {
    let case = Case::new(
        &[1e2, 1e3],
        &[0.01, 0.01],
        &[1.0, 1e-170],
        &[1.0, 1e-170],
        1.0,
        None,
    );
    assert_all_clean("b·s underflow", &[case]);
}

// ---------------------------------------------------------------------------------------
// Exploration (slow; prints).

/// Seeded random sweep over everything, including gaps down to exact repeats: prints the
/// failures and the worst ratios of the passing cases. `SEED`, `COUNT`, `MAXN`.
///
/// Run after the fixes (SEED = 1, 2, 3, COUNT = 300, MAXN = 40): 3, 3 and 4 failures of
/// 300, all "the Aberth iteration produced a non-finite step" on well-conditioned loops
/// (dense κ ≤ 2e2): pairs of modes a few ulps apart (relative gap ~1e-15, not bitwise
/// equal, so not deflated) with weights far above the gap, e.g. ω = 5433.533824473343 and
/// …349, ζ = 0.2, b = [−0.0438, −0.354], s = [0.0204, 0.615], g = 1.49e5, first order
/// ω_c = 24302. Passing cases: worst dense ratio 0.017, direct 0.078, radius 9.2e-9 |λ|.
/// The same family as `two_hundred_modes_spaced_1e_12`.
///
/// After the deflation of nearly equal poles (SEED = 1..12, COUNT = 500): 2 failures of
/// 6000, both refused without the deflation too, of other families: SEED = 9, N = 35,
/// ζ = 5, two real fast poles 6e-7 apart (−5960873.17798) with weights of opposite sign,
/// whose roots are the complex pair −5960873.177979516 ± 5.4e-7i (|Im| = 9e-14 |λ|; Newton
/// from a real pole stays real, so such a cluster is not deflated); SEED = 8, N = 5,
/// Butterworth ω_c = 1.8 rad/s below modes 170.7 rad/s..5.5e8 rad/s at g = 4.4e8 (Newton
/// fails from the undamped 170.7 rad/s pole and the filter's). Passing cases: worst dense
/// ratio 0.042, direct 0.125, radius 9.2e-9 |λ|.
#[test]
#[ignore = "manual random sweep: SEED, COUNT, MAXN"]
fn explore_random_sweep_manually() {
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (seed, count, max_n) = (
        env("SEED", 1),
        env("COUNT", 300) as usize,
        env("MAXN", 40) as usize,
    );
    let all_gaps = [0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-7];
    let cases = random_cases(seed, count, 1, max_n, &GAMMAS, &all_gaps);
    let mut stats = Stats::default();
    let mut failures = 0;
    for case in &cases {
        let o = check(case);
        if o.problems.is_empty() {
            stats.add(&o);
        } else {
            failures += 1;
            eprintln!(
                "FAIL N = {}, g = {:e}, filter = {:?}",
                case.omegas.len(),
                case.g,
                case.filter
            );
            if case.omegas.len() <= 6 {
                eprintln!("  {case:?}");
            }
            for p in o.problems.iter().take(3) {
                eprintln!("  - {p}");
            }
        }
    }
    eprintln!("{failures} failures of {count}; passing: {stats:?}");
}
