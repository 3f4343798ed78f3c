//! The deflation of nearly equal coupled poles (the module docs of [`super`]): clusters,
//! their compressions, the threshold, and the Newton starts they give.

use faer::c64;

use crate::numeric::secular::general_poles::data::LoopData;
use crate::numeric::secular::kernels::find;

/// Poles within this of each other (relative to the larger modulus) are candidates.
const NEAR: f64 = 1e-5;

/// The deflation threshold `τ`: a cluster is deflated when every inner root's estimated
/// distance from its deflated value is at most `τ` times its separation.
pub(in crate::numeric::secular::general_poles) const THRESHOLD: f64 = 1e-2;

/// Largest cluster deflated (its compression is a dense eigenproblem, O(n³)).
const MAX_CLUSTER: usize = 512;

/// How often a candidate group is split at its widest gap before it is given up.
const MAX_SPLITS: usize = 6;

/// The Newton starts that the deflated clusters give, per pole index.
#[derive(Debug, Clone)]
pub(in crate::numeric::secular::general_poles) struct NearDeflation {
    /// The start offset of the inner root attached to this pole.
    pub(in crate::numeric::secular::general_poles) starts: Vec<Option<c64>>,
    /// For the pole of a cluster left without an inner root: the points `(pole, offset,
    /// sign)` that its Newton iteration divides out (`+1`: the inner roots, Maehly's
    /// deflation) or multiplies in (`−1`: the cluster's other poles), so that it iterates
    /// on `Fⱼ Π (λ − pₖ) / Π (λ − zₖ)`, smooth over the cluster.
    pub(in crate::numeric::secular::general_poles) repel: Vec<Vec<(usize, c64, f64)>>,
    /// Whether the pole has another within `NEAR` (deflated or not): the coincidence of
    /// Newton's roots from such poles is judged on their offsets.
    pub(in crate::numeric::secular::general_poles) member: Vec<bool>,
}

impl NearDeflation {
    fn none(size: usize) -> Self {
        NearDeflation {
            starts: vec![None; size],
            repel: vec![Vec::new(); size],
            member: vec![false; size],
        }
    }
}

/// The deflated clusters among the upper mode poles `upper` (`Im ≥ 0`, coupled) of
/// `data`, and the Newton starts they give (none when no two poles are near).
pub(in crate::numeric::secular::general_poles) fn near_deflation(
    data: &LoopData,
    upper: &[usize],
) -> NearDeflation {
    let size = data.state_size();
    let mut out = NearDeflation::none(size);
    let modes: Vec<usize> = upper
        .iter()
        .copied()
        .filter(|&j| j < 2 * data.modes())
        .collect();
    let groups = candidate_groups(data, &modes);
    if groups.is_empty() {
        return out;
    }
    for &j in groups.iter().flatten() {
        out.member[j] = true;
    }
    // The residues of f at every coupled pole: f = 1 + Σ ρ_π / (λ − π).
    let coupled = data.coupled_poles();
    let residues: Vec<(usize, c64)> = coupled
        .iter()
        .map(|&j| (j, data.pole_free_at(j, data.pole(j), c64::new(0.0, 0.0)).0))
        .collect();
    let mut pending: Vec<(Vec<usize>, usize)> = groups.into_iter().map(|g| (g, 0)).collect();
    while let Some((group, splits)) = pending.pop() {
        if group.len() > MAX_CLUSTER {
            continue;
        }
        match plan(data, &group, &residues) {
            Some(p) => {
                for &(j, offset) in &p.inner {
                    out.starts[j] = Some(offset);
                }
                if let Some(start) = p.coupled {
                    out.starts[p.leftover] = Some(start);
                    continue;
                }
                let zero = c64::new(0.0, 0.0);
                out.repel[p.leftover] = p
                    .inner
                    .iter()
                    .map(|&(j, offset)| (j, offset, 1.0))
                    .chain(
                        group
                            .iter()
                            .filter(|&&j| j != p.leftover)
                            .map(|&j| (j, zero, -1.0)),
                    )
                    .collect();
            }
            None if group.len() > 2 && splits < MAX_SPLITS => {
                for part in split(data, &group) {
                    if part.len() >= 2 {
                        pending.push((part, splits + 1));
                    }
                }
            }
            None => {}
        }
    }
    out
}

/// Single-linkage groups (two or more) of the poles `poles` within `NEAR` of each other;
/// real and complex poles apart.
fn candidate_groups(data: &LoopData, poles: &[usize]) -> Vec<Vec<usize>> {
    let mut groups = Vec::new();
    for real in [true, false] {
        let mut kind: Vec<usize> = poles
            .iter()
            .copied()
            .filter(|&j| (data.pole(j).im == 0.0) == real)
            .collect();
        // Sorted by the coordinate along which such poles spread.
        let key = |j: usize| {
            let p = data.pole(j);
            if real {
                p.re
            } else {
                p.im
            }
        };
        kind.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
        let linked = |a: usize, b: usize| {
            let (p, q) = (data.pole(a), data.pole(b));
            (p - q).norm() <= NEAR * p.norm().max(q.norm())
        };
        let mut parent: Vec<usize> = (0..kind.len()).collect();
        for a in 0..kind.len() {
            let reach = 2.0 * NEAR * data.pole(kind[a]).norm();
            for b in a + 1..kind.len() {
                if key(kind[b]) - key(kind[a]) > reach {
                    break;
                }
                if linked(kind[a], kind[b]) {
                    let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                    parent[ra] = rb;
                }
            }
        }
        groups.extend(components(&kind, &mut parent));
    }
    groups
}

/// The components (two or more members) of the union–find forest `parent` over `items`.
fn components(items: &[usize], parent: &mut [usize]) -> Vec<Vec<usize>> {
    let mut by_root: Vec<Vec<usize>> = vec![Vec::new(); items.len()];
    for (a, &item) in items.iter().enumerate() {
        let r = find(parent, a);
        by_root[r].push(item);
    }
    by_root.into_iter().filter(|g| g.len() >= 2).collect()
}

/// `group` split at its widest gap: the single-linkage components below the longest edge
/// of its minimum spanning tree (Prim, O(n²)).
fn split(data: &LoopData, group: &[usize]) -> Vec<Vec<usize>> {
    let n = group.len();
    let distance = |a: usize, b: usize| (data.pole(group[a]) - data.pole(group[b])).norm();
    let mut in_tree = vec![false; n];
    let mut best = vec![f64::INFINITY; n];
    best[0] = 0.0;
    let mut longest = 0.0f64;
    for _ in 0..n {
        let next = (0..n)
            .filter(|&a| !in_tree[a])
            .min_by(|&a, &b| best[a].total_cmp(&best[b]))
            .expect("a vertex left");
        in_tree[next] = true;
        longest = longest.max(best[next]);
        for a in 0..n {
            if !in_tree[a] {
                best[a] = best[a].min(distance(next, a));
            }
        }
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for a in 0..n {
        for b in a + 1..n {
            if distance(a, b) < longest {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                parent[ra] = rb;
            }
        }
    }
    let mut by_root: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (a, &j) in group.iter().enumerate() {
        let r = find(&mut parent, a);
        by_root[r].push(j);
    }
    by_root.into_iter().filter(|g| !g.is_empty()).collect()
}

/// A deflated cluster: its roots `(pole, offset)` and the pole left for the coupled
/// combination (with its start offset when the local model places it).
struct Plan {
    inner: Vec<(usize, c64)>,
    leftover: usize,
    coupled: Option<c64>,
}

/// Below this coupling (largest `|ρⱼ| / (|a| dⱼ)`, `dⱼ` the distance to the nearest other
/// pole of the cluster) the roots stay within this fraction of the gaps of their own poles,
/// where Newton from each pole finds them: no deflation.
pub(in crate::numeric::secular::general_poles) const WEAK_COUPLING: f64 = 1e-3;

/// The rest of `f` about the last pole of a cluster: `a = 1 + Σ_{π∉C} ρ_π/(p − π)` and
/// the other poles' `(|ρ_π|, |p − π|)`, which bound its variation.
struct Rest {
    a: c64,
    others: Vec<(f64, f64)>,
}

impl Rest {
    /// A bound of `|a(λ) − a(p)|` for `|λ − p| ≤ radius` (`None` when another pole is
    /// within twice the radius: the cluster is not isolated).
    fn variation(&self, radius: f64) -> Option<f64> {
        let mut total = 0.0;
        for &(r, d) in &self.others {
            if d.is_nan() || d <= 2.0 * radius {
                return None;
            }
            total += r * radius / (d * (d - radius));
        }
        Some(total)
    }
}

/// The deflation of the cluster `group` (the module docs of [`super`]), or `None` when it
/// is weakly coupled or its local model is not accurate to the threshold. `residues`:
/// `(pole, ρ)` of every coupled pole.
fn plan(data: &LoopData, group: &[usize], residues: &[(usize, c64)]) -> Option<Plan> {
    let n = group.len();
    let last = group[n - 1];
    let p_last = data.pole(last);
    let real = p_last.im == 0.0;
    let rho_of = |j: usize| residues.iter().find(|(k, _)| *k == j).map(|r| r.1);
    let rho: Vec<c64> = group.iter().map(|&j| rho_of(j)).collect::<Option<_>>()?;
    // Local coordinates about the last pole (exact differences of nearby poles).
    let y: Vec<c64> = group.iter().map(|&j| data.pole(j) - p_last).collect();
    let mut rest = Rest {
        a: c64::new(1.0, 0.0),
        others: Vec::with_capacity(residues.len()),
    };
    for &(j, r) in residues {
        if !group.contains(&j) {
            let d = p_last - data.pole(j);
            rest.a += r / d;
            rest.others.push((r.norm(), d.norm()));
        }
    }
    let coupling = y
        .iter()
        .zip(&rho)
        .map(|(yj, r)| {
            let gap = y
                .iter()
                .filter(|yi| *yi != yj)
                .map(|yi| (yi - yj).norm())
                .fold(f64::INFINITY, f64::min);
            r.norm() / (rest.a.norm() * gap)
        })
        .fold(0.0, f64::max);
    if coupling.is_nan() || coupling < WEAK_COUPLING {
        return None;
    }
    let (mut roots, solve_error, neglected) = local_roots(&y, &rho, rest.a)?;
    if real {
        for x in roots.iter_mut() {
            let moved = x.im.abs();
            *x = c64::new(x.re, 0.0);
            if moved > solve_error {
                // A complex pair about real poles: Newton from them stays real.
                return None;
            }
        }
    }
    let coupled = roots.pop().expect("n ≥ 2 roots");
    let radius = y.iter().chain(&roots).map(|v| v.norm()).fold(0.0, f64::max);
    let variation = rest.variation(radius)?;
    let accurate = |k: usize, x: c64, variation: f64| {
        let slope: c64 = y
            .iter()
            .zip(&rho)
            .map(|(yj, r)| r / ((x - yj) * (x - yj)))
            .sum();
        let separation = y
            .iter()
            .chain(roots.iter().take(k))
            .chain(roots.iter().skip(k + 1))
            .map(|z| (x - z).norm())
            .fold(f64::INFINITY, f64::min);
        (variation + neglected) / slope.norm() + solve_error <= THRESHOLD * separation
    };
    if !roots
        .iter()
        .enumerate()
        .all(|(k, &x)| accurate(k, x, variation))
    {
        return None;
    }
    let finite = coupled.re.is_finite() && coupled.im.is_finite();
    let coupled = rest
        .variation(coupled.norm().max(radius))
        .filter(|_| finite)
        .filter(|&v| accurate(roots.len(), coupled, v))
        .map(|_| coupled);
    Some(assign(data, group, last, &y, &roots, coupled))
}

/// Above this `|Σ ρ / a|` (relative to the cluster's size) the local model's inner roots
/// are those of its compression (`a → 0`); below it the local model is solved whole.
const COMPRESSED: f64 = 1e6;

/// The `n` roots (the `n − 1` nearest first, the farthest, the coupled combination's,
/// last) of the local model `a + Σ ρⱼ / (x − yⱼ) = 0` about the last pole (`yₙ = 0`), a
/// bound of the eigensolver's error, and the part of `|a|` they neglect (all of it for
/// the compression); `None` when `Σ ρ` vanishes or the eigenvalues fail.
fn local_roots(y: &[c64], rho: &[c64], a: c64) -> Option<(Vec<c64>, f64, f64)> {
    let n = y.len();
    let total: c64 = rho.iter().sum();
    let spread: f64 = rho.iter().map(|r| r.norm()).sum();
    if total.norm().is_nan() || total.norm() <= 1e-12 * spread {
        return None;
    }
    let size = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let y_norm = y.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    let rho_norm = rho.iter().map(|r| r.norm_sqr()).sum::<f64>().sqrt();
    let mut neglected = 0.0;
    let (mut roots, matrix_norm) = if n == 2 {
        // a x² + (S − a y₁) x − ρ₂ y₁ = 0 (y₂ = 0), without cancellation: the inner root
        // is dlaed2's rotated entry (ρ₂ y₁ + ρ₁ y₂)/(ρ₁ + ρ₂) when a → 0.
        let (b, c) = (total - a * y[0], -(rho[1] * y[0]));
        let root = (b * b - a * c * 4.0).sqrt();
        let q = if (b.conj() * root).re >= 0.0 {
            (b + root) * -0.5
        } else {
            (b - root) * -0.5
        };
        (vec![c / q, q / a], y_norm)
    } else if total.norm() > COMPRESSED * size * a.norm() {
        // The compression onto the combinations the loop does not see: the eigenvalues of
        // (I − ρ′1ᵀ/S) diag(y′) (y′, ρ′ without the last pole), and the coupled root by
        // the trace of diag(y) − ρ1ᵀ/a.
        let m = n - 1;
        let matrix = faer::Mat::<c64>::from_fn(m, m, |i, k| {
            let v = -(rho[i] * y[k]) / total;
            if i == k {
                v + y[k]
            } else {
                v
            }
        });
        let mut inner = matrix.eigenvalues().ok()?;
        let trace: c64 = y.iter().sum::<c64>() - total / a;
        inner.push(trace - inner.iter().sum::<c64>());
        neglected = a.norm();
        (inner, y_norm * (1.0 + rho_norm / total.norm()))
    } else {
        let matrix = faer::Mat::<c64>::from_fn(n, n, |i, k| {
            let v = -rho[i] / a;
            if i == k {
                v + y[k]
            } else {
                v
            }
        });
        let roots = matrix.eigenvalues().ok()?;
        (roots, y_norm + rho_norm * (n as f64).sqrt() / a.norm())
    };
    // The coupled root may be infinite or NaN (a = 0): last, its start unknown.
    let size_of = |x: &c64| {
        let r = x.norm();
        if r.is_nan() {
            f64::INFINITY
        } else {
            r
        }
    };
    roots.sort_by(|u, v| size_of(u).total_cmp(&size_of(v)));
    if !roots[..n - 1]
        .iter()
        .all(|x| x.re.is_finite() && x.im.is_finite())
    {
        return None;
    }
    Some((
        roots,
        16.0 * n as f64 * f64::EPSILON * matrix_norm,
        neglected,
    ))
}

/// The inner roots `roots` (about the last pole, local coordinates `y`) attached to the
/// cluster's poles nearest first; the pole left over takes the coupled combination
/// (`coupled`, its start when known).
fn assign(
    data: &LoopData,
    group: &[usize],
    last: usize,
    y: &[c64],
    roots: &[c64],
    coupled: Option<c64>,
) -> Plan {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(roots.len() * y.len());
    for (k, x) in roots.iter().enumerate() {
        for (a, yj) in y.iter().enumerate() {
            pairs.push(((x - yj).norm(), k, a));
        }
    }
    pairs.sort_by(|u, v| u.0.total_cmp(&v.0));
    let mut pole_of = vec![usize::MAX; roots.len()];
    let mut used = vec![false; group.len()];
    for (_, k, a) in pairs {
        if pole_of[k] == usize::MAX && !used[a] {
            pole_of[k] = a;
            used[a] = true;
        }
    }
    let p_last = data.pole(last);
    let offset = |j: usize, x: c64| (p_last - data.pole(j)) + x;
    let inner = roots
        .iter()
        .zip(&pole_of)
        .map(|(x, &a)| (group[a], offset(group[a], *x)))
        .collect();
    let leftover = group[used.iter().position(|u| !u).expect("n poles, n − 1 roots")];
    Plan {
        inner,
        leftover,
        coupled: coupled.map(|x| offset(leftover, x)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `a + Σ ρⱼ/(x − yⱼ)` and its derivative.
    fn local(y: &[c64], rho: &[c64], a: c64, x: c64) -> (c64, c64) {
        let (mut g, mut dg) = (a, c64::new(0.0, 0.0));
        for (yj, r) in y.iter().zip(rho) {
            let e = (x - yj).inv();
            g += r * e;
            dg -= r * e * e;
        }
        (g, dg)
    }

    #[test]
    fn a_pair_without_the_rest_is_dlaed2s_rotated_entry() {
        let y = [c64::new(-2e-6, 1e-4), c64::new(0.0, 0.0)];
        let rho = [c64::new(3.0, 0.5), c64::new(1.0, -0.25)];
        let (roots, _, neglected) = local_roots(&y, &rho, c64::new(0.0, 0.0)).unwrap();
        let total = rho[0] + rho[1];
        let rotated = (rho[1] * y[0] + rho[0] * y[1]) / total;
        assert!((roots[0] - rotated).norm() <= 4.0 * f64::EPSILON * rotated.norm());
        assert!(
            !roots[1].norm().is_finite(),
            "a = 0: the coupled root is at infinity"
        );
        assert_eq!(neglected, 0.0);
    }

    #[test]
    fn the_local_roots_solve_the_local_model_in_every_regime() {
        let n = 6;
        let p: Vec<c64> = (0..n)
            .map(|k| c64::new(-1e-3 * k as f64, k as f64 * (1.0 + 0.1 * (k % 3) as f64)))
            .collect();
        let y: Vec<c64> = p.iter().map(|pk| pk - p[n - 1]).collect();
        let rho: Vec<c64> = (0..n)
            .map(|k| c64::new(1.0 + 0.3 * (k % 4) as f64, 0.2 - 0.1 * (k % 2) as f64))
            .collect();
        let size = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
        // From the compression (a → 0) to the whole local model (|S/a| ~ the cluster).
        for a in [1e-12, 1e-8, 1e-4, 1e-1, 1.0] {
            let a = c64::new(a, 0.3 * a);
            let (roots, solve_error, neglected) = local_roots(&y, &rho, a).unwrap();
            assert_eq!(roots.len(), n);
            for &x in &roots[..n - 1] {
                let (g, dg) = local(&y, &rho, a, x);
                let distance = (g / dg).norm();
                let allowed = neglected / dg.norm() + solve_error + 1e-12 * size;
                assert!(
                    distance <= 2.0 * allowed,
                    "a = {a}: {distance:e} > {allowed:e}"
                );
            }
        }
    }
}
