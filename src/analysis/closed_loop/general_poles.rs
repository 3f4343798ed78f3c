//! The structured route of a loop with damping or an amplifier filter: the general-pole
//! secular equation (`crate::analysis::regularised`), its explicit eigenvectors and the
//! coordinates of an initial state.

use faer::c64;

use crate::analysis::regularised::{self, Filter, LoopData, RegularisedLoop};
use crate::error::{Error, Result};

use super::problem::*;
use super::verdict::{decide_signs, LoopStructure};

impl ClosedLoop {
    /// The structured route of a loop with damping or an amplifier filter: certified
    /// roots of the general secular equation and explicit eigenvectors
    /// ([`crate::analysis::regularised`]), O(N²) per gain.
    pub(super) fn solve_regularised(
        problem: &LoopProblem,
        certified: bool,
        hint: Option<(&[regularised::PoleRoot], f64)>,
    ) -> Result<Self> {
        let gain = problem.gain;
        use rayon::prelude::*;
        // The structured routes solve the rank-one loop of one channel.
        let omegas = problem.plant.omegas.clone();
        let channel = problem.channel(0);
        let modal_feedback = &channel.modal_feedback;
        let g = channel.damping();
        let data = loop_data(problem, modal_feedback, g)?;
        let solved = regularised::solve(data, certified, hint)?;
        let count = solved.roots.len();
        let eigenvalues: Vec<c64> = (0..count).map(|k| solved.eigenvalue(k)).collect();
        let state_norm = regularised_state_norm(&solved.data);
        let diagnose = |k: usize| -> (f64, f64) {
            let (_, condition, vv) = solved.coordinate(k, &[]);
            (solved.residual(k, vv) / state_norm, condition)
        };
        let diagnostics: Vec<(f64, f64)> = if !certified {
            vec![(0.0, f64::NAN); count]
        } else if count >= 256 {
            (0..count).into_par_iter().map(diagnose).collect()
        } else {
            (0..count).map(diagnose).collect()
        };
        let eigen_residual = diagnostics.iter().map(|d| d.0).fold(0.0, f64::max);
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: regularised::STAGE,
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        let exact: Vec<bool> = solved
            .roots
            .iter()
            .zip(&eigenvalues)
            .map(|(r, l)| r.exact && l.re == 0.0)
            .collect();
        let error_bounds: Vec<f64> = (0..count).map(|k| solved.error_bound(k)).collect();
        let sign_bounds: Vec<f64> = (0..count).map(|k| solved.real_part_bound(k)).collect();
        let structure = LoopStructure::of(problem, std::slice::from_ref(&channel));
        let verdict = decide_signs(&eigenvalues, &sign_bounds, &exact, structure, gain)?;
        let spectrum = Spectrum::of_structured_route(
            eigenvalues,
            (error_bounds, sign_bounds),
            &diagnostics,
            verdict,
            state_norm,
            certified,
        );
        let (solution, channels) = (Solution::Regularised(solved), vec![channel]);
        Ok(ClosedLoop::from_parts(
            problem, omegas, channels, spectrum, solution,
        ))
    }

    pub(super) fn regularised_coordinates(
        &self,
        solved: &RegularisedLoop,
        z0: &[f64],
    ) -> (ModalCoordinates, f64) {
        use rayon::prelude::*;
        let count = solved.roots.len();
        let coordinate = |k: usize| -> c64 {
            if self.eigenvalues[k].im < 0.0 {
                return c64::new(0.0, 0.0);
            }
            solved.coordinate(k, z0).0
        };
        let weights: Vec<c64> = if count >= 256 {
            (0..count).into_par_iter().map(coordinate).collect()
        } else {
            (0..count).map(coordinate).collect()
        };
        let coordinates = ModalCoordinates {
            weights,
            extra: Vec::new(),
            z0: z0.to_vec(),
        };
        let error = self.initial_value_error(z0, &coordinates);
        (coordinates, error)
    }
}

/// The regularised loop's data from the problem's plant modes and added states, feedback
/// row `s` and `g = G J1²`.
pub(super) fn loop_data(problem: &LoopProblem, feedback: &[f64], g: f64) -> Result<LoopData> {
    let plant = problem.plant;
    let filter = problem
        .feedback
        .added_states
        .as_ref()
        .map(Filter::of_states);
    LoopData::new(
        plant.omegas.clone(),
        plant.damping_ratios.clone(),
        plant.channels[0].actuator.clone(),
        feedback.to_vec(),
        g,
        filter,
    )
}

/// `‖A‖_F` of the regularised loop's state matrix ([`regularised_state_matrix`]).
pub(super) fn regularised_state_norm(data: &LoopData) -> f64 {
    let n = data.modes();
    let g = data.g;
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let (b, s) = (norm(&data.actuator), norm(&data.feedback));
    let mut sum: f64 = (0..n)
        .map(|k| {
            let w = data.omegas[k];
            2.0 * w * w + (2.0 * data.zetas[k] * w).powi(2)
        })
        .sum();
    match &data.filter {
        None => sum += (g * b * s).powi(2),
        Some(f) => {
            let sigma = data.filter_scale();
            sum += sigma * sigma * (b * b + s * s);
            let w = f.cutoff;
            sum += if f.order == 1 { w * w } else { 4.0 * w * w };
        }
    }
    sum.sqrt()
}
