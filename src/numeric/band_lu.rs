//! LU factorisation with partial pivoting of a general band matrix (LAPACK DGBTRF / DGBTRS
//! style, unblocked as in DGBTF2).
//!
//! `A` is `n × n` with `kl` sub- and `ku` super-diagonals. Row interchanges let the upper
//! factor `U` grow to `kl + ku` super-diagonals, so the storage holds `kl` extra rows for the
//! fill-in: column-major with leading dimension `ldab = 2 kl + ku + 1` and
//!
//! ```text
//! A(i, j) = ab[j ldab + kv + i − j],   kv = kl + ku,   max(0, j − ku) ≤ i ≤ min(n − 1, j + kl)
//! ```
//!
//! On output `U` occupies rows `0 ..= kv` of the storage (diagonal at row `kv`) and the
//! multipliers of the unit lower factor `L` rows `kv + 1 ..= kv + kl`; `ipiv[j]` is the row
//! interchanged with row `j` at step `j` (the multipliers are not permuted afterwards, the
//! solve applies the interchanges step by step, as DGBTRS does).
//!
//! Cost: `factor` `O(n kl (kl + ku))`, `solve_in_place` `O(n (2 kl + ku))`; storage
//! `n (2 kl + ku + 1)` numbers.

/// Why a band LU failed; its message is the one the errors of the analyses carry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BandLuError {
    /// A matrix entry is NaN or infinite (the dense and entry-wise constructors, which
    /// only the tests use; the model's band is checked before it is factored).
    #[cfg(test)]
    #[error("non-finite matrix entry ({row}, {column}) = {value}")]
    NonFiniteEntry {
        /// Row index.
        row: usize,
        /// Column index.
        column: usize,
        /// The entry.
        value: f64,
    },
    /// The matrix is not square (the dense constructor of the tests).
    #[cfg(test)]
    #[error("matrix is not square ({rows} × {columns})")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
    /// A pivot column is exactly zero: the matrix is singular.
    #[error("exactly zero pivot in column {column}: matrix is singular")]
    ZeroPivot {
        /// The column.
        column: usize,
    },
    /// The factors overflowed.
    #[error("non-finite factor entry (column {column}): overflow")]
    Overflow {
        /// The first column with a non-finite entry.
        column: usize,
    },
    /// A right-hand side of the wrong length.
    #[error("right-hand side has {entries} entries, matrix order is {order}")]
    RightHandSide {
        /// Its length.
        entries: usize,
        /// The matrix order.
        order: usize,
    },
}

/// `value`, the entry `(row, column)`, if it is finite (the entry-wise constructors of the
/// tests).
#[cfg(test)]
fn finite_entry(row: usize, column: usize, value: f64) -> Result<f64, BandLuError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BandLuError::NonFiniteEntry { row, column, value })
    }
}

/// The LU factors of a band matrix, `P A = L U`.
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    ldab: usize,
    ab: Vec<f64>,
    ipiv: Vec<usize>,
}

impl BandLu {
    #[cfg(test)]
    /// Factors the `n × n` band matrix whose entry `(i, j)` (`j − ku ≤ i ≤ j + kl`) is
    /// `entry(i, j)`; entries outside the band are taken as zero and `entry` is not called
    /// for them.
    ///
    /// Errors on non-finite entries, on an exactly zero pivot (the matrix is singular to
    /// working precision in the sense of LAPACK's `INFO > 0`) and on a non-finite factor
    /// (overflow).
    pub fn factor(
        n: usize,
        kl: usize,
        ku: usize,
        mut entry: impl FnMut(usize, usize) -> f64,
    ) -> Result<BandLu, BandLuError> {
        let kv = kl + ku;
        let ldab = 2 * kl + ku + 1;
        let mut ab = vec![0.0; n * ldab];
        for j in 0..n {
            for i in j.saturating_sub(ku)..=(j + kl).min(n.saturating_sub(1)) {
                let v = finite_entry(i, j, entry(i, j))?;
                ab[j * ldab + kv + i - j] = v;
            }
        }
        let mut lu = BandLu {
            n,
            kl,
            ku,
            ldab,
            ab,
            ipiv: vec![0; n],
        };
        lu.factor_in_place()?;
        Ok(lu)
    }

    #[cfg(test)]
    /// Factors another matrix of the same order and band widths into this factorisation's
    /// storage (no allocation); on error the factorisation is left unusable until the next
    /// successful `refactor`.
    pub fn refactor(
        &mut self,
        mut entry: impl FnMut(usize, usize) -> f64,
    ) -> Result<(), BandLuError> {
        let (n, kl, ku, ldab) = (self.n, self.kl, self.ku, self.ldab);
        let kv = kl + ku;
        self.ab.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            for i in j.saturating_sub(ku)..=(j + kl).min(n.saturating_sub(1)) {
                let v = finite_entry(i, j, entry(i, j))?;
                self.ab[j * ldab + kv + i - j] = v;
            }
        }
        self.factor_in_place()
    }

    /// Factors the `n × n` band matrix given column by column in the storage layout of the
    /// module documentation: `fill(j, column)` receives the `2 kl + ku + 1` storage entries
    /// of column `j` (`column[kl + ku + i − j] = A(i, j)`) and must set *all* of them, zero
    /// outside the band and for rows outside `0..n` (the first `kl` entries, reserved for
    /// the fill-in, included).
    ///
    /// Errors as [`BandLu::factor`]; a non-finite entry is reported as a non-finite factor
    /// entry.
    pub fn from_columns(
        n: usize,
        kl: usize,
        ku: usize,
        fill: impl FnMut(usize, &mut [f64]),
    ) -> Result<BandLu, BandLuError> {
        let ldab = 2 * kl + ku + 1;
        let mut lu = BandLu {
            n,
            kl,
            ku,
            ldab,
            ab: vec![0.0; n * ldab],
            ipiv: vec![0; n],
        };
        lu.refactor_columns(fill)?;
        Ok(lu)
    }

    /// [`BandLu::from_columns`] into this factorisation's storage (same order and band
    /// widths, no allocation); on error the factorisation is left unusable until the next
    /// successful refactorisation.
    pub fn refactor_columns(
        &mut self,
        mut fill: impl FnMut(usize, &mut [f64]),
    ) -> Result<(), BandLuError> {
        for (j, column) in self.ab.chunks_exact_mut(self.ldab).enumerate() {
            fill(j, column);
        }
        self.factor_in_place()
    }

    #[cfg(test)]
    /// Factors a dense matrix, reading only its band (`kl` sub-, `ku` super-diagonals).
    pub fn from_dense(
        a: faer::MatRef<'_, f64>,
        kl: usize,
        ku: usize,
    ) -> Result<BandLu, BandLuError> {
        if a.nrows() != a.ncols() {
            return Err(BandLuError::NotSquare {
                rows: a.nrows(),
                columns: a.ncols(),
            });
        }
        BandLu::factor(a.nrows(), kl, ku, |i, j| a[(i, j)])
    }

    #[cfg(test)]
    /// Order `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    fn factor_in_place(&mut self) -> Result<(), BandLuError> {
        let (n, kl, ku, ldab) = (self.n, self.kl, self.ku, self.ldab);
        // kl = ku = 3 (beams, two DOFs per node) with compile-time widths: the loops over
        // the band unroll. The arithmetic is the same in both branches.
        if kl == 3 && ku == 3 {
            factor_fixed::<3, 3>(n, &mut self.ab, &mut self.ipiv)?;
        } else {
            // Last column touched by the row interchanges so far (LAPACK's JU).
            let mut ju = 0usize;
            for j in 0..n {
                let km = kl.min(n - 1 - j);
                self.ipiv[j] = eliminate(&mut self.ab, ldab, kl + ku, ku, n, j, km, &mut ju)?;
            }
        }
        // Non-short-circuiting fold: vectorises, one pass.
        if self.ab.iter().fold(false, |bad, v| bad | !v.is_finite()) {
            let bad = self.ab.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(BandLuError::Overflow { column: bad / ldab });
        }
        Ok(())
    }

    /// Solves `A x = b` in place (`b` ← `x`). Errors if `b` has the wrong length.
    pub fn solve_in_place(&self, b: &mut [f64]) -> Result<(), BandLuError> {
        let n = self.n;
        if b.len() != n {
            return Err(BandLuError::RightHandSide {
                entries: b.len(),
                order: n,
            });
        }
        if n == 0 {
            return Ok(());
        }
        if self.kl == 3 && self.ku == 3 {
            solve_3_3(n, &self.ab, &self.ipiv, b);
        } else {
            solve_generic(n, self.kl, self.ku, &self.ab, &self.ipiv, b);
        }
        Ok(())
    }
}

/// Step `j` of the factorisation (DGBTF2): pivot search in column `j` (rows `j ..= j + km`),
/// interchange of rows `j` and the pivot row in columns `j ..= ju`, scaling of the
/// multipliers and rank-one update of columns `j + 1 ..= ju`. Returns the pivot row.
/// Inlined so that a constant `km` (and `ldab`, `kv`, `ku`) unrolls the loops.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn eliminate(
    ab: &mut [f64],
    ldab: usize,
    kv: usize,
    ku: usize,
    n: usize,
    j: usize,
    km: usize,
    ju: &mut usize,
) -> Result<usize, BandLuError> {
    let base = j * ldab + kv;
    // Pivot: largest |A(j + p, j)|, p = 0..=km.
    let column = &ab[base..=base + km];
    let mut jp = 0;
    let mut best = column[0].abs();
    for (p, v) in column.iter().enumerate().skip(1) {
        if v.abs() > best {
            best = v.abs();
            jp = p;
        }
    }
    let pivot = column[jp];
    if pivot == 0.0 {
        return Err(BandLuError::ZeroPivot { column: j });
    }
    *ju = (*ju).max((j + ku + jp).min(n - 1));
    let ju = *ju;
    if jp != 0 {
        for c in j..=ju {
            let top = c * ldab + kv + j - c;
            ab.swap(top, top + jp);
        }
    }
    if km > 0 {
        let inv = 1.0 / pivot;
        // Rank-one update of columns j+1..=ju, rows j+1..=j+km (contiguous in each
        // column); column j (the multipliers) lies before them in the storage.
        let (left, right) = ab.split_at_mut((j + 1) * ldab);
        let multipliers = &mut left[base + 1..=base + km];
        multipliers.iter_mut().for_each(|l| *l *= inv);
        let multipliers = &*multipliers;
        for c in j + 1..=ju {
            let top = (c - j - 1) * ldab + kv + j - c;
            let u = right[top];
            if u != 0.0 {
                let column = &mut right[top + 1..=top + km];
                for (a, l) in column.iter_mut().zip(multipliers) {
                    *a -= l * u;
                }
            }
        }
    }
    Ok(j + jp)
}

/// The factorisation with compile-time band widths (full-width steps in the interior).
fn factor_fixed<const KL: usize, const KU: usize>(
    n: usize,
    ab: &mut [f64],
    ipiv: &mut [usize],
) -> Result<(), BandLuError> {
    let (kv, ldab) = (KL + KU, 2 * KL + KU + 1);
    let mut ju = 0usize;
    for (j, pivot_row) in ipiv.iter_mut().enumerate() {
        *pivot_row = if j + KL < n {
            eliminate(ab, ldab, kv, KU, n, j, KL, &mut ju)?
        } else {
            eliminate(ab, ldab, kv, KU, n, j, n - 1 - j, &mut ju)?
        };
    }
    Ok(())
}

/// Forward step `j` of the solve: interchange, then `b[j + p] −= L(j + p, j) b[j]`,
/// `p = 1..=km`.
#[inline(always)]
fn forward(ab: &[f64], ldab: usize, kv: usize, ipiv: &[usize], b: &mut [f64], j: usize, km: usize) {
    let l = ipiv[j];
    if l != j {
        b.swap(l, j);
    }
    let bj = b[j];
    if bj != 0.0 {
        let base = j * ldab + kv;
        let (targets, multipliers) = (&mut b[j + 1..=j + km], &ab[base + 1..=base + km]);
        for (t, m) in targets.iter_mut().zip(multipliers) {
            *t -= m * bj;
        }
    }
}

/// Backward step `j` of the solve: `x_j = b_j / U(j, j)`, then `b[i] −= U(i, j) x_j` for the
/// `width` rows above `j`.
#[inline(always)]
fn backward(ab: &[f64], ldab: usize, kv: usize, b: &mut [f64], j: usize, width: usize) {
    let column = &ab[j * ldab..j * ldab + kv + 1];
    let xj = b[j] / column[kv];
    b[j] = xj;
    if xj != 0.0 {
        let (targets, above) = (&mut b[j - width..j], &column[kv - width..kv]);
        for (t, a) in targets.iter_mut().zip(above) {
            *t -= a * xj;
        }
    }
}

fn solve_generic(n: usize, kl: usize, ku: usize, ab: &[f64], ipiv: &[usize], b: &mut [f64]) {
    let (kv, ldab) = (kl + ku, 2 * kl + ku + 1);
    // L y = P b, interchanges applied step by step.
    for j in 0..n - 1 {
        forward(ab, ldab, kv, ipiv, b, j, kl.min(n - 1 - j));
    }
    // U x = y, U with kl + ku super-diagonals.
    for j in (0..n).rev() {
        backward(ab, ldab, kv, b, j, kv.min(j));
    }
}

/// The solve for kl = ku = 3 with the active entries of `b` held in local variables
/// (registers) in the interior: the critical path per row loses a store and a load. The
/// zero tests of the generic solve are dropped (a zero times a finite factor changes
/// nothing). (Multiplying by precomputed reciprocals of the diagonal of `U` instead of
/// dividing was faster still, but its extra rounding per row was measurable: the
/// completeness identity of `tests/modal_projections_against_dense.rs` at 50
/// Euler–Bernoulli elements went from 1.8e-12 to 1.8e-11.)
fn solve_3_3(n: usize, ab: &[f64], ipiv: &[usize], b: &mut [f64]) {
    const KL: usize = 3;
    const KV: usize = 6;
    const LDAB: usize = 10;
    // L y = P b: window w[p] = b[j + p], p = 0..=3.
    let mut j0 = 0;
    if n > KL + 1 {
        let mut w = [b[0], b[1], b[2], b[3]];
        for j in 0..n - KL - 1 {
            match ipiv[j] - j {
                1 => w.swap(0, 1),
                2 => w.swap(0, 2),
                3 => w.swap(0, 3),
                _ => {}
            }
            let bj = w[0];
            b[j] = bj;
            let m: &[f64; 3] = ab[j * LDAB + KV + 1..j * LDAB + KV + 1 + KL]
                .try_into()
                .expect("3 multipliers");
            w = [
                w[1] - m[0] * bj,
                w[2] - m[1] * bj,
                w[3] - m[2] * bj,
                b[j + KL + 1],
            ];
        }
        j0 = n - KL - 1;
        b[j0..].copy_from_slice(&w);
    }
    for j in j0..n - 1 {
        forward(ab, LDAB, KV, ipiv, b, j, KL.min(n - 1 - j));
    }
    // U x = y: window v[d] = b[j − d], d = 0..=6.
    let mut j1 = n;
    if n > KV + 1 {
        let mut v = [
            b[n - 1],
            b[n - 2],
            b[n - 3],
            b[n - 4],
            b[n - 5],
            b[n - 6],
            b[n - 7],
        ];
        for j in (KV + 1..n).rev() {
            let u: &[f64; 7] = ab[j * LDAB..j * LDAB + KV + 1]
                .try_into()
                .expect("7 entries");
            let xj = v[0] / u[KV];
            b[j] = xj;
            v = [
                v[1] - u[5] * xj,
                v[2] - u[4] * xj,
                v[3] - u[3] * xj,
                v[4] - u[2] * xj,
                v[5] - u[1] * xj,
                v[6] - u[0] * xj,
                b[j - KV - 1],
            ];
        }
        j1 = KV + 1;
        for (d, value) in v.iter().enumerate() {
            b[KV - d] = *value;
        }
    }
    for j in (0..j1).rev() {
        let column = &ab[j * LDAB..j * LDAB + KV + 1];
        let xj = b[j] / column[KV];
        b[j] = xj;
        let width = KV.min(j);
        for (t, a) in b[j - width..j].iter_mut().zip(&column[KV - width..KV]) {
            *t -= a * xj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;
    use faer::Mat;

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn random_band(n: usize, kl: usize, ku: usize, rng: &mut Rng) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            if i <= j + kl && j <= i + ku {
                rng.next()
            } else {
                0.0
            }
        })
    }

    fn dense_solve(a: &Mat<f64>, b: &[f64]) -> Vec<f64> {
        let rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
        let x = a.partial_piv_lu().solve(&rhs);
        (0..b.len()).map(|i| x[(i, 0)]).collect()
    }

    fn norm_inf(x: &[f64]) -> f64 {
        x.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Backward error ‖A x − b‖∞ / (‖A‖∞ ‖x‖∞ + ‖b‖∞).
    fn backward_error(a: &Mat<f64>, x: &[f64], b: &[f64]) -> f64 {
        let n = b.len();
        let mut r = 0.0f64;
        let mut anorm = 0.0f64;
        for i in 0..n {
            let mut s = -b[i];
            let mut row = 0.0;
            for j in 0..n {
                s += a[(i, j)] * x[j];
                row += a[(i, j)].abs();
            }
            r = r.max(s.abs());
            anorm = anorm.max(row);
        }
        r / (anorm * norm_inf(x) + norm_inf(b))
    }

    fn check(a: &Mat<f64>, kl: usize, ku: usize, rng: &mut Rng, forward_tol: f64) {
        let n = a.nrows();
        let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let lu = BandLu::from_dense(a.as_ref(), kl, ku).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        let be = backward_error(a, &x, &b);
        assert!(be < 1e-14, "n {n} kl {kl} ku {ku}: backward error {be:.2e}");
        let want = dense_solve(a, &b);
        let diff: Vec<f64> = x.iter().zip(&want).map(|(p, q)| p - q).collect();
        let rel = norm_inf(&diff) / norm_inf(&want);
        assert!(
            rel < forward_tol,
            "n {n} kl {kl} ku {ku}: differs from dense solve by {rel:.2e}"
        );
    }

    #[test]
    fn random_general_band_matrices_match_dense_solve() {
        let mut rng = Rng(1);
        for &(n, kl, ku) in &[
            (1, 0, 0),
            (2, 1, 1),
            (5, 0, 2),
            (5, 2, 0),
            (7, 3, 3),
            (30, 3, 3),
            (30, 1, 4),
            (30, 4, 1),
            (60, 6, 6),
            (10, 12, 12),
            (200, 3, 3),
        ] {
            for _ in 0..5 {
                let a = random_band(n, kl, ku, &mut rng);
                check(&a, kl, ku, &mut rng, 1e-9);
            }
        }
    }

    #[test]
    fn symmetric_indefinite_shifted_pencils() {
        // K − σ M with σ inside the spectrum: symmetric indefinite, pivoting required.
        let mut rng = Rng(2);
        let n = 80;
        let b = 3;
        let spd = |rng: &mut Rng| {
            let g = random_band(n, b, 0, rng);
            // G Gᵀ has half-bandwidth b; add the identity for definiteness.
            Mat::from_fn(n, n, |i, j| {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in 0..n {
                    s += g[(i, k)] * g[(j, k)];
                }
                s
            })
        };
        let (k, m) = (spd(&mut rng), spd(&mut rng));
        for &sigma in &[0.5, 1.0, 2.0, 5.0] {
            let a = Mat::from_fn(n, n, |i, j| k[(i, j)] - sigma * m[(i, j)]);
            check(&a, b, b, &mut rng, 1e-8);
        }
    }

    #[test]
    fn refactor_reuses_the_storage() {
        let mut rng = Rng(5);
        let a = random_band(25, 3, 2, &mut rng);
        let c = random_band(25, 3, 2, &mut rng);
        let mut lu = BandLu::from_dense(a.as_ref(), 3, 2).unwrap();
        lu.refactor(|i, j| c[(i, j)]).unwrap();
        let b: Vec<f64> = (0..25).map(|_| rng.next()).collect();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        assert!(backward_error(&c, &x, &b) < 1e-14);
        assert!(lu.refactor(|_, _| f64::NAN).is_err());
        assert_eq!(lu.dim(), 25);
    }

    #[test]
    fn zero_leading_entries_need_pivoting() {
        // A(0, 0) = 0: no factorisation without interchanges.
        let mut rng = Rng(3);
        let n = 20;
        let mut a = random_band(n, 2, 2, &mut rng);
        a[(0, 0)] = 0.0;
        a[(5, 5)] = 0.0;
        check(&a, 2, 2, &mut rng, 1e-9);
    }

    #[test]
    fn nearly_singular_matrices_are_backward_stable() {
        // A = B − λ I with λ an eigenvalue of the symmetric tridiagonal B = tridiag(1, 0, 1)
        // (λ_k = 2 cos(kπ/(n+1))), rounded: nearly singular. The solve must stay backward
        // stable and its solution be dominated by the null vector sin(ijπ/(n+1)).
        let n = 50;
        let k = 7;
        let theta = k as f64 * std::f64::consts::PI / (n as f64 + 1.0);
        let lambda = 2.0 * theta.cos();
        let a = Mat::from_fn(n, n, |i, j| {
            if i == j {
                -lambda
            } else if i.abs_diff(j) == 1 {
                1.0
            } else {
                0.0
            }
        });
        let lu = BandLu::from_dense(a.as_ref(), 1, 1).unwrap();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * i as f64).collect();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        assert!(backward_error(&a, &x, &b) < 1e-15);
        let v: Vec<f64> = (0..n).map(|i| ((i + 1) as f64 * theta).sin()).collect();
        let (xn, vn) = (
            x.iter().map(|t| t * t).sum::<f64>().sqrt(),
            v.iter().map(|t| t * t).sum::<f64>().sqrt(),
        );
        let cos = x.iter().zip(&v).map(|(p, q)| p * q).sum::<f64>() / (xn * vn);
        assert!(
            1.0 - cos.abs() < 1e-12,
            "not the null vector: 1 − |cos| = {:.1e}",
            1.0 - cos.abs()
        );
        assert!(xn > 1e10, "solution norm {xn:.1e} not amplified");

        // Ill-conditioned random band matrix: one row nearly a copy of another.
        let mut rng = Rng(4);
        let mut a = random_band(40, 3, 3, &mut rng);
        for j in 0..40 {
            let v = a[(20, j)];
            a[(21, j)] = if (18..=24).contains(&j) {
                v * (1.0 + 1e-10 * rng.next())
            } else {
                0.0
            };
        }
        // Keep the band: row 21 may only use columns 18..=24.
        let b: Vec<f64> = (0..40).map(|_| rng.next()).collect();
        let lu = BandLu::from_dense(a.as_ref(), 3, 3).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x).unwrap();
        assert!(backward_error(&a, &x, &b) < 1e-14);
    }

    #[test]
    fn errors_instead_of_panics() {
        // exactly singular: a zero column
        let mut a = Mat::<f64>::identity(6, 6);
        a[(3, 3)] = 0.0;
        let err = BandLu::from_dense(a.as_ref(), 1, 1).unwrap_err();
        assert_eq!(err, BandLuError::ZeroPivot { column: 3 });
        assert!(err.to_string().contains("zero pivot"), "{err}");
        // exactly singular after elimination: two equal rows
        let a = Mat::from_fn(4, 4, |i, j| match (i, j) {
            (0, 0) | (0, 1) | (1, 0) | (1, 1) => 1.0,
            (2, 2) | (3, 3) => 1.0,
            _ => 0.0,
        });
        assert!(BandLu::from_dense(a.as_ref(), 1, 1).is_err());
        // non-finite input
        let mut a = Mat::<f64>::identity(5, 5);
        a[(2, 1)] = f64::NAN;
        assert!(matches!(
            BandLu::from_dense(a.as_ref(), 1, 1).unwrap_err(),
            BandLuError::NonFiniteEntry {
                row: 2,
                column: 1,
                ..
            }
        ));
        let mut a = Mat::<f64>::identity(5, 5);
        a[(1, 2)] = f64::INFINITY;
        assert!(BandLu::from_dense(a.as_ref(), 1, 1).is_err());
        // overflow in the factor
        let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (1, 0) => -1.0,
            _ => 1.5e308,
        });
        assert!(matches!(
            BandLu::from_dense(a.as_ref(), 1, 1).unwrap_err(),
            BandLuError::Overflow { .. }
        ));
        // wrong right-hand side length, non-square input
        let lu = BandLu::from_dense(Mat::<f64>::identity(3, 3).as_ref(), 0, 0).unwrap();
        assert_eq!(
            lu.solve_in_place(&mut [1.0, 2.0]).unwrap_err(),
            BandLuError::RightHandSide {
                entries: 2,
                order: 3
            }
        );
        assert_eq!(
            BandLu::from_dense(Mat::<f64>::zeros(3, 2).as_ref(), 1, 1).unwrap_err(),
            BandLuError::NotSquare {
                rows: 3,
                columns: 2
            }
        );
        // empty matrix
        let lu = BandLu::factor(0, 2, 2, |_, _| 1.0).unwrap();
        lu.solve_in_place(&mut []).unwrap();
    }
}
