//! The Timoshenko cantilever: the wave numbers of the characteristic equation and the
//! scaled 4×4 frequency determinant, valid below and above the cut-off frequency (its
//! frequencies: [`Cantilever`](super::Cantilever)).

use super::basis::{det4, hyperbolic_pair, trigonometric_pair};
use super::params::Params;

/// Roots of the Timoshenko characteristic equation for `Λ = λ⁴`:
/// `(Q_α, Q_β, R_α, R_β)` with `R = −1/(Λs² + Q)`, all free of cancellation.
fn timoshenko_waves(lam4: f64, p: &Params) -> (f64, f64, f64, f64) {
    let d = lam4 * (p.s2 - p.r2);
    let sq = (d * d + 4.0 * lam4).sqrt();
    // plus = sq + d = 2(Λs² + Q_α) > 0, minus = sq − d = −2(Λs² + Q_β) > 0, plus·minus = 4Λ.
    let (plus, minus) = if d >= 0.0 {
        let plus = sq + d;
        (plus, 4.0 * lam4 / plus)
    } else {
        let minus = sq - d;
        (4.0 * lam4 / minus, minus)
    };
    let q_beta = -0.5 * minus - lam4 * p.s2;
    // Q_α Q_β = Λ(Λ r² s² − 1): no cancellation near the cut-off.
    let q_alpha = lam4 * (lam4 * p.r2 * p.s2 - 1.0) / q_beta;
    (q_alpha, q_beta, -2.0 / plus, 2.0 / minus)
}

/// Scaled frequency determinant `Δ(λ)` of the Timoshenko cantilever (module documentation
/// of [`super`], Numerics): continuous, pole-free, zero exactly at the natural frequencies.
pub(super) fn timoshenko_determinant(p: &Params, lam: f64) -> f64 {
    let lam4 = lam.powi(4);
    let (q_alpha, q_beta, r_alpha, r_beta) = timoshenko_waves(lam4, p);
    let (alpha_pair, weight) = hyperbolic_pair(q_alpha);
    let beta_pair = trigonometric_pair((-q_beta).sqrt());
    let columns = [
        (alpha_pair[0], r_alpha),
        (alpha_pair[1], r_alpha),
        (beta_pair[0], r_beta),
        (beta_pair[1], r_beta),
    ];
    let mut m = [[0.0; 4]; 4];
    for (k, (col, r)) in columns.iter().enumerate() {
        // tip slip w/L − ĉψ at ξ = 1
        let slip = r * col.d1 - p.c * col.f1;
        m[0][k] = r * col.d0;
        m[1][k] = col.f0;
        m[2][k] = -r * col.f1 - p.mu * slip;
        // moment row plus λ⁴ĉ × shear row: moment balance about the body's centre, free
        // of μ (better conditioned for heavy tip bodies; the determinant is unchanged)
        m[3][k] = col.d1 - lam4 * (p.j + p.c * r) * col.f1;
    }
    det4(m) * weight
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::beam::{SegmentTheory as Theory, TipBody, UniformBeam};
    use crate::analytical::cantilever::Cantilever;
    use crate::analytical::test_beams::{
        assert_close, euler_bernoulli, heavy, lambda, rect, timoshenko, BODY,
    };

    #[test]
    fn timoshenko_rectangular_matches_shooting() {
        // mpmath shooting (Timoshenko, no tip). L/h = 2 has its cut-off at λ = 5.213
        // (modes 4–12 above it), L/h = 5 at λ = 13.03 (modes 8–12 above it).
        let cases: [(f64, &[f64]); 4] = [
            (
                2.0,
                &[
                    4465.093364534373,
                    16885.97993532999,
                    35297.56655548647,
                    45838.47562054746,
                    59268.40116281881,
                    65479.34429764202,
                    80112.07946114168,
                    90463.22323773599,
                    100698.11680497717,
                    114564.55681392398,
                    124832.92443748144,
                    134906.27759308502,
                ],
            ),
            (
                5.0,
                &[
                    2036.4368536400332,
                    10967.419355108961,
                    26104.529710877956,
                    43339.451632336546,
                    61630.3052458535,
                    79978.36523706015,
                    97581.63541469187,
                    106433.08905098938,
                    116248.5270014831,
                    122777.1859337745,
                    136284.6153325308,
                    142982.3301370207,
                ],
            ),
            (
                10.0,
                &[
                    1041.6812834453954,
                    6243.1555307968265,
                    16420.452266184035,
                    29786.173896901313,
                    45342.67002274254,
                    62316.49171028929,
                ],
            ),
            (
                100.0,
                &[
                    104.98573584510623,
                    657.6210237247035,
                    1839.9430957789025,
                    3601.5152376308,
                    5944.929157553818,
                    8864.902911527593,
                ],
            ),
        ];
        for (slenderness, expected) in cases {
            let beam = rect(slenderness);
            let got = timoshenko(&beam, None, expected.len());
            assert_close(&got, expected, 1e-13, &format!("L/h = {slenderness}"));
        }
    }

    #[test]
    fn timoshenko_satisfies_huang_frequency_equation() {
        // Huang (1961) clamped–free frequency equation as given by Han, Benaroya & Wei
        // (1999), with b = λ², α, β = (1/√2)[∓(r²+s²) + √((r²−s²)² + 4/b²)]^½:
        //   2 + [b²(r²−s²)² + 2] cosh bα cos bβ − b(r²+s²)/√(1−b²r²s²) sinh bα sin bβ = 0,
        // continued above the cut-off (b²r²s² > 1) with bα → i bα′.
        for slenderness in [2.0, 3.5, 5.0, 10.0, 30.0] {
            let beam = rect(slenderness);
            let p = Params::new(&beam, None, Theory::Timoshenko).unwrap();
            let (r2, s2) = (p.r2, p.s2);
            for omega in timoshenko(&beam, None, 15) {
                let b = lambda(&beam, omega).powi(2);
                let root = ((r2 - s2).powi(2) + 4.0 / (b * b)).sqrt();
                let beta = (0.5 * ((r2 + s2) + root)).sqrt();
                let x = b * b * r2 * s2;
                let (even, odd, coef) = if x < 1.0 {
                    let alpha = (0.5 * (root - (r2 + s2))).sqrt();
                    (
                        (b * alpha).cosh(),
                        (b * alpha).sinh(),
                        1.0 / (1.0 - x).sqrt(),
                    )
                } else {
                    let alpha = (0.5 * ((r2 + s2) - root)).sqrt();
                    ((b * alpha).cos(), (b * alpha).sin(), 1.0 / (x - 1.0).sqrt())
                };
                let t1 = (b * b * (r2 - s2).powi(2) + 2.0) * even * (b * beta).cos();
                let t2 = b * (r2 + s2) * coef * odd * (b * beta).sin();
                let residual = 2.0 + t1 - t2;
                let size = 2.0 + t1.abs() + t2.abs();
                assert!(
                    residual.abs() < 1e-9 * size,
                    "L/h = {slenderness}, λ = {}: {residual:e} of {size:e}",
                    b.sqrt()
                );
            }
        }
    }

    #[test]
    fn timoshenko_tip_body_matches_shooting() {
        // mpmath shooting (Timoshenko with tip body: offset and rotary inertia nonzero).
        let cases: [(f64, Option<TipBody>, &[f64]); 3] = [
            (
                2.0,
                Some(BODY),
                &[
                    3412.077277994584,
                    14340.593856235511,
                    31191.57518869774,
                    44393.13547890208,
                    53968.73297926502,
                    62691.94156905101,
                    74411.52754795419,
                    84651.47336072173,
                    95935.87535007962,
                    106606.72733522454,
                    119718.78388210705,
                    127332.79562580488,
                ],
            ),
            (
                5.0,
                None, // heavy
                &[
                    174.1011527327987,
                    5509.299157357613,
                    15683.108950819249,
                    28853.882450512032,
                    44203.851661958906,
                    60896.92298582259,
                    78580.44641768803,
                    96562.40479279545,
                ],
            ),
            (
                20.0,
                Some(BODY),
                &[
                    166.69138998695894,
                    1704.6633139259488,
                    4679.404434401018,
                    9829.66195407211,
                    17624.146822521543,
                    27644.112805483877,
                ],
            ),
        ];
        for (slenderness, tip, expected) in cases {
            let beam = rect(slenderness);
            let tip = tip.unwrap_or_else(|| heavy(&beam));
            let got = timoshenko(&beam, Some(&tip), expected.len());
            assert_close(&got, expected, 1e-13, &format!("L/h = {slenderness}"));
        }
    }

    #[test]
    fn timoshenko_tends_to_euler_bernoulli() {
        // kGA = ∞ and I₃ = 0 is exactly Euler–Bernoulli (s = r = 0).
        let beam = rect(10.0);
        let eb_beam = UniformBeam {
            shear_stiffness: f64::INFINITY,
            rotary_inertia_per_length: 0.0,
            ..beam
        };
        for tip in [None, Some(BODY), Some(heavy(&beam))] {
            assert_close(
                &timoshenko(&eb_beam, tip.as_ref(), 12),
                &euler_bernoulli(&beam, tip.as_ref(), 12),
                1e-13,
                "exact limit",
            );
        }
        // Rectangular sections: ω_T < ω_EB and (ω_EB − ω_T)/ω_EB = O((h/L)²): the
        // normalised difference (ω_EB − ω_T)/ω_EB · (L/h)² settles to a constant as L/h
        // grows (first-order Timoshenko correction). The tip body is kept fixed in
        // dimensionless terms (μ = 0.5, ĉ = 0.1, ĵ = 0.01) so that only r² and s² change.
        let mut previous: Option<Vec<f64>> = None;
        for slenderness in [100.0, 300.0, 1000.0, 3000.0] {
            let beam = rect(slenderness);
            let m1l = beam.mass_per_length * beam.length;
            let tip = TipBody {
                mass: 0.5 * m1l,
                offset: 0.1 * beam.length,
                rotary_inertia: 0.01 * m1l * beam.length.powi(2),
            };
            let p = Params::new(&beam, None, Theory::Timoshenko).unwrap();
            let mut normalised = Vec::new();
            for tip in [None, Some(tip)] {
                let t = timoshenko(&beam, tip.as_ref(), 4);
                let e = euler_bernoulli(&beam, tip.as_ref(), 4);
                for (t, e) in t.iter().zip(&e) {
                    let rel = (e - t) / e;
                    let l = lambda(&beam, *e);
                    assert!(rel > 0.0, "Timoshenko must be lower");
                    assert!(rel < l * l * (p.r2 + p.s2), "{rel} at λ = {l}");
                    normalised.push(rel * slenderness.powi(2));
                }
            }
            if let Some(prev) = &previous {
                for (a, b) in normalised.iter().zip(prev) {
                    assert!((a / b - 1.0).abs() < 0.01, "{a} vs {b}");
                }
            }
            previous = Some(normalised);
        }
    }

    #[test]
    fn theory_ordering_timoshenko_shear_rayleigh_euler_bernoulli() {
        // Removing shear flexibility (kGA → ∞: Rayleigh beam) or rotary inertia
        // (I₃ = 0: shear beam) raises every frequency, EB is highest (Rayleigh's
        // principle / min–max). Also with a tip body.
        for slenderness in [2.0, 5.0, 20.0] {
            let beam = rect(slenderness);
            let rayleigh = UniformBeam {
                shear_stiffness: f64::INFINITY,
                ..beam
            };
            let shear = UniformBeam {
                rotary_inertia_per_length: 0.0,
                ..beam
            };
            for tip in [None, Some(BODY)] {
                let t = timoshenko(&beam, tip.as_ref(), 10);
                let r = timoshenko(&rayleigh, tip.as_ref(), 10);
                let s = timoshenko(&shear, tip.as_ref(), 10);
                let e = euler_bernoulli(&beam, tip.as_ref(), 10);
                for k in 0..10 {
                    assert!(t[k] < r[k] && r[k] < e[k], "mode {k}");
                    assert!(t[k] < s[k] && s[k] < e[k], "mode {k}");
                }
            }
        }
    }

    #[test]
    fn frequencies_fall_with_thickness_and_tip_inertia() {
        // Min–max monotonicity: λₙ (normalised by the EB scale) decreases as r², s² grow
        // (thicker beam), and adding tip mass or rotary inertia lowers every ωₙ.
        let mut previous: Option<Vec<f64>> = None;
        for slenderness in [100.0, 50.0, 20.0, 10.0, 5.0, 3.0, 2.0] {
            let beam = rect(slenderness);
            let lams: Vec<f64> = timoshenko(&beam, None, 15)
                .iter()
                .map(|&w| lambda(&beam, w))
                .collect();
            if let Some(prev) = &previous {
                for (a, b) in lams.iter().zip(prev) {
                    assert!(a < b, "L/h = {slenderness}");
                }
            }
            previous = Some(lams);
            let bare = timoshenko(&beam, None, 15);
            let point = TipBody {
                mass: 5.0,
                offset: 0.0,
                rotary_inertia: 0.0,
            };
            let with_point = timoshenko(&beam, Some(&point), 15);
            let no_rotary = TipBody {
                rotary_inertia: 0.0,
                ..BODY
            };
            let offset_only = timoshenko(&beam, Some(&no_rotary), 15);
            let with_body = timoshenko(&beam, Some(&BODY), 15);
            for k in 0..15 {
                assert!(with_point[k] < bare[k]);
                // same body plus its own rotary inertia: strictly more kinetic energy
                assert!(with_body[k] < offset_only[k]);
            }
        }
    }

    #[test]
    fn determinant_is_continuous_through_the_cut_off() {
        // The α-pair switches between cosh/sinh (or exponentials) and cos/sin at the
        // cut-off; the scaled determinant must be continuous there and at the
        // exponential/small-argument switch (Q_α = 1).
        for slenderness in [2.0, 5.0, 10.0] {
            let beam = rect(slenderness);
            for tip in [None, Some(BODY)] {
                let p = Params::new(&beam, tip.as_ref(), Theory::Timoshenko).unwrap();
                let lam_c = (1.0 / (p.r2 * p.s2)).powf(0.25);
                let (a, b) = (
                    timoshenko_determinant(&p, lam_c * (1.0 - 1e-12)),
                    timoshenko_determinant(&p, lam_c * (1.0 + 1e-12)),
                );
                assert!((a - b).abs() <= 1e-8 * a.abs().max(b.abs()), "{a} {b}");
                let cantilever = Cantilever::new(Theory::Timoshenko, &beam, None).unwrap();
                let omega_c = cantilever.cutoff_frequency();
                assert!((lambda(&beam, omega_c) / lam_c - 1.0).abs() < 1e-14);
                // Q_α = 1 switch: find λ with Q_α(λ) = 1 by bisection.
                let (mut lo, mut hi) = (1e-3, lam_c);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if timoshenko_waves(mid.powi(4), &p).0 > 1.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let (a, b) = (
                    timoshenko_determinant(&p, lo),
                    timoshenko_determinant(&p, hi),
                );
                assert!((a - b).abs() <= 1e-8 * a.abs().max(b.abs()), "{a} {b}");
            }
        }
    }
}
