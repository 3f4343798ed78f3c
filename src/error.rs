//! The error type of the library.
//!
//! Input errors name the offending [`Quantity`] in physics terms (the gain `G`, the
//! thickness of layer 2); the case loader maps it to the case-file key that set it
//! (`laminate.layers[2].thickness`, `case::key_of`) and points at the line and column.
//! Numerical trouble that is a *result* (an unstable loop, a response that never
//! settles) is not an error: it is reported in the result structs.

use std::path::PathBuf;

pub use crate::quantity::{
    BodyProperty, LayerField, MaterialProperty, PointMassField, Quantity, SectionProperty,
    SegmentField, SpringField,
};

/// Everything that can go wrong in smartbeam.
///
/// `Debug` prints the same text as `Display` (file, line, column, key, rule), so that
/// `fn main() -> smartbeam::Result<()>` shows a readable message.
#[derive(thiserror::Error)]
pub enum Error {
    /// A value broke a rule of the model (non-positive thickness, asymmetric laminate, ...).
    /// Errors that come through a [`Case`](crate::Case) are located (`Case`) or name the
    /// case-file key ([`Quantity::Key`]).
    #[error("{quantity}: {rule}")]
    Invalid {
        /// The offending quantity, e.g. the thickness of layer 1.
        quantity: Quantity,
        /// The rule that was broken, in words.
        rule: String,
    },
    /// A case file could not be read or is not a valid case.
    #[error("{0}")]
    Case(Box<CaseError>),
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What the operating system said.
        message: String,
    },
    /// A numerical kernel failed where, for valid input, it cannot (e.g. a stiffness matrix
    /// that is not positive definite). Indicates a bug or a degenerate model.
    #[error("numerical failure in {stage}: {detail}")]
    Numerical {
        /// Which computation failed.
        stage: &'static str,
        /// What happened.
        detail: String,
    },
    /// A matrix that must be symmetric positive definite (a stiffness or mass matrix, a
    /// reduced pencil) is not, to working precision.
    #[error("numerical failure in {stage}: matrix is not positive definite ({detail})")]
    NotPositiveDefinite {
        /// Which computation failed.
        stage: &'static str,
        /// What the factorisation said.
        detail: String,
    },
    /// Computed eigenpairs failed their backward-error check `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
    #[error(
        "numerical failure in {stage}: eigenpair residual {residual:.2e} exceeds {tolerance:.0e}"
    )]
    EigenResidual {
        /// Which computation failed.
        stage: &'static str,
        /// The largest residual found.
        residual: f64,
        /// The accepted residual.
        tolerance: f64,
    },
    /// A state matrix whose eigenvectors do not form a basis (infinite condition numbers):
    /// its response has no modal form.
    #[error("numerical failure in {stage}: defective state matrix ({detail})")]
    Defective {
        /// Which computation failed.
        stage: &'static str,
        /// Where (the gain).
        detail: String,
    },
    /// The run was stopped (Ctrl-C) before it finished; nothing was written.
    #[error("interrupted")]
    Interrupted,
}

impl std::fmt::Debug for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

/// An error located in a case file. (`Debug` leaves out the file's text.)
#[derive(Clone, PartialEq)]
pub struct CaseError {
    /// The case file.
    pub file: PathBuf,
    /// Key path of the offending value, when known.
    pub key: Option<String>,
    /// 1-based line and column of the offending text, when known.
    pub location: Option<(usize, usize)>,
    /// Byte range of the offending text in `source`, when known.
    pub span: Option<std::ops::Range<usize>>,
    /// The text the span refers to: the case file as written, or the override itself
    /// (`--set beam.elements=0`) when the value came from one.
    pub source: String,
    /// The rule that was broken.
    pub rule: String,
    /// The override the offending value came from, with its flag: `--set KEY=VALUE` or
    /// `--over KEY=VALUE`.
    pub from_override: Option<String>,
}

impl std::fmt::Debug for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CaseError")
            .field("file", &self.file)
            .field("key", &self.key)
            .field("location", &self.location)
            .field("span", &self.span)
            .field("source", &format_args!("<{} bytes>", self.source.len()))
            .field("rule", &self.rule)
            .field("from_override", &self.from_override)
            .finish()
    }
}

impl std::fmt::Display for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, column)) = self.location {
            write!(f, ":{line}:{column}")?;
        }
        write!(f, ": ")?;
        if let Some(key) = &self.key {
            write!(f, "{key}: ")?;
        }
        write!(f, "{}", self.rule)?;
        if let Some(set) = &self.from_override {
            write!(f, " (value from {set})")?;
        }
        Ok(())
    }
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(quantity: Quantity, rule: impl Into<String>) -> Self {
        Error::Invalid {
            quantity,
            rule: rule.into(),
        }
    }

    /// [`Error::Invalid`] about a key that names itself ([`Quantity::Key`]): for the layers
    /// that own key names (the case loader, the command line, the studies' overrides, the
    /// Python module), never for the numerical core.
    pub fn invalid_key(key: impl Into<String>, rule: impl Into<String>) -> Self {
        Error::invalid(Quantity::key(key), rule)
    }

    /// Whether the error is a numerical failure (any of [`Error::Numerical`],
    /// [`Error::NotPositiveDefinite`], [`Error::EigenResidual`], [`Error::Defective`]): a
    /// computation that failed or could not be certified, never bad input.
    pub fn is_numerical(&self) -> bool {
        matches!(
            self,
            Error::Numerical { .. }
                | Error::NotPositiveDefinite { .. }
                | Error::EigenResidual { .. }
                | Error::Defective { .. }
        )
    }

    /// `stage: what happened` of a numerical failure (`None` for other errors).
    pub(crate) fn numerical_reason(&self) -> Option<String> {
        let stage = match self {
            Error::Numerical { stage, .. }
            | Error::NotPositiveDefinite { stage, .. }
            | Error::EigenResidual { stage, .. }
            | Error::Defective { stage, .. } => stage,
            _ => return None,
        };
        Some(format!("{stage}: {}", self.numerical_detail()?))
    }

    /// What happened in a numerical failure, without the stage (`None` for other errors).
    pub(crate) fn numerical_detail(&self) -> Option<String> {
        match self {
            Error::Numerical { detail, .. } => Some(detail.clone()),
            Error::NotPositiveDefinite { detail, .. } => {
                Some(format!("matrix is not positive definite ({detail})"))
            }
            Error::EigenResidual {
                residual,
                tolerance,
                ..
            } => Some(format!(
                "eigenpair residual {residual:.2e} exceeds {tolerance:.0e}"
            )),
            Error::Defective { detail, .. } => Some(format!("defective state matrix ({detail})")),
            _ => None,
        }
    }

    /// Whether the error is the user's input (exit code 2) rather than a failure of ours.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            Error::Invalid { .. } | Error::Case(_) | Error::Io { .. }
        )
    }
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(quantity: Quantity, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            quantity,
            format!("must be a finite number > 0 (got {value})"),
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn require_non_negative(quantity: Quantity, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            quantity,
            format!("must be a finite number ≥ 0 (got {value})"),
        ))
    }
}

/// Checks that `value` is finite.
pub(crate) fn require_finite(quantity: Quantity, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            quantity,
            format!("must be a finite number (got {value})"),
        ))
    }
}
