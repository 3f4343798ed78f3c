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
use crate::model::Model;
use crate::numeric::dense;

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
///
/// A mechanism (a beam whose supports and springs leave `r` rigid-body motions free,
/// [`Model::rigid_body_modes`]) has `K` singular: the pencil is shifted, `K + σM` with
/// `σ = 100 EI/(I1 L⁴)` of the reference section (the scale of the lowest elastic `ω²`), and
/// the `r` lowest frequencies, which the shift leaves at round-off level, are reported as
/// exactly 0.
pub fn modal(model: &Model, shapes: usize) -> Result<ModalResult> {
    let rigid = model.rigid_body_modes();
    if rigid == 0 {
        return modal_of(model, shapes, model.stiffness.as_ref(), 0.0);
    }
    let s = &model.section;
    let shift = 100.0 * s.bending_stiffness / (s.mass_per_length * model.length.powi(4));
    let shifted = &model.stiffness + &model.mass * faer::Scale(shift);
    let mut result = modal_of(model, shapes, shifted.as_ref(), shift)?;
    for k in 0..rigid.min(result.angular_frequencies.len()) {
        let omega = result.angular_frequencies[k];
        if omega.is_nan() || omega * omega > 1e-6 * shift {
            return Err(Error::Numerical {
                stage: "modal analysis (shifted, rigid-body modes)",
                detail: format!(
                    "the supports leave {rigid} rigid-body modes, but mode {} has ω² = {:e} \
                     (1/s²), not round-off against the shift {shift:e}",
                    k + 1,
                    omega * omega
                ),
            });
        }
        result.angular_frequencies[k] = 0.0;
        result.frequencies_hz[k] = 0.0;
    }
    Ok(result)
}

/// [`modal`] of the pencil `(stiffness, M)` with `stiffness = K + shift M`: the reported
/// `ω² = λ − shift` (`|ω|` of a round-off negative value).
fn modal_of(
    model: &Model,
    shapes: usize,
    stiffness: faer::MatRef<'_, f64>,
    shift: f64,
) -> Result<ModalResult> {
    let n = model.dofs();
    let shapes = shapes.min(n);
    let omega = |lambda: f64| (lambda - shift).abs().sqrt();
    if shapes == 0 {
        let lambdas = crate::numeric::band_eigen::banded_generalized_eigenvalues(
            stiffness,
            model.mass.as_ref(),
            crate::model::HALF_BANDWIDTH,
        )
        .map_err(|e| Error::Numerical {
            stage: "modal analysis (banded)",
            detail: e.to_string(),
        })?;
        if lambdas.first().is_some_and(|l| *l <= 0.0) {
            return Err(Error::Numerical {
                stage: "modal analysis (banded)",
                detail: format!("non-positive eigenvalue {}", lambdas[0]),
            });
        }
        let angular_frequencies: Vec<f64> = lambdas.iter().map(|l| omega(*l)).collect();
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
    let l = dense::cholesky_lower(stiffness, "modal analysis (K)")?;
    let c = dense::congruence_inverse(l.as_ref(), model.mass.as_ref());
    let (mu, vectors) = dense::symmetric_eigen(c.as_ref(), shapes > 0)?;
    // μ ascending ⇒ ω descending: walk from the end.
    if mu[0] <= 0.0 {
        return Err(Error::Numerical {
            stage: "modal analysis",
            detail: format!("non-positive eigenvalue μ = {} of L⁻¹ M L⁻ᵀ", mu[0]),
        });
    }
    let angular_frequencies: Vec<f64> = mu
        .iter()
        .rev()
        .map(|m| {
            if shift == 0.0 {
                1.0 / m.sqrt()
            } else {
                omega(1.0 / m)
            }
        })
        .collect();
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
            let tip = crate::model::dot(&model.tip_deflection_row, &shape);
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
            let cy = dense::matvec(c.as_ref(), &yk);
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
