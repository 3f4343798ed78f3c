//! A symmetric band matrix in plain lower band storage and its products (the operator of
//! the inverse iteration, [`crate::numeric::inverse_iteration`]). (The band reduction of
//! [`crate::numeric::band_eigen`] keeps its own storage, with room for a bulge.) Also the
//! iteration's small kernels: the dot product in index order, the deterministic start
//! vectors, the band LU of `K − σ M`.

use crate::numeric::band_lu::{BandLu, BandLuError};

/// Symmetric band matrix, lower band storage `data[j (b + 1) + d] = A(j + d, j)`.
pub(crate) struct SymBand {
    n: usize,
    b: usize,
    pub(crate) data: Vec<f64>,
}

impl SymBand {
    pub(crate) fn from_dense(a: faer::MatRef<'_, f64>, b: usize) -> SymBand {
        let n = a.nrows();
        let mut data = vec![0.0; n * (b + 1)];
        for j in 0..n {
            for d in 0..=b.min(n - 1 - j) {
                data[j * (b + 1) + d] = a[(j + d, j)];
            }
        }
        SymBand { n, b, data }
    }

    /// `y = A x`.
    pub(crate) fn matvec(&self, x: &[f64], y: &mut [f64]) {
        self.apply::<false>(x, y);
    }

    /// `y = A x`, returns `xᵀ y` (summed in index order, as a plain dot product).
    pub(crate) fn matvec_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        self.apply::<true>(x, y).0
    }

    /// `y = A x`, returns `xᵀ y` and `|x|ᵀ |A| |x|`, in one pass.
    pub(crate) fn matvec_forms(&self, x: &[f64], y: &mut [f64]) -> (f64, f64) {
        self.apply::<true>(x, y)
    }

    /// `y = A x`; with `FORMS` also `xᵀ y` and `|x|ᵀ |A| |x|` (the latter only used by
    /// `matvec_forms`; the compiler drops it where unused).
    ///
    /// For `b = 3` row by row: every `y_i` is a sum of seven products, independent of the
    /// other rows (column by column, each `y_i` is updated four times, a chain of stores and
    /// loads from one column to the next that made the product latency-bound).
    #[inline(always)]
    fn apply<const FORMS: bool>(&self, x: &[f64], y: &mut [f64]) -> (f64, f64) {
        let (n, b) = (self.n, self.b);
        let mut forms = (0.0, 0.0);
        if b == 3 && n >= 7 {
            let data = &self.data;
            for i in (0..3).chain(n - 3..n) {
                band_row::<FORMS>(data, n, x, y, i, &mut forms);
                if i == 2 {
                    // interior rows, all seven entries present: A(i, i − d) at
                    // data[(i − d) 4 + d], A(i, i + d) at data[i 4 + d]
                    for (i, yi) in y.iter_mut().enumerate().take(n - 3).skip(3) {
                        let a: &[f64; 16] =
                            data[(i - 3) * 4..i * 4 + 4].try_into().expect("16 entries");
                        let xs: &[f64; 7] = x[i - 3..i + 4].try_into().expect("7 entries");
                        let v = a[3] * xs[0]
                            + a[6] * xs[1]
                            + a[9] * xs[2]
                            + a[12] * xs[3]
                            + a[13] * xs[4]
                            + a[14] * xs[5]
                            + a[15] * xs[6];
                        *yi = v;
                        if FORMS {
                            forms.0 += xs[3] * v;
                            forms.1 += xs[3].abs()
                                * (a[3].abs() * xs[0].abs()
                                    + a[6].abs() * xs[1].abs()
                                    + a[9].abs() * xs[2].abs()
                                    + a[12].abs() * xs[3].abs()
                                    + a[13].abs() * xs[4].abs()
                                    + a[14].abs() * xs[5].abs()
                                    + a[15].abs() * xs[6].abs());
                        }
                    }
                }
            }
        } else {
            y.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..n {
                band_column::<FORMS>(&self.data, b, x, y, j, b.min(n - 1 - j), &mut forms);
            }
        }
        forms
    }

    /// `‖A‖∞` (= `‖A‖₁`, symmetric).
    pub(crate) fn norm_inf(&self) -> f64 {
        let mut rows = vec![0.0; self.n];
        for j in 0..self.n {
            for d in 0..=self.b.min(self.n - 1 - j) {
                let v = self.data[j * (self.b + 1) + d].abs();
                rows[j] += v;
                if d > 0 {
                    rows[j + d] += v;
                }
            }
        }
        rows.into_iter().fold(0.0, f64::max)
    }
}

/// Row `i` of the product `y = A x` for `b = 3` (lower band storage), any `i < n`; with
/// `FORMS` adds `x_i y_i` and `|x_i| Σ_j |A(i, j)| |x_j|` to `forms`.
#[inline(always)]
fn band_row<const FORMS: bool>(
    data: &[f64],
    n: usize,
    x: &[f64],
    y: &mut [f64],
    i: usize,
    forms: &mut (f64, f64),
) {
    let (mut v, mut a) = (0.0, 0.0);
    for d in (1..=i.min(3)).rev() {
        let e = data[(i - d) * 4 + d];
        v += e * x[i - d];
        a += e.abs() * x[i - d].abs();
    }
    for d in 0..=(n - 1 - i).min(3) {
        let e = data[i * 4 + d];
        v += e * x[i + d];
        a += e.abs() * x[i + d].abs();
    }
    y[i] = v;
    if FORMS {
        forms.0 += x[i] * v;
        forms.1 += x[i].abs() * a;
    }
}

/// Column `j` of the symmetric band product `y = A x` (lower band storage of half-bandwidth
/// `b`, `width = min(b, n − 1 − j)` entries below the diagonal): `y[j + d] += A(j + d, j) x_j`
/// and `y[j] += Σ_d A(j + d, j) x_{j + d}`, after which `y[j]` is final. With `FORMS`,
/// `forms.0 += x_j y_j` and `forms.1 += |A(j, j)| x_j² + Σ_d 2 |A(j + d, j)| |x_j| |x_{j + d}|`.
#[inline(always)]
fn band_column<const FORMS: bool>(
    data: &[f64],
    b: usize,
    x: &[f64],
    y: &mut [f64],
    j: usize,
    width: usize,
    forms: &mut (f64, f64),
) {
    let column = &data[j * (b + 1)..j * (b + 1) + width + 1];
    let xs = &x[j..=j + width];
    let ys = &mut y[j..=j + width];
    let xj = xs[0];
    let mut s = column[0] * xj;
    for ((yv, xv), a) in ys[1..].iter_mut().zip(&xs[1..]).zip(&column[1..]) {
        *yv += a * xj;
        s += a * xv;
    }
    ys[0] += s;
    if FORMS {
        forms.0 += xj * ys[0];
        let axj = xj.abs();
        forms.1 += column[0].abs() * axj * axj;
        for (xv, a) in xs[1..].iter().zip(&column[1..]) {
            forms.1 += 2.0 * a.abs() * axj * xv.abs();
        }
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The deterministic pseudo-random start vector of `mode` (entries in `[−1, 1)`).
pub(crate) fn start_vector_into(mode: usize, x: &mut [f64]) {
    let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ (mode as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    for v in x.iter_mut() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *v = ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
    }
}

/// LU of the band of `K − s M` (lower band storage `k`, `m` of half-bandwidth `b`, as in
/// [`SymBand`]) into `lu`, its storage reused when present. Inlined so that a constant `b`
/// unrolls the column loops.
#[inline(always)]
pub(crate) fn factor_shifted(
    lu: &mut Option<BandLu>,
    n: usize,
    b: usize,
    k: &[f64],
    m: &[f64],
    s: f64,
) -> std::result::Result<(), BandLuError> {
    let w = b + 1;
    // Column j of the LU storage: rows 0..b fill-in space, kv − d ↦ A(j − d, j) = lower
    // entry (j, j − d), kv + d ↦ A(j + d, j). Entries past the matrix are stored zeros.
    let fill = |j: usize, column: &mut [f64]| {
        let (fill_in, band) = column.split_at_mut(b);
        fill_in.fill(0.0);
        for d in 1..=b {
            band[b - d] = if j >= d {
                let i = (j - d) * w + d;
                k[i] - s * m[i]
            } else {
                0.0
            };
        }
        let (kj, mj) = (&k[j * w..j * w + w], &m[j * w..j * w + w]);
        for ((t, kd), md) in band[b..].iter_mut().zip(kj).zip(mj) {
            *t = kd - s * md;
        }
    };
    match lu.as_mut() {
        Some(f) => f.refactor_columns(fill),
        None => BandLu::from_columns(n, b, b, fill).map(|f| {
            *lu = Some(f);
        }),
    }
}
