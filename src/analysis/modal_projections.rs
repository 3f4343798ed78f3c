//! Natural frequencies and modal projections `φ_kᵀ r` of *all* modes onto a few fixed rows
//! `r`, in `O(n² b)` time and `O(n (b + rows))` memory, without mode shapes.
//!
//! The closed loop needs, per mode `k`, only `ω_k` and a handful of projections (actuator
//! vector, output rows) of the mass-normalised mode shape `φ_k`. The dense route
//! ([`crate::analysis::modal::modal`] with shapes) computes all of `Φ` (`O(n³)`, `n²`
//! storage). Here:
//!
//! ```text
//! 1. λ_k = ω_k², all k, from the banded reduction (crate::numeric::band_eigen, O(n² b))
//! 2. per mode (or cluster of close modes): inverse iteration on the band matrix K − σ M,
//!    σ = λ_k, with the banded LU with partial pivoting of crate::numeric::band_lu (O(n b²) per
//!    factorisation, O(n b) per solve), deterministic pseudo-random start vector,
//!    M-normalisation x ← y / √(yᵀ M y) after every solve
//! 3. eigenvalue refinement, residual check, sign convention, projections r · x;
//!    the vector is discarded
//! ```
//!
//! # Eigenvalue refinement (the rule)
//!
//! The banded eigenvalue `λ_k` has a relative error `≈ ε λ_k / λ_1` (`crate::numeric::band_eigen`): full
//! accuracy for the lowest modes, poor for the highest. The Rayleigh quotient
//! `θ = xᵀ K x / xᵀ M x` of the converged vector is accurate to second order in the vector
//! error, but the rounding of `xᵀ K x` is `≈ ε |x|ᵀ|K||x|`, a large relative error for the
//! low modes, whose bending energy is a cancellation of large element terms. Per mode both
//! bounds are evaluated,
//!
//! ```text
//! banded:            β_band = ε λ_k / λ_1 + ε
//! Rayleigh quotient: β_RQ   = (2b + 1) ε (|x|ᵀ|K||x| / xᵀ K x + |x|ᵀ|M||x| / xᵀ M x)
//! ```
//!
//! and the Rayleigh quotient is taken iff `β_RQ < β_band` (the high modes). Its error is
//! second order in the vector error, and the vector converges with the fixed shift
//! `σ = λ_k` because the shift error is normally small against the gap, so the shift
//! is not updated (one factorisation per mode); only when the vector still changes
//! by more than `SLOW` after the second solve does the iteration continue with the Rayleigh
//! quotient as shift (Rayleigh-quotient iteration, kept inside the mode's interval). A refined
//! value must stay within half the gap to the neighbouring banded eigenvalues, otherwise the
//! iteration has locked onto a neighbour: the mode and its neighbours are recomputed as a
//! cluster (pass 2), and an error is returned if a cluster's Ritz value still misses.
//!
//! # Clusters (two passes)
//!
//! Pass 1 computes every mode on its own, except groups of banded eigenvalues relatively
//! closer than `CLUSTER_RELATIVE` (exactly multiple eigenvalues come out of the banded route
//! a few rounding errors apart), which are computed as clusters. A mode whose shift error
//! is not small against its gap converges slowly and switches to Rayleigh-quotient shifts.
//! Pass 2 then looks at the *refined* eigenvalues and their bounds `error_k` (`β λ` of the
//! chosen estimate): neighbours with
//! `θ_k − θ_{k−1} ≤ CLUSTER_FACTOR (error_k + error_{k−1}) + CLUSTER_RELATIVE θ_k`, and the
//! two neighbours of a mode whose iteration left its interval, are recomputed together as
//! a cluster. (A first version grouped by the a-priori bounds of the banded eigenvalues; at
//! 10 000 elements these are so pessimistic, `ε λ/λ_1 ≈ 2e-5` relative against observed
//! errors of at most 4 % of that, that the upper spectrum became one cluster of thousands
//! of modes.)
//!
//! A cluster is computed as in LAPACK DSTEIN: fixed shifts (the banded eigenvalues, made
//! distinct by at least `10 ε |σ|`), each vector M-orthogonalised (twice, classical
//! Gram–Schmidt) against the previous vectors of the cluster after every solve; a
//! Rayleigh–Ritz step on the cluster (`Xᵀ K X`, `Xᵀ M X = I`) then separates the individual
//! eigenpairs. Only the vectors of the current cluster are stored (memory `O(n (b + rows +
//! largest cluster))`).

//! # Residual check
//!
//! Every pair is checked by `‖(K − ω_k² M) x_k‖₂ / (‖K‖∞ ‖x_k‖₂)` against
//! [`RESIDUAL_TOLERANCE`]; a larger residual is an [`Error::Numerical`].
//!
//! Only the band (half-bandwidth [`HALF_BANDWIDTH`]) of the model's `K` and `M` is read.

use crate::error::{Error, Quantity, Result};
use crate::model::{Model, HALF_BANDWIDTH};
pub(crate) use crate::numeric::inverse_iteration::Stats;
pub use crate::numeric::inverse_iteration::{ModalProjections, RESIDUAL_TOLERANCE};

/// Computes `ω_k` and `φ_kᵀ rows[r]` for every mode `k` (see the module documentation).
///
/// Errors: a row whose length is not the number of DOFs ([`Error::Invalid`]); any
/// numerical failure, a residual above [`RESIDUAL_TOLERANCE`] or a mode that cannot be
/// separated from its neighbours ([`Error::Numerical`]).
pub fn modal_projections(model: &Model, rows: &[&[f64]]) -> Result<ModalProjections> {
    modal_projections_with_stats(model, rows).map(|(p, _)| p)
}

pub(crate) fn modal_projections_with_stats(
    model: &Model,
    rows: &[&[f64]],
) -> Result<(ModalProjections, Stats)> {
    let n = model.dofs();
    for (r, row) in rows.iter().enumerate() {
        if row.len() != n {
            return Err(Error::invalid(
                Quantity::ProjectionRow { index: r },
                format!("has {} entries, the model has {n} DOFs", row.len()),
            ));
        }
        if row.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                Quantity::ProjectionRow { index: r },
                "has a non-finite entry",
            ));
        }
    }
    let b = HALF_BANDWIDTH.min(n.saturating_sub(1));
    crate::numeric::inverse_iteration::band_projections(
        model.stiffness.as_ref(),
        model.mass.as_ref(),
        b,
        rows,
    )
}

#[cfg(test)]
mod tests;
