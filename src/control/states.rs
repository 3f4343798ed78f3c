//! The states a feedback path adds to each channel of the closed loop.
//!
//! A rate-feedback law commands the moment `u_j = −g_j s_jᵀq′` on channel `j`
//! (`g_j = G_j J1_j²`, [`super::Measured`]). Between the command and the moment applied to
//! the beam a feedback path may put a filter with states of its own: today the amplifier's
//! low-pass ([`crate::dynamics::Amplifier`]); a law with a compensator (positive position
//! feedback, an observer) adds its states the same way. The closed loop's routes read only
//! [`AddedStates`]: its realisation (the dense route's state matrix, the outputs, the
//! state-space export) and, for the structured route, its transfer function and kind.
//!
//! Every channel carries its own copy of the states, in the one realisation the routes
//! share (`σ_j = √(scale · g_j)`, `x_j` channel `j`'s `k` states):
//!
//! ```text
//! x_j′ = A_f x_j − σ_j e_k (s_jᵀq′)      the last state is driven by the measured rate
//! u_j  = σ_j x_{j,1}                     the first state is the applied moment's
//! ```
//!
//! so that the moment follows the command through `H(λ) = numerator / Π(λ − hᵢ)`
//! (`σ_j² · (A_f's coupling from the last state to the first) = numerator · g_j`).

use faer::c64;

use crate::dynamics::Amplifier;

/// Which filter the states realise: what a route that solves a particular structure (the
/// general-pole secular equation) asks before it takes the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatesKind {
    /// The amplifier's low-pass of `order` 1 (`ω_c/(λ + ω_c)`) or 2 (Butterworth,
    /// `ω_c²/(λ² + √2 ω_c λ + ω_c²)`).
    LowPass {
        /// 1 or 2.
        order: u8,
    },
}

/// The states one channel's feedback path adds to the loop (see the module
/// documentation): their realisation and their transfer function.
#[derive(Debug, Clone, PartialEq)]
pub struct AddedStates {
    /// Which filter this is.
    pub kind: StatesKind,
    /// The number of states per channel `k`.
    pub order: usize,
    /// The state block `A_f` (1/s), `k × k`, row by row.
    pub block: Vec<f64>,
    /// The scale (1/s) of the states: `σ_j = √(scale · g_j)`; the low-pass's `ω_c`.
    pub scale: f64,
    /// The poles `hᵢ` of `H(λ)` (1/s), the eigenvalues of `A_f`.
    pub poles: Vec<c64>,
    /// The numerator of `H(λ) = numerator / Π(λ − hᵢ)` (`H(0) = 1`).
    pub numerator: f64,
}

impl AddedStates {
    /// The amplifier's low-pass between the commanded and the applied voltage: one state
    /// `x₁′ = −ω_c x₁ + …` (first order), or two, `x₁′ = ω_c x₂`,
    /// `x₂′ = −ω_c x₁ − √2 ω_c x₂ + …` (Butterworth; `x₂ = x₁′/ω_c`).
    pub fn low_pass(amplifier: &Amplifier) -> Self {
        let w = amplifier.angular_cutoff();
        let block = if amplifier.order == 1 {
            vec![-w]
        } else {
            vec![0.0, w, -w, -std::f64::consts::SQRT_2 * w]
        };
        let (poles, numerator) = amplifier.poles();
        AddedStates {
            kind: StatesKind::LowPass {
                order: amplifier.order,
            },
            order: if amplifier.order == 1 { 1 } else { 2 },
            block,
            scale: w,
            poles,
            numerator,
        }
    }

    /// Entry `(i, j)` of `A_f` (1/s).
    pub fn entry(&self, i: usize, j: usize) -> f64 {
        self.block[i * self.order + j]
    }

    /// `σ_j = √(scale · g_j)` of a channel of `g_j = G_j J1_j²`.
    pub fn sigma(&self, damping: f64) -> f64 {
        (self.scale * damping).sqrt()
    }

    /// Whether the states keep a collocated loop passive: with `s = α b`, `F + x₁²/(2α)`
    /// never increases and the output never exceeds its input's largest value (a positive
    /// impulse response of unit area). True of the first-order low-pass only: a Butterworth
    /// filter overshoots.
    pub fn passive(&self) -> bool {
        self.kind == StatesKind::LowPass { order: 1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The realisation's transfer function from the command to the applied moment,
    /// `σ² e₁ᵀ(λ − A_f)⁻¹ e_k / g`, is `numerator / Π(λ − hᵢ)`, at a few points.
    #[test]
    fn realisation_has_the_transfer_function() {
        for order in [1, 2] {
            let amplifier = Amplifier {
                bandwidth: 2.0e4,
                order,
            };
            let states = AddedStates::low_pass(&amplifier);
            for lambda in [c64::new(0.0, 0.0), c64::new(-3e4, 1e5), c64::new(2e3, -7e4)] {
                // (λ − A_f)⁻¹ e_k, first entry, by Cramer's rule.
                let first = if states.order == 1 {
                    (lambda - states.entry(0, 0)).inv()
                } else {
                    let (a, b) = (lambda - states.entry(0, 0), -states.entry(0, 1));
                    let (c, d) = (-states.entry(1, 0), lambda - states.entry(1, 1));
                    -b / (a * d - b * c)
                };
                let realised = first * states.scale;
                let expected = states
                    .poles
                    .iter()
                    .fold(c64::new(states.numerator, 0.0), |h, p| h / (lambda - p));
                assert!((realised - expected).norm() <= 1e-12 * expected.norm());
            }
        }
    }
}
