//! Eigenvalues of banded symmetric-definite pencils `K x = λ M x` in O(n² b) time.
//!
//! The dense route (`dense.rs`: Cholesky, `L⁻¹ M L⁻ᵀ`, dense symmetric EVD) costs O(n³)
//! and ignores that FE matrices are banded. Here `K` and `M` are symmetric positive definite
//! with half-bandwidth `b` (`K(i, j) = M(i, j) = 0` for `|i − j| > b`; typically `b = 3`
//! for beams with two DOFs per node) and all eigenvalues are computed with band storage
//! only:
//!
//! ```text
//! 1. split Cholesky K = Sᵀ S, then C = Xᵀ M X with X = S⁻¹ Q, Q orthogonal,
//!    C symmetric with half-bandwidth b                       (Crawford / Kaufman, DSBGST)
//! 2. C = Zᵀ T Z, Z orthogonal, T tridiagonal                 (Schwarz, DSBTRD)
//! 3. μ = eig(T) by root-free implicit QL/QR        (Pal–Walker–Kahan, DSTERF)
//! 4. λ = 1 / μ, sorted ascending
//! ```
//!
//! # Why the Cholesky factor of K
//!
//! `M x = μ K x` with `μ = 1/λ` is reduced, not `K x = λ M x`: a backward-stable
//! reduction gives every eigenvalue of `C` with an absolute error `≈ ε ‖C‖ = ε μ_max`, so the
//! *largest* `μ`, i.e. the lowest `λ` (the physically relevant modes), keep their relative
//! accuracy however large `λ_max / λ_min` is (FE stiffness spectra span 10¹⁰ and more).
//! The highest `λ` lose relative accuracy instead (`≈ ε λ / λ_min`), exactly as in the
//! dense route. For assembled FE stiffness matrices the Cholesky factorisation itself
//! limits the lowest eigenvalue to a relative error of order `ε n_el⁴` (rounding in
//! `K = Sᵀ S` does not respect the cancellation in the bending energy of smooth modes);
//! the dense route shares this limit (see the tests).
//!
//! # Step 1: Crawford's algorithm (with DSBGST's refinements)
//!
//! `K = Sᵀ S` is a *split* Cholesky factorisation (LAPACK DPBSTF) with split point
//! `m = ⌊n/2⌋`: rows `i ≥ m` of `S` are lower triangular (computed bottom-up, a reverse or
//! "UL" Cholesky of `K[m.., m..]`), rows `i < m` are upper triangular (a forward Cholesky
//! of the Schur complement) and never reach a column `≥ m`. Each row defines an
//! elementary factor
//!
//! ```text
//! Rᵢ = I + eᵢ (sᵢ − eᵢ)ᵀ          (the identity with row i replaced by row i of S)
//! S  = R_{m−1} ⋯ R₀ · R_m ⋯ R_{n−1},   S⁻¹ = R_{n−1}⁻¹ ⋯ R_m⁻¹ · R₀⁻¹ ⋯ R_{m−1}⁻¹
//! Rᵢ⁻¹ = I + eᵢ (tᵢ − eᵢ)ᵀ,  tᵢᵢ = 1/sᵢᵢ,  tᵢⱼ = −sᵢⱼ/sᵢᵢ
//! ```
//!
//! and `C = S⁻ᵀ M S⁻¹` is built by the congruences `A ← Rᵢ⁻ᵀ A Rᵢ⁻¹`, first for
//! `i = n−1, …, m` (phase 1), then for `i = 0, …, m−1` (phase 2). For a lower row `i` with
//! off-diagonal support `J = {i−b, …, i−1}` one congruence is
//!
//! ```text
//! âᵢᵢ = A(i, i) / sᵢᵢ²,   âₗ = A(l, i) / sᵢᵢ  (l ≠ i),   hₖ = âₖ − sᵢₖ âᵢᵢ / 2
//! A(i, i) ← âᵢᵢ,   A(l, i) ← âₗ  (l > i),   A(i, k) ← âₖ − sᵢₖ âᵢᵢ  (k ∈ J)
//! A(l, k) ← A(l, k) − sᵢₖ âₗ                        (l = i+1 … i+b, k ∈ J)
//! A(l, k) ← A(l, k) − sᵢₗ hₖ − sᵢₖ hₗ                (k ≤ l, both in J)
//! ```
//!
//! The third line fills a triangular bulge below the band, rows `i+1 … i+b`; outside the
//! band it is the rank-one matrix `−â sᵢᵀ`. It is removed with `2b − 1` Givens similarity
//! rotations in planes `(p, p+1)`, `p ≥ i` (Kaufman 1984; DSBGST): a first set of `b − 1`
//! rotations moves `â_l` (column `i`) up into row `i + 1`, which cancels the rank-one part of
//! rows `i+2 … i+b` and leaves one element per row on the first diagonal outside the band;
//! a second set of `b` rotations annihilates those top-down. Every rotation leaves one
//! fill-in `b + 1` below the diagonal, `b` rows further down, which is chased off the end
//! of the matrix by further rotations. The rotations act on indices `≥ i` only, so they
//! commute with the factors `Rⱼ⁻¹` still to be applied (whose supports lie in `j − b … j`
//! with `j < i`): at the end `X = S⁻¹ Q`, `Xᵀ K X = I` and `C = Xᵀ M X` has
//! half-bandwidth `b` (Crawford 1973). Phase 2 is the mirror image (upper rows, bulges
//! chased to the top); it is run as phase 1 on the reversed matrix `J A J`, where an upper
//! row of `S` becomes a lower row. The split halves the chasing distance (`n/2` instead
//! of `n`), which is the reason for DPBSTF's factorisation.
//!
//! # Step 2: band to tridiagonal (Schwarz 1968)
//!
//! Column by column, the entries `C(j + d, j)`, `d = b, …, 2`, are annihilated by Givens
//! similarities in the plane `(j + d − 1, j + d)`; each fill-in `(p + 1 + b, p)` is chased
//! down by `b` rows per rotation, as in LAPACK DSBTRD.
//!
//! # Cost
//!
//! Storage is `n (2b + 1)` numbers (the lower band plus `b` diagonals for the bulge). Step 1
//! needs `≈ (2b − 1) n² / (4b)` rotations, step 2 `≈ (b − 1) n² / (2b)`, each `O(b)`
//! flops, and the tridiagonal QR is `O(n²)`: `O(n² b)` in all. Step 3 was faer's implicit
//! QR (a `hypot` and two divisions per rotation, 0.11 s of 0.17–0.20 s at n = 2000, b = 3);
//! for eigenvalues only, the root-free variant of Pal, Walker and Kahan (LAPACK DSTERF,
//! translated here: faer has no eigenvalues-only variant) needs no square root per
//! rotation (see the `timing` test; the dense route takes 1–2 s).
//!
//! # References
//!
//! - C. R. Crawford, "Reduction of a band-symmetric generalized eigenvalue problem",
//!   Comm. ACM 16 (1973) 41–44.
//! - L. Kaufman, "Banded eigenvalue solvers on vector machines", ACM TOMS 10 (1984) 73–86.
//! - LAPACK DPBSTF (split Cholesky), DSBGST (reduction to standard form), DSBTRD (band
//!   tridiagonalisation), DSTERF (root-free tridiagonal QR).
//! - B. N. Parlett, "The Symmetric Eigenvalue Problem", SIAM 1998, § 8.15 (the root-free
//!   QL algorithm of Pal, Walker and Kahan).
//! - H. R. Schwarz, "Tridiagonalization of a symmetric band matrix", Numer. Math. 12
//!   (1968) 231–241.

use faer::MatRef;

/// Generalized eigenvalues λ (ascending) of K x = λ M x for symmetric positive-definite
/// banded K and M of half-bandwidth `bandwidth` (entries outside the band are ignored).
/// Errors ([`BandEigenError`]) if K is not positive definite or the tridiagonal QR
/// fails.
///
/// Only the lower triangle of the band (`j ≤ i ≤ j + bandwidth`) of each matrix is read; a
/// `bandwidth ≥ n − 1` treats the matrices as dense. Mismatched shapes and non-finite
/// entries are errors too. The lowest eigenvalues keep their relative accuracy (up to the
/// rounding of the Cholesky factorisation of K, as in the dense route), the highest ones
/// are accurate to `≈ ε λ / λ_min` relative (see the module documentation). M must be
/// positive definite; eigenvalues belonging to a singular M come out huge or infinite.
pub fn banded_generalized_eigenvalues(
    stiffness: MatRef<'_, f64>,
    mass: MatRef<'_, f64>,
    bandwidth: usize,
) -> Result<Vec<f64>, BandEigenError> {
    let n = check_shapes(stiffness, mass)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    let b = bandwidth.min(n - 1);
    let mut c = reduce_to_standard(stiffness, mass, b, &mut NoTracking)?;
    tridiagonalize(&mut c, &mut NoTracking);
    let (diag, sub) = c.tridiagonal();
    let mu = tridiagonal_eigenvalues(&diag, &sub)?;
    let mut lambda: Vec<f64> = mu.iter().map(|&m| 1.0 / m).collect();
    lambda.sort_by(f64::total_cmp);
    Ok(lambda)
}

fn check_shapes(
    stiffness: MatRef<'_, f64>,
    mass: MatRef<'_, f64>,
) -> Result<usize, BandEigenError> {
    let n = stiffness.nrows();
    if stiffness.ncols() != n {
        return Err(BandEigenError::Shape {
            stiffness: (n, stiffness.ncols()),
            mass: (mass.nrows(), mass.ncols()),
        });
    }
    if mass.nrows() != n || mass.ncols() != n {
        return Err(BandEigenError::Shape {
            stiffness: (n, n),
            mass: (mass.nrows(), mass.ncols()),
        });
    }
    Ok(n)
}

/// Symmetric matrix in lower band storage with room for one bulge:
/// `data[j ld + d] = A(j + d, j)` for `d < ld = 2b + 1` (entries with `j + d ≥ n` unused).
pub(crate) struct BulgeBand {
    n: usize,
    b: usize,
    ld: usize,
    data: Vec<f64>,
}

impl BulgeBand {
    fn zeros(n: usize, b: usize) -> Self {
        let ld = 2 * b + 1;
        Self {
            n,
            b,
            ld,
            data: vec![0.0; n * ld],
        }
    }

    /// `A(i, j)`; zero outside the stored band.
    #[cfg(test)]
    pub(crate) fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j < self.ld {
            self.data[j * self.ld + (i - j)]
        } else {
            0.0
        }
    }

    /// `A ← J A J`: reverses the index order, i.e. every stored diagonal.
    fn flip(&mut self) {
        let (n, ld) = (self.n, self.ld);
        for d in 0..ld.min(n) {
            let len = n - d;
            for j in 0..len / 2 {
                self.data.swap(j * ld + d, (len - 1 - j) * ld + d);
            }
        }
    }

    /// Diagonal and subdiagonal.
    fn tridiagonal(&self) -> (Vec<f64>, Vec<f64>) {
        let diag = (0..self.n).map(|j| self.data[j * self.ld]).collect();
        let sub = (0..self.n.saturating_sub(1))
            .map(|j| {
                if self.ld > 1 {
                    self.data[j * self.ld + 1]
                } else {
                    0.0
                }
            })
            .collect();
        (diag, sub)
    }
}

/// Observer of the transformations (the tests use it to accumulate `X`).
pub(crate) trait Tracker {
    /// `X ← X Rᵢ⁻¹`, with `srow[d] = S(i, i − d)`.
    fn congruence(&mut self, _i: usize, _srow: &[f64]) {}
    /// `X ← X Gᵀ` for the rotation `G = [c s; −s c]` in the plane `(p, p + 1)`.
    fn rotation(&mut self, _p: usize, _c: f64, _s: f64) {}
    /// `X ← X J` (index reversal `i ↦ n − 1 − i`).
    fn flip(&mut self) {}
}

/// The production tracker: does nothing.
pub(crate) struct NoTracking;

impl Tracker for NoTracking {}

/// Split banded Cholesky `K = Sᵀ S` (LAPACK DPBSTF) with split point `m`.
///
/// Rows `i ≥ m` of `S` are lower triangular (`S(i, i − d)`, bottom-up: a reverse Cholesky
/// of `K[m.., m..]`), rows `i < m` upper triangular (`S(i, i + d)`, top-down: a Cholesky of
/// the Schur complement, never reaching a column `≥ m`). Returns `s[i (b + 1) + d]` =
/// `S(i, i − d)` for `i ≥ m` and `S(i, i + d)` for `i < m`.
fn split_cholesky(k: MatRef<'_, f64>, b: usize, m: usize) -> Result<Vec<f64>, BandEigenError> {
    let n = k.nrows();
    let w = b + 1;
    let mut s = vec![0.0; n * w];
    let check = |i: usize, pivot: f64| {
        if pivot.is_finite() && pivot > 0.0 {
            Ok(pivot.sqrt())
        } else {
            Err(BandEigenError::NotPositiveDefinite { index: i, pivot })
        }
    };
    // lower rows, bottom-up; S(r, i) for r ≥ m sits at s[r w + (r − i)]
    for i in (m..n).rev() {
        let mut pivot = k[(i, i)];
        for r in i + 1..=(i + b).min(n - 1) {
            let v = s[r * w + (r - i)];
            pivot -= v * v;
        }
        let sii = check(i, pivot)?;
        s[i * w] = sii;
        for d in 1..=b.min(i) {
            let j = i - d;
            let mut v = k[(i, j)];
            for r in i + 1..=(j + b).min(n - 1) {
                v -= s[r * w + (r - i)] * s[r * w + (r - j)];
            }
            s[i * w + d] = v / sii;
        }
    }
    // Schur complement K(i, j) − Σ_{r ≥ m} S(r, i) S(r, j) for i ≤ j < m
    let schur = |s: &[f64], i: usize, j: usize| {
        let mut v = k[(j, i)];
        for r in m..=(i + b).min(n - 1) {
            v -= s[r * w + (r - i)] * s[r * w + (r - j)];
        }
        v
    };
    // upper rows, top-down; S(r, i) for r < m sits at s[r w + (i − r)]
    for i in 0..m {
        let mut pivot = schur(&s, i, i);
        for r in i.saturating_sub(b)..i {
            let v = s[r * w + (i - r)];
            pivot -= v * v;
        }
        let sii = check(i, pivot)?;
        s[i * w] = sii;
        for d in 1..=b.min(m - 1 - i) {
            let j = i + d;
            let mut v = schur(&s, i, j);
            for r in j.saturating_sub(b)..i {
                v -= s[r * w + (i - r)] * s[r * w + (j - r)];
            }
            s[i * w + d] = v / sii;
        }
    }
    Ok(s)
}

/// `(c, s, r)` with `[c s; −s c] [x; y] = [r; 0]`, `r > 0`, for `y ≠ 0`.
#[inline]
fn givens(x: f64, y: f64) -> (f64, f64, f64) {
    let ss = x * x + y * y;
    // `hypot` only where the squares under- or overflow: it is slow
    let r = if ss.is_normal() {
        ss.sqrt()
    } else {
        x.hypot(y)
    };
    let inv = 1.0 / r;
    (x * inv, y * inv, r)
}

/// Similarity `A ← G A Gᵀ` by the rotation `G` in the plane `(p, p + 1)` that annihilates
/// `A(p + 1, c)` against `A(p, c)` (`c < p`). Rows `p, p + 1` are rotated from column
/// `lo ≤ c` on, columns `p, p + 1` down to row `p + 1 + b`, which receives the fill-in
/// `A(p + 1 + b, p)`. Returns `false` (and does nothing) if `A(p + 1, c)` is already zero.
#[inline]
fn rotate<T: Tracker>(
    band: &mut BulgeBand,
    p: usize,
    c: usize,
    lo: usize,
    tracker: &mut T,
) -> bool {
    let (n, b, ld) = (band.n, band.b, band.ld);
    let a = &mut band.data;
    let q = p + 1;
    let y = a[c * ld + (q - c)];
    if y == 0.0 {
        return false;
    }
    let x = a[c * ld + (p - c)];
    let (cs, sn, r) = givens(x, y);
    a[c * ld + (p - c)] = r;
    a[c * ld + (q - c)] = 0.0;
    // rows p, q left of the diagonal block: A(p, k), A(q, k) are adjacent in column k
    for k in (lo..c).chain(c + 1..p) {
        let ip = k * ld + (p - k);
        let (u, v) = (a[ip], a[ip + 1]);
        a[ip] = cs * u + sn * v;
        a[ip + 1] = cs * v - sn * u;
    }
    // the 2 × 2 diagonal block
    let (app, apq, aqq) = (a[p * ld], a[p * ld + 1], a[q * ld]);
    let (cc, ss, cs2) = (cs * cs, sn * sn, 2.0 * cs * sn * apq);
    a[p * ld] = cc * app + cs2 + ss * aqq;
    a[q * ld] = ss * app - cs2 + cc * aqq;
    a[p * ld + 1] = cs * sn * (aqq - app) + (cc - ss) * apq;
    // columns p, q below the diagonal block
    for l in q + 1..=(q + b).min(n - 1) {
        let ip = p * ld + (l - p);
        let iq = q * ld + (l - q);
        let (u, v) = (a[ip], a[iq]);
        a[ip] = cs * u + sn * v;
        a[iq] = cs * v - sn * u;
    }
    tracker.rotation(p, cs, sn);
    true
}

/// Chases the fill-in `A(p + 1 + b, p)` left by a rotation in the plane `(p, p + 1)` off the
/// bottom of the matrix, `b` rows per rotation. Rows below `p + 1` must be banded.
#[inline]
fn chase<T: Tracker>(band: &mut BulgeBand, mut p: usize, tracker: &mut T) {
    let (n, b) = (band.n, band.b);
    while p + 1 + b < n {
        let c = p;
        p += b;
        if !rotate(band, p, c, c, tracker) {
            return;
        }
    }
}

/// One Crawford step: `A ← Q̂ᵀ Rᵢ⁻ᵀ A Rᵢ⁻¹ Q̂` for the elementary factor `Rᵢ` with row `i`
/// `srow[d] = S(i, i − d)` (`d ≤ bt = srow.len() − 1 ≤ b`) and rotations `Q̂` on indices
/// `≥ i` that restore the half-bandwidth `b`; `h` is scratch of length `≥ bt`.
fn crawford_step<T: Tracker>(
    band: &mut BulgeBand,
    i: usize,
    srow: &[f64],
    h: &mut [f64],
    tracker: &mut T,
) {
    tracker.congruence(i, srow);
    let (n, b, ld) = (band.n, band.b, band.ld);
    let sii = srow[0];
    let bt = srow.len() - 1;
    let first = i - bt;
    let last = (i + b).min(n - 1);
    {
        let a = &mut band.data;
        // A(i, i) ← A(i, i) / sᵢᵢ², column i below the diagonal ← â = column i / sᵢᵢ
        let aii = a[i * ld] / (sii * sii);
        a[i * ld] = aii;
        for l in i + 1..=last {
            a[i * ld + (l - i)] /= sii;
        }
        // A(l, k) −= sᵢₖ â_l below row i: the bulge
        for k in first..i {
            let sik = srow[i - k];
            for l in i + 1..=last {
                a[k * ld + (l - k)] -= sik * a[i * ld + (l - i)];
            }
        }
        // row i: A(i, k) ← âₖ − sᵢₖ âᵢᵢ; block J × J: A(l, k) −= sᵢₗ hₖ + sᵢₖ hₗ
        for k in first..i {
            let sik = srow[i - k];
            let ak = a[k * ld + (i - k)] / sii;
            h[k - first] = ak - 0.5 * sik * aii;
            a[k * ld + (i - k)] = ak - sik * aii;
        }
        for k in first..i {
            let (sik, hk) = (srow[i - k], h[k - first]);
            for l in k..i {
                a[k * ld + (l - k)] -= srow[i - l] * hk + sik * h[l - first];
            }
        }
        // row i left of J (only if bt < b, in phase 2): A(i, k) ← âₖ, A(l, k) −= sᵢₗ âₖ
        for k in i.saturating_sub(b)..first {
            let ak = a[k * ld + (i - k)] / sii;
            a[k * ld + (i - k)] = ak;
            for l in first..i {
                a[k * ld + (l - k)] -= srow[i - l] * ak;
            }
        }
    }
    // Bulge rows l ∈ [lo2, last] hold −â_l sᵢₖ outside the band (columns first … l−b−1).
    let lo2 = i + b + 1 - bt;
    if bt == 0 || lo2 > last {
        return;
    }
    // 1st set: rotate â_l (column i) up into row lo1 − 1. This cancels the rank-one bulge
    // of row l, except for one element at (l, l − 1 − b); the rest is rounding noise.
    let lo1 = lo2.max(i + 2);
    for l in (lo1..=last).rev() {
        rotate(band, l - 1, i, first, tracker);
        for k in first..l - 1 - b {
            band.data[k * ld + (l - k)] = 0.0;
        }
        chase(band, l - 1, tracker);
    }
    // 2nd set: annihilate (l, l − 1 − b) top-down, each leaving a fill-in at (l + b, l − 1)
    for l in lo2..=last {
        let c = l - 1 - b;
        rotate(band, l - 1, c, c, tracker);
    }
    // chase those fill-ins together, top-down, b rows per sweep
    let count = last + 1 - lo2;
    let mut p0 = lo2 - 1;
    while p0 + 1 + b < n {
        let c0 = p0;
        p0 += b;
        for m in 0..count.min(n - 1 - p0) {
            rotate(band, p0 + m, c0 + m, c0 + m, tracker);
        }
    }
}

/// Step 1 (Crawford, DSBGST): the banded `C = Xᵀ M X` with `Xᵀ K X = I`, `X = S⁻¹ Q`, in
/// reversed index order (the second phase works on `J A J`).
pub(crate) fn reduce_to_standard<T: Tracker>(
    stiffness: MatRef<'_, f64>,
    mass: MatRef<'_, f64>,
    b: usize,
    tracker: &mut T,
) -> Result<BulgeBand, BandEigenError> {
    let n = stiffness.nrows();
    let w = b + 1;
    let m = n / 2;
    let s = split_cholesky(stiffness, b, m)?;
    let mut band = BulgeBand::zeros(n, b);
    let ld = band.ld;
    for j in 0..n {
        for d in 0..=b.min(n - 1 - j) {
            band.data[j * ld + d] = mass[(j + d, j)];
        }
    }
    let mut h = vec![0.0; b];
    // phase 1: lower rows i = n − 1, …, m; bulges chased down to n
    for i in (m..n).rev() {
        let srow = &s[i * w..i * w + 1 + b.min(i)];
        crawford_step(&mut band, i, srow, &mut h, tracker);
    }
    // phase 2: upper rows i = 0, …, m − 1; bulges chased up to 0. In the reversed order
    // row i is the lower row n − 1 − i with the same coefficients.
    band.flip();
    tracker.flip();
    for i in 0..m {
        let srow = &s[i * w..i * w + 1 + b.min(m - 1 - i)];
        crawford_step(&mut band, n - 1 - i, srow, &mut h, tracker);
    }
    Ok(band)
}

/// Step 2 (Schwarz, DSBTRD): band → tridiagonal by Givens bulge chasing.
pub(crate) fn tridiagonalize<T: Tracker>(band: &mut BulgeBand, tracker: &mut T) {
    let (n, b) = (band.n, band.b);
    if b < 2 {
        return;
    }
    for j in 0..n.saturating_sub(2) {
        for d in (2..=b.min(n - 1 - j)).rev() {
            let p = j + d - 1;
            rotate(band, p, j, j, tracker);
            chase(band, p, tracker);
        }
    }
}

/// Step 3: eigenvalues of the symmetric tridiagonal matrix by the root-free QL/QR
/// algorithm of Pal, Walker and Kahan (LAPACK DSTERF), ascending.
fn tridiagonal_eigenvalues(diag: &[f64], sub: &[f64]) -> Result<Vec<f64>, BandEigenError> {
    if diag.iter().chain(sub).any(|v| !v.is_finite()) {
        return Err(BandEigenError::NonFinite);
    }
    let mut d = diag.to_vec();
    let mut e = sub[..diag.len().saturating_sub(1)].to_vec();
    sterf(&mut d, &mut e)?;
    Ok(d)
}

/// The eigenvalues of the 2 × 2 symmetric matrix `[a b; b c]`, larger magnitude first
/// (LAPACK DLAE2).
fn eigenvalues_2x2(a: f64, b: f64, c: f64) -> (f64, f64) {
    let (sm, adf, ab) = (a + c, (a - c).abs(), (2.0 * b).abs());
    let (acmx, acmn) = if a.abs() > c.abs() { (a, c) } else { (c, a) };
    let rt = if adf > ab {
        adf * (1.0 + (ab / adf).powi(2)).sqrt()
    } else if adf < ab {
        ab * (1.0 + (adf / ab).powi(2)).sqrt()
    } else {
        ab * std::f64::consts::SQRT_2
    };
    if sm != 0.0 {
        let rt1 = 0.5 * (sm + rt.copysign(sm));
        (rt1, (acmx / rt1) * acmn - (b / rt1) * b)
    } else {
        (0.5 * rt, -0.5 * rt)
    }
}

/// All eigenvalues of the symmetric tridiagonal matrix with diagonal `d` and off-diagonal
/// `e` (`e.len() = d.len() − 1`), into `d`, ascending; `e` is destroyed. A translation of
/// LAPACK 3.12's DSTERF: implicit QL or QR (whichever end of an unreduced block is smaller)
/// with Wilkinson-like shifts, in the root-free form of Pal, Walker and Kahan (the squares
/// of the off-diagonal entries are iterated, no square root per rotation), blocks scaled
/// into a safe range first; at most 30 n iterations.
///
/// Compared with faer's implicit QR (a `hypot` and two divisions per Givens rotation) it is
/// about 4 times faster for eigenvalues only (n = 2000, see the tests); eigenvalues agree
/// to a few `ε ‖T‖`.
fn sterf(d: &mut [f64], e: &mut [f64]) -> Result<(), BandEigenError> {
    let n = d.len();
    if n <= 1 {
        return Ok(());
    }
    const MAXIT: usize = 30;
    let eps = f64::EPSILON / 2.0; // LAPACK's DLAMCH('E'): the unit roundoff
    let eps2 = eps * eps;
    let mut budget = Sweeps {
        eps2,
        done: 0,
        most: n * MAXIT,
    };
    // 0-based indices: d[0..n], e[0..n-1].
    let mut l1 = 0;
    while l1 < n {
        // Look for a small sub-diagonal entry: the block l1..=m is unreduced.
        if l1 > 0 {
            e[l1 - 1] = 0.0;
        }
        let mut m = l1;
        while m < n - 1 {
            if e[m].abs() <= (d[m].abs().sqrt() * d[m + 1].abs().sqrt()) * eps {
                e[m] = 0.0;
                break;
            }
            m += 1;
        }
        let (mut l, lsv) = (l1, l1);
        let (mut lend, lendsv) = (m, m);
        l1 = m + 1;
        if lend == l {
            continue;
        }
        let Some(scale) = scale_block(d, e, l, lend, eps2) else {
            continue;
        };
        e[l..lend].iter_mut().for_each(|v| *v *= *v);
        // QL iteration if the top end is the larger one, else QR.
        if d[lend].abs() < d[l].abs() {
            lend = lsv;
            l = lendsv;
        }
        if lend >= l {
            ql_sweeps(d, e, l, lend, &mut budget);
        } else {
            qr_sweeps(d, e, l, lend, &mut budget);
        }
        // Undo the scaling.
        if scale != 1.0 {
            d[lsv..=lendsv].iter_mut().for_each(|v| *v /= scale);
        }
        if budget.done >= budget.most {
            let unconverged = e.iter().filter(|v| **v != 0.0).count();
            return Err(BandEigenError::NoConvergence {
                unconverged,
                iterations: budget.most,
            });
        }
    }
    d.sort_by(f64::total_cmp);
    Ok(())
}

/// The iteration budget of [`sterf`] (DSTERF's `JTOT` and `NMAXIT`) and its squared unit
/// roundoff `EPS2`.
struct Sweeps {
    eps2: f64,
    /// Iterations made over all blocks (`JTOT`).
    done: usize,
    /// Most iterations (`NMAXIT = 30 n`).
    most: usize,
}

/// DSTERF's scaling of the unreduced block `l..=lend` into `[SSFMIN, SSFMAX]` by its
/// largest entry: the scale applied (1 if none), `None` for a zero block.
fn scale_block(d: &mut [f64], e: &mut [f64], l: usize, lend: usize, eps2: f64) -> Option<f64> {
    let safmin = f64::MIN_POSITIVE;
    let safmax = 1.0 / safmin;
    let ssfmax = safmax.sqrt() / 3.0;
    let ssfmin = safmin.sqrt() / eps2;
    let anorm = d[l..=lend]
        .iter()
        .chain(&e[l..lend])
        .fold(0.0f64, |a, v| a.max(v.abs()));
    if anorm == 0.0 {
        return None;
    }
    let scale = if anorm > ssfmax {
        ssfmax / anorm
    } else if anorm < ssfmin {
        ssfmin / anorm
    } else {
        1.0
    };
    if scale != 1.0 {
        d[l..=lend].iter_mut().for_each(|v| *v *= scale);
        e[l..lend].iter_mut().for_each(|v| *v *= scale);
    }
    Some(scale)
}

/// DSTERF's QL iteration on the block `l..=lend` (`l ≤ lend`, the squared off-diagonal in
/// `e`), until its eigenvalues are on the diagonal or the budget is spent.
fn ql_sweeps(d: &mut [f64], e: &mut [f64], mut l: usize, lend: usize, budget: &mut Sweeps) {
    let eps2 = budget.eps2;
    loop {
        // Look for a small squared sub-diagonal entry.
        let mut m = l;
        while m < lend {
            if e[m].abs() <= eps2 * (d[m] * d[m + 1]).abs() {
                break;
            }
            m += 1;
        }
        if m < lend {
            e[m] = 0.0;
        }
        let p = d[l];
        if m == l {
            // eigenvalue found
            d[l] = p;
            l += 1;
            if l <= lend {
                continue;
            }
            break;
        }
        if m == l + 1 {
            // a 2 × 2 block
            let (rt1, rt2) = eigenvalues_2x2(d[l], e[l].sqrt(), d[l + 1]);
            d[l] = rt1;
            d[l + 1] = rt2;
            e[l] = 0.0;
            l += 2;
            if l <= lend {
                continue;
            }
            break;
        }
        if budget.done == budget.most {
            break;
        }
        budget.done += 1;
        // shift
        let rte = e[l].sqrt();
        let mut sigma = (d[l + 1] - p) / (2.0 * rte);
        let r = sigma.hypot(1.0);
        sigma = p - rte / (sigma + r.copysign(sigma));
        let (mut c, mut s) = (1.0, 0.0);
        let mut gamma = d[m] - sigma;
        let mut p = gamma * gamma;
        // inner loop
        for i in (l..m).rev() {
            let bb = e[i];
            let r = p + bb;
            if i != m - 1 {
                e[i + 1] = s * r;
            }
            let oldc = c;
            c = p / r;
            s = bb / r;
            let oldgam = gamma;
            let alpha = d[i];
            gamma = c * (alpha - sigma) - s * oldgam;
            d[i + 1] = oldgam + (alpha - gamma);
            p = if c != 0.0 {
                (gamma * gamma) / c
            } else {
                oldc * bb
            };
        }
        e[l] = s * p;
        d[l] = sigma + gamma;
    }
}

/// DSTERF's QR iteration on the block `lend..=l` (`l > lend`, the squared off-diagonal in
/// `e`), until its eigenvalues are on the diagonal or the budget is spent.
fn qr_sweeps(d: &mut [f64], e: &mut [f64], mut l: usize, lend: usize, budget: &mut Sweeps) {
    let eps2 = budget.eps2;
    loop {
        // Look for a small squared super-diagonal entry.
        let mut m = l;
        while m > lend {
            if e[m - 1].abs() <= eps2 * (d[m] * d[m - 1]).abs() {
                break;
            }
            m -= 1;
        }
        if m > lend {
            e[m - 1] = 0.0;
        }
        let p = d[l];
        if m == l {
            d[l] = p;
            if l == lend {
                break;
            }
            l -= 1;
            continue;
        }
        if m + 1 == l {
            let (rt1, rt2) = eigenvalues_2x2(d[l], e[l - 1].sqrt(), d[l - 1]);
            d[l] = rt1;
            d[l - 1] = rt2;
            e[l - 1] = 0.0;
            if l < lend + 2 {
                break;
            }
            l -= 2;
            continue;
        }
        if budget.done == budget.most {
            break;
        }
        budget.done += 1;
        let rte = e[l - 1].sqrt();
        let mut sigma = (d[l - 1] - p) / (2.0 * rte);
        let r = sigma.hypot(1.0);
        sigma = p - rte / (sigma + r.copysign(sigma));
        let (mut c, mut s) = (1.0, 0.0);
        let mut gamma = d[m] - sigma;
        let mut p = gamma * gamma;
        for i in m..l {
            let bb = e[i];
            let r = p + bb;
            if i != m {
                e[i - 1] = s * r;
            }
            let oldc = c;
            c = p / r;
            s = bb / r;
            let oldgam = gamma;
            let alpha = d[i + 1];
            gamma = c * (alpha - sigma) - s * oldgam;
            d[i] = oldgam + (alpha - gamma);
            p = if c != 0.0 {
                (gamma * gamma) / c
            } else {
                oldc * bb
            };
        }
        e[l - 1] = s * p;
        d[l] = sigma + gamma;
    }
}

mod error;
#[cfg(test)]
mod tests;

pub use error::BandEigenError;
