//! Reference: brute force. Dense sampling of `y(t) = Re Σ aₖ e^{λₖ t}` (hundreds of points
//! per period of the fastest component), every sampled local maximum refined by an
//! independent golden-section search, and the crossing after the last point at or above the
//! level refined by bisection.
//!
//! Test goal: the certified searches of `ExponentialSum` (`peak_abs`, `last_crossing`)
//! agree with the brute force on random and adversarial sums: several modes, close
//! frequencies, fast small components, and late lobes that touch the level to within 1e-7.
//! The minimal failure of the former sampled search (a single decaying cosine whose last
//! lobe sat in the first backward step) is pinned with its closed-form answer.

mod common;

use common::Rng;
use faer::c64;
use smartbeam::numeric::exponential_sum::ExponentialSum;

fn golden_max(y: &ExponentialSum, mut a: f64, mut b: f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let f = |t: f64| y.value(t).abs();
    let (mut x1, mut x2) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..120 {
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + ratio * (b - a);
            f2 = f(x2);
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - ratio * (b - a);
            f1 = f(x1);
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}

/// Brute force on `[0, end]` with step `h`: the refined local maxima `(t, |y|)`, including
/// the end points.
fn local_maxima(y: &ExponentialSum, end: f64, h: f64) -> Vec<(f64, f64)> {
    let count = (end / h).ceil() as usize;
    let samples: Vec<f64> = (0..=count)
        .map(|i| y.value((i as f64 * h).min(end)).abs())
        .collect();
    let mut maxima = vec![(0.0, samples[0]), (end, samples[count])];
    for i in 1..count {
        if samples[i] >= samples[i - 1] && samples[i] >= samples[i + 1] {
            let (t, v) = golden_max(y, (i - 1) as f64 * h, ((i + 1) as f64 * h).min(end));
            maxima.push(if v >= samples[i] {
                (t, v)
            } else {
                (i as f64 * h, samples[i])
            });
        }
    }
    maxima
}

/// Brute-force last time with `|y| ≥ level` on `[0, end]`.
fn brute_last_crossing(y: &ExponentialSum, level: f64, end: f64, h: f64) -> f64 {
    let last = local_maxima(y, end, h)
        .into_iter()
        .filter(|&(_, v)| v >= level)
        .map(|(t, _)| t)
        .fold(0.0, f64::max);
    // |y(last)| ≥ level; the crossing lies before the next sample, which is below the level
    // (otherwise a later maximum would be at or above it).
    let (mut lo, mut hi) = (last, (last + h).min(end));
    while y.value(hi).abs() >= level && hi < end {
        lo = hi;
        hi = (hi + h).min(end);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if y.value(mid).abs() >= level {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// A random decaying sum: `modes` components, some in close pairs, optionally a fast small
/// one.
fn random_sum(rng: &mut Rng, modes: usize, fast: bool) -> ExponentialSum {
    let mut amplitudes = Vec::new();
    let mut rates = Vec::new();
    let mut k = 0;
    while k < modes {
        let w = rng.between(10.0, 200.0);
        let sigma = -rng.between(0.3, 6.0);
        let a = c64::new(rng.between(-1.0, 1.0), rng.between(-1.0, 1.0));
        amplitudes.push(a);
        rates.push(c64::new(sigma, w));
        k += 1;
        if k < modes && rng.next() < 0.4 {
            // A close frequency: beating.
            let a = c64::new(rng.between(-1.0, 1.0), rng.between(-1.0, 1.0));
            amplitudes.push(a);
            rates.push(c64::new(
                sigma * rng.between(0.9, 1.1),
                w * rng.between(0.99, 1.01),
            ));
            k += 1;
        }
    }
    if fast {
        amplitudes.push(c64::new(0.0, rng.between(0.001, 0.05)));
        rates.push(c64::new(
            -rng.between(50.0, 500.0),
            rng.between(2000.0, 5000.0),
        ));
    }
    ExponentialSum { amplitudes, rates }
}

fn fastest(y: &ExponentialSum) -> f64 {
    y.rates.iter().map(|l| l.norm()).fold(0.0, f64::max)
}

/// Time after which the tail bound is below `level` (the brute force need not look later).
fn tail_time(y: &ExponentialSum, level: f64) -> f64 {
    let mut t = 0.0;
    while y.tail_bound(t) >= level {
        t += 0.01;
    }
    t
}

#[test]
fn last_lobe_of_a_decaying_cosine_is_not_missed() {
    // Reference (issue 7): y = e^{−5t} cos(60.1995 t), level 0.02. The last lobe peaks at
    // t ≈ 0.7825 s with |y| just above 0.02; the former search returned 0.74094 s.
    let y = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0)],
        rates: vec![c64::new(-5.0, 60.1995)],
    };
    let t = y.last_crossing(0.02, 10.0).unwrap().unwrap();
    let brute = brute_last_crossing(&y, 0.02, 1.0, 2.0 * std::f64::consts::PI / 60.1995 / 4000.0);
    assert!((t - 0.78232).abs() < 1e-5, "{t}");
    assert!((t - brute).abs() <= 1e-10, "{t} vs brute force {brute}");
}

#[test]
fn certified_settling_time_agrees_with_brute_force_on_random_sums() {
    let mut rng = Rng(0x5EED_1234_ABCD_0001);
    for case in 0..150 {
        let y = random_sum(&mut rng, 1 + case % 5, case % 3 == 0);
        let y0 = y.value(0.0).abs().max(0.05);
        let level = y0 * rng.between(0.005, 0.3);
        let end = tail_time(&y, level);
        let h = 2.0 * std::f64::consts::PI / fastest(&y) / 300.0;
        let t = y.last_crossing(level, 1e3).unwrap().expect("decaying");
        let brute = brute_last_crossing(&y, level, end, h);
        assert!(
            (t - brute).abs() <= 1e-9 * brute.max(1e-3),
            "case {case}: certified {t} vs brute force {brute}"
        );
    }
}

#[test]
fn certified_settling_time_catches_lobes_touching_the_level() {
    // Adversarial: the level is set a hair (1e-7 relative) below or above a late local
    // maximum, so the answer jumps by a lobe on a change of the level that no fixed sampling
    // resolves.
    let mut rng = Rng(0xADD5_0000_0000_0007);
    let mut jumps = 0;
    for case in 0..80 {
        let y = random_sum(&mut rng, 1 + case % 4, false);
        let y0 = y.value(0.0).abs().max(0.05);
        let base = y0 * rng.between(0.01, 0.1);
        let end = tail_time(&y, base);
        let h = 2.0 * std::f64::consts::PI / fastest(&y) / 300.0;
        // The latest local maximum at or above the base level.
        let (_, lobe) = local_maxima(&y, end, h)
            .into_iter()
            .filter(|&(_, v)| v >= base)
            .fold((0.0, 0.0), |acc, m| if m.0 > acc.0 { m } else { acc });
        for factor in [1.0 - 1e-7, 1.0 + 1e-7] {
            let level = lobe * factor;
            let t = y.last_crossing(level, 1e3).unwrap().unwrap();
            let brute = brute_last_crossing(&y, level, tail_time(&y, level), h);
            assert!(
                (t - brute).abs() <= 1e-9 * brute.max(1e-3),
                "case {case}, level ×{factor}: certified {t} vs brute force {brute}"
            );
        }
        let below = y.last_crossing(lobe * (1.0 - 1e-7), 1e3).unwrap().unwrap();
        let above = y.last_crossing(lobe * (1.0 + 1e-7), 1e3).unwrap().unwrap();
        if below - above > 1e-3 {
            jumps += 1;
        }
    }
    // The construction really is adversarial: most cases jump by at least a lobe.
    assert!(jumps > 40, "only {jumps} of 80 cases jump");
}

#[test]
fn certified_peak_agrees_with_brute_force_on_random_sums() {
    let mut rng = Rng(0xBEEF_0000_0000_0003);
    for case in 0..150 {
        let y = random_sum(&mut rng, 1 + case % 6, case % 2 == 0);
        let end = rng.between(0.05, 3.0);
        let h = 2.0 * std::f64::consts::PI / fastest(&y) / 300.0;
        let brute = local_maxima(&y, end, h)
            .into_iter()
            .map(|(_, v)| v)
            .fold(0.0, f64::max);
        let peak = y.peak_abs(end).unwrap();
        assert!(
            peak.value >= brute * (1.0 - 1e-12),
            "case {case}: certified {} below brute force {brute}",
            peak.value
        );
        assert!(
            peak.upper_bound >= brute,
            "case {case}: bound below brute force"
        );
        assert!(
            peak.upper_bound <= peak.value * (1.0 + 1e-9),
            "case {case}: bound {} not tight at {}",
            peak.upper_bound,
            peak.value
        );
        assert!((y.value(peak.time).abs() - peak.value).abs() <= 1e-12 * peak.value);
    }
}

#[test]
fn certified_peak_finds_twin_maxima_straddling_any_block_edge() {
    // Adversarial for block searches: a growing signal (no envelope cut-off) whose maximum
    // sits at the end of a long, nearly flat stretch, and beats with a close frequency.
    let y = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0), c64::new(0.999, 0.0)],
        rates: vec![c64::new(0.2, 50.0), c64::new(0.2, 50.3)],
    };
    let end = 7.3;
    let brute = local_maxima(&y, end, 2.0 * std::f64::consts::PI / 50.3 / 2000.0)
        .into_iter()
        .map(|(_, v)| v)
        .fold(0.0, f64::max);
    let peak = y.peak_abs(end).unwrap();
    assert!(peak.value >= brute * (1.0 - 1e-12) && peak.upper_bound >= brute);
}

#[test]
fn searches_of_non_finite_signals_are_errors_not_answers() {
    let y = ExponentialSum {
        amplitudes: vec![c64::new(f64::INFINITY, 0.0)],
        rates: vec![c64::new(-1.0, 10.0)],
    };
    assert!(y.peak_abs(1.0).is_err());
    assert!(y.last_crossing(0.1, 1.0).is_err());
    // A bound that overflows inside the window is an error too, not an infinite "peak".
    let growing = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0)],
        rates: vec![c64::new(1e3, 1e4)],
    };
    assert!(growing.peak_abs(10.0).is_err());
}
