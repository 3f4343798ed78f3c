//! Eigenvalues of banded symmetric-definite pencils `K x = λ M x` in O(n² b) time.
//!
//! The dense route (`linalg`: Cholesky, `L⁻¹ M L⁻ᵀ`, dense symmetric EVD) costs O(n³)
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
/// Errors (as `Err(String)` with a message) if K is not positive definite or the
/// tridiagonal QR fails.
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
) -> Result<Vec<f64>, String> {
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

fn check_shapes(stiffness: MatRef<'_, f64>, mass: MatRef<'_, f64>) -> Result<usize, String> {
    let n = stiffness.nrows();
    if stiffness.ncols() != n {
        return Err(format!(
            "stiffness matrix is not square ({n} × {})",
            stiffness.ncols()
        ));
    }
    if mass.nrows() != n || mass.ncols() != n {
        return Err(format!(
            "mass matrix is {} × {}, stiffness matrix is {n} × {n}",
            mass.nrows(),
            mass.ncols()
        ));
    }
    Ok(n)
}

/// Symmetric matrix in lower band storage with room for one bulge:
/// `data[j ld + d] = A(j + d, j)` for `d < ld = 2b + 1` (entries with `j + d ≥ n` unused).
pub(crate) struct SymBand {
    n: usize,
    b: usize,
    ld: usize,
    data: Vec<f64>,
}

impl SymBand {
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
fn split_cholesky(k: MatRef<'_, f64>, b: usize, m: usize) -> Result<Vec<f64>, String> {
    let n = k.nrows();
    let w = b + 1;
    let mut s = vec![0.0; n * w];
    let check = |i: usize, pivot: f64| {
        if pivot.is_finite() && pivot > 0.0 {
            Ok(pivot.sqrt())
        } else {
            Err(format!(
                "stiffness matrix is not positive definite (Cholesky pivot {i} is {pivot:e})"
            ))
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
fn rotate<T: Tracker>(band: &mut SymBand, p: usize, c: usize, lo: usize, tracker: &mut T) -> bool {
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
fn chase<T: Tracker>(band: &mut SymBand, mut p: usize, tracker: &mut T) {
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
    band: &mut SymBand,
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
) -> Result<SymBand, String> {
    let n = stiffness.nrows();
    let w = b + 1;
    let m = n / 2;
    let s = split_cholesky(stiffness, b, m)?;
    let mut band = SymBand::zeros(n, b);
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
pub(crate) fn tridiagonalize<T: Tracker>(band: &mut SymBand, tracker: &mut T) {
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
fn tridiagonal_eigenvalues(diag: &[f64], sub: &[f64]) -> Result<Vec<f64>, String> {
    if diag.iter().chain(sub).any(|v| !v.is_finite()) {
        return Err(
            "non-finite entries after the band reduction (is the mass matrix finite?)".into(),
        );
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
fn sterf(d: &mut [f64], e: &mut [f64]) -> Result<(), String> {
    let n = d.len();
    if n <= 1 {
        return Ok(());
    }
    const MAXIT: usize = 30;
    let eps = f64::EPSILON / 2.0; // LAPACK's DLAMCH('E'): the unit roundoff
    let eps2 = eps * eps;
    let safmin = f64::MIN_POSITIVE;
    let safmax = 1.0 / safmin;
    let ssfmax = safmax.sqrt() / 3.0;
    let ssfmin = safmin.sqrt() / eps2;
    let nmaxit = n * MAXIT;
    let mut jtot = 0;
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
        // Scale the block.
        let anorm = d[l..=lend]
            .iter()
            .chain(&e[l..lend])
            .fold(0.0f64, |a, v| a.max(v.abs()));
        if anorm == 0.0 {
            continue;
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
        e[l..lend].iter_mut().for_each(|v| *v *= *v);
        // QL iteration if the top end is the larger one, else QR.
        if d[lend].abs() < d[l].abs() {
            lend = lsv;
            l = lendsv;
        }
        if lend >= l {
            // QL iteration: look for a small squared sub-diagonal entry.
            loop {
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
                if jtot == nmaxit {
                    break;
                }
                jtot += 1;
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
        } else {
            // QR iteration: look for a small squared super-diagonal entry.
            loop {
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
                if jtot == nmaxit {
                    break;
                }
                jtot += 1;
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
        // Undo the scaling.
        if scale != 1.0 {
            d[lsv..=lendsv].iter_mut().for_each(|v| *v /= scale);
        }
        if jtot >= nmaxit {
            let unconverged = e.iter().filter(|v| **v != 0.0).count();
            return Err(format!(
                "tridiagonal QR did not converge ({unconverged} off-diagonal entries left \
                 after {nmaxit} iterations)"
            ));
        }
    }
    d.sort_by(f64::total_cmp);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
    use faer::{Mat, Par, Side};

    /// faer's implicit tridiagonal QR (the reference for [`sterf`]).
    fn faer_tridiagonal_eigenvalues(diag: &[f64], sub: &[f64]) -> Vec<f64> {
        use faer::diag::DiagRef;
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::evd::{self, ComputeEigenvectors, SelfAdjointEvdParams};
        let n = diag.len();
        let params: SelfAdjointEvdParams = faer::Auto::<f64>::auto();
        let mut buffer = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
            n,
            ComputeEigenvectors::No,
            Par::Seq,
            params.into(),
        ));
        let mut s = faer::diag::Diag::<f64>::zeros(n);
        evd::tridiagonal_self_adjoint_evd(
            DiagRef::from_slice(diag),
            DiagRef::from_slice(sub),
            s.as_mut(),
            None,
            Par::Seq,
            MemStack::new(&mut buffer),
            params.into(),
        )
        .unwrap();
        let mut v: Vec<f64> = (0..n).map(|i| s[i]).collect();
        v.sort_by(f64::total_cmp);
        v
    }

    /// The root-free QR against faer's QR: random, graded (both directions), split
    /// (zero off-diagonals), constant (tightly clustered spectrum), tiny and huge scales,
    /// the 1 × 1 and 2 × 2 cases.
    #[test]
    fn root_free_qr_matches_faer() {
        let mut rng = Rng(21);
        let mut cases: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        for &n in &[1usize, 2, 3, 4, 7, 30, 200, 601] {
            let d: Vec<f64> = (0..n).map(|_| rng.sym()).collect();
            let e: Vec<f64> = (0..n.saturating_sub(1)).map(|_| rng.sym()).collect();
            cases.push((d.clone(), e.clone()));
            // graded, large at the top and at the bottom
            let g = |i: usize| 10f64.powf(-(i as f64) * 12.0 / n as f64);
            let dg: Vec<f64> = (0..n).map(|i| g(i) * (1.5 + rng.sym())).collect();
            let eg: Vec<f64> = (0..n.saturating_sub(1)).map(|i| g(i) * rng.sym()).collect();
            cases.push((
                dg.iter().rev().copied().collect(),
                eg.iter().rev().copied().collect(),
            ));
            cases.push((dg, eg));
            // split into blocks
            let es: Vec<f64> = e
                .iter()
                .enumerate()
                .map(|(i, v)| if i % 5 == 2 { 0.0 } else { *v })
                .collect();
            cases.push((d.clone(), es));
            // tridiag(1, 2, 1): eigenvalues 2 + 2 cos(kπ/(n+1)), clustered at the ends
            cases.push((vec![2.0; n], vec![1.0; n.saturating_sub(1)]));
        }
        // scales near over- and underflow (where faer's QR loses accuracy: against the
        // scaled eigenvalues of the unscaled matrix)
        for &n in &[2usize, 5, 601] {
            let d: Vec<f64> = (0..n).map(|_| rng.sym()).collect();
            let e: Vec<f64> = (0..n - 1).map(|_| rng.sym()).collect();
            let want = faer_tridiagonal_eigenvalues(&d, &e);
            for scale in [1e-300, 1e300] {
                let ds: Vec<f64> = d.iter().map(|v| v * scale).collect();
                let es: Vec<f64> = e.iter().map(|v| v * scale).collect();
                let got = tridiagonal_eigenvalues(&ds, &es).unwrap();
                let err = got
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| (a / scale - b).abs())
                    .fold(0.0, f64::max);
                assert!(err < 1e-13, "n = {n}, scale {scale:e}: {err:e}");
            }
        }
        for (d, e) in &cases {
            let n = d.len();
            let got = tridiagonal_eigenvalues(d, e).unwrap();
            let want = faer_tridiagonal_eigenvalues(d, e);
            let norm = d.iter().chain(e).fold(0.0f64, |a, v| a.max(v.abs()));
            let err = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                err <= 20.0 * f64::EPSILON * norm * (n as f64).sqrt().max(1.0),
                "n = {n}: max |Δλ| = {err:e}, ‖T‖ = {norm:e}"
            );
            assert!(got.windows(2).all(|w| w[0] <= w[1]));
        }
        // the exact spectrum of tridiag(1, 2, 1)
        let n = 50;
        let got = tridiagonal_eigenvalues(&[2.0; 50], &[1.0; 49]).unwrap();
        for (k, g) in got.iter().enumerate() {
            let exact =
                2.0 - 2.0 * ((k + 1) as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos();
            assert!((g - exact).abs() < 1e-14, "{g} vs {exact}");
        }
        assert!(tridiagonal_eigenvalues(&[], &[]).unwrap().is_empty());
    }

    /// SplitMix64.
    struct Rng(u64);

    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        }

        /// Uniform in (−1, 1).
        fn sym(&mut self) -> f64 {
            2.0 * self.next_f64() - 1.0
        }
    }

    /// Random symmetric, strictly diagonally dominant (hence SPD) matrix of half-bandwidth b.
    fn random_spd_band(n: usize, b: usize, rng: &mut Rng) -> Mat<f64> {
        let mut a = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for i in j + 1..n.min(j + b + 1) {
                let v = rng.sym();
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
        }
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
            a[(i, i)] = off + 0.5 + rng.next_f64();
        }
        a
    }

    /// Dense reference: `C = L⁻¹ M L⁻ᵀ` with `K = L Lᵀ`, λ = 1/μ ascending.
    fn dense_reference(k: MatRef<'_, f64>, m: MatRef<'_, f64>) -> Vec<f64> {
        let l = k.llt(Side::Lower).expect("K is SPD").L().to_owned();
        let mut x = m.to_owned();
        solve_lower_triangular_in_place(l.as_ref(), x.as_mut(), Par::Seq);
        let mut c = x.transpose().to_owned();
        solve_lower_triangular_in_place(l.as_ref(), c.as_mut(), Par::Seq);
        let mu = c.self_adjoint_eigenvalues(Side::Lower).expect("EVD");
        let mut lambda: Vec<f64> = mu.iter().map(|&m| 1.0 / m).collect();
        lambda.sort_by(f64::total_cmp);
        lambda
    }

    fn max_rel_err(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| ((x - y) / y).abs())
            .fold(0.0, f64::max)
    }

    /// Euler–Bernoulli cantilever (cubic Hermite elements, consistent mass), node 0
    /// clamped; DOFs `(w, θ)` per free node, half-bandwidth 3.
    fn cantilever(n_el: usize, length: f64, ei: f64, rho_a: f64) -> (Mat<f64>, Mat<f64>) {
        let h = length / n_el as f64;
        let ke = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        let me = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        let (kf, mf) = (ei / (h * h * h), rho_a * h / 420.0);
        let n = 2 * n_el;
        let mut k = Mat::<f64>::zeros(n, n);
        let mut m = Mat::<f64>::zeros(n, n);
        for e in 0..n_el {
            for a in 0..4 {
                for b in 0..4 {
                    // global DOF 2e + a, minus the two clamped DOFs of node 0
                    if 2 * e + a < 2 || 2 * e + b < 2 {
                        continue;
                    }
                    let (i, j) = (2 * e + a - 2, 2 * e + b - 2);
                    k[(i, j)] += kf * ke[a][b];
                    m[(i, j)] += mf * me[a][b];
                }
            }
        }
        (k, m)
    }

    /// Accumulates `X` with `Xᵀ K X = I`, `Xᵀ M X = C`.
    struct Track(Mat<f64>);

    impl Tracker for Track {
        fn congruence(&mut self, i: usize, srow: &[f64]) {
            let x = &mut self.0;
            for r in 0..x.nrows() {
                let xi = x[(r, i)] / srow[0];
                x[(r, i)] = xi;
                for (d, &sid) in srow.iter().enumerate().skip(1) {
                    x[(r, i - d)] -= sid * xi;
                }
            }
        }

        fn flip(&mut self) {
            let x = &mut self.0;
            let n = x.ncols();
            for j in 0..n / 2 {
                for r in 0..x.nrows() {
                    let t = x[(r, j)];
                    x[(r, j)] = x[(r, n - 1 - j)];
                    x[(r, n - 1 - j)] = t;
                }
            }
        }

        fn rotation(&mut self, p: usize, c: f64, s: f64) {
            let x = &mut self.0;
            for r in 0..x.nrows() {
                let (u, v) = (x[(r, p)], x[(r, p + 1)]);
                x[(r, p)] = c * u + s * v;
                x[(r, p + 1)] = c * v - s * u;
            }
        }
    }

    /// Copy of `a` with symmetric garbage outside the half-bandwidth `b`.
    fn with_garbage_outside_band(a: &Mat<f64>, b: usize, rng: &mut Rng) -> Mat<f64> {
        let n = a.nrows();
        let mut g = a.clone();
        for j in 0..n {
            for i in j + b + 1..n {
                let v = 1e3 * rng.sym();
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
        }
        g
    }

    #[test]
    fn random_pencils_match_dense_reference() {
        let mut rng = Rng(42);
        let mut worst: f64 = 0.0;
        for &b in &[1, 2, 3, 5] {
            for &n in &[1, 2, 5, 17, 64, 300] {
                let k = random_spd_band(n, b, &mut rng);
                let m = random_spd_band(n, b, &mut rng);
                let want = dense_reference(k.as_ref(), m.as_ref());
                // entries outside the band must be ignored
                let kg = with_garbage_outside_band(&k, b, &mut rng);
                let mg = with_garbage_outside_band(&m, b, &mut rng);
                let got = banded_generalized_eigenvalues(kg.as_ref(), mg.as_ref(), b).unwrap();
                let err = max_rel_err(&got, &want);
                worst = worst.max(err);
                assert!(err < 1e-12, "b = {b}, n = {n}: max rel err {err:e}");
            }
        }
        eprintln!("random pencils: worst max rel err {worst:.1e}");
    }

    /// Max |Xᵀ K X − I|, max |Xᵀ M X − C| inside the half-bandwidth `bw`, max |Xᵀ M X|
    /// outside it, and ‖C‖_F.
    fn check_congruence(
        k: &Mat<f64>,
        m: &Mat<f64>,
        x: &Mat<f64>,
        c: &SymBand,
        bw: usize,
    ) -> (f64, f64, f64, f64) {
        let n = k.nrows();
        let xkx = x.transpose() * k * x;
        let xmx = x.transpose() * m * x;
        let (mut e_id, mut e_in, mut e_out, mut norm2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            for j in 0..n {
                let id = if i == j { 1.0 } else { 0.0 };
                e_id = e_id.max((xkx[(i, j)] - id).abs());
                norm2 += xmx[(i, j)] * xmx[(i, j)];
                if i.abs_diff(j) <= bw {
                    e_in = e_in.max((xmx[(i, j)] - c.get(i, j)).abs());
                } else {
                    e_out = e_out.max(xmx[(i, j)].abs());
                }
            }
        }
        (e_id, e_in, e_out, norm2.sqrt())
    }

    #[test]
    fn reduction_is_a_banded_congruence() {
        let mut rng = Rng(7);
        let (mut w_id, mut w_in, mut w_out) = (0.0f64, 0.0f64, 0.0f64);
        for &b in &[0, 1, 2, 3, 5] {
            for &n in &[1, 2, 3, 8, 17, 40] {
                let k = random_spd_band(n, b, &mut rng);
                let m = random_spd_band(n, b, &mut rng);
                let b = b.min(n - 1);
                let mut track = Track(Mat::<f64>::identity(n, n));
                let mut c = reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut track).unwrap();
                for (step, bw) in [(1, b), (2, 1)] {
                    if step == 2 {
                        tridiagonalize(&mut c, &mut track);
                    }
                    let (e_id, e_in, e_out, norm) = check_congruence(&k, &m, &track.0, &c, bw);
                    let ctx = format!("step {step}, b = {b}, n = {n}: XᵀKX − I {e_id:.1e}, in band {e_in:.1e}, outside {e_out:.1e}, ‖C‖ {norm:.1e}");
                    assert!(e_id < 1e-13, "{ctx}");
                    assert!(e_in <= 1e-14 * norm, "{ctx}");
                    assert!(e_out <= 1e-14 * norm, "{ctx}");
                    w_id = w_id.max(e_id);
                    w_in = w_in.max(e_in / norm);
                    w_out = w_out.max(e_out / norm);
                }
            }
        }
        eprintln!("congruence: max |XᵀKX − I| {w_id:.1e}, in band {w_in:.1e} ‖C‖, outside band {w_out:.1e} ‖C‖");
    }

    /// Relative errors of the lowest four cantilever eigenvalues (L = EI = ρA = 1, so
    /// λ = (βL)⁴).
    fn cantilever_exact_errors(lambda: &[f64]) -> [f64; 4] {
        const BETA_L: [f64; 4] = [
            1.875104068711961,
            4.694091132974175,
            7.854757438237613,
            10.995540734875467,
        ];
        let mut errors = [0.0; 4];
        for (j, bl) in BETA_L.iter().enumerate() {
            let exact = bl.powi(4);
            errors[j] = ((lambda[j] - exact) / exact).abs();
        }
        errors
    }

    fn sci(values: &[f64]) -> String {
        let items: Vec<String> = values.iter().map(|v| format!("{v:.1e}")).collect();
        format!("[{}]", items.join(", "))
    }

    #[test]
    fn cantilever_matches_dense_reference_and_exact_values() {
        for &n_el in &[10usize, 100, 500] {
            let (k, m) = cantilever(n_el, 1.0, 1.0, 1.0);
            let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 3).unwrap();
            let want = dense_reference(k.as_ref(), m.as_ref());
            let lambda_min = want[0];
            let ratio = want[want.len() - 1] / lambda_min;
            // both routes share the rounding of the Cholesky factor of K: ≈ ε n_el⁴ relative
            // to μ_max = 1/λ_min
            let tol = f64::EPSILON * (n_el as f64).powi(4);
            let mu_err = got
                .iter()
                .zip(&want)
                .map(|(g, w)| (1.0 / g - 1.0 / w).abs() * lambda_min)
                .fold(0.0, f64::max);
            let rel_all = max_rel_err(&got, &want);
            let rel_low = max_rel_err(&got[..4], &want[..4]);
            let exact = cantilever_exact_errors(&got);
            let exact_dense = cantilever_exact_errors(&want);
            eprintln!(
                "cantilever n_el = {n_el}: λmax/λmin {ratio:.1e}; vs dense: all λ {rel_all:.1e}, \
                 lowest 4 {rel_low:.1e}, |Δμ|/μmax {mu_err:.1e} (tol {tol:.1e}); vs exact: \
                 banded {}, dense {}",
                sci(&exact),
                sci(&exact_dense)
            );
            assert!(mu_err <= tol);
            assert!(rel_low <= tol);
            if n_el == 10 {
                assert!(rel_all <= 1e-10);
            }
            if n_el == 100 {
                assert!(exact[0] <= 2e-9);
            }
            if n_el == 500 {
                assert!(exact[0] <= tol);
                assert!(exact[1..].iter().all(|&e| e <= 1e-8));
            }
        }
    }

    #[test]
    fn stiff_graded_spectrum_keeps_lowest_eigenvalue() {
        let mut rng = Rng(99);
        let n = 300;
        for decreasing in [true, false] {
            let a = random_spd_band(n, 3, &mut rng);
            let m = random_spd_band(n, 3, &mut rng);
            // K = D A D with D graded over 10^4.75: λmax/λmin ≈ 10¹⁰
            let d = |i: usize| {
                let t = i as f64 / (n - 1) as f64;
                10f64.powf(-4.75 * if decreasing { t } else { 1.0 - t })
            };
            let k = Mat::<f64>::from_fn(n, n, |i, j| d(i) * a[(i, j)] * d(j));
            let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 3).unwrap();
            let want = dense_reference(k.as_ref(), m.as_ref());
            let ratio = want[n - 1] / want[0];
            let low = ((got[0] - want[0]) / want[0]).abs();
            let low10 = max_rel_err(&got[..10], &want[..10]);
            eprintln!(
                "graded K (decreasing = {decreasing}): λmax/λmin {ratio:.1e}, lowest λ rel err \
                 {low:.1e}, lowest 10 {low10:.1e}"
            );
            assert!(ratio > 3e9 && ratio < 3e11);
            assert!(low <= 1e-12);
        }
    }

    #[test]
    fn edge_cases() {
        let empty = Mat::<f64>::zeros(0, 0);
        assert!(
            banded_generalized_eigenvalues(empty.as_ref(), empty.as_ref(), 3)
                .unwrap()
                .is_empty()
        );

        // n = 1
        let k = Mat::<f64>::from_fn(1, 1, |_, _| 6.0);
        let m = Mat::<f64>::from_fn(1, 1, |_, _| 4.0);
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 0).unwrap();
        assert_eq!(got.len(), 1);
        assert!((got[0] - 1.5).abs() <= 1e-15);
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 7).unwrap();
        assert!((got[0] - 1.5).abs() <= 1e-15);

        // bandwidth 0: diagonal pencil; off-diagonal entries are ignored
        let mut rng = Rng(5);
        let n = 9;
        let kd: Vec<f64> = (0..n).map(|_| 1.0 + rng.next_f64()).collect();
        let md: Vec<f64> = (0..n).map(|_| 1.0 + rng.next_f64()).collect();
        let k = Mat::<f64>::from_fn(n, n, |i, j| if i == j { kd[i] } else { 0.3 });
        let m = Mat::<f64>::from_fn(n, n, |i, j| if i == j { md[i] } else { -0.2 });
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 0).unwrap();
        let mut want: Vec<f64> = kd.iter().zip(&md).map(|(k, m)| k / m).collect();
        want.sort_by(f64::total_cmp);
        assert!(max_rel_err(&got, &want) <= 1e-15);

        // bandwidth ≥ n: dense pencils
        for &n in &[2, 6, 13] {
            let k = random_spd_band(n, n, &mut rng);
            let m = random_spd_band(n, n, &mut rng);
            let want = dense_reference(k.as_ref(), m.as_ref());
            for b in [n - 1, n, n + 5] {
                let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap();
                assert!(max_rel_err(&got, &want) <= 1e-13, "n = {n}, b = {b}");
            }
        }

        // a bandwidth larger than the true one gives the same eigenvalues
        let k = random_spd_band(30, 2, &mut rng);
        let m = random_spd_band(30, 2, &mut rng);
        let want = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).unwrap();
        let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 4).unwrap();
        assert!(max_rel_err(&got, &want) <= 1e-13);
    }

    #[test]
    fn errors() {
        let mut rng = Rng(1);
        let m = random_spd_band(10, 2, &mut rng);
        // indefinite K (upper and lower half of the split factorisation)
        for bad in [1, 8] {
            let mut k = random_spd_band(10, 2, &mut rng);
            k[(bad, bad)] = -1.0;
            let err = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).unwrap_err();
            assert!(err.contains("not positive definite"), "{err}");
        }
        // singular K
        let k = Mat::<f64>::zeros(10, 10);
        assert!(banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), 2).is_err());
        // shapes
        let k = random_spd_band(10, 2, &mut rng);
        let rect = Mat::<f64>::zeros(10, 9);
        assert!(banded_generalized_eigenvalues(rect.as_ref(), m.as_ref(), 2).is_err());
        assert!(banded_generalized_eigenvalues(k.as_ref(), rect.as_ref(), 2).is_err());
        // non-finite mass
        let mut mn = m.clone();
        mn[(3, 3)] = f64::NAN;
        assert!(banded_generalized_eigenvalues(k.as_ref(), mn.as_ref(), 2).is_err());
    }

    /// `cargo test --release -- --ignored --nocapture timing`
    #[test]
    #[ignore = "timing; run in release mode with --ignored --nocapture"]
    fn timing() {
        let mut rng = Rng(11);
        let b = 3;
        for &n in &[200usize, 2000] {
            let k = random_spd_band(n, b, &mut rng);
            let m = random_spd_band(n, b, &mut rng);
            let (kc, mc) = cantilever(n / 2, 1.0, 1.0, 1.0);
            let best_of = |f: &mut dyn FnMut()| {
                (0..5)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        f();
                        t.elapsed().as_secs_f64() * 1e3
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let random = best_of(&mut || {
                std::hint::black_box(
                    banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap(),
                );
            });
            let fe = best_of(&mut || {
                std::hint::black_box(
                    banded_generalized_eigenvalues(kc.as_ref(), mc.as_ref(), b).unwrap(),
                );
            });
            let step1 = best_of(&mut || {
                std::hint::black_box(
                    reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut NoTracking).unwrap(),
                );
            });
            let mut c = reduce_to_standard(k.as_ref(), m.as_ref(), b, &mut NoTracking).unwrap();
            let t = std::time::Instant::now();
            tridiagonalize(&mut c, &mut NoTracking);
            let step2 = t.elapsed().as_secs_f64() * 1e3;
            let (d, e) = c.tridiagonal();
            let step3 = best_of(&mut || {
                std::hint::black_box(tridiagonal_eigenvalues(&d, &e).unwrap());
            });
            let step3_faer = best_of(&mut || {
                std::hint::black_box(faer_tridiagonal_eigenvalues(&d, &e));
            });
            let t = std::time::Instant::now();
            let want = dense_reference(k.as_ref(), m.as_ref());
            let dense = t.elapsed().as_secs_f64() * 1e3;
            let got = banded_generalized_eigenvalues(k.as_ref(), m.as_ref(), b).unwrap();
            eprintln!(
                "n = {n}, b = {b}: banded {random:.1} ms (step 1 {step1:.1}, step 2 {step2:.1}, \
                 root-free tridiagonal QR {step3:.1}, faer's QR {step3_faer:.1}); FE cantilever {fe:.1} ms; dense {dense:.0} ms; \
                 max rel err vs dense {:.1e}",
                max_rel_err(&got, &want)
            );
        }
    }
}
