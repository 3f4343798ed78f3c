//! What the stability analysis of a closed loop says: the sign of each `Re λ` ([`Sign`]),
//! what decides it ([`VerdictBasis`]), the [`Verdict`] and the [`Stability`] summary.
//! Plain data; `verdict.rs` computes them.

use serde::Serialize;

/// The sign of one eigenvalue's real part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sign {
    /// `Re λ < 0`: certified by the error bound, or by the structure of the loop.
    Negative,
    /// `Re λ = 0` exactly (a loop without feedback: `A` is skew-symmetric).
    Zero,
    /// `Re λ > 0`: certified by the error bound.
    Positive,
    /// `|Re λ̃|` is within its error bound: the numbers cannot decide.
    Undecided,
}

/// How a stability verdict was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VerdictBasis {
    /// No feedback (`G = 0` or law `none`): `A` is skew-symmetric, every `Re λ = 0`.
    NoFeedback,
    /// Collocated feedback: `Re λ ≤ 0` exactly, and `Re λ < 0` for all modes iff every
    /// plant mode is observable through the feedback (`bₖ ≠ 0`) and no frequency repeats.
    Structure,
    /// Each eigenvalue's sign from its error bound (non-collocated feedback).
    ErrorBounds,
}

/// The least-damped closed-loop mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LeastDamped {
    /// Its frequency `|Im λ|/2π` (Hz).
    pub frequency_hz: f64,
    /// Its damping ratio `ζ = −Re λ / |λ|` (negative when growing).
    pub damping_ratio: f64,
    /// `Re λ` (1/s).
    pub real_part: f64,
}

/// Stability verdict of a linear loop: one definition, used by every command and study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// All `Re λ < 0` (certified): every disturbance decays.
    AsymptoticallyStable,
    /// `Re λ ≤ 0` with some `Re λ = 0` exactly (no feedback, or a collocated loop with a
    /// plant mode the feedback cannot see): nothing grows, something never decays.
    Marginal,
    /// Some `Re λ > 0` (certified): the loop drives a mode unstable.
    Unstable,
    /// No eigenvalue is certified positive, but some `|Re λ|` is within its error bound.
    Undecided,
}

/// Closed-loop eigenvalues and what they say.
#[derive(Debug, Clone, Serialize)]
pub struct Stability {
    /// Eigenvalues `[Re λ, Im λ]` (1/s), sorted by `|Im λ|` then `Re λ`.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Largest real part (1/s).
    pub max_real_part: f64,
    /// Its error bound (1/s).
    pub max_real_part_error: f64,
    /// `true` only for an asymptotically stable loop.
    pub stable: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// The mode with the smallest damping ratio.
    pub least_damped: LeastDamped,
    /// The mode with the largest real part.
    pub least_stable: LeastDamped,
    /// Largest eigenpair residual (see [`ClosedLoop::eigen_residual`](super::ClosedLoop::eigen_residual)).
    pub eigen_residual: f64,
    /// How the verdict was decided.
    pub basis: VerdictBasis,
    /// Error bound of each eigenvalue in `eigenvalues`' order (1/s).
    pub error_bounds: Vec<f64>,
    /// Sign of each `Re λ` in `eigenvalues`' order.
    pub signs: Vec<Sign>,
    /// Growing modes `[Re λ, Im λ]` with `Im λ ≥ 0` (certified `Re λ > 0`), ascending in
    /// frequency.
    pub growing_modes: Vec<[f64; 2]>,
    /// Number of eigenvalues whose sign the numbers cannot decide.
    pub undecided_modes: usize,
}

impl Stability {
    /// The verdict in words, with the reason when it is not a plain "stable".
    pub fn describe(&self) -> String {
        match self.verdict {
            Verdict::AsymptoticallyStable => "asymptotically stable".into(),
            Verdict::Marginal => "marginally stable (some mode never decays)".into(),
            Verdict::Unstable => format!("UNSTABLE ({} growing modes)", self.growing_modes.len()),
            Verdict::Undecided => format!(
                "undecided: {} eigenvalues have |Re lambda| within their error bound (or, \
                 under collocated feedback, at the round-off level of a mode's coupling)",
                self.undecided_modes
            ),
        }
    }
}
