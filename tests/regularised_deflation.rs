//! Adversarial tests of the deflation of nearly equal poles
//! (`numeric::secular::general_poles::deflation`, its `near.rs`): clusters of 2, 3 and 50
//! modes at relative spacings 1e-14..1e-6, collocated, not, and with weights of mixed
//! sign, with and without first- and second-order filters, next to another mode, and on
//! both sides of the deflation's thresholds. Every root is checked as in
//! `regularised_adversarial.rs` (`regularised_harness`): matched to faer's dense eigenvalues
//! within its reported bound, the direct evaluation of `f` within it, no `Err` or panic.
//! Each test also checks that the deflation is exercised (`RegularisedLoop::deflated`).

mod regularised_harness;

use regularised_harness::*;
use smartbeam::analysis::regularised::solve;

// ---------------------------------------------------------------------------------------
// Nearly equal poles: their deflation (`general_poles/deflation.rs`).

/// How the weights of a cluster's modes are drawn.
#[derive(Clone, Copy, Debug)]
enum Weights {
    /// `b = s`, all `βₖ > 0`.
    Collocated,
    /// `s ≠ b`, same signs (`βₖ > 0`, different shapes).
    NonCollocated,
    /// `s ≠ b` with `bₖ` of mixed sign (`βₖ` of both signs).
    MixedSign,
}

const WEIGHTS: [Weights; 3] = [
    Weights::Collocated,
    Weights::NonCollocated,
    Weights::MixedSign,
];

/// `b, s` of `n` modes (deterministic, varied magnitudes).
fn weights(n: usize, kind: Weights) -> (Vec<f64>, Vec<f64>) {
    let b: Vec<f64> = (0..n)
        .map(|k| 0.5 + 1.5 * ((k * 7919) % 13) as f64 / 13.0)
        .collect();
    let shape = |k: usize| 0.3 + ((k * 31) % 7) as f64 / 7.0;
    match kind {
        Weights::Collocated => (b.clone(), b),
        Weights::NonCollocated => {
            let s = (0..n).map(|k| b[k] * shape(k)).collect();
            (b, s)
        }
        Weights::MixedSign => {
            let signed: Vec<f64> = (0..n)
                .map(|k| if (k * 5) % 3 == 1 { -b[k] } else { b[k] })
                .collect();
            let s = (0..n).map(|k| b[k] * shape(k)).collect();
            (signed, s)
        }
    }
}

/// `n` modes at `ω₀(1 + spacing·k)` with damping `zeta`, weights `kind`, the gain making
/// `Σ|βₖ| = gamma ω₀`, and the filter.
fn cluster(
    n: usize,
    spacing: f64,
    zeta: f64,
    gamma: f64,
    kind: Weights,
    filter: Option<(f64, u8)>,
) -> Case {
    let w0 = 1e6;
    let omegas: Vec<f64> = (0..n).map(|k| w0 * (1.0 + spacing * k as f64)).collect();
    let (b, s) = weights(n, kind);
    let total: f64 = b.iter().zip(&s).map(|(x, y)| (x * y).abs()).sum();
    Case::new(&omegas, &vec![zeta; n], &b, &s, gamma * w0 / total, filter)
}

/// The filters of the cluster tests: none, first order below and above the modes,
/// Butterworth at and below them.
const CLUSTER_FILTERS: [Option<(f64, u8)>; 5] = [
    None,
    Some((1e3, 1)),
    Some((1e9, 1)),
    Some((1e6, 2)),
    Some((1e3, 2)),
];

/// Pairs and triples of modes at relative spacings 1e-14..1e-6, collocated, not, and with
/// weights of mixed sign, weak to strong gains, with and without filters: every root
/// matched to the dense eigenvalues within its bound (and the direct evaluation).
#[test]
fn nearly_equal_pairs_and_triples() {
    let mut cases = Vec::new();
    for n in [2, 3] {
        for spacing in [1e-14, 1e-13, 1e-12, 1e-10, 1e-8, 1e-6] {
            for gamma in [1e-6, 1e-3, 1.0, 1e2] {
                for zeta in [0.01, 0.3] {
                    for kind in WEIGHTS {
                        for filter in CLUSTER_FILTERS {
                            cases.push(cluster(n, spacing, zeta, gamma, kind, filter));
                        }
                    }
                }
            }
        }
    }
    let stats = assert_all_clean("nearly equal pairs and triples", &cases);
    eprintln!("{} of {} cases deflated", stats.deflated_cases, cases.len());
    assert!(stats.deflated_cases > cases.len() / 2, "{stats:?}");
}

/// Fifty modes in one cluster at relative spacings 1e-14..1e-6.
#[test]
fn fifty_modes_in_one_cluster() {
    let mut cases = Vec::new();
    for spacing in [1e-14, 1e-12, 1e-10, 1e-8, 1e-6] {
        for gamma in [1e-3, 1.0, 1e3] {
            for kind in WEIGHTS {
                for filter in [None, Some((1e6, 1u8)), Some((1e6, 2)), Some((1e3, 2))] {
                    cases.push(cluster(50, spacing, 0.01, gamma, kind, filter));
                }
            }
        }
    }
    let stats = assert_all_clean("fifty modes in one cluster", &cases);
    eprintln!("{} of {} cases deflated", stats.deflated_cases, cases.len());
    assert!(stats.deflated_cases > cases.len() / 2, "{stats:?}");
    assert!(stats.slowest < 10.0, "slowest solve {:.1} s", stats.slowest);
}

/// A cluster (2, 3 or 50 modes spaced 1e-12) next to another mode, weakly or strongly
/// coupled, from 1e-6 to 1 relative away (inside and outside the candidate distance).
#[test]
fn cluster_next_to_another_mode() {
    let mut cases = Vec::new();
    for n in [2, 3, 50] {
        for distance in [1e-6, 1e-5, 1e-4, 1e-2, 1.0] {
            for far_weight in [1e-3, 1.0, 30.0] {
                for kind in [Weights::Collocated, Weights::MixedSign] {
                    for filter in [None, Some((1e6, 2))] {
                        let mut case = cluster(n, 1e-12, 0.01, 1.0, kind, filter);
                        let last = case.omegas[n - 1];
                        case.omegas.push(last * (1.0 + distance));
                        case.zetas.push(0.02);
                        case.b.push(far_weight);
                        case.s.push(far_weight);
                        cases.push(case);
                    }
                }
            }
        }
    }
    let stats = assert_all_clean("cluster next to another mode", &cases);
    eprintln!("{} of {} cases deflated", stats.deflated_cases, cases.len());
    assert!(stats.deflated_cases > cases.len() / 2, "{stats:?}");
}

/// A one-parameter family of cases.
type Family = Box<dyn Fn(f64) -> Case>;

/// A point where `deflated(x)` switches, by bisection on a log scale between `yes`
/// (deflated) and `no` (not): the pair `(deflated, not)` 1e-15 apart relatively.
fn switching_point(make: &dyn Fn(f64) -> Case, mut yes: f64, mut no: f64) -> (f64, f64) {
    let deflated = |x: f64| {
        let solved = solve(make(x).data().unwrap(), true, None).unwrap();
        solved.deflated > 0
    };
    assert!(
        deflated(yes) && !deflated(no),
        "no switch in [{yes:e}, {no:e}]"
    );
    for _ in 0..60 {
        let mid = (yes * no).sqrt();
        if deflated(mid) {
            yes = mid;
        } else {
            no = mid;
        }
    }
    (yes, no)
}

/// Both sides of the deflation's thresholds, found by bisection to 1e-15 relative: the
/// weak coupling (`|ρ| < 1e-3 |a| gap`: Newton from each pole, not deflated) and the
/// candidate distance (`1e-5 |p|`) on the spacing; the isolation and the `τ = 1e-2` error
/// on the distance of a Butterworth pole to a cluster of modes with its damping
/// (`ζ = 1/√2`, `ω_c = ω₀(1 + t)`). Clusters of 2, 3 and 50 modes, collocated and of mixed
/// sign; each side checked against the dense eigenvalues at the switch and a factor
/// 1 ± 1e-9 and 1 ± 1e-3 away.
#[test]
fn deflation_threshold_both_sides() {
    let mut cases = Vec::new();
    for n in [2, 3, 50] {
        for kind in [Weights::Collocated, Weights::MixedSign] {
            let mut families: Vec<(Family, f64, f64)> = Vec::new();
            for filter in [None, Some((1e6, 2u8))] {
                // Weak coupling: Σ|β| = 1e-9 ω₀ switches near a spacing of 1e-9.
                let weak = move |x: f64| cluster(n, x, 0.01, 1e-9, kind, filter);
                // Strong coupling: the candidate distance decides.
                let strong = move |x: f64| cluster(n, x, 0.01, 1.0, kind, filter);
                families.push((Box::new(weak), 1e-14, 1e-4));
                families.push((Box::new(strong), 1e-9, 1e-4));
            }
            let z = std::f64::consts::FRAC_1_SQRT_2;
            let near_filter =
                move |t: f64| cluster(n, 1e-12, z, 1e-3, kind, Some((1e6 * (1.0 + t), 2)));
            families.push((Box::new(near_filter), 1e-2, 1e-14));
            for (make, yes, no) in &families {
                let (deflated, not) = switching_point(make.as_ref(), *yes, *no);
                eprintln!("n = {n}, {kind:?}: deflated at {deflated:e}, not at {not:e}");
                let (down, up) = if deflated < not {
                    (deflated, not)
                } else {
                    (not, deflated)
                };
                for factor in [1.0, 1.0 + 1e-9, 1.0 + 1e-3] {
                    cases.push(make(down / factor));
                    cases.push(make(up * factor));
                }
            }
        }
    }
    let stats = assert_all_clean("both sides of the deflation thresholds", &cases);
    assert_eq!(stats.deflated_cases, cases.len() / 2, "{stats:?}");
}
