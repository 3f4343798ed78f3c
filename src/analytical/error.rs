//! Why a closed-form reference refused its input or could not be computed.

use super::beam::SegmentTheory;
use crate::error::Error;
use crate::support::Support;

/// Why a closed-form reference refused its input or could not be computed. The constructors
/// ([`Cantilever::new`](super::Cantilever::new), [`SupportedBeam::new`](super::SupportedBeam::new),
/// [`SteppedBeam::new`](super::SteppedBeam::new)) check the physics; the methods refuse
/// non-finite arguments and report what the mode count cannot do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalyticalError {
    /// A quantity that must be positive and finite is not: `I₁` (kg/m), `EI` (N·m²), a
    /// length `L` (m).
    #[error("{quantity} must be positive and finite (got {value})")]
    NotPositive {
        /// The quantity, in words (`"length"`).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A quantity that must be non-negative and finite is not: `I₃` (kg·m), the tip body's
    /// mass `M_t` (kg) or rotary inertia `I_o` (kg·m²).
    #[error("{quantity} must be non-negative and finite (got {value})")]
    Negative {
        /// The quantity, in words (`"tip mass"`).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// The shear stiffness `kGA` (N) of a Timoshenko beam is not positive (`∞` is allowed:
    /// a shear-rigid beam).
    #[error("shear stiffness must be positive (or infinite) (got {value})")]
    ShearStiffness {
        /// Its value (N).
        value: f64,
    },
    /// A quantity that must be finite is not: the tip offset `c` (m), a frequency `ω`
    /// (rad/s), a wave number `k` (rad/m), a load `P` (N).
    #[error("{quantity} must be finite (got {value})")]
    NotFinite {
        /// The quantity, in words (`"omega"`).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// A stepped beam without segments.
    #[error("a stepped beam needs at least one segment")]
    NoSegments,
    /// A segment of a stepped beam broke one of the rules above.
    #[error("segments[{segment}]: {error}")]
    Segment {
        /// Its index in the slice given (from 0).
        segment: usize,
        /// What is wrong with it.
        error: Box<AnalyticalError>,
    },
    /// No closed form for these supports ([`SupportedBeam`](super::SupportedBeam) knows the
    /// pinned and sliding pairs, and Euler–Bernoulli clamped–clamped and free–free).
    #[error(
        "no closed form for the {theory:?} beam {left}–{right} (clamped–free: Cantilever; \
         any supports: SteppedBeam)"
    )]
    NoClosedForm {
        /// The beam theory.
        theory: SegmentTheory,
        /// The support at `x = 0`.
        left: Support,
        /// The support at `x = L`.
        right: Support,
    },
    /// The frequency is so high that the Wittrick–Williams count would need 10⁷ segments
    /// or more (far beyond any practical number of modes).
    #[error("frequency too high for the Wittrick–Williams count ({segments} segments)")]
    TooManySegments {
        /// The number of segments it would need.
        segments: f64,
    },
    /// Doubling the trial frequency overflowed before `count` natural frequencies were
    /// below it.
    #[error("no upper bound found for {count} natural frequencies")]
    NoUpperBound {
        /// The number of frequencies asked for.
        count: usize,
    },
    /// The exact segment dynamic stiffness came out asymmetric beyond rounding (a wrong
    /// transfer matrix, or overflow): the mode count would be wrong.
    #[error("internal error: segment dynamic stiffness not symmetric ({asymmetry:e} of {size:e})")]
    Asymmetric {
        /// The largest asymmetry `|K_ij − K_ji|`.
        asymmetry: f64,
        /// The largest entry `|K_ij|`.
        size: f64,
    },
}

/// `Result` with [`AnalyticalError`].
pub(crate) type Result<T, E = AnalyticalError> = std::result::Result<T, E>;

impl From<AnalyticalError> for Error {
    fn from(error: AnalyticalError) -> Self {
        Error::invalid(crate::error::Quantity::ClosedForm, error.to_string())
    }
}

/// `value` if it is positive and finite.
pub(super) fn positive(quantity: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AnalyticalError::NotPositive { quantity, value })
    }
}

/// `value` if it is non-negative and finite.
pub(super) fn non_negative(quantity: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(AnalyticalError::Negative { quantity, value })
    }
}

/// `value` if it is finite.
pub(super) fn finite(quantity: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AnalyticalError::NotFinite { quantity, value })
    }
}
