//! Root isolation and refinement: intervals bisected on an exact count until each holds one
//! root, then Brent's method; a polishing fallback within the count's rounding noise.

use std::f64::consts::PI;

use super::error::Result;

/// The first `n` roots `λ` (ascending) of `f`, isolated with the exact count `count(λ)` of
/// the roots below `λ` (a cantilever's Wittrick–Williams count and its scaled frequency
/// determinant).
pub(super) fn solve(
    n: usize,
    count: impl Fn(f64) -> Result<usize>,
    f: impl Fn(f64) -> f64,
) -> Result<Vec<f64>> {
    if n == 0 {
        return Ok(Vec::new());
    }
    // Tip inertia and shear/rotary inertia only lower the frequencies, so λₙ < nπ
    // (Euler–Bernoulli without tip body); the loop is only a safeguard.
    let mut hi = (n as f64 + 0.5) * PI;
    let mut j_hi = count(hi)?;
    while j_hi < n {
        hi *= 2.0;
        j_hi = count(hi)?;
    }
    let mut roots = Vec::with_capacity(n);
    // Stack of intervals (a, J(a), b, J(b)), processed left to right.
    let mut stack = vec![(0.0, 0usize, hi, j_hi)];
    while let Some((a, ja, b, jb)) = stack.pop() {
        if roots.len() >= n {
            break;
        }
        if jb <= ja || ja >= n {
            continue;
        }
        let width_ok = b - a > 8.0 * f64::EPSILON * b;
        if jb - ja == 1 && a > 0.0 {
            let (fa, fb) = (f(a), f(b));
            if fa == 0.0 {
                roots.push(a);
                continue;
            }
            if fb == 0.0 {
                roots.push(b);
                continue;
            }
            if (fa < 0.0) != (fb < 0.0) {
                roots.push(brent(&f, a, b, fa, fb));
                continue;
            }
        }
        if !width_ok {
            // The count says a root is here but f does not change sign over a few ulps.
            // Either the count was off by one at an end point lying within its rounding
            // noise (≲ 1e-10 relative) of a root, or roots coincide to rounding. Look for
            // the nearest sign change of f around this point; otherwise every root counted
            // here is this point.
            let mid = 0.5 * (a + b);
            let count = jb.min(n) - ja;
            roots.push(if count == 1 { polish(&f, mid) } else { mid });
            for _ in 1..count {
                roots.push(mid);
            }
            continue;
        }
        let mid = 0.5 * (a + b);
        let jm = count(mid)?.clamp(ja, jb);
        // Right half first onto the stack so the left half is processed first.
        stack.push((mid, jm, b, jb));
        stack.push((a, ja, mid, jm));
    }
    roots.truncate(n);
    Ok(roots)
}

/// Refines an approximate root `x` (known to within the count's rounding noise) with the
/// nearest sign change of `f` within `x (1 ± 1e-7)`; `x` itself if none.
fn polish(f: impl Fn(f64) -> f64, x: f64) -> f64 {
    let mut eta = 1e-13;
    while eta <= 1e-7 {
        let (a, b) = (x * (1.0 - eta), x * (1.0 + eta));
        let (fa, fb) = (f(a), f(b));
        if (fa < 0.0) != (fb < 0.0) || fa == 0.0 || fb == 0.0 {
            return brent(&f, a, b, fa, fb);
        }
        eta *= 4.0;
    }
    x
}

/// Brent's method on a bracket with `fa·fb < 0`, to a few ulps.
pub(super) fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..300 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + f64::MIN_POSITIVE;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut pp, mut qq) = if a == c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if pp > 0.0 {
                qq = -qq;
            }
            pp = pp.abs();
            let min1 = 3.0 * xm * qq - (tol * qq).abs();
            let min2 = (e * qq).abs();
            if 2.0 * pp < min1.min(min2) {
                e = d;
                d = pp / qq;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(xm) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::beam::SegmentTheory as Theory;
    use crate::analytical::cantilever::determinant;
    use crate::analytical::params::Params;
    use crate::analytical::root_counting::modes_below;
    use crate::analytical::test_beams::{rect, BODY};

    #[test]
    fn polish_recovers_roots_from_count_noise() {
        // The fallback used when the count is off by one within its rounding noise: an
        // estimate a few 1e-10 (relative) away from a root is refined to the root.
        let beam = rect(4.0);
        for (theory, tip) in [
            (Theory::Timoshenko, Some(BODY)),
            (Theory::EulerBernoulli, None),
        ] {
            let p = Params::new(&beam, tip.as_ref(), theory).unwrap();
            let f = |x| determinant(&p, x);
            for l in solve(8, |x| modes_below(&p, x), f).unwrap() {
                for d in [-3e-10, 5e-12, 2e-9] {
                    let x = polish(f, l * (1.0 + d));
                    assert!((x / l - 1.0).abs() < 1e-14, "{x} vs {l}");
                }
            }
        }
    }
}
