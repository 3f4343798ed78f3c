//! Presentation of results: text tables, CSV files and atomic file output. No computation
//! happens here.

pub mod csv_text;
pub mod diagnostic;
pub mod files;
pub mod paper;
pub mod plot;
pub mod response;
pub mod runs;
pub mod sweep;
pub mod table;

/// The paper study's Figure 4 against the mesh and its regularisation study, at their
/// former paths.
pub use csv_text::{csv_number, csv_string};
pub use files::{create_output_dir, write_atomic};
pub use paper::{convergence, regularised};
