//! Root finding of the regularised loop: Newton from a pole, the Aberth–Ehrlich
//! iteration, conjugate pairing and attachment of roots to poles.

use faer::c64;

use super::{LoopData, PoleRoot, MAX_ABERTH_SWEEPS, MAX_NEWTON_STEPS};
use crate::analysis::secular::aberth_sweeps;

pub(super) fn conjugate_pole(data: &LoopData, j: usize) -> usize {
    let n2 = 2 * data.modes();
    if j < n2 {
        j ^ 1
    } else {
        n2 + ((j - n2) ^ 1)
    }
}

/// Newton on `Fⱼ` from `δ = start`; `None` when it does not converge near the pole.
pub(super) fn newton_from_pole(data: &LoopData, j: usize, start: c64) -> Option<PoleRoot> {
    let pole = data.pole(j);
    let real = pole.im == 0.0;
    let reach = pole.norm().max(data.filter.map_or(0.0, |f| f.cutoff));
    let mut delta = start;
    let mut small_steps = 0;
    for _ in 0..MAX_NEWTON_STEPS {
        let (f, f_prime, _) = data.pole_free(j, delta);
        let mut step = f / f_prime;
        if real {
            step.im = 0.0;
        }
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        delta -= step;
        if delta.norm() > reach {
            return None;
        }
        let lambda = pole + delta;
        if step.norm() <= 4.0 * f64::EPSILON * delta.norm() {
            return Some(PoleRoot {
                pole: j,
                offset: delta,
                exact: false,
            });
        }
        if step.norm() <= 4.0 * f64::EPSILON * lambda.norm() {
            small_steps += 1;
            if small_steps >= 3 {
                return Some(PoleRoot {
                    pole: j,
                    offset: delta,
                    exact: false,
                });
            }
        }
    }
    None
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
/// another to `1e-9` of their modulus: Newton from two poles met.
pub(super) fn coincident_poles(data: &LoopData, roots: &[PoleRoot]) -> Vec<usize> {
    let mut values: Vec<(c64, usize)> = roots
        .iter()
        .flat_map(|r| {
            let z = data.pole(r.pole) + r.offset;
            [(z, r.pole), (z.conj(), r.pole)]
        })
        .collect();
    values.sort_by(|a, b| a.0.im.total_cmp(&b.0.im).then(a.0.re.total_cmp(&b.0.re)));
    let mut out = Vec::new();
    for (a, (z, j)) in values.iter().enumerate() {
        let tolerance = 1e-9 * z.norm();
        for (w, k) in &values[a + 1..] {
            if w.im - z.im > tolerance {
                break;
            }
            // A real pole's real root meets its own conjugate: not a coincidence (a
            // complex pole's root on the real axis is: its pair's other root is missing).
            if (j != k || data.pole(*j).im != 0.0) && (w - z).norm() <= tolerance {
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
pub(super) fn aberth(data: &LoopData, z: &mut [c64], free: &[usize]) -> Result<(), String> {
    let scale = z.iter().map(|x| x.norm()).fold(0.0, f64::max);
    aberth_sweeps(z, free, scale, MAX_ABERTH_SWEEPS, |x| {
        data.newton_correction(x)
    })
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
        })
        .collect()
}
