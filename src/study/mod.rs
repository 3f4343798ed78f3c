//! Studies over many cases: parameter sweeps and the paper's numerical study.

pub mod claims;
mod figure_runs;
pub mod paper;
pub mod parallel;
pub mod regularisations;
pub mod sweep;

/// The columns of a sweep (its table), at their former path.
pub use sweep::columns as sweep_columns;
