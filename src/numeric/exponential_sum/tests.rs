use super::*;

fn damped_sine(a: f64, w: f64) -> ExponentialSum {
    // e^{−at} sin(ωt) = Re[(−i) e^{(−a+iω)t}]
    ExponentialSum {
        amplitudes: vec![c64::new(0.0, -1.0)],
        rates: vec![c64::new(-a, w)],
    }
}

#[test]
fn peak_of_a_damped_sine_is_at_the_closed_form_time() {
    // Reference: d/dt[e^{−at} sin ωt] = 0 ⇒ t* = atan(ω/a)/ω, the global maximum.
    let (a, w) = (30.0, 2000.0);
    let y = damped_sine(a, w);
    let peak = y.peak_abs(1.0).unwrap();
    let t_star = (w / a).atan() / w;
    // |y| is flat at its maximum: the value is located to round-off, the time to ~√ε.
    assert!(
        (peak.time - t_star).abs() < 1e-7 * t_star,
        "{} vs {t_star}",
        peak.time
    );
    let value = (-a * t_star).exp() * (w * t_star).sin();
    assert!((peak.value - value).abs() < 1e-14);
}

#[test]
fn the_follower_climbs_a_lobe_wider_than_its_window_to_the_closed_form_peak() {
    // A slow damped sine (one lobe of 0.79 ms) plus a small fast ripple that sets the
    // scan's grid; started at a fifth of the peak time with a window 50× narrower than
    // the lobe. Reference: the closed-form peak of the slow part, moved by the ripple
    // by less than its amplitude's share.
    let (a, w) = (30.0, 2000.0);
    let mut y = damped_sine(a, w);
    y.amplitudes.push(c64::new(1e-9, 0.0));
    y.rates.push(c64::new(-10.0, 3e6));
    let t_star = (w / a).atan() / w;
    let peak = y.peak_near(0.2 * t_star, 0.02 * t_star);
    assert!(
        (peak.time - t_star).abs() < 1e-6 * t_star,
        "{} vs {t_star}",
        peak.time
    );
    let value = (-a * t_star).exp() * (w * t_star).sin();
    assert!(
        (peak.value - value).abs() < 2e-9,
        "{} vs {value}",
        peak.value
    );
    // Without the ripple the maximum is found to the time tolerance's √ level.
    let clean = damped_sine(a, w).peak_near(0.2 * t_star, 0.02 * t_star);
    assert!((clean.time - t_star).abs() < 1e-7 * t_star);
    assert!((clean.value - value).abs() < 1e-15);
}

#[test]
fn peak_finds_a_small_fast_component_on_top_of_a_slow_one() {
    // cos(t) + 0.05 cos(300 t): the maximum 1.05 at t = 0 is easy; shift the fast one so
    // the true peak is between coarse samples: cos(t) + 0.05 cos(300 (t − 0.0123)).
    let t0 = 0.0123;
    let fast = c64::new(0.0, -300.0 * t0).exp() * 0.05;
    let y = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0), fast],
        rates: vec![c64::new(-1e-3, 1.0), c64::new(-1e-3, 300.0)],
    };
    let peak = y.peak_abs(20.0).unwrap();
    // Brute force on a very fine grid.
    let brute = (0..2_000_000)
        .map(|i| y.value(i as f64 * 1e-5).abs())
        .fold(0.0, f64::max);
    assert!(peak.value >= brute * (1.0 - 1e-12));
    // The brute-force grid (2000 points per fast period) is low by at most ~(πh/T)²/2.
    assert!(peak.value <= brute * (1.0 + 1e-5));
}

#[test]
fn last_crossing_of_a_decaying_cosine_matches_a_fine_search() {
    let y = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0)],
        rates: vec![c64::new(-5.0, 60.0)],
    };
    let level = 0.02;
    let t = y.last_crossing(level, 10.0).unwrap().unwrap();
    assert!((y.value(t).abs() - level).abs() < 1e-10);
    // After it, |y| stays below the level; just before, it is above somewhere close.
    assert!((0..10_000).all(|i| y.value(t + 1e-9 + i as f64 * 1e-4).abs() < level));
    let envelope_time = (1.0 / level).ln() / 5.0; // e^{−5t} = level
    assert!(t <= envelope_time && t > envelope_time - 2.0 * std::f64::consts::PI / 60.0);
}

#[test]
fn last_crossing_is_not_fooled_by_peaks_between_samples() {
    // Reference: a brute-force scan at 1000 points per fast period. A slow decaying
    // cosine plus a small fast ripple whose peaks poke above the level between the
    // search grid's samples late in the decay.
    let y = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0), c64::new(0.004, 0.0)],
        rates: vec![c64::new(-3.0, 40.0), c64::new(-0.5, 2300.0)],
    };
    let level = 0.02;
    let t = y.last_crossing(level, 20.0).unwrap().unwrap();
    let step = 2.0 * std::f64::consts::PI / 2300.0 / 1000.0;
    let brute = (0..((20.0 / step) as usize))
        .map(|i| i as f64 * step)
        .rfind(|&s| y.value(s).abs() >= level)
        .unwrap();
    assert!(
        (t - brute).abs() <= 2.0 * step,
        "{t} vs brute force {brute}"
    );
}

#[test]
fn growing_or_undamped_signals_never_settle() {
    let growing = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0)],
        rates: vec![c64::new(1e-3, 10.0)],
    };
    assert_eq!(growing.last_crossing(0.1, 100.0).unwrap(), None);
    let undamped = ExponentialSum {
        amplitudes: vec![c64::new(1.0, 0.0)],
        rates: vec![c64::new(0.0, 10.0)],
    };
    assert_eq!(undamped.last_crossing(0.1, 100.0).unwrap(), None);
}
