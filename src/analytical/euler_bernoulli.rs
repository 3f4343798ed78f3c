//! The Euler–Bernoulli cantilever: the roots of `1 + cos λ cosh λ = 0` and the scaled 4×4
//! frequency determinant with an optional tip body (its frequencies:
//! [`Cantilever`](super::Cantilever)).

use std::f64::consts::PI;

use super::basis::{det4, hyperbolic_pair, trigonometric_pair};
use super::params::Params;
use super::roots::brent;

/// The first n roots βₙL of 1 + cos(βL) cosh(βL) = 0 (1.875104, 4.694091, 7.854757, 10.995541,
/// ...), to ~1e-14 relative.
///
/// The `k`-th root lies in `((k−1)π, kπ)`, where `cos λ + 1/cosh λ` (the equation divided
/// by `cosh λ`, which cannot overflow) changes sign exactly once; it is found by Brent's
/// method to a few ulps.
pub(super) fn cantilever_roots(n: usize) -> Vec<f64> {
    let g = |x: f64| x.cos() + 1.0 / x.cosh();
    (1..=n)
        .map(|k| {
            let a = (k - 1) as f64 * PI;
            let b = k as f64 * PI;
            brent(g, a, b, g(a), g(b))
        })
        .collect()
}

/// Scaled frequency determinant `Δ(λ)` of the Euler–Bernoulli cantilever with a tip body
/// (module documentation of [`super`]): zero exactly at the natural frequencies.
pub(super) fn euler_bernoulli_determinant(p: &Params, lam: f64) -> f64 {
    let lam2 = lam * lam;
    let lam4 = lam2 * lam2;
    let (hyp, weight) = hyperbolic_pair(lam2);
    let trig = trigonometric_pair(lam);
    let columns = [
        (hyp[0], lam2),
        (hyp[1], lam2),
        (trig[0], -lam2),
        (trig[1], -lam2),
    ];
    let mut m = [[0.0; 4]; 4];
    for (k, (col, q)) in columns.iter().enumerate() {
        // f″ = q f, f‴ = q f′; tip body displacement (w + ĉ w′)(1)
        let body = col.f1 + p.c * col.d1;
        m[0][k] = col.f0;
        m[1][k] = col.d0;
        m[2][k] = q * col.d1 + lam4 * p.mu * body;
        // moment row plus ĉ × shear row (moment about the body's centre, free of μ)
        m[3][k] = q * (col.f1 + p.c * col.d1) - lam4 * p.j * col.d1;
    }
    det4(m) * weight
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::beam::{TipBody, UniformBeam};
    use crate::analytical::params::frequency_scale;
    use crate::analytical::test_beams::{assert_close, euler_bernoulli, heavy, rect, BODY};

    #[test]
    fn euler_bernoulli_roots_match_published_values() {
        // Published cantilever roots of 1 + cos βL cosh βL = 0 (Blevins 1979, Table 8-1,
        // to 6 digits; Thomson, Theory of Vibration, App. D: 1.8751, 4.6941, 7.8548); the
        // 16-digit values agree with the mpmath shooting script:
        // 1.8751040687119612, 4.6940911329741746, 7.8547574382376126, 10.995540734875467,
        // 14.137168391046471).
        let published = [
            1.875104068711961,
            4.694091132974175,
            7.854757438237613,
            10.995540734875467,
            14.13716839104647,
        ];
        assert_close(&cantilever_roots(5), &published, 1e-14, "βL roots");
        assert!(cantilever_roots(0).is_empty());
    }

    #[test]
    fn euler_bernoulli_roots_satisfy_equation_and_asymptotics() {
        // 1 + cos λ cosh λ = 0, i.e. cos λ = −1/cosh λ; λₙ → (n − ½)π with
        // |λₙ − (n − ½)π| ≈ 2 e^{−(n−½)π} (standard asymptotics).
        let roots = cantilever_roots(60);
        for (k, &l) in roots.iter().enumerate() {
            let n = k as f64 + 1.0;
            assert!((l.cos() + 1.0 / l.cosh()).abs() < 4.0 * f64::EPSILON * l);
            let asym = (n - 0.5) * PI;
            assert!((l - asym).abs() <= 2.5 * (-asym).exp() + 4.0 * f64::EPSILON * l);
            if k > 0 {
                assert!(l > roots[k - 1] + 2.8);
            }
        }
    }

    #[test]
    fn euler_bernoulli_without_tip_is_roots_squared() {
        // ωₙ = (βₙL)² √(EI/(I₁L⁴)) (textbook).
        let beam = rect(37.0);
        let scale = frequency_scale(&beam);
        let expected: Vec<f64> = cantilever_roots(20).iter().map(|l| l * l * scale).collect();
        assert_close(
            &euler_bernoulli(&beam, None, 20),
            &expected,
            1e-14,
            "EB no tip",
        );
    }

    #[test]
    fn euler_bernoulli_tip_mass_ratio_one_matches_literature() {
        // Point mass M_t = I₁L (c = I_o = 0): λ² = 1.557298, 16.25009, 50.89584
        // (λ⁴ = ω² I₁L⁴/EI; the classical tip-mass values, cf. Laura, Pombo & Susemihl
        // 1974, as tabulated in Math. Probl. Eng. 2017, 1568019, Table 1, last column).
        // mpmath shooting: 1.557297861, 16.25008516, 50.89584283.
        let beam = rect(50.0);
        let tip = TipBody {
            mass: beam.mass_per_length * beam.length,
            offset: 0.0,
            rotary_inertia: 0.0,
        };
        let omega = euler_bernoulli(&beam, Some(&tip), 3);
        let lam2: Vec<f64> = omega.iter().map(|&w| w / frequency_scale(&beam)).collect();
        assert_close(&lam2, &[1.557298, 16.25009, 50.89584], 4e-7, "λ²");
        assert_close(
            &lam2,
            &[1.557297861, 16.25008516, 50.89584283],
            1e-9,
            "λ² (mpmath)",
        );
        // Classical frequency equation 1 + cos λ cosh λ + μ λ (cos λ sinh λ − sin λ cosh λ) = 0.
        for &l2 in &lam2 {
            let l = l2.sqrt();
            let mu = 1.0;
            let residual =
                1.0 + l.cos() * l.cosh() + mu * l * (l.cos() * l.sinh() - l.sin() * l.cosh());
            let size = 1.0 + l.cosh() * (1.0 + 2.0 * mu * l);
            assert!(residual.abs() < 1e-13 * size, "λ = {l}: {residual:e}");
        }
        // Heavier point masses only lower every frequency (Rayleigh), and the fundamental
        // tends to the massless-spring value √(3EI/(M_t L³)).
        let huge = TipBody {
            mass: 1e6 * beam.mass_per_length * beam.length,
            ..tip
        };
        let w1 = euler_bernoulli(&beam, Some(&huge), 1)[0];
        let spring = (3.0 * beam.bending_stiffness / (huge.mass * beam.length.powi(3))).sqrt();
        // effective beam mass 33/140 I₁L: ω₁ ≈ spring / √(1 + 0.2357/μ)
        assert!((w1 / spring - 1.0).abs() < 2e-7, "{w1} vs {spring}");
    }

    #[test]
    fn euler_bernoulli_tip_body_matches_shooting() {
        // mpmath shooting (EB), L/h = 20, tip "body" and "heavy".
        let beam = rect(20.0);
        let body = [
            166.83395310810215,
            1713.9110158066242,
            4749.529274644982,
            10198.361745124519,
            18804.471167678552,
            30472.286756186986,
        ];
        assert_close(
            &euler_bernoulli(&beam, Some(&BODY), 6),
            &body,
            1e-13,
            "EB body",
        );
        let heavy_ref = [
            43.84015021916208,
            1143.2785503397668,
            3951.0019277505703,
            9652.398314017963,
            18416.07027047939,
            30162.53224064824,
        ];
        assert_close(
            &euler_bernoulli(&beam, Some(&heavy(&beam)), 6),
            &heavy_ref,
            1e-13,
            "EB heavy",
        );
        // EB uses I₁, EI, L only: I₃ and kGA must not matter.
        let other = UniformBeam {
            rotary_inertia_per_length: 1e9,
            shear_stiffness: 1.0,
            ..beam
        };
        assert_eq!(
            euler_bernoulli(&other, Some(&BODY), 6),
            euler_bernoulli(&beam, Some(&BODY), 6)
        );
    }
}
