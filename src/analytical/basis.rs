//! The basis functions of the frequency determinants (values and slopes at `ξ = 0` and
//! `ξ = 1`) and the equilibrated, pivoted 4×4 determinant, shared by both theories (module
//! documentation of [`super`], Numerics).

/// Values `f(0), f′(0), f(1), f′(1)` of one basis function (`′ = d/dξ`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Column {
    pub(super) f0: f64,
    pub(super) d0: f64,
    pub(super) f1: f64,
    pub(super) d1: f64,
}

/// `sinh(a)/a` (`q = a² ≥ 0`) or `sin(a)/a` (`q = −a² < 0`), accurate near `a = 0`.
fn sinhc(q: f64) -> f64 {
    let a = q.abs().sqrt();
    if a < 1e-4 {
        1.0 + q / 6.0 + q * q / 120.0
    } else if q > 0.0 {
        a.sinh() / a
    } else {
        a.sin() / a
    }
}

/// The basis pair for a root `q` of `f″ = q f` that may be positive, zero or negative, and
/// the positive factor that normalises the determinant (see module documentation, Numerics).
pub(super) fn hyperbolic_pair(q: f64) -> ([Column; 2], f64) {
    if q > 1.0 {
        let a = q.sqrt();
        let e = (-a).exp();
        (
            [
                Column {
                    f0: 1.0,
                    d0: -a,
                    f1: e,
                    d1: -a * e,
                },
                Column {
                    f0: e,
                    d0: a * e,
                    f1: 1.0,
                    d1: a,
                },
            ],
            1.0 / (a * (1.0 + e * e)),
        )
    } else {
        let a = q.abs().sqrt();
        let (ch, weight) = if q > 0.0 {
            (a.cosh(), 1.0 / a.cosh())
        } else {
            (a.cos(), 1.0)
        };
        let sh = sinhc(q);
        (
            [
                Column {
                    f0: 1.0,
                    d0: 0.0,
                    f1: ch,
                    d1: q * sh,
                },
                Column {
                    f0: 0.0,
                    d0: 1.0,
                    f1: sh,
                    d1: ch,
                },
            ],
            weight,
        )
    }
}

/// The pair `cos bξ, sin bξ` for the root `q = −b² < 0`.
pub(super) fn trigonometric_pair(b: f64) -> [Column; 2] {
    let (s, c) = b.sin_cos();
    [
        Column {
            f0: 1.0,
            d0: 0.0,
            f1: c,
            d1: -b * s,
        },
        Column {
            f0: 0.0,
            d0: b,
            f1: s,
            d1: b * c,
        },
    ]
}

/// Determinant by Gaussian elimination with row equilibration and partial pivoting.
pub(super) fn det4(mut m: [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for row in m.iter_mut() {
        let scale = row.iter().fold(0.0_f64, |acc, x| acc.max(x.abs()));
        if scale == 0.0 {
            return 0.0;
        }
        det *= scale;
        for x in row.iter_mut() {
            *x /= scale;
        }
    }
    for k in 0..4 {
        let pivot = (k..4)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        if m[pivot][k] == 0.0 {
            return 0.0;
        }
        if pivot != k {
            m.swap(pivot, k);
            det = -det;
        }
        let row_k = m[k];
        det *= row_k[k];
        for row in m.iter_mut().skip(k + 1) {
            let factor = row[k] / row_k[k];
            for (x, y) in row.iter_mut().zip(row_k.iter()).skip(k + 1) {
                *x -= factor * y;
            }
        }
    }
    det
}
