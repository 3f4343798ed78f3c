//! The dense route: faer's eigen-decomposition of the state matrix, first-order error
//! bounds `4 κ η`, and the coordinates of an initial state.

use faer::linalg::solvers::DenseSolveCore;
use faer::{c64, Mat};

use crate::error::{Error, Result};

use super::problem::*;
use super::state_matrix::state_matrix;
use super::verdict::{decide_signs, LoopStructure};

/// Safety factor on the first-order eigenvalue error bound `κₖ ηₖ` of the dense route (it
/// covers the second-order term and the rounding in the residual and in `V⁻¹`).
pub(super) const ERROR_BOUND_SAFETY: f64 = 4.0;

impl ClosedLoop {
    /// The dense route: eigen-decomposition of the 2N × 2N state matrix.
    pub(super) fn solve_dense(problem: &LoopProblem) -> Result<Self> {
        let (plant, gain) = (problem.plant, problem.gain);
        let n_modes = plant.omegas.len();
        let omegas = plant.omegas.clone();
        let channels = problem.loop_channels();
        let state_matrix = state_matrix(problem, &channels);
        let size = state_matrix.nrows();
        let eigen =
            faer::linalg::solvers::Eigen::new_from_real(state_matrix.as_ref()).map_err(|e| {
                Error::Numerical {
                    stage: "closed-loop eigen-decomposition",
                    detail: format!("{e:?}"),
                }
            })?;
        let eigenvectors = eigen.U().to_owned();
        let eigenvalues: Vec<c64> = (0..size).map(|k| eigen.S()[k]).collect();
        let state_norm = state_matrix.norm_l2();
        // One channel on the paper's ideal plant: the residuals from the rank-one structure.
        let rank_one = match &channels[..] {
            [c] if !problem.regularised() => {
                Some((&c.modal_actuator[..], &c.modal_feedback[..], c.damping()))
            }
            _ => None,
        };
        let (backward_errors, eigen_residual) = backward_errors(
            &state_matrix,
            &eigenvectors,
            &eigenvalues,
            &omegas,
            rank_one,
        );
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: "closed-loop eigen-decomposition",
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        // Left eigenvectors and first-order error bounds: |δλ| ≤ κ η.
        let structure = LoopStructure::of(problem, &channels);
        let floor = size as f64 * f64::EPSILON * state_norm;
        let (left_eigenvectors, conditions) =
            condition_numbers(&eigenvectors, n_modes, structure.symmetric_damping);
        let error_bounds: Vec<f64> = conditions
            .iter()
            .zip(&backward_errors)
            .map(|(condition, eta)| ERROR_BOUND_SAFETY * condition * eta.max(floor))
            .collect();
        if error_bounds.iter().any(|b| !b.is_finite()) {
            return Err(Error::Defective {
                stage: "closed-loop eigen-decomposition",
                detail: format!("eigenvalue condition numbers are not finite at G = {gain:e}"),
            });
        }
        let (signs, basis) = decide_signs(
            &eigenvalues,
            &error_bounds,
            &vec![false; size],
            structure,
            gain,
        )?;
        let spectrum = Spectrum {
            eigenvalues,
            real_part_bounds: error_bounds.clone(),
            error_bounds,
            condition_numbers: conditions,
            signs,
            basis,
            eigen_residual,
            state_norm,
            certified: true,
        };
        let solution = Solution::Dense(DenseLoop {
            state_matrix,
            eigenvectors,
            left_eigenvectors,
        });
        Ok(ClosedLoop::from_parts(
            problem, omegas, channels, spectrum, solution,
        ))
    }

    pub(super) fn dense_coordinates(
        &self,
        dense: &DenseLoop,
        z0: &[f64],
    ) -> (ModalCoordinates, f64) {
        use faer::linalg::solvers::Solve;
        let size = z0.len();
        let vectors = &dense.eigenvectors;
        let c: Vec<c64> = match &dense.left_eigenvectors {
            Some(inverse) => (0..size)
                .map(|k| (0..size).map(|i| inverse[(k, i)] * z0[i]).sum())
                .collect(),
            None => {
                let mut rhs = Mat::<c64>::from_fn(size, 1, |i, _| c64::new(z0[i], 0.0));
                vectors.partial_piv_lu().solve_in_place(rhs.as_mut());
                (0..size).map(|i| rhs[(i, 0)]).collect()
            }
        };
        let mut error = 0.0;
        for i in 0..size {
            let mut v = c64::new(0.0, 0.0);
            for k in 0..size {
                v += vectors[(i, k)] * c[k];
            }
            error += (v - c64::new(z0[i], 0.0)).norm_sqr();
        }
        let norm = z0.iter().map(|x| x * x).sum::<f64>().sqrt();
        let coordinates = ModalCoordinates {
            weights: c,
            extra: Vec::new(),
            z0: z0.to_vec(),
        };
        (coordinates, error.sqrt() / norm.max(f64::MIN_POSITIVE))
    }
}

/// The backward error `ηₖ = ‖A vₖ − λₖ vₖ‖/‖vₖ‖` of every eigenpair and the largest
/// relative residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`: from the product `A V` (O(N³), as the
/// decomposition), or with the structure of the rank-one loop (`rank_one` = `(b, s, g)`:
/// diagonal blocks `Ω` and the rank-one `Ĉ`, O(N²)).
fn backward_errors(
    state_matrix: &Mat<f64>,
    eigenvectors: &Mat<c64>,
    eigenvalues: &[c64],
    omegas: &[f64],
    rank_one: Option<(&[f64], &[f64], f64)>,
) -> (Vec<f64>, f64) {
    let size = state_matrix.nrows();
    let n_modes = omegas.len();
    let state_norm = state_matrix.norm_l2();
    // Residuals with the structure of A (diagonal blocks Ω and rank-one Ĉ): O(N²);
    // for a regularised loop, from the product A V (O(N³), as the decomposition).
    let mut eigen_residual: f64 = 0.0;
    let mut backward_errors = vec![0.0; size];
    if rank_one.is_none() {
        let complex = Mat::<c64>::from_fn(size, size, |i, j| c64::new(state_matrix[(i, j)], 0.0));
        let product = &complex * eigenvectors;
        for k in 0..size {
            let (mut residual, mut norm_v) = (0.0, 0.0);
            for i in 0..size {
                residual += (product[(i, k)] - eigenvectors[(i, k)] * eigenvalues[k]).norm_sqr();
                norm_v += eigenvectors[(i, k)].norm_sqr();
            }
            backward_errors[k] = residual.sqrt() / norm_v.sqrt();
            eigen_residual = eigen_residual.max(residual.sqrt() / (state_norm * norm_v.sqrt()));
        }
    }
    let Some((modal_actuator, modal_feedback, damping)) = rank_one else {
        return (backward_errors, eigen_residual);
    };
    for k in 0..size {
        let v = |i: usize| eigenvectors[(i, k)];
        let sy: c64 = (0..n_modes)
            .map(|j| v(n_modes + j) * modal_feedback[j])
            .sum();
        let mut residual = 0.0;
        let mut norm_v = 0.0;
        for i in 0..n_modes {
            let top = v(n_modes + i) * omegas[i] - eigenvalues[k] * v(i);
            let bottom = -v(i) * omegas[i]
                - sy * (damping * modal_actuator[i])
                - eigenvalues[k] * v(n_modes + i);
            residual += top.norm_sqr() + bottom.norm_sqr();
            norm_v += v(i).norm_sqr() + v(n_modes + i).norm_sqr();
        }
        backward_errors[k] = residual.sqrt() / norm_v.sqrt();
        eigen_residual = eigen_residual.max(residual.sqrt() / (state_norm * norm_v.sqrt()));
    }
    (backward_errors, eigen_residual)
}

/// The left eigenvectors (`V⁻¹`, or `None` when they follow from the right ones) and the
/// eigenvalue condition numbers `κₖ = ‖yₖ‖‖vₖ‖/|yₖᴴvₖ|`.
fn condition_numbers(
    eigenvectors: &Mat<c64>,
    n_modes: usize,
    symmetric_damping: bool,
) -> (Option<Mat<c64>>, Vec<f64>) {
    let size = eigenvectors.nrows();
    if symmetric_damping {
        // Aᵀ = P A P with P = diag(I, −I) when Ĉ is symmetric, so the left eigenvector
        // of λ is y = P v̄ and κ = ‖v‖² / |vᵀ P v|: O(N) per eigenvalue, no inverse.
        let conditions = (0..size)
            .map(|k| {
                let (mut xx, mut xpx) = (0.0, c64::new(0.0, 0.0));
                for i in 0..size {
                    let x = eigenvectors[(i, k)];
                    xx += x.norm_sqr();
                    xpx += if i < n_modes { x * x } else { -(x * x) };
                }
                xx / xpx.norm()
            })
            .collect::<Vec<f64>>();
        (None, conditions)
    } else {
        let inverse = eigenvectors.partial_piv_lu().inverse();
        let conditions = (0..size)
            .map(|k| {
                let (mut xx, mut yy, mut yx) = (0.0, 0.0, c64::new(0.0, 0.0));
                for i in 0..size {
                    xx += eigenvectors[(i, k)].norm_sqr();
                    yy += inverse[(k, i)].norm_sqr();
                    yx += inverse[(k, i)] * eigenvectors[(i, k)];
                }
                (xx * yy).sqrt() / yx.norm()
            })
            .collect::<Vec<f64>>();
        (Some(inverse), conditions)
    }
}
