//! The Weierstrass–Gerschgorin certificate of the regularised loop's roots.

use faer::c64;

use super::data::{LoopData, PoleRoot};
use crate::numeric::secular::kernels::{find, rescale};

/// Whether each root's disk meets no other (O(M log M) by a sweep over real parts).
pub(super) fn all_isolated(data: &LoopData, all: &[PoleRoot], radii: &[f64]) -> Vec<bool> {
    let values: Vec<c64> = all.iter().map(|r| data.value(r)).collect();
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&a, &b| values[a].re.total_cmp(&values[b].re));
    let reach = radii.iter().copied().fold(0.0, f64::max);
    let mut isolated = vec![true; all.len()];
    for (a, &i) in order.iter().enumerate() {
        for &j in &order[a + 1..] {
            if values[j].re - values[i].re > radii[i] + reach {
                break;
            }
            if (values[i] - values[j]).norm() <= radii[i] + radii[j] {
                isolated[i] = false;
                isolated[j] = false;
            }
        }
    }
    isolated
}

/// Certified radii (`2 · M · |Wᵢ|`, rounding bounded, doubled; merged over clusters of
/// overlapping disks) of the coupled roots `all`, and how many are clustered.
pub(super) fn certify(data: &LoopData, all: &[PoleRoot]) -> (Vec<f64>, usize) {
    use rayon::prelude::*;
    let count = all.len();
    let values: Vec<c64> = all.iter().map(|r| data.value(r)).collect();
    let disk = |i: usize| -> f64 {
        let eps = f64::EPSILON;
        let ri = &all[i];
        // `R` the references (poles, or 0), `πⱼ` the poles:
        // (λᵢ − πⱼ)/(λᵢ − λⱼ) = ((Rᵢ − πⱼ) + δᵢ)/((Rᵢ − Rⱼ) + (δᵢ − δⱼ)).
        let pi = data.reference(ri);
        let (big_f, _, f_error) = data.pole_free(ri);
        let delta = ri.offset;
        let delta_size = delta.re.abs() + delta.im.abs();
        let (mut pre, mut pim, mut exponent) = (1.0f64, 0.0f64, 0i64);
        let mut product_error = 0.0;
        for (j, rj) in all.iter().enumerate() {
            if j == i {
                continue;
            }
            let dp = pi - data.pole(rj.pole);
            let dr = if rj.origin { pi } else { dp };
            let num = dp + delta;
            let den = dr + (delta - rj.offset);
            let q = num / den;
            let (a, b) = (pre * q.re - pim * q.im, pre * q.im + pim * q.re);
            pre = a;
            pim = b;
            let n_floor = num.re.abs().max(num.im.abs());
            let d_floor = den.re.abs().max(den.im.abs());
            let dp_size = dp.re.abs() + dp.im.abs();
            let dr_size = dr.re.abs() + dr.im.abs();
            let offset_size = rj.offset.re.abs() + rj.offset.im.abs();
            let (n_size, d_size) = (dp_size + delta_size, dr_size + delta_size + offset_size);
            product_error += 16.0 + 3.0 * (n_size / n_floor + d_size / d_floor);
            if j % 32 == 0 {
                rescale(&mut pre, &mut pim, &mut exponent);
            }
        }
        rescale(&mut pre, &mut pim, &mut exponent);
        // |Wᵢ| in log₂ so that the kept power of two cannot overflow on its own.
        let log_magnitude = (big_f.norm() + f_error).log2()
            + (pre * pre + pim * pim).sqrt().log2()
            + (1.0 + eps * product_error + 1e-12).log2()
            + exponent as f64;
        let radius = 2.0 * count as f64 * 2.0 * log_magnitude.clamp(-1100.0, 1100.0).exp2();
        if radius.is_nan() {
            f64::INFINITY
        } else {
            radius
        }
    };
    let radii: Vec<f64> = if count >= 256 {
        (0..count).into_par_iter().map(disk).collect()
    } else {
        (0..count).map(disk).collect()
    };
    // Union–find over overlapping disks (sweep in the order of the real parts).
    let mut parent: Vec<usize> = (0..count).collect();
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&a, &b| values[a].re.total_cmp(&values[b].re));
    let reach = radii.iter().copied().fold(0.0, f64::max);
    for (a, &i) in order.iter().enumerate() {
        for &j in &order[a + 1..] {
            if values[j].re - values[i].re > radii[i] + reach {
                break;
            }
            if (values[i] - values[j]).norm() <= radii[i] + radii[j] {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let roots: Vec<usize> = (0..count).map(|i| find(&mut parent, i)).collect();
    let mut diameter = vec![0.0; count];
    let mut members = vec![0usize; count];
    for i in 0..count {
        diameter[roots[i]] += 2.0 * radii[i];
        members[roots[i]] += 1;
    }
    let mut clustered = 0;
    let radii = (0..count)
        .map(|i| {
            if members[roots[i]] > 1 {
                clustered += 1;
                // Any point of a connected union of disks is within the sum of their
                // diameters of every centre.
                diameter[roots[i]]
            } else {
                radii[i]
            }
        })
        .collect();
    (radii, clustered)
}
