//! The skeleton's plain-data kernels, shared with the general-pole solver
//! (`crate::analysis::regularised`): Cauchy sums, the reciprocal, the Aberth–Ehrlich sweeps,
//! the conjugate-symmetric form of a root set, and the scaled radius arithmetic.

use faer::c64;

use super::error::{AberthError, NotSymmetric};

/// The Cauchy sums of one root `λ = i·pole + δ` (`e` its [`Root::square_offset`]) over the
/// modes of `omegas`: `Σᵢ uᵢ / Dᵢ` for each `u` in `first` and `Σᵢ uᵢ / Dᵢ²` for each `u`
/// in `second`, `Dᵢ = λ² + ωᵢ²` formed as [`Root::square_plus`] does (no cancellation
/// near the pole). The O(m) kernel of every O(m²) stage of the structured route (Newton,
/// residues, initial coordinates); written on `LANES` independent accumulators so that
/// the compiler can keep several terms in flight (and in SIMD registers) at once.
#[inline]
pub(crate) fn cauchy_sums<const R: usize, const Q: usize>(
    pole: f64,
    e: c64,
    omegas: &[f64],
    first: [&[f64]; R],
    second: [&[f64]; Q],
) -> ([c64; R], [c64; Q]) {
    const LANES: usize = 4;
    let m = omegas.len();
    debug_assert!(first.iter().chain(&second).all(|u| u.len() == m));
    let mut f_re = [[0.0f64; LANES]; R];
    let mut f_im = [[0.0f64; LANES]; R];
    let mut s_re = [[0.0f64; LANES]; Q];
    let mut s_im = [[0.0f64; LANES]; Q];
    let full = m - m % LANES;
    let mut term = |i: usize, lane: usize| {
        let w = omegas[i];
        let (d_re, d_im) = ((w - pole) * (w + pole) + e.re, e.im);
        let scale = 1.0 / (d_re * d_re + d_im * d_im);
        let (re, im) = (d_re * scale, -d_im * scale);
        for r in 0..R {
            let u = first[r][i];
            f_re[r][lane] += u * re;
            f_im[r][lane] += u * im;
        }
        if Q > 0 {
            let (re2, im2) = (re * re - im * im, 2.0 * re * im);
            for q in 0..Q {
                let u = second[q][i];
                s_re[q][lane] += u * re2;
                s_im[q][lane] += u * im2;
            }
        }
    };
    for base in (0..full).step_by(LANES) {
        for lane in 0..LANES {
            term(base + lane, lane);
        }
    }
    for i in full..m {
        term(i, i - full);
    }
    let total = |re: &[f64; LANES], im: &[f64; LANES]| {
        c64::new(
            (re[0] + re[1]) + (re[2] + re[3]),
            (im[0] + im[1]) + (im[2] + im[3]),
        )
    };
    (
        std::array::from_fn(|r| total(&f_re[r], &f_im[r])),
        std::array::from_fn(|q| total(&s_re[q], &s_im[q])),
    )
}

/// `1/z` as `(re, im)`, without the overflow guards of a general complex division (the
/// secular sums stay far inside the range of `f64`).
#[inline]
pub(crate) fn reciprocal(z: c64) -> (f64, f64) {
    let scale = 1.0 / (z.re * z.re + z.im * z.im);
    (z.re * scale, -z.im * scale)
}

/// The sweeps of [`aberth`] for any polynomial: `correction(z)` gives `p(z)/p′(z)` and
/// whether `p(z)` is at its rounding level; `scale` sizes the starting perturbation of
/// roots near 0 (the secular equations' largest pole modulus, or the largest start).
pub(crate) fn aberth_sweeps(
    z: &mut [c64],
    free: &[usize],
    scale: f64,
    max_sweeps: usize,
    correction: impl Fn(c64) -> (c64, bool),
) -> Result<(), AberthError> {
    for (rank, &i) in free.iter().enumerate() {
        // A small, asymmetric perturbation breaks ties and the real-axis symmetry.
        let angle = 2.0 * std::f64::consts::PI * (rank as f64 * 0.618_033_988_75).fract();
        let s = z[i];
        z[i] = s + c64::new(angle.cos(), angle.sin()) * (1e-7 * (s.norm() + 1e-3 * scale));
    }
    let mut done = vec![false; free.len()];
    for _ in 0..max_sweeps {
        let mut all = true;
        for (slot, &i) in free.iter().enumerate() {
            if done[slot] {
                continue;
            }
            let (n, at_rounding) = correction(z[i]);
            let (mut rre, mut rim) = (0.0, 0.0);
            let zi = z[i];
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    let (re, im) = reciprocal(zi - zj);
                    rre += re;
                    rim += im;
                }
            }
            let repulsion = c64::new(rre, rim);
            let step = n / (c64::new(1.0, 0.0) - n * repulsion);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return Err(AberthError::NonFiniteStep);
            }
            z[i] -= step;
            if at_rounding || step.norm_sqr() <= (4.0 * f64::EPSILON).powi(2) * z[i].norm_sqr() {
                done[slot] = true;
            } else {
                all = false;
            }
        }
        if all {
            return Ok(());
        }
    }
    Err(AberthError::NoConvergence { sweeps: max_sweeps })
}

/// Conjugate-symmetric form of a root set of a real polynomial: the roots with `Im > 0`,
/// each followed by its conjugate, then the real ones (those whose `|Im|` is at the
/// rounding level of their modulus, paired up by the symmetry of the set).
pub(crate) fn symmetrise(z: &[c64]) -> Result<Vec<c64>, NotSymmetric> {
    let tolerance = |x: &c64| 1e-9 * x.norm();
    let upper: Vec<c64> = z.iter().filter(|x| x.im > tolerance(x)).copied().collect();
    let lower = z.iter().filter(|x| x.im < -tolerance(x)).count();
    let real: Vec<c64> = z
        .iter()
        .filter(|x| x.im.abs() <= tolerance(x))
        .map(|x| c64::new(x.re, 0.0))
        .collect();
    if upper.len() != lower {
        return Err(NotSymmetric {
            above: upper.len(),
            below: lower,
        });
    }
    Ok(conjugate_order(upper, real))
}

/// The roots `upper` (`Im > 0`) by increasing imaginary part, each followed by its
/// conjugate, then the `real` ones by increasing real part: the order of [`symmetrise`] and
/// of the general-pole solver's pairing.
pub(crate) fn conjugate_order(mut upper: Vec<c64>, mut real: Vec<c64>) -> Vec<c64> {
    upper.sort_by(|a, b| a.im.total_cmp(&b.im));
    real.sort_by(|a, b| a.re.total_cmp(&b.re));
    let mut out = Vec::with_capacity(2 * upper.len() + real.len());
    for u in upper {
        out.push(u);
        out.push(u.conj());
    }
    out.extend(real);
    out
}

/// Keeps a running product near 1 in magnitude, the power of two kept in `exponent`.
pub(crate) fn rescale(re: &mut f64, im: &mut f64, exponent: &mut i64) {
    let magnitude = re.abs().max(im.abs());
    if magnitude == 0.0 || !magnitude.is_finite() {
        return;
    }
    let e = magnitude.log2().round() as i64;
    if e.abs() > 64 {
        let scale = 2f64.powi(-e as i32);
        *re *= scale;
        *im *= scale;
        *exponent += e;
    }
}

/// The representative of `x`'s set in the union–find forest `parent` (path halving): the
/// clusters of overlapping disks of both certificates.
pub(crate) fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}
