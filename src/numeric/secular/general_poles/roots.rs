//! Root finding of the regularised loop: Newton from a pole, the Aberth–Ehrlich
//! iteration, conjugate pairing and attachment of roots to poles.

use faer::c64;

use super::data::{LoopData, PoleRoot};
use crate::numeric::secular::error::{GeneralPolesError, Unsolved};
use crate::numeric::secular::kernels::{aberth_sweeps, conjugate_order};

/// Most Newton steps per root.
const MAX_NEWTON_STEPS: usize = 80;

/// Most Aberth sweeps.
const MAX_ABERTH_SWEEPS: usize = 600;

pub(super) fn conjugate_pole(data: &LoopData, j: usize) -> usize {
    let n2 = 2 * data.modes();
    if j < n2 {
        j ^ 1
    } else {
        n2 + ((j - n2) ^ 1)
    }
}

/// Roots this much nearer 0 than their pole are stored from 0 ([`PoleRoot::origin`]).
const NEAR_ZERO: f64 = 1e-6;

/// Newton on `Fⱼ` from `δ = start`; `None` when it does not converge near the pole. An
/// iterate with `|λ| ≤ NEAR_ZERO |πⱼ|` continues from 0 (`λ = δ`), so that a root near 0
/// is not quantised to `ε |πⱼ|`. For the pole left to a deflated cluster's coupled
/// combination, `repel` (`(pole, offset, σ)`) divides out the cluster's inner roots
/// (`σ = 1`, Maehly) and multiplies in its other poles (`σ = −1`): the step is
/// `F / (F′ − F Σ σₖ/(λ − zₖ))`.
pub(super) fn newton_from_pole(
    data: &LoopData,
    j: usize,
    start: c64,
    repel: &[(usize, c64, f64)],
) -> Option<PoleRoot> {
    let pole = data.pole(j);
    let real = pole.im == 0.0;
    let reach = pole.norm().max(data.filter.map_or(0.0, |f| f.cutoff));
    let mut delta = start;
    let mut origin = false;
    let mut small_steps = 0;
    let root = |delta, origin| PoleRoot {
        pole: j,
        offset: delta,
        exact: false,
        origin,
    };
    for _ in 0..MAX_NEWTON_STEPS {
        let reference = if origin { c64::new(0.0, 0.0) } else { pole };
        let (f, f_prime, _) = data.pole_free_at(j, reference, delta);
        let mut step = if repel.is_empty() {
            f / f_prime
        } else {
            let known: c64 = repel
                .iter()
                .map(|&(k, d, sign)| ((reference - data.pole(k)) + (delta - d)).inv() * sign)
                .sum();
            f / (f_prime - f * known)
        };
        if real {
            step.im = 0.0;
        }
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        delta -= step;
        let lambda = reference + delta;
        if (lambda - pole).norm() > reach {
            return None;
        }
        if !origin && lambda.norm() <= NEAR_ZERO * pole.norm() {
            origin = true;
            delta = lambda;
            small_steps = 0;
            continue;
        }
        if step.norm() <= 4.0 * f64::EPSILON * delta.norm() {
            return Some(root(delta, origin));
        }
        if step.norm() <= 4.0 * f64::EPSILON * lambda.norm() {
            small_steps += 1;
            if small_steps >= 3 {
                return Some(root(delta, origin));
            }
        }
    }
    None
}

/// Roots near 0 attached to a far pole (by the Aberth–Ehrlich path) polished by Newton on
/// `Fᵢ` from 0 ([`PoleRoot::origin`]); unchanged when that does not converge.
pub(super) fn polish_near_zero(data: &LoopData, all: &mut [PoleRoot]) {
    for r in all.iter_mut() {
        let pole = data.pole(r.pole);
        let lambda = data.value(r);
        if r.exact || r.origin || lambda.norm() > NEAR_ZERO * pole.norm() {
            continue;
        }
        let mut delta = lambda;
        let mut converged = false;
        for _ in 0..MAX_NEWTON_STEPS {
            let (f, f_prime, _) = data.pole_free_at(r.pole, c64::new(0.0, 0.0), delta);
            let mut step = f / f_prime;
            if lambda.im == 0.0 {
                // A real root stays real (the polynomial is real).
                step.im = 0.0;
            }
            if !(step.re.is_finite() && step.im.is_finite()) {
                break;
            }
            delta -= step;
            if step.norm() <= 4.0 * f64::EPSILON * delta.norm() {
                converged = true;
                break;
            }
        }
        if converged
            && (delta - lambda).norm() <= 1e-3 * lambda.norm() + 4.0 * f64::EPSILON * pole.norm()
        {
            r.offset = delta;
            r.origin = true;
        }
    }
}

/// The upper pole (`Im ≥ 0`) of pole `j`'s conjugate pair.
pub(super) fn upper_of(data: &LoopData, j: usize) -> usize {
    if data.pole(j).im < 0.0 {
        conjugate_pole(data, j)
    } else {
        j
    }
}

/// The upper poles of the roots (and their conjugates) of `roots` that coincide with
/// another: Newton from two poles met. Their difference is formed from the offsets,
/// `(Rₐ − R_b) + (δₐ − δ_b)`, and compared with `1e-9 max |δ| + 64 ε |λ|` (not `1e-9 |λ|`:
/// the roots near two poles `1e-10 |λ|` apart are distinct); for two poles that each have
/// another within `1e-5 |p|` (`member`, deflated or not: `super::deflation`) with
/// `1e-9 max |δ| + 64 ε (|Rₐ − R_b| + |δₐ| + |δ_b|)`, the rounding of that difference
/// (their roots may be far closer than `ε |λ|`).
pub(super) fn coincident_poles(data: &LoopData, roots: &[PoleRoot], member: &[bool]) -> Vec<usize> {
    let mut values: Vec<(c64, usize, c64, c64)> = roots
        .iter()
        .flat_map(|r| {
            let z = data.value(r);
            let reference = data.reference(r);
            [
                (z, r.pole, reference, r.offset),
                (z.conj(), r.pole, reference.conj(), r.offset.conj()),
            ]
        })
        .collect();
    values.sort_by(|a, b| a.0.im.total_cmp(&b.0.im).then(a.0.re.total_cmp(&b.0.re)));
    let mut out = Vec::new();
    for (a, (z, j, rz, dz)) in values.iter().enumerate() {
        let tolerance = 1e-9 * z.norm();
        for (w, k, rw, dw) in &values[a + 1..] {
            if w.im - z.im > tolerance {
                break;
            }
            let difference = (rz - rw) + (dz - dw);
            let rounding = if member[*j] && member[*k] {
                (rz - rw).norm() + dz.norm() + dw.norm()
            } else {
                z.norm()
            };
            let close = 1e-9 * dz.norm().max(dw.norm()) + 64.0 * f64::EPSILON * rounding;
            // A real pole's real root meets its own conjugate: not a coincidence (a
            // complex pole's root on the real axis is: its pair's other root is missing).
            if (j != k || data.pole(*j).im != 0.0) && difference.norm() <= close {
                out.extend([upper_of(data, *j), upper_of(data, *k)]);
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The Aberth–Ehrlich iteration on the roots `z[i]`, `i ∈ free`, the others held fixed
/// (they repel the free ones: implicit deflation): [`aberth_sweeps`] with this loop's
/// Newton correction.
pub(super) fn aberth(
    data: &LoopData,
    z: &mut [c64],
    free: &[usize],
) -> Result<(), GeneralPolesError> {
    let scale = z.iter().map(|x| x.norm()).fold(0.0, f64::max);
    Ok(aberth_sweeps(z, free, scale, MAX_ABERTH_SWEEPS, |x| {
        data.newton_correction(x)
    })?)
}

/// Pairs each root (conjugate-symmetric, as `symmetrise` orders them) with a pole,
/// nearest first (greedy), conjugate roots with conjugate poles.
pub(super) fn attach(data: &LoopData, z: &[c64], poles: &[usize]) -> Vec<PoleRoot> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(z.len() * poles.len());
    for (a, zi) in z.iter().enumerate() {
        for (b, &j) in poles.iter().enumerate() {
            pairs.push(((zi - data.pole(j)).norm(), a, b));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut root_pole = vec![usize::MAX; z.len()];
    let mut used = vec![false; poles.len()];
    for (_, a, b) in pairs {
        if root_pole[a] == usize::MAX && !used[b] {
            root_pole[a] = poles[b];
            used[b] = true;
        }
    }
    z.iter()
        .zip(root_pole)
        .map(|(zi, j)| PoleRoot {
            pole: j,
            offset: zi - data.pole(j),
            exact: false,
            origin: false,
        })
        .collect()
}

/// Conjugate-symmetric form of a root set of a real polynomial (as `secular::symmetrise`
/// orders it: the roots with `Im > 0` each followed by its conjugate, then the real ones),
/// without forcing a complex pair near the real axis onto it: a root with
/// `|Im| > 64 ε |λ|` is paired, nearest first, with a root on the other side within half
/// their imaginary parts of its conjugate; the unpaired within `1e-9 |λ|` of the axis are
/// real (the certificate then settles the rest).
pub(super) fn pair_conjugates(z: &[c64]) -> Result<Vec<c64>, GeneralPolesError> {
    let off_axis = |x: &c64| x.im.abs() > 64.0 * f64::EPSILON * x.norm();
    let upper: Vec<usize> = (0..z.len())
        .filter(|&i| z[i].im > 0.0 && off_axis(&z[i]))
        .collect();
    let lower: Vec<usize> = (0..z.len())
        .filter(|&i| z[i].im < 0.0 && off_axis(&z[i]))
        .collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(upper.len() * lower.len());
    for &u in &upper {
        for &l in &lower {
            let distance = (z[u] - z[l].conj()).norm();
            if distance <= 0.5 * z[u].im.min(-z[l].im) {
                pairs.push((distance, u, l));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut taken = vec![false; z.len()];
    let mut complex = Vec::new();
    for (_, u, l) in pairs {
        if !taken[u] && !taken[l] {
            taken[u] = true;
            taken[l] = true;
            complex.push((z[u] + z[l].conj()) * 0.5);
        }
    }
    let mut real = Vec::new();
    for (i, x) in z.iter().enumerate().filter(|(i, _)| !taken[*i]) {
        if x.im.abs() > 1e-9 * x.norm() {
            return Err(GeneralPolesError::Unsolved(Unsolved::NoConjugate {
                index: i,
                root: *x,
            }));
        }
        real.push(c64::new(x.re, 0.0));
    }
    Ok(conjugate_order(complex, real))
}

/// The roots `all` with each complex pair adjacent, `Im > 0` first, and exactly
/// conjugate: on conjugate references (poles, or 0) the second offset is the conjugate of
/// the first; otherwise (e.g. a pair on two real poles) the second is stored from 0 as the
/// conjugate when it is not near its pole (`|λ| ≤ 2|λ − π|`), else its offset is set so
/// that `fl(π + δ)` is the conjugate when a few corrections find one (a few ulps of `|λ|`;
/// before the certificate, which covers the result).
pub(super) fn exactly_symmetric(data: &LoopData, all: &[PoleRoot]) -> Vec<PoleRoot> {
    let values: Vec<c64> = all.iter().map(|r| data.value(r)).collect();
    let mut taken = vec![false; all.len()];
    let mut out = Vec::with_capacity(all.len());
    for i in 0..all.len() {
        if taken[i] {
            continue;
        }
        taken[i] = true;
        if values[i].im == 0.0 {
            out.push(all[i]);
            continue;
        }
        let opposite = |j: usize| !taken[j] && values[j].im * values[i].im < 0.0;
        let next = i + 1;
        let adjacent = next < all.len()
            && opposite(next)
            && (values[next] - values[i].conj()).norm() <= 1e-9 * values[i].norm();
        let partner = if adjacent {
            Some(next)
        } else {
            (0..all.len()).filter(|&j| opposite(j)).min_by(|&a, &b| {
                let da = (values[a] - values[i].conj()).norm();
                let db = (values[b] - values[i].conj()).norm();
                da.total_cmp(&db)
            })
        };
        let Some(j) = partner else {
            out.push(all[i]);
            continue;
        };
        taken[j] = true;
        let (up, down) = if values[i].im > 0.0 { (i, j) } else { (j, i) };
        let first = all[up];
        let mut second = all[down];
        let (r1, r2) = (data.reference(&first), data.reference(&second));
        let target = values[up].conj();
        if r2 == r1.conj() {
            second.offset = first.offset.conj();
        } else if target.norm() <= 2.0 * (target - data.pole(second.pole)).norm() {
            // Far from its pole: stored from 0, exactly the conjugate.
            second.offset = target;
            second.origin = true;
        } else {
            second.offset = c64::new(
                offset_hitting(r2.re, target.re),
                offset_hitting(r2.im, target.im),
            );
        }
        out.push(first);
        out.push(second);
    }
    out
}

/// `d` with `fl(r + d) = t` when a few corrections find it (else the nearest tried).
fn offset_hitting(r: f64, t: f64) -> f64 {
    let mut d = t - r;
    for _ in 0..4 {
        let s = r + d;
        if s == t {
            break;
        }
        d += t - s;
    }
    d
}
