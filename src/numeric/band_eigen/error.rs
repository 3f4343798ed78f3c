//! The errors of the banded eigenvalue route.

/// Why the banded eigenvalues failed; its message is the one the errors of the analyses
/// carry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BandEigenError {
    /// The matrices' shapes do not match (or the stiffness matrix is not square).
    #[error("{}", shape_message(*stiffness, *mass))]
    Shape {
        /// Rows and columns of the stiffness matrix.
        stiffness: (usize, usize),
        /// Rows and columns of the mass matrix.
        mass: (usize, usize),
    },
    /// A Cholesky pivot of the stiffness matrix is not positive.
    #[error("stiffness matrix is not positive definite (Cholesky pivot {index} is {pivot:e})")]
    NotPositiveDefinite {
        /// The pivot's index.
        index: usize,
        /// Its value.
        pivot: f64,
    },
    /// The band reduction produced a non-finite entry.
    #[error("non-finite entries after the band reduction (is the mass matrix finite?)")]
    NonFinite,
    /// The tridiagonal QR ran out of iterations.
    #[error(
        "tridiagonal QR did not converge ({unconverged} off-diagonal entries left after \
         {iterations} iterations)"
    )]
    NoConvergence {
        /// Off-diagonal entries left.
        unconverged: usize,
        /// Iterations made.
        iterations: usize,
    },
}

pub(super) fn shape_message(stiffness: (usize, usize), mass: (usize, usize)) -> String {
    let (n, columns) = stiffness;
    if columns != n {
        format!("stiffness matrix is not square ({n} × {columns})")
    } else {
        format!(
            "mass matrix is {} × {}, stiffness matrix is {n} × {n}",
            mass.0, mass.1
        )
    }
}
