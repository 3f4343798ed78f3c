//! Reference: `smartbeam::analytical::SteppedBeam` (Wittrick–Williams count on
//! the exact dynamic stiffness of a chain of uniform Timoshenko or Euler–Bernoulli segments,
//! arbitrary end supports, rigid tip body) against independent solutions:
//!
//! 1. one segment, clamped–free: the cantilever frequency equations (`analytical`'s 4×4
//!    closed-form determinants, themselves checked against 40-digit mpmath shooting), also
//!    with the beam cut into three equal segments;
//! 2. pinned–pinned: `ωₙ = (nπ/L)² √(EI/I₁)` (Euler–Bernoulli) and the two roots of the
//!    Timoshenko quadratic for `sin nπx/L` plus the uniform thickness-shear mode
//!    `√(kGA/I₃)`, evaluated here with the plain quadratic formula;
//! 3. Euler–Bernoulli clamped–clamped and free–free: `cos βL cosh βL = 1` (bisected here),
//!    published `βL` (Blevins 1979, Table 8-1);
//! 4. symmetry identities: a symmetric beam's modes are those of its half with a sliding
//!    (symmetric) or pinned (antisymmetric) midpoint — guided and pinned ends of
//!    Euler–Bernoulli beams from the clamped–clamped and free–free roots, sinusoidal
//!    families, symmetric stepped beams, and the reversed beam;
//! 5. two-segment beams: Euler–Bernoulli, the 8×8 determinant of the piecewise
//!    `e^{−βx}, e^{−β(ℓ−x)}, cos βx, sin βx` solution with continuity of `W`, `W′`, moment
//!    and shear at the step; Timoshenko, the 4×4 matching at the step of transfer matrices
//!    shot from both ends. Both are scanned for sign changes and bisected here.
//!
//! Nothing here uses the finite-element model.

use std::f64::consts::PI;

use smartbeam::analytical::{
    AnalyticalError, Cantilever, SegmentTheory, SteppedBeam, SupportedBeam, TipBody, UniformBeam,
};
use smartbeam::support::Support::{self, Clamped, Free, Pinned, Sliding};

const TIM: SegmentTheory = SegmentTheory::Timoshenko;
const EB: SegmentTheory = SegmentTheory::EulerBernoulli;

/// The lowest `count` natural frequencies (rad/s) of the stepped beam.
fn stepped(
    theory: SegmentTheory,
    segments: &[UniformBeam],
    left: Support,
    right: Support,
    tip: Option<&TipBody>,
    count: usize,
) -> Vec<f64> {
    let beam = SteppedBeam::new(theory, segments, left, right, tip).unwrap();
    beam.frequencies(count).unwrap()
}

/// The first `n` natural frequencies (rad/s) of the uniform cantilever.
fn cantilever(
    theory: SegmentTheory,
    beam: &UniformBeam,
    tip: Option<&TipBody>,
    n: usize,
) -> Vec<f64> {
    Cantilever::new(theory, beam, tip)
        .unwrap()
        .frequencies(n)
        .unwrap()
}

/// The uniform beam on supports with a closed form.
fn supported(
    theory: SegmentTheory,
    beam: &UniformBeam,
    left: Support,
    right: Support,
) -> SupportedBeam {
    SupportedBeam::new(theory, beam, left, right).unwrap()
}

/// Rectangular steel section: width 0.03 m, `h = L/(L/h)`, E = 210 GPa, ν = 0.3,
/// ρ = 7850 kg/m³, k = 5/6.
fn rect(length: f64, slenderness: f64) -> UniformBeam {
    let (b, e, nu, rho, k) = (0.03, 210e9, 0.3, 7850.0, 5.0 / 6.0);
    let h = length / slenderness;
    let g = e / (2.0 * (1.0 + nu));
    let area = b * h;
    let second_moment = b * h.powi(3) / 12.0;
    UniformBeam {
        mass_per_length: rho * area,
        rotary_inertia_per_length: rho * second_moment,
        bending_stiffness: e * second_moment,
        shear_stiffness: k * g * area,
        length,
    }
}

fn with_length(beam: &UniformBeam, length: f64) -> UniformBeam {
    UniformBeam { length, ..*beam }
}

/// The beam cut into pieces of the given length fractions.
fn split(beam: &UniformBeam, fractions: &[f64]) -> Vec<UniformBeam> {
    fractions
        .iter()
        .map(|f| with_length(beam, f * beam.length))
        .collect()
}

/// Largest relative difference (zeros must match exactly), after checking the lengths.
fn max_rel(got: &[f64], expected: &[f64], what: &str) -> f64 {
    assert_eq!(got.len(), expected.len(), "{what}: {got:?} vs {expected:?}");
    got.iter()
        .zip(expected)
        .enumerate()
        .map(|(k, (&g, &e))| {
            if e == 0.0 {
                assert_eq!(g, 0.0, "{what}: mode {} should be an exact zero", k + 1);
                0.0
            } else {
                (g / e - 1.0).abs()
            }
        })
        .fold(0.0, f64::max)
}

fn check(got: &[f64], expected: &[f64], tol: f64, what: &str) -> f64 {
    let err = max_rel(got, expected, what);
    assert!(
        err <= tol,
        "{what}: max rel error {err:e} > {tol:e}\n got {got:?}\n exp {expected:?}"
    );
    err
}

fn body() -> TipBody {
    TipBody {
        mass: 5.0,
        offset: 0.04,
        rotary_inertia: 0.01,
    }
}

fn heavy(beam: &UniformBeam) -> TipBody {
    TipBody {
        mass: 20.0 * beam.mass_per_length * beam.length,
        offset: 0.1,
        rotary_inertia: 0.05,
    }
}

// ---------------------------------------------------------------------------------------
// 1. One segment and three equal segments, clamped–free, against the cantilever closed forms
// ---------------------------------------------------------------------------------------

#[test]
fn one_and_three_segment_cantilevers_match_the_cantilever_frequency_equations() {
    let mut worst: f64 = 0.0;
    for slenderness in [2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0] {
        let beam = rect(0.5, slenderness);
        for tip in [None, Some(body()), Some(heavy(&beam))] {
            for theory in [TIM, EB] {
                let exact = cantilever(theory, &beam, tip.as_ref(), 14);
                let what = format!("L/h = {slenderness}, {theory:?}, tip {tip:?}");
                let one = stepped(theory, &[beam], Clamped, Free, tip.as_ref(), 14);
                worst = worst.max(check(&one, &exact, 1e-12, &format!("{what}, 1 segment")));
                let three = split(&beam, &[1.0 / 3.0; 3]);
                let got = stepped(theory, &three, Clamped, Free, tip.as_ref(), 14);
                worst = worst.max(check(&got, &exact, 1e-12, &format!("{what}, 3 segments")));
            }
        }
    }
    eprintln!("cantilever, 1 and 3 segments: max rel error {worst:e}");
}

// ---------------------------------------------------------------------------------------
// 2. Pinned–pinned closed forms
// ---------------------------------------------------------------------------------------

/// Both roots ω of `I₁I₃ω⁴ − (I₁(EIk² + kGA) + I₃kGAk²)ω² + EIkGAk⁴ = 0`: the larger `ω²`
/// by the quadratic formula, the smaller from the product of the roots (Vieta).
fn quadratic_roots(beam: &UniformBeam, k: f64) -> (f64, f64) {
    let (i1, i3, ei, kga) = (
        beam.mass_per_length,
        beam.rotary_inertia_per_length,
        beam.bending_stiffness,
        beam.shear_stiffness,
    );
    let a = i1 * i3;
    let b = -(i1 * (ei * k * k + kga) + i3 * kga * k * k);
    let c = ei * kga * k.powi(4);
    let d = (b * b - 4.0 * a * c).sqrt();
    let upper = (-b + d) / (2.0 * a);
    ((c / (a * upper)).sqrt(), upper.sqrt())
}

/// Sorted union of both families at `k = (j − offset)π/L`, `j = 1 … n`, plus `extra`.
fn sinusoidal_union(beam: &UniformBeam, offset: f64, extra: Option<f64>, n: usize) -> Vec<f64> {
    let mut all: Vec<f64> = extra.into_iter().collect();
    for j in 1..=n {
        let (lo, hi) = quadratic_roots(beam, (j as f64 - offset) * PI / beam.length);
        all.push(lo);
        all.push(hi);
    }
    all.sort_by(f64::total_cmp);
    all.truncate(n);
    all
}

#[test]
fn pinned_pinned_beams_match_the_sinusoidal_closed_forms() {
    let mut worst: f64 = 0.0;
    // Euler–Bernoulli, one segment and three unequal ones.
    let beam = rect(0.5, 20.0);
    let expected: Vec<f64> = (1..=15)
        .map(|n| {
            (n as f64 * PI / beam.length).powi(2)
                * (beam.bending_stiffness / beam.mass_per_length).sqrt()
        })
        .collect();
    for segments in [vec![beam], split(&beam, &[0.2, 0.5, 0.3])] {
        let got = stepped(EB, &segments, Pinned, Pinned, None, 15);
        worst = worst.max(check(&got, &expected, 1e-12, "EB pinned–pinned"));
    }
    check(
        &supported(EB, &beam, Pinned, Pinned).frequencies(15),
        &expected,
        1e-14,
        "EB pinned–pinned closed form",
    );
    // Timoshenko, stocky: the shear family and the k = 0 thickness-shear mode appear early.
    for slenderness in [2.0, 2.5, 4.0, 10.0] {
        let beam = rect(0.5, slenderness);
        let cutoff = (beam.shear_stiffness / beam.rotary_inertia_per_length).sqrt();
        let expected = sinusoidal_union(&beam, 0.0, Some(cutoff), 20);
        for segments in [vec![beam], split(&beam, &[0.35, 0.4, 0.25])] {
            let got = stepped(TIM, &segments, Pinned, Pinned, None, 20);
            worst = worst.max(check(
                &got,
                &expected,
                1e-12,
                &format!("Timoshenko pinned–pinned L/h = {slenderness}"),
            ));
        }
        check(
            &supported(TIM, &beam, Pinned, Pinned).frequencies(20),
            &expected,
            1e-13,
            "Timoshenko pinned–pinned closed form",
        );
        if slenderness <= 2.5 {
            // The thickness-shear family (upper roots, k = 0 included) among the first ten.
            let first_ten = &expected[..10];
            let shear = first_ten
                .iter()
                .filter(|&&w| w >= cutoff * (1.0 - 1e-12))
                .count();
            assert!(
                shear >= 2,
                "L/h = {slenderness}: {shear} shear modes in {first_ten:?}"
            );
        }
    }
    // The closed form's pair against the plain formula, and its limits.
    let beam = rect(0.5, 3.0);
    let waves = |beam: &UniformBeam, k: f64| {
        let pinned = supported(TIM, beam, Pinned, Pinned);
        pinned.wave_frequencies(k).unwrap()
    };
    for k in [0.5, 3.0, 20.0, 200.0] {
        let (lo, hi) = waves(&beam, k);
        let (plo, phi) = quadratic_roots(&beam, k);
        assert!((lo / plo - 1.0).abs() < 1e-12 && (hi / phi - 1.0).abs() < 1e-12);
    }
    let rayleigh = UniformBeam {
        shear_stiffness: f64::INFINITY,
        ..beam
    };
    let k = 7.0;
    let (lo, hi) = waves(&rayleigh, k);
    let expect = (beam.bending_stiffness * k.powi(4)
        / (beam.mass_per_length + beam.rotary_inertia_per_length * k * k))
        .sqrt();
    assert!((lo / expect - 1.0).abs() < 1e-14 && hi == f64::INFINITY);
    eprintln!("pinned–pinned: max rel error {worst:e}");
}

// ---------------------------------------------------------------------------------------
// 3. Clamped–clamped and free–free Euler–Bernoulli
// ---------------------------------------------------------------------------------------

/// Roots of `cos x cosh x = 1` in `(kπ, (k + 1)π)`, `k = 1 … n`, by plain bisection.
fn cos_cosh_roots(n: usize) -> Vec<f64> {
    let g = |x: f64| x.cos() * x.cosh() - 1.0;
    (1..=n)
        .map(|k| {
            let (mut a, mut b) = (k as f64 * PI, (k + 1) as f64 * PI);
            let ga = g(a);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                if (g(m) < 0.0) == (ga < 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            0.5 * (a + b)
        })
        .collect()
}

#[test]
fn clamped_clamped_and_free_free_match_cos_cosh_equal_one() {
    // Blevins (1979), Table 8-1.
    let published = [4.730041, 7.853205, 10.995608, 14.137165, 17.278760];
    let roots = SupportedBeam::clamped_clamped_roots(12);
    for (r, p) in roots.iter().zip(published) {
        assert!((r - p).abs() < 5e-7, "βL = {r} vs {p}");
    }
    check(&roots, &cos_cosh_roots(12), 1e-14, "cos cosh = 1 roots");
    let mut worst: f64 = 0.0;
    let beam = rect(0.5, 30.0);
    let scale = (beam.bending_stiffness / beam.mass_per_length).sqrt() / beam.length.powi(2);
    let cc: Vec<f64> = cos_cosh_roots(12).iter().map(|x| x * x * scale).collect();
    let mut ff = vec![0.0, 0.0];
    ff.extend_from_slice(&cc[..10]);
    check(
        &supported(EB, &beam, Clamped, Clamped).frequencies(12),
        &cc,
        1e-14,
        "cc closed form",
    );
    check(
        &supported(EB, &beam, Free, Free).frequencies(12),
        &ff,
        1e-14,
        "ff closed form",
    );
    for segments in [
        vec![beam],
        split(&beam, &[0.3, 0.3, 0.4]),
        split(&beam, &[0.5, 0.5]),
    ] {
        let got = stepped(EB, &segments, Clamped, Clamped, None, 12);
        worst = worst.max(check(&got, &cc, 1e-12, "EB clamped–clamped"));
        let got = stepped(EB, &segments, Free, Free, None, 12);
        worst = worst.max(check(&got, &ff, 1e-12, "EB free–free"));
    }
    // Published βL from the solver itself, to 6 digits.
    let got = stepped(EB, &[beam], Clamped, Clamped, None, 5);
    for (w, p) in got.iter().zip(published) {
        let bl = (w / scale).sqrt();
        assert!((bl - p).abs() < 5e-7, "βL = {bl} vs {p}");
    }
    eprintln!("clamped–clamped, free–free: max rel error {worst:e}");
}

// ---------------------------------------------------------------------------------------
// 4. Symmetry identities
// ---------------------------------------------------------------------------------------

#[test]
fn guided_and_pinned_ends_match_symmetry_identities() {
    let mut worst: f64 = 0.0;
    let beam = rect(0.4, 25.0);
    let scale = (beam.bending_stiffness / beam.mass_per_length).sqrt() / beam.length.powi(2);
    let omega = |bl: f64| bl * bl * scale;
    let n = 10;
    // Sliding–pinned: W = cos((j − ½)πx/L) has W′ = W‴ = 0 at x = 0 and W = W″ = 0 at
    // x = L (the symmetric modes of the pinned–pinned beam of length 2L): βL = (2j − 1)π/2.
    let sp: Vec<f64> = (1..=n).map(|j| omega((j as f64 - 0.5) * PI)).collect();
    // Sliding–sliding: W = cos(jπx/L) (the symmetric modes of the sliding–sliding beam of
    // length 2L): 0, then βL = jπ.
    let ss: Vec<f64> = (0..n).map(|j| omega(j as f64 * PI)).collect();
    // Halves of the clamped–clamped and free–free beams of length 2L: the k-th root of
    // cos·cosh = 1 over 2L belongs to a symmetric mode for odd k, antisymmetric for even k.
    let x = cos_cosh_roots(2 * n + 2);
    let odd: Vec<f64> = x.iter().step_by(2).map(|r| omega(r / 2.0)).collect();
    let even: Vec<f64> = x
        .iter()
        .skip(1)
        .step_by(2)
        .map(|r| omega(r / 2.0))
        .collect();
    let with_zero = |v: &[f64]| {
        let mut out = vec![0.0];
        out.extend_from_slice(&v[..n - 1]);
        out
    };
    let cases: [(Support, Support, Vec<f64>); 10] = [
        (Sliding, Pinned, sp.clone()),
        (Pinned, Sliding, sp.clone()),
        (Sliding, Sliding, ss.clone()),
        (Clamped, Sliding, odd[..n].to_vec()),
        (Sliding, Clamped, odd[..n].to_vec()),
        (Clamped, Pinned, even[..n].to_vec()),
        (Pinned, Clamped, even[..n].to_vec()),
        (Sliding, Free, with_zero(&odd)),
        (Free, Pinned, with_zero(&even)),
        (Pinned, Free, with_zero(&even)),
    ];
    for (left, right, expected) in cases {
        for segments in [vec![beam], split(&beam, &[0.15, 0.6, 0.25])] {
            let got = stepped(EB, &segments, left, right, None, n);
            worst = worst.max(check(&got, &expected, 1e-12, &format!("EB {left}–{right}")));
        }
        if let Ok(closed) = SupportedBeam::new(EB, &beam, left, right).map(|b| b.frequencies(n)) {
            check(
                &closed,
                &expected,
                1e-14,
                &format!("EB {left}–{right} closed form"),
            );
        }
    }
    // Timoshenko sinusoidal families: sliding–sliding (rigid translation, no k = 0 shear
    // mode) and pinned–sliding (k = (j − ½)π/L).
    for slenderness in [2.5, 8.0] {
        let beam = rect(0.4, slenderness);
        let n = 16;
        let ss = sinusoidal_union(&beam, 0.0, Some(0.0), n);
        let ps = sinusoidal_union(&beam, 0.5, None, n);
        for (left, right, expected) in [
            (Sliding, Sliding, ss.clone()),
            (Pinned, Sliding, ps.clone()),
            (Sliding, Pinned, ps.clone()),
        ] {
            for segments in [vec![beam], split(&beam, &[0.45, 0.55])] {
                let got = stepped(TIM, &segments, left, right, None, n);
                worst = worst.max(check(
                    &got,
                    &expected,
                    1e-12,
                    &format!("Timoshenko {left}–{right}, L/h = {slenderness}"),
                ));
            }
            let closed = supported(TIM, &beam, left, right).frequencies(n);
            check(&closed, &expected, 1e-13, "Timoshenko closed form");
        }
    }
    assert!(matches!(
        SupportedBeam::new(EB, &beam, Clamped, Free),
        Err(AnalyticalError::NoClosedForm { .. })
    ));
    eprintln!("symmetry identities (uniform): max rel error {worst:e}");
}

fn merged(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut all = [a, b].concat();
    all.sort_by(f64::total_cmp);
    all.truncate(n);
    all
}

#[test]
fn symmetric_stepped_beams_split_into_symmetric_and_antisymmetric_halves() {
    // A–B–B–A (B thinner and lighter); its modes are those of A–B with a sliding
    // (symmetric) or pinned (antisymmetric) midpoint, for any theory and end supports.
    let a = rect(0.2, 6.0);
    let b = rect(0.15, 0.15 / (0.2 / 6.0) * 1.6); // h 1.6 times thinner than A
    let mut worst: f64 = 0.0;
    let n = 14;
    for theory in [TIM, EB] {
        for end in Support::ALL {
            let whole = stepped(theory, &[a, b, b, a], end, end, None, n);
            let sym = stepped(theory, &[a, b], end, Sliding, None, n);
            let anti = stepped(theory, &[a, b], end, Pinned, None, n);
            worst = worst.max(check(
                &whole,
                &merged(&sym, &anti, n),
                1e-11,
                &format!("{theory:?} {end}–A–B–B–A–{end}"),
            ));
        }
    }
    // Reversal: the same beam seen from the other end.
    let c = UniformBeam {
        bending_stiffness: 0.3 * a.bending_stiffness,
        ..rect(0.1, 3.0)
    };
    for theory in [TIM, EB] {
        for left in Support::ALL {
            for right in Support::ALL {
                let forward = stepped(theory, &[a, b, c], left, right, None, n);
                let backward = stepped(theory, &[c, b, a], right, left, None, n);
                worst = worst.max(check(
                    &forward,
                    &backward,
                    1e-11,
                    &format!("{theory:?} {left}–{right} reversed"),
                ));
            }
        }
    }
    eprintln!("symmetric and reversed stepped beams: max rel error {worst:e}");
}

// ---------------------------------------------------------------------------------------
// 5. Two-segment beams against independent determinants
// ---------------------------------------------------------------------------------------

/// Determinant of a small dense matrix by Gaussian elimination with row equilibration and
/// partial pivoting.
fn det(mut m: Vec<Vec<f64>>) -> f64 {
    let n = m.len();
    let mut d = 1.0;
    for row in m.iter_mut() {
        let s = row.iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
        if s == 0.0 {
            return 0.0;
        }
        d *= s;
        row.iter_mut().for_each(|x| *x /= s);
    }
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        if m[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            m.swap(p, k);
            d = -d;
        }
        d *= m[k][k];
        let row_k = m[k].clone();
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / row_k[k];
            for (x, y) in row.iter_mut().zip(&row_k).skip(k + 1) {
                *x -= f * y;
            }
        }
    }
    d
}

/// Roots of `f` in `(lo, hi)` by a sign-change scan on `steps` points uniform in `√ω`,
/// each bisected to a few ulps.
fn scan_roots(f: impl Fn(f64) -> f64, lo: f64, hi: f64, steps: usize) -> Vec<f64> {
    let (tl, th) = (lo.sqrt(), hi.sqrt());
    let mut roots = Vec::new();
    let mut a = lo;
    let mut fa = f(a);
    for i in 1..=steps {
        let t = tl + (th - tl) * i as f64 / steps as f64;
        let b = t * t;
        let fb = f(b);
        if fb == 0.0 {
            roots.push(b);
        } else if (fa < 0.0) != (fb < 0.0) && fa != 0.0 {
            let (mut x, mut y) = (a, b);
            for _ in 0..200 {
                let m = 0.5 * (x + y);
                if m <= x || m >= y {
                    break;
                }
                if (f(m) < 0.0) == (fa < 0.0) {
                    x = m;
                } else {
                    y = m;
                }
            }
            roots.push(0.5 * (x + y));
        }
        a = b;
        fa = fb;
    }
    roots
}

/// The 8×8 frequency determinant of a two-segment Euler–Bernoulli beam with a tip body.
/// Per segment `w = Σ c_j φ_j(x)`, local `x ∈ [0, ℓ]`, `φ = e^{−βx}, e^{−β(ℓ−x)}, cos βx,
/// sin βx`, `β⁴ = ω² I₁/EI` (bounded, so nothing overflows and the determinant has no poles).
fn eb_two_segment_det(
    seg: &[UniformBeam; 2],
    left: Support,
    right: Support,
    tip: &TipBody,
    omega: f64,
) -> f64 {
    // m-th derivative of basis function j of segment s at local x.
    let d = |s: usize, j: usize, m: i32, x: f64| -> f64 {
        let b = (omega * omega * seg[s].mass_per_length / seg[s].bending_stiffness).powf(0.25);
        let l = seg[s].length;
        let bm = b.powi(m);
        match j {
            0 => (-b).powi(m) * (-b * x).exp(),
            1 => bm * (-b * (l - x)).exp(),
            2 => bm * (b * x + m as f64 * PI / 2.0).cos(),
            _ => bm * (b * x + m as f64 * PI / 2.0).sin(),
        }
    };
    let ei = [seg[0].bending_stiffness, seg[1].bending_stiffness];
    let mut rows: Vec<Vec<f64>> = Vec::new();
    // Left end: the two conditions of the support (m = 0: W, 1: W′, 2: moment, 3: shear).
    let conditions = |s: Support| match s {
        Clamped => [0, 1],
        Pinned => [0, 2],
        Sliding => [1, 3],
        Free => [2, 3],
    };
    for m in conditions(left) {
        let mut row = vec![0.0; 8];
        for (j, r) in row.iter_mut().take(4).enumerate() {
            *r = d(0, j, m, 0.0);
        }
        rows.push(row);
    }
    // Step: W, W′, EI W″, EI W‴ continuous.
    for m in 0..4 {
        let (f0, f1) = if m >= 2 { (ei[0], ei[1]) } else { (1.0, 1.0) };
        let mut row = vec![0.0; 8];
        for j in 0..4 {
            row[j] = f0 * d(0, j, m, seg[0].length);
            row[4 + j] = -f1 * d(1, j, m, 0.0);
        }
        rows.push(row);
    }
    // Right end with the tip body: EI w‴ + ω² M (w + c w′) = 0 unless W is held,
    // EI w″ − ω² [M c (w + c w′) + I_o w′] = 0 unless W′ is held.
    let l = seg[1].length;
    let w2 = omega * omega;
    let (mt, c, io) = (tip.mass, tip.offset, tip.rotary_inertia);
    let mut shear = vec![0.0; 8];
    let mut moment = vec![0.0; 8];
    for j in 0..4 {
        let (w, wp) = (d(1, j, 0, l), d(1, j, 1, l));
        let r = if right.holds_deflection() {
            w
        } else {
            ei[1] * d(1, j, 3, l) + w2 * mt * (w + c * wp)
        };
        let q = if right.holds_rotation() {
            wp
        } else {
            ei[1] * d(1, j, 2, l) - w2 * (mt * c * (w + c * wp) + io * wp)
        };
        shear[4 + j] = r;
        moment[4 + j] = q;
    }
    rows.push(shear);
    rows.push(moment);
    det(rows)
}

fn mat_mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// `exp(A)`: Taylor series (30 terms) of `A/2^s` with `‖A/2^s‖ ≤ 1/8`, squared `s` times.
fn expm(a: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let norm: f64 = a
        .iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = (norm / 0.125).log2().ceil().max(0.0) as i32;
    let f = 0.5_f64.powi(s);
    let x: Vec<[f64; 4]> = a.iter().map(|r| r.map(|v| v * f)).collect();
    let x = [x[0], x[1], x[2], x[3]];
    let mut term = [[0.0; 4]; 4];
    let mut sum = [[0.0; 4]; 4];
    for i in 0..4 {
        term[i][i] = 1.0;
        sum[i][i] = 1.0;
    }
    for k in 1..30 {
        term = mat_mul(&term, &x);
        for r in term.iter_mut() {
            for v in r.iter_mut() {
                *v /= k as f64;
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        sum = mat_mul(&sum, &sum);
    }
    sum
}

/// The 4×4 matching determinant of a two-segment Timoshenko beam: state
/// `y = (W, φ, Q, M)`, `y′ = A y` with `W′ = Q/kGA − φ`, `φ′ = M/EI`, `Q′ = −ω²I₁W`,
/// `M′ = Q − ω²I₃φ`; the left end's admissible states shot to the step through segment 1,
/// the right end's (with the tip body: `Q = ω²M(W − cφ)`, `M = −ω²Mc(W − cφ) + ω²I_oφ`)
/// shot back to the step through segment 2; `det [T₁ P₀ | −T₂⁻¹ P_L] = 0`.
fn timoshenko_two_segment_det(
    seg: &[UniformBeam; 2],
    left: Support,
    right: Support,
    tip: &TipBody,
    omega: f64,
) -> f64 {
    let w2 = omega * omega;
    let a = |b: &UniformBeam, sign: f64| -> [[f64; 4]; 4] {
        let l = sign * b.length;
        [
            [0.0, -l, l / b.shear_stiffness, 0.0],
            [0.0, 0.0, 0.0, l / b.bending_stiffness],
            [-w2 * b.mass_per_length * l, 0.0, 0.0, 0.0],
            [0.0, -w2 * b.rotary_inertia_per_length * l, l, 0.0],
        ]
    };
    let t1 = expm(a(&seg[0], 1.0));
    let t2_inv = expm(a(&seg[1], -1.0));
    let e = |i: usize| {
        let mut v = [0.0; 4];
        v[i] = 1.0;
        v
    };
    let p0 = match left {
        Clamped => [e(2), e(3)],
        Pinned => [e(1), e(2)],
        Sliding => [e(0), e(3)],
        Free => [e(0), e(1)],
    };
    let (mt, c, io) = (tip.mass, tip.offset, tip.rotary_inertia);
    let pl = match right {
        Clamped => [e(2), e(3)],
        Pinned => [[0.0, 1.0, 0.0, w2 * (mt * c * c + io)], e(2)],
        Sliding => [[1.0, 0.0, w2 * mt, -w2 * mt * c], e(3)],
        Free => [
            [1.0, 0.0, w2 * mt, -w2 * mt * c],
            [0.0, 1.0, -w2 * mt * c, w2 * (mt * c * c + io)],
        ],
    };
    let apply = |t: &[[f64; 4]; 4], v: &[f64; 4]| -> [f64; 4] {
        [0, 1, 2, 3].map(|i| (0..4).map(|k| t[i][k] * v[k]).sum())
    };
    let cols = [
        apply(&t1, &p0[0]),
        apply(&t1, &p0[1]),
        apply(&t2_inv, &pl[0]).map(|x| -x),
        apply(&t2_inv, &pl[1]).map(|x| -x),
    ];
    // Column equilibration (positive factors) before the row-equilibrated elimination.
    let cols = cols.map(|col| {
        let s = col.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if s > 0.0 {
            col.map(|x| x / s)
        } else {
            col
        }
    });
    det((0..4)
        .map(|i| cols.iter().map(|c| c[i]).collect())
        .collect())
}

/// Two segments with O(1) properties (SI units, any consistent set would do).
fn two_segments() -> [UniformBeam; 2] {
    [
        UniformBeam {
            mass_per_length: 1.0,
            rotary_inertia_per_length: 0.004,
            bending_stiffness: 1.0,
            shear_stiffness: 40.0,
            length: 0.6,
        },
        UniformBeam {
            mass_per_length: 0.7,
            rotary_inertia_per_length: 0.0015,
            bending_stiffness: 0.4,
            shear_stiffness: 25.0,
            length: 0.4,
        },
    ]
}

fn two_segment_cases() -> Vec<(Support, Support, TipBody)> {
    let none = TipBody {
        mass: 0.0,
        offset: 0.0,
        rotary_inertia: 0.0,
    };
    let tip = TipBody {
        mass: 0.35,
        offset: 0.05,
        rotary_inertia: 0.004,
    };
    let mut cases = Vec::new();
    for left in Support::ALL {
        for right in Support::ALL {
            cases.push((left, right, none));
            if right != Clamped {
                cases.push((left, right, tip));
            }
        }
    }
    cases
}

/// A long stiff segment and a short, soft, heavy one (`EI` ratio 500, like a hinge).
fn hinge_segments() -> [UniformBeam; 2] {
    [
        UniformBeam {
            mass_per_length: 1.0,
            rotary_inertia_per_length: 0.002,
            bending_stiffness: 1.0,
            shear_stiffness: 60.0,
            length: 0.9,
        },
        UniformBeam {
            mass_per_length: 3.0,
            rotary_inertia_per_length: 0.0001,
            bending_stiffness: 0.002,
            shear_stiffness: 5.0,
            length: 0.1,
        },
    ]
}

fn compare_two_segment(
    theory: SegmentTheory,
    seg: [UniformBeam; 2],
    det_fn: impl Fn(&[UniformBeam; 2], Support, Support, &TipBody, f64) -> f64,
    n: usize,
    tol: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    for (left, right, tip) in two_segment_cases() {
        let got = stepped(theory, &seg, left, right, Some(&tip), n);
        let positive: Vec<f64> = got.iter().copied().filter(|&w| w > 0.0).collect();
        let zeros = got.len() - positive.len();
        let (Some(&first), Some(&last)) = (positive.first(), positive.last()) else {
            panic!("{left}–{right}: no positive frequency in {got:?}");
        };
        // Scan from well below the first to between the last and the next.
        let next = stepped(theory, &seg, left, right, Some(&tip), n + 1)[n];
        let hi = 0.5 * (last + next);
        let f = |w: f64| det_fn(&seg, left, right, &tip, w);
        let reference = scan_roots(f, 0.01 * first, hi, 40_000);
        let what = format!("{theory:?} {left}–{right}, tip {tip:?}");
        worst = worst.max(check(&positive, &reference, tol, &what));
        let rigid = match (left, right) {
            (Free, Free) => 2,
            (Pinned, Free) | (Free, Pinned) | (Sliding, Free) | (Free, Sliding) => 1,
            (Sliding, Sliding) => 1,
            _ => 0,
        };
        assert_eq!(zeros, rigid, "{what}: rigid-body modes");
    }
    worst
}

#[test]
fn two_segment_euler_bernoulli_matches_the_piecewise_determinant() {
    let mut worst: f64 = 0.0;
    for seg in [two_segments(), hinge_segments()] {
        worst = worst.max(compare_two_segment(EB, seg, eb_two_segment_det, 10, 1e-11));
    }
    eprintln!("two-segment EB vs 8×8 determinant: max rel error {worst:e}");
}

#[test]
fn two_segment_timoshenko_matches_the_matching_determinant() {
    // 14 modes reach above both cut-offs (√(kGA/I₃) = 100 and 129 rad/s).
    let seg = two_segments();
    let w = stepped(TIM, &seg, Clamped, Free, None, 14);
    assert!(w[13] > 130.0, "{w:?}");
    let mut worst: f64 = 0.0;
    for seg in [two_segments(), hinge_segments()] {
        worst = worst.max(compare_two_segment(
            TIM,
            seg,
            timoshenko_two_segment_det,
            14,
            1e-11,
        ));
    }
    eprintln!("two-segment Timoshenko vs 4×4 matching determinant: max rel error {worst:e}");
}

#[test]
fn nearly_shear_rigid_timoshenko_without_rotary_inertia_tends_to_euler_bernoulli() {
    // kGA → ∞ and I₃ → 0 turn the Timoshenko equations into Euler–Bernoulli's. With
    // s² = EI/(kGA ℓ²) = ε and r² = I₃/(I₁ℓ²) = ε/10 per segment the frequencies differ from
    // Euler–Bernoulli's by O((βL)² ε) relative (through the Timoshenko path with nonzero s²,
    // r²): first order in ε, so 1000 times less for ε = 1e-12 than for 1e-9. Exactly
    // kGA = ∞, I₃ = 0 gives the Euler–Bernoulli numbers.
    let tip = TipBody {
        mass: 0.3,
        offset: 0.02,
        rotary_inertia: 0.002,
    };
    let with = |eps: f64| {
        hinge_segments().map(|b| UniformBeam {
            shear_stiffness: b.bending_stiffness / (eps * b.length * b.length),
            rotary_inertia_per_length: 0.1 * eps * b.mass_per_length * b.length * b.length,
            ..b
        })
    };
    let exact = hinge_segments().map(|b| UniformBeam {
        shear_stiffness: f64::INFINITY,
        rotary_inertia_per_length: 0.0,
        ..b
    });
    let mut ratio_range = (f64::INFINITY, 0.0_f64);
    for left in Support::ALL {
        for right in Support::ALL {
            let e = stepped(EB, &exact, left, right, Some(&tip), 12);
            let what = format!("{left}–{right}");
            let t = stepped(TIM, &exact, left, right, Some(&tip), 12);
            check(&t, &e, 1e-14, &format!("{what}, kGA = ∞, I₃ = 0"));
            let coarse = stepped(TIM, &with(1e-9), left, right, Some(&tip), 12);
            let fine = stepped(TIM, &with(1e-12), left, right, Some(&tip), 12);
            let d_coarse = check(&coarse, &e, 1e-5, &what);
            let d_fine = check(&fine, &e, 1e-8, &what);
            assert!(
                d_coarse > 0.0 && d_fine > 0.0,
                "{what}: no shear effect at all?"
            );
            let ratio = d_coarse / d_fine;
            ratio_range = (ratio_range.0.min(ratio), ratio_range.1.max(ratio));
        }
    }
    let (lo, hi) = ratio_range;
    assert!(
        lo > 900.0 && hi < 1100.0,
        "first-order convergence ratios {lo} … {hi}"
    );
    eprintln!("Timoshenko → EB: difference ratios for ε = 1e-9 / 1e-12 in {lo:.2} … {hi:.2}");
}

// ---------------------------------------------------------------------------------------
// The count function, and input checking
// ---------------------------------------------------------------------------------------

#[test]
fn count_brackets_every_frequency_and_reports_rigid_modes() {
    let seg = two_segments();
    let tip = TipBody {
        mass: 0.2,
        offset: 0.03,
        rotary_inertia: 0.001,
    };
    for theory in [TIM, EB] {
        for left in Support::ALL {
            for right in Support::ALL {
                let w = stepped(theory, &seg, left, right, Some(&tip), 12);
                let beam = SteppedBeam::new(theory, &seg, left, right, Some(&tip)).unwrap();
                let count = |omega: f64| beam.modes_below(omega).unwrap();
                let rigid = w.iter().filter(|&&x| x == 0.0).count();
                assert_eq!(count(0.0), 0);
                assert_eq!(count(-1.0), 0);
                assert_eq!(count(1e-300), rigid, "{left}–{right}");
                assert_eq!(count(1e-9 * w[rigid]), rigid, "{left}–{right}");
                for (k, &x) in w.iter().enumerate().skip(rigid) {
                    assert!(k == rigid || x > w[k - 1], "{left}–{right}: ascending");
                    assert_eq!(
                        count(x * (1.0 - 1e-11)),
                        k,
                        "{theory:?} {left}–{right} mode {}",
                        k + 1
                    );
                    assert_eq!(
                        count(x * (1.0 + 1e-11)),
                        k + 1,
                        "{theory:?} {left}–{right} mode {}",
                        k + 1
                    );
                }
            }
        }
    }
    assert!(stepped(EB, &seg, Free, Free, None, 0).is_empty());
    assert_eq!(stepped(EB, &seg, Free, Free, None, 1), vec![0.0]);
}

#[test]
fn count_is_invariant_under_the_unit_system() {
    // The same beam in mm, g and ms: every frequency scales by 1e-3 (1/ms → rad/ms).
    let seg = two_segments();
    let scaled: Vec<UniformBeam> = seg
        .iter()
        .map(|b| UniformBeam {
            // kg/m → g/mm (×1); kg·m → g·mm (×1e6); N·m² = kg·m³/s² → g·mm³/ms²
            // (×1e3·1e9·1e-6); N = kg·m/s² → g·mm/ms² (×1e3·1e3·1e-6)
            mass_per_length: b.mass_per_length,
            rotary_inertia_per_length: b.rotary_inertia_per_length * 1e6,
            bending_stiffness: b.bending_stiffness * 1e6,
            shear_stiffness: b.shear_stiffness,
            length: b.length * 1e3,
        })
        .collect();
    for theory in [TIM, EB] {
        let si = stepped(theory, &seg, Clamped, Pinned, None, 12);
        let other: Vec<f64> = stepped(theory, &scaled, Clamped, Pinned, None, 12)
            .iter()
            .map(|w| w * 1e3)
            .collect();
        check(&other, &si, 1e-12, "unit system");
    }
}

#[test]
fn empty_beam_is_refused() {
    let error = SteppedBeam::new(EB, &[], Clamped, Free, None).unwrap_err();
    assert_eq!(error, AnalyticalError::NoSegments);
    assert_eq!(
        error.to_string(),
        "a stepped beam needs at least one segment"
    );
}

#[test]
fn invalid_segment_is_refused_with_its_index() {
    let mut seg = two_segments();
    seg[1].length = -1.0;
    let error = SteppedBeam::new(TIM, &seg, Clamped, Free, None).unwrap_err();
    assert_eq!(
        error.to_string(),
        "segments[1]: length must be positive and finite (got -1)"
    );
    let AnalyticalError::Segment { segment: 1, error } = error else {
        panic!("{error:?}");
    };
    assert_eq!(
        *error,
        AnalyticalError::NotPositive {
            quantity: "length",
            value: -1.0
        }
    );
}

#[test]
fn non_finite_omega_is_refused() {
    let beam = SteppedBeam::new(TIM, &two_segments(), Clamped, Free, None).unwrap();
    let error = beam.modes_below(f64::NAN).unwrap_err();
    assert!(
        error.to_string().starts_with("omega must be finite"),
        "{error}"
    );
}
