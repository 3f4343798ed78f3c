use faer::c64;

use super::*;

#[test]
fn one_mode_is_the_damped_oscillator() {
    // λ² + g b² λ + ω² = 0.
    for (omega, b, g) in [
        (3.0, 0.5, 0.1),
        (1e4, 2e3, 8e-5),
        (2.0, 1.0, 3.0),
        (1.0, 1.0, 1.9),
    ] {
        let roots = secular_roots(&[omega], &[b], &[b], g).unwrap();
        let beta = g * b * b;
        let disc = beta * beta - 4.0 * omega * omega;
        let exact = if disc < 0.0 {
            [
                c64::new(-beta / 2.0, (-disc).sqrt() / 2.0),
                c64::new(-beta / 2.0, -(-disc).sqrt() / 2.0),
            ]
        } else {
            [
                c64::new((-beta + disc.sqrt()) / 2.0, 0.0),
                c64::new((-beta - disc.sqrt()) / 2.0, 0.0),
            ]
        };
        for e in exact {
            let best = roots
                .roots
                .iter()
                .zip(&roots.radii)
                .map(|(r, radius)| ((r.value() - e).norm(), *radius))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            assert!(best.0 <= 1e-13 * omega, "{omega} {b} {g}: {best:?}");
            assert!(best.0 <= best.1, "not enclosed: {best:?}");
        }
    }
}

#[test]
fn overdamped_mode_goes_through_aberth() {
    let roots = secular_roots(&[1.0, 5.0], &[1.0, 0.3], &[1.0, 0.3], 20.0).unwrap();
    assert_eq!(roots.method, RootMethod::Aberth);
    assert_eq!(roots.roots.len(), 4);
    assert!(roots.roots.iter().filter(|r| r.value().im == 0.0).count() >= 2);
}
