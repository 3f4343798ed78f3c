//! Modal analysis: `K x = ω² M x`, lowest modes first.
//!
//! The pencil is reduced with the Cholesky factor of `K = L Lᵀ`:
//!
//! ```text
//! C = L⁻¹ M L⁻ᵀ,   C y = μ y,   μ = 1/ω²,   x = L⁻ᵀ y / √μ   (xᵀ M x = 1)
//! ```
//!
//! so that the lowest frequencies (the largest `μ`) keep full relative accuracy on fine
//! meshes (`ARCHITECTURE.md`, numerical pitfalls).

use faer::Mat;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::linalg;
use crate::model::Model;

/// Backward error `‖C y − μ y‖ / ‖C‖₂` above which an eigenpair is rejected: a few hundred
/// units of round-off for the sizes used here. (faer's divide-and-conquer failure mode gave
/// 5e-4, `ARCHITECTURE.md`, numerical pitfalls.)
const RESIDUAL_TOLERANCE: f64 = 1e-11;

/// Natural frequencies and mode shapes.
#[derive(Debug, Clone, Serialize)]
pub struct ModalResult {
    /// Natural frequencies `f = ω/2π` (Hz), all `2n`, ascending.
    pub frequencies_hz: Vec<f64>,
    /// Angular frequencies `ω` (rad/s), all `2n`, ascending.
    pub angular_frequencies: Vec<f64>,
    /// Mass-normalised mode shapes of the lowest `shapes` modes, one `Vec` of `2n` DOFs per
    /// mode: `xᵀ M x = 1`, sign chosen so that the tip deflection is ≥ 0.
    pub mode_shapes: Vec<Vec<f64>>,
    /// Largest backward error `‖C y − μ y‖ / ‖C‖₂` of the returned mode shapes in the
    /// reduced problem `C = L⁻¹ M L⁻ᵀ` (0 when no shapes were computed).
    pub max_residual: f64,
}

/// Computes all natural frequencies and the lowest `shapes` mass-normalised mode shapes.
///
/// Without mode shapes (`shapes == 0`) the banded route (`src/banded.rs`, crate-private) is used
/// (O(n² b), the same K-Cholesky reduction done in band storage); with shapes, the dense
/// route below.
pub fn modal(model: &Model, shapes: usize) -> Result<ModalResult> {
    let n = model.dofs();
    let shapes = shapes.min(n);
    if shapes == 0 {
        let lambdas = crate::banded::banded_generalized_eigenvalues(
            model.stiffness.as_ref(),
            model.mass.as_ref(),
            crate::model::HALF_BANDWIDTH,
        )
        .map_err(|detail| Error::Numerical {
            stage: "modal analysis (banded)",
            detail,
        })?;
        if lambdas.first().is_some_and(|l| *l <= 0.0) {
            return Err(Error::Numerical {
                stage: "modal analysis (banded)",
                detail: format!("non-positive eigenvalue {}", lambdas[0]),
            });
        }
        let angular_frequencies: Vec<f64> = lambdas.iter().map(|l| l.sqrt()).collect();
        return Ok(ModalResult {
            frequencies_hz: angular_frequencies
                .iter()
                .map(|w| w / (2.0 * std::f64::consts::PI))
                .collect(),
            angular_frequencies,
            mode_shapes: Vec::new(),
            max_residual: 0.0,
        });
    }
    let l = linalg::cholesky_lower(model.stiffness.as_ref(), "modal analysis (K)")?;
    let c = linalg::congruence_inverse(l.as_ref(), model.mass.as_ref());
    let (mu, vectors) = linalg::symmetric_eigen(c.as_ref(), shapes > 0)?;
    // μ ascending ⇒ ω descending: walk from the end.
    if mu[0] <= 0.0 {
        return Err(Error::Numerical {
            stage: "modal analysis",
            detail: format!("non-positive eigenvalue μ = {} of L⁻¹ M L⁻ᵀ", mu[0]),
        });
    }
    let angular_frequencies: Vec<f64> = mu.iter().rev().map(|m| 1.0 / m.sqrt()).collect();
    let frequencies_hz = angular_frequencies
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect();
    let mut mode_shapes = Vec::with_capacity(shapes);
    let mut max_residual: f64 = 0.0;
    if let Some(y) = vectors {
        let cols: Vec<usize> = (0..shapes).map(|k| n - 1 - k).collect();
        let mut x = Mat::<f64>::from_fn(n, shapes, |i, k| y[(i, cols[k])]);
        // x = L⁻ᵀ y
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            l.transpose(),
            x.as_mut(),
            faer::Par::Seq,
        );
        for (k, &col) in cols.iter().enumerate() {
            let scale = 1.0 / mu[col].sqrt();
            let mut shape: Vec<f64> = (0..n).map(|i| x[(i, k)] * scale).collect();
            let tip = shape[n - 2];
            let reference = if tip.abs() > 1e-12 * norm(&shape) {
                tip
            } else {
                *shape
                    .iter()
                    .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                    .unwrap_or(&1.0)
            };
            if reference < 0.0 {
                shape.iter_mut().for_each(|v| *v = -*v);
            }
            let yk: Vec<f64> = (0..n).map(|i| y[(i, col)]).collect();
            let cy = linalg::matvec(c.as_ref(), &yk);
            let residual: Vec<f64> = cy.iter().zip(&yk).map(|(a, b)| a - mu[col] * b).collect();
            max_residual = max_residual.max(norm(&residual) / mu[n - 1]);
            mode_shapes.push(shape);
        }
        if max_residual > RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: "modal analysis",
                residual: max_residual,
                tolerance: RESIDUAL_TOLERANCE,
            });
        }
    }
    Ok(ModalResult {
        frequencies_hz,
        angular_frequencies,
        mode_shapes,
        max_residual,
    })
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}
