//! The signs of `Re λ` and the stability verdict: from the structure of the loop
//! (dissipative, skew) or from the certified error bounds.

use faer::c64;

use crate::error::{Error, Result};

use super::problem::*;
use super::stability::*;

/// Modal actuator entries `|bₖ|` at or below this fraction of `‖b‖` count as zero when the
/// observability of a collocated loop is decided (the round-off level of `Φᵀ D`, with a wide
/// margin).
pub(super) const OBSERVABILITY_TOLERANCE: f64 = 1e-10;

/// Relative gap `(Ωₖ₊₁ − Ωₖ)/Ωₖ₊₁` below which two plant frequencies count as repeated.
pub(super) const REPEATED_FREQUENCY_TOLERANCE: f64 = 1e-10;

impl ClosedLoop {
    /// For a dissipative loop: whether every plant mode is observable through the feedback
    /// (`|bₖ| > OBSERVABILITY_TOLERANCE ‖b‖`) and no plant frequency repeats, i.e. (Hautus
    /// test on the undamped modes) whether `Re λ < 0` for every closed-loop eigenvalue.
    pub(super) fn every_mode_damped(&self) -> bool {
        if self.damping_ratios.iter().all(|z| *z > 0.0) {
            // Positive definite structural damping: dF/dt < 0 for every motion.
            return true;
        }
        // Every mode seen by some channel (for distinct frequencies a mode stays undamped
        // only if every channel's bₖ vanishes).
        let actuators = self.channel_actuators();
        let norms: Vec<f64> = actuators
            .iter()
            .map(|b| b.iter().map(|x| x * x).sum::<f64>().sqrt())
            .collect();
        let observable = (0..self.omegas.len()).all(|k| {
            actuators
                .iter()
                .zip(&norms)
                .any(|(b, norm)| b[k].abs() > OBSERVABILITY_TOLERANCE * norm)
        });
        let distinct = self
            .omegas
            .windows(2)
            .all(|w| w[1] - w[0] > REPEATED_FREQUENCY_TOLERANCE * w[1]);
        observable && distinct
    }

    /// The exponents to use for the outputs: `λₖ`, with `Re λₖ` set to 0 where a dissipative
    /// loop's computed value is not certified negative (the structure gives `Re λ ≤ 0`, so
    /// the component is then bounded, never growing), and to the smallest positive value
    /// where a non-dissipative loop's sign is undecided (it may grow: no settling can be
    /// certified).
    pub(super) fn output_rate(&self, k: usize) -> c64 {
        let lambda = self.eigenvalues[k];
        match (self.signs[k], self.dissipative()) {
            (Sign::Zero, _) | (Sign::Undecided, true) => c64::new(0.0, lambda.im),
            (Sign::Undecided, false) => c64::new(lambda.re.max(f64::MIN_POSITIVE), lambda.im),
            _ => lambda,
        }
    }

    /// Whether `A + Aᵀ ⪯ 0` holds exactly (collocated feedback with `G > 0`): then
    /// `Re λ ≤ 0` for every eigenvalue, whatever the rounding.
    pub fn dissipative(&self) -> bool {
        self.basis == VerdictBasis::Structure
    }

    /// Stability from the eigenvalues and their certified signs.
    pub fn stability(&self) -> Stability {
        let mut order: Vec<usize> = (0..self.eigenvalues.len()).collect();
        let key = |k: usize| self.eigenvalues[k];
        order.sort_by(|&a, &b| {
            key(a)
                .im
                .abs()
                .total_cmp(&key(b).im.abs())
                .then(key(a).re.total_cmp(&key(b).re))
        });
        let eigenvalues: Vec<[f64; 2]> = order.iter().map(|&k| [key(k).re, key(k).im]).collect();
        let error_bounds: Vec<f64> = order.iter().map(|&k| self.error_bounds[k]).collect();
        let mut signs: Vec<Sign> = order.iter().map(|&k| self.signs[k]).collect();
        // A dissipative loop with a mode coupled to the feedback only at the round-off
        // level (|bₖ| ≤ OBSERVABILITY_TOLERANCE ‖b‖, e.g. a mode a symmetric layout cannot
        // see): its certified Re λ < 0 holds for the computed data only; the exact beam's may
        // be 0. Such an eigenvalue, |Re λ| ≤ OBSERVABILITY_TOLERANCE² × the largest feedback
        // rate, cannot tell decay from none: undecided.
        if self.basis == VerdictBasis::Structure && !self.every_mode_damped() {
            let floor = OBSERVABILITY_TOLERANCE * OBSERVABILITY_TOLERANCE * self.feedback_rate();
            for (sign, l) in signs.iter_mut().zip(&eigenvalues) {
                if *sign == Sign::Negative && l[0].abs() <= floor {
                    *sign = Sign::Undecided;
                }
            }
        }
        let describe = |l: &c64| LeastDamped {
            frequency_hz: l.im.abs() / (2.0 * std::f64::consts::PI),
            damping_ratio: -l.re / l.norm(),
            real_part: l.re,
        };
        let least_stable = self
            .eigenvalues
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .map(describe)
            .expect("at least one eigenvalue");
        let least_damped = self
            .eigenvalues
            .iter()
            .map(describe)
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .expect("at least one eigenvalue");
        let growing_modes: Vec<[f64; 2]> = eigenvalues
            .iter()
            .zip(&signs)
            .filter(|(l, s)| **s == Sign::Positive && l[1] >= 0.0)
            .map(|(l, _)| *l)
            .collect();
        let undecided_modes = signs.iter().filter(|s| **s == Sign::Undecided).count();
        // Modes the feedback cannot reach keep Re λ = 0 exactly.
        let undamped_modes = signs.iter().filter(|s| **s == Sign::Zero).count();
        let verdict = match self.basis {
            VerdictBasis::NoFeedback => Verdict::Marginal,
            VerdictBasis::Structure if undamped_modes > 0 => Verdict::Marginal,
            VerdictBasis::Structure => {
                if undecided_modes == 0 || self.every_mode_damped() {
                    Verdict::AsymptoticallyStable
                } else if (0..self.omegas.len())
                    .all(|k| self.channel_actuators().iter().any(|b| b[k] != 0.0))
                {
                    // Some |bₖ| or frequency gap at the round-off level: cannot decide.
                    Verdict::Undecided
                } else {
                    Verdict::Marginal
                }
            }
            VerdictBasis::ErrorBounds => {
                if !growing_modes.is_empty() {
                    Verdict::Unstable
                } else if undecided_modes > 0 {
                    Verdict::Undecided
                } else if undamped_modes > 0 {
                    Verdict::Marginal
                } else {
                    Verdict::AsymptoticallyStable
                }
            }
        };
        let max_real_part_error = self
            .eigenvalues
            .iter()
            .zip(&self.real_part_bounds)
            .max_by(|a, b| a.0.re.total_cmp(&b.0.re))
            .map_or(0.0, |(_, bound)| *bound);
        Stability {
            eigenvalues,
            max_real_part: least_stable.real_part,
            max_real_part_error,
            stable: verdict == Verdict::AsymptoticallyStable,
            verdict,
            least_damped,
            least_stable,
            eigen_residual: self.eigen_residual,
            basis: self.basis,
            error_bounds,
            signs,
            growing_modes,
            undecided_modes,
        }
    }
}

/// What the form of the loop decides about the signs of `Re λ`, for every route.
#[derive(Debug, Clone, Copy)]
pub(super) struct LoopStructure {
    /// No feedback reaches the plant and no filter adds states: with no damping either,
    /// `A` is skew-symmetric.
    no_feedback: bool,
    /// The damping block is symmetric (collocated feedback or none, and no filter, which
    /// would break the symmetry): `Aᵀ = P A P`, and `A + Aᵀ ⪯ 0` with `G ≥ 0`.
    pub(super) symmetric_damping: bool,
    /// Some structural damping.
    damped: bool,
}

impl LoopStructure {
    /// Of the loop on `plant` with `channels`: no feedback when every channel is silent
    /// (`g_j = 0` or `s_j = 0`), symmetric damping when every channel is collocated
    /// (`s_j ∥ b_j`, positive) or silent.
    pub(super) fn of(problem: &LoopProblem, channels: &[LoopChannel]) -> Self {
        let plant = problem.plant;
        let silent =
            |c: &LoopChannel| c.damping() == 0.0 || c.modal_feedback.iter().all(|x| *x == 0.0);
        let no_feedback = channels.iter().all(silent);
        // (A filter's states break the symmetry.)
        let unfiltered = problem.feedback.added_states.is_none();
        LoopStructure {
            no_feedback: no_feedback && unfiltered,
            symmetric_damping: unfiltered
                && channels
                    .iter()
                    .all(|c| silent(c) || collocated(&c.modal_actuator, &c.modal_feedback)),
            damped: plant.damping_ratios.iter().any(|z| *z > 0.0),
        }
    }
}

/// The sign of each `Re λ` and the basis of the verdict: exactly zero for a loop without
/// feedback and for deflated modes, else from the error bound; a dissipative loop with a
/// certified positive real part is an error (the eigenvalues have lost their accuracy).
pub(super) fn decide_signs(
    eigenvalues: &[c64],
    bounds: &[f64],
    deflated: &[bool],
    structure: LoopStructure,
    gain: f64,
) -> Result<(Vec<Sign>, VerdictBasis)> {
    let skew = structure.no_feedback && !structure.damped;
    let dissipative = !skew && structure.symmetric_damping;
    let signs: Vec<Sign> = eigenvalues
        .iter()
        .zip(bounds)
        .zip(deflated)
        .map(|((l, bound), deflated)| {
            if skew || *deflated {
                Sign::Zero
            } else if l.re < -bound {
                Sign::Negative
            } else if l.re > *bound {
                Sign::Positive
            } else {
                Sign::Undecided
            }
        })
        .collect();
    if dissipative {
        if let Some(k) = (0..signs.len()).find(|&k| signs[k] == Sign::Positive) {
            return Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: format!(
                    "Re λ = {:e} 1/s (error bound {:e}) for a collocated, dissipative loop at \
                     G = {gain:e}: the eigenvalues have lost their accuracy",
                    eigenvalues[k].re, bounds[k]
                ),
            });
        }
    }
    let basis = if skew {
        VerdictBasis::NoFeedback
    } else if dissipative {
        VerdictBasis::Structure
    } else {
        VerdictBasis::ErrorBounds
    };
    Ok((signs, basis))
}
