//! The structured route of the undamped loop: certified roots of the secular equation
//! (`crate::numeric::secular`), their residuals and condition numbers from the explicit
//! eigenvectors, and the residue factors of an initial state.

use faer::c64;

use crate::error::{Error, Result};
use crate::numeric::secular::{self, secular_roots_with, Root, SecularRoots};

use super::problem::*;
use super::verdict::{decide_signs, LoopStructure};

impl ClosedLoop {
    /// The structured route: certified roots of the secular equation, and per root its
    /// residual and condition number from the explicit eigenvectors
    /// `v = [−Ω D⁻¹ b; −λ D⁻¹ b]`, `y = [Ω D⁻¹ s; −λ D⁻¹ s]` (`D = diag(λ² + ωₖ²)`):
    /// `A v − λ v = [0; b f(λ)]`, `yᵀ v = −f′(λ)/g`.
    pub(super) fn solve_structured(
        problem: &LoopProblem,
        certified: bool,
        hint: Option<(&[Root], f64)>,
    ) -> Result<Self> {
        let gain = problem.gain;
        use rayon::prelude::*;
        // The structured routes solve the rank-one loop of one channel.
        let omegas = problem.plant.omegas.clone();
        let channel = problem.channel(0);
        let (modal_actuator, modal_feedback) = (&channel.modal_actuator, &channel.modal_feedback);
        let damping = channel.damping();
        let found = secular_roots_with(
            &omegas,
            modal_actuator,
            modal_feedback,
            damping,
            certified,
            hint,
        );
        let SecularRoots { roots, radii, .. } = found?;
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (b_norm, s_norm) = (norm(modal_actuator), norm(modal_feedback));
        let state_norm = (2.0 * omegas.iter().map(|w| w * w).sum::<f64>()
            + (damping * b_norm * s_norm).powi(2))
        .sqrt();
        let diagnose = |root: &Root| -> (f64, f64) {
            if root.deflated {
                return (0.0, 1.0);
            }
            let lambda = root.value();
            let l2 = lambda.norm_sqr();
            let e = root.square_offset();
            let (mut vv, mut yy) = (0.0, 0.0);
            let mut sum = c64::new(0.0, 0.0);
            let mut derivative = c64::new(0.0, 0.0);
            for k in 0..omegas.len() {
                let (b, s) = (modal_actuator[k], modal_feedback[k]);
                if b == 0.0 && s == 0.0 {
                    continue;
                }
                let d = root.square_plus(e, omegas[k]);
                let inv = fast_inverse(d);
                let size = (l2 + omegas[k] * omegas[k]) * inv.norm_sqr();
                vv += b * b * size;
                yy += s * s * size;
                let t = inv * (damping * b * s);
                sum += t;
                derivative += t - t * inv * lambda * lambda * 2.0;
            }
            let f = c64::new(1.0, 0.0) + lambda * sum;
            let residual = b_norm * f.norm() / (state_norm * vv.sqrt());
            let condition = (vv * yy).sqrt() * damping / derivative.norm();
            (residual, condition)
        };
        let diagnostics: Vec<(f64, f64)> = if !certified {
            vec![(0.0, f64::NAN); roots.len()]
        } else if roots.len() >= 256 {
            roots.par_iter().map(diagnose).collect()
        } else {
            roots.iter().map(diagnose).collect()
        };
        let eigen_residual = diagnostics.iter().map(|d| d.0).fold(0.0, f64::max);
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: "closed-loop eigenvalues (secular equation)",
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        let eigenvalues: Vec<c64> = roots.iter().map(Root::value).collect();
        let deflated: Vec<bool> = roots.iter().map(|r| r.deflated).collect();
        let structure = LoopStructure::of(problem, std::slice::from_ref(&channel));
        let verdict = decide_signs(&eigenvalues, &radii, &deflated, structure, gain)?;
        let spectrum = Spectrum::of_structured_route(
            eigenvalues,
            (radii.clone(), radii),
            &diagnostics,
            verdict,
            state_norm,
            certified,
        );
        let (solution, channels) = (Solution::Structured(roots), vec![channel]);
        Ok(ClosedLoop::from_parts(
            problem, omegas, channels, spectrum, solution,
        ))
    }

    pub(super) fn structured_coordinates(
        &self,
        roots: &[Root],
        z0: &[f64],
    ) -> (ModalCoordinates, f64) {
        use rayon::prelude::*;
        let n = self.modes_count();
        let (omegas, b, s) = (
            &self.omegas,
            &self.single_channel().modal_actuator,
            &self.single_channel().modal_feedback,
        );
        let g = self.single_channel().damping();
        let read: Vec<usize> = (0..n).filter(|&i| s[i] != 0.0).collect();
        let read_omegas: Vec<f64> = read.iter().map(|&i| omegas[i]).collect();
        let read_position: Vec<f64> = read.iter().map(|&i| -omegas[i] * z0[i] * s[i]).collect();
        let read_rate: Vec<f64> = read.iter().map(|&i| z0[n + i] * s[i]).collect();
        let read_weights: Vec<f64> = read.iter().map(|&i| g * b[i] * s[i]).collect();
        let factor = |j: usize| -> (c64, c64) {
            let root = &roots[j];
            if root.value().im < 0.0 {
                return (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
            }
            let k = root.mode;
            if root.deflated {
                // f(iωₖ) and R(iωₖ) without mode k: real denominators ωᵢ² − ωₖ².
                let w = omegas[k];
                let lambda = c64::new(0.0, w);
                let (mut f, mut r) = (c64::new(1.0, 0.0), c64::new(0.0, 0.0));
                for i in (0..n).filter(|&i| i != k) {
                    let d = (omegas[i] - w) * (omegas[i] + w);
                    f += lambda * (g * b[i] * s[i] / d);
                    r += (c64::new(-omegas[i] * z0[i], 0.0) + lambda * z0[n + i]) * (s[i] / d);
                }
                let own = c64::new(z0[n + k], z0[k]) * 0.5; // ½(i z₁ₖ + z₂ₖ)
                return if s[k] != 0.0 {
                    (own * s[k] / f, c64::new(0.0, 0.0))
                } else {
                    (c64::new(0.0, 0.0), r / f)
                };
            }
            // R(λ) = Σ sᵢ (−ωᵢ z₀ᵢ + λ z₀,N+i)/Dᵢ and f′(λ)/… = Σ wᵢ/Dᵢ − 2λ² Σ wᵢ/Dᵢ²,
            // wᵢ = g bᵢ sᵢ, over the modes the feedback reads (sᵢ ≠ 0).
            let lambda = root.value();
            let e = root.square_offset();
            let ([u1, u2, w1], [w2]) = secular::cauchy_sums(
                root.pole,
                e,
                &read_omegas,
                [&read_position, &read_rate, &read_weights],
                [&read_weights],
            );
            let r = u1 + lambda * u2;
            let derivative = w1 - lambda * lambda * w2 * 2.0;
            (r / derivative, c64::new(0.0, 0.0))
        };
        let factors: Vec<(c64, c64)> = if roots.len() >= 256 {
            (0..roots.len()).into_par_iter().map(factor).collect()
        } else {
            (0..roots.len()).map(factor).collect()
        };
        let coordinates = ModalCoordinates {
            weights: factors.iter().map(|f| f.0).collect(),
            extra: factors.iter().map(|f| f.1).collect(),
            z0: z0.to_vec(),
        };
        let error = self.initial_value_error(z0, &coordinates);
        (coordinates, error)
    }
}
