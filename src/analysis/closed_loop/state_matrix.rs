//! The state matrices `A` the dense route decomposes: the plant block, the damping block
//! of the channels, the filter states (and the regularised loop's, its check).

use faer::Mat;

use crate::analysis::regularised::LoopData;

use super::problem::{LoopChannel, LoopProblem};

/// The dense route's state matrix `A = [[0, Ω], [−Ω, −2ζΩ − Σ_j g_j b_j s_jᵀ]]` of a loop
/// of m ≥ 1 channels; with states added by the feedback path
/// ([`crate::control::AddedStates`]), channel `j`'s states `x_j` follow the plant's (for
/// one channel the same as [`regularised_state_matrix`]): `q″ ∋ σ_j b_j x_{j,1}`, the
/// last state driven by `−σ_j s_jᵀq′`, the block `A_f` on the diagonal.
pub(super) fn state_matrix(problem: &LoopProblem, channels: &[LoopChannel]) -> Mat<f64> {
    let plant = problem.plant;
    let n = plant.omegas.len();
    let order = problem.feedback.states_per_channel();
    let size = 2 * n + channels.len() * order;
    let mut a = plant_state_block(size, &plant.omegas, &plant.damping_ratios);
    if let Some(states) = &problem.feedback.added_states {
        for (j, c) in channels.iter().enumerate() {
            let sigma = c.filter_scale(states);
            let first = 2 * n + j * order;
            let last = first + order - 1;
            for k in 0..n {
                a[(n + k, first)] = sigma * c.modal_actuator[k];
                a[(last, n + k)] = -sigma * c.modal_feedback[k];
            }
            for r in 0..order {
                for s in 0..order {
                    a[(first + r, first + s)] = states.entry(r, s);
                }
            }
        }
        return a;
    }
    for c in channels {
        let g = c.damping();
        for i in 0..n {
            for j in 0..n {
                a[(n + i, n + j)] -= g * c.modal_actuator[i] * c.modal_feedback[j];
            }
        }
    }
    a
}

/// A `size × size` state matrix holding the plant's block of `z = [Ω q; q′; …]`:
/// `[[0, Ω], [−Ω, −2ζΩ]]` in its first `2N` rows and columns, zeros elsewhere.
pub(crate) fn plant_state_block(size: usize, omegas: &[f64], zetas: &[f64]) -> Mat<f64> {
    let n = omegas.len();
    let mut a = Mat::<f64>::zeros(size, size);
    for k in 0..n {
        let w = omegas[k];
        a[(k, n + k)] = w;
        a[(n + k, k)] = -w;
        a[(n + k, n + k)] = -2.0 * zetas[k] * w;
    }
    a
}

/// The regularised loop's state matrix `A` (M × M, [`crate::analysis::regularised`]):
/// the dense route's check of the structured one.
pub fn regularised_state_matrix(data: &LoopData) -> Mat<f64> {
    let n = data.modes();
    let mut a = plant_state_block(data.state_size(), &data.omegas, &data.zetas);
    match &data.filter {
        None => {
            for i in 0..n {
                for j in 0..n {
                    a[(n + i, n + j)] -= data.g * data.actuator[i] * data.feedback[j];
                }
            }
        }
        Some(f) => {
            let sigma = data.filter_scale();
            let last = 2 * n + f.count() - 1;
            for k in 0..n {
                a[(n + k, 2 * n)] = sigma * data.actuator[k];
                a[(last, n + k)] = -sigma * data.feedback[k];
            }
            let w = f.cutoff;
            if f.order == 1 {
                a[(2 * n, 2 * n)] = -w;
            } else {
                a[(2 * n, 2 * n + 1)] = w;
                a[(2 * n + 1, 2 * n)] = -w;
                a[(2 * n + 1, 2 * n + 1)] = -std::f64::consts::SQRT_2 * w;
            }
        }
    }
    a
}
