//! The Weierstrass–Gerschgorin certificate of the roots: one disk per root, each holding
//! exactly one eigenvalue when isolated (a cluster of `k` holds `k`).

use faer::c64;

use super::error::SecularError;
use super::kernels::{find, reciprocal, rescale};
use super::roots::Root;

/// The certificate of a root set.
pub(super) struct Certificate {
    /// Certified radius of every root (a cluster's radius for its members).
    pub(super) radii: Vec<f64>,
    /// Whether each root's own disk reaches halfway to its nearest neighbour: the roots to
    /// recompute when the set is not certified.
    pub(super) unresolved: Vec<bool>,
    /// How many roots are in clusters.
    pub(super) clustered: usize,
    /// Why the certificate fails outright (a non-finite enclosure: coincident roots).
    pub(super) error: Option<SecularError>,
}

impl Certificate {
    /// Every root in its own disk.
    pub(super) fn isolated(&self) -> bool {
        self.error.is_none() && self.clustered == 0
    }
}

/// Certified radii of the roots `all` (each paired with its reference pole, the poles a
/// bijection onto `{±iωₖ : k active}`), and which roots are in clusters.
pub(super) fn certify(
    all: &[Root],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> Certificate {
    use rayon::prelude::*;
    let count = all.len();
    // A non-real root directly followed by its conjugate (as every routine here stores
    // them) shares its correction, conjugated: compute the first of each pair only.
    let is_pair = |i: usize| {
        i + 1 < count
            && all[i].value().im > 0.0
            && all[i + 1].pole == -all[i].pole
            && all[i + 1].offset == all[i].offset.conj()
    };
    let mut representatives = Vec::with_capacity(count);
    let mut i = 0;
    while i < count {
        representatives.push(i);
        i += if is_pair(i) { 2 } else { 1 };
    }
    let disk = |i: usize| disk_of(i, all, omegas, weights, active);
    let disks: Vec<(f64, f64)> = if count >= 256 {
        representatives.par_iter().map(|&i| disk(i)).collect()
    } else {
        representatives.iter().map(|&i| disk(i)).collect()
    };
    let mut radii = vec![0.0; count];
    let mut nearest = vec![f64::INFINITY; count];
    let mut error = None;
    for (&i, &(radius, near)) in representatives.iter().zip(&disks) {
        if !radius.is_finite() && error.is_none() {
            error = Some(SecularError::InfiniteEnclosure {
                eigenvalue: all[i].value(),
            });
        }
        radii[i] = radius;
        nearest[i] = near;
        if is_pair(i) {
            radii[i + 1] = radius;
            nearest[i + 1] = near;
        }
    }
    // A root whose own disk reaches halfway to its nearest neighbour is not resolved from
    // it (an innocent root inside a far larger disk of another root is).
    let unresolved: Vec<bool> = (0..count).map(|i| 2.0 * radii[i] >= nearest[i]).collect();
    let (radii, clustered) = clusters(all, radii, &nearest);
    Certificate {
        radii,
        unresolved,
        clustered,
        error,
    }
}

/// The disks `radii` of the roots `all` merged into clusters where they overlap (isolated
/// disks hold one root each): each member's radius becomes one that holds its whole
/// cluster; and how many roots are clustered. `nearest`: each root's distance to its nearest
/// neighbour.
fn clusters(all: &[Root], radii: Vec<f64>, nearest: &[f64]) -> (Vec<f64>, usize) {
    let count = all.len();
    let largest = radii.iter().copied().fold(0.0, f64::max);
    let suspects: Vec<usize> = (0..count)
        .filter(|&i| radii[i] + largest >= nearest[i])
        .collect();
    if suspects.is_empty() {
        return (radii, 0);
    }
    // Union–find over overlapping pairs among the suspects (an isolated disk meets none).
    let mut parent: Vec<usize> = (0..count).collect();
    // Sweep in the order of the imaginary parts: a pair can only overlap when their
    // imaginary parts are closer than the two radii.
    let mut sorted = suspects.clone();
    sorted.sort_by(|&a, &b| all[a].value().im.total_cmp(&all[b].value().im));
    let reach = suspects.iter().map(|&i| radii[i]).fold(0.0, f64::max);
    let distance_sq = |i: usize, j: usize| (all[i].value() - all[j].value()).norm_sqr();
    for (a, &i) in sorted.iter().enumerate() {
        let zi = all[i].value();
        for &j in &sorted[a + 1..] {
            if all[j].value().im - zi.im > radii[i] + reach {
                break;
            }
            let sum = radii[i] + radii[j];
            if distance_sq(i, j) <= sum * sum {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let mut clustered = 0;
    let mut cluster_radius = radii.clone();
    let mut groups: Vec<(usize, usize)> = suspects
        .iter()
        .map(|&i| (find(&mut parent, i), i))
        .collect();
    groups.sort_unstable();
    for group in groups.chunk_by(|a, b| a.0 == b.0) {
        if group.len() < 2 {
            continue;
        }
        clustered += group.len();
        let members: Vec<usize> = group.iter().map(|&(_, i)| i).collect();
        if members.len() <= 64 {
            // Every member lies within (distance to zᵢ + its radius) of zᵢ.
            for &i in &members {
                cluster_radius[i] = members
                    .iter()
                    .map(|&j| distance_sq(i, j).sqrt() + radii[j] + radii[i])
                    .fold(0.0, f64::max);
            }
        } else {
            // Through one member c: |zᵢ − zⱼ| + rⱼ ≤ |zᵢ − c| + max_j (|c − zⱼ| + rⱼ).
            let c = members[0];
            let spread = members
                .iter()
                .map(|&j| distance_sq(c, j).sqrt() + radii[j])
                .fold(0.0, f64::max);
            for &i in &members {
                cluster_radius[i] = distance_sq(i, c).sqrt() + spread + radii[i];
            }
        }
    }
    (cluster_radius, clustered)
}

/// The Gerschgorin radius `2 · (2m) · |Wᵢ|` (upper bound, rounding included, doubled) of
/// root `i`, and its distance to the nearest other root.
pub(super) fn disk_of(
    i: usize,
    all: &[Root],
    omegas: &[f64],
    weights: &[f64],
    active: &[usize],
) -> (f64, f64) {
    let eps = f64::EPSILON;
    let count = all.len();
    let zi = all[i];
    let lambda = zi.value();
    let lambda_norm = lambda.norm();
    // gᵢ = (zᵢ − πᵢ) f(zᵢ) = δ + λ Σⱼ βⱼ δ / Dⱼ, the own pole's term simplified to
    // λ βⱼ / (λ ∓ iωⱼ).
    let delta = zi.offset;
    let e = zi.square_offset();
    let (mut sre, mut sim) = (0.0, 0.0);
    let mut sum_error = 0.0;
    for &j in active {
        let w = omegas[j];
        let (factor, d) = if j == zi.mode {
            let d = zi.minus_pole(-zi.pole);
            (c64::new(1.0, 0.0), d)
        } else {
            (delta, zi.square_plus(e, w))
        };
        let (re, im) = reciprocal(d);
        let t = lambda * factor * c64::new(re * weights[j], im * weights[j]);
        sre += t.re;
        sim += t.im;
        // Relative rounding of λ ∓ iωⱼ (differences of magnitudes ≤ |λ| + ωⱼ), of the
        // square, the products and the reciprocal; |D| ≥ max(|Re D|, |Im D|).
        let d_floor = d.re.abs().max(d.im.abs());
        let d_size = if j == zi.mode {
            lambda_norm + w
        } else {
            (lambda_norm + w) * (lambda_norm + w)
        };
        let t_size = t.re.abs() + t.im.abs();
        sum_error += t_size * (16.0 + 4.0 * d_size / d_floor);
    }
    let sum = c64::new(sre, sim);
    let g_value = delta + sum;
    let terms = active.len() as f64 + 4.0;
    let g_error = eps * (sum_error + terms * (delta.norm() + sum_error / 16.0 + sum.norm()));
    // Π_{j≠i} (zᵢ − πⱼ)/(zᵢ − zⱼ), rescaled to stay in range; two interleaved partial
    // products (even and odd j) so that consecutive factors do not wait for each other.
    let mut partial = [(1.0f64, 0.0f64, 0i64); 2];
    let mut product_error = 0.0;
    let mut nearest_sq = f64::INFINITY;
    let delta_size = delta.re.abs() + delta.im.abs();
    for (j, zj) in all.iter().enumerate() {
        if j == i {
            continue;
        }
        let dp = zi.pole - zj.pole;
        let (nre, nim) = (delta.re, delta.im + dp);
        let (dre, dim) = (delta.re - zj.offset.re, (delta.im - zj.offset.im) + dp);
        let dd = dre * dre + dim * dim;
        nearest_sq = nearest_sq.min(dd);
        // n/d = n conj(d) / |d|².
        let inverse = 1.0 / dd;
        let qre = (nre * dre + nim * dim) * inverse;
        let qim = (nim * dre - nre * dim) * inverse;
        let (pre, pim, exponent) = &mut partial[j & 1];
        let (a, b) = (*pre * qre - *pim * qim, *pre * qim + *pim * qre);
        *pre = a;
        *pim = b;
        // Relative rounding of the factor: 13 roundings of the products, sums and the
        // reciprocal, and those of n and d, relative to their sizes (one division for
        // both: a/x + b/y = (a y + b x)/(x y)).
        let n_floor = nre.abs().max(nim.abs());
        let d_floor = dre.abs().max(dim.abs());
        let offset_size = zj.offset.re.abs() + zj.offset.im.abs();
        let (n_size, d_size) = (delta_size + dp.abs(), delta_size + offset_size + dp.abs());
        product_error += 13.0 + 2.0 * (n_size * d_floor + d_size * n_floor) / (n_floor * d_floor);
        if j % 64 < 2 {
            rescale(pre, pim, exponent);
        }
    }
    for (pre, pim, exponent) in &mut partial {
        rescale(pre, pim, exponent);
    }
    let [(re0, im0, e0), (re1, im1, e1)] = partial;
    let (mut pre, mut pim) = (re0 * re1 - im0 * im1, re0 * im1 + im0 * re1);
    product_error += 2.0; // the joining product
    let mut exponent = e0 + e1;
    rescale(&mut pre, &mut pim, &mut exponent);
    let magnitude = (g_value.norm() + g_error)
        * (pre * pre + pim * pim).sqrt()
        * (1.0 + eps * product_error + 1e-12)
        * 2f64.powi(exponent.clamp(-2000, 2000) as i32);
    let radius = 2.0 * count as f64 * magnitude * 2.0;
    (
        if radius.is_nan() {
            f64::INFINITY
        } else {
            radius
        },
        nearest_sq.sqrt(),
    )
}
