//! Plain-data helpers of the inverse iteration: the groups of (nearly) multiple banded
//! eigenvalues, the model's sparse rows and their sign-fixed projections.

/// The groups `(start, end)` of pass 1: contiguous runs of (nearly) multiple banded
/// eigenvalues (consecutive ones within `relative` of each other), one mode alone otherwise.
pub(super) fn banded_groups(lambdas: &[f64], relative: f64) -> Vec<(usize, usize)> {
    let n = lambdas.len();
    let mut groups = Vec::new();
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && lambdas[end] - lambdas[end - 1] <= relative * lambdas[end] {
            end += 1;
        }
        groups.push((start, end));
        start = end;
    }
    groups
}

/// The nonzero entries `(index, value)` of each row, in index order: the model's rows touch
/// a few DOFs near the tip, and a dot over them in index order equals the dense dot exactly
/// (the omitted products are exact zeros).
pub(super) fn sparse_rows(rows: &[&[f64]]) -> Vec<Vec<(usize, f64)>> {
    rows.iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(i, v)| (i, *v))
                .collect()
        })
        .collect()
}

/// The projections `rows[r] · x` with a fixed sign convention for `x`: DOF `n − 2` (the
/// tip deflection of a cantilever; another DOF for other supports, where the convention
/// is only a convention) ≥ 0, or, when it is negligible, the largest-magnitude entry
/// positive. Flipping the sign of a dot is exact, so this equals flipping `x` first.
pub(super) fn signed_projections(rows: &[Vec<(usize, f64)>], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut projections: Vec<f64> = rows
        .iter()
        .map(|row| row.iter().map(|&(i, v)| v * x[i]).sum())
        .collect();
    let (mut squares, mut largest) = (0.0, 0.0f64);
    for &xi in x {
        squares += xi * xi;
        // The last entry of largest magnitude, as `Iterator::max_by`.
        if xi.abs() >= largest.abs() {
            largest = xi;
        }
    }
    let tip = if n >= 2 { x[n - 2] } else { 0.0 };
    let reference = if tip.abs() > 1e-12 * squares.sqrt() {
        tip
    } else if n > 0 {
        largest
    } else {
        1.0
    };
    if reference < 0.0 {
        projections.iter_mut().for_each(|p| *p = -*p);
    }
    projections
}
