//! The errors of the secular solvers: those of the shared kernels (the Aberth–Ehrlich
//! sweeps, the conjugate-symmetric form), of the real-pole solver ([`SecularError`]) and of
//! the general-pole solver ([`GeneralPolesError`]). Their messages are the `detail` of the
//! crate's `Error::Numerical`.

use faer::c64;

/// Why the Aberth–Ehrlich sweeps stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AberthError {
    /// A correction was NaN or infinite.
    #[error("the Aberth iteration produced a non-finite step")]
    NonFiniteStep,
    /// Some free root had not converged after the last sweep.
    #[error("the Aberth iteration did not converge in {sweeps} sweeps")]
    NoConvergence {
        /// The sweeps made.
        sweeps: usize,
    },
}

/// A root set of a real polynomial that is not symmetric about the real axis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the roots are not conjugate-symmetric ({above} above the real axis, {below} below)")]
pub struct NotSymmetric {
    /// Roots with `Im > 0` (beyond the rounding level).
    pub above: usize,
    /// Roots with `Im < 0`.
    pub below: usize,
}

/// Why the real-pole (undamped rank-one) secular solver failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SecularError {
    /// `b` or `c` does not have one entry per frequency.
    #[error("{frequencies} frequencies but {actuator} actuator and {feedback} feedback entries")]
    Lengths {
        /// Frequencies.
        frequencies: usize,
        /// Entries of `b`.
        actuator: usize,
        /// Entries of `c`.
        feedback: usize,
    },
    /// A frequency, an entry of `b` or `c`, or the gain is NaN or infinite.
    #[error("non-finite modal data or gain")]
    NonFinite,
    /// The frequencies are not positive and ascending.
    #[error("the plant frequencies must be positive and ascending")]
    Frequencies,
    /// Two coupled modes share a frequency.
    #[error("repeated plant frequency among the modes the feedback couples")]
    Repeated,
    /// The Aberth–Ehrlich iteration failed.
    #[error(transparent)]
    Aberth(#[from] AberthError),
    /// Its roots are not conjugate-symmetric.
    #[error(transparent)]
    NotSymmetric(#[from] NotSymmetric),
    /// The roots cannot be paired with the poles.
    #[error("{roots} roots ({above} above the real axis, {on_axis} on it) for {modes} modes")]
    Attachment {
        /// Roots.
        roots: usize,
        /// Roots with `Im > 0`.
        above: usize,
        /// Real roots.
        on_axis: usize,
        /// Modes.
        modes: usize,
    },
    /// The enclosure of a root is not finite (coincident roots).
    #[error("the enclosure of the eigenvalue {eigenvalue:?} is not finite (coincident roots)")]
    InfiniteEnclosure {
        /// The root.
        eigenvalue: c64,
    },
}

/// Why the general-pole secular solver refused or failed. The messages say what is wrong
/// with the loop; `crate::analysis::regularised` adds the route that solves it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeneralPolesError {
    /// The modal vectors differ in length.
    #[error("inconsistent modal data")]
    Inconsistent,
    /// Some datum or the gain is NaN or infinite, or the gain is negative.
    #[error("non-finite modal data or gain")]
    NonFinite,
    /// A frequency is not positive or a damping ratio is negative.
    #[error("the plant frequencies must be positive, the damping ratios ≥ 0")]
    OutOfRange,
    /// A mode is critically damped to `1e-9`: a double pole.
    #[error(
        "a mode at {frequency_hz:.6e} Hz is critically damped (ζ = {zeta}): its double pole \
         makes the loop defective; change the damping slightly"
    )]
    CriticallyDamped {
        /// Its frequency (Hz).
        frequency_hz: f64,
        /// Its damping ratio.
        zeta: f64,
    },
    /// Three or more coupled modes share a pole exactly.
    #[error(
        "three or more coupled modes share the pole {pole:?} exactly (modes {first}, {mode}, …)"
    )]
    SharedPole {
        /// The pole.
        pole: c64,
        /// The first mode on it.
        first: usize,
        /// The third.
        mode: usize,
    },
    /// A decoupled mode with exactly one of `bₖ`, `sₖ` zero.
    #[error(
        "mode {mode} has bₖ = {actuator:e}, sₖ = {feedback:e} (one of them zero: its poles are \
         eigenvalues but its eigenvectors reach the other modes): the regularised loop needs \
         both zero"
    )]
    HalfCoupled {
        /// The mode.
        mode: usize,
        /// `bₖ`.
        actuator: f64,
        /// `sₖ`.
        feedback: f64,
    },
    /// Two coupled modes share a pole whose deflated eigenvectors are orthogonal.
    #[error(
        "modes {first} and {second} share the pole {pole:?} with bₗsₗ(p² − ωₖ²) + \
         bₖsₖ(p² − ωₗ²) = 0: the loop is defective (coincident roots)"
    )]
    Defective {
        /// The pole.
        pole: c64,
        /// The mode kept.
        first: usize,
        /// The mode deflated.
        second: usize,
    },
    /// The Aberth–Ehrlich iteration on all roots, or their conjugate pairing, failed.
    #[error(
        "{0} (nearly repeated open-loop poles, or a complex pair within 1e-9 of the real axis)"
    )]
    Unsolved(Unsolved),
    /// A root's enclosure is not finite.
    #[error("an eigenvalue enclosure is not finite (coincident roots)")]
    InfiniteEnclosure,
}

/// What [`GeneralPolesError::Unsolved`] met.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Unsolved {
    /// The Aberth–Ehrlich iteration failed.
    #[error(transparent)]
    Aberth(#[from] AberthError),
    /// A root off the real axis has no conjugate partner.
    #[error("the roots are not conjugate-symmetric (root {index} = {root:?} has no conjugate)")]
    NoConjugate {
        /// Its index.
        index: usize,
        /// The root.
        root: c64,
    },
}

impl From<AberthError> for GeneralPolesError {
    fn from(e: AberthError) -> Self {
        GeneralPolesError::Unsolved(Unsolved::Aberth(e))
    }
}
