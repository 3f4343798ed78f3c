//! Studies over many cases: parameter sweeps and the paper's numerical study.

pub mod claims;
pub mod paper;
pub mod regularisations;
pub mod sweep;
pub mod sweep_columns;
