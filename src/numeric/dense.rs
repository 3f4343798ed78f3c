//! The one place that talks to the linear-algebra crate (faer).
//!
//! Dense kernels for symmetric positive-definite pencils `K x = λ M x`, with the two
//! numerical pitfalls of faer 0.24 handled here (`ARCHITECTURE.md`, numerical pitfalls):
//! - the pencil is reduced with the Cholesky factor of **K** (`L⁻¹ M L⁻ᵀ`, eigenvalues
//!   `1/ω²`), which keeps full relative accuracy in the lowest modes of fine meshes;
//! - eigenvectors come from faer's tridiagonal QR path (`recursion_threshold = usize::MAX`):
//!   its divide-and-conquer path returns wrong eigenpairs on FE matrices for n ≥ 128.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors, SelfAdjointEvdParams};
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Mat, MatRef, Par, Side};

use crate::error::{Error, Result};

/// Cholesky factor `L` of a symmetric positive-definite matrix (`A = L Lᵀ`).
pub fn cholesky_lower(a: MatRef<'_, f64>, stage: &'static str) -> Result<Mat<f64>> {
    let llt = a.llt(Side::Lower).map_err(|e| Error::NotPositiveDefinite {
        stage,
        detail: format!("{e:?}"),
    })?;
    Ok(llt.L().to_owned())
}

/// Solves `A x = b` for symmetric positive-definite `A`, overwriting `b` (n × k).
pub fn solve_spd_in_place(a: MatRef<'_, f64>, b: &mut Mat<f64>, stage: &'static str) -> Result<()> {
    let l = cholesky_lower(a, stage)?;
    solve_lower_triangular_in_place(l.as_ref(), b.as_mut(), Par::Seq);
    let lt = l.transpose();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(lt, b.as_mut(), Par::Seq);
    Ok(())
}

/// `L⁻¹ A L⁻ᵀ` for lower-triangular `L` and symmetric `A`.
pub fn congruence_inverse(l: MatRef<'_, f64>, a: MatRef<'_, f64>) -> Mat<f64> {
    let mut x = a.to_owned();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq); // X = L⁻¹ A
    let mut y = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq); // Y = L⁻¹ Aᵀ L⁻ᵀ... transposed
                                                              // y = L⁻¹ (L⁻¹ A)ᵀ = L⁻¹ A L⁻ᵀ (A symmetric); symmetrise away rounding.
    let n = y.nrows();
    for j in 0..n {
        for i in (j + 1)..n {
            let mean = 0.5 * (y[(i, j)] + y[(j, i)]);
            y[(i, j)] = mean;
            y[(j, i)] = mean;
        }
    }
    y
}

/// Eigenvalues (ascending) and, optionally, orthonormal eigenvectors (columns) of a
/// symmetric matrix; only the lower triangle is read.
pub fn symmetric_eigen(a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<f64>, Option<Mat<f64>>)> {
    let n = a.nrows();
    let params = SelfAdjointEvdParams {
        recursion_threshold: usize::MAX,
        ..faer::Auto::<f64>::auto()
    };
    let compute = if vectors {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut s = faer::diag::Diag::<f64>::zeros(n);
    let mut u = vectors.then(|| Mat::<f64>::zeros(n, n));
    let mut buffer = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
        n,
        compute,
        Par::Seq,
        params.into(),
    ));
    evd::self_adjoint_evd(
        a,
        s.as_mut(),
        u.as_mut().map(|u| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buffer),
        params.into(),
    )
    .map_err(|e| Error::Numerical {
        stage: "symmetric eigen-decomposition",
        detail: format!("{e:?}"),
    })?;
    let values = (0..n).map(|i| s[i]).collect();
    Ok((values, u))
}

/// `A x` for a dense matrix and a slice.
pub fn matvec(a: MatRef<'_, f64>, x: &[f64]) -> Vec<f64> {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)] * x[j]).sum())
        .collect()
}

/// `xᵀ A y`.
pub fn quadratic_form(a: MatRef<'_, f64>, x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(matvec(a, y)).map(|(a, b)| a * b).sum()
}
